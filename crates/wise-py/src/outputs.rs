//! The arrays a `TaskBatch` reset or step returns: the caller's to keep, never written again
//! while anyone outside the binding holds them, and reused (not reallocated) once nobody does.
//!
//! A step at N = 4096 returns about 1.2 MB of outputs. Allocating them afresh at every call
//! costs more than writing them: the allocator hands arrays of that size back to the system
//! when they are freed and the next call faults every page in again. So each batch keeps a
//! few sets of arrays and writes a step into a set only if no array of it is referenced from
//! Python any more (its reference count is the pool's own: a view, a slice, a memoryview or a
//! dict that holds one keeps the whole set out of use). When every set is held, a new set is
//! made and takes the place of the oldest, which stays the holder's.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::task::rows::OutputRows;
use wise_core::task::{TaskBatch as CoreBatch, EPISODE_NAMES, OBS_DIM, TERM_NAMES};

use crate::error::{argument, IntoPy};

/// Sets kept per batch: the one being returned, the one the caller still holds from the step
/// before (`obs` is still bound while the next step runs), and one to spare.
const SETS: usize = 3;

/// One set of output arrays for N craft, as `OutputRows` lays them out.
struct OutputSet {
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

impl OutputSet {
    fn new(py: Python<'_>, n: usize) -> Self {
        OutputSet {
            obs: PyArray2::zeros(py, [n, OBS_DIM], false).unbind(),
            reward: PyArray1::zeros(py, n, false).unbind(),
            terminated: PyArray1::zeros(py, n, false).unbind(),
            truncated: PyArray1::zeros(py, n, false).unbind(),
            terms: PyArray2::zeros(py, [n, TERM_NAMES.len()], false).unbind(),
            reason: PyArray1::zeros(py, n, false).unbind(),
            success: PyArray1::zeros(py, n, false).unbind(),
            episode: PyArray2::zeros(py, [n, EPISODE_NAMES.len()], false).unbind(),
            final_obs: PyArray2::zeros(py, [n, OBS_DIM], false).unbind(),
            reset: PyArray1::zeros(py, n, false).unbind(),
            potential: PyArray1::zeros(py, n, false).unbind(),
            final_potential: PyArray1::zeros(py, n, false).unbind(),
        }
    }

    /// The arrays under their keys, in `OutputRows`'s order.
    fn items<'py>(&self, py: Python<'py>) -> [(&'static str, Bound<'py, PyAny>); 12] {
        [
            ("obs", self.obs.bind(py).clone().into_any()),
            ("reward", self.reward.bind(py).clone().into_any()),
            ("terminated", self.terminated.bind(py).clone().into_any()),
            ("truncated", self.truncated.bind(py).clone().into_any()),
            ("terms", self.terms.bind(py).clone().into_any()),
            ("reason", self.reason.bind(py).clone().into_any()),
            ("success", self.success.bind(py).clone().into_any()),
            ("episode", self.episode.bind(py).clone().into_any()),
            ("final_obs", self.final_obs.bind(py).clone().into_any()),
            ("reset", self.reset.bind(py).clone().into_any()),
            ("potential", self.potential.bind(py).clone().into_any()),
            ("final_potential", self.final_potential.bind(py).clone().into_any()),
        ]
    }
}

/// The output arrays of one batch (see the module docs).
pub struct OutputPool {
    n: usize,
    /// The sets, oldest first.
    sets: Mutex<Vec<OutputSet>>,
    /// `sys.getrefcount`.
    refcount: Py<PyAny>,
    /// What `sys.getrefcount` reports for an array that only the pool holds.
    unheld: isize,
}

impl OutputPool {
    pub fn new(py: Python<'_>, n: usize) -> PyResult<Self> {
        let refcount = py.import("sys")?.getattr("getrefcount")?.unbind();
        let first = OutputSet::new(py, n);
        let unheld = refcount.call1(py, (first.obs.bind(py),))?.extract(py)?;
        Ok(OutputPool {
            n,
            sets: Mutex::new(vec![first]),
            refcount,
            unheld,
        })
    }

