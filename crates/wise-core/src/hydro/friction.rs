//! Friction lines for the water: Schoenherr (paper eq. 23) and ITTC-1957.

use std::sync::OnceLock;

use crate::interp::UniformAxis;

/// Lowest Reynolds number the friction line is evaluated at; below it the value at this
/// Reynolds number is used (the lines are turbulent fits and diverge as Re → 0).
pub const MIN_REYNOLDS: f64 = 1.0e5;
/// Highest Reynolds number covered by the fast table (beyond it Newton is used).
pub const MAX_TABLE_REYNOLDS: f64 = 1.0e11;

/// Schoenherr's line 0.242/√C_f = log₁₀(Re·C_f), solved by Newton's method on
/// x = 1/√C_f, g(x) = 0.242 x + 2 log₁₀ x − log₁₀ Re (monotone increasing in x),
/// started from the ITTC-1957 value. Converges to machine precision in ≤ 6 steps.
pub fn schoenherr_cf_exact(re: f64) -> f64 {
    let re = re.max(MIN_REYNOLDS);
    let l = re.log10();
    let mut x = 1.0 / ittc57_cf(re).sqrt();
    for _ in 0..30 {
        let g = 0.242 * x + 2.0 * x.log10() - l;
        let dg = 0.242 + 2.0 / (x * std::f64::consts::LN_10);
        let step = g / dg;
        x -= step;
        if step.abs() < 1e-14 * x {
            break;
        }
    }
    1.0 / (x * x)
}

/// ITTC-1957 model–ship correlation line, C_f = 0.075/(log₁₀Re − 2)².
pub fn ittc57_cf(re: f64) -> f64 {
    let re = re.max(MIN_REYNOLDS);
    let d = re.log10() - 2.0;
    0.075 / (d * d)
}

struct SchoenherrTable {
    axis: UniformAxis,
    /// 1/√C_f at the nodes of log₁₀ Re.
    inv_sqrt: Vec<f64>,
}

fn table() -> &'static SchoenherrTable {
    static TABLE: OnceLock<SchoenherrTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let axis = UniformAxis::new(MIN_REYNOLDS.log10(), MAX_TABLE_REYNOLDS.log10(), 1201);
        let inv_sqrt = (0..axis.n)
            .map(|i| 1.0 / schoenherr_cf_exact(10f64.powf(axis.node(i))).sqrt())
            .collect();
        SchoenherrTable { axis, inv_sqrt }
    })
}

/// The fast table of [`schoenherr_cf`]: its axis in log₁₀ Re and 1/√C_f at the nodes (for the
/// SIMD kernel's lane version of the same interpolation).
pub(crate) fn schoenherr_table() -> (&'static UniformAxis, &'static [f64]) {
    let t = table();
    (&t.axis, &t.inv_sqrt)
}

/// Schoenherr's C_f, fast: linear interpolation of 1/√C_f in log₁₀ Re on a table built
/// once per process (relative error below 1e-7 against [`schoenherr_cf_exact`]).
#[inline]
pub fn schoenherr_cf(re: f64) -> f64 {
    let re = re.max(MIN_REYNOLDS);
    if re > MAX_TABLE_REYNOLDS || re.is_nan() {
        return schoenherr_cf_exact(re);
    }
    let t = table();
    let (i, f) = t.axis.locate(re.log10());
    let x = t.inv_sqrt[i] + (t.inv_sqrt[i + 1] - t.inv_sqrt[i]) * f;
    1.0 / (x * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Schoenherr (ATTC 1947) line as tabulated in Principles of Naval Architecture
    /// (SNAME 1988, vol. II, table 3) and Harvald, Resistance and Propulsion of Ships.
    const PUBLISHED: [(f64, f64); 5] = [
        (1.0e6, 4.409e-3),
        (1.0e7, 2.934e-3),
        (1.0e8, 2.072e-3),
        (1.0e9, 1.531e-3),
        (1.0e10, 1.170e-3),
    ];

    #[test]
    fn schoenherr_matches_published_values() {
        for (re, cf) in PUBLISHED {
            let got = schoenherr_cf_exact(re);
            assert!((got - cf).abs() < 0.003 * cf, "Re={re:e}: {got:.5e} vs {cf:.4e}");
        }
    }

    #[test]
    fn solution_satisfies_the_implicit_equation() {
        for k in 5..=10 {
            let re = 10f64.powi(k) * 3.7;
            let cf = schoenherr_cf_exact(re);
            let res = 0.242 / cf.sqrt() - (re * cf).log10();
            assert!(res.abs() < 1e-12, "residual {res}");
        }
    }

    #[test]
    fn fast_table_matches_newton() {
        let mut re = 1.1e5;
        while re < 1e11 {
            let a = schoenherr_cf(re);
            let b = schoenherr_cf_exact(re);
            assert!((a - b).abs() < 1e-7 * b, "Re={re:e}");
            re *= 1.37;
        }
    }

    #[test]
    fn ittc_lies_above_schoenherr_at_model_scale_and_meets_it_at_ship_scale() {
        // ITTC 1957 was drawn steeper than Schoenherr at low Re (model scale).
        let r = ittc57_cf(1e6) / schoenherr_cf_exact(1e6);
        assert!(r > 1.03 && r < 1.10, "{r}");
        let r = ittc57_cf(1e9) / schoenherr_cf_exact(1e9);
        assert!((r - 1.0).abs() < 0.02, "{r}");
    }
}
