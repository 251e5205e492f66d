//! The state derivative pinned to its reference (`tests/data/derivative_reference.csv`,
//! written by `examples/derivative_reference.rs` before the derivative was restructured for
//! speed): 1200 states over every regime, both hull methods with a closed form of their
//! hydrostatics, nominal and varied craft, still air and a head wind with a gust. Every entry
//! must match to 1e-9 of its size (or absolutely, below 1): a faster derivative gives the
//! same answers.

use std::sync::Arc;

use wise_core::variation::Variation;
use wise_core::weather::Local;
use wise_core::wind::{LogProfile, Z0_CATEGORY_C};
use wise_core::{Controls, Craft, Environment, HydroMethod, Model, StateVector};

const REFERENCE: &str = include_str!("data/derivative_reference.csv");
const TOLERANCE: f64 = 1e-9;

#[test]
fn derivative_matches_the_reference() {
    let craft = Arc::new(Craft::load("wise18").expect("preset"));
    let models: Vec<(HydroMethod, Model)> = [HydroMethod::Planing, HydroMethod::Hydrostatic]
        .into_iter()
        .map(|m| (m, Model::new(craft.clone(), Environment::default(), m)))
        .collect();
    let mut lines = REFERENCE.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let d0 = header.iter().position(|h| *h == "d_x").expect("d_x column");
    let (mut rows, mut worst) = (0, 0.0f64);
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let num: Vec<f64> = cells[2..].iter().map(|c| c.parse().expect("number")).collect();
        let model = &models.iter().find(|(m, _)| m.name() == cells[0]).expect("method").1;
        let s = StateVector::from_column_slice(&num[0..8]);
        let c = Controls::new(num[8], num[9]);
        let var = Variation {
            mass_factor: num[10],
            cg_shift_m: num[11],
            iyy_factor: num[12],
            power_factor: num[13],
            aero_factor: num[14],
            hydro_factor: num[15],
        };
        let profile = LogProfile::new(num[16], Z0_CATEGORY_C).expect("profile");
        let local = if num[16] > 0.0 {
            Local {
                wind: Some((&profile, -1.0)),
                gust: (num[17], num[18]),
                ..Local::CALM
            }
        } else {
            Local::CALM
        };
        let d = model.derivatives_varied(&s, &c, &local, &var);
        for k in 0..8 {
            let want = num[d0 - 2 + k];
            let err = (d[k] - want).abs() / want.abs().max(1.0);
            worst = worst.max(err);
            assert!(
                err <= TOLERANCE,
                "{} {} row {rows}: {} = {} against the reference {want} (error {err:.2e})",
                cells[0],
                cells[1],
                header[d0 + k],
                d[k]
            );
        }
        rows += 1;
    }
    assert_eq!(rows, 1200, "the reference holds 1200 states");
    eprintln!("worst error against the reference: {worst:.2e}");
}
