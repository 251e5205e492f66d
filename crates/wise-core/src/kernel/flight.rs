//! The right-hand side and RK4 over [`LANES`] craft in structure-of-arrays form: free flight,
//! and with the `planing` hull the calm water too ([`super::water`]).
//!
//! The same equations as the scalar path ([`crate::dynamics::Model::derivatives`] with
//! [`crate::aero::AnalyticAero::breakdown_sc`], [`crate::propulsion::Propulsion::thrust_at_power`],
//! [`crate::actuators::Actuators`] and, on the water, [`crate::hydro::hydro_forces_sc`]) in the
//! same order of operations, for calm water, still air, the file's craft and air density above
//! 0. With the `planing` hull every state is covered; with the other hull methods only the hull
//! clear of the water, where every water force is exactly zero (the `hydrostatic` method returns
//! before computing any when the lowest keel corner is at or above the water; the `strip`
//! method's sections are all dry then, so its sums stay zero). Branches are selects; the only
//! differences from the scalar path are the transcendental functions ([`super::math`] against
//! the platform's libm), a few ulp each.

use super::lanes::LANES;
use super::vector::{minus, over, LaneMask, Vector};
use super::water::{self, WaterConstants};
use crate::actuators::Actuators;
use crate::aero::stall::Separation;
use crate::aero::{AeroModel, AnalyticAero};
use crate::dynamics::Model;
use crate::propulsion::{Propulsion, ThrustLaw};
use crate::state::{StateVector, CONTROL_DIM, ELEVATOR, H, Q, STATE_DIM, THETA, THROTTLE, U, W, X};

/// Least height, m, of the hull's lowest keel corner above the calm water at every RK stage of a
/// step for the kernel to keep a lane when it has no water forces (hull methods other than
/// `planing`) or flies the flight step; and at the start, for a craft to join the kernel's group
/// of flying craft. The scalar path switches the water off at 0, and keeps the flight step while
/// the hull stays at or above 0 ([`crate::integrator::control`]); the margin keeps lanes whose
/// sines differ from the scalar's by an ulp off the boundary. The same value as the flight
/// step's start clearance, so that the kernel's groups and the scalar path's rule agree.
pub const CLEARANCE_MARGIN: f64 = crate::integrator::control::FLIGHT_START_CLEARANCE;

/// Lowest airspeed used for rate terms, m/s (as in [`crate::aero::analytic`]).
const MIN_RATE_AIRSPEED: f64 = 1.0;

/// Where a craft starts its step, for grouping craft into lanes: the kernel's groups of flying
/// craft skip the water's equations, so wet and flying craft are kept apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// The hull clear of the water by [`CLEARANCE_MARGIN`].
    Clear = 0,
    /// The hull in the water (or within the margin of it).
    Wet = 1,
}

/// Everything about a craft in its surroundings that the flight equations need, hoisted out of
/// the lanes once per engine.
#[derive(Debug, Clone)]
pub struct FlightConstants {
    /// Gravity, m/s².
    g: f64,
    /// ½ρ of the air, kg/m³.
    half_rho: f64,
    /// Air density, kg/m³ (> 0).
    rho: f64,
    /// Head wind, m/s.
    head_wind: f64,
    /// Mass, kg.
    mass: f64,
    /// Pitch inertia, kg m².
    iyy: f64,
    /// Wing area, m².
    wing_area: f64,
    /// Chord, m.
    chord: f64,
    /// The wing's ground-effect reference point (x, z), m.
    ge_ref: (f64, f64),
    /// The hull's keel corners (x, z), m.
    keel_corners: [(f64, f64); 4],
    aero: AnalyticAero,
    propulsion: Propulsion,
    actuators: Actuators,
    /// The calm water's forces, for the `planing` hull (`None`: lanes must stay clear of it).
    water: Option<WaterConstants>,
}

