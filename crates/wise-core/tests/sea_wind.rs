//! Waves and wind against closed forms and independent computations.
//!
//! Sea: the Pierson–Moskowitz band energy against its cumulative in closed form; JONSWAP's
//! m₀ = H_s²/16 by an independent quadrature of the formula written out here; the spectral
//! peak at ω_p; a regular wave's dispersion k = ω²/g, its phase speed and direction, its
//! circular orbits of radius a e^{kz}; the irregular kinematics against finite differences
//! (slope, kinematic surface condition, continuity, irrotationality); a long record's mean,
//! variance and H_s; the documented order of the random draws; the jitter that keeps the
//! record from repeating; the WMO sea states; bad arguments named.
//!
//! Wind: the Dryden spectra integrate to σ²; the exact transition and noise covariance
//! against Van Loan's matrix-exponential construction (nalgebra's Padé `exp`); the filter's
//! autocovariance against the closed-form Dryden autocorrelations; long-record variances
//! and correlations; MIL-F-8785C's scales at 1000 ft; the log profile at 20 ft; the 1-cosine
//! gust's peak and length; bad arguments named.

mod common;

use std::f64::consts::{PI, TAU};

use nalgebra::Matrix4;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::batch::craft_rng;
use wise_core::sea::{self, Heading, Sea, SeaConfig, Spectrum, BAND};
use wise_core::wind::{self, Dryden, DrydenScales, LogProfile, OneMinusCosine, Severity, FOOT, H20, KNOT};
use wise_core::WiseError;

const G: f64 = 9.81;

/// The argument an error names.
fn named(e: WiseError) -> String {
    match e {
        WiseError::InvalidArgument { argument, .. } => argument,
        other => panic!("expected an invalid-argument error, got {other:?}"),
    }
}

fn config(spectrum: Spectrum, hs: f64, tp: f64) -> SeaConfig {
    SeaConfig {
        spectrum,
        hs,
        tp,
        heading: Heading::Head,
        components: 64,
        gravity: G,
    }
}

/// DNV-RP-C205 §3.5.5, written out again here.
fn pm_by_hand(w: f64, hs: f64, wp: f64) -> f64 {
    5.0 / 16.0 * hs.powi(2) * wp.powi(4) * w.powi(-5) * (-1.25 * (wp / w).powi(4)).exp()
}

