//! What the scene measures: object features, each kind in its own module.
//!
//! A feature sees the tool point at every executed sample
//! ([`Feature::observe`]), keeps what it needs of the past in its own small
//! `Copy` state ([`Feature::State`]: the painted cells as bits, a running
//! value), and reports its values for a scene state ([`Feature::measure`]).
//! The scene state holds one [`FeatureState`] per feature, in a fixed-size
//! array, so it stays `Copy` and executing allocates nothing.
//!
//! ## Adding a kind
//! 1. Write a module here (see [`position`], the smallest) with a spec type
//!    (its `[[features]]` fields, `#[derive(Deserialize)]` and
//!    `#[serde(deny_unknown_fields)]`) and a type implementing [`Feature`]
//!    whose `from_spec` validates them.
//! 2. Declare it (`pub mod my_kind;`) and add its line to the `features!`
//!    list at the end of this file, `MyKind => my_kind::MyKind`. The scene
//!    file then accepts `kind = "my_kind"` (the variant's name in snake
//!    case), and the [`FeatureSpec`], [`AnyFeature`] and [`FeatureState`]
//!    enums and their dispatch gain the kind. Nothing else changes: the
//!    scene, the execution kernel and the search see only these enums.
//!
//! Dispatch is a `match` over the registered kinds, so the per-sample path
//! has no vtable call and no allocation.
//!
//! The test module adds a test-only kind, `tally`, the same way.

use serde::Deserialize;
use serde::de::DeserializeOwned;

pub mod orientation;
pub mod paint;
pub mod position;
#[cfg(test)]
mod tests;

pub use orientation::Orientation;
pub use paint::{Cells, Paint};
pub use position::Position;

use std::cell::OnceCell;

use crate::robot::{Chain, kinematics};

/// A reachability target for `cgda scene check`.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// What it is, e.g. `cell (row 0, column 3)`.
    pub name: String,
    /// Where, metres, world frame.
    pub point: [f64; 3],
    /// How close the tool point must get, metres.
    pub tolerance: f64,
}

/// A shape of a feature worth drawing in a scene view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// Corners of the shape (a wall cell), metres, world frame.
    pub corners: [[f64; 3]; 4],
    /// Whether it is set (a painted cell).
    pub active: bool,
}

/// Where a state's features are measured: its last sample's tool point
/// and, computed on first use (full forward kinematics of the state's
/// joints), the tool frame's orientation. Kinds that need only the point
/// never pay for the pose.
#[derive(Debug)]
pub struct Sample<'a> {
    point: [f64; 3],
    configuration: Option<(&'a Chain, &'a [f64])>,
    quaternion: OnceCell<[f64; 4]>,
}

impl<'a> Sample<'a> {
    /// The sample at tool point `point`, the chain being at `q` (one value
    /// per joint).
    #[must_use]
    pub fn new(point: [f64; 3], chain: &'a Chain, q: &'a [f64]) -> Self {
        Self {
            point,
            configuration: Some((chain, q)),
            quaternion: OnceCell::new(),
        }
    }

    /// A sample known by its tool point alone, for features that need no
    /// more (tests).
    #[cfg(test)]
    #[must_use]
    pub(crate) fn at_point(point: [f64; 3]) -> Self {
        Self {
            point,
            configuration: None,
            quaternion: OnceCell::new(),
        }
    }

    /// The tool point, metres, world frame.
    #[must_use]
    pub fn point(&self) -> [f64; 3] {
        self.point
    }

    /// The tool frame's orientation (the chain's tip frame) in the world
    /// frame: a unit Hamilton quaternion `[qx, qy, qz, qw]` with `qw ≥ 0`
    /// ([`kinematics::Pose::quaternion`]), computed once per sample.
    ///
    /// # Panics
    /// For a sample made without a configuration (test code only).
    #[must_use]
    pub fn quaternion(&self) -> [f64; 4] {
        *self.quaternion.get_or_init(|| {
            let (chain, q) = self
                .configuration
                .expect("a sample made from a point alone has no orientation");
            kinematics::pose(chain, q).quaternion()
        })
    }
}

