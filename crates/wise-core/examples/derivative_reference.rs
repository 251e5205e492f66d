//! Writes the derivative reference that `tests/derivative_reference.rs` pins: the state
//! derivative of the `wise18` preset at states spread over every regime (at rest and
//! displacement, the hump, planing, the rotation, flight in and out of ground effect), under
//! random controls, with and without a varied craft and a head wind with a gust, for the
//! `planing` and `hydrostatic` hull methods.
//!
//! ```text
//! cargo run --release -p wise-core --example derivative_reference > crates/wise-core/tests/data/derivative_reference.csv
//! ```
//!
//! Run it only to move the reference on purpose (a change of the physics); a change meant
//! to give the same answers faster must pass the test against the committed file. Values are
//! written in Rust's shortest round-trip form, so the file holds the derivative exactly.

use std::sync::Arc;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::variation::Variation;
use wise_core::weather::Local;
use wise_core::wind::LogProfile;
use wise_core::{Controls, Craft, Environment, HydroMethod, Model};

/// Rows per regime and hull method.
const ROWS: usize = 120;

/// (name, x range, h range m, u range m/s, w range m/s, θ range deg, q range deg/s).
type Regime = (&'static str, [f64; 2], [f64; 2], [f64; 2], [f64; 2], [f64; 2], [f64; 2]);

const REGIMES: [Regime; 5] = [
    (
        "rest",
        [0.0, 10.0],
        [-0.9, -0.2],
        [0.0, 4.0],
        [-0.5, 0.5],
        [-2.0, 6.0],
        [-3.0, 3.0],
    ),
    (
        "hump",
        [10.0, 200.0],
        [-0.8, 0.0],
        [4.0, 14.0],
        [-1.0, 1.0],
        [0.0, 10.0],
        [-5.0, 5.0],
    ),
    (
        "planing",
        [100.0, 400.0],
        [-0.6, 0.6],
        [14.0, 32.0],
        [-1.5, 1.5],
        [-1.0, 9.0],
        [-8.0, 8.0],
    ),
    (
        "rotation",
        [300.0, 500.0],
        [0.0, 1.5],
        [25.0, 40.0],
        [-2.0, 2.0],
        [2.0, 14.0],
        [-10.0, 10.0],
    ),
    (
        "flight",
        [400.0, 2000.0],
        [0.8, 6.0],
        [30.0, 55.0],
        [-3.0, 3.0],
        [-4.0, 10.0],
        [-10.0, 10.0],
    ),
];

fn main() {
    let craft = Arc::new(Craft::load("wise18").expect("preset"));
    let profile = LogProfile::new(6.0, wise_core::wind::Z0_CATEGORY_C).expect("profile");
    let mut rng = ChaCha8Rng::seed_from_u64(20261218);
    let mut draw = |r: [f64; 2]| r[0] + (r[1] - r[0]) * rng.random::<f64>();
    println!("method,regime,x,h,u,w,theta,q,throttle,elevator,c_throttle,c_elevator,mass_factor,cg_shift_m,iyy_factor,power_factor,aero_factor,hydro_factor,wind_w20,gust_u,gust_w,d_x,d_h,d_u,d_w,d_theta,d_q,d_throttle,d_elevator");
    for method in [HydroMethod::Planing, HydroMethod::Hydrostatic] {
        let model = Model::new(craft.clone(), Environment::default(), method);
        for (name, x, h, u, w, th, q) in REGIMES {
            for row in 0..ROWS {
                let s = [
                    draw(x),
                    draw(h),
                    draw(u),
                    draw(w),
                    draw(th).to_radians(),
                    draw(q).to_radians(),
                    draw([0.0, 1.0]),
                    draw([-15.0, 15.0]).to_radians(),
                ];
                let c = Controls::new(draw([0.0, 1.0]), draw([-20.0, 20.0]).to_radians());
                // A third nominal, a third varied, a third varied in wind with a gust.
                let var = if row % 3 == 0 {
                    Variation::NOMINAL
                } else {
                    Variation {
                        mass_factor: draw([0.9, 1.1]),
                        cg_shift_m: draw([-0.1, 0.1]),
                        iyy_factor: draw([0.8, 1.2]),
                        power_factor: draw([0.9, 1.1]),
                        aero_factor: draw([0.9, 1.1]),
                        hydro_factor: draw([0.8, 1.2]),
                    }
                };
                let (w20, gust) = if row % 3 == 2 {
                    (profile.w20, (draw([-3.0, 3.0]), draw([-2.0, 2.0])))
                } else {
                    (0.0, (0.0, 0.0))
                };
                let local = if w20 > 0.0 {
                    Local {
                        wind: Some((&profile, -1.0)),
                        gust,
                        ..Local::CALM
                    }
                } else {
                    Local::CALM
                };
                let d = model.derivatives_varied(&wise_core::StateVector::from(s), &c, &local, &var);
                let v = var.to_array();
                let mut cells: Vec<String> = vec![method.name().to_string(), name.to_string()];
                cells.extend(s.iter().map(|v| v.to_string()));
                cells.push(c.throttle.to_string());
                cells.push(c.elevator.to_string());
                cells.extend(v.iter().map(|v| v.to_string()));
                cells.extend([w20, gust.0, gust.1].iter().map(|v| v.to_string()));
                cells.extend(d.iter().map(|v| v.to_string()));
                println!("{}", cells.join(","));
            }
        }
    }
}
