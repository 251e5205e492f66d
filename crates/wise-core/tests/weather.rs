//! Waves and wind in the equations of motion, against closed forms.
//!
//! - A craft floating in a wave much longer than its hull follows the surface: heave
//!   amplitude the wave's amplitude a and pitch amplitude its slope k a (the long-wave limit
//!   of every seakeeping theory: the response amplitude operators tend to 1), with both hull
//!   models.
//! - A craft at constant speed in a regular head sea heaves and pitches at the encounter
//!   frequency ω_e = ω + k U (the Doppler shift of the wave's phase at the moving station),
//!   not at the wave's own ω, with both hull models.
//! - A steady wind is the environment's head wind of the same speed; a vertical gust w_g
//!   raises the angle of attack by atan(w_g/V); the discrete gust held over the steps has
//!   the MIL-F-8785C 1-cosine shape along the track.
//! - A sea state 0 and a still wind change no bit of a trajectory; with waves and
//!   turbulence on, trajectories are bit-identical whatever the threads or the batch size,
//!   and a snapshot restores the weather (sea, clock, turbulence) exactly.

mod common;

use std::f64::consts::TAU;

use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::sea::{Heading, Spectrum};
use wise_core::state::{Controls, StateVector, H, STATE_DIM, THETA, U, W, X};
use wise_core::trim::trim;
use wise_core::weather::{Drawn, GustSpec, Local, SeaSpec, WeatherConfig, WindSpec};
use wise_core::{Environment, HydroMethod, Model};

const G: f64 = 9.81;

fn regular(h: f64, t: f64) -> SeaSpec {
    SeaSpec {
        spectrum: Spectrum::Regular,
        sea_state: None,
        hs_m: Some(Drawn::Fixed(h)),
        tp_s: Some(Drawn::Fixed(t)),
        heading: Heading::Head,
        components: 1,
    }
}

fn engine(hydro: HydroMethod, n: usize, threads: usize, weather: Option<WeatherConfig>) -> BatchEngine {
    let mut e = BatchEngine::new(
        common::model(hydro),
        BatchConfig {
            num_craft: n,
            num_threads: Some(threads),
            seed: 11,
            ..BatchConfig::default()
        },
    )
    .expect("valid config");
    e.set_weather(weather).expect("valid weather");
    e
}

/// Run one craft from the static float under constant `controls` for `seconds`, and return
/// its states at every control step.
fn run(
    hydro: HydroMethod,
    weather: WeatherConfig,
    controls: Controls,
    seconds: f64,
) -> (BatchEngine, Vec<StateVector>) {
    let mut e = engine(hydro, 1, 1, Some(weather));
    let rest = e.model().craft.rest_state();
    e.reset_to(rest.as_slice(), None).unwrap();
    let steps = (seconds / e.control_dt()).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        e.step(&[controls]).unwrap();
        out.push(e.states()[0]);
    }
    (e, out)
}

/// Frequency, rad/s, of the largest peak of the periodogram of `x` (sampled every `dt` s,
/// its mean removed) in [lo, hi], by direct summation on a fine grid.
fn peak_frequency(x: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut best = (0.0, lo);
    let n = 4000;
    for j in 0..=n {
        let w = lo + (hi - lo) * j as f64 / n as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            let (s, c) = (w * dt * k as f64).sin_cos();
            re += (v - mean) * c;
            im -= (v - mean) * s;
        }
        let p = re * re + im * im;
        if p > best.0 {
            best = (p, w);
        }
    }
    best.1
}

/// Amplitude of the component of `x` at `w` rad/s (a least-squares sinusoid fit over whole
/// periods, its mean removed).
fn amplitude_at(x: &[f64], dt: f64, w: f64) -> f64 {
    let period = TAU / w / dt;
    let n = ((x.len() as f64 / period).floor() * period) as usize;
    let x = &x[x.len() - n..];
    let mean = x.iter().sum::<f64>() / n as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let (s, c) = (w * dt * k as f64).sin_cos();
        re += (v - mean) * c;
        im += (v - mean) * s;
    }
    2.0 * (re * re + im * im).sqrt() / n as f64
}

