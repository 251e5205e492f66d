//! `TaskBatch`: the reinforcement-learning tasks of the core over numpy buffers; the
//! Gymnasium and stable-baselines3 classes of `wise_gym` are built on it.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::task::{
    AutoReset, TaskBatch as CoreBatch, TaskConfig, EPISODE_NAMES, OBS_DIM, OBS_NAMES, OBS_SCALES, OBS_UNITS,
    REASON_NAMES, TERM_NAMES,
};
use wise_core::{Environment, HydroMethod, Model};

use crate::arrays;
use crate::error::{argument, IntoPy};

/// The output buffers, preallocated once and overwritten by every reset and step.
struct Buffers {
    obs: Py<PyArray2<f32>>,
    reward: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    terms: Py<PyArray2<f64>>,
    reason: Py<PyArray1<u8>>,
    success: Py<PyArray1<bool>>,
    episode: Py<PyArray2<f64>>,
    final_obs: Py<PyArray2<f32>>,
    reset: Py<PyArray1<bool>>,
    potential: Py<PyArray1<f64>>,
    final_potential: Py<PyArray1<f64>>,
}

/// N episodes of one task, stepped in parallel.
#[pyclass(module = "wise_gym._core", name = "TaskBatch")]
pub struct TaskBatch {
    batch: CoreBatch,
    buffers: Buffers,
}

fn autoreset(mode: &str) -> PyResult<AutoReset> {
    mode.parse().py()
}

impl TaskBatch {
    fn publish(&self, py: Python<'_>) -> PyResult<()> {
        let out = self.batch.outputs();
        let b = &self.buffers;
        let err = |e: numpy::AsSliceError| argument("buffer", e.to_string());
        {
            let mut obs = b.obs.bind(py).readwrite();
            let mut fin = b.final_obs.bind(py).readwrite();
            let (obs, fin) = (obs.as_slice_mut().map_err(err)?, fin.as_slice_mut().map_err(err)?);
            for (i, o) in out.iter().enumerate() {
                for k in 0..OBS_DIM {
                    obs[i * OBS_DIM + k] = o.obs[k] as f32;
                    fin[i * OBS_DIM + k] = o.final_obs[k] as f32;
                }
            }
        }
        let nt = TERM_NAMES.len();
        let ne = EPISODE_NAMES.len();
        let mut reward = b.reward.bind(py).readwrite();
        let mut term = b.terminated.bind(py).readwrite();
        let mut trunc = b.truncated.bind(py).readwrite();
        let mut terms = b.terms.bind(py).readwrite();
        let mut reason = b.reason.bind(py).readwrite();
        let mut success = b.success.bind(py).readwrite();
        let mut episode = b.episode.bind(py).readwrite();
        let mut reset = b.reset.bind(py).readwrite();
        let mut potential = b.potential.bind(py).readwrite();
        let potential = potential.as_slice_mut().map_err(err)?;
        let mut final_potential = b.final_potential.bind(py).readwrite();
        let final_potential = final_potential.as_slice_mut().map_err(err)?;
        let (reward, term, trunc, terms, reason, success, episode, reset) = (
            reward.as_slice_mut().map_err(err)?,
            term.as_slice_mut().map_err(err)?,
            trunc.as_slice_mut().map_err(err)?,
            terms.as_slice_mut().map_err(err)?,
            reason.as_slice_mut().map_err(err)?,
            success.as_slice_mut().map_err(err)?,
            episode.as_slice_mut().map_err(err)?,
            reset.as_slice_mut().map_err(err)?,
        );
        for (i, o) in out.iter().enumerate() {
            reward[i] = o.reward;
            term[i] = o.terminated;
            trunc[i] = o.truncated;
            terms[i * nt..(i + 1) * nt].copy_from_slice(&o.terms);
            reason[i] = o.reason;
            success[i] = o.success;
            episode[i * ne..(i + 1) * ne].copy_from_slice(&o.episode);
            reset[i] = o.reset;
            potential[i] = o.potential;
            final_potential[i] = o.final_potential;
        }
        Ok(())
    }

    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let b = &self.buffers;
        let d = PyDict::new(py);
        d.set_item("obs", b.obs.bind(py))?;
        d.set_item("reward", b.reward.bind(py))?;
        d.set_item("terminated", b.terminated.bind(py))?;
        d.set_item("truncated", b.truncated.bind(py))?;
        d.set_item("terms", b.terms.bind(py))?;
        d.set_item("reason", b.reason.bind(py))?;
        d.set_item("success", b.success.bind(py))?;
        d.set_item("episode", b.episode.bind(py))?;
        d.set_item("final_obs", b.final_obs.bind(py))?;
        d.set_item("reset", b.reset.bind(py))?;
        d.set_item("potential", b.potential.bind(py))?;
        d.set_item("final_potential", b.final_potential.bind(py))?;
        Ok(d)
    }
}

