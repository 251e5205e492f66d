//! The engine itself: storage, stepping, resets, rollouts, snapshots.

use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::StartDistribution;
use crate::dynamics::{ForceBreakdown, Model};
use crate::error::{Result, WiseError};
use crate::hydro::hull::clearance;
use crate::integrator::control::{control_step, long_substeps, Start, FLIGHT_START_CLEARANCE};
use crate::kernel::{
    FlightKernel, Isa, LaneBlock, LaneMask, LaneStep, Plan, Precision, Regime, Vector, F4, F8, LANES, LANES32,
};
use crate::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM};
use crate::variation::{RandomizeConfig, Variation};
use crate::weather::{air_relative_velocity, Weather, WeatherConfig};

/// Below this many craft a step of craft on the scalar path (weather, varied craft, the kernel
/// off) runs on the calling thread by default: the pool's fork and join cost about 10 µs a step,
/// which two threads earn back from 16 craft in flight (1.14×) and from 4–8 on the water
/// (1.03–1.31×); at 8 in flight they would lose (0.82×). Measured by
/// `python benchmarks/bench_threshold.py` before the kernel, when every craft took the scalar
/// path. [`BatchEngine::set_serial_below`] moves it per engine.
pub const SERIAL_BELOW: usize = 16;
/// Below this many craft a step runs on the calling thread by default when the engine's craft go
/// through the SIMD kernel (calm, the file's craft, the kernel on): a craft-step costs two to
/// four times less there, so the pool pays later. Two threads earn back their fork and join from
/// 64 craft in flight (0.99–1.31× at 64–128; 0.80–0.81× at 32–48) and break even on the water
/// at 24–48 (0.95–1.03×; 1.34× at 64) (`benchmarks/threshold.md`): at 64 the take-off's batches
/// of 32–63 lose at most 3 % on one thread, where a threshold of 32 would make flight's batches
/// of 32–63 take a quarter longer.
pub const SERIAL_BELOW_KERNEL: usize = 64;
/// Most craft per parallel work item (fewer in small batches, so that every thread gets
/// some: at least about four items per thread).
const CHUNK: usize = 32;

/// The smallest work item for `n` craft on `threads` threads.
fn min_len(n: usize, threads: usize) -> usize {
    (n / (4 * threads.max(1))).clamp(1, CHUNK)
}

/// Craft per block of a staged step ([`BatchEngine::for_each_craft_staged`]) for `n` craft on
/// `threads` threads: as [`min_len`], but at least one kernel group of `lanes` craft. Where the
/// blocks fall changes no result (a craft's step depends on its own state only).
fn block_len(n: usize, threads: usize, lanes: usize) -> usize {
    (n / (4 * threads.max(1))).clamp(lanes, CHUNK)
}
/// Largest batch, craft.
pub const MAX_CRAFT: usize = 1 << 22;
/// Largest number of physics steps per control step.
pub const MAX_SUBSTEPS: usize = 10_000;
/// Largest worker pool, threads.
pub const MAX_THREADS: usize = 256;
/// Physics steps (craft × substeps) done between two checks for an interruption: about
/// 0.1 s of one core on the first release's hull model.
pub const WORK_PER_BLOCK: usize = 1 << 16;

/// Asked between blocks of a long call; `true` stops the call (with [`WiseError::Interrupted`]).
pub type Interrupt<'a> = &'a mut dyn FnMut() -> bool;

/// How the engine integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchConfig {
    /// Number of craft, 1 ..= [`MAX_CRAFT`].
    pub num_craft: usize,
    /// Physics step, s, in (0, 1]. Default 0.025 (the step study).
    pub dt: f64,
    /// Physics steps per control step, 1 ..= [`MAX_SUBSTEPS`]. Default 2 (20 Hz control).
    pub substeps: usize,
    /// Worker threads of the engine's own pool, 1 ..= [`MAX_THREADS`]; `None`: all cores.
    pub num_threads: Option<usize>,
    /// Seed of the per-craft random streams.
    pub seed: u64,
}

impl Default for BatchConfig {
    fn default() -> Self {
        BatchConfig {
            num_craft: 1,
            dt: DEFAULT_DT,
            substeps: DEFAULT_SUBSTEPS,
            num_threads: None,
            seed: 0,
        }
    }
}

/// Default physics step, s (the step study in the README).
pub const DEFAULT_DT: f64 = 0.025;
/// Default physics steps per control step (20 Hz control at [`DEFAULT_DT`]).
pub const DEFAULT_SUBSTEPS: usize = 2;

impl BatchConfig {
    /// Check every field; `num_craft_name` is the argument name reported for the batch size.
    pub fn validate(&self, num_craft_name: &str) -> Result<()> {
        check_count(num_craft_name, self.num_craft, MAX_CRAFT)?;
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(WiseError::argument(
                "dt",
                format!("must be in (0, 1] s, got {}", self.dt),
            ));
        }
        check_count("substeps", self.substeps, MAX_SUBSTEPS)?;
        if let Some(t) = self.num_threads {
            check_count("num_threads", t, MAX_THREADS)?;
        }
        Ok(())
    }
}

/// `value` must be in 1 ..= `max`.
pub fn check_count(name: &str, value: usize, max: usize) -> Result<()> {
    if value < 1 || value > max {
        return Err(WiseError::argument(
            name,
            format!("must be between 1 and {max}, got {value}"),
        ));
    }
    Ok(())
}

/// The random stream of craft `index` under `seed`: ChaCha8 keyed by the seed, on the
/// craft's own 64-bit stream. A craft seeded on its own (Gymnasium's per-environment seed)
/// runs on stream 0 of its seed.
pub fn craft_rng(seed: u64, index: usize) -> ChaCha8Rng {
    use rand::SeedableRng;
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(index as u64);
    r
}

/// Advance one craft, varied by `var`, by one control step of `substeps` physics steps of
/// `dt` in its weather ([`crate::integrator::control`]: the actuators on their exact paths, the
/// flight step while the hull is clear of calm water and the water step on it); `false` (and
/// the state and weather left as they were) if the result is not finite. A craft with weather
/// then advances its clock and turbulence from its stream (calm craft draw nothing).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance(
    model: &Model,
    s: &mut StateVector,
    weather: &mut Weather,
    var: &Variation,
    rng: &mut ChaCha8Rng,
    c: &Controls,
    dt: f64,
    substeps: usize,
) -> bool {
    let corners = &model.craft.keel_corners;
    let clear = |x: &StateVector| clearance(corners, x) >= 0.0;
    // Over a sea the surface is not the calm plane the clearance is measured from.
    let start = if weather.sea().is_some() {
        Start::Sea
    } else if clearance(corners, s) >= FLIGHT_START_CLEARANCE {
        Start::Clear(&clear)
    } else {
        Start::CalmWater
    };
    let act = &model.craft.actuators;
    let y = if weather.is_calm() && var.is_nominal() {
        control_step(|_, x| model.derivatives(x, c), start, act, c, s, dt, substeps)
    } else {
        let w = &*weather;
        control_step(
            |t, x| model.derivatives_varied(x, c, &w.local(t), var),
            start,
            act,
            c,
            s,
            dt,
            substeps,
        )
    };
    if !y.iter().all(|v| v.is_finite()) {
        return false;
    }
    *s = y;
    if !weather.is_calm() {
        let (st, ct) = y[crate::state::THETA].sin_cos();
        let local = weather.local(dt * substeps as f64);
        let height = model.craft.wing_height_sc(y[crate::state::H], st, ct);
        let (ua, wa) = air_relative_velocity(&y, st, ct, model.env.head_wind, &local, height);
        weather.advance(&y, (ua * ua + wa * wa).sqrt(), dt * substeps as f64, rng);
    }
    true
}