impl FlightConstants {
    /// The constants of `model`, or `None` when the kernel does not cover it (table
    /// aerodynamics, or no air).
    pub fn new(model: &Model) -> Option<Self> {
        let craft = &*model.craft;
        let AeroModel::Analytic(aero) = &craft.aero else {
            return None;
        };
        let env = &model.env;
        if env.air_density.is_nan() || env.air_density <= 0.0 {
            return None;
        }
        Some(FlightConstants {
            g: env.gravity,
            half_rho: 0.5 * env.air_density,
            rho: env.air_density,
            head_wind: env.head_wind,
            mass: craft.mass(),
            iyy: craft.iyy(),
            wing_area: craft.wing_area(),
            chord: craft.chord(),
            ge_ref: craft.ge_ref,
            keel_corners: craft.keel_corners,
            aero: aero.clone(),
            propulsion: craft.propulsion,
            actuators: craft.actuators,
            water: WaterConstants::new(model),
        })
    }

    /// Height of the lowest keel corner above the calm water, m, at CG height `h` and pitch
    /// (sinθ, cosθ) (as [`crate::hydro::hull::lowest_point_height`]).
    #[inline(always)]
    fn lowest_point<V: Vector>(&self, h: V, st: V, ct: V) -> V {
        let mut low = V::splat(f64::INFINITY);
        for &(x, z) in &self.keel_corners {
            low = low.min(h + st * x - ct * z);
        }
        low
    }

    /// Whether the scalar state `s` starts clear of the water by [`CLEARANCE_MARGIN`].
    #[inline]
    pub fn starts_clear(&self, s: &StateVector) -> bool {
        let (st, ct) = s[THETA].sin_cos();
        crate::hydro::hull::lowest_point_height(&self.keel_corners, s[H], st, ct) >= CLEARANCE_MARGIN
    }

    /// Whether the kernel computes the water's forces (the `planing` hull), so that it covers
    /// craft on the water too.
    #[inline]
    pub fn covers_water(&self) -> bool {
        self.water.is_some()
    }

    /// Which of the kernel's groups the scalar state `s` joins: [`Regime::Clear`] when it starts
    /// clear of the water, [`Regime::Wet`] otherwise when the kernel covers the water, `None` when
    /// the kernel does not take it (the engine's test of which craft to give it, and how to group
    /// them).
    #[inline]
    pub fn regime(&self, s: &StateVector) -> Option<Regime> {
        if self.starts_clear(s) {
            Some(Regime::Clear)
        } else if self.covers_water() {
            Some(Regime::Wet)
        } else {
            None
        }
    }
}

/// [`Separation::weight`] over lanes: σ = n/(1 + n), n = c(E + 1/E) + c², E = e^(M|α|); 1 where
/// n overflows.
#[inline(always)]
fn separation<V: Vector>(sep: &Separation, alpha: V) -> V {
    let e = (alpha.abs() * sep.sharpness).exp();
    let n = (e + over(1.0, e)) * sep.c + sep.c * sep.c;
    n.is_finite().select(n / (n + 1.0), V::splat(1.0))
}

/// Flat-plate lift and drag from (sin α, cos α): (2 sign(s) s² c, 2 s²)
/// ([`crate::aero::stall::flat_plate_sc`]).
#[inline(always)]
fn flat_plate<V: Vector>(s: V, c: V) -> (V, V) {
    let s2 = s * s;
    (s.signum() * 2.0 * s2 * c, s2 * 2.0)
}

/// 1/(c₀ + c₁x + c₂x²) ([`crate::aero::ground_effect::inverse_quadratic`]).
#[inline(always)]
fn inverse_quadratic<V: Vector>(c: [f64; 3], x: V) -> V {
    over(1.0, (x * c[2] + c[1]) * x + c[0])
}

