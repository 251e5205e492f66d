//! The quasi-static Savitsky planing method (`HydroMethod::Planing`) held to physical limits:
//!
//! - (a) over a grid of drafts, trims 2–15° and speeds, the mean dynamic pressure on the wetted
//!   bottom stays below the stagnation pressure ½ρV², and the planing lift is finite and free
//!   of jumps (between adjacent grid points, and across the chine-wetting and λ = 1 points);
//! - (b) with the chines dry the hull planes on the narrow vee the water wets, b_w = π d /
//!   (tanβ cosτ) at the step: its lift is Savitsky's evaluated on that width (λ, C_v and b²);
//! - (c) inside Savitsky's range (1 ≤ λ ≤ 4, chines wet) nothing changed: the forces are his
//!   closed-form equations, C_L0 = τ^1.1 (0.0120 λ^0.5 + 0.0055 λ^2.5 / C_v²),
//!   C_Lβ = C_L0 − 0.0065 β C_L0^0.6, computed here by hand;
//! - (d) the whole scripted take-off of `wise18` never reports a mean dynamic pressure at or
//!   above ½ρV², at any physics step.

mod common;

use std::f64::consts::PI;

use wise_core::hydro::planing::{
    dry_chine_length, dynamic_lift_coefficient, savitsky, two_d_lift_coefficient, validity, wetted_beam,
    wetted_lengths, PlaningInput,
};
use wise_core::hydro::{hydro_forces, HydroForces, HydroMethod};
use wise_core::scenario::{run_takeoff, TakeoffSpec, DEFAULT_SUBSTEPS};
use wise_core::state::{state, StateVector};
use wise_core::{Craft, Environment};

/// A state with the keel `draft` m below the calm water at the step, the forebody bottom at
/// trim `trim_deg`, moving horizontally at `speed` m/s with no heave or pitch rate (so the
/// planing surface sees no heave angle).
fn at(craft: &Craft, draft: f64, trim_deg: f64, speed: f64) -> StateVector {
    let hull = &craft.hull;
    let theta = trim_deg.to_radians() - hull.bottom_angle;
    let (st, ct) = theta.sin_cos();
    let h = -draft - hull.step_x * st + hull.step_z * ct;
    state(0.0, h, speed * ct, speed * st, theta, 0.0, 1.0, 0.0)
}

/// The planing pressure force's vertical (Earth) component, N: Savitsky's lift L_H times the
/// planing weight.
fn planing_lift(hf: &HydroForces, craft: &Craft, trim_deg: f64) -> f64 {
    let theta = trim_deg.to_radians() - craft.hull.bottom_angle;
    hf.planing.to_earth(theta).1
}

