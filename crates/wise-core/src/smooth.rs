//! Smooth switching functions, so that every blend in the model is free of jumps.

/// Cubic smoothstep from 0 at `x ≤ lo` to 1 at `x ≥ hi` (C¹). Requires `lo < hi`.
#[inline]
pub fn smoothstep(x: f64, lo: f64, hi: f64) -> f64 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Logistic function 1/(1 + e^(−x)), evaluated without overflow.
#[inline]
pub fn logistic(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// Smooth positive part: ≈ max(x, 0) with a rounded corner of width `eps` (C¹, exact
/// outside |x| ≥ eps).
#[inline]
pub fn soft_positive(x: f64, eps: f64) -> f64 {
    if x >= eps {
        x
    } else if x <= -eps {
        0.0
    } else {
        (x + eps) * (x + eps) / (4.0 * eps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_ends_and_middle() {
        assert_eq!(smoothstep(-1.0, 0.0, 1.0), 0.0);
        assert_eq!(smoothstep(2.0, 0.0, 1.0), 1.0);
        assert!((smoothstep(0.5, 0.0, 1.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn logistic_is_finite_for_huge_arguments() {
        assert_eq!(logistic(1e4), 1.0);
        assert_eq!(logistic(-1e4), 0.0);
        assert!((logistic(0.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn soft_positive_is_continuous_at_the_corners() {
        let e = 0.1;
        assert!((soft_positive(e, e) - e).abs() < 1e-15);
        assert!(soft_positive(-e, e).abs() < 1e-15);
        assert!(soft_positive(0.0, e) > 0.0);
    }
}