/// Thrust, N, at throttle setting `throttle` and forward airspeed `v` ([`Propulsion::thrust_at_power`]
/// at power factor 1 and ρ > 0), with the Newton iteration of the actuator disk run on each lane
/// until that lane's own stopping test holds ([`Vector::NEWTON_TOLERANCE`]), as the scalar loop does.
#[inline(always)]
fn thrust<V: Vector>(p: &Propulsion, rho: f64, throttle: V, v: V) -> V {
    let pw = throttle.clamp(0.0, 1.0) * p.power;
    let v = v.max(V::splat(0.0));
    match p.law {
        ThrustLaw::Paper { speed_constant } => pw / (v + speed_constant),
        ThrustLaw::ActuatorDisk { disk_area } => {
            let k = 2.0 * rho * disk_area;
            let zero = V::splat(0.0);
            if k.is_nan() || k <= 0.0 {
                return zero;
            }
            let pk = pw / k;
            let v2 = v * v;
            let low_bound = v.gt(zero) & pk.lt(v2 * v);
            // The cube root only where a lane starts from it (at low speed: a rare lane in a
            // batch under way).
            let mut w = if low_bound.all() {
                pk / v2
            } else {
                low_bound.select(pk / v2, pk.cbrt())
            };
            let mut active = V::Mask::splat(true);
            for _ in 0..crate::propulsion::MOMENTUM_NEWTON_STEPS {
                let s = v + w;
                let f = w * k * s * s - pw;
                let df = s * k * (s + w * 2.0);
                let step = f / df;
                w = active.select(w - step, w);
                active = active & !step.abs().le(w * V::NEWTON_TOLERANCE);
                if !active.any() {
                    break;
                }
            }
            pw.gt(zero).select(pw / (v + w), zero)
        }
    }
}