fn jonswap_by_hand(w: f64, hs: f64, wp: f64, gamma: f64) -> f64 {
    let sigma = if w <= wp { 0.07 } else { 0.09 };
    (1.0 - 0.287 * gamma.ln())
        * pm_by_hand(w, hs, wp)
        * gamma.powf((-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp())
}

#[test]
fn pierson_moskowitz_band_energy_is_the_closed_form() {
    let (hs, tp) = (1.5, 6.0);
    let sea = Sea::new(&config(Spectrum::PiersonMoskowitz, hs, tp), &mut craft_rng(1, 0)).unwrap();
    // Cumulative of S_PM: (H_s²/16) exp(−(5/4)(ω_p/ω)⁴).
    let cdf = |r: f64| hs * hs / 16.0 * (-1.25 / r.powi(4)).exp();
    let band = cdf(BAND.1) - cdf(BAND.0);
    let m0 = sea.variance();
    assert!((m0 / band - 1.0).abs() < 1e-6, "m0 {m0} vs band {band}");
    // The band holds 99.5 % of the whole spectrum.
    assert!(
        (band / (hs * hs / 16.0) - 0.99513).abs() < 1e-4,
        "{}",
        band / (hs * hs / 16.0)
    );
}

#[test]
fn spectra_are_the_published_formulas_and_jonswap_keeps_m0() {
    let (hs, tp) = (2.0, 7.0);
    let wp = TAU / tp;
    for gamma in [1.0, 2.0, 3.3, 5.0, 7.0] {
        for i in 1..400 {
            let w = 0.01 * i as f64 * wp;
            let ours = sea::jonswap(w, hs, wp, gamma);
            let hand = jonswap_by_hand(w, hs, wp, gamma);
            assert!((ours - hand).abs() <= 1e-12 * hand.abs().max(1e-300), "γ {gamma} ω {w}");
        }
        // The whole spectrum, by Simpson on a fine grid: m₀ = H_s²/16 within 2 %.
        let m0 = common::simpson(|w| jonswap_by_hand(w, hs, wp, gamma), 0.2 * wp, 30.0 * wp, 200_000);
        let ratio = m0 / (hs * hs / 16.0);
        assert!((ratio - 1.0).abs() < 0.02, "γ {gamma}: m0 ratio {ratio}");
        // A realisation carries the band's energy exactly.
        let sea = Sea::new(&config(Spectrum::Jonswap { gamma }, hs, tp), &mut craft_rng(2, 0)).unwrap();
        let band = common::simpson(|w| jonswap_by_hand(w, hs, wp, gamma), BAND.0 * wp, BAND.1 * wp, 200_000);
        assert!((sea.variance() / band - 1.0).abs() < 1e-5, "γ {gamma}");
        println!("gamma {gamma}: m0/(Hs²/16) = {ratio:.4}, band share {:.4}", band / m0);
    }
    // γ = 1 is Pierson–Moskowitz.
    for i in 1..100 {
        let w = 0.05 * i as f64 * wp;
        assert!((sea::jonswap(w, hs, wp, 1.0) - sea::pierson_moskowitz(w, hs, wp)).abs() < 1e-15);
    }
}

#[test]
fn spectra_peak_at_the_peak_frequency() {
    let (hs, tp) = (1.0, 5.0);
    let wp = TAU / tp;
    for spectrum in [Spectrum::PiersonMoskowitz, Spectrum::Jonswap { gamma: 3.3 }] {
        let c = config(spectrum, hs, tp);
        let (mut best, mut at) = (0.0, 0.0);
        for i in 1..=40_000 {
            let w = wp * (0.5 + i as f64 * 1e-4);
            let s = c.spectral_density(w);
            if s > best {
                (best, at) = (s, w);
            }
        }
        assert!((at / wp - 1.0).abs() < 2e-4, "{spectrum:?}: peak at {at} vs {wp}");
    }
}

#[test]
fn a_regular_wave_obeys_linear_deep_water_theory() {
    let (h, t) = (0.8, 4.0);
    for heading in [Heading::Head, Heading::Following] {
        let c = SeaConfig {
            heading,
            ..config(Spectrum::Regular, h, t)
        };
        let sea = Sea::new(&c, &mut craft_rng(3, 0)).unwrap();
        let [comp] = sea.components() else {
            panic!("one component")
        };
        let omega = TAU / t;
        assert_eq!(comp.omega, omega);
        assert!((comp.k - omega * omega / G).abs() < 1e-15, "k = ω²/g");
        assert_eq!(comp.amplitude, h / 2.0);
        assert!((sea.variance() - h * h / 8.0).abs() < 1e-15);
        // Crest to trough = H.
        let (mut top, mut bottom) = (f64::MIN, f64::MAX);
        for i in 0..10_000 {
            let e = sea.elevation(0.0, i as f64 * t / 10_000.0);
            top = top.max(e);
            bottom = bottom.min(e);
        }
        assert!((top - bottom - h).abs() < 1e-6, "height {}", top - bottom);
        // The pattern moves at the phase speed g/ω in the heading's direction.
        let c_phase = heading.sign() * G / omega;
        assert_eq!(sea.phase_speed(omega), Some(c_phase));
        for (x, time) in [(0.0, 0.0), (3.0, 1.3), (-7.5, 11.0)] {
            let dt = 0.37;
            let later = sea.elevation(x + c_phase * dt, time + dt);
            assert!((later - sea.elevation(x, time)).abs() < 1e-12);
            // ...and not the other way.
            let wrong = sea.elevation(x - c_phase * dt, time + dt);
            assert!((wrong - sea.elevation(x, time)).abs() > 1e-3);
        }
        // Circular orbits of radius a e^{kz}: |(u, w)| = a ω e^{kz} at every phase.
        for z in [0.0, -0.5, -1.0, -3.0, -10.0] {
            for i in 0..50 {
                let (u, w) = sea.orbital_velocity(1.7, z, i as f64 * 0.13);
                let speed = (u * u + w * w).sqrt();
                let expected = comp.amplitude * omega * (comp.k * z).exp();
                assert!((speed / expected - 1.0).abs() < 1e-12, "z {z}");
            }
        }
        // Under a crest the water moves with the wave.
        let t_crest = comp.phase / omega; // θ = 0 at x = 0
        let (u, w) = sea.orbital_velocity(0.0, 0.0, t_crest);
        assert!((u - heading.sign() * comp.amplitude * omega).abs() < 1e-12 && w.abs() < 1e-12);
    }
}

/// Central difference.
fn diff(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

#[test]
fn irregular_kinematics_satisfy_the_linear_boundary_value_problem() {
    for heading in [Heading::Head, Heading::Following] {
        let c = SeaConfig {
            heading,
            ..config(Spectrum::Jonswap { gamma: 3.3 }, 1.2, 5.0)
        };
        let sea = Sea::new(&c, &mut craft_rng(4, 0)).unwrap();
        let h = 1e-4;
        for (x, t) in [(0.0, 0.0), (12.3, 4.5), (-40.0, 100.0), (250.0, 3600.0)] {
            let slope = diff(|x| sea.elevation(x, t), x, h);
            assert!((sea.slope(x, t) - slope).abs() < 1e-6, "slope");
            let (eta, s) = sea.surface(x, t);
            assert!((eta - sea.elevation(x, t)).abs() < 1e-12 && (s - sea.slope(x, t)).abs() < 1e-12);
            // Kinematic surface condition (linearised): ∂η/∂t = w at z = 0.
            let deta_dt = diff(|t| sea.elevation(x, t), t, h);
            assert!((sea.orbital_velocity(x, 0.0, t).1 - deta_dt).abs() < 1e-6, "kinematic");
            for z in [-0.3, -1.0, -4.0] {
                let u = |x: f64, z: f64| sea.orbital_velocity(x, z, t).0;
                let w = |x: f64, z: f64| sea.orbital_velocity(x, z, t).1;
                // Continuity ∂u/∂x + ∂w/∂z = 0 and irrotationality ∂u/∂z = ∂w/∂x.
                let div = diff(|x| u(x, z), x, h) + diff(|z| w(x, z), z, h);
                let curl = diff(|z| u(x, z), z, h) - diff(|x| w(x, z), x, h);
                assert!(div.abs() < 1e-6 && curl.abs() < 1e-6, "div {div} curl {curl}");
            }
            // Above the mean level the velocity at z = 0 is held.
            assert_eq!(sea.orbital_velocity(x, 0.4, t), sea.orbital_velocity(x, 0.0, t));
        }
    }
}

#[test]
fn a_long_record_has_zero_mean_variance_m0_and_the_target_hs() {
    for (spectrum, seed) in [(Spectrum::Jonswap { gamma: 3.3 }, 5), (Spectrum::PiersonMoskowitz, 6)] {
        let (hs, tp) = (1.0, 5.0);
        let sea = Sea::new(&config(spectrum, hs, tp), &mut craft_rng(seed, 0)).unwrap();
        let (n, dt) = (1 << 18, 0.1);
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let e = sea.elevation(0.0, i as f64 * dt);
            s1 += e;
            s2 += e * e;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        let m0 = sea.variance();
        let hs_record = 4.0 * var.sqrt();
        println!(
            "{spectrum:?}: mean {mean:.2e} m, var/m0 {:.4}, Hs {hs_record:.4} m",
            var / m0
        );
        assert!(mean.abs() < 0.01 * m0.sqrt(), "mean {mean}");
        assert!((var / m0 - 1.0).abs() < 0.03, "var {var} m0 {m0}");
        assert!((hs_record / hs - 1.0).abs() < 0.05, "Hs {hs_record}");
    }
}

#[test]
fn the_draws_follow_the_documented_order_and_seeds_repeat() {
    let c = config(Spectrum::Jonswap { gamma: 3.3 }, 1.0, 5.0);
    let a = Sea::new(&c, &mut craft_rng(7, 0)).unwrap();
    let b = Sea::new(&c, &mut craft_rng(7, 0)).unwrap();
    assert_eq!(a, b, "same seed, same sea, bit for bit");
    let other = Sea::new(&c, &mut craft_rng(8, 0)).unwrap();
    assert!(a
        .components()
        .iter()
        .zip(other.components())
        .all(|(p, q)| p.phase != q.phase));
    // Each bin: jitter, then phase.
    let mut rng = craft_rng(7, 0);
    let wp = TAU / 5.0;
    let dw = (BAND.1 - BAND.0) * wp / 64.0;
    for (i, comp) in a.components().iter().enumerate() {
        let jitter: f64 = rng.random();
        let phase: f64 = rng.random();
        let omega = BAND.0 * wp + (i as f64 + jitter) * dw;
        assert!((comp.omega - omega).abs() < 1e-12, "bin {i}");
        assert_eq!(comp.phase, TAU * phase);
    }
}

#[test]
fn jittered_frequencies_keep_the_record_from_repeating() {
    let c = config(Spectrum::PiersonMoskowitz, 1.0, 5.0);
    let sea = Sea::new(&c, &mut craft_rng(9, 0)).unwrap();
    let wp = TAU / 5.0;
    let dw = (BAND.1 - BAND.0) * wp / 64.0;
    let period = TAU / dw; // an unjittered grid repeats after this
                           // The same amplitudes and phases on an equally spaced grid ω_i = (k₀ + i) Δω, which
                           // repeats exactly after 2π/Δω.
    let k0 = (BAND.0 * wp / dw).round();
    let grid = |t: f64| -> f64 {
        sea.components()
            .iter()
            .enumerate()
            .map(|(i, c)| c.amplitude * (-(k0 + i as f64) * dw * t + c.phase).cos())
            .sum()
    };
    let correlation = |f: &dyn Fn(f64) -> f64, lag: f64| {
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for i in 0..20_000 {
            let t = i as f64 * 0.05;
            let (x, y) = (f(t), f(t + lag));
            sxy += x * y;
            sxx += x * x;
            syy += y * y;
        }
        sxy / (sxx * syy).sqrt()
    };
    let jittered = correlation(&|t| sea.elevation(0.0, t), period);
    let gridded = correlation(&grid, period);
    println!("correlation after 2π/Δω: jittered {jittered:.3}, grid {gridded:.6}");
    assert!(gridded > 0.999_999, "the grid repeats ({gridded})");
    assert!(jittered.abs() < 0.5, "the jittered record does not ({jittered})");
}

#[test]
fn wmo_sea_states_are_their_published_bands_with_fully_developed_periods() {
    let bands = [(0.0, 0.0), (0.0, 0.1), (0.1, 0.5), (0.5, 1.25), (1.25, 2.5), (2.5, 4.0)];
    for (code, band) in bands.iter().enumerate() {
        assert_eq!(sea::sea_state_range(code as u32).unwrap(), *band);
    }
    assert!(sea::sea_state(0, G).unwrap().is_none());
    for code in 1..=5 {
        let (hs, tp) = sea::sea_state(code, G).unwrap().unwrap();
        let (lo, hi) = bands[code as usize];
        assert!(lo < hs && hs < hi);
        // DNV-RP-C205 §3.5.5.5: PM for T_p/√H_s ≥ 5: the fully developed sea sits on it.
        let r = tp / hs.sqrt();
        assert!((r - 5.0).abs() < 0.01, "code {code}: Tp/√Hs = {r}");
        let s = Sea::from_sea_state(
            code,
            Spectrum::PiersonMoskowitz,
            Heading::Head,
            64,
            G,
            &mut craft_rng(1, 0),
        )
        .unwrap();
        let hs_real = 4.0 * s.variance().sqrt();
        assert!((hs_real / hs - 1.0).abs() < 0.003, "code {code}: Hs {hs_real} vs {hs}");
    }
    let calm = Sea::from_sea_state(
        0,
        Spectrum::PiersonMoskowitz,
        Heading::Head,
        64,
        G,
        &mut craft_rng(1, 0),
    )
    .unwrap();
    assert_eq!(
        (calm.elevation(3.0, 4.0), calm.orbital_velocity(1.0, -1.0, 2.0)),
        (0.0, (0.0, 0.0))
    );
    assert_eq!(named(sea::sea_state(6, G).unwrap_err()), "code");
}

#[test]
fn the_sine_and_cosine_of_the_evaluations_match_the_platforms() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut worst: f64 = 0.0;
    let mut check = |theta: f64| {
        let (s, c) = sea::sin_cos(theta);
        let err = (s - theta.sin()).abs().max((c - theta.cos()).abs());
        worst = worst.max(err);
    };
    for _ in 0..200_000 {
        check(rng.random_range(-10.0..10.0));
        check(rng.random_range(-1.6e6..1.6e6));
    }
    // Near the quadrant boundaries, where the reduction cancels most.
    for n in -2000..2000 {
        let b = n as f64 * std::f64::consts::FRAC_PI_2;
        for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
            check(b + d);
            check(b * 997.0 + d);
        }
    }
    for x in [0.0, 1e-300, -1e-20, 1e-8, std::f64::consts::FRAC_PI_4, 3.0e6, -1e9] {
        check(x);
    }
    println!("largest difference from the platform's sin and cos: {worst:.2e}");
    assert!(worst < 4e-16, "{worst}");
}