/// What the parallel iteration over craft yields: index, ((((state, fault flag), stream),
/// weather), variation), (extra, input).
type Parts<'a, T, I> = (
    usize,
    (
        (
            (
                ((&'a mut StateVector, &'a mut bool), &'a mut ChaCha8Rng),
                &'a mut Weather,
            ),
            &'a mut Variation,
        ),
        (&'a mut T, &'a I),
    ),
);

/// What the parallel iteration over blocks yields: block number, (((((states, fault flags),
/// streams), weather), variations), known derivatives), ((extras, inputs), the block's part of
/// the sink).
type BlockParts<'a, T, I, S> = (
    usize,
    (
        (
            (
                (
                    ((&'a mut [StateVector], &'a mut [bool]), &'a mut [ChaCha8Rng]),
                    &'a mut [Weather],
                ),
                &'a mut [Variation],
            ),
            &'a mut [Option<KnownDerivative>],
        ),
        ((&'a mut [T], &'a [I]), S),
    ),
);

/// ẏ at a craft's state as the SIMD kernel evaluated it at the end of a kept water step (its
/// k₅, [`crate::kernel::flight::LaneStep::end_derivative`]), kept so that the craft's next
/// kernel step takes it for its first k₁ instead of evaluating it again ("first same as last").
/// It holds for the state it was evaluated at, whatever happened to the craft since: the
/// kernel's derivative depends on the state alone (the model, its kernel and the precision are
/// fixed, and [`BatchEngine::set_precision`] forgets every one), so a kernel step takes it only
/// while the craft's state is that one to the bit, and a reset, a restored snapshot or a step
/// on the scalar path that moves the state leaves it unused. The results are the same to the bit
/// as without it (`tests/kernel_water.rs`, `tests/kernel_episodes.rs`).
#[derive(Debug, Clone, Copy)]
struct KnownDerivative {
    /// The state, entry by entry as bits.
    state: [u64; STATE_DIM],
    /// ẏ there, in the kernel's precision (f32 values are held exactly).
    derivative: [f64; STATE_DIM],
}

impl KnownDerivative {
    fn bits(s: &StateVector) -> [u64; STATE_DIM] {
        std::array::from_fn(|j| s[j].to_bits())
    }

    /// Whether it was evaluated at `s`.
    fn holds_at(&self, s: &StateVector) -> bool {
        self.state == Self::bits(s)
    }
}

/// Where a staged step writes each craft's results as it finishes it, inside the same
/// parallel pass: split by craft, so that each block of craft writes its own part. `()` is
/// no sink; `Some(rows)` a sink, `None` none.
pub trait Sink: Send + Sized {
    /// The part of the first `craft` craft, and the rest.
    fn split_at(self, craft: usize) -> (Self, Self);
}

impl Sink for () {
    fn split_at(self, _craft: usize) -> ((), ()) {
        ((), ())
    }
}

impl<S: Sink> Sink for Option<S> {
    fn split_at(self, craft: usize) -> (Self, Self) {
        match self {
            Some(s) => {
                let (a, b) = s.split_at(craft);
                (Some(a), Some(b))
            }
            None => (None, None),
        }
    }
}

/// A block of consecutive craft of the engine, lent to the work of a staged step.
struct Block<'a> {
    /// Index of its first craft in the batch.
    first: usize,
    states: &'a mut [StateVector],
    faulted: &'a mut [bool],
    rngs: &'a mut [ChaCha8Rng],
    weather: &'a mut [Weather],
    variations: &'a mut [Variation],
    /// The derivatives the kernel's last water steps left at the craft's states.
    known: &'a mut [Option<KnownDerivative>],
    weather_config: Option<&'a WeatherConfig>,
    randomize: Option<&'a RandomizeConfig>,
}

impl Block<'_> {
    fn len(&self) -> usize {
        self.states.len()
    }

    /// Its craft `k`.
    fn craft(&mut self, k: usize) -> CraftMut<'_> {
        CraftMut {
            index: self.first + k,
            state: &mut self.states[k],
            faulted: &mut self.faulted[k],
            rng: &mut self.rngs[k],
            weather: &mut self.weather[k],
            weather_config: self.weather_config,
            variation: &mut self.variations[k],
            randomize: self.randomize,
        }
    }
}

/// How a kernel group flies the control step ([`crate::integrator::control`]), the index of
/// its slot in [`Groups`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Way {
    /// The flight step (craft starting clear of the water).
    Flight = 0,
    /// The water step (craft starting on the water).
    Water = 1,
    /// The physics steps (a long step refused, or none longer than them).
    Physics = 2,
}

/// The kernel's three groups of craft being filled ([`Way`] as index), each up to `width`.
struct Groups {
    craft: [[usize; LANES32]; 3],
    used: [usize; 3],
    /// Craft per kernel call.
    width: usize,
}

/// Craft handed back by a kernel call, to be stepped again in the physics steps.
#[derive(Default)]
struct Requeued {
    craft: [usize; LANES32],
    len: usize,
}

impl IntoIterator for Requeued {
    type Item = usize;
    type IntoIter = std::iter::Take<std::array::IntoIter<usize, LANES32>>;
    fn into_iter(self) -> Self::IntoIter {
        self.craft.into_iter().take(self.len)
    }
}

/// How the engine advances craft by one control step: the model, the step, and the SIMD
/// kernel when it is on.
struct Stepper<'a> {
    model: &'a Model,
    kernel: Option<&'a FlightKernel>,
    /// The kernel's precision (its craft per group).
    precision: Precision,
    dt: f64,
    substeps: usize,
}