/// ẏ of the lanes `s` under commands `c` (the scalar path's derivative over calm water); which
/// lanes have the hull clear of the water by [`CLEARANCE_MARGIN`] at `s` (where the kernel has
/// no water forces, the only lanes it may keep: theirs are zero); and which have it in the water
/// by more than the margin (where the scalar path finds it in the water too).
#[inline(always)]
fn derivative<V: Vector>(
    k: &FlightConstants,
    s: &[V; STATE_DIM],
    c: &[V; CONTROL_DIM],
) -> ([V; STATE_DIM], V::Mask, V::Mask) {
    let a = &k.aero;
    let ge = &a.ground_effect;
    let (st, ct) = s[THETA].sin_cos();
    let low = k.lowest_point(s[H], st, ct);
    let clear = low.ge(V::splat(CLEARANCE_MARGIN));
    let touched = low.lt(V::splat(-CLEARANCE_MARGIN));
    let hydro = match &k.water {
        Some(wk) => water::forces(wk, s, st, ct, low),
        None => water::LaneForce::zero(),
    };
    // The wing's height (Craft::wing_height_sc) and the air-relative velocity in calm air with a
    // head wind (weather::air_relative_velocity with the air at rest: v_h = −W, v_up = 0).
    let wing_height = s[H] + st * k.ge_ref.0 - ct * k.ge_ref.1;
    let vh = 0.0 - k.head_wind;
    let ua = s[U] - (ct * vh + st * 0.0);
    let wa = s[W] - (st * vh - ct * 0.0);
    let airspeed = (ua * ua + wa * wa).sqrt();
    let alpha = wa.atan2(ua);
    let zero = V::splat(0.0);
    let flying = airspeed.gt(zero);
    let (sa, ca) = (wa / airspeed, ua / airspeed);

    // AnalyticAero::breakdown_sc.
    let sin_chord = sa * a.incidence_sin_cos.1 + ca * a.incidence_sin_cos.0;
    let h_c = wing_height * a.inv_chord + sin_chord * ge.chord_point;
    let h_pos = h_c.max(zero);
    let phi = minus(1.0, inverse_quadratic(ge.induced, h_pos));
    let k_lift = inverse_quadratic(ge.lift, h_pos) + 1.0;
    let slope = k_lift * a.wing_slope_free;
    let alpha_w = alpha + a.alpha_w_offset;
    let cl_attached = slope * alpha_w;
    let sep = separation(&a.wing_separation, alpha_w);
    let (so, co) = a.wing_offset_sin_cos;
    let (plate_cl, plate_cd) = flat_plate(sa * co + ca * so, ca * co - sa * so);
    let wing_cl = minus(1.0, sep) * cl_attached + sep * plate_cl;
    let wing_cd = ((minus(1.0, sep) * phi * cl_attached * cl_attached) * a.wing_induced + a.cd0) + sep * plate_cd;
    let downwash = phi * a.downwash_gain * wing_cl;
    let inv_v = over(1.0, airspeed.max(V::splat(MIN_RATE_AIRSPEED)));
    let alpha_t = (((alpha + a.tail_incidence) - downwash) + s[ELEVATOR] * a.elevator_effectiveness)
        + (s[Q] * -a.tail_x * inv_v).atan();
    let tail_attached = alpha_t * a.tail_slope;
    let sep_t = separation(&a.tail_separation, alpha_t);
    let (sin_t, cos_t) = alpha_t.sin_cos();
    let (plate_cl_t, plate_cd_t) = flat_plate(sin_t, cos_t);
    let tail_cl = minus(1.0, sep_t) * tail_attached + sep_t * plate_cl_t;
    let tail_cd = minus(1.0, sep_t) * tail_attached * tail_attached * a.tail_induced + sep_t * plate_cd_t;
    let (wx, wz) = (wing_cl * sa - wing_cd * ca, -wing_cl * ca - wing_cd * sa);
    let (tx, tz) = (tail_cl * sa - tail_cd * ca, -tail_cl * ca - tail_cd * sa);
    let q_hat = s[Q] * (0.5 * a.chord) * inv_v;
    let r = h_pos / ge.pitch_half_height;
    let pitch_increment = -(wing_cl * ge.pitch[1] + ge.pitch[0]) / (r * r + 1.0);
    let cm = (((pitch_increment + a.cm0) + (wx * a.ac_z - wz * a.ac_x) * a.inv_chord)
        + (tx * a.tail_z - tz * a.tail_x) * a.tail_ratio * a.inv_chord)
        + q_hat * a.cmq_wing;
    let cl = tail_cl * a.tail_ratio + wing_cl;
    let cd = tail_cd * a.tail_ratio + wing_cd;

    // Model::forces_sc: the aerodynamic force where there is airspeed, the water's, the thrust.
    let qs = airspeed * k.half_rho * airspeed * k.wing_area;
    let (c_a, c_n) = (cl * sa - cd * ca, -cl * ca - cd * sa);
    let aero_fx = flying.select(qs * c_a, zero);
    let aero_fz = flying.select(qs * c_n, zero);
    let aero_m = flying.select(qs * k.chord * cm, zero);
    let t = thrust(&k.propulsion, k.rho, s[THROTTLE], ua);
    let (ts, tc) = k.propulsion.thrust_angle_sin_cos;
    let thrust_fx = t * tc;
    let thrust_fz = -t * ts;
    let thrust_m = thrust_fx * k.propulsion.thrust_z;
    // ForceBreakdown::total: aero + water + thrust.
    let fx = (aero_fx + hydro.fx) + thrust_fx;
    let fz = (aero_fz + hydro.fz) + thrust_fz;
    let m = (aero_m + hydro.m) + thrust_m;

    // Model::rates.
    let act = &k.actuators;
    let (u, w, q) = (s[U], s[W], s[Q]);
    let mut d = [zero; STATE_DIM];
    d[X] = u * ct + w * st;
    d[H] = u * st - w * ct;
    d[U] = (fx / k.mass - q * w) - st * k.g;
    d[W] = (fz / k.mass + q * u) + ct * k.g;
    d[THETA] = q;
    d[Q] = m / k.iyy;
    d[THROTTLE] = ((c[0].clamp(0.0, 1.0) - s[THROTTLE]) / act.throttle_time_constant)
        .clamp(-act.throttle_rate, act.throttle_rate);
    d[ELEVATOR] = ((c[1].clamp(act.elevator_min, act.elevator_max) - s[ELEVATOR]) / act.elevator_time_constant)
        .clamp(-act.elevator_rate, act.elevator_rate);
    (d, clear, touched)
}

