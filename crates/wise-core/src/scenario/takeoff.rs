//! The paper's scripted take-off: from a static float at rest, full throttle and a fixed
//! elevator schedule, with the commands held over each control step (as in the
//! environments) and the physics integrated within it.

use serde::Serialize;

use crate::dynamics::{ForceBreakdown, Model, FORCE_NAMES};
use crate::hydro::hull::clearance;
use crate::integrator::control::FLIGHT_START_CLEARANCE;
use crate::integrator::{flight_step, rk4_steps, water_step, Dopri5, Dopri5Stats};
use crate::smooth::smoothstep;
use crate::state::{earth_velocity, Controls, StateVector, ELEVATOR, H, STATE_NAMES, THETA, THROTTLE, X};

/// The elevator program of the scripted take-off: hold `initial_deg` (nose up to keep the
/// bow out of the water), then rotate smoothly to `rotate_deg` over `ramp_s` from
/// `rotate_at_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ElevatorSchedule {
    /// Elevator held from the start, deg (negative: trailing edge up, nose up).
    pub initial_deg: f64,
    /// Start of the rotation, s.
    pub rotate_at_s: f64,
    /// Elevator after the rotation, deg.
    pub rotate_deg: f64,
    /// Duration of the rotation, s.
    pub ramp_s: f64,
}

impl ElevatorSchedule {
    /// The schedule of the scripted take-off with `wise18`: 5° nose-down elevator while
    /// the hull accelerates through the hump (a low planing trim), then a rotation to neutral
    /// between 16 s and 20 s. (A rotation to 14° nose-up, as before the lattice-fitted ground
    /// effect, pitches the planing hull to a 15° trim, and its resistance holds it at 22 m/s;
    /// the wing lifts the craft at neutral elevator once it is fast enough.)
    pub fn paper() -> Self {
        ElevatorSchedule {
            initial_deg: 5.0,
            rotate_at_s: 16.0,
            rotate_deg: 0.0,
            ramp_s: 4.0,
        }
    }

    /// Elevator command at time `t` (s), rad.
    pub fn at(&self, t: f64) -> f64 {
        let k = smoothstep(t, self.rotate_at_s, self.rotate_at_s + self.ramp_s);
        (self.initial_deg + (self.rotate_deg - self.initial_deg) * k).to_radians()
    }
}

/// How each control step is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stepper {
    /// The engine's control step ([`crate::integrator::control`]: RK4 with the actuators on
    /// their exact paths, and the flight step clear of the water) with this many substeps.
    Rk4 {
        /// Substeps per control step, ≥ 1.
        substeps: usize,
    },
    /// The adaptive reference, restarted at every control step.
    Reference(Dopri5),
}

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TakeoffSpec {
    /// Throttle command (the paper: full).
    pub throttle: f64,
    /// The elevator program.
    pub schedule: ElevatorSchedule,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Control step (commands held over it), s. Default 0.05 (20 Hz).
    pub control_dt: f64,
    /// Integration of each control step.
    pub stepper: Stepper,
    /// CG height that counts as lift-off, m (the paper: 1 m).
    pub liftoff_height_m: f64,
}

/// Default RK4 substeps per 20 Hz control step: dt = 0.025 s, the largest step whose error
/// in height over the whole take-off stays below 0.1 mm against the adaptive reference
/// (`cargo run --release -p wise-core --example step_study`, table in the README).
pub const DEFAULT_SUBSTEPS: usize = 2;