    /// Write the outputs of `batch`'s last reset or step into a set no one else holds, and
    /// its states into `states`; return the set's arrays as a dict.
    pub fn publish<'py>(&self, py: Python<'py>, batch: &CoreBatch, states: &mut [f64]) -> PyResult<Bound<'py, PyDict>> {
        self.publish_with(py, states, |rows| py.detach(|| batch.write_rows(rows)).py())
    }

    /// Let `work` write into the rows of a set no one else holds (and `states`), then return the
    /// set's arrays as a dict; an error of `work` is returned as it is.
    pub fn publish_with<'py>(
        &self,
        py: Python<'py>,
        states: &mut [f64],
        work: impl FnOnce(OutputRows<'_>) -> PyResult<()>,
    ) -> PyResult<Bound<'py, PyDict>> {
        // Taken with the batch's own lock held, so never contended.
        let mut sets = self.sets.lock().unwrap_or_else(|p| p.into_inner());
        let at = match self.free(py, &sets)? {
            Some(at) => at,
            None => {
                if sets.len() == SETS {
                    // Every set is held: the oldest stays its holder's, a new one takes its place.
                    sets.remove(0);
                }
                sets.push(OutputSet::new(py, self.n));
                sets.len() - 1
            }
        };
        // The set in use goes last, so that the oldest is the first to go.
        let set = sets.remove(at);
        let result = set.with_rows(py, states, work).and_then(|()| {
            let d = PyDict::new(py);
            for (key, value) in set.items(py) {
                d.set_item(key, value)?;
            }
            Ok(d)
        });
        sets.push(set);
        result
    }

    /// The index of a set none of whose arrays is held outside the pool, if any.
    fn free(&self, py: Python<'_>, sets: &[OutputSet]) -> PyResult<Option<usize>> {
        for (i, set) in sets.iter().enumerate() {
            let mut held = false;
            for (_, array) in set.items(py) {
                // The `items` handle adds one to what the pool alone holds.
                let count: isize = self.refcount.call1(py, (&array,))?.extract(py)?;
                if count > self.unheld + 1 {
                    held = true;
                    break;
                }
            }
            if !held {
                return Ok(Some(i));
            }
        }
        Ok(None)
    }
}

fn slice(e: numpy::AsSliceError) -> PyErr {
    argument("buffer", e.to_string())
}

fn borrow(e: numpy::BorrowError) -> PyErr {
    argument("buffer", e.to_string())
}

impl OutputSet {
    /// Run `work` on this set's arrays and `states` as the rows of a batch's outputs.
    fn with_rows(
        &self,
        py: Python<'_>,
        states: &mut [f64],
        work: impl FnOnce(OutputRows<'_>) -> PyResult<()>,
    ) -> PyResult<()> {
        let mut obs = self.obs.bind(py).try_readwrite().map_err(borrow)?;
        let mut final_obs = self.final_obs.bind(py).try_readwrite().map_err(borrow)?;
        let mut reward = self.reward.bind(py).try_readwrite().map_err(borrow)?;
        let mut terminated = self.terminated.bind(py).try_readwrite().map_err(borrow)?;
        let mut truncated = self.truncated.bind(py).try_readwrite().map_err(borrow)?;
        let mut terms = self.terms.bind(py).try_readwrite().map_err(borrow)?;
        let mut reason = self.reason.bind(py).try_readwrite().map_err(borrow)?;
        let mut success = self.success.bind(py).try_readwrite().map_err(borrow)?;
        let mut episode = self.episode.bind(py).try_readwrite().map_err(borrow)?;
        let mut reset = self.reset.bind(py).try_readwrite().map_err(borrow)?;
        let mut potential = self.potential.bind(py).try_readwrite().map_err(borrow)?;
        let mut final_potential = self.final_potential.bind(py).try_readwrite().map_err(borrow)?;
        let rows = OutputRows {
            obs: obs.as_slice_mut().map_err(slice)?,
            final_obs: final_obs.as_slice_mut().map_err(slice)?,
            reward: reward.as_slice_mut().map_err(slice)?,
            terminated: terminated.as_slice_mut().map_err(slice)?,
            truncated: truncated.as_slice_mut().map_err(slice)?,
            terms: terms.as_slice_mut().map_err(slice)?,
            reason: reason.as_slice_mut().map_err(slice)?,
            success: success.as_slice_mut().map_err(slice)?,
            episode: episode.as_slice_mut().map_err(slice)?,
            reset: reset.as_slice_mut().map_err(slice)?,
            potential: potential.as_slice_mut().map_err(slice)?,
            final_potential: final_potential.as_slice_mut().map_err(slice)?,
            states,
        };
        work(rows)
    }
}
