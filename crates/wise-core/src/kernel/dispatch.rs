//! Runtime dispatch of the SIMD kernel: one AVX2 + FMA instantiation when the CPU has them
//! (`is_x86_feature_detected!`), a baseline one otherwise (SSE2 on x86-64, whatever the target
//! guarantees elsewhere). The shipped build sets no global target feature, so wheels stay
//! portable; only the one function below is compiled for AVX2.
//!
//! Both instantiations compile the same [`flight::step_lanes`] from basic IEEE operations only
//! (no `mul_add`, which the baseline would turn into a libm call, and no contraction, which Rust
//! never does on its own): enabling `fma` lets LLVM use the wider registers and instructions but
//! changes no rounding, so the two give the same bits (`tests/kernel_step.rs` checks it).

use super::flight::{self, FlightConstants, LaneBlock, LaneStep, Plan};
use super::lanes::{F4, LANES};
use super::lanes32::{F8, LANES32};
use super::vector::Wide8;
use crate::dynamics::Model;
use crate::error::{Result, WiseError};
use crate::state::STATE_DIM;

/// An instruction set the kernel is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 with AVX2 and FMA (x86-64-v3): four f64 lanes in one 256-bit register.
    Avx2Fma,
    /// What the target guarantees (SSE2 on x86-64: two 128-bit halves).
    Baseline,
}

impl Isa {
    /// The best instruction set this CPU has.
    pub fn detect() -> Isa {
        if Isa::Avx2Fma.available() {
            Isa::Avx2Fma
        } else {
            Isa::Baseline
        }
    }

    /// Whether this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2Fma => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Avx2Fma => false,
        }
    }

    /// Its name: `"avx2+fma"` or `"baseline"`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx2Fma => "avx2+fma",
            Isa::Baseline => "baseline",
        }
    }
}

/// The precision the kernel evaluates the derivative in. The state and the RK4 sums are f64
/// in both; the scalar path (weather, varied craft, held craft, lanes the kernel refuses) is
/// f64 always.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// Four f64 lanes (the default): within 1.3e-13 of the scalar path over whole take-offs
    /// (`tests/kernel_episodes.rs`).
    #[default]
    F64,
    /// Eight f32 lanes: the derivative's arithmetic in single precision
    /// (`tests/kernel_f32.rs` holds take-offs and flights within 1e-4 m of f64).
    F32,
}

impl Precision {
    /// Every precision, by name.
    pub const ALL: [Precision; 2] = [Precision::F64, Precision::F32];

    /// Its name: `"f64"` or `"f32"`.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }

    /// The precision named `name` (`"f64"` or `"f32"`); an error naming `precision` otherwise.
    pub fn parse(name: &str) -> Result<Precision> {
        Precision::ALL.into_iter().find(|p| p.name() == name).ok_or_else(|| {
            WiseError::argument(
                "precision",
                format!(
                    "expected one of {:?}, got {name:?}",
                    Precision::ALL.map(Precision::name)
                ),
            )
        })
    }

    /// Craft per kernel call: 4 in f64, 8 in f32.
    pub fn lanes(self) -> usize {
        match self {
            Precision::F64 => LANES,
            Precision::F32 => LANES32,
        }
    }
}

/// The SIMD kernel of one model (flight, and the calm water with the `planing` hull), with the
/// instruction set it runs on.
#[derive(Debug, Clone)]
pub struct FlightKernel {
    constants: FlightConstants,
    isa: Isa,
}

impl FlightKernel {
    /// The kernel of `model` on the best instruction set of this CPU; `None` when the kernel
    /// does not cover the model ([`FlightConstants::new`]).
    pub fn new(model: &Model) -> Option<Self> {
        Self::with_isa(model, Isa::detect())
    }

    /// The kernel of `model` on `isa`; `None` when the kernel does not cover the model or this
    /// CPU lacks `isa`.
    pub fn with_isa(model: &Model, isa: Isa) -> Option<Self> {
        if !isa.available() {
            return None;
        }
        Some(FlightKernel {
            constants: FlightConstants::new(model)?,
            isa,
        })
    }