impl TakeoffSpec {
    /// The paper's run: 30 s at full throttle, 20 Hz control, `substeps` RK4 steps each.
    pub fn paper(substeps: usize) -> Self {
        TakeoffSpec {
            throttle: 1.0,
            schedule: ElevatorSchedule::paper(),
            duration_s: 30.0,
            control_dt: 0.05,
            stepper: Stepper::Rk4 { substeps },
            liftoff_height_m: 1.0,
        }
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TakeoffSample {
    /// Time, s.
    pub t: f64,
    /// State.
    pub state: StateVector,
    /// Forces at that state.
    pub forces: ForceBreakdown,
}

/// How long the hull must stay clear of the water for the take-off to count as leaving it, s.
pub const HULL_CLEAR_HOLD_S: f64 = 1.0;

/// The first sample from which the hull stays clear of the water for `hold` seconds: its time,
/// distance and ground speed.
fn hull_clear(model: &Model, samples: &[TakeoffSample], hold: f64) -> Option<(f64, f64, f64)> {
    let mut since: Option<&TakeoffSample> = None;
    for s in samples {
        if crate::task::observation::hull_clearance(model, &s.state) > 0.0 {
            let first = *since.get_or_insert(s);
            if s.t - first.t >= hold - 1e-9 {
                return Some((first.t, first.state[X], earth_velocity(&first.state).0));
            }
        } else {
            since = None;
        }
    }
    None
}

/// The take-off's figures of merit (the JSON the example prints).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TakeoffSummary {
    /// Hydro method name.
    pub hydro: String,
    /// Physics step, s.
    pub dt_s: f64,
    /// Time the CG first reaches the lift-off height, s (None if it never does).
    pub liftoff_time_s: Option<f64>,
    /// Distance run by then, m.
    pub liftoff_distance_m: Option<f64>,
    /// Ground speed then, m/s.
    pub liftoff_speed_ms: Option<f64>,
    /// Time the hull leaves the water: its lowest point above the calm surface, and staying so
    /// for [`HULL_CLEAR_HOLD_S`], s (None if it never does).
    pub hull_clear_time_s: Option<f64>,
    /// Distance run by then, m.
    pub hull_clear_distance_m: Option<f64>,
    /// Ground speed then, m/s.
    pub hull_clear_speed_ms: Option<f64>,
    /// Largest mean dynamic pressure on the wetted bottom over ½ρV² over the run (above 1 is
    /// beyond what water can give).
    pub max_dynamic_pressure_ratio: f64,
    /// Largest pitch over the run, deg.
    pub max_pitch_deg: f64,
    /// Smallest pitch over the run, deg.
    pub min_pitch_deg: f64,
    /// Largest |M| of all water forces, N·m.
    pub max_abs_hydro_moment_nm: f64,
    /// Largest change of the water moment between consecutive physics steps, N·m.
    pub max_hydro_moment_step_nm: f64,
    /// Largest resistance over weight on the water (the hump), and the C_v where it is.
    pub hump_resistance_over_weight: f64,
    /// C_v at the hump.
    pub hump_cv: f64,
    /// Every recorded state and force finite.
    pub all_finite: bool,
    /// Final distance, m.
    pub final_distance_m: f64,
    /// Final height, m.
    pub final_height_m: f64,
    /// Final ground speed, m/s.
    pub final_speed_ms: f64,
    /// The elevator program used.
    pub schedule: ElevatorSchedule,
}

/// A run: its summary and its time history (one sample per physics step for RK4, per
/// control step for the reference).
#[derive(Debug, Clone)]
pub struct TakeoffResult {
    /// Figures of merit.
    pub summary: TakeoffSummary,
    /// Time history.
    pub samples: Vec<TakeoffSample>,
}

impl TakeoffResult {
    /// The time history as CSV: time, the state, then every force of the breakdown.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t");
        for n in STATE_NAMES.iter().chain(FORCE_NAMES.iter()) {
            out.push(',');
            out.push_str(n);
        }
        out.push('\n');
        for s in &self.samples {
            out.push_str(&format!("{}", s.t));
            for v in s.state.iter().chain(s.forces.to_array().iter()) {
                out.push_str(&format!(",{v}"));
            }
            out.push('\n');
        }
        out
    }

    /// Linear interpolation of the state at time `t` inside the history.
    pub fn state_at(&self, t: f64) -> Option<StateVector> {
        let i = self.samples.iter().position(|s| s.t >= t - 1e-12)?;
        if i == 0 {
            return Some(self.samples[0].state);
        }
        let (a, b) = (&self.samples[i - 1], &self.samples[i]);
        let f = (t - a.t) / (b.t - a.t);
        Some(a.state + (b.state - a.state) * f)
    }
}

/// The start of the take-off: static float, at rest, throttle at `throttle`, elevator at
/// `elevator` (rad).
pub fn rest_state(model: &Model, throttle: f64, elevator: f64) -> StateVector {
    let mut s = model.craft.rest_state();
    s[THROTTLE] = throttle;
    s[ELEVATOR] = elevator;
    s
}