impl Stepper<'_> {
    /// The kernel's group of craft `k` of `b`, `None` when it does not go to the kernel: the
    /// kernel is on and covers the model, and the craft is not held, in calm weather, the file's
    /// craft, and in a state the kernel takes ([`crate::kernel::FlightConstants::regime`]: any
    /// with the `planing` hull, otherwise one clear of the water). Its own state decides,
    /// nothing else.
    fn kernel_group(&self, b: &Block<'_>, k: usize) -> Option<Regime> {
        let kernel = self.kernel?;
        if b.faulted[k] || !b.weather[k].is_calm() || !b.variations[k].is_nominal() {
            return None;
        }
        kernel.constants().regime(&b.states[k])
    }

    /// The way a craft of `regime` flies its control step in the kernel: the flight or the water
    /// step, or the physics steps when those are no longer (`substeps` = 1).
    fn way(&self, regime: Regime) -> Way {
        match regime {
            _ if long_substeps(self.substeps) >= self.substeps => Way::Physics,
            Regime::Clear => Way::Flight,
            Regime::Wet => Way::Water,
        }
    }

    /// Advance every craft `k` of `b` with `controls[k]` given: those the kernel takes four at a
    /// time (eight in f32), grouped by the way they fly ([`Way`]: craft starting on the water apart
    /// from those clear of it, so that a group of flying craft skips the water's equations), each
    /// group's last padded with copies of its first lane, whose results are dropped; the others,
    /// and any lane the kernel refuses, by [`CraftMut::advance`].
    ///
    /// A craft whose flight step met the water or whose water step was refused
    /// ([`crate::integrator::control`]) joins the group of the physics steps, to be flown again
    /// from its start by the kernel when it covers the water.
    fn advance(&self, b: &mut Block<'_>, controls: &[Option<Controls>]) {
        let width = self.precision.lanes();
        let mut groups = Groups {
            craft: [[0usize; LANES32]; 3],
            used: [0usize; 3],
            width,
        };
        for (k, c) in controls.iter().enumerate() {
            let Some(c) = c else { continue };
            if let Some(regime) = self.kernel_group(b, k) {
                self.join(b, &mut groups, self.way(regime), k, controls);
            } else {
                b.craft(k).advance(self.model, c, self.dt, self.substeps);
            }
        }
        // The long steps first: the craft they refuse join the physics steps.
        for way in [Way::Flight, Way::Water, Way::Physics] {
            let w = way as usize;
            let n = std::mem::take(&mut groups.used[w]);
            if n > 0 {
                let group = groups.craft[w];
                for k in self.advance_group(b, way, &group[..width], n, controls) {
                    self.join(b, &mut groups, Way::Physics, k, controls);
                }
            }
        }
    }

    /// Add craft `k` to the kernel's group of `way`, and step the group once it is full (the
    /// craft it sends back from a long step joining the physics steps in turn).
    fn join(&self, b: &mut Block<'_>, groups: &mut Groups, way: Way, k: usize, controls: &[Option<Controls>]) {
        let w = way as usize;
        groups.craft[w][groups.used[w]] = k;
        groups.used[w] += 1;
        if groups.used[w] == groups.width {
            groups.used[w] = 0;
            let group = groups.craft[w];
            for again in self.advance_group(b, way, &group[..groups.width], groups.width, controls) {
                self.join(b, groups, Way::Physics, again, controls);
            }
        }
    }

    /// The kernel's step of the craft `group[..used]` of `b`, all flying `way`: the flight or
    /// the water step ([`crate::integrator::control`]), or `substeps` steps of `dt`. A lane it
    /// refuses (a non-finite result, the hull reached the water where the kernel has no water
    /// forces or in the flight step, or a water step within the band of its tolerance) is done
    /// again by the scalar path from its start state, which the kernel left untouched.
    ///
    /// Returns the craft of a flight step whose hull went into the water by more than the
    /// kernel's margin when the kernel covers the water, and of a water step whose estimate was
    /// beyond its tolerance: the scalar path too would fly them again in `substeps` steps, and
    /// the caller gives them to the kernel's group of the physics steps.
    fn advance_group(
        &self,
        b: &mut Block<'_>,
        way: Way,
        group: &[usize],
        used: usize,
        controls: &[Option<Controls>],
    ) -> Requeued {
        let long = long_substeps(self.substeps);
        let long_dt = self.dt * self.substeps as f64 / long as f64;
        let plan = match way {
            Way::Flight => (long_dt, long, Plan::Flight),
            Way::Water => (long_dt, long, Plan::Water),
            Way::Physics => (self.dt, self.substeps, Plan::Physics),
        };
        match self.precision {
            Precision::F64 => self.advance_lanes::<F4, LANES>(b, group, used, controls, plan, FlightKernel::step_with),
            Precision::F32 => {
                self.advance_lanes::<F8, LANES32>(b, group, used, controls, plan, FlightKernel::step32_with)
            }
        }
    }

    /// [`Stepper::advance_group`] in the precision of `V`, whose kernel call is `step`.
    #[inline(always)]
    fn advance_lanes<V: Vector, const L: usize>(
        &self,
        b: &mut Block<'_>,
        group: &[usize],
        used: usize,
        controls: &[Option<Controls>],
        (dt, substeps, plan): (f64, usize, Plan),
        step: impl Fn(&FlightKernel, &LaneBlock<V>, f64, usize, Plan) -> LaneStep<V>,
    ) -> Requeued {
        let kernel = self.kernel.expect("only called with a kernel");
        let craft = |l: usize| group[if l < used { l } else { 0 }];
        let command = |l: usize| controls[craft(l)].expect("a craft with commands");
        let states: [&StateVector; L] = std::array::from_fn(|l| &b.states[craft(l)]);
        let commands: [(f64, f64); L] = std::array::from_fn(|l| (command(l).throttle, command(l).elevator));
        let mut lanes = LaneBlock::<V>::gather(&states, &commands);
        // Every lane's k₁ where the last water step left it at this state (the padding repeats
        // lane 0); otherwise the kernel evaluates them all.
        let known: [Option<&KnownDerivative>; L] =
            std::array::from_fn(|l| b.known[craft(l)].as_ref().filter(|d| d.holds_at(states[l])));
        if known.iter().all(Option::is_some) {
            lanes.derivative = Some(std::array::from_fn(|j| {
                V::from_fn(|l| known[l].map_or(f64::NAN, |d| d.derivative[j]))
            }));
        }
        let r = step(kernel, &lanes, dt, substeps, plan);
        let requeue = plan != Plan::Physics && kernel.constants().covers_water();
        let mut again = Requeued::default();
        for (l, &k) in group.iter().enumerate().take(used) {
            if r.good.lane(l) {
                let state = StateVector::from_fn(|j, _| V::wide_lane(r.state[j], l));
                b.known[k] = r.end_derivative.map(|d| KnownDerivative {
                    state: KnownDerivative::bits(&state),
                    derivative: std::array::from_fn(|j| d[j].lane(l)),
                });
                b.states[k] = state;
            } else if requeue && r.again.lane(l) {
                again.craft[again.len] = k;
                again.len += 1;
            } else {
                b.craft(k).advance(self.model, &command(l), self.dt, self.substeps);
            }
        }
        again
    }
}

/// One craft's part of the engine, lent to per-craft work.
#[derive(Debug)]
pub struct CraftMut<'a> {
    /// Index in the batch.
    pub index: usize,
    /// Its state.
    pub state: &'a mut StateVector,
    /// Held because its state turned non-finite.
    pub faulted: &'a mut bool,
    /// Its random stream.
    pub rng: &'a mut ChaCha8Rng,
    /// Its weather.
    pub weather: &'a mut Weather,
    /// The weather every craft's episode is drawn from (`None`: calm).
    pub weather_config: Option<&'a WeatherConfig>,
    /// How the craft departs from its file this episode.
    pub variation: &'a mut Variation,
    /// The ranges every craft's variation is drawn from (`None`: the file's craft).
    pub randomize: Option<&'a RandomizeConfig>,
}