/// An object feature measured from the tool point: one kind.
pub trait Feature: Sized + Send + Sync + std::fmt::Debug {
    /// Its `[[features]]` table, less `kind`.
    type Spec: DeserializeOwned;
    /// What it remembers of the samples seen; `Default` is the state
    /// before any sample.
    type State: Copy + Default + PartialEq + std::fmt::Debug + Send + Sync;
    /// The feature a spec describes.
    ///
    /// # Errors
    /// A message saying which field is wrong and why; the scene prefixes
    /// the file and `features[i]`.
    fn from_spec(spec: Self::Spec) -> Result<Self, String>;
    /// Column names, with units (`x_mm`, `painted_pct`).
    fn columns(&self) -> Vec<String>;
    /// Sees the tool point at one sample. Called for every sample the
    /// search executes: keep it cheap and allocation-free.
    fn observe(&self, _point: [f64; 3], _state: &mut Self::State) {}
    /// Sees the tool points of several samples (`x`, `y`, `z`, one value
    /// per sample each): the same state as [`Feature::observe`] on each
    /// in turn. A kind may override it to batch the work.
    fn observe_samples(&self, [x, y, z]: [&[f64]; 3], state: &mut Self::State) {
        for ((x, y), z) in x.iter().zip(y).zip(z) {
            self.observe([*x, *y, *z], state);
        }
    }
    /// Whether no tool point within `reach` metres of `point` would change
    /// `state` when observed: then the execution kernel may skip observing
    /// a primitive's samples (and computing them). It must never say yes
    /// wrongly, so `false`, the default, is always safe; allow for
    /// rounding (the kernel's tool points agree with scalar kinematics to
    /// about 10⁻¹⁵ m).
    fn unaffected(&self, _point: [f64; 3], _reach: f64, _state: &Self::State) -> bool {
        false
    }
    /// Writes one value per column for a state (its last sample, see
    /// [`Sample`], and this feature's state) into `out`.
    fn measure(&self, at: &Sample<'_>, state: &Self::State, out: &mut [f64]);
    /// The step between the values this feature can take, per column, if
    /// it is quantized (a 16-cell wall: 6.25 %); `None` if continuous.
    fn quantum(&self) -> Option<f64> {
        None
    }
    /// Targets the robot must be able to reach for the task.
    fn targets(&self) -> Vec<Target> {
        Vec::new()
    }
    /// Shapes to draw in a scene view.
    fn markers(&self, _state: &Self::State) -> Vec<Marker> {
        Vec::new()
    }
    /// Whether the distance between this feature's values and a target's
    /// is the Euclidean one over its columns (the default), so that the
    /// scene can sum all such columns in one loop; `false` for a kind that
    /// overrides [`Feature::distance_squared`].
    fn is_euclidean(&self) -> bool {
        true
    }
    /// The squared distance between measured values and a target's (this
    /// feature's columns of each), which the search's cost sums over the
    /// features: Σ (a − b)² by default.
    fn distance_squared(&self, measured: &[f64], target: &[f64]) -> f64 {
        squared_distance(measured, target)
    }
    /// Refuses a target this feature cannot be compared with (say why);
    /// every target is fine by default.
    ///
    /// # Errors
    /// A message naming the column and the problem.
    fn check_target(&self, _target: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

/// Σ (a − b)² over paired values, summed in order.
#[must_use]
#[inline]
pub fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b) * (a - b)).sum()
}

