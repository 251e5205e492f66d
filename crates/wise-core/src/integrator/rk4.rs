//! The classical fourth-order Runge–Kutta step. Allocation-free: the stages live on the
//! stack.

use nalgebra::SVector;

/// One RK4 step of `dt` from `y` for the autonomous system ẏ = f(y).
#[inline]
pub fn rk4_step<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    y: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let k1 = f(y);
    let k2 = f(&(y + k1 * (0.5 * dt)));
    let k3 = f(&(y + k2 * (0.5 * dt)));
    let k4 = f(&(y + k3 * dt));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_four_on_an_oscillator() {
        // ẍ = −x: error at t = 1 falls 16-fold when dt halves.
        let f = |y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let err = |n: usize| {
            let dt = 1.0 / n as f64;
            let mut y = SVector::<f64, 2>::new(1.0, 0.0);
            for _ in 0..n {
                y = rk4_step(f, &y, dt);
            }
            (y[0] - 1f64.cos()).abs()
        };
        let r = err(10) / err(20);
        assert!((r - 16.0).abs() < 1.5, "ratio {r}");
    }
}
