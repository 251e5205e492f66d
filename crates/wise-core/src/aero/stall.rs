//! Lift and drag through and beyond the stall: attached flow blended into a flat plate.

use crate::smooth::logistic;

/// Blend weight σ(α) ∈ [0, 1] of the separated flow (Beard & McLain, Small Unmanned
/// Aircraft, 2012, eq. 4.10), written overflow-free as
/// σ = 1 − S(M(α_s − α)) S(M(α + α_s)), S the logistic function.
/// `alpha` and `alpha_stall` in rad, measured from zero lift; `sharpness` M in 1/rad.
#[inline]
pub fn separation_weight(alpha: f64, alpha_stall: f64, sharpness: f64) -> f64 {
    1.0 - logistic(sharpness * (alpha_stall - alpha)) * logistic(sharpness * (alpha + alpha_stall))
}

/// [`separation_weight`] for one surface, with its constant e^(−M α_s) made once: one
/// exponential per call instead of two. With E = e^(M|α|) and c = e^(−M α_s), the product of
/// the two logistic functions is 1/(1 + c(E + 1/E) + c²), so σ = n/(1 + n) with
/// n = c(E + 1/E) + c² (exact algebra; σ → 1 where E overflows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    pub(crate) sharpness: f64,
    pub(crate) c: f64,
}

impl Separation {
    /// For stall angle `alpha_stall` (rad, from zero lift) and `sharpness` M (1/rad).
    pub fn new(alpha_stall: f64, sharpness: f64) -> Self {
        Separation {
            sharpness,
            c: (-sharpness * alpha_stall).exp(),
        }
    }

    /// σ(α) ∈ [0, 1] at `alpha` (rad, from zero lift).
    #[inline]
    pub fn weight(&self, alpha: f64) -> f64 {
        let e = (self.sharpness * alpha.abs()).exp();
        let n = self.c * (e + 1.0 / e) + self.c * self.c;
        if n.is_finite() {
            n / (1.0 + n)
        } else {
            1.0
        }
    }
}

/// Lift of a flat plate in separated flow, 2 sign(α) sin²α cosα.
#[inline]
pub fn flat_plate_lift(alpha: f64) -> f64 {
    let (s, c) = alpha.sin_cos();
    2.0 * s.signum() * s * s * c
}

/// Drag of a flat plate in separated flow, 2 sin²α (Hoerner's 1.98 at 90°, rounded).
#[inline]
pub fn flat_plate_drag(alpha: f64) -> f64 {
    let s = alpha.sin();
    2.0 * s * s
}

/// Lift and drag of a flat plate in separated flow together ([`flat_plate_lift`],
/// [`flat_plate_drag`]), with one sin/cos evaluation.
#[inline]
pub fn flat_plate(alpha: f64) -> (f64, f64) {
    flat_plate_sc(alpha.sin_cos())
}

/// [`flat_plate`] from (sin α, cos α).
#[inline]
pub fn flat_plate_sc((s, c): (f64, f64)) -> (f64, f64) {
    let s2 = s * s;
    (2.0 * s.signum() * s2 * c, 2.0 * s2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_is_small_below_and_one_above_the_stall() {
        let a_s = 14f64.to_radians();
        assert!(separation_weight(0.0, a_s, 40.0) < 1e-3);
        assert!(separation_weight(30f64.to_radians(), a_s, 40.0) > 0.99);
        assert!(separation_weight(-30f64.to_radians(), a_s, 40.0) > 0.99);
        assert!((separation_weight(a_s, a_s, 40.0) - 0.5).abs() < 1e-3);
    }

    #[test]
    fn one_exponential_gives_the_two_logistics() {
        for (a_s, m) in [(14f64.to_radians(), 40.0), (0.3, 12.0), (0.2, 200.0)] {
            let sep = Separation::new(a_s, m);
            for i in -400..=400 {
                let a = i as f64 * 0.01;
                let (fast, two) = (sep.weight(a), separation_weight(a, a_s, m));
                assert!((fast - two).abs() <= 1e-15, "alpha {a}: {fast} against {two}");
            }
            assert_eq!(sep.weight(1e6), 1.0);
        }
    }
}