/// Savitsky's closed form (1964, eqs. 13–15): (C_v, dynamic C_L0 term, C_L0, C_Lβ, lift N).
fn savitsky_by_hand(v: f64, tau_deg: f64, lambda: f64, b: f64, beta_deg: f64, env: &Environment) -> [f64; 5] {
    let cv = v / (env.gravity * b).sqrt();
    let c_dyn = tau_deg.powf(1.1) * 0.0120 * lambda.powf(0.5);
    let c_l0 = tau_deg.powf(1.1) * (0.0120 * lambda.powf(0.5) + 0.0055 * lambda.powf(2.5) / (cv * cv));
    let c_lbeta = c_l0 - 0.0065 * beta_deg * c_l0.powf(0.6);
    let lift = 0.5 * env.water_density * v * v * b * b * c_lbeta;
    [cv, c_dyn, c_l0, c_lbeta, lift]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// Indices where a sequence sampled on a uniform grid jumps: a step more than three times
/// both its neighbours (a smooth curve, or one with a kink, has neighbouring steps of
/// similar size), above a floor `tol`.
fn jumps(v: &[f64], tol: f64) -> Vec<usize> {
    let d: Vec<f64> = v.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    (1..d.len().saturating_sub(1))
        .filter(|&i| d[i] > tol && d[i] > 3.0 * d[i - 1].max(d[i + 1]))
        .collect()
}

const TRIMS_DEG: [f64; 27] = [
    2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5, 9.0, 9.5, 10.0, 10.5, 11.0, 11.5, 12.0, 12.5,
    13.0, 13.5, 14.0, 14.5, 15.0,
];
const SPEEDS: [f64; 7] = [8.0, 12.0, 16.0, 20.0, 25.0, 30.0, 40.0];

#[test]
fn a_dynamic_pressure_stays_below_stagnation_and_lift_is_continuous() {
    let craft = common::wise18();
    let env = Environment::default();
    let weight = craft.mass() * env.gravity;
    let n = 400;
    let max_draft = 0.8;
    let mut worst = (0.0_f64, 0.0, 0.0, 0.0);
    for &tau in &TRIMS_DEG {
        for &v in &SPEEDS {
            let mut lift = Vec::with_capacity(n + 1);
            let mut ratio = Vec::with_capacity(n + 1);
            for i in 0..=n {
                let d = max_draft * i as f64 / n as f64;
                let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                let l = planing_lift(&hf, &craft, tau);
                let p = hf.dynamic_pressure_ratio;
                assert!(l.is_finite() && l >= 0.0, "τ {tau}° V {v} d {d}: lift {l}");
                assert!(hf.total().fx.is_finite() && hf.total().fz.is_finite() && hf.total().m.is_finite());
                assert!(
                    p.is_finite() && (0.0..1.0).contains(&p),
                    "τ {tau}° V {v} m/s draft {d:.3} m: mean dynamic pressure {p} of ½ρV²"
                );
                if p > worst.0 {
                    worst = (p, tau, v, d);
                }
                lift.push(l);
                if d > 0.0 {
                    ratio.push(p);
                }
            }
            let j = jumps(&lift, 1e-6 * weight);
            assert!(
                j.is_empty(),
                "τ {tau}° V {v}: lift jumps at drafts {j:?} (of {n} steps)"
            );
            let j = jumps(&ratio, 1e-4);
            assert!(j.is_empty(), "τ {tau}° V {v}: pressure ratio jumps at {j:?}");
        }
    }
    eprintln!(
        "largest mean dynamic pressure {:.3} ½ρV² at τ {}°, V {} m/s, draft {:.3} m",
        worst.0, worst.1, worst.2, worst.3
    );
    // The same along the trim at fixed drafts (the Shuford blend, the trim clamp, the planing
    // weight's trim window and, for dry chines, λ crossing 1 near τ = 3°).
    for &v in &[16.0, 24.0, 32.0] {
        for &d in &[0.03, 0.1, 0.2, 0.35, 0.6] {
            let lift: Vec<f64> = (0..=520)
                .map(|i| {
                    let tau = 2.0 + 13.0 * i as f64 / 520.0;
                    let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                    assert!(hf.dynamic_pressure_ratio < 1.0);
                    planing_lift(&hf, &craft, tau)
                })
                .collect();
            let j = jumps(&lift, 1e-6 * weight);
            assert!(j.is_empty(), "V {v} d {d}: lift jumps along the trim at {j:?}");
        }
    }
}

#[test]
fn a_no_jump_where_the_chines_wet_or_lambda_crosses_one() {
    let craft = common::wise18();
    let env = Environment::default();
    let hull = &craft.hull;
    let (b, beta) = (hull.beam, hull.deadrise);
    for &tau in &[3.0, 5.0, 8.0, 12.0, 15.0] {
        let t = f64::to_radians(tau);
        let xs = dry_chine_length(t, b, beta);
        // Chines start to wet: l_k = x_s, i.e. d = x_s sinτ; λ = 1 with the chines wet:
        // (2 l_k − x_s)/(2b) = 1.
        for d0 in [xs * t.sin(), (b + 0.5 * xs) * t.sin()] {
            for &v in &[16.0, 25.0] {
                let eval = |d: f64| {
                    let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                    (planing_lift(&hf, &craft, tau), hf.dynamic_pressure_ratio, hf.lambda)
                };
                let (lo, hi) = (eval(d0 * (1.0 - 1e-7)), eval(d0 * (1.0 + 1e-7)));
                assert!(close(lo.0, hi.0, 1e-5), "τ {tau} d {d0}: lift {} → {}", lo.0, hi.0);
                assert!(close(lo.1, hi.1, 1e-5), "τ {tau} d {d0}: p/q {} → {}", lo.1, hi.1);
                assert!(close(lo.2, hi.2, 1e-5), "τ {tau} d {d0}: λ {} → {}", lo.2, hi.2);
            }
        }
    }
}

#[test]
fn a_dynamic_lift_bridge_is_c1_bounded_and_tends_to_the_2d_plate() {
    let l1 = validity::LAMBDA_MIN;
    assert_eq!(l1, 1.0);
    for i in 0..=26 {
        let tau = 2.0 + 0.5 * i as f64;
        let k = 0.0120 * tau.powf(1.1);
        let c2 = two_d_lift_coefficient(tau.to_radians());
        assert!((c2 - PI * tau.to_radians()).abs() < 1e-15);
        // Value and slope continuous at λ₁.
        let h = 1e-6;
        let (lo, mid, hi) = (
            dynamic_lift_coefficient(tau, l1 - h),
            dynamic_lift_coefficient(tau, l1),
            dynamic_lift_coefficient(tau, l1 + h),
        );
        assert!(close(mid, k, 1e-15));
        let (s_lo, s_hi) = ((mid - lo) / h, (hi - mid) / h);
        assert!(
            close(s_lo, 0.5 * k, 1e-4) && close(s_hi, 0.5 * k, 1e-4),
            "τ {tau}: {s_lo} | {s_hi}"
        );
        // Per unit area: rising monotonically as λ falls, below the 2-D plate, tending to it.
        let mut prev = k;
        let mut prev_lift = mid;
        for j in 1..=200 {
            let lam = l1 * (1.0 - j as f64 / 200.0).max(1e-12);
            let c = dynamic_lift_coefficient(tau, lam);
            let per_area = c / lam;
            assert!(
                per_area >= prev - 1e-15 && per_area <= c2 + 1e-15,
                "τ {tau} λ {lam}: {per_area}"
            );
            assert!(c <= prev_lift + 1e-15, "lift must rise with λ");
            assert!(per_area < tau.to_radians().cos(), "stagnation bound");
            prev = per_area;
            prev_lift = c;
        }
        assert!(close(dynamic_lift_coefficient(tau, 1e-12) / 1e-12, c2, 0.02));
        // Savitsky's extrapolation would exceed the 2-D plate at short enough λ; the bridge
        // stays below Savitsky's λ^−½ everywhere under λ₁.
        for &lam in &[0.05, 0.2, 0.5, 0.9] {
            assert!(dynamic_lift_coefficient(tau, lam) < k * f64::sqrt(lam));
        }
    }
    assert_eq!(dynamic_lift_coefficient(5.0, 0.0), 0.0);
    assert_eq!(dynamic_lift_coefficient(0.0, 2.0), 0.0);
}

#[test]
fn b_dry_chines_plane_on_the_narrow_vee() {
    let craft = common::wise18();
    let env = Environment::default();
    let hull = &craft.hull;
    let (b, beta) = (hull.beam, hull.deadrise);
    let roughness = craft.config.hull.roughness_allowance;
    let mut checked = 0;
    for i in 0..=20 {
        let tau = 5.0 + 0.5 * i as f64;
        let t = f64::to_radians(tau);
        let xs = b * beta.tan() / (PI * t.tan());
        assert!(close(dry_chine_length(t, b, beta), xs, 1e-14));
        let d_wet = xs * t.sin();
        for &frac in &[0.1, 0.3, 0.6, 0.95] {
            let d = frac * d_wet;
            for &v in &[16.0, 24.0, 32.0] {
                let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                assert_eq!(hf.planing_weight, 1.0);
                let (lk, lc) = wetted_lengths(d, t, b, beta);
                assert_eq!(lc, 0.0, "chines dry");
                // The narrow vee: π d/(tanβ cosτ) wide at the step, narrower than the beam.
                let bw = PI * d / (beta.tan() * t.cos());
                assert!(close(wetted_beam(lk, t, b, beta), bw, 1e-12) && bw < b);
                let lambda = lk / (2.0 * bw);
                assert!(close(lambda, beta.tan() / (2.0 * PI * t.tan()), 1e-12));
                assert!(close(hf.lambda, lambda, 1e-12), "λ {} vs {lambda}", hf.lambda);
                let narrow = PlaningInput {
                    speed: v,
                    trim_deg: tau,
                    lambda,
                    beam: bw,
                    deadrise_deg: beta.to_degrees(),
                    rho: env.water_density,
                    g: env.gravity,
                    nu: env.water_viscosity,
                    roughness,
                    heave_angle_deg: 0.0,
                };
                let f = savitsky(&narrow);
                let l = planing_lift(&hf, &craft, tau);
                assert!(
                    close(l, f.lift, 1e-9),
                    "τ {tau} d {d:.3} V {v}: {l} vs narrow vee {}",
                    f.lift
                );
                // The wetted bottom is the triangle l_k b_w/2 over cosβ.
                let q = 0.5 * env.water_density * v * v;
                let bottom = 0.5 * lk * bw / beta.cos();
                assert!(close(hf.dynamic_pressure_ratio, f.lift_dynamic / (q * bottom), 1e-9));
                assert!(hf.dynamic_pressure_ratio < t.cos() * beta.cos());
                // What the method did before: Savitsky on the full beam with λ = l_k/(2b),
                // pressing on that triangle. At light loads it asked the water for more than
                // the stagnation pressure.
                if frac == 0.1 {
                    let [_, c_dyn, c_l0, c_lbeta, _] =
                        savitsky_by_hand(v, tau, lk / (2.0 * b), b, beta.to_degrees(), &env);
                    let old_dynamic = q * b * b * c_dyn * c_lbeta / c_l0;
                    let old_bottom = lk * d / (beta.tan() * beta.cos());
                    let old_ratio = old_dynamic / (q * old_bottom);
                    assert!(old_ratio > 1.0, "τ {tau} V {v}: old evaluation {old_ratio}");
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 200);
}

#[test]
fn b_dry_chines_inside_savitskys_lambda_is_his_closed_form_on_the_wetted_beam() {
    // At τ < 2.96° the dry-chine vee has λ = tanβ/(2π tanτ) ≥ 1: Savitsky's own equations on
    // the wetted beam, with Shuford's buoyancy (the whole buoyant part below τ = 3°) on it too.
    let craft = common::wise18();
    let env = Environment::default();
    let hull = &craft.hull;
    let (b, beta) = (hull.beam, hull.deadrise);
    let mut checked = 0;
    for &tau in &[2.5, 2.7, 2.9] {
        let t = f64::to_radians(tau);
        let d_wet = b * beta.tan() / (PI * t.tan()) * t.sin();
        for &frac in &[0.3, 0.6, 0.9] {
            let d = frac * d_wet;
            for &v in &[16.0, 20.0, 24.0] {
                let lk = d / t.sin();
                let bw = PI * d / (beta.tan() * t.cos());
                let lambda = lk / (2.0 * bw);
                assert!((1.0..=4.0).contains(&lambda));
                let [cv, c_dyn, c_l0, c_lbeta, _] = savitsky_by_hand(v, tau, lambda, bw, beta.to_degrees(), &env);
                if !(0.6..=13.0).contains(&cv) {
                    continue;
                }
                let q = 0.5 * env.water_density * v * v;
                let dynamic = q * bw * bw * c_dyn * c_lbeta / c_l0;
                let shuford = env.water_density * env.gravity * bw * bw * beta.tan() * lk / 12.0 * t.cos();
                let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                assert_eq!(hf.planing_weight, 1.0);
                let l = planing_lift(&hf, &craft, tau);
                assert!(
                    close(l, dynamic + shuford, 1e-9),
                    "τ {tau} d {d} V {v}: {l} vs {}",
                    dynamic + shuford
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "{checked}");
}

#[test]
fn c_savitskys_range_is_unchanged() {
    let env = Environment::default();
    // The planing-surface evaluation itself, over his validity box with 1 ≤ λ ≤ 4.
    for i in 0..=13 {
        let tau = 2.0 + i as f64;
        for j in 0..=12 {
            let lambda = 1.0 + 0.25 * j as f64;
            for &cv in &[0.6, 1.0, 2.0, 3.5, 6.0, 9.0, 13.0] {
                for &beta in &[0.0, 10.0, 18.0, 30.0] {
                    let b = 2.0;
                    let v = cv * (env.gravity * b).sqrt();
                    let f = savitsky(&PlaningInput {
                        speed: v,
                        trim_deg: tau,
                        lambda,
                        beam: b,
                        deadrise_deg: beta,
                        rho: env.water_density,
                        g: env.gravity,
                        nu: env.water_viscosity,
                        roughness: 0.0,
                        heave_angle_deg: 0.0,
                    });
                    let [_, c_dyn, c_l0, c_lbeta, lift] = savitsky_by_hand(v, tau, lambda, b, beta, &env);
                    let c_lbeta = c_lbeta.max(0.0);
                    assert!(close(f.c_l0, c_l0, 1e-12), "τ {tau} λ {lambda} C_v {cv} β {beta}");
                    assert!(close(f.c_lbeta, c_lbeta, 1e-12));
                    assert!(close(f.lift, lift.max(0.0), 1e-12));
                    let dynamic = 0.5 * env.water_density * v * v * b * b * c_dyn * c_lbeta / c_l0;
                    assert!(close(f.lift_dynamic, dynamic, 1e-12));
                    assert!(close(f.pressure_drag, f.lift * tau.to_radians().tan(), 1e-12));
                }
            }
        }
    }
    // The hull's forebody with the chines wet and 1 ≤ λ ≤ 4 (τ ≥ 5°, where Shuford's
    // buoyancy is not blended in): the planing lift is ½ρV²b²C_Lβ, its drag L tanτ.
    let craft = common::wise18();
    let hull = &craft.hull;
    let (b, beta) = (hull.beam, hull.deadrise);
    let mut checked = 0;
    for i in 0..=20 {
        let tau = 5.0 + 0.5 * i as f64;
        let t = f64::to_radians(tau);
        let xs = b * beta.tan() / (PI * t.tan());
        for j in 0..=12 {
            let lambda = 1.0 + 0.25 * j as f64;
            let lk = b * lambda + 0.5 * xs;
            if lk > 0.98 * craft.config.hull.forebody_length_m {
                continue;
            }
            let d = lk * t.sin();
            for &v in &[16.0, 24.0, 32.0] {
                let hf = hydro_forces(&craft, &env, HydroMethod::Planing, &at(&craft, d, tau, v));
                assert_eq!(hf.planing_weight, 1.0);
                let [_, c_dyn, c_l0, c_lbeta, lift] = savitsky_by_hand(v, tau, lambda, b, beta.to_degrees(), &env);
                assert!(close(hf.lambda, lambda, 1e-9));
                let theta = t - hull.bottom_angle;
                let (fh, fv) = hf.planing.to_earth(theta);
                assert!(close(fv, lift, 1e-9), "τ {tau} λ {lambda} V {v}: {fv} vs {lift}");
                assert!(close(-fh, lift * t.tan(), 1e-9));
                let ratio = c_dyn * (c_lbeta / c_l0) * beta.cos() / lambda;
                assert!(close(hf.dynamic_pressure_ratio, ratio, 1e-9));
                checked += 1;
            }
        }
    }
    assert!(checked >= 300, "{checked}");
}

#[test]
fn d_takeoff_never_asks_the_water_for_more_than_stagnation() {
    let model = common::model(HydroMethod::Planing);
    let r = run_takeoff(&model, &TakeoffSpec::paper(DEFAULT_SUBSTEPS));
    // A sample at least at every control instant of the 30 s run.
    assert!(r.samples.len() > 600);
    let mut worst = (0.0_f64, 0.0);
    for s in &r.samples {
        let p = s.forces.dynamic_pressure_ratio;
        assert!(
            p.is_finite() && p < 1.0,
            "t {:.3} s: mean dynamic pressure {p} of ½ρV²",
            s.t
        );
        // The same from the hydro model directly at the recorded state.
        let hf = hydro_forces(&model.craft, &model.env, HydroMethod::Planing, &s.state);
        assert!(hf.dynamic_pressure_ratio < 1.0);
        if p > worst.0 {
            worst = (p, s.t);
        }
    }
    let sum = &r.summary;
    assert!(sum.all_finite);
    assert!(
        sum.max_dynamic_pressure_ratio < 1.0,
        "{}",
        sum.max_dynamic_pressure_ratio
    );
    eprintln!(
        "take-off: largest mean dynamic pressure {:.3} ½ρV² at t = {:.2} s; lift-off {:?} s, hull clear {:?} s",
        worst.0, worst.1, sum.liftoff_time_s, sum.hull_clear_time_s
    );
}
