//! Evolutionary execution (placeholder).
pub mod cmaes;
