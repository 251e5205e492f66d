//! `TaskBatch`: the reinforcement-learning tasks of the core over numpy buffers; the
//! Gymnasium and stable-baselines3 classes of `wise_gym` are built on it.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use wise_core::batch::{BatchConfig, DEFAULT_DT, DEFAULT_SUBSTEPS};
use wise_core::kernel::Precision;
use wise_core::task::{
    AutoReset, TaskBatch as CoreBatch, TaskConfig, TaskSnapshot, EPISODE_NAMES, OBS_NAMES, OBS_SCALES, OBS_UNITS,
    REASON_NAMES, TERM_NAMES,
};
use wise_core::{snapshot, Environment, HydroMethod, Model, STATE_DIM};

use crate::arrays::{self, write_readonly};
use crate::error::{argument, IntoPy};
use crate::guard::{interruptible, lock};
use crate::outputs::OutputPool;
use crate::simulator::count_arg;

const CLASS: &str = "TaskBatch";
/// Snapshot kind of a `TaskBatch`.
const KIND: &str = "task";

/// N episodes of one task, stepped in parallel.
#[pyclass(module = "wise_gym._core", name = "TaskBatch", frozen)]
pub struct TaskBatch {
    batch: Mutex<CoreBatch>,
    /// The arrays that resets and steps return.
    outputs: OutputPool,
    /// (N, S) physical states, read-only to Python, published with the outputs.
    state: Py<PyArray2<f64>>,
    num_envs: usize,
    num_threads: usize,
    control_dt: f64,
    cfg: TaskConfig,
    autoreset: AutoReset,
    identity: u64,
    info_keys: InfoKeys,
}

/// The keys of a single environment's info (`reward_<term>`, `ep_<entry>`), made once.
struct InfoKeys {
    terms: Vec<Py<pyo3::types::PyString>>,
    episode: Vec<Py<pyo3::types::PyString>>,
}

impl InfoKeys {
    fn new(py: Python<'_>) -> Self {
        let make = |prefix: &str, names: &[&str]| {
            names
                .iter()
                .map(|n| pyo3::types::PyString::intern(py, &format!("{prefix}{n}")).unbind())
                .collect()
        };
        InfoKeys {
            terms: make("reward_", &TERM_NAMES),
            episode: make("ep_", &EPISODE_NAMES),
        }
    }
}

fn autoreset_name(mode: AutoReset) -> &'static str {
    match mode {
        AutoReset::NextStep => "next_step",
        AutoReset::SameStep => "same_step",
        AutoReset::Disabled => "disabled",
    }
}

impl TaskBatch {
    /// The core batch, for another binding that reads it (MPPI); `ConcurrentUseError` while in use.
    pub(crate) fn core(&self) -> PyResult<std::sync::MutexGuard<'_, CoreBatch>> {
        lock(&self.batch, CLASS)
    }

    /// The outputs of the last reset or step as a dict of arrays that are the caller's to keep
    /// (see `outputs`), and the states into `state` (read-only to Python between calls).
    fn publish<'py>(&self, py: Python<'py>, batch: &CoreBatch) -> PyResult<Bound<'py, PyDict>> {
        write_readonly(self.state.bind(py), |states| self.outputs.publish(py, batch, states))?
    }
}

#[pymethods]
impl TaskBatch {
    #[new]
    #[pyo3(signature = (task = "takeoff", craft = "wise18", hydro = "planing", num_envs = 1, dt = DEFAULT_DT, substeps = DEFAULT_SUBSTEPS as i64, num_threads = None, autoreset_mode = "next_step", sea = None, sea_state = None, wind = None, randomize = None, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        task: &str,
        craft: &str,
        hydro: &str,
        num_envs: i64,
        dt: f64,
        substeps: i64,
        num_threads: Option<i64>,
        autoreset_mode: &str,
        sea: Option<&Bound<'_, PyAny>>,
        sea_state: Option<&Bound<'_, PyAny>>,
        wind: Option<&Bound<'_, PyAny>>,
        randomize: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Self> {
        let precision = Precision::parse(precision).py()?;
        let config = BatchConfig {
            num_craft: count_arg("num_envs", num_envs)?,
            dt,
            substeps: count_arg("substeps", substeps)?,
            num_threads: num_threads.map(|t| count_arg("num_threads", t)).transpose()?,
            seed: 0,
        };
        // Bounds first: nothing is allocated for an impossible batch.
        config.validate("num_envs").py()?;
        let method: HydroMethod = hydro.parse().py()?;
        let mode: AutoReset = autoreset_mode.parse().py()?;
        let n = config.num_craft;
        let mut cfg = TaskConfig::load(task).py()?;
        (cfg.sea, cfg.wind) = crate::weather::task_weather(py, (cfg.sea, cfg.wind), [sea, sea_state, wind])?;
        cfg.randomize = crate::variation::task_randomize(py, cfg.randomize, randomize)?;
        let craft = craft.to_string();
        let batch = py
            .detach(|| -> wise_core::Result<CoreBatch> {
                let model = Model::new(crate::crafts::load(&craft)?, Environment::default(), method);
                let mut batch = CoreBatch::new(model, cfg, config, mode)?;
                batch.set_precision(precision);
                Ok(batch)
            })
            .py()?;
        let tb = TaskBatch {
            outputs: OutputPool::new(py, n)?,
            state: PyArray2::<f64>::zeros(py, [n, STATE_DIM], false).unbind(),
            num_envs: n,
            num_threads: batch.num_threads(),
            control_dt: batch.control_dt(),
            cfg: batch.config().clone(),
            autoreset: mode,
            identity: batch.identity(),
            info_keys: InfoKeys::new(py),
            batch: Mutex::new(batch),
        };
        tb.publish(py, &*lock(&tb.batch, CLASS)?)?;
        Ok(tb)
    }