/// [`crate::actuators::LagPath`] over lanes, in the derivative's precision.
#[derive(Clone, Copy)]
struct LanePath<V> {
    target: V,
    sign: V,
    error: V,
    rate: f64,
    time_constant: f64,
    ramp_end: V,
    ramp_end_error: V,
}

impl<V: Vector> LanePath<V> {
    /// As [`crate::actuators::LagPath::new`].
    #[inline(always)]
    fn new(y0: V, target: V, time_constant: f64, rate: f64) -> Self {
        let e0 = target - y0;
        let error = e0.abs();
        let knee = rate * time_constant;
        let zero = V::splat(0.0);
        LanePath {
            target,
            sign: e0.lt(zero).select(V::splat(-1.0), V::splat(1.0)),
            error,
            rate,
            time_constant,
            ramp_end: ((error - knee) / rate).max(zero),
            ramp_end_error: error.min(V::splat(knee)),
        }
    }

    /// As [`crate::actuators::LagPath::at`]; the exponent held at or below 0 in the ramp's lanes,
    /// where the decay is not taken, so that it cannot overflow there.
    #[inline(always)]
    fn at(&self, t: f64) -> V {
        let t = V::splat(t);
        let ramp = self.error - t * self.rate;
        let decay = self.ramp_end_error * ((-(t - self.ramp_end) / self.time_constant).min(V::splat(0.0))).exp();
        self.target - self.sign * t.lt(self.ramp_end).select(ramp, decay)
    }
}

/// The throttle's and elevator's paths of the lanes from `y` under the commands `c`.
#[inline(always)]
fn actuator_paths<V: Vector>(k: &FlightConstants, y: &[V::Wide; STATE_DIM], c: &[V; CONTROL_DIM]) -> [LanePath<V>; 2] {
    let act = &k.actuators;
    [
        LanePath::new(
            V::narrow(y[THROTTLE]),
            c[0].clamp(0.0, 1.0),
            act.throttle_time_constant,
            act.throttle_rate,
        ),
        LanePath::new(
            V::narrow(y[ELEVATOR]),
            c[1].clamp(act.elevator_min, act.elevator_max),
            act.elevator_time_constant,
            act.elevator_rate,
        ),
    ]
}

/// The throttle's and elevator's values `t` s into the paths, widened to the state's precision.
#[inline(always)]
fn actuators_at<V: Vector>(paths: &[LanePath<V>; 2], t: f64) -> [V::Wide; 2] {
    [paths[0].at(t).widen(), paths[1].at(t).widen()]
}

/// Set the actuator entries of the lanes `y` to `values` (from [`actuators_at`]).
#[inline(always)]
fn set_actuators<W: Copy>(y: &mut [W; STATE_DIM], values: &[W; 2]) {
    y[THROTTLE] = values[0];
    y[ELEVATOR] = values[1];
}

/// `y + k·h` over every state entry.
#[inline(always)]
fn axpy<W: Copy + std::ops::Add<Output = W> + std::ops::Mul<f64, Output = W>>(
    y: &[W; STATE_DIM],
    k: &[W; STATE_DIM],
    h: f64,
) -> [W; STATE_DIM] {
    std::array::from_fn(|i| y[i] + k[i] * h)
}

/// Which of the control step's ways ([`crate::integrator::control`]) a kernel call flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    /// The physics steps: a lane is good when its result is finite (and, where the kernel has no
    /// water forces, its hull stayed clear of the water).
    Physics,
    /// The flight step: the hull must also stay clear of the water by [`CLEARANCE_MARGIN`] at
    /// every stage state, even where the kernel covers the water.
    Flight,
    /// The water step: each RK4 step's error estimate must also be within
    /// [`crate::integrator::control::WATER_STEP_TOLERANCE`] less [`WATER_ESTIMATE_BAND`].
    Water,
}

