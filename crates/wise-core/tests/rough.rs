//! Tasks over waves and in wind: what the episode and the observation see of the local surface
//! and air, checked against independent evaluations of the same sea (point elevations and a
//! quadrature over the chord), and the calm tasks left untouched.
//!
//! - The observed hull clearance is the least height of the keel's corners over the surface at
//!   their own stations; the observed wing height is over the sea's mean under the chord, which
//!   a 400-point Simpson quadrature of the point elevation reproduces.
//! - A `[sea]` of sea state 0 and a `[wind]` of 0 m/s without turbulence change no bit of a
//!   calm task's episodes.
//! - A craft floating at rest in a small sea is not judged to be diving: the task judges the
//!   hull against the sea's mean plane under its keel, not the slope at one point (which grows
//!   with the spectrum's tail).
//! - A trimmed start in wind keeps its trim airspeed: its ground speed is lower by the mean
//!   head wind at the wing; an airspeed target charges the airspeed's error.

mod common;

use wise_core::batch::BatchConfig;
use wise_core::sea::{Heading, Sea, SeaConfig, Spectrum};
use wise_core::state::{earth_velocity, StateVector, H, THETA, X};
use wise_core::task::observation::{observe_in, OBS_NAMES, OBS_SCALES};
use wise_core::task::{AutoReset, TaskBatch, TaskConfig};
use wise_core::weather::{wing_mid_chord, Drawn, Local, SeaSpec, WindSpec};
use wise_core::HydroMethod;

fn entry(name: &str) -> usize {
    OBS_NAMES.iter().position(|n| *n == name).expect("an observation entry")
}

fn batch(cfg: TaskConfig, n: usize) -> TaskBatch {
    let config = BatchConfig {
        num_craft: n,
        num_threads: Some(1),
        seed: 5,
        ..BatchConfig::default()
    };
    TaskBatch::new(common::model(HydroMethod::Planing), cfg, config, AutoReset::Disabled).expect("a valid task")
}

#[test]
fn the_observation_sees_the_surface_under_the_hull_and_the_mean_under_the_chord() {
    let model = common::model(HydroMethod::Planing);
    let craft = &model.craft;
    let sea = Sea::new(
        &SeaConfig {
            spectrum: Spectrum::Jonswap { gamma: 3.3 },
            hs: 1.0,
            tp: 4.0,
            heading: Heading::Head,
            components: 24,
            gravity: 9.81,
        },
        &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(2),
    )
    .expect("a sea");
    let chord = craft.chord();
    let factors = sea.segment_factors(chord);
    for (k, (h, theta, t)) in [(1.2, 0.03, 0.0), (2.0, -0.02, 3.7), (0.4, 0.06, 11.1)]
        .into_iter()
        .enumerate()
    {
        let mut s = StateVector::zeros();
        s[X] = 17.0 * k as f64;
        s[H] = h;
        s[THETA] = theta;
        let local = Local {
            sea: Some(&sea),
            chord_factors: &factors,
            hull_factors: &[],
            t,
            wind: None,
            gust: (0.0, 0.0),
        };
        let o = observe_in(&model, &s, &local, 2.0, 0.0);
        let (st, ct) = theta.sin_cos();
        // Independently: each keel corner's Earth position against the point elevation there.
        let clearance = craft
            .keel_corners
            .iter()
            .map(|&(x, z)| {
                let (xe, ze) = (s[X] + x * ct + z * st, h + x * st - z * ct);
                ze - sea.elevation(xe, t)
            })
            .fold(f64::INFINITY, f64::min);
        let got = o[entry("hull_clearance")] * OBS_SCALES[entry("hull_clearance")];
        assert!((got - clearance).abs() < 1e-6, "clearance {got} against {clearance}");
        // The chord mean by quadrature of the point elevation, level, about the mid-chord.
        let (xm, zm) = wing_mid_chord(craft);
        let xc = s[X] + xm * ct + zm * st;
        let mean = common::simpson(|x| sea.elevation(x, t), xc - 0.5 * chord, xc + 0.5 * chord, 400) / chord;
        let wing = craft.wing_height_sc(h, st, ct) - mean;
        let got = o[entry("wing_height_over_chord")] * OBS_SCALES[entry("wing_height_over_chord")] * chord;
        assert!((got - wing).abs() < 1e-6, "wing height {got} against {wing}");
    }
}