#[test]
fn bad_sea_arguments_are_named() {
    let good = config(Spectrum::Jonswap { gamma: 3.3 }, 1.0, 5.0);
    let cases: [(SeaConfig, &str); 11] = [
        (SeaConfig { hs: 0.0, ..good }, "hs"),
        (SeaConfig { hs: -1.0, ..good }, "hs"),
        (SeaConfig { hs: f64::NAN, ..good }, "hs"),
        (SeaConfig { tp: 0.0, ..good }, "tp"),
        (
            SeaConfig {
                tp: f64::INFINITY,
                ..good
            },
            "tp",
        ),
        (SeaConfig { components: 0, ..good }, "components"),
        (
            SeaConfig {
                components: 4097,
                ..good
            },
            "components",
        ),
        (
            SeaConfig {
                spectrum: Spectrum::Jonswap { gamma: 0.99 },
                ..good
            },
            "gamma",
        ),
        (
            SeaConfig {
                spectrum: Spectrum::Jonswap { gamma: 7.5 },
                ..good
            },
            "gamma",
        ),
        (
            SeaConfig {
                spectrum: Spectrum::Jonswap { gamma: f64::NAN },
                ..good
            },
            "gamma",
        ),
        (SeaConfig { gravity: 0.0, ..good }, "gravity"),
    ];
    for (c, name) in cases {
        assert_eq!(named(Sea::new(&c, &mut craft_rng(0, 0)).unwrap_err()), name, "{c:?}");
    }
    assert!(Sea::new(
        &SeaConfig {
            components: 4096,
            ..good
        },
        &mut craft_rng(0, 0)
    )
    .is_ok());
}