/// Relative band about [`crate::integrator::control::WATER_STEP_TOLERANCE`] in which the kernel
/// leaves the water step's decision to the scalar path: 1e-9, so that the kernel, whose
/// derivatives can differ from the scalar's by a few ulp, keeps or refuses a lane's water step
/// exactly as the scalar path decides (as [`CLEARANCE_MARGIN`] does for the flight step). In
/// f32 the band is below the lanes' resolution and the f32 estimate decides: near the tolerance
/// an f32 lane may keep a step that f64 refuses, or the reverse, within the single-precision
/// gate that `tests/kernel_f32.rs` holds it to.
pub const WATER_ESTIMATE_BAND: f64 = 1e-9;

/// What one kernel call ([`step_lanes`]) gives back: the lanes' new states, which lanes are
/// good, which the scalar path too would fly again in the physics steps, and the derivative at
/// the new states when the call evaluated it.
#[derive(Debug, Clone, Copy)]
pub struct LaneStep<V: Vector> {
    /// The lanes' new states.
    pub state: [V::Wide; STATE_DIM],
    /// Lanes whose result is finite and met the plan's checks.
    pub good: V::Mask,
    /// Lanes the scalar path too would fly again in the physics steps ([`step_lanes`]).
    pub again: V::Mask,
    /// ẏ at `state` (the water step's k₅ = f(t + h, y₁) of its last RK4 step, which is the next
    /// step's k₁, "first same as last"); `None` for the other plans. Meaningful in the good lanes.
    pub end_derivative: Option<[V; STATE_DIM]>,
}

/// `substeps` RK4 steps of `dt` s from the lanes `s` under the commands `c` held over them
/// ([`crate::integrator::rk4_steps`]'s arithmetic: the actuators on their exact paths), the
/// state and the sums in f64 ([`Vector::Wide`]) and the derivative in the lanes' precision,
/// checked as `plan` asks. Returns ([`LaneStep`]) the lanes' new states, which lanes are good
/// (every entry of the result finite and `plan`'s checks met) and which lanes the scalar path too
/// would fly again in the physics steps: for a flight step those whose hull went into the water
/// by more than [`CLEARANCE_MARGIN`] at a stage state, for a water step those whose estimate is
/// beyond the tolerance by more than [`WATER_ESTIMATE_BAND`]. The other lanes that are not good
/// must be recomputed by the scalar path.
///
/// `start_derivative`, when given, is ẏ at `s` (a water step's [`LaneStep::end_derivative`] for
/// these states): it stands for the first RK4 step's k₁ unless the plan checks the clearance at
/// every stage (the flight step, or a kernel without the water's forces), which needs k₁'s own
/// evaluation. The derivative depends on the state alone (the commands enter only the
/// actuators' rates, which the exact paths replace), so the result is the same to the bit.
/// Within a water step of several RK4 steps each step's k₅ is the next one's k₁ the same way.
#[inline(always)]
pub fn step_lanes<V: Vector>(
    k: &FlightConstants,
    s: &[V::Wide; STATE_DIM],
    c: &[V; CONTROL_DIM],
    start_derivative: Option<&[V; STATE_DIM]>,
    dt: f64,
    substeps: usize,
    plan: Plan,
) -> LaneStep<V> {
    use crate::integrator::control::WATER_STEP_TOLERANCE;
    let mut y = *s;
    let mut good = V::Mask::splat(true);
    let mut again = V::Mask::splat(false);
    let check_clear = plan == Plan::Flight || k.water.is_none();
    let mut known = start_derivative.filter(|_| !check_clear).copied();
    let mut end_derivative = None;
    // The four stages in one loop, so that the derivative is compiled once: stage i is evaluated
    // at y + kᵢ₋₁ · OFFSET[i−1] and weighs in by WEIGHT[i], summed as ((k₁ + 2k₂) + 2k₃) + k₄.
    const WEIGHT: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
    let offset = [0.5 * dt, 0.5 * dt, dt];
    for _ in 0..substeps {
        // The paths at the step's two inner times, each taken once: stages 2 and 3 sit at dt/2,
        // stage 4 and the step's end at dt.
        let paths = actuator_paths(k, &y, c);
        let at = [actuators_at(&paths, 0.5 * dt), actuators_at(&paths, dt)];
        let mut stage = y;
        let mut sum = y;
        let mut k4 = [V::splat(0.0); STATE_DIM];
        for i in 0..4 {
            let given = if i == 0 { known.take() } else { None };
            let d = match given {
                Some(d) => d,
                None => {
                    let (d, clear, touched) = derivative(k, &stage.map(V::narrow), c);
                    if check_clear {
                        good = good & clear;
                    }
                    if plan == Plan::Flight {
                        again = again | touched;
                    }
                    d
                }
            };
            if i == 3 {
                k4 = d;
            }
            let ki = d.map(V::widen);
            sum = if i == 0 {
                ki
            } else {
                std::array::from_fn(|j| sum[j] + ki[j] * WEIGHT[i])
            };
            if i < 3 {
                stage = axpy(&y, &ki, offset[i]);
                set_actuators(&mut stage, &at[i / 2]);
            }
        }
        let h = dt / 6.0;
        y = std::array::from_fn(|i| y[i] + sum[i] * h);
        set_actuators(&mut y, &at[1]);
        if plan == Plan::Water {
            // The embedded third-order estimate h/6 (k₄ − k₅), k₅ at the step's end
            // (crate::integrator::control::rk4_error_estimate), against the tolerance on each
            // body state; NaN is neither kept nor refused.
            let (k5, _, _) = derivative(k, &y.map(V::narrow), c);
            let mut within = V::Mask::splat(true);
            let mut beyond = V::Mask::splat(false);
            for j in 0..STATE_DIM {
                let tol = WATER_STEP_TOLERANCE[j];
                if tol.is_finite() {
                    let e = ((k4[j] - k5[j]) * h).abs();
                    within = within & e.le(V::splat(tol * (1.0 - WATER_ESTIMATE_BAND)));
                    beyond = beyond | e.gt(V::splat(tol * (1.0 + WATER_ESTIMATE_BAND)));
                }
            }
            good = good & within;
            again = again | beyond;
            if !check_clear {
                known = Some(k5);
            }
            end_derivative = Some(k5);
        }
        if !good.any() {
            break;
        }
    }
    for v in &y {
        good = good & V::wide_is_finite(*v);
    }
    LaneStep {
        state: y,
        good,
        again,
        end_derivative,
    }
}