/// Registers the feature kinds: `Variant => path::Type` per kind (an
/// attribute such as `#[cfg(test)]` may precede a line). Generates the
/// spec, feature and state enums and their dispatch by `match`.
macro_rules! features {
    ($($(#[$attr:meta])* $kind:ident => $ty:ty),+ $(,)?) => {
        /// A `[[features]]` table: its `kind` picks the variant.
        #[derive(Debug, Deserialize)]
        #[serde(tag = "kind", rename_all = "snake_case")]
        pub enum FeatureSpec {
            $(
                $(#[$attr])*
                #[doc = concat!("The spec of [`", stringify!($ty), "`].")]
                $kind(<$ty as Feature>::Spec),
            )+
        }

        /// A feature of any registered kind.
        // One per feature of a scene, never copied in the hot path: the
        // largest kind's size costs nothing.
        #[allow(clippy::large_enum_variant)]
        #[derive(Debug, Clone)]
        pub enum AnyFeature {
            $(
                $(#[$attr])*
                #[doc = concat!("A [`", stringify!($ty), "`].")]
                $kind($ty),
            )+
        }

        /// The state of a feature of any registered kind.
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub enum FeatureState {
            /// A slot no feature uses.
            #[default]
            Unused,
            $(
                $(#[$attr])*
                #[doc = concat!("The state of a [`", stringify!($ty), "`].")]
                $kind(<$ty as Feature>::State),
            )+
        }

        impl AnyFeature {
            /// The feature a spec describes.
            ///
            /// # Errors
            /// The kind's message for an invalid spec.
            pub fn from_spec(spec: FeatureSpec) -> Result<Self, String> {
                match spec {
                    $($(#[$attr])* FeatureSpec::$kind(s) => <$ty>::from_spec(s).map(Self::$kind),)+
                }
            }

            /// Its state before any sample.
            #[must_use]
            pub fn initial_state(&self) -> FeatureState {
                match self {
                    $($(#[$attr])* Self::$kind(_) => FeatureState::$kind(Default::default()),)+
                }
            }

            /// See [`Feature::columns`].
            #[must_use]
            pub fn columns(&self) -> Vec<String> {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.columns(),)+
                }
            }

            /// See [`Feature::observe`].
            ///
            /// # Panics
            /// If `state` belongs to another kind (a state from another
            /// scene).
            #[inline]
            pub fn observe(&self, point: [f64; 3], state: &mut FeatureState) {
                match (self, state) {
                    $($(#[$attr])* (Self::$kind(f), FeatureState::$kind(s)) => f.observe(point, s),)+
                    (f, s) => mismatch(f, s),
                }
            }

            /// See [`Feature::observe_samples`].
            ///
            /// # Panics
            /// As [`AnyFeature::observe`].
            #[inline]
            pub fn observe_samples(&self, points: [&[f64]; 3], state: &mut FeatureState) {
                match (self, state) {
                    $($(#[$attr])* (Self::$kind(f), FeatureState::$kind(s)) => f.observe_samples(points, s),)+
                    (f, s) => mismatch(f, s),
                }
            }

            /// See [`Feature::unaffected`].
            ///
            /// # Panics
            /// As [`AnyFeature::observe`].
            #[inline]
            #[must_use]
            pub fn unaffected(&self, point: [f64; 3], reach: f64, state: &FeatureState) -> bool {
                match (self, state) {
                    $($(#[$attr])* (Self::$kind(f), FeatureState::$kind(s)) => f.unaffected(point, reach, s),)+
                    (f, s) => mismatch(f, s),
                }
            }

            /// See [`Feature::measure`].
            ///
            /// # Panics
            /// As [`AnyFeature::observe`].
            pub fn measure(&self, at: &Sample<'_>, state: &FeatureState, out: &mut [f64]) {
                match (self, state) {
                    $($(#[$attr])* (Self::$kind(f), FeatureState::$kind(s)) => f.measure(at, s, out),)+
                    (f, s) => mismatch(f, s),
                }
            }

            /// See [`Feature::quantum`].
            #[must_use]
            pub fn quantum(&self) -> Option<f64> {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.quantum(),)+
                }
            }

            /// See [`Feature::targets`].
            #[must_use]
            pub fn targets(&self) -> Vec<Target> {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.targets(),)+
                }
            }

            /// See [`Feature::is_euclidean`].
            #[must_use]
            pub fn is_euclidean(&self) -> bool {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.is_euclidean(),)+
                }
            }

            /// See [`Feature::distance_squared`].
            #[must_use]
            pub fn distance_squared(&self, measured: &[f64], target: &[f64]) -> f64 {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.distance_squared(measured, target),)+
                }
            }

            /// See [`Feature::check_target`].
            ///
            /// # Errors
            /// The kind's message.
            pub fn check_target(&self, target: &[f64]) -> Result<(), String> {
                match self {
                    $($(#[$attr])* Self::$kind(f) => f.check_target(target),)+
                }
            }

            /// See [`Feature::markers`].
            ///
            /// # Panics
            /// As [`AnyFeature::observe`].
            #[must_use]
            pub fn markers(&self, state: &FeatureState) -> Vec<Marker> {
                match (self, state) {
                    $($(#[$attr])* (Self::$kind(f), FeatureState::$kind(s)) => f.markers(s),)+
                    (f, s) => mismatch(f, s),
                }
            }
        }
    };
}

features! {
    Position => position::Position,
    Paint => paint::Paint,
    Orientation => orientation::Orientation,
    #[cfg(test)] Tally => tests::tally::Tally,
}

/// A state given to a feature of another kind: the state was not made by
/// this scene. Out of line, so the hot path keeps only a branch.
#[cold]
#[inline(never)]
fn mismatch(feature: &AnyFeature, state: &FeatureState) -> ! {
    panic!("feature state {state:?} does not belong to {feature:?}: a state of another scene?")
}