// ---------------------------------------------------------------------------------------
// Wind

fn moderate_at(height: f64) -> DrydenScales {
    DrydenScales::low_altitude(Severity::Moderate.w20(), height).unwrap()
}

#[test]
fn dryden_scales_are_mil_f_8785c() {
    assert!((Severity::Light.w20() - 15.0 * 0.514_444).abs() < 1e-5);
    assert!((Severity::Severe.w20() / Severity::Moderate.w20() - 1.5).abs() < 1e-15);
    let w20 = Severity::Moderate.w20();
    // At 1000 ft the low-altitude model is isotropic: L_u = L_w = 1000 ft, σ_u = σ_w.
    let top = DrydenScales::low_altitude(w20, 1000.0 * FOOT).unwrap();
    assert!((top.length_u - 1000.0 * FOOT).abs() < 1e-9 && (top.length_w - 1000.0 * FOOT).abs() < 1e-9);
    assert!((top.sigma_u - top.sigma_w).abs() < 1e-12 && (top.sigma_w - 0.1 * w20).abs() < 1e-12);
    // Below 10 ft, the 10 ft values: L_w = 10 ft, L_u = 10/(0.18523)^1.2 = 75.6 ft.
    for h in [0.3, 1.0, 10.0 * FOOT] {
        let s = DrydenScales::low_altitude(w20, h).unwrap();
        assert!((s.length_w - 10.0 * FOOT).abs() < 1e-12);
        assert!((s.length_u / FOOT - 75.64).abs() < 0.01, "{}", s.length_u / FOOT);
        assert!(
            (s.sigma_u / s.sigma_w - 1.963).abs() < 1e-3,
            "{}",
            s.sigma_u / s.sigma_w
        );
    }
    // σ_u/σ_w falls and L_u/L_w rises monotonically to 1 at 1000 ft.
    let mut last = (f64::MAX, f64::MAX);
    for i in 1..=100 {
        let s = DrydenScales::low_altitude(w20, i as f64 * 10.0 * FOOT).unwrap();
        let now = (s.sigma_u / s.sigma_w, s.length_u / s.length_w);
        assert!(now.0 <= last.0 && now.1 <= last.1 && now.0 >= 1.0 - 1e-12);
        last = now;
    }
}