/// The lanes of one kernel call: states (f64) and commands in structure-of-arrays form, in the
/// derivative's precision `V` ([`super::F4`] or [`super::F8`]).
#[derive(Debug, Clone, Copy)]
pub struct LaneBlock<V: Vector> {
    /// Entry j of lane l's state: `V::wide_lane(state[j], l)`.
    pub state: [V::Wide; STATE_DIM],
    /// `controls[0]`: throttle commands; `controls[1]`: elevator commands, rad.
    pub controls: [V; CONTROL_DIM],
    /// ẏ at `state`, when the caller knows it (a water step's [`LaneStep::end_derivative`]);
    /// `None` from [`LaneBlock::gather`]. See [`step_lanes`].
    pub derivative: Option<[V; STATE_DIM]>,
}

impl<V: Vector> LaneBlock<V> {
    /// Lanes from `V::LANES` states and commands.
    pub fn gather(states: &[&StateVector], controls: &[(f64, f64)]) -> Self {
        assert!(
            states.len() == V::LANES && controls.len() == V::LANES,
            "one state and command per lane"
        );
        LaneBlock {
            state: std::array::from_fn(|j| V::wide_from_fn(|l| states[l][j])),
            controls: [V::from_fn(|l| controls[l].0), V::from_fn(|l| controls[l].1)],
            derivative: None,
        }
    }

    /// Lane `l`'s state.
    pub fn lane(&self, l: usize) -> StateVector {
        StateVector::from_fn(|j, _| V::wide_lane(self.state[j], l))
    }
}

const _: () = assert!(LANES == 4 && CONTROL_DIM == 2);