#[test]
fn a_calm_sea_and_still_air_in_a_task_file_change_no_bit() {
    let plain = TaskConfig::load("takeoff_v1").unwrap();
    let mut calm = plain.clone();
    calm.sea = Some(SeaSpec::at_sea_state(None, Drawn::Fixed(0)));
    calm.wind = Some(WindSpec {
        turbulence: false,
        ..WindSpec::at_w20(None, Drawn::Fixed(0.0))
    });
    let (mut a, mut b) = (batch(plain, 4), batch(calm, 4));
    // Both on the scalar path: the craft with a sea (even a flat one) take it, and the SIMD
    // kernel, which takes the plain ones, agrees with it to ~1e-15, not bit for bit
    // (tests/kernel_episodes.rs).
    a.set_kernel(false);
    a.reset(None, None).unwrap();
    b.reset(None, None).unwrap();
    let actions: Vec<[f64; 2]> = (0..4).map(|i| [1.0, -0.2 + 0.1 * i as f64]).collect();
    for _ in 0..400 {
        a.step(&actions).unwrap();
        b.step(&actions).unwrap();
        for (x, y) in a.outputs().zip(b.outputs()) {
            // Every field, NaN summaries of running episodes included ({:?} of f64 is exact).
            assert_eq!(format!("{x:?}"), format!("{y:?}"));
        }
    }
}

#[test]
fn a_craft_at_rest_in_a_small_sea_floats_on_and_the_rough_takeoff_starts_in_its_sea() {
    let cfg = TaskConfig::load("takeoff_rough").unwrap();
    assert_eq!(cfg.sea.and_then(|s| s.sea_state), Some(Drawn::Range([0, 3])));
    for code in [1, 2] {
        let mut c = cfg.clone();
        c.sea = Some(SeaSpec::at_sea_state(cfg.sea, Drawn::Fixed(code)));
        c.wind = None;
        let mut b = batch(c, 16);
        b.reset(None, None).unwrap();
        // Every craft in its own sea.
        let hs: Vec<f64> = b
            .engine()
            .weather()
            .iter()
            .map(|w| 4.0 * w.sea().expect("a sea").variance().sqrt())
            .collect();
        assert!(hs.iter().all(|&h| h > 0.0));
        // Idling at rest for 10 s: nothing ends.
        let idle = vec![[-1.0, 0.0]; 16];
        for _ in 0..200 {
            b.step(&idle).unwrap();
            for o in b.outputs() {
                assert!(!o.terminated, "sea state {code}: ended with reason {}", o.reason);
            }
        }
    }
}

#[test]
fn a_trimmed_start_in_wind_keeps_its_airspeed_and_an_air_target_charges_the_airspeed() {
    let mut cfg = TaskConfig::load("ground_effect_rough").unwrap();
    cfg.sea = None;
    cfg.sensors = None; // the exact airspeed
    let w20 = 7.7;
    cfg.wind = Some(WindSpec {
        turbulence: false,
        ..WindSpec::at_w20(None, Drawn::Fixed(w20))
    });
    let speeds = cfg.start.speed_range_ms.unwrap();
    let mut b = batch(cfg.clone(), 8);
    b.reset(None, None).unwrap();
    let model = b.model().clone();
    for (i, o) in b.outputs().enumerate() {
        let s = b.states()[i];
        let airspeed = o.obs[entry("airspeed")] * OBS_SCALES[entry("airspeed")];
        assert!(
            airspeed >= speeds[0] - 1e-6 && airspeed <= speeds[1] + 1e-6,
            "airspeed {airspeed} outside the trimmed start's {speeds:?}"
        );
        // Over the ground: slower by the log-profile head wind at the wing's height.
        let wing = model.craft.wing_height(s[H], s[THETA]);
        let wind = w20 * (wing / 0.0457).ln() / (6.096_f64 / 0.0457).ln();
        let ground = earth_velocity(&s).0;
        assert!(
            (airspeed - ground - wind).abs() < 0.05 * wind,
            "airspeed {airspeed}, ground speed {ground}, wind {wind}"
        );
    }
    // The speed error is the airspeed's: a craft trimmed at the target airspeed pays almost none.
    assert_eq!(cfg.target.speed_reference, wise_core::task::config::SpeedReference::Air);
    let mut at_target = cfg.clone();
    at_target.start.speed_range_ms = Some([cfg.target.speed_ms; 2]);
    let mut b = batch(at_target, 2);
    b.reset(None, None).unwrap();
    let hold: Vec<[f64; 2]> = b.outputs().map(|_| [0.0, 0.0]).collect();
    b.step(&hold).unwrap();
    let speed_term = wise_core::task::TERM_NAMES
        .iter()
        .position(|n| *n == "speed_error")
        .unwrap();
    for o in b.outputs() {
        let p = cfg.rewards.speed_error.unwrap();
        // Under (0.5 m/s / scale)^2 of its weight per second, at 20 Hz.
        let bound = p.weight * 0.05 * (0.5 / p.scale).powi(2);
        assert!(-o.terms[speed_term] < bound, "{} against {bound}", -o.terms[speed_term]);
    }
}