#[test]
fn dryden_spectra_integrate_to_the_variances() {
    let s = moderate_at(3.0);
    let v = 30.0;
    // ∫₀^∞ Φ dω with ω = tan(θ) V/L on [0, π/2]: a bounded, smooth integrand (its value
    // at π/2 is the limit, taken just below), by Simpson.
    for (which, l, sigma) in [(0, s.length_u, s.sigma_u), (1, s.length_w, s.sigma_w)] {
        let integral = common::simpson(
            |th: f64| {
                let th = th.min(PI / 2.0 - 1e-9);
                let w = th.tan() * v / l;
                let p = s.psd(w, v);
                (if which == 0 { p.0 } else { p.1 }) * v / l / th.cos().powi(2)
            },
            0.0,
            PI / 2.0,
            20_000,
        );
        assert!(
            (integral / (sigma * sigma) - 1.0).abs() < 1e-6,
            "component {which}: {integral}"
        );
    }
}

/// Van Loan (1978, IEEE TAC 23(3)): exp([[−A, πBBᵀ], [0, Aᵀ]] Δ) = [[·, Φ⁻¹Q], [0, Φᵀ]].
fn van_loan(lambda: f64, step: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    #[rustfmt::skip]
    let m = Matrix4::new(
        lambda, -1.0,   0.0,     0.0,
        0.0,    lambda, 0.0,     PI,
        0.0,    0.0,    -lambda, 0.0,
        0.0,    0.0,    1.0,     -lambda,
    ) * step;
    let e = m.exp();
    let phi_t = e.fixed_view::<2, 2>(2, 2);
    let phi = phi_t.transpose();
    let q = phi * e.fixed_view::<2, 2>(0, 2);
    (
        [[phi[(0, 0)], phi[(0, 1)]], [phi[(1, 0)], phi[(1, 1)]]],
        [[q[(0, 0)], q[(0, 1)]], [q[(1, 0)], q[(1, 1)]]],
    )
}