    /// The instruction set it runs on.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// The model's constants.
    pub fn constants(&self) -> &FlightConstants {
        &self.constants
    }

    /// `substeps` RK4 steps of `dt` s for the [`LANES`] craft of `block` (the actuators on their
    /// exact paths, [`crate::integrator::rk4_steps`]): their new states (`[j].0[l]` entry j of
    /// lane l) and which lanes are good (result finite and, unless the kernel covers the water,
    /// hull clear of it at every stage). A lane that is not good must be recomputed by the scalar
    /// path from its start state.
    pub fn step(&self, block: &LaneBlock<F4>, dt: f64, substeps: usize) -> ([F4; STATE_DIM], [bool; LANES]) {
        let r = self.step_with(block, dt, substeps, Plan::Physics);
        (r.state, r.good.to_bools())
    }

    /// [`FlightKernel::step`] checked as `plan` asks ([`flight::step_lanes`]: the flight step
    /// and the water step of [`crate::integrator::control`], `block.derivative` standing for the
    /// first k₁ where the plan allows). Also which lanes the scalar path too would fly again in
    /// the physics steps, and the derivative at the new states when the plan evaluated it.
    pub fn step_with(&self, block: &LaneBlock<F4>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F4> {
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2Fma => {
                #[allow(unsafe_code)]
                // SAFETY: `Isa::Avx2Fma` is only ever stored by `with_isa`, after
                // `is_x86_feature_detected!` found AVX2 and FMA on this CPU.
                unsafe {
                    step_avx2(&self.constants, block, dt, substeps, plan)
                }
            }
            _ => step_baseline(&self.constants, block, dt, substeps, plan),
        }
    }

    /// [`FlightKernel::step`] with the derivative in f32 over [`LANES32`] craft (the state and
    /// the RK4 sums in f64, [`Precision::F32`]).
    pub fn step32(&self, block: &LaneBlock<F8>, dt: f64, substeps: usize) -> ([Wide8; STATE_DIM], [bool; LANES32]) {
        let r = self.step32_with(block, dt, substeps, Plan::Physics);
        (r.state, r.good.to_bools())
    }

    /// [`FlightKernel::step_with`] in f32 ([`FlightKernel::step32`]).
    pub fn step32_with(&self, block: &LaneBlock<F8>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F8> {
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2Fma => {
                #[allow(unsafe_code)]
                // SAFETY: `Isa::Avx2Fma` is only ever stored by `with_isa`, after
                // `is_x86_feature_detected!` found AVX2 and FMA on this CPU.
                unsafe {
                    step32_avx2(&self.constants, block, dt, substeps, plan)
                }
            }
            _ => step32_baseline(&self.constants, block, dt, substeps, plan),
        }
    }
}

/// [`flight::step_lanes`] in f32 compiled for AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn step32_avx2(k: &FlightConstants, b: &LaneBlock<F8>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F8> {
    flight::step_lanes::<F8>(k, &b.state, &b.controls, b.derivative.as_ref(), dt, substeps, plan)
}

/// [`flight::step_lanes`] in f32 compiled for the target's baseline.
#[inline(never)]
fn step32_baseline(k: &FlightConstants, b: &LaneBlock<F8>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F8> {
    flight::step_lanes::<F8>(k, &b.state, &b.controls, b.derivative.as_ref(), dt, substeps, plan)
}

/// [`flight::step_lanes`] compiled for AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn step_avx2(k: &FlightConstants, b: &LaneBlock<F4>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F4> {
    flight::step_lanes::<F4>(k, &b.state, &b.controls, b.derivative.as_ref(), dt, substeps, plan)
}

/// [`flight::step_lanes`] compiled for the target's baseline.
#[inline(never)]
fn step_baseline(k: &FlightConstants, b: &LaneBlock<F4>, dt: f64, substeps: usize, plan: Plan) -> LaneStep<F4> {
    flight::step_lanes::<F4>(k, &b.state, &b.controls, b.derivative.as_ref(), dt, substeps, plan)
}