#[pymethods]
impl TaskBatch {
    #[new]
    #[pyo3(signature = (task = "takeoff", craft = "wise18", hydro = "planing", num_envs = 1, dt = 0.025, substeps = 2, num_threads = None, autoreset_mode = "next_step"))]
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
    ) -> PyResult<Self> {
        if num_envs < 1 {
            return Err(argument("num_envs", format!("must be at least 1, got {num_envs}")));
        }
        if substeps < 1 {
            return Err(argument("substeps", format!("must be at least 1, got {substeps}")));
        }
        if let Some(t) = num_threads {
            if t < 1 {
                return Err(argument("num_threads", format!("must be at least 1, got {t}")));
            }
        }
        let method: HydroMethod = hydro.parse().py()?;
        let mode = autoreset(autoreset_mode)?;
        let n = num_envs as usize;
        let (task, craft) = (task.to_string(), craft.to_string());
        let batch = py
            .detach(|| -> wise_core::Result<CoreBatch> {
                let cfg = TaskConfig::load(&task)?;
                let model = Model::new(crate::crafts::load(&craft)?, Environment::default(), method);
                CoreBatch::new(
                    model,
                    cfg,
                    n,
                    dt,
                    substeps as usize,
                    num_threads.map(|t| t as usize),
                    mode,
                )
            })
            .py()?;
        let buffers = Buffers {
            obs: PyArray2::<f32>::zeros(py, [n, OBS_DIM], false).unbind(),
            reward: PyArray1::<f64>::zeros(py, n, false).unbind(),
            terminated: PyArray1::<bool>::zeros(py, n, false).unbind(),
            truncated: PyArray1::<bool>::zeros(py, n, false).unbind(),
            terms: PyArray2::<f64>::zeros(py, [n, TERM_NAMES.len()], false).unbind(),
            reason: PyArray1::<u8>::zeros(py, n, false).unbind(),
            success: PyArray1::<bool>::zeros(py, n, false).unbind(),
            episode: PyArray2::<f64>::zeros(py, [n, EPISODE_NAMES.len()], false).unbind(),
            final_obs: PyArray2::<f32>::zeros(py, [n, OBS_DIM], false).unbind(),
            reset: PyArray1::<bool>::zeros(py, n, false).unbind(),
            potential: PyArray1::<f64>::zeros(py, n, false).unbind(),
            final_potential: PyArray1::<f64>::zeros(py, n, false).unbind(),
        };
        Ok(TaskBatch { batch, buffers })
    }

    /// Number of episodes.
    #[getter]
    fn num_envs(&self) -> usize {
        self.batch.len()
    }

    /// Worker threads.
    #[getter]
    fn num_threads(&self) -> usize {
        self.batch.num_threads()
    }

    /// Control step, s.
    #[getter]
    fn control_dt(&self) -> f64 {
        self.batch.control_dt()
    }

    /// Episode time limit, s.
    #[getter]
    fn time_limit(&self) -> f64 {
        self.batch.config().time_limit_s
    }

    /// The task kind.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.batch.config().kind {
            wise_core::task::TaskKind::Takeoff => "takeoff",
            wise_core::task::TaskKind::GroundEffect => "ground_effect",
        }
    }

    /// Shaping discount γ of the task.
    #[getter]
    fn shaping_gamma(&self) -> f64 {
        self.batch.config().shaping_gamma
    }

    /// The autoreset mode.
    #[getter]
    fn autoreset_mode(&self) -> &'static str {
        match self.batch.autoreset() {
            AutoReset::NextStep => "next_step",
            AutoReset::SameStep => "same_step",
            AutoReset::Disabled => "disabled",
        }
    }

    /// Names, units and scales of the observation entries.
    #[getter]
    fn obs_names(&self) -> Vec<&'static str> {
        OBS_NAMES.to_vec()
    }

    #[getter]
    fn obs_units(&self) -> Vec<&'static str> {
        OBS_UNITS.to_vec()
    }

    #[getter]
    fn obs_scales(&self) -> Vec<f64> {
        OBS_SCALES.to_vec()
    }

    #[getter]
    fn term_names(&self) -> Vec<&'static str> {
        TERM_NAMES.to_vec()
    }

    #[getter]
    fn episode_names(&self) -> Vec<&'static str> {
        EPISODE_NAMES.to_vec()
    }

    #[getter]
    fn reason_names(&self) -> Vec<&'static str> {
        REASON_NAMES.to_vec()
    }

    /// Physical states (N, 8), a copy.
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.batch.states();
        let flat: Vec<f64> = s.iter().flat_map(|v| v.iter().copied()).collect();
        PyArray1::from_vec(py, flat).reshape([s.len(), wise_core::STATE_DIM])
    }

    /// Reset the selected episodes (all if `mask` is None), reseeding each from `seeds`
    /// (N,) uint64 if given. Returns the output buffers (a dict of arrays).
    #[pyo3(signature = (seeds = None, mask = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Option<PyReadonlyArray1<'py, u64>>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.batch.len();
        let mask = mask.map(|m| arrays::mask(m, "reset_mask", n)).transpose()?;
        let seeds: Option<Vec<u64>> = seeds.map(|s| s.as_array().iter().copied().collect());
        if let Some(s) = &seeds {
            if s.len() != n {
                return Err(argument("seed", format!("expected {n} seeds, got {}", s.len())));
            }
        }
        let batch = &mut self.batch;
        py.detach(|| batch.reset(seeds.as_deref(), mask.as_deref())).py()?;
        self.publish(py)?;
        self.outputs(py)
    }

    /// One control step under `actions` (N, 2) in [−1, 1] (float32 or float64; clipped).
    /// Returns the output buffers.
    fn step<'py>(&mut self, py: Python<'py>, actions: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let n = self.batch.len();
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
        let batch = &mut self.batch;
        py.detach(|| batch.step(&acts)).py()?;
        self.publish(py)?;
        self.outputs(py)
    }
}
