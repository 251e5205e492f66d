//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod kernel;

use std::sync::Arc;

use wise_core::{Craft, Environment, HydroMethod, Model};

/// The `wise18` preset, loaded once per test binary.
pub fn wise18() -> Arc<Craft> {
    use std::sync::OnceLock;
    static CRAFT: OnceLock<Arc<Craft>> = OnceLock::new();
    CRAFT
        .get_or_init(|| Arc::new(Craft::load("wise18").expect("preset loads")))
        .clone()
}

/// `wise18` in sea-level air over sea water.
pub fn model(hydro: HydroMethod) -> Model {
    Model::new(wise18(), Environment::default(), hydro)
}

/// Composite Simpson over [a, b] with n (even) intervals.
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}