impl CraftMut<'_> {
    /// Draw what a new episode meets from the craft's stream, for its current state as the
    /// start: its weather, then its variation (calm, the file's craft and no draw when the
    /// engine has neither).
    pub fn new_episode(&mut self, model: &Model) {
        *self.weather = match self.weather_config {
            None => Weather::calm(),
            Some(cfg) => Weather::draw(cfg, &model.craft, model.env.gravity, self.state, self.rng)
                .expect("the weather configuration was checked when it was set"),
        };
        *self.variation = self.randomize.map_or(Variation::NOMINAL, |r| r.draw(self.rng));
    }

    /// One control step of `substeps` RK4 steps of `dt` s under `controls` in the craft's
    /// weather, unless it is held; a craft whose state would turn non-finite is held.
    #[inline]
    pub fn advance(&mut self, model: &Model, controls: &Controls, dt: f64, substeps: usize) {
        if !*self.faulted
            && !advance(
                model,
                self.state,
                self.weather,
                self.variation,
                self.rng,
                controls,
                dt,
                substeps,
            )
        {
            *self.faulted = true;
        }
    }
}

/// The engine's part of a snapshot: chosen craft's states, fault flags, stream positions,
/// weather (sea realisation, clock and turbulence state) and variations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineSnapshot {
    /// The craft indices it holds, in order.
    pub craft: Vec<usize>,
    states: Vec<[f64; STATE_DIM]>,
    faulted: Vec<bool>,
    rngs: Vec<ChaCha8Rng>,
    weather: Vec<Weather>,
    variations: Vec<Variation>,
}

impl EngineSnapshot {
    /// Number of craft held.
    pub fn len(&self) -> usize {
        self.craft.len()
    }

    /// Whether it holds no craft.
    pub fn is_empty(&self) -> bool {
        self.craft.is_empty()
    }
}

/// Many craft of one type, stepped together.
pub struct BatchEngine {
    model: Model,
    config: BatchConfig,
    states: Vec<StateVector>,
    faulted: Vec<bool>,
    rngs: Vec<ChaCha8Rng>,
    weather: Vec<Weather>,
    weather_config: Option<WeatherConfig>,
    variations: Vec<Variation>,
    randomize: Option<RandomizeConfig>,
    start: StartDistribution,
    pool: rayon::ThreadPool,
    /// Batches smaller than this run on the calling thread (`None`: the default of the path the
    /// craft take, [`BatchEngine::serial_below`]).
    serial_below: Option<usize>,
    /// The SIMD kernel of the model (`None`: the model is not one it covers).
    kernel: Option<FlightKernel>,
    /// Whether steps use the kernel where it applies (default true).
    use_kernel: bool,
    /// The kernel's precision (default f64).
    precision: Precision,
    /// Per craft, the derivative the kernel's last water step left at its state.
    known: Vec<Option<KnownDerivative>>,
}

impl std::fmt::Debug for BatchEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BatchEngine")
            .field("config", &self.config)
            .field("threads", &self.pool.current_num_threads())
            .field("kernel", &self.kernel_isa())
            .finish()
    }
}

fn check_controls(controls: &[Controls], n: usize) -> Result<()> {
    if controls.len() != n {
        return Err(WiseError::argument(
            "controls",
            format!("expected {n} rows (one per craft), got {}", controls.len()),
        ));
    }
    if let Some(i) = controls
        .iter()
        .position(|c| !(c.throttle.is_finite() && c.elevator.is_finite()))
    {
        return Err(WiseError::argument(
            "controls",
            format!(
                "row {i} is not finite ({:?}, {:?})",
                controls[i].throttle, controls[i].elevator
            ),
        ));
    }
    Ok(())
}

/// Which craft a mask selects, checked against the batch size.
fn selected(mask: Option<&[bool]>, n: usize, name: &str) -> Result<Vec<usize>> {
    match mask {
        Some(m) if m.len() != n => Err(WiseError::argument(
            name,
            format!("expected {n} entries (one per craft), got {}", m.len()),
        )),
        Some(m) => Ok((0..n).filter(|&i| m[i]).collect()),
        None => Ok((0..n).collect()),
    }
}

impl BatchEngine {
    /// An engine of `config.num_craft` craft of `model`, all at the static float at rest.
    pub fn new(model: Model, config: BatchConfig) -> Result<Self> {
        Self::named(model, config, "num_craft")
    }

    /// As [`BatchEngine::new`], naming the batch size `num_craft_name` in errors.
    pub fn named(model: Model, config: BatchConfig, num_craft_name: &str) -> Result<Self> {
        config.validate(num_craft_name)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(config.num_threads.unwrap_or(0))
            .thread_name(|i| format!("wise-batch-{i}"))
            .build()
            .map_err(|e| WiseError::argument("num_threads", e.to_string()))?;
        let rest = model.craft.rest_state();
        let n = config.num_craft;
        Ok(BatchEngine {
            states: vec![rest; n],
            faulted: vec![false; n],
            rngs: (0..n).map(|i| craft_rng(config.seed, i)).collect(),
            weather: vec![Weather::calm(); n],
            weather_config: None,
            variations: vec![Variation::NOMINAL; n],
            randomize: None,
            start: StartDistribution::default(),
            kernel: FlightKernel::new(&model),
            use_kernel: true,
            precision: Precision::F64,
            known: vec![None; n],
            model,
            config,
            pool,
            serial_below: None,
        })
    }

    /// The model every craft follows.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The configuration.
    pub fn config(&self) -> &BatchConfig {
        &self.config
    }

    /// Number of craft.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always false: an engine has at least one craft.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Worker threads of the engine's pool.
    pub fn num_threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Batches smaller than `craft` run on the calling thread, larger ones on the pool, from now
    /// on whatever path the craft take; a tuning knob (it changes no result, only where the work
    /// runs), for benchmarks that measure the threshold. Values below 1 count as 1.
    pub fn set_serial_below(&mut self, craft: usize) {
        self.serial_below = Some(craft.max(1));
    }

    /// Batches smaller than this many craft run on the calling thread: the value given to
    /// [`BatchEngine::set_serial_below`], otherwise [`SERIAL_BELOW_KERNEL`] when the craft go
    /// through the SIMD kernel (it is on and covers the model, the weather calm, the craft the
    /// file's) and [`SERIAL_BELOW`] when they take the scalar path.
    pub fn serial_below(&self) -> usize {
        self.serial_below.unwrap_or_else(|| {
            if self.active_kernel().is_some() && self.weather_config.is_none() && self.randomize.is_none() {
                SERIAL_BELOW_KERNEL
            } else {
                SERIAL_BELOW
            }
        })
    }

