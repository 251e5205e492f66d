//! Shared helpers of the integration tests.
#![allow(dead_code)]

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
