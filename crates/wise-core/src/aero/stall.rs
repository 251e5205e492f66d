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
    let (s, c) = alpha.sin_cos();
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
}