#[test]
fn a_floating_craft_follows_a_long_wave() {
    // T = 20 s: λ = g T²/2π = 624 m, 45 hull lengths; wise18's own heave and pitch periods
    // are near 2 s, so the response operators are 1 within (2/20)² = 1 %.
    let (hw, tw) = (0.4, 20.0);
    let (a, w) = (0.5 * hw, TAU / tw);
    let k = w * w / G;
    for hydro in [HydroMethod::Planing, HydroMethod::Strip] {
        let cfg = WeatherConfig {
            sea: Some(regular(hw, tw)),
            wind: None,
        };
        let (e, states) = run(hydro, cfg, Controls::new(0.0, 0.0), 160.0);
        let dt = e.control_dt();
        let tail = &states[states.len() - 2000..]; // the last 100 s: 5 periods
        let heave: Vec<f64> = tail.iter().map(|s| s[H]).collect();
        let pitch: Vec<f64> = tail.iter().map(|s| s[THETA]).collect();
        let ha = amplitude_at(&heave, dt, w);
        let pa = amplitude_at(&pitch, dt, w);
        eprintln!(
            "{hydro:?}: heave {ha:.4} m / a {a}, pitch {pa:.6} rad / ka {:.6}",
            k * a
        );
        assert!(
            (ha / a - 1.0).abs() < 0.05,
            "{hydro:?}: heave amplitude {ha:.4} m against a = {a} m"
        );
        assert!(
            (pa / (k * a) - 1.0).abs() < 0.10,
            "{hydro:?}: pitch amplitude {pa:.5} rad against k a = {:.5} rad",
            k * a
        );
    }
}

#[test]
fn a_craft_in_a_head_sea_responds_at_the_encounter_frequency() {
    // λ = 27.5 m, about twice the hull; taxiing at a steady displacement speed.
    let (hw, tw) = (0.3, 4.2);
    let w = TAU / tw;
    let k = w * w / G;
    for hydro in [HydroMethod::Planing, HydroMethod::Strip] {
        let cfg = WeatherConfig {
            sea: Some(regular(hw, tw)),
            wind: None,
        };
        let (e, states) = run(hydro, cfg, Controls::new(0.12, 0.0), 200.0);
        let dt = e.control_dt();
        let tail = &states[states.len() - 2400..]; // the last 120 s
        let speed = (tail[tail.len() - 1][X] - tail[0][X]) / (dt * (tail.len() - 1) as f64);
        assert!(speed > 2.0, "{hydro:?}: the craft moves ({speed:.2} m/s)");
        let we = w + k * speed;
        for (name, col) in [("heave", H), ("pitch", THETA)] {
            let x: Vec<f64> = tail.iter().map(|s| s[col]).collect();
            let peak = peak_frequency(&x, dt, 0.5, 6.0);
            eprintln!("{hydro:?} {name}: peak {peak:.4} rad/s, ω_e {we:.4}, ω {w:.4}, U {speed:.3} m/s");
            assert!(
                (peak / we - 1.0).abs() < 0.03,
                "{hydro:?} {name}: peak at {peak:.3} rad/s, encounter {we:.3} (wave {w:.3}, U {speed:.2} m/s)"
            );
        }
    }
}

fn flying_state(model: &Model) -> StateVector {
    trim(model, 38.0, 2.0).expect("wise18 trims at 38 m/s, 2 m").state
}

#[test]
fn a_steady_wind_is_the_environments_head_wind_and_a_gust_turns_the_flow() {
    let model = common::model(HydroMethod::Planing);
    let s = flying_state(&model);
    let w20 = 10.0;
    let cfg = WeatherConfig {
        sea: None,
        wind: Some(WindSpec {
            w20_ms: Drawn::Fixed(w20),
            heading: Heading::Head,
            z0_m: 0.0457,
            turbulence: false,
            gust: None,
        }),
    };
    let mut e = engine(HydroMethod::Planing, 1, 1, Some(cfg));
    e.reset_to(s.as_slice(), None).unwrap();
    let f_wind = e.forces()[0];
    let height = model.craft.wing_height(s[H], s[THETA]);
    // MIL-F-8785C's profile at the wing's height, as an environment head wind.
    let u_h = w20 * (height / 0.0457).ln() / (6.096f64 / 0.0457).ln();
    let env = Environment {
        head_wind: u_h,
        ..Environment::default()
    };
    let f_env = Model::new(model.craft.clone(), env, HydroMethod::Planing).forces(&s);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
    assert!(rel(f_wind.airspeed, f_env.airspeed) < 1e-12);
    assert!(rel(f_wind.aero.fz, f_env.aero.fz) < 1e-12 && rel(f_wind.thrust.fx, f_env.thrust.fx) < 1e-12);
    assert!(f_wind.airspeed > model.forces(&s).airspeed + 0.5 * u_h);

    // An up-gust w_g turns the relative wind: Δα = atan(w_g / V) at once.
    let calm = model.forces(&s);
    let wg = 2.0;
    let local = Local {
        gust: (0.0, wg),
        wind: Some((&wise_core::wind::LogProfile { w20: 0.0, z0: 0.0457 }, -1.0)),
        ..Local::CALM
    };
    let gusted = model.forces_in(&s, &local);
    let v = (s[U] * s[U] + s[W] * s[W]).sqrt();
    let want = (wg / v).atan();
    let got = gusted.alpha - calm.alpha;
    assert!(
        (got / want - 1.0).abs() < 0.01,
        "Δα {got:.5} against atan(w_g/V) {want:.5}"
    );
    assert!(gusted.aero.fz < calm.aero.fz, "more lift (F_z is down)");
}

