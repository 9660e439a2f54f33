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
pub mod plot;
pub mod primitives;
pub mod profile;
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

pub use error::{Error, Result};
