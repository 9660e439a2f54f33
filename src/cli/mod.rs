//! The subcommands, one module each.

pub(crate) mod demo;
pub(crate) mod generalize;
pub(crate) mod primitives;
pub(crate) mod robot;
pub(crate) mod scene;
pub(crate) mod search;
