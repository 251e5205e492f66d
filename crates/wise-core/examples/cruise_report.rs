//! Trim a craft in level flight and print its stability report as JSON.
//!
//! ```text
//! cargo run --release -p wise-core --example cruise_report -- [--craft NAME] [--speed M_S] [--height M]
//! ```

use std::sync::Arc;

use wise_core::report::cruise_report;
use wise_core::{Craft, Environment, HydroMethod, Model};

fn main() {
    let mut craft = "wise18".to_string();
    let (mut speed, mut height) = (40.0, 2.0);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let v = args.next().unwrap_or_default();
        match a.as_str() {
            "--craft" => craft = v,
            "--speed" => speed = v.parse().unwrap_or(f64::NAN),
            "--height" => height = v.parse().unwrap_or(f64::NAN),
            other => {
                eprintln!("unknown argument `{other}`");
                std::process::exit(2);
            }
        }
    }
    let run = || -> wise_core::Result<String> {
        let model = Model::new(
            Arc::new(Craft::load(&craft)?),
            Environment::default(),
            HydroMethod::Planing,
        );
        let r = cruise_report(&model, speed, height)?;
        Ok(serde_json::to_string_pretty(&r).expect("report serialises"))
    };
    match run() {
        Ok(s) => println!("{s}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
