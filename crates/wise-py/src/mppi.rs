//! `wise_gym._core.Mppi`: model-predictive path integral control on the batch engine
//! (`wise_core::mppi`), for the craft of a `TaskBatch`.

use std::sync::Mutex;

use numpy::{PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use wise_core::mppi::{Mppi as CoreMppi, MppiConfig, MppiModel};

use crate::arrays;
use crate::error::IntoPy;
use crate::guard::{interruptible, lock};
use crate::simulator::{count_arg, seed_arg};
use crate::task::TaskBatch;

const CLASS: &str = "Mppi";

/// MPPI for every craft of one `TaskBatch` (see `wise_gym.controllers.MPPIController`).
#[pyclass(module = "wise_gym._core", name = "Mppi", frozen)]
pub struct Mppi {
    inner: Mutex<CoreMppi>,
    cfg: MppiConfig,
    num_envs: usize,
}

#[pymethods]
impl Mppi {
    #[new]
    #[pyo3(signature = (env, samples = None, horizon = None, temperature = None, noise = None, model = None, seed = None, num_threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        env: &TaskBatch,
        samples: Option<i64>,
        horizon: Option<i64>,
        temperature: Option<f64>,
        noise: Option<(f64, f64)>,
        model: Option<&str>,
        seed: Option<i128>,
        num_threads: Option<i64>,
    ) -> PyResult<Self> {
        // Whatever is not given is the core's default (`Mppi.defaults()`).
        let d = MppiConfig::default();
        let cfg = MppiConfig {
            samples: samples
                .map(|v| count_arg("samples", v))
                .transpose()?
                .unwrap_or(d.samples),
            horizon: horizon
                .map(|v| count_arg("horizon", v))
                .transpose()?
                .unwrap_or(d.horizon),
            temperature: temperature.unwrap_or(d.temperature),
            noise: noise.map_or(d.noise, |n| [n.0, n.1]),
            model: model
                .map(|m| m.parse::<MppiModel>())
                .transpose()
                .py()?
                .unwrap_or(d.model),
            seed: seed.map(|v| seed_arg("seed", v)).transpose()?.unwrap_or(d.seed),
        };
        let threads = num_threads.map(|t| count_arg("num_threads", t)).transpose()?;
        let real = env.core()?;
        let inner = py.detach(|| CoreMppi::new(&real, cfg, threads)).py()?;
        Ok(Mppi {
            num_envs: real.len(),
            inner: Mutex::new(inner),
            cfg,
        })
    }

    /// The actions (N, 2) float32 in [−1, 1] for the current state of `env` (the batch the
    /// controller was made for). The GIL is released; Ctrl-C stops it with the plans unchanged.
    fn act<'py>(&self, py: Python<'py>, env: &TaskBatch) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let mut m = lock(&self.inner, CLASS)?;
        let real = env.core()?;
        let (m, real) = (&mut *m, &*real);
        let actions = interruptible(py, |stop| m.act_interruptible(real, Some(stop)))?;
        let flat: Vec<f32> = actions.iter().flat_map(|a| [a[0] as f32, a[1] as f32]).collect();
        numpy::PyArray1::from_vec(py, flat).reshape([actions.len(), 2])
    }

    /// Forget the plans of the craft selected by `mask` (N,) bool (all if None).
    #[pyo3(signature = (mask = None))]
    fn reset(&self, mask: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let mask = mask.map(|m| arrays::mask(m, "mask", self.num_envs)).transpose()?;
        lock(&self.inner, CLASS)?.reset(mask.as_deref()).py()
    }

    /// The core's defaults of every setting, a dict.
    #[staticmethod]
    fn defaults(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
        let d = MppiConfig::default();
        let out = pyo3::types::PyDict::new(py);
        out.set_item("samples", d.samples)?;
        out.set_item("horizon", d.horizon)?;
        out.set_item("temperature", d.temperature)?;
        out.set_item("noise", (d.noise[0], d.noise[1]))?;
        out.set_item("model", d.model.name())?;
        out.set_item("seed", d.seed)?;
        Ok(out)
    }

    /// Craft controlled.
    #[getter]
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    /// Sampled sequences per craft and control step.
    #[getter]
    fn samples(&self) -> usize {
        self.cfg.samples
    }

    /// Control steps per sequence.
    #[getter]
    fn horizon(&self) -> usize {
        self.cfg.horizon
    }

    /// Temperature of the weights, in units of return.
    #[getter]
    fn temperature(&self) -> f64 {
        self.cfg.temperature
    }

    /// Standard deviations of the (throttle, elevator) action perturbations.
    #[getter]
    fn noise(&self) -> (f64, f64) {
        (self.cfg.noise[0], self.cfg.noise[1])
    }

    /// "true" or "nominal".
    #[getter]
    fn model(&self) -> &'static str {
        self.cfg.model.name()
    }

    /// Seed of the perturbations.
    #[getter]
    fn seed(&self) -> u64 {
        self.cfg.seed
    }
}
