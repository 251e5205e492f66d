//! Adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, Solving ODEs I, §II.5) with
//! the standard step-size controller: the high-accuracy reference of the step study.

use nalgebra::SVector;

/// Tolerances and limits of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Largest step, s.
    pub max_step: f64,
}

/// What an integration did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dopri5Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

// Nodes c₂…c₅ (1/5, 3/10, 4/5, 8/9) do not appear: the system is autonomous.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

impl Dopri5 {
    /// Tight defaults for reference solutions: rtol 1e-10, atol 1e-10, max step 0.01 s.
    pub fn reference() -> Self {
        Dopri5 {
            rtol: 1e-10,
            atol: 1e-10,
            max_step: 0.01,
        }
    }

    /// Integrate the autonomous system ẏ = f(y) from `y` over a time span `t` (s).
    pub fn integrate<const N: usize>(
        &self,
        f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
        y: &SVector<f64, N>,
        t: f64,
        stats: &mut Dopri5Stats,
    ) -> SVector<f64, N> {
        let mut y = *y;
        let mut done = 0.0;
        let mut h = (t / 10.0).min(self.max_step).max(1e-9);
        let mut k1 = f(&y);
        while done < t {
            if done + h > t {
                h = t - done;
            }
            let k2 = f(&(y + k1 * (h * A21)));
            let k3 = f(&(y + (k1 * A31 + k2 * A32) * h));
            let k4 = f(&(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
            let k5 = f(&(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h));
            let k6 = f(&(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h));
            let y_new = y + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
            let k7 = f(&y_new);
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            let mut err = 0.0;
            for i in 0..N {
                let sc = self.atol + self.rtol * y[i].abs().max(y_new[i].abs());
                err += (e[i] / sc).powi(2);
            }
            let err = (err / N as f64).sqrt();
            if err <= 1.0 || h < 1e-12 {
                done += h;
                y = y_new;
                k1 = k7;
                stats.accepted += 1;
            } else {
                stats.rejected += 1;
            }
            let fac = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            h = (h * fac).min(self.max_step);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_exponential() {
        let f = |y: &SVector<f64, 1>| SVector::<f64, 1>::new(-2.0 * y[0]);
        let mut st = Dopri5Stats::default();
        let y = Dopri5::reference().integrate(f, &SVector::<f64, 1>::new(1.0), 3.0, &mut st);
        assert!((y[0] - (-6f64).exp()).abs() < 1e-11);
        assert!(st.accepted > 0);
    }
}
