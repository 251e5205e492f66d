//! The batch engine: many craft of one type stepped together, in parallel with rayon,
//! each with its own random stream, so that a craft's trajectory depends only on its
//! seed, its index and its controls — never on the thread count or the batch size.

mod engine;
mod start;

pub(crate) use engine::advance;
pub use engine::{craft_rng, BatchConfig, BatchEngine, SERIAL_BELOW};
pub use start::StartDistribution;