#[test]
fn a_bad_sea_or_wind_in_a_task_file_names_its_field() {
    let text = include_str!("../tasks/ground_effect_rough.toml");
    for (from, to, field) in [
        ("sea_state = [0, 3]", "sea_state = [0, 9]", "sea_state"),
        ("w20_ms = [0.0, 7.7]", "w20_ms = [-1.0, 7.7]", "w20_ms"),
        ("components = 32", "components = 0", "components"),
        ("turbulence = true", "turbulence = true\nshear = 1", "shear"),
    ] {
        assert!(text.contains(from), "{from}");
        let e = TaskConfig::from_toml_str(&text.replace(from, to), "t").unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
}

// -- sensors --------------------------------------------------------------------------------

fn with_sensors(text: &str) -> TaskConfig {
    let base = include_str!("../tasks/ground_effect.toml");
    TaskConfig::from_toml_str(&format!("{base}\n[sensors]\n{text}\n"), "t").expect("a valid task")
}

/// Run `cfg` and the exact `ground_effect` side by side on the same seeds under the same
/// actions; return both observation records, (steps + 1) × n rows each.
fn observed(cfg: TaskConfig, n: usize, steps: usize) -> (Vec<[f64; 14]>, Vec<[f64; 14]>) {
    let exact = TaskConfig::load("ground_effect").unwrap();
    let (mut a, mut b) = (batch(cfg, n), batch(exact, n));
    a.reset(None, None).unwrap();
    b.reset(None, None).unwrap();
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    ra.extend(a.outputs().map(|o| o.obs));
    rb.extend(b.outputs().map(|o| o.obs));
    for k in 0..steps {
        let act: Vec<[f64; 2]> = (0..n).map(|i| [0.1, 0.05 * ((k + i) as f64 / 7.0).sin()]).collect();
        a.step(&act).unwrap();
        b.step(&act).unwrap();
        ra.extend(a.outputs().map(|o| o.obs));
        rb.extend(b.outputs().map(|o| o.obs));
    }
    (ra, rb)
}

#[test]
fn a_latency_delays_the_sensed_entries_by_whole_steps_and_nothing_else() {
    let (n, steps, lag) = (3, 60, 3);
    let (got, exact) = observed(with_sensors(&format!("latency_steps = {lag}")), n, steps);
    let (h, target, err, tf) = (
        entry("height"),
        entry("target_height"),
        entry("height_error"),
        entry("time_fraction"),
    );
    for k in 0..=steps {
        for i in 0..n {
            let (g, now) = (got[k * n + i], exact[k * n + i]);
            // The sensed entries are those of max(k - lag, 0) (the start fills the line).
            let then = exact[k.saturating_sub(lag) * n + i];
            assert_eq!(g[..11], then[..11], "step {k}, craft {i}");
            assert_eq!(
                (g[target], g[tf]),
                (now[target], now[tf]),
                "the task's own entries are current"
            );
            let expected =
                ((g[h] * OBS_SCALES[h] - now[target] * OBS_SCALES[target]) / OBS_SCALES[err]).clamp(-10.0, 10.0);
            assert!((g[err] - expected).abs() < 1e-12, "height error from the sensed height");
        }
    }
}

#[test]
fn sensor_noise_is_white_with_the_stated_deviation_on_its_entries_only() {
    let sigma = 0.004; // rad on theta
    let (n, steps) = (32, 100);
    let (got, exact) = observed(with_sensors(&format!("noise = {{ theta = {sigma} }}")), n, steps);
    let th = entry("theta");
    let d: Vec<f64> = got
        .iter()
        .zip(&exact)
        .map(|(g, e)| (g[th] - e[th]) * OBS_SCALES[th])
        .collect();
    for (g, e) in got.iter().zip(&exact) {
        for j in (0..14).filter(|&j| j != th) {
            assert_eq!(g[j], e[j], "entry {} is exact", OBS_NAMES[j]);
        }
    }
    let m = d.len() as f64;
    let mean = d.iter().sum::<f64>() / m;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0);
    // 3232 draws: the mean within 4 standard errors, the deviation within 5 %.
    assert!(mean.abs() < 4.0 * sigma / m.sqrt(), "mean {mean}");
    assert!(
        (var.sqrt() / sigma - 1.0).abs() < 0.05,
        "deviation {} against {sigma}",
        var.sqrt()
    );
    // White: the lag-1 correlation of one craft's record is small.
    let one: Vec<f64> = (0..=steps).map(|k| d[k * n]).collect();
    let c1 = one.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (one.len() as f64 - 1.0) / var;
    assert!(c1.abs() < 0.3, "lag-1 correlation {c1}");
}

#[test]
fn bad_sensors_are_refused_naming_the_field() {
    let base = include_str!("../tasks/ground_effect.toml");
    for (text, field) in [
        ("noise = { target_height = 0.1 }", "sensors.noise.target_height"),
        ("noise = { altitude = 0.1 }", "sensors.noise.altitude"),
        ("noise = { height = -0.1 }", "sensors.noise.height"),
        ("latency_steps = 21", "sensors.latency_steps"),
        ("delay = 1", "delay"),
    ] {
        let e = TaskConfig::from_toml_str(&format!("{base}\n[sensors]\n{text}\n"), "t").unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
}
