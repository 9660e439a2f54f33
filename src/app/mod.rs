//! Application code of the binary: the demo over the embedded tasks and
//! its report. It uses the library's public API only, and is not part of
//! it.

mod corridor;
pub(crate) mod demo;
mod figures;
mod replays;
pub(crate) mod report;
pub(crate) mod robustness;
