//! Figure builders: every figure `cgda` draws, one function per figure,
//! taking the domain values it shows and returning a [`Figure`] to render.
//!
//! The algorithm modules compute; this module draws what they computed.
//! It is the only library module that uses [`crate::plot`], so a stage's
//! code never changes for a figure's sake, and a new figure is a new
//! function here.
//!
//! | figure | shows | paper |
//! |---|---|---|
//! | [`generalization`] | repetitions, interval averages, generalized trajectory | |
//! | [`guided`] | the guided joint trajectory | Fig. 2 |
//! | [`comparison`] | the discrepancy J between two segments | Fig. 3 |
//! | [`library`] | the primitives of a library | Fig. 4 |
//! | [`sweep`] | primitives kept against ξ | |
//! | [`features`] | reference and achieved features of searches | Figs. 6, 7 |
//! | [`scene`] | the arm, the wall and the hand's path | Fig. 8 |
//! | [`timing`] | joint speeds and accelerations against their limits | |
//! | [`success_rate`] | a sweep's runs meeting every point against the library's size | |
//!
//! [`Figure`]: crate::plot::Figure

mod generalize;
mod guide;
mod primitives;
mod scene;
mod search;
mod success;
mod timing;

pub use generalize::generalization;
pub use guide::guided;
pub use primitives::{comparison, library, sweep};
pub use scene::scene;
pub use search::{Run, features};
pub use success::success_rate;
pub use timing::timing;