    /// Whether steps and rollouts run the calm craft of the file four at a time through the SIMD
    /// kernel ([`crate::kernel`]: in free flight, and on the water with the `planing` hull;
    /// default true) or every craft through the scalar path (the reference). The two agree to
    /// about 1e-15 relative per step (`tests/kernel_step.rs`, `tests/kernel_water.rs`); either way a craft's trajectory depends only on its own state,
    /// seed and actions. A switch for benchmarks and tests that compare the two.
    pub fn set_kernel(&mut self, enabled: bool) {
        self.use_kernel = enabled;
    }

    /// The precision the SIMD kernel evaluates the derivative in ([`Precision`]; default f64):
    /// in f32 it takes eight craft a call, and its craft stay within 1e-4 m of f64 over the
    /// take-off and the flight (`tests/kernel_f32.rs`). The state and the RK4 sums are f64 in
    /// both, and the scalar path is f64 always. A craft's trajectory still depends only on its
    /// own state, seed and actions.
    pub fn set_precision(&mut self, precision: Precision) {
        if precision != self.precision {
            self.known.fill(None);
        }
        self.precision = precision;
    }

    /// The kernel's precision.
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// The instruction set the SIMD kernel runs on, `None` when steps use the scalar path only
    /// (switched off by [`BatchEngine::set_kernel`], or a model the kernel does not cover).
    pub fn kernel_isa(&self) -> Option<Isa> {
        self.active_kernel().map(FlightKernel::isa)
    }

    fn active_kernel(&self) -> Option<&FlightKernel> {
        self.kernel.as_ref().filter(|_| self.use_kernel)
    }