#[test]
fn the_exact_discretisation_matches_van_loan() {
    let s = moderate_at(5.0);
    let lambda = 1.0 / s.length_w;
    // 2λΔξ from 2·10⁻⁶ to 20: the series branch and the closed form.
    for step in [1e-6, 1e-3, 0.05, 0.3, 1.0, 5.0, 30.0] {
        let f = Dryden::new(s, 30.0, step / 30.0).unwrap();
        let (phi, q) = f.w_transition();
        let (phi_ref, q_ref) = van_loan(lambda, step);
        for i in 0..2 {
            for j in 0..2 {
                assert!((phi[i][j] - phi_ref[i][j]).abs() < 1e-12, "Φ step {step}");
                // Relative to √(Q_ii Q_jj), the scale of an off-diagonal term.
                let rel = (q[i][j] - q_ref[i][j]).abs() / (q_ref[i][i] * q_ref[j][j]).sqrt();
                assert!(rel < 1e-7, "Q[{i}][{j}] step {step}: {} vs {}", q[i][j], q_ref[i][j]);
            }
        }
    }
}

#[test]
fn the_filters_autocovariance_is_drydens() {
    let s = moderate_at(4.0);
    let (v, dt) = (25.0, 0.01);
    let f = Dryden::new(s, v, dt).unwrap();
    let (phi, q) = f.w_transition();
    let c = f.w_output();
    // Stationary covariance by summing Φᵏ Q Φᵏᵀ until it stops changing (independent of
    // the closed form the filter uses for its reset).
    let mul = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
        let mut r = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
            }
        }
        r
    };
    let tr = |a: [[f64; 2]; 2]| [[a[0][0], a[1][0]], [a[0][1], a[1][1]]];
    let (mut p, mut term) = ([[0.0; 2]; 2], q);
    for _ in 0..200_000 {
        for i in 0..2 {
            for j in 0..2 {
                p[i][j] += term[i][j];
            }
        }
        term = mul(mul(phi, term), tr(phi));
    }
    // R_w(ξ) = σ_w² (1 − ξ/(2L_w)) e^{−ξ/L_w} (the Fourier pair of Φ_w; Hoblit 1988, *Gust
    // loads on aircraft*, ch. 2), against c P (Φᵏ)ᵀ cᵀ.
    let mut phik = [[1.0, 0.0], [0.0, 1.0]];
    for k in 0..400 {
        let xi = k as f64 * v * dt;
        let pk = mul(p, tr(phik));
        let r = c[0] * (pk[0][0] * c[0] + pk[0][1] * c[1]) + c[1] * (pk[1][0] * c[0] + pk[1][1] * c[1]);
        let lw = s.length_w;
        let expected = s.sigma_w.powi(2) * (1.0 - xi / (2.0 * lw)) * (-xi / lw).exp();
        assert!(
            (r - expected).abs() < 1e-9 * s.sigma_w.powi(2),
            "lag {xi}: {r} vs {expected}"
        );
        phik = mul(phi, phik);
    }
}

