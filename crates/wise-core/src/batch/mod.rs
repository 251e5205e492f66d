//! The batch engine: many craft of one type stepped together, in parallel with rayon,
//! each with its own random stream, so that a craft's trajectory depends only on its
//! seed, its index and its controls — never on the thread count or the batch size.

mod engine;
mod start;

pub use engine::{
    check_count, craft_rng, BatchConfig, BatchEngine, CraftMut, EngineSnapshot, Interrupt, Sink, DEFAULT_DT,
    DEFAULT_SUBSTEPS, MAX_CRAFT, MAX_SUBSTEPS, MAX_THREADS, SERIAL_BELOW, SERIAL_BELOW_KERNEL, WORK_PER_BLOCK,
};
pub use start::StartDistribution;