    /// Run `work` inside the engine's pool (its parallel iterators use the pool's threads).
    pub fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        self.pool.install(work)
    }

    /// Control step, s: dt × substeps.
    pub fn control_dt(&self) -> f64 {
        self.config.dt * self.config.substeps as f64
    }

    /// The states, one per craft.
    pub fn states(&self) -> &[StateVector] {
        &self.states
    }

    /// Which craft have been held because their state turned non-finite.
    pub fn faulted(&self) -> &[bool] {
        &self.faulted
    }

    /// The weather every craft's episode is drawn from at its next reset (`None` or a calm
    /// configuration: calm water and still air), checked. The craft keep their current
    /// weather until they are reset.
    pub fn set_weather(&mut self, config: Option<WeatherConfig>) -> Result<()> {
        if let Some(c) = &config {
            c.validate()?;
        }
        self.weather_config = config.filter(|c| !c.is_calm());
        Ok(())
    }

    /// The weather configuration (`None`: calm).
    pub fn weather_config(&self) -> Option<&WeatherConfig> {
        self.weather_config.as_ref()
    }

    /// Each craft's weather.
    pub fn weather(&self) -> &[Weather] {
        &self.weather
    }

    /// The ranges every craft's variation is drawn from at its next reset (`None` or nominal
    /// ranges: the file's craft), checked. The craft keep their current variation until they
    /// are reset.
    pub fn set_randomize(&mut self, config: Option<RandomizeConfig>) -> Result<()> {
        if let Some(c) = &config {
            c.validate()?;
        }
        self.randomize = config.filter(|c| !c.is_nominal());
        Ok(())
    }

    /// The randomisation ranges (`None`: the file's craft).
    pub fn randomize(&self) -> Option<&RandomizeConfig> {
        self.randomize.as_ref()
    }

    /// Each craft's variation this episode.
    pub fn variations(&self) -> &[Variation] {
        &self.variations
    }

    /// The distribution sampled by [`BatchEngine::reset_sampled`].
    pub fn set_start_distribution(&mut self, start: StartDistribution) {
        self.start = start;
    }

    /// Write the states into `out` (`num_craft × STATE_DIM`, row-major).
    pub fn copy_states_to(&self, out: &mut [f64]) {
        for (row, s) in out.chunks_exact_mut(STATE_DIM).zip(&self.states) {
            row.copy_from_slice(s.as_slice());
        }
    }

    /// Set the craft selected by `mask` (all if `None`) to the rows of `states`
    /// (`num_craft × STATE_DIM`, row-major; rows of unselected craft are ignored).
    /// Clears their fault flags.
    pub fn reset_to(&mut self, states: &[f64], mask: Option<&[bool]>) -> Result<()> {
        let chosen = selected(mask, self.len(), "mask")?;
        if states.len() != self.len() * STATE_DIM {
            return Err(WiseError::argument(
                "state",
                format!("expected {} × {STATE_DIM} values, got {}", self.len(), states.len()),
            ));
        }
        for &i in &chosen {
            let row = &states[i * STATE_DIM..(i + 1) * STATE_DIM];
            if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                return Err(WiseError::argument(
                    "state",
                    format!("row {i} has a non-finite value {v}"),
                ));
            }
        }
        for i in chosen {
            self.states[i] = StateVector::from_column_slice(&states[i * STATE_DIM..(i + 1) * STATE_DIM]);
            self.faulted[i] = false;
            self.draw_episode(i);
        }
        Ok(())
    }

    /// Reset the craft selected by `mask` (all if `None`) to a start drawn from each one's
    /// own random stream. Clears their fault flags.
    pub fn reset_sampled(&mut self, mask: Option<&[bool]>) -> Result<()> {
        for i in selected(mask, self.len(), "mask")? {
            self.states[i] = self.start.sample(&self.model.craft, &mut self.rngs[i]);
            self.faulted[i] = false;
            self.draw_episode(i);
        }
        Ok(())
    }

    /// Draw craft `i`'s weather and variation for a new episode from its stream
    /// ([`CraftMut::new_episode`]).
    fn draw_episode(&mut self, i: usize) {
        CraftMut {
            index: i,
            state: &mut self.states[i],
            faulted: &mut self.faulted[i],
            rng: &mut self.rngs[i],
            weather: &mut self.weather[i],
            weather_config: self.weather_config.as_ref(),
            variation: &mut self.variations[i],
            randomize: self.randomize.as_ref(),
        }
        .new_episode(&self.model);
    }

    /// Reseed every craft's stream: craft i continues on stream i of `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.config.seed = seed;
        for (i, r) in self.rngs.iter_mut().enumerate() {
            *r = craft_rng(seed, i);
        }
    }

    /// Set craft `index`'s variation (until its next episode draws one).
    pub fn set_variation(&mut self, index: usize, v: Variation) {
        self.variations[index] = v;
    }

    /// Give craft `index` a stream of its own: stream 0 of `seed`.
    pub fn reseed_craft(&mut self, index: usize, seed: u64) {
        self.rngs[index] = craft_rng(seed, 0);
    }

    /// Craft per block of a long call: about [`WORK_PER_BLOCK`] physics steps.
    fn craft_per_block(&self) -> usize {
        (WORK_PER_BLOCK / self.config.substeps).max(1)
    }

    /// Run `work` on every craft, with its entry of `extra` and of `inputs`, in parallel
    /// on the engine's pool (serially below [`BatchEngine::serial_below`] craft).
    pub fn for_each_craft<T, I, F>(&mut self, extra: &mut [T], inputs: &[I], work: F)
    where
        T: Send,
        I: Sync,
        F: Fn(CraftMut<'_>, &mut T, &I) + Sync + Send,
    {
        let n = self.len();
        assert!(extra.len() == n && inputs.len() == n, "one entry per craft");
        self.for_range(0, n, extra, inputs, &work);
    }

    /// [`BatchEngine::for_each_craft`] as one all-or-nothing step that can be interrupted:
    /// when the work is larger than one block of about [`WORK_PER_BLOCK`] physics steps, the
    /// craft are done block by block and `interrupt` is asked between blocks; when it answers
    /// `true`, every craft and `extra` are put back as they were and the call returns
    /// [`WiseError::Interrupted`].
    pub fn for_each_craft_atomic<T, I, F>(
        &mut self,
        extra: &mut [T],
        inputs: &[I],
        work: F,
        interrupt: Option<Interrupt<'_>>,
    ) -> Result<()>
    where
        T: Send + Clone,
        I: Sync,
        F: Fn(CraftMut<'_>, &mut T, &I) + Sync + Send,
    {
        let n = self.len();
        assert!(extra.len() == n && inputs.len() == n, "one entry per craft");
        self.atomic(extra, interrupt, |e, start, end, x| {
            e.for_range(start, end, x, &inputs[start..end], &work)
        })
    }

    /// One control step of every craft in three stages, as one all-or-nothing step that can be
    /// interrupted (as [`BatchEngine::for_each_craft_atomic`]). Per block of craft: `prepare`
    /// each craft (with its entry of `extra` and of `inputs`), which gives the commands to hold
    /// over its step or `None` for no step (a craft reset instead); then the engine advances the
    /// craft with commands, those the SIMD kernel takes four at a time through it (calm, the
    /// file's craft; in flight, and on the water with the `planing` hull) and the rest one by
    /// one through the scalar path ([`CraftMut::advance`]);
    /// then `finish` each craft that was advanced; then `emit` every craft of the block into
    /// the block's part of `sink` (`emit(part, k, extra, state)` for its k-th craft), so that
    /// the results are written out in the same parallel pass. Which path a craft takes depends
    /// on its own state only, so the results do not depend on the threads, the batch or the
    /// blocks. An interrupted call may have written parts of `sink`.
    #[allow(clippy::too_many_arguments)]
    pub fn for_each_craft_staged<T, I, S, P, F, E>(
        &mut self,
        extra: &mut [T],
        inputs: &[I],
        sink: S,
        prepare: P,
        finish: F,
        emit: E,
        interrupt: Option<Interrupt<'_>>,
    ) -> Result<()>
    where
        T: Send + Clone,
        I: Sync,
        S: Sink,
        P: Fn(CraftMut<'_>, &mut T, &I) -> Option<Controls> + Sync + Send,
        F: Fn(CraftMut<'_>, &mut T, &I) + Sync + Send,
        E: Fn(&mut S, usize, &T, &StateVector) + Sync + Send,
    {
        let n = self.len();
        assert!(extra.len() == n && inputs.len() == n, "one entry per craft");
        let work = |b: &mut Block<'_>, stepper: &Stepper<'_>, extra: &mut [T], inputs: &[I], part: &mut S| {
            let len = b.len();
            let mut controls = [None; CHUNK];
            for k in 0..len {
                controls[k] = prepare(b.craft(k), &mut extra[k], &inputs[k]);
            }
            stepper.advance(b, &controls[..len]);
            for k in 0..len {
                if controls[k].is_some() {
                    finish(b.craft(k), &mut extra[k], &inputs[k]);
                }
            }
            for (k, (x, state)) in extra.iter().zip(b.states.iter()).enumerate() {
                emit(part, k, x, state);
            }
        };
        let mut rest = Some(sink);
        self.atomic(extra, interrupt, |e, start, end, x| {
            let (part, tail) = rest.take().expect("one part per range").split_at(end - start);
            rest = Some(tail);
            e.for_blocks(start, end, x, &inputs[start..end], part, &work)
        })
    }

    /// Run `run(self, start, end, extra[start..end])` over the whole batch: at once when no
    /// `interrupt` is given or the batch fits in one block of about [`WORK_PER_BLOCK`] physics
    /// steps, else block by block, asking `interrupt` between blocks; when it answers `true`,
    /// every craft and `extra` are put back as they were and the call returns
    /// [`WiseError::Interrupted`].
    fn atomic<T>(
        &mut self,
        extra: &mut [T],
        interrupt: Option<Interrupt<'_>>,
        mut run: impl FnMut(&mut Self, usize, usize, &mut [T]),
    ) -> Result<()>
    where
        T: Clone,
    {
        let n = self.len();
        let per = self.craft_per_block();
        let Some(interrupt) = interrupt.filter(|_| n > per) else {
            run(self, 0, n, extra);
            return Ok(());
        };
        let backup = (
            self.states.clone(),
            self.faulted.clone(),
            self.rngs.clone(),
            extra.to_vec(),
            self.weather.clone(),
            self.variations.clone(),
        );
        for start in (0..n).step_by(per) {
            if start > 0 && interrupt() {
                self.states = backup.0;
                self.faulted = backup.1;
                self.rngs = backup.2;
                extra.clone_from_slice(&backup.3);
                self.weather = backup.4;
                self.variations = backup.5;
                return Err(WiseError::Interrupted);
            }
            let end = (start + per).min(n);
            run(self, start, end, &mut extra[start..end]);
        }
        Ok(())
    }

    /// Run `work` on the craft `start..end` in blocks of consecutive craft ([`block_len`]), in
    /// parallel on the engine's pool (serially below [`BatchEngine::serial_below`] craft), with
    /// the blocks' entries of `extra` and `inputs` (`extra` and `inputs` are the range's).
    fn for_blocks<T, I, S, W>(&mut self, start: usize, end: usize, extra: &mut [T], inputs: &[I], sink: S, work: &W)
    where
        T: Send,
        I: Sync,
        S: Sink,
        W: Fn(&mut Block<'_>, &Stepper<'_>, &mut [T], &[I], &mut S) + Sync + Send,
    {
        let n = end - start;
        let threads = self.pool.current_num_threads();
        let serial = n < self.serial_below();
        let len = if serial {
            CHUNK
        } else {
            block_len(n, threads, self.precision.lanes())
        };
        // The sink's part of each block, split off the front.
        let mut parts = Vec::with_capacity(n.div_ceil(len));
        let mut rest = sink;
        let mut at = 0;
        while at < n {
            let (part, tail) = rest.split_at(len.min(n - at));
            parts.push(part);
            rest = tail;
            at += len;
        }
        let stepper = Stepper {
            model: &self.model,
            kernel: self.kernel.as_ref().filter(|_| self.use_kernel),
            precision: self.precision,
            dt: self.config.dt,
            substeps: self.config.substeps,
        };
        let weather_config = self.weather_config.as_ref();
        let randomize = self.randomize.as_ref();
        let states = &mut self.states[start..end];
        let faulted = &mut self.faulted[start..end];
        let rngs = &mut self.rngs[start..end];
        let weather = &mut self.weather[start..end];
        let variations = &mut self.variations[start..end];
        let known = &mut self.known[start..end];
        let one =
            |(i, ((((((states, faulted), rngs), weather), variations), known), ((extra, inputs), mut part))): BlockParts<
                '_,
                T,
                I,
                S,
            >| {
                let mut block = Block {
                    first: start + i * len,
                    states,
                    faulted,
                    rngs,
                    weather,
                    variations,
                    known,
                    weather_config,
                    randomize,
                };
                work(&mut block, &stepper, extra, inputs, &mut part)
            };
        if serial {
            states
                .chunks_mut(len)
                .zip(faulted.chunks_mut(len))
                .zip(rngs.chunks_mut(len))
                .zip(weather.chunks_mut(len))
                .zip(variations.chunks_mut(len))
                .zip(known.chunks_mut(len))
                .zip(extra.chunks_mut(len).zip(inputs.chunks(len)).zip(parts))
                .enumerate()
                .for_each(one);
        } else {
            self.pool.install(|| {
                states
                    .par_chunks_mut(len)
                    .zip(faulted.par_chunks_mut(len))
                    .zip(rngs.par_chunks_mut(len))
                    .zip(weather.par_chunks_mut(len))
                    .zip(variations.par_chunks_mut(len))
                    .zip(known.par_chunks_mut(len))
                    .zip(extra.par_chunks_mut(len).zip(inputs.par_chunks(len)).zip(parts))
                    .enumerate()
                    .for_each(one);
            });
        }
    }

    fn for_range<T, I, F>(&mut self, start: usize, end: usize, extra: &mut [T], inputs: &[I], work: &F)
    where
        T: Send,
        I: Sync,
        F: Fn(CraftMut<'_>, &mut T, &I) + Sync + Send,
    {
        let serial = end - start < self.serial_below();
        let states = &mut self.states[start..end];
        let faulted = &mut self.faulted[start..end];
        let rngs = &mut self.rngs[start..end];
        let weather = &mut self.weather[start..end];
        let variations = &mut self.variations[start..end];
        let weather_config = self.weather_config.as_ref();
        let randomize = self.randomize.as_ref();
        let one = |(k, (((((state, faulted), rng), weather), variation), (e, i))): Parts<'_, T, I>| {
            let craft = CraftMut {
                index: start + k,
                state,
                faulted,
                rng,
                weather,
                weather_config,
                variation,
                randomize,
            };
            work(craft, e, i)
        };
        let threads = self.pool.current_num_threads();
        if serial {
            states
                .iter_mut()
                .zip(faulted.iter_mut())
                .zip(rngs.iter_mut())
                .zip(weather.iter_mut())
                .zip(variations.iter_mut())
                .zip(extra.iter_mut().zip(inputs))
                .enumerate()
                .for_each(one);
        } else {
            self.pool.install(|| {
                states
                    .par_iter_mut()
                    .zip(faulted.par_iter_mut())
                    .zip(rngs.par_iter_mut())
                    .zip(weather.par_iter_mut())
                    .zip(variations.par_iter_mut())
                    .zip(extra.par_iter_mut().zip(inputs.par_iter()))
                    .enumerate()
                    .with_min_len(min_len(end - start, threads))
                    .for_each(one);
            });
        }
    }

    /// One control step for every craft: `controls[i]` is held over craft i's substeps.
    /// A craft whose new state would not be finite keeps its old state and is flagged.
    pub fn step(&mut self, controls: &[Controls]) -> Result<()> {
        self.step_interruptible(controls, None)
    }

    /// [`BatchEngine::step`], asking `interrupt` between blocks (all or nothing).
    pub fn step_interruptible(&mut self, controls: &[Controls], interrupt: Option<Interrupt<'_>>) -> Result<()> {
        check_controls(controls, self.len())?;
        let mut none = vec![(); self.len()];
        self.for_each_craft_staged(
            &mut none,
            controls,
            (),
            |_, _, u| Some(*u),
            |_, _, _| {},
            |_, _, _, _| {},
            interrupt,
        )
    }

    /// An open-loop rollout from the current states: `controls` holds `steps × num_craft`
    /// rows (step-major). Returns `(steps + 1) × num_craft` states (step-major), the first
    /// being the current ones; the engine's states end at the last.
    pub fn rollout(&mut self, controls: &[Controls], steps: usize) -> Result<Vec<StateVector>> {
        let n = self.len();
        let mut flat = vec![0.0; (steps + 1) * n * STATE_DIM];
        self.rollout_into(controls, steps, &mut flat, None)?;
        Ok(flat
            .chunks_exact(STATE_DIM)
            .map(StateVector::from_column_slice)
            .collect())
    }

    /// [`BatchEngine::rollout`] into `out` (`(steps + 1) × num_craft × STATE_DIM`, step-major,
    /// row-major), in chunks of steps of about [`WORK_PER_BLOCK`] physics steps, asking
    /// `interrupt` between chunks; when interrupted, the craft stay where the last whole chunk
    /// left them (all at the same step) and the call returns [`WiseError::Interrupted`].
    /// Each craft runs its chunk on one thread. A craft that turns non-finite is held and flagged.
    pub fn rollout_into(
        &mut self,
        controls: &[Controls],
        steps: usize,
        out: &mut [f64],
        mut interrupt: Option<Interrupt<'_>>,
    ) -> Result<()> {
        let n = self.len();
        if controls.len() != steps * n {
            return Err(WiseError::argument(
                "controls",
                format!("expected {steps} × {n} rows, got {}", controls.len()),
            ));
        }
        if let Some(i) = controls
            .iter()
            .position(|c| !(c.throttle.is_finite() && c.elevator.is_finite()))
        {
            return Err(WiseError::argument(
                "controls",
                format!("controls[{}, {}] is not finite", i / n, i % n),
            ));
        }
        assert_eq!(
            out.len(),
            (steps + 1) * n * STATE_DIM,
            "output of (steps + 1) × n states"
        );
        self.copy_states_to(&mut out[..n * STATE_DIM]);
        let per_chunk = (WORK_PER_BLOCK / (n * self.config.substeps)).max(1).min(steps.max(1));
        // Craft-major scratch for one chunk: craft i's states at steps k0+1 ..= k0+len.
        let mut scratch = vec![[0.0; STATE_DIM]; n * per_chunk];
        let mut k0 = 0;
        while k0 < steps {
            if k0 > 0 {
                if let Some(stop) = interrupt.as_mut() {
                    if stop() {
                        return Err(WiseError::Interrupted);
                    }
                }
            }
            let len = per_chunk.min(steps - k0);
            let mut rows: Vec<&mut [[f64; STATE_DIM]]> = scratch.chunks_mut(per_chunk).collect();
            let idx: Vec<usize> = (0..n).collect();
            // Each block of craft runs the chunk's steps together (the kernel needs the block's
            // flying craft side by side at each step).
            let work = |b: &mut Block<'_>,
                        stepper: &Stepper<'_>,
                        hist: &mut [&mut [[f64; STATE_DIM]]],
                        idx: &[usize],
                        _: &mut ()| {
                let m = b.len();
                for k in 0..len {
                    let mut c = [None; CHUNK];
                    for (cj, &i) in c.iter_mut().zip(idx) {
                        *cj = Some(controls[(k0 + k) * n + i]);
                    }
                    stepper.advance(b, &c[..m]);
                    for (row, s) in hist.iter_mut().zip(b.states.iter()) {
                        row[k].copy_from_slice(s.as_slice());
                    }
                }
            };
            self.for_blocks(0, n, &mut rows, &idx, (), &work);
            for k in 0..len {
                let step_rows = &mut out[(k0 + k + 1) * n * STATE_DIM..(k0 + k + 2) * n * STATE_DIM];
                for (i, dst) in step_rows.chunks_exact_mut(STATE_DIM).enumerate() {
                    dst.copy_from_slice(&scratch[i * per_chunk + k]);
                }
            }
            k0 += len;
        }
        Ok(())
    }

    /// The force breakdown of every craft at its current state, in its weather, as varied.
    pub fn forces(&self) -> Vec<ForceBreakdown> {
        let model = &self.model;
        let one = |(s, (w, v)): (&StateVector, (&Weather, &Variation))| model.forces_varied(s, &w.local(0.0), v);
        if self.len() < self.serial_below() {
            self.states
                .iter()
                .zip(self.weather.iter().zip(&self.variations))
                .map(one)
                .collect()
        } else {
            self.pool.install(|| {
                self.states
                    .par_iter()
                    .zip(self.weather.par_iter().zip(self.variations.par_iter()))
                    .with_min_len(min_len(self.len(), self.pool.current_num_threads()))
                    .map(one)
                    .collect()
            })
        }
    }

    /// d(state)/dt for arbitrary states and controls (`m × STATE_DIM` and
    /// `m × CONTROL_DIM`, row-major), written to `out` (`m × STATE_DIM`), over calm water in
    /// still air (the states belong to no craft, so to no craft's weather).
    pub fn derivatives(&self, states: &[f64], controls: &[f64], out: &mut [f64]) -> Result<()> {
        let m = states.len() / STATE_DIM;
        if states.len() != m * STATE_DIM || controls.len() != m * CONTROL_DIM || out.len() != states.len() {
            return Err(WiseError::argument(
                "controls",
                format!(
                    "states ({} values) and controls ({} values) must hold the same number of rows of {STATE_DIM} and {CONTROL_DIM}",
                    states.len(),
                    controls.len()
                ),
            ));
        }
        if let Some(i) = states.iter().position(|v| !v.is_finite()) {
            return Err(WiseError::argument(
                "state",
                format!("row {} is not finite", i / STATE_DIM),
            ));
        }
        if let Some(i) = controls.iter().position(|v| !v.is_finite()) {
            return Err(WiseError::argument(
                "controls",
                format!("row {} is not finite", i / CONTROL_DIM),
            ));
        }
        let model = &self.model;
        let one = |(o, (s, c)): (&mut [f64], (&[f64], &[f64]))| {
            let d = model.derivatives(&StateVector::from_column_slice(s), &Controls::new(c[0], c[1]));
            o.copy_from_slice(d.as_slice());
        };
        let rows = out
            .chunks_exact_mut(STATE_DIM)
            .zip(states.chunks_exact(STATE_DIM).zip(controls.chunks_exact(CONTROL_DIM)));
        if m < self.serial_below() {
            rows.for_each(one);
        } else {
            let rows: Vec<_> = rows.collect();
            self.pool.install(|| rows.into_par_iter().for_each(one));
        }
        Ok(())
    }

    /// The craft `craft` (all if `None`), checked: each index below the batch size.
    pub fn check_indices(&self, craft: Option<&[usize]>, name: &str) -> Result<Vec<usize>> {
        let n = self.len();
        match craft {
            None => Ok((0..n).collect()),
            Some(c) => {
                if let Some(&i) = c.iter().find(|&&i| i >= n) {
                    return Err(WiseError::argument(
                        name,
                        format!("craft index {i} is not below num_craft = {n}"),
                    ));
                }
                Ok(c.to_vec())
            }
        }
    }

    /// The states, fault flags and stream positions of the craft `craft` (all if `None`).
    pub fn snapshot(&self, craft: Option<&[usize]>) -> Result<EngineSnapshot> {
        let craft = self.check_indices(craft, "craft")?;
        Ok(EngineSnapshot {
            states: craft
                .iter()
                .map(|&i| {
                    let mut a = [0.0; STATE_DIM];
                    a.copy_from_slice(self.states[i].as_slice());
                    a
                })
                .collect(),
            faulted: craft.iter().map(|&i| self.faulted[i]).collect(),
            rngs: craft.iter().map(|&i| self.rngs[i].clone()).collect(),
            weather: craft.iter().map(|&i| self.weather[i].clone()).collect(),
            variations: craft.iter().map(|&i| self.variations[i]).collect(),
            craft,
        })
    }

    /// Put a snapshot back: into the craft it was taken from, or into `into` (as many
    /// indices as the snapshot holds, or any number when it holds one craft, which is then
    /// copied into each). Returns the craft written, pairing each with its snapshot entry.
    pub fn restore(&mut self, snap: &EngineSnapshot, into: Option<&[usize]>) -> Result<Vec<(usize, usize)>> {
        let pairs = self.restore_pairs(snap, into)?;
        for &(dst, src) in &pairs {
            self.states[dst] = StateVector::from_column_slice(&snap.states[src]);
            self.faulted[dst] = snap.faulted[src];
            self.rngs[dst] = snap.rngs[src].clone();
            self.weather[dst] = snap.weather[src].clone();
            self.variations[dst] = snap.variations[src];
        }
        Ok(pairs)
    }

    /// Which craft a restore writes, and from which snapshot entry: (craft, entry).
    pub fn restore_pairs(&self, snap: &EngineSnapshot, into: Option<&[usize]>) -> Result<Vec<(usize, usize)>> {
        let consistent = snap.states.len() == snap.len()
            && snap.faulted.len() == snap.len()
            && snap.rngs.len() == snap.len()
            && snap.weather.len() == snap.len()
            && snap.variations.len() == snap.len();
        if !consistent || snap.states.iter().flatten().any(|v| !v.is_finite()) {
            return Err(WiseError::argument("data", "the snapshot is damaged"));
        }
        let dst = self.check_indices(Some(into.unwrap_or(&snap.craft)), "craft")?;
        if snap.len() == 1 {
            return Ok(dst.into_iter().map(|d| (d, 0)).collect());
        }
        if dst.len() != snap.len() {
            return Err(WiseError::argument(
                "craft",
                format!(
                    "the snapshot holds {} craft, {} indices given (give as many, or snapshot one craft to copy it)",
                    snap.len(),
                    dst.len()
                ),
            ));
        }
        Ok(dst.into_iter().zip(0..snap.len()).collect())
    }
}