/// Run the scripted take-off.
pub fn run_takeoff(model: &Model, spec: &TakeoffSpec) -> TakeoffResult {
    let mut s = rest_state(model, spec.throttle, spec.schedule.at(0.0));
    let steps = (spec.duration_s / spec.control_dt).round() as usize;
    let mut samples = Vec::with_capacity(steps * 8 + 1);
    samples.push(TakeoffSample {
        t: 0.0,
        state: s,
        forces: model.forces(&s),
    });
    let mut stats = Dopri5Stats::default();
    for k in 0..steps {
        let t0 = k as f64 * spec.control_dt;
        let c = Controls::new(spec.throttle, spec.schedule.at(t0));
        let f = |y: &StateVector| model.derivatives(y, &c);
        match spec.stepper {
            Stepper::Rk4 { substeps } => {
                // The engine's control step (crate::integrator::control), sampled at each of its
                // RK4 steps.
                let dt = spec.control_dt / substeps as f64;
                let act = &model.craft.actuators;
                let corners = &model.craft.keel_corners;
                let clear = |y: &StateVector| clearance(corners, y) >= 0.0;
                let flown = if clearance(corners, &s) >= FLIGHT_START_CLEARANCE {
                    flight_step(|_, y| f(y), &clear, act, &c, &s, dt, substeps)
                } else {
                    water_step(|_, y| f(y), act, &c, &s, dt, substeps)
                };
                if let Some(next) = flown {
                    s = next;
                    samples.push(TakeoffSample {
                        t: t0 + spec.control_dt,
                        state: s,
                        forces: model.forces(&s),
                    });
                } else {
                    for j in 0..substeps {
                        s = rk4_steps(|_, y| f(y), act, &c, &s, dt, 1);
                        samples.push(TakeoffSample {
                            t: t0 + (j + 1) as f64 * dt,
                            state: s,
                            forces: model.forces(&s),
                        });
                    }
                }
            }
            Stepper::Reference(ref integ) => {
                s = integ.integrate(f, &s, spec.control_dt, &mut stats);
                samples.push(TakeoffSample {
                    t: t0 + spec.control_dt,
                    state: s,
                    forces: model.forces(&s),
                });
            }
        }
        if !s.iter().all(|v| v.is_finite()) {
            break;
        }
    }
    let dt = match spec.stepper {
        Stepper::Rk4 { substeps } => spec.control_dt / substeps as f64,
        Stepper::Reference(_) => 0.0,
    };
    let summary = summarise(model, spec, &samples, dt);
    TakeoffResult { summary, samples }
}

fn summarise(model: &Model, spec: &TakeoffSpec, samples: &[TakeoffSample], dt: f64) -> TakeoffSummary {
    let weight = model.craft.mass() * model.env.gravity;
    let mut liftoff = None;
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.state[H] < spec.liftoff_height_m && b.state[H] >= spec.liftoff_height_m {
            let f = (spec.liftoff_height_m - a.state[H]) / (b.state[H] - a.state[H]);
            let lerp = |x: f64, y: f64| x + (y - x) * f;
            let va = earth_velocity(&a.state).0;
            let vb = earth_velocity(&b.state).0;
            liftoff = Some((lerp(a.t, b.t), lerp(a.state[X], b.state[X]), lerp(va, vb)));
            break;
        }
    }
    let mut max_pitch = f64::NEG_INFINITY;
    let mut min_pitch = f64::INFINITY;
    let mut max_m = 0.0_f64;
    let mut max_dm = 0.0_f64;
    let mut hump = (0.0_f64, 0.0_f64);
    let mut all_finite = true;
    let mut prev_m: Option<f64> = None;
    let mut max_pressure = 0.0_f64;
    for s in samples {
        max_pressure = max_pressure.max(s.forces.dynamic_pressure_ratio);
        all_finite &= s.state.iter().all(|v| v.is_finite()) && s.forces.to_array().iter().all(|v| v.is_finite());
        max_pitch = max_pitch.max(s.state[THETA].to_degrees());
        min_pitch = min_pitch.min(s.state[THETA].to_degrees());
        let hydro = s.forces.hydro();
        max_m = max_m.max(hydro.m.abs());
        if let Some(p) = prev_m {
            max_dm = max_dm.max((hydro.m - p).abs());
        }
        prev_m = Some(hydro.m);
        let resistance = -hydro.to_earth(s.state[THETA]).0 / weight;
        let before_liftoff = liftoff.is_none_or(|(t, _, _)| s.t <= t);
        if before_liftoff && resistance > hump.0 {
            hump = (resistance, s.forces.cv);
        }
    }
    let last = samples.last().expect("at least the initial sample");
    let clear = hull_clear(model, samples, HULL_CLEAR_HOLD_S);
    TakeoffSummary {
        hydro: model.hydro.name().to_string(),
        dt_s: dt,
        liftoff_time_s: liftoff.map(|l| l.0),
        liftoff_distance_m: liftoff.map(|l| l.1),
        liftoff_speed_ms: liftoff.map(|l| l.2),
        hull_clear_time_s: clear.map(|c| c.0),
        hull_clear_distance_m: clear.map(|c| c.1),
        hull_clear_speed_ms: clear.map(|c| c.2),
        max_dynamic_pressure_ratio: max_pressure,
        max_pitch_deg: max_pitch,
        min_pitch_deg: min_pitch,
        max_abs_hydro_moment_nm: max_m,
        max_hydro_moment_step_nm: max_dm,
        hump_resistance_over_weight: hump.0,
        hump_cv: hump.1,
        all_finite,
        final_distance_m: last.state[X],
        final_height_m: last.state[H],
        final_speed_ms: earth_velocity(&last.state).0,
        schedule: spec.schedule,
    }
}

/// The summary as one line of JSON (what the `takeoff` example prints).
pub fn summary_json(summary: &TakeoffSummary) -> String {
    serde_json::to_string(summary).expect("a summary of finite numbers serialises")
}
