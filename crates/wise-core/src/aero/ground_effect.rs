//! Ground-effect factors of a wing near the surface.

use crate::smooth::smoothstep;

/// Upper end of Wieselsberger's fit, h/b.
pub const WIESELSBERGER_MAX_H_OVER_B: f64 = 0.25;
/// h/b at and above which the wing is out of ground effect for induced drag.
pub const OUT_OF_GROUND_EFFECT_H_OVER_B: f64 = 0.5;
/// Lowest h/b and h/c used in the fits (the wing touching the water).
pub const MIN_RELATIVE_HEIGHT: f64 = 0.005;

/// Induced-drag factor φ(h/b) = C_Di(h)/C_Di(∞) (span-dominated ground effect).
///
/// Wieselsberger (1922), φ = 1 − (1 − 1.32 h/b)/(1.05 + 7.4 h/b), below h/b = 0.25 (the
/// JSBSim c172p `kCDge` table equals it), continued by a monotone cubic Hermite that
/// meets 1 with zero slope at h/b = 0.5; 1 above. Continuous with its first derivative.
pub fn induced_drag_factor(h_over_b: f64) -> f64 {
    let x = h_over_b.max(MIN_RELATIVE_HEIGHT);
    if x <= WIESELSBERGER_MAX_H_OVER_B {
        wieselsberger(x)
    } else if x >= OUT_OF_GROUND_EFFECT_H_OVER_B {
        1.0
    } else {
        let x0 = WIESELSBERGER_MAX_H_OVER_B;
        let span = OUT_OF_GROUND_EFFECT_H_OVER_B - x0;
        let p0 = wieselsberger(x0);
        let m0 = wieselsberger_slope(x0) * span;
        let t = (x - x0) / span;
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * p0 + (t3 - 2.0 * t2 + t) * m0 + (-2.0 * t3 + 3.0 * t2) * 1.0
    }
}

fn wieselsberger(x: f64) -> f64 {
    1.0 - (1.0 - 1.32 * x) / (1.05 + 7.4 * x)
}

fn wieselsberger_slope(x: f64) -> f64 {
    let d = 1.05 + 7.4 * x;
    (1.32 * d + 7.4 * (1.0 - 1.32 * x)) / (d * d)
}

/// Chord-dominated ("ram") lift factor K(h/c) = C_L(h)/C_L(∞) of the wing section.
///
/// The lumped vortex with its image (Katz & Plotkin, Low-Speed Aerodynamics, §5.3, with a
/// ground plane) gives K = 1 + 1/(16 (h/c)²), valid for h/c ≳ 0.3; it diverges at the
/// surface, where the flow under the wing becomes channel flow with a finite lift
/// (Rozhdestvensky 2000, extreme ground effect). The form K = 1 + 1/(16 (h/c)² + 1/(K_max − 1))
/// is within 1 % of the image result for h/c ≥ 1 (5 % at 0.5, for k_max ≈ 1.8), rises
/// monotonically as h/c falls and tends to `k_max` at the surface, `k_max` being the
/// craft's calibrated extreme-ground value.
pub fn ram_lift_factor(h_over_c: f64, k_max: f64) -> f64 {
    if k_max <= 1.0 {
        return 1.0;
    }
    let x = h_over_c.max(MIN_RELATIVE_HEIGHT);
    1.0 + 1.0 / (16.0 * x * x + 1.0 / (k_max - 1.0))
}

/// Aft shift of the wing's centre of pressure in chords, `shift / (1 + (h/c / h_half)²)`:
/// the nose-down moment a wing meets near the surface (MODEL.md §3).
pub fn cp_shift(h_over_c: f64, shift: f64, h_half: f64) -> f64 {
    let r = h_over_c.max(0.0) / h_half;
    shift / (1.0 + r * r)
}

/// Share of the wing still in ground effect, 1 at the surface falling smoothly to 0 at
/// h/b = 0.5 (used to report whether a craft is in ground effect).
pub fn in_ground_effect(h_over_b: f64) -> f64 {
    1.0 - smoothstep(h_over_b, 0.0, OUT_OF_GROUND_EFFECT_H_OVER_B)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wieselsberger_values() {
        // φ(0.1) by hand: 1 − 0.868/1.79.
        assert!((induced_drag_factor(0.1) - (1.0 - 0.868 / 1.79)).abs() < 1e-12);
        assert_eq!(induced_drag_factor(0.6), 1.0);
        assert_eq!(induced_drag_factor(5.0), 1.0);
    }

    #[test]
    fn induced_factor_is_continuous_monotone_and_reaches_one() {
        let mut prev = 0.0;
        let mut x = 0.0;
        while x < 0.8 {
            let v = induced_drag_factor(x);
            assert!(v >= prev - 1e-12, "not monotone at {x}");
            assert!(v <= 1.0 + 1e-12);
            assert!((v - prev).abs() < 0.02 || x < 0.01, "jump at {x}");
            prev = v;
            x += 1e-3;
        }
        for &x0 in &[WIESELSBERGER_MAX_H_OVER_B, OUT_OF_GROUND_EFFECT_H_OVER_B] {
            let (a, b) = (induced_drag_factor(x0 - 1e-9), induced_drag_factor(x0 + 1e-9));
            assert!((a - b).abs() < 1e-7);
        }
    }

    #[test]
    fn ram_factor_matches_the_image_vortex_away_from_the_surface() {
        for &(hc, tol) in &[(0.5, 0.05), (1.0, 0.01), (2.0, 0.01)] {
            let image = 1.0 + 1.0 / (16.0 * hc * hc);
            assert!((ram_lift_factor(hc, 1.8) - image).abs() < tol * image);
        }
        assert!((ram_lift_factor(0.0, 1.8) - 1.8).abs() < 1e-3);
        assert!(ram_lift_factor(0.1, 1.8) > ram_lift_factor(0.2, 1.8));
    }
}