#[test]
fn the_discrete_gust_is_the_one_minus_cosine_along_the_track() {
    let model = common::model(HydroMethod::Planing);
    let s = flying_state(&model);
    let (wm, dm, start) = (3.0, 40.0, 1.0);
    let cfg = WeatherConfig {
        sea: None,
        wind: Some(WindSpec {
            w20_ms: Drawn::Fixed(0.0),
            heading: Heading::Head,
            z0_m: 0.0457,
            turbulence: false,
            gust: Some(GustSpec {
                u_ms: 0.0,
                w_ms: wm,
                length_m: dm,
                start_s: start,
                hold: false,
            }),
        }),
    };
    let mut e = engine(HydroMethod::Planing, 1, 1, Some(cfg));
    e.reset_to(s.as_slice(), None).unwrap();
    let c = wise_core::task::action_to_controls(&model, [0.0, 0.0]);
    let mut entered: Option<f64> = None;
    let mut seen = 0;
    for _ in 0..100 {
        e.step(&[c]).unwrap();
        let wx = &e.weather()[0];
        let x = e.states()[0][X];
        if wx.time() >= start - 1e-12 && entered.is_none() {
            entered = Some(x);
        }
        let (_, w) = wx.gust();
        match entered {
            None => assert_eq!(w, 0.0),
            Some(x0) => {
                let d = x - x0;
                let want = if d < 2.0 * dm {
                    0.5 * wm * (1.0 - (std::f64::consts::PI * d / dm).cos())
                } else {
                    0.0
                };
                assert!((w - want).abs() < 1e-9, "gust {w} at {d:.2} m, want {want}");
                seen += 1;
            }
        }
    }
    assert!(seen > 50);
}

fn rough() -> WeatherConfig {
    WeatherConfig {
        sea: Some(SeaSpec {
            spectrum: Spectrum::Jonswap { gamma: 3.3 },
            sea_state: Some(Drawn::Range([1, 3])),
            hs_m: None,
            tp_s: None,
            heading: Heading::Head,
            components: 32,
        }),
        wind: Some(WindSpec {
            w20_ms: Drawn::Range([0.0, 15.4]),
            heading: Heading::Head,
            z0_m: 0.0457,
            turbulence: true,
            gust: Some(GustSpec {
                u_ms: -2.0,
                w_ms: 1.5,
                length_m: 30.0,
                start_s: 4.0,
                hold: true,
            }),
        }),
    }
}

fn controls(n: usize, k: usize) -> Vec<Controls> {
    (0..n)
        .map(|i| Controls::new(1.0, 0.1 * (((i * 7 + k * 3) % 11) as f64 / 10.0 - 0.5)))
        .collect()
}

#[test]
fn weather_keeps_trajectories_independent_of_threads_and_batch_size() {
    let mut one = engine(HydroMethod::Planing, 1, 1, Some(rough()));
    let mut serial = engine(HydroMethod::Planing, 300, 1, Some(rough()));
    let mut parallel = engine(HydroMethod::Planing, 300, 2, Some(rough()));
    for e in [&mut one, &mut serial, &mut parallel] {
        e.reset_sampled(None).unwrap();
    }
    for k in 0..300 {
        let c = controls(300, k);
        one.step(&c[..1]).unwrap();
        serial.step(&c).unwrap();
        parallel.step(&c).unwrap();
    }
    assert_eq!(serial.states(), parallel.states(), "1 vs 2 threads");
    assert_eq!(serial.weather(), parallel.weather());
    assert_eq!(one.states()[0], serial.states()[0], "N = 1 vs craft 0 of N = 300");
    // The weather differs between craft and changes the motion.
    let seas: Vec<f64> = serial
        .weather()
        .iter()
        .map(|w| w.sea().map_or(0.0, |s| s.variance()))
        .collect();
    assert!(seas.iter().any(|&v| v != seas[0]));
    let mut calm = engine(HydroMethod::Planing, 1, 1, None);
    calm.reset_sampled(None).unwrap();
    for k in 0..300 {
        calm.step(&controls(300, k)[..1]).unwrap();
    }
    assert_ne!(calm.states()[0], one.states()[0]);
    assert!(serial.faulted().iter().all(|f| !f), "no craft failed");
}