#[test]
fn a_long_record_has_the_dryden_variances_and_correlations() {
    let s = moderate_at(3.0);
    let (v, dt) = (30.0, 0.01);
    let mut f = Dryden::new(s, v, dt).unwrap();
    let mut rng = craft_rng(11, 0);
    let n = 1 << 21;
    let mut u = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    let g = f.reset(&mut rng);
    u.push(g.0);
    w.push(g.1);
    for _ in 1..n {
        let g = f.step(&mut rng);
        u.push(g.0);
        w.push(g.1);
    }
    let cov = |x: &[f64], lag: usize| x.iter().zip(&x[lag..]).map(|(a, b)| a * b).sum::<f64>() / (x.len() - lag) as f64;
    let (vu, vw) = (cov(&u, 0), cov(&w, 0));
    println!(
        "var_u/σ_u² {:.4}, var_w/σ_w² {:.4}",
        vu / s.sigma_u.powi(2),
        vw / s.sigma_w.powi(2)
    );
    assert!((vu / s.sigma_u.powi(2) - 1.0).abs() < 0.05);
    assert!((vw / s.sigma_w.powi(2) - 1.0).abs() < 0.03);
    for lag in [1, 5, 10, 30, 100] {
        let xi = lag as f64 * v * dt;
        let ru = cov(&u, lag) / vu;
        let rw = cov(&w, lag) / vw;
        let eu = (-xi / s.length_u).exp();
        let ew = (1.0 - xi / (2.0 * s.length_w)) * (-xi / s.length_w).exp();
        assert!(
            (ru - eu).abs() < 0.02 && (rw - ew).abs() < 0.02,
            "lag {lag}: u {ru} vs {eu}, w {rw} vs {ew}"
        );
    }
    // The same seed repeats bit for bit; another differs.
    let mut again = Dryden::new(s, v, dt).unwrap();
    let mut rng = craft_rng(11, 0);
    assert_eq!(again.reset(&mut rng), (u[0], w[0]));
    for i in 1..1000 {
        assert_eq!(again.step(&mut rng), (u[i], w[i]));
    }
    let mut other = Dryden::new(s, v, dt).unwrap();
    assert_ne!(other.reset(&mut craft_rng(12, 0)), (u[0], w[0]));
}