    /// Number of episodes.
    #[getter]
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    /// The sea each episode draws its own from, as a task file's `[sea]` section (None: calm).
    #[getter]
    fn sea<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::weather::section_to_py(py, self.cfg.sea.as_ref())
    }

    /// The wind each episode draws its own from, as a task file's `[wind]` section (None: still air).
    #[getter]
    fn wind<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::weather::section_to_py(py, self.cfg.wind.as_ref())
    }

    /// Each episode's weather now, as (N,) float64 arrays in a dict: the columns of
    /// `Simulator.weather` (`hs_m` and `w20_ms` are what its reset drew).
    fn weather<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::weather::weather_now(py, lock(&self.batch, CLASS)?.engine())
    }

    /// The ranges each episode's craft is drawn from, as a task file's `[randomize]` section
    /// (None: the craft file's craft).
    #[getter]
    fn randomize<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::weather::section_to_py(py, self.cfg.randomize.as_ref())
    }

    /// Each episode's craft as its reset drew it, as (N,) float64 arrays in a dict:
    /// `mass_factor`, `cg_shift_m` (forward, m), `iyy_factor`, `power_factor`, `aero_factor`,
    /// `hydro_factor` (all 1, and the shift 0, for the craft file's craft).
    fn variation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::variation::variations_now(py, lock(&self.batch, CLASS)?.engine())
    }

    /// Worker threads.
    #[getter]
    fn num_threads(&self) -> usize {
        self.num_threads
    }

    /// Step the calm craft of the file through the SIMD kernel (`True`, the default: four at a
    /// time, in free flight, and on the water too with the `planing` hull) or every craft through
    /// the scalar reference path (`False`); results agree to about 1e-15 relative per step. For benchmarks and tests that compare the two.
    fn set_kernel(&self, enabled: bool) -> PyResult<()> {
        lock(&self.batch, CLASS)?.set_kernel(enabled);
        Ok(())
    }

    /// The instruction set the SIMD kernel runs on (`"avx2+fma"` or `"baseline"`), `None`
    /// when every craft takes the scalar path (switched off, or a model it does not cover).
    #[getter]
    fn kernel(&self) -> PyResult<Option<&'static str>> {
        Ok(lock(&self.batch, CLASS)?.engine().kernel_isa().map(|i| i.name()))
    }

    /// The precision the SIMD kernel evaluates the derivative in: `"f64"` (the default) or
    /// `"f32"` (eight craft a call; the state and the integration stay f64, and the craft stay
    /// within 1e-4 m of f64 over the take-off and the flight).
    #[getter]
    fn precision(&self) -> PyResult<&'static str> {
        Ok(lock(&self.batch, CLASS)?.engine().precision().name())
    }

    /// Control step, s.
    #[getter]
    fn control_dt(&self) -> f64 {
        self.control_dt
    }

    /// Episode time limit, s.
    #[getter]
    fn time_limit(&self) -> f64 {
        self.cfg.time_limit_s
    }

    /// Longest episode, control steps: the time limit over the control step, rounded up.
    #[getter]
    fn max_episode_steps(&self) -> usize {
        (self.cfg.time_limit_s / self.control_dt - 1e-9).ceil() as usize
    }

    /// The task kind (`takeoff`, `ground_effect`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.cfg.kind.name()
    }

    /// Shaping discount γ of the task.
    #[getter]
    fn shaping_gamma(&self) -> f64 {
        self.cfg.shaping_gamma
    }

    /// The task configuration as a dict (the task file's fields, validated).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::facts::json_to_py(py, &serde_json::to_string(&self.cfg).expect("configurations serialise"))
    }

    /// The autoreset mode.
    #[getter]
    fn autoreset_mode(&self) -> &'static str {
        autoreset_name(self.autoreset)
    }

    /// Names of the observation entries.
    #[getter]
    fn obs_names(&self) -> Vec<&'static str> {
        OBS_NAMES.to_vec()
    }

    /// Units of the observation entries (before scaling).
    #[getter]
    fn obs_units(&self) -> Vec<&'static str> {
        OBS_UNITS.to_vec()
    }

    /// Scales: each observation entry is its quantity over its scale.
    #[getter]
    fn obs_scales(&self) -> Vec<f64> {
        OBS_SCALES.to_vec()
    }

    /// Names of the reward terms (columns of `terms`).
    #[getter]
    fn term_names(&self) -> Vec<&'static str> {
        TERM_NAMES.to_vec()
    }

    /// Names of the episode summary entries (columns of `episode`).
    #[getter]
    fn episode_names(&self) -> Vec<&'static str> {
        EPISODE_NAMES.to_vec()
    }

    /// Names of the end reasons, indexed by their code.
    #[getter]
    fn reason_names(&self) -> Vec<&'static str> {
        REASON_NAMES.to_vec()
    }

    /// (N, S) float64 physical states (read-only), updated by every reset and step.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.state.bind(py).clone()
    }

    /// Physical states (N, S), a copy.
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.state
            .bind(py)
            .call_method0("copy")?
            .cast_into::<PyArray2<f64>>()
            .map_err(PyErr::from)
    }

    /// Reset the selected episodes (all if `mask` is None). `seeds`, if given, is one entry
    /// per craft: an integer in [0, 2**64) gives that craft a stream of its own seed, None
    /// lets it continue on its stream. Returns the outputs (a dict of arrays that are the
    /// caller's to keep).
    #[pyo3(signature = (seeds = None, mask = None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seeds: Option<&Bound<'py, PyAny>>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut batch = lock(&self.batch, CLASS)?;
        let n = self.num_envs;
        let mask = mask.map(|m| arrays::mask(m, "reset_mask", n)).transpose()?;
        let seeds = seeds.map(|s| arrays::seeds(s, "seed", n)).transpose()?;
        let b = &mut *batch;
        py.detach(|| b.reset(seeds.as_deref(), mask.as_deref())).py()?;
        self.publish(py, &batch)
    }

    /// The single-environment step: one call for a batch of one craft, `action` two numbers
    /// in [−1, 1] (a float32/float64 array of 2, or a sequence). Returns `(obs (14,) float32,
    /// reward, terminated, truncated, info)` with the info of `WiseEnv.step` built here, and
    /// refreshes `state`.
    fn step_one<'py>(&self, py: Python<'py>, action: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
        if self.num_envs != 1 {
            return Err(argument(
                "action",
                format!("step_one steps a batch of one craft, this one has {}", self.num_envs),
            ));
        }
        let a = arrays::pair(action, "action")?;
        let mut batch = lock(&self.batch, CLASS)?;
        let b = &mut *batch;
        interruptible(py, |stop| b.step_interruptible(&[a], Some(stop)))?;
        write_readonly(self.state.bind(py), |out| batch.engine().copy_states_to(out))?;
        let o = batch.outputs().next().expect("one craft");
        let obs: Vec<f32> = o.obs.iter().map(|&v| v as f32).collect();
        let info = PyDict::new(py);
        for (name, v) in self.info_keys.terms.iter().zip(o.terms) {
            info.set_item(name.bind(py), v)?;
        }
        info.set_item(pyo3::intern!(py, "potential"), o.potential)?;
        if o.terminated || o.truncated {
            info.set_item(pyo3::intern!(py, "is_success"), o.success)?;
            info.set_item(pyo3::intern!(py, "reason"), o.reason)?;
            for (name, v) in self.info_keys.episode.iter().zip(o.episode) {
                info.set_item(name.bind(py), v)?;
            }
        }
        PyTuple::new(
            py,
            [
                PyArray1::from_vec(py, obs).into_any(),
                o.reward.into_pyobject(py)?.into_any(),
                pyo3::types::PyBool::new(py, o.terminated).to_owned().into_any(),
                pyo3::types::PyBool::new(py, o.truncated).to_owned().into_any(),
                info.into_any(),
            ],
        )
    }

    /// One control step under `actions` (N, 2) in [−1, 1] (float32 or float64; clipped).
    /// Returns the outputs (a dict of arrays that are the caller's to keep). Ctrl-C stops a
    /// long step with nothing changed.
    fn step<'py>(&self, py: Python<'py>, actions: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let mut batch = lock(&self.batch, CLASS)?;
        let n = self.num_envs;
        let acts: Vec<[f64; 2]> = if let Ok(a) = actions.extract::<numpy::PyReadonlyArray2<'py, f32>>() {
            if a.shape() != [n, 2] {
                return Err(argument(
                    "actions",
                    format!("expected shape ({n}, 2), got {:?}", a.shape()),
                ));
            }
            a.as_array()
                .rows()
                .into_iter()
                .map(|r| [r[0] as f64, r[1] as f64])
                .collect()
        } else {
            let a = arrays::matrix(actions, "actions", Some(n), 2)?;
            a.as_array().rows().into_iter().map(|r| [r[0], r[1]]).collect()
        };
        // The outputs are written into the arrays returned in the step's own parallel pass.
        let b = &mut *batch;
        write_readonly(self.state.bind(py), |states| {
            let out = self.outputs.publish_with(py, states, |rows| {
                interruptible(py, |stop| b.step_into(&acts, Some(rows), Some(stop)))
            });
            if out.is_err() {
                // Interrupted: the craft were put back, and so are the states Python sees.
                b.engine().copy_states_to(states);
            }
            out
        })?
    }

    /// The start distribution of every reset from now on, explicit and automatic (a curriculum):
    /// `start` a dict of `[start]` fields replacing the task file's (the others kept), validated as
    /// the task file's would be (`TaskConfigError` naming the field); None restores the task file's.
    #[pyo3(signature = (start = None))]
    fn set_start(&self, py: Python<'_>, start: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let mut batch = lock(&self.batch, CLASS)?;
        let merged = match start {
            None => None,
            Some(d) => {
                let given: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
                let parse = |e: serde_json::Error| {
                    crate::error::to_pyerr(
                        wise_core::WiseError::Parse {
                            source_name: "the start options".into(),
                            message: e.to_string(),
                        }
                        .task(),
                    )
                };
                let mut base = serde_json::to_value(&self.cfg.start).expect("configurations serialise");
                let given: serde_json::Value = serde_json::from_str(&given).map_err(parse)?;
                if let (Some(b), Some(g)) = (base.as_object_mut(), given.as_object()) {
                    for (k, v) in g {
                        b.insert(k.clone(), v.clone());
                    }
                }
                Some(serde_json::from_value::<wise_core::task::config::StartConfig>(base).map_err(parse)?)
            }
        };
        batch.set_start(merged).py()
    }

    /// The start distribution in force (a dict of `[start]` fields).
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let batch = lock(&self.batch, CLASS)?;
        crate::facts::json_to_py(
            py,
            &serde_json::to_string(batch.start()).expect("configurations serialise"),
        )
    }

    /// The state of the episodes `craft` (a sequence of indices; all if None) as bytes:
    /// physics, actuators, random streams and episode bookkeeping (time, target, timers,
    /// return, previous action, last outputs), with a versioned header naming the
    /// configuration. `restore` of it continues bit for bit.
    #[pyo3(signature = (craft = None))]
    fn snapshot<'py>(&self, py: Python<'py>, craft: Option<Vec<i64>>) -> PyResult<Bound<'py, PyBytes>> {
        let batch = lock(&self.batch, CLASS)?;
        let craft = arrays::indices(craft, "craft")?;
        let snap = batch.snapshot(craft.as_deref()).py()?;
        let bytes = snapshot::encode(KIND, self.identity, &snap).py()?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Put a `snapshot` back: into the episodes it was taken from, or into `craft` (as many
    /// indices as it holds; a one-craft snapshot is copied into every index given). The
    /// outputs returned are the restored episodes' last outputs.
    #[pyo3(signature = (data, craft = None))]
    fn restore<'py>(&self, py: Python<'py>, data: &[u8], craft: Option<Vec<i64>>) -> PyResult<Bound<'py, PyDict>> {
        let mut batch = lock(&self.batch, CLASS)?;
        let snap: TaskSnapshot = snapshot::decode(data, KIND, self.identity).py()?;
        let craft = arrays::indices(craft, "craft")?;
        batch.restore(&snap, craft.as_deref()).py()?;
        self.publish(py, &batch)
    }
}
