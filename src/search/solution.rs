//! The solution file of a scene search.

use serde::{Deserialize, Serialize};

use super::{Outcome, ScenePoints};

// The result figure moved to `crate::figures`; these names stay until
// `search/mod.rs` stops re-exporting them.
pub use crate::figures::{Run, features as figure};

/// Version of the solution file.
pub const FORMAT: u32 = 1;

/// One point of the search, as written to `solution.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// 1-based point index k.
    pub index: usize,
    /// Target time t_k, seconds.
    pub time_s: f64,
    /// Target values X_k, in the scene's feature units.
    pub target: Vec<f64>,
    /// Features reached after this point's primitives.
    pub achieved: Vec<f64>,
    /// Primitive ids appended for this point.
    pub primitives: Vec<usize>,
    /// Their number.
    pub depth: usize,
    /// ‖achieved − target‖ (`null` if nothing was feasible).
    pub cost: Option<f64>,
    /// Whether the cost is below ε.
    pub met: bool,
    /// Nodes evaluated for this point.
    pub nodes: u64,
    /// Whether the time limit stopped this point's search.
    pub time_limited: bool,
}

/// Search statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Nodes evaluated (the algorithm's count).
    pub nodes: u64,
    /// Primitives executed (all threads, including work past accepted
    /// nodes and, for naive, the replays of P).
    pub primitives_executed: u64,
    /// Forward-kinematics samples computed.
    pub fk_samples: u64,
    /// Wall time of the search, seconds.
    pub seconds: f64,
    /// `naive` or `incremental`.
    pub engine: String,
    /// Worker threads.
    pub threads: usize,
    /// Nodes per second.
    pub nodes_per_second: f64,
}

/// Everything a search produced, as written to `solution.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// File format version.
    pub format: u32,
    /// Every parameter and input name.
    pub parameters: serde_json::Value,
    /// One entry per point.
    pub points: Vec<PointResult>,
    /// The full primitive sequence.
    pub sequence: Vec<usize>,
    /// Its duration, seconds.
    pub duration_s: f64,
    /// Points met.
    pub met: usize,
    /// Largest point cost.
    pub max_cost: Option<f64>,
    /// Mean point cost.
    pub mean_cost: Option<f64>,
    /// Statistics.
    pub stats: Stats,
}

impl Solution {
    /// Assembles the solution; `achieved` are the features after each
    /// point's primitives.
    #[must_use]
    pub fn new(
        parameters: serde_json::Value,
        points: &ScenePoints,
        outcome: &Outcome,
        achieved: Vec<Vec<f64>>,
        duration_s: f64,
        stats: Stats,
    ) -> Self {
        let results: Vec<PointResult> = outcome
            .steps
            .iter()
            .zip(achieved)
            .enumerate()
            .map(|(i, (step, achieved))| PointResult {
                index: i + 1,
                time_s: points.times[i],
                target: points.values[i].clone(),
                achieved,
                primitives: step.actions.clone(),
                depth: step.actions.len(),
                cost: step.cost,
                met: step.met,
                nodes: step.nodes,
                time_limited: step.time_limited,
            })
            .collect();
        let costs: Vec<f64> = results.iter().filter_map(|p| p.cost).collect();
        let max_cost = costs.iter().copied().reduce(f64::max);
        let mean_cost = (!costs.is_empty()).then(|| costs.iter().sum::<f64>() / costs.len() as f64);
        Self {
            format: FORMAT,
            parameters,
            met: results.iter().filter(|p| p.met).count(),
            points: results,
            sequence: outcome.sequence.clone(),
            duration_s,
            max_cost,
            mean_cost,
            stats,
        }
    }

    /// Pretty JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        crate::output::to_pretty_json(self)
    }
}