#[test]
fn sea_state_zero_and_still_air_change_no_bit() {
    let still = WeatherConfig {
        sea: Some(SeaSpec {
            spectrum: Spectrum::Jonswap { gamma: 3.3 },
            sea_state: Some(Drawn::Fixed(0)),
            hs_m: None,
            tp_s: None,
            heading: Heading::Head,
            components: 64,
        }),
        wind: Some(WindSpec {
            w20_ms: Drawn::Fixed(0.0),
            heading: Heading::Head,
            z0_m: 0.0457,
            turbulence: false,
            gust: None,
        }),
    };
    let mut a = engine(HydroMethod::Planing, 8, 1, None);
    let mut b = engine(HydroMethod::Planing, 8, 1, Some(still));
    // Both on the scalar path: the craft with weather take it, and the SIMD kernel, which takes
    // the calm ones, agrees with it to ~1e-15, not bit for bit (tests/kernel_episodes.rs).
    a.set_kernel(false);
    a.reset_sampled(None).unwrap();
    b.reset_sampled(None).unwrap();
    assert!(!b.weather()[0].is_calm(), "the still wind is modelled");
    for k in 0..400 {
        let c = controls(8, k);
        a.step(&c).unwrap();
        b.step(&c).unwrap();
    }
    assert_eq!(a.states(), b.states());
}

#[test]
fn a_snapshot_restores_the_weather() {
    let mut e = engine(HydroMethod::Planing, 4, 1, Some(rough()));
    e.reset_sampled(None).unwrap();
    for k in 0..40 {
        e.step(&controls(4, k)).unwrap();
    }
    // Through the bytes a snapshot is stored as.
    let id = wise_core::snapshot::engine_identity(&e);
    let bytes = wise_core::snapshot::encode("engine", id, &e.snapshot(None).unwrap()).unwrap();
    let weather = e.weather().to_vec();
    let mut first = Vec::new();
    for k in 0..100 {
        e.step(&controls(4, k)).unwrap();
        first.push(e.states().to_vec());
    }
    let snap: wise_core::batch::EngineSnapshot = wise_core::snapshot::decode(&bytes, "engine", id).unwrap();
    e.restore(&snap, None).unwrap();
    assert_eq!(e.weather(), &weather[..]);
    for (k, want) in first.iter().enumerate() {
        e.step(&controls(4, k)).unwrap();
        assert_eq!(e.states(), &want[..], "step {k} after the restore");
    }
    let mut flat = vec![0.0; 4 * STATE_DIM];
    e.copy_states_to(&mut flat);
    assert!(flat.iter().all(|v| v.is_finite()));
}

#[test]
fn bad_weather_is_refused_with_its_name() {
    let mut e = engine(HydroMethod::Planing, 1, 1, None);
    let mut cfg = rough();
    cfg.sea.as_mut().unwrap().sea_state = Some(Drawn::Range([0, 7]));
    let err = e.set_weather(Some(cfg)).unwrap_err().to_string();
    assert!(err.contains("sea_state"), "{err}");
    let mut cfg = rough();
    cfg.wind.as_mut().unwrap().w20_ms = Drawn::Range([5.0, 1.0]);
    let err = e.set_weather(Some(cfg)).unwrap_err().to_string();
    assert!(err.contains("w20_ms"), "{err}");
    let mut cfg = rough();
    cfg.wind.as_mut().unwrap().gust.as_mut().unwrap().length_m = 0.0;
    let err = e.set_weather(Some(cfg)).unwrap_err().to_string();
    assert!(err.contains("gust.length_m"), "{err}");
    let parsed: Result<WeatherConfig, _> = toml::from_str("[sea]\nsea_state = 2\nswell = 1\n");
    assert!(parsed.unwrap_err().to_string().contains("swell"));
}

#[test]
fn the_default_serial_threshold_follows_the_path_the_craft_take() {
    use wise_core::batch::{SERIAL_BELOW, SERIAL_BELOW_KERNEL};
    // The kernel's craft-steps are cheaper, so the pool pays from more craft.
    const { assert!(SERIAL_BELOW < SERIAL_BELOW_KERNEL) };
    let mut calm = engine(HydroMethod::Planing, 8, 2, None);
    assert!(calm.kernel_isa().is_some());
    assert_eq!(calm.serial_below(), SERIAL_BELOW_KERNEL);
    calm.set_kernel(false);
    assert_eq!(calm.serial_below(), SERIAL_BELOW, "the scalar path");
    let rough = engine(HydroMethod::Planing, 8, 2, Some(rough()));
    assert!(
        rough.kernel_isa().is_some(),
        "on, though craft in waves take the scalar path"
    );
    assert_eq!(rough.serial_below(), SERIAL_BELOW, "craft in weather");
    calm.set_kernel(true);
    calm.set_serial_below(5);
    assert_eq!(calm.serial_below(), 5, "given, whatever the path");
    calm.set_kernel(false);
    assert_eq!(calm.serial_below(), 5);
}