#[test]
fn a_reset_draws_from_the_stationary_distribution() {
    let s = moderate_at(2.0);
    let mut f = Dryden::new(s, 20.0, 0.02).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let n = 40_000;
    let (mut su, mut sw) = (0.0, 0.0);
    for _ in 0..n {
        let (u, w) = f.reset(&mut rng);
        su += u * u;
        sw += w * w;
    }
    // Independent draws: the relative standard error of a variance is √(2/n) = 0.7 %.
    assert!((su / n as f64 / s.sigma_u.powi(2) - 1.0).abs() < 0.03);
    assert!((sw / n as f64 / s.sigma_w.powi(2) - 1.0).abs() < 0.03);
}

#[test]
fn the_log_profile_is_w20_at_20_ft_and_zero_at_the_roughness() {
    let p = LogProfile::new(10.0, wind::Z0_CATEGORY_C).unwrap();
    assert!((p.speed(H20) - 10.0).abs() < 1e-12);
    assert_eq!(p.speed(wind::Z0_CATEGORY_C), 0.0);
    assert_eq!(p.speed(0.0), 0.0);
    // u(h) = W₂₀ ln(h/z₀)/ln(20/z₀) with h, z₀ in ft (MIL-F-8785C): at 2 m = 6.5617 ft.
    let hand = 10.0 * (2.0 / FOOT / 0.15).ln() / (20.0f64 / 0.15).ln();
    assert!((p.speed(2.0) - hand).abs() < 1e-12);
    assert_eq!(named(LogProfile::new(10.0, 0.0).unwrap_err()), "z0");
    assert_eq!(named(LogProfile::new(-1.0, 0.01).unwrap_err()), "w20");
}

#[test]
fn the_one_minus_cosine_gust_has_its_exact_peak_and_length() {
    let (vm, dm) = (3.0, 25.0);
    let hold = OneMinusCosine::new(vm, dm, true).unwrap();
    let back = OneMinusCosine::new(vm, dm, false).unwrap();
    assert_eq!(hold.at(0.0), 0.0);
    assert_eq!(hold.at(-5.0), 0.0);
    assert_eq!(hold.at(dm), vm);
    assert_eq!(hold.at(10.0 * dm), vm);
    assert!((hold.at(dm / 2.0) - vm / 2.0).abs() < 1e-15);
    assert!((back.at(dm) - vm).abs() < 1e-15);
    assert_eq!(back.at(2.0 * dm), 0.0);
    assert_eq!(back.at(3.0 * dm), 0.0);
    // The peak over a fine grid (d_m one of its points) is v_m, reached first at d_m.
    let (mut peak, mut first) = (0.0, f64::NAN);
    for i in 0..=30_000 {
        let x = i as f64 * dm / 10_000.0;
        let v = back.at(x);
        if v > peak {
            (peak, first) = (v, x);
        }
    }
    assert_eq!(peak, vm);
    assert!((first - dm).abs() < 1e-9);
    // Smooth start and crest: the slope is continuous (zero) at 0 and d_m.
    let h = 1e-6;
    assert!((hold.at(h) - hold.at(0.0)) / h < 1e-3);
    assert!((hold.at(dm) - hold.at(dm - h)) / h < 1e-3);
    assert_eq!(named(OneMinusCosine::new(1.0, 0.0, true).unwrap_err()), "length");
    assert_eq!(
        named(OneMinusCosine::new(f64::NAN, 1.0, true).unwrap_err()),
        "amplitude"
    );
}

#[test]
fn bad_wind_arguments_are_named() {
    let w20 = 15.0 * KNOT;
    assert_eq!(named(DrydenScales::low_altitude(w20, 0.0).unwrap_err()), "height");
    assert_eq!(named(DrydenScales::low_altitude(w20, 305.0).unwrap_err()), "height");
    assert_eq!(named(DrydenScales::low_altitude(-1.0, 3.0).unwrap_err()), "w20");
    assert_eq!(named(DrydenScales::low_altitude(f64::NAN, 3.0).unwrap_err()), "w20");
    let s = moderate_at(3.0);
    assert_eq!(named(Dryden::new(s, 0.0, 0.01).unwrap_err()), "speed");
    assert_eq!(named(Dryden::new(s, 30.0, 0.0).unwrap_err()), "dt");
    assert_eq!(named(Dryden::new(s, 30.0, -0.1).unwrap_err()), "dt");
    assert_eq!(named(Dryden::new(s, 1e300, 1e300).unwrap_err()), "dt");
}
