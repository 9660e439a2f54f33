#![doc = include_str!("../README.md")]
// Tests compare floats exactly on purpose: bit-for-bit agreement is the claim.
#![cfg_attr(test, allow(clippy::float_cmp))]

pub mod error;
pub mod evolve;
pub mod execute;
pub mod export;
pub mod figures;
pub mod format;
pub mod generalize;
pub mod guide;
pub mod input;
pub mod output;
pub mod pipeline;
pub mod plot;
pub mod primitives;
pub mod profile;
pub mod reach;
pub mod recognize;
pub mod rng;
pub mod robot;
pub mod scene;
pub mod search;
pub mod series;
pub mod sweep;
pub mod synthetic;
pub mod task;
pub mod timing;

pub use error::{Error, Field, Result};

// The facade: what a run needs, by the stage it belongs to. The modules
// above hold the rest.
pub use format::VersionedFile;
pub use pipeline::{Input, Opened, Request, Resolved, Run, TimingRequest};
pub use primitives::Library;
pub use scene::Scene;
pub use search::{Observer, Silent};
pub use series::TimeSeries;
pub use task::{Instance, Parameters, Solution, Task, TimedSolution};
