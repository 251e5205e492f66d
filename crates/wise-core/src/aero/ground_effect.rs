//! Ground effect of a wing near the surface, in one model fitted to a vortex lattice.
//!
//! One height variable drives three factors: x = h/c + f sin α_c, the height over the chord c
//! of the point a fraction f of the chord ahead of the trailing edge (h the trailing edge's
//! height, α_c the chord's angle to the free stream; at f = ½ the mid-chord). A wing that
//! pitches up about its trailing edge lifts its chord away from the surface, and its ground
//! effect falls accordingly. The three factors are each a closed form whose constants a craft file gives in
//! `[wing.ground_effect]` ([`GroundEffectConfig`]), fitted to the vortex lattice with the
//! mirror-image wing ([`super::ground_effect_fit`], Katz & Plotkin 2001 §12.3 with the method
//! of images) for that wing's planform and camber:
//!
//! - lift, C_L(h)/C_L∞ = K_L(x) = 1 + 1/(l₀ + l₁x + l₂x²). Far from the surface this is the
//!   image-vortex law K − 1 ∝ (c/h)² (Katz & Plotkin §5.3: 1 + 1/(16x²) for the lumped vortex
//!   of a 2-D section); at the surface it is the finite extreme-ground-effect lift 1 + 1/l₀
//!   (Rozhdestvensky 2000, channel flow under the wing). The lattice holds the span effect
//!   (the image of the trailing vortices, which reduces the downwash) and the chord effect
//!   (the image of the bound vortices, which raises the circulation) together, so the one
//!   factor carries both: nothing is counted twice.
//! - induced drag at equal lift, (C_Di/C_L²)(h)/(C_Di/C_L²)∞ = φ(x) = 1 − 1/(q₀ + q₁x + q₂x²),
//!   which tends to 1 as (h/c)⁻² far up, as Prandtl's biplane image does (Wieselsberger 1922),
//!   and to 1 − 1/q₀ at the surface;
//! - pitching moment about the wing's quarter chord, ΔC_m = −(m₀ + m₁ C_L)/(1 + (x/x_m)²): the
//!   nose-down moment a wing meets near the surface. m₁ C_L is the aft shift of the centre of
//!   pressure of the lift (m₁ chords), m₀ the growth of the camber's own nose-down moment; the
//!   lattice of a flat plate has m₀ = 0, that of a cambered wing mostly m₀.
//!
//! The height stiffness (dC_L/dh, the aerodynamic centre in height of Irodov's criterion)
//! follows from K_L'(x).

use crate::craft::config::GroundEffectConfig;
use crate::smooth::smoothstep;

/// h/b at and above which a wing counts as out of ground effect in reports.
pub const OUT_OF_GROUND_EFFECT_H_OVER_B: f64 = 0.5;

/// The ground-effect factors of one wing (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundEffect {
    pub(crate) lift: [f64; 3],
    pub(crate) induced: [f64; 3],
    pub(crate) pitch: [f64; 2],
    pub(crate) pitch_half_height: f64,
    pub(crate) chord_point: f64,
}

impl GroundEffect {
    /// From a craft file's validated `[wing.ground_effect]`.
    pub fn new(c: &GroundEffectConfig) -> Self {
        GroundEffect {
            lift: c.lift,
            induced: c.induced_drag,
            pitch: c.pitch,
            pitch_half_height: c.pitch_half_height,
            chord_point: c.chord_point,
        }
    }

    /// The height variable x of the factors: `h_over_c` (trailing edge) plus the chord point's
    /// rise, f sin α_c, at the chord's angle `alpha_chord` (rad) to the free stream.
    #[inline]
    pub fn height(&self, h_over_c: f64, alpha_chord: f64) -> f64 {
        self.height_at_sin(h_over_c, alpha_chord.sin())
    }

    /// [`Self::height`] from sin α_c, for callers that have it.
    #[inline]
    pub fn height_at_sin(&self, h_over_c: f64, sin_alpha_chord: f64) -> f64 {
        h_over_c + self.chord_point * sin_alpha_chord
    }

