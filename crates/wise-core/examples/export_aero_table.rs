//! Sample the analytic aerodynamics of `wise18` onto the grid of the table model and write
//! `crates/wise-core/craft/wise18_aero.csv` (the data of the `wise18-table` preset).
//!
//! ```text
//! cargo run -p wise-core --example export_aero_table
//! ```

use wise_core::aero::AnalyticAero;
use wise_core::CraftConfig;

fn main() {
    let text = include_str!("../craft/wise18.toml");
    let cfg = CraftConfig::from_toml_str(text, "wise18").expect("preset is valid");
    let aero = AnalyticAero::new(&cfg.wing, &cfg.tail);
    let alphas: Vec<f64> = (-20..=40).map(|a| a as f64).collect();
    let heights = [
        0.02, 0.05, 0.08, 0.1, 0.125, 0.15, 0.175, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0,
    ];
    let elevators: Vec<f64> = (-25..=20).step_by(5).map(|e| e as f64).collect();
    let csv = aero.to_csv(&alphas, &heights, &elevators);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/craft/wise18_aero.csv");
    std::fs::write(path, csv).expect("write the table");
    println!("wrote {path}");
}
