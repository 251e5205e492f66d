//! The paper's scripted take-off.
//!
//! ```text
//! cargo run --release -p wise-core --example takeoff -- --hydro planing --json [--csv FILE]
//!     [--craft NAME|FILE.toml] [--substeps N]
//! ```

use std::sync::Arc;

use wise_core::scenario::{run_takeoff, ElevatorSchedule, TakeoffSpec};
use wise_core::{Craft, Environment, HydroMethod, Model};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let mut hydro = HydroMethod::Planing;
    let mut json = false;
    let mut csv: Option<String> = None;
    let mut craft = "wise18".to_string();
    let mut substeps = wise_core::scenario::takeoff::DEFAULT_SUBSTEPS;
    let mut schedule = ElevatorSchedule::paper();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or_else(|| format!("{name} needs a value"));
        let a = a.clone();
        match a.as_str() {
            "--hydro" => {
                hydro = value("--hydro")?
                    .parse()
                    .map_err(|e: wise_core::WiseError| e.to_string())?
            }
            "--json" => json = true,
            "--csv" => csv = Some(value("--csv")?),
            "--craft" => craft = value("--craft")?,
            "--substeps" => substeps = value("--substeps")?.parse().map_err(|e| format!("--substeps: {e}"))?,
            "--elevator-initial" => schedule.initial_deg = number(&value(&a)?, &a)?,
            "--rotate-at" => schedule.rotate_at_s = number(&value(&a)?, &a)?,
            "--rotate-to" => schedule.rotate_deg = number(&value(&a)?, &a)?,
            "--rotate-ramp" => schedule.ramp_s = number(&value(&a)?, &a)?,
            "-h" | "--help" => {
                println!(
                    "usage: takeoff [--hydro hydrostatic|planing] [--json] [--csv FILE] [--craft NAME|FILE] [--substeps N]\n\
                     \x20              [--elevator-initial DEG] [--rotate-at S] [--rotate-to DEG] [--rotate-ramp S]"
                );
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    if substeps == 0 {
        return Err("--substeps must be at least 1".into());
    }
    let craft = Arc::new(Craft::load(&craft).map_err(|e| e.to_string())?);
    let model = Model::new(craft, Environment::default(), hydro);
    let spec = TakeoffSpec {
        schedule,
        ..TakeoffSpec::paper(substeps)
    };
    let result = run_takeoff(&model, &spec);
    if let Some(path) = csv {
        std::fs::write(&path, result.to_csv()).map_err(|e| format!("cannot write {path}: {e}"))?;
    }
    let s = &result.summary;
    if json {
        println!("{}", serde_json::to_string(s).map_err(|e| e.to_string())?);
    } else {
        let opt = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.2}"));
        println!("hydro method        {}", s.hydro);
        println!("lift-off time       {} s", opt(s.liftoff_time_s));
        println!("lift-off distance   {} m", opt(s.liftoff_distance_m));
        println!("lift-off speed      {} m/s", opt(s.liftoff_speed_ms));
        println!(
            "pitch range         {:.2} .. {:.2} deg",
            s.min_pitch_deg, s.max_pitch_deg
        );
        println!("max |hydro moment|  {:.0} N m", s.max_abs_hydro_moment_nm);
        println!(
            "hump R/W            {:.3} at C_v = {:.2}",
            s.hump_resistance_over_weight, s.hump_cv
        );
        println!("all finite          {}", s.all_finite);
    }
    Ok(())
}

fn number(text: &str, flag: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{flag} needs a finite number, got `{text}`")),
    }
}
