//! What a run's library can reach before its search: the resolved run's
//! points, depth and ε handed to [`crate::reach::check`].

use super::Resolved;
use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::reach::{self, Budget, Check, Options};
use crate::series::TimeSeries;

impl Resolved<'_> {
    /// Walks `library` (named `library_name` in messages) from the scene's
    /// start within this run's budget: d primitives per point over the
    /// points `reference` is cut into (see [`crate::reach`]).
    ///
    /// # Errors
    /// The points' ([`Resolved::points_of`]), the binding's and
    /// [`reach::check`]'s.
    pub fn reach(
        &self,
        library: &Library,
        library_name: &str,
        reference: &TimeSeries,
        options: &Options,
    ) -> Result<Check> {
        let scene = self.setting.scene;
        let points = self.points_of(reference)?;
        let motions = Motions::bind(scene, library, library_name)?;
        reach::check(
            scene,
            &motions,
            &points,
            Budget {
                depth: self.options.depth,
                epsilon: self.options.epsilon,
            },
            options,
        )
    }
}