    /// K_L(x) = C_L(h)/C_L∞ at height variable x ([`Self::height`]; clamped at 0 below the surface); ≥ 1, falling with x.
    #[inline]
    pub fn lift_factor(&self, h_over_c: f64) -> f64 {
        1.0 + inverse_quadratic(self.lift, h_over_c.max(0.0))
    }

    /// dK_L/dx, per chord of height (≤ 0): the lift's height stiffness over C_L∞.
    #[inline]
    pub fn lift_factor_slope(&self, h_over_c: f64) -> f64 {
        let x = h_over_c.max(0.0);
        let [_, b, c] = self.lift;
        let r = inverse_quadratic(self.lift, x);
        -(b + 2.0 * c * x) * r * r
    }

    /// φ(x) at height variable x, the induced-drag factor at equal lift, in (0, 1], rising with x to 1.
    #[inline]
    pub fn induced_drag_factor(&self, h_over_c: f64) -> f64 {
        1.0 - inverse_quadratic(self.induced, h_over_c.max(0.0))
    }

    /// ΔC_m about the wing's quarter chord at height variable x and wing lift coefficient `cl`.
    #[inline]
    pub fn pitch_increment(&self, h_over_c: f64, cl: f64) -> f64 {
        let r = h_over_c.max(0.0) / self.pitch_half_height;
        -(self.pitch[0] + self.pitch[1] * cl) / (1.0 + r * r)
    }
}

/// 1/(c₀ + c₁x + c₂x²), the rational part of the lift and induced-drag factors.
#[inline]
pub fn inverse_quadratic(c: [f64; 3], x: f64) -> f64 {
    1.0 / (c[0] + x * (c[1] + x * c[2]))
}

/// Share of the wing still in ground effect, 1 at the surface falling smoothly to 0 at
/// h/b = 0.5 (used to report whether a craft is in ground effect).
pub fn in_ground_effect(h_over_b: f64) -> f64 {
    1.0 - smoothstep(h_over_b, 0.0, OUT_OF_GROUND_EFFECT_H_OVER_B)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wise18_like() -> GroundEffect {
        GroundEffect::new(&GroundEffectConfig {
            lift: [0.48, 8.2, 12.4],
            induced_drag: [1.1, 3.6, 3.7],
            pitch: [0.067, 0.0],
            pitch_half_height: 0.12,
            chord_point: 0.5,
        })
    }

    #[test]
    fn factors_are_monotone_and_reach_free_air() {
        let g = wise18_like();
        let (mut k_prev, mut phi_prev) = (f64::INFINITY, 0.0);
        for i in 0..2000 {
            let x = i as f64 * 0.005;
            let (k, phi) = (g.lift_factor(x), g.induced_drag_factor(x));
            assert!(k < k_prev && k > 1.0 && phi > phi_prev && phi <= 1.0, "x = {x}");
            (k_prev, phi_prev) = (k, phi);
        }
        assert!(g.lift_factor(50.0) - 1.0 < 1e-4 && 1.0 - g.induced_drag_factor(50.0) < 1e-3);
        assert!(g.pitch_increment(50.0, 0.5).abs() < 1e-4 && g.pitch_increment(0.0, 0.5) < 0.0);
    }

    #[test]
    fn slope_is_the_derivative_of_the_lift_factor() {
        let g = wise18_like();
        for &x in &[0.05, 0.1, 0.3, 1.0, 3.0] {
            let d = 1e-6;
            let fd = (g.lift_factor(x + d) - g.lift_factor(x - d)) / (2.0 * d);
            assert!(
                (g.lift_factor_slope(x) - fd).abs() < 1e-6 * fd.abs().max(1.0),
                "x = {x}"
            );
        }
    }

    #[test]
    fn far_field_follows_the_image_law() {
        // K − 1 → 1/(l₂ x²) and 1 − φ → 1/(q₂ x²) as x grows: the image vortices' (c/h)².
        let g = wise18_like();
        let x = 200.0;
        assert!(((g.lift_factor(x) - 1.0) * 12.4 * x * x - 1.0).abs() < 0.01);
        assert!(((1.0 - g.induced_drag_factor(x)) * 3.7 * x * x - 1.0).abs() < 0.01);
    }
}
