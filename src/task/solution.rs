//! The solution file of a scene search.

use serde::{Deserialize, Serialize};

use super::{Parameters, ScenePoints};
use crate::error::Result;
use crate::format::{self, VersionedFile, check_finite, check_number};
use crate::search::{Outcome, Work};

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
    /// When the point's configuration is reached on the robot's own clock
    /// (the plain concatenation of primitives), seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search_time_s: Option<f64>,
    /// When it is reached on the timed trajectory, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arrival_s: Option<f64>,
    /// `arrival_s − time_s`: positive when late.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateness_s: Option<f64>,
    /// The features re-measured on the timed trajectory at the arrival.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub remeasured: Option<Vec<f64>>,
    /// The corridor error, mm: the hand's largest distance from the
    /// reference curve since the previous point (position features only;
    /// see `task::corridor_errors`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corridor_mm: Option<f64>,
    /// With time in the search: its bound on when the timing stage reaches
    /// this point, seconds (the `arrival` module of `task`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub earliest_s: Option<f64>,
    /// Whether the point is met and, on the timed trajectory, reached no
    /// later than `time_s` plus the late tolerance (when timed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub met_on_time: Option<bool>,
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

impl Stats {
    /// The statistics of a search that did `work` in `seconds` of wall
    /// time on `threads` worker threads.
    #[must_use]
    pub fn of(work: &Work, seconds: f64, threads: usize) -> Self {
        Self {
            nodes: work.nodes,
            primitives_executed: work.applied,
            fk_samples: work.samples,
            seconds,
            engine: work.engine.into(),
            threads,
            nodes_per_second: work.nodes as f64 / seconds.max(1e-9),
        }
    }
}

/// Everything a search produced, as written to `solution.json` (after its
/// `format` field, see [`VersionedFile`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// The resolved request and what was read.
    pub parameters: Parameters,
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
    /// The timed trajectory's summary, when it was made.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingSummary>,
    /// Points met and, on the timed trajectory, on time within the late
    /// tolerance (when timed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub met_on_time: Option<usize>,
    /// The late tolerance those are judged by, seconds (when timed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub late_tolerance_s: Option<f64>,
}

/// What timing the found path gave, as written to `solution.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingSummary {
    /// Output rate, Hz.
    pub rate_hz: f64,
    /// Duration of the timed trajectory, seconds.
    pub duration_s: f64,
    /// Per chain joint, the speed limit, deg/s (mm/s for prismatic joints;
    /// `null` for none).
    pub velocity_limit_deg_s: Vec<Option<f64>>,
    /// Per chain joint, the acceleration limit, deg/s² (mm/s²).
    pub acceleration_limit_deg_s2: Vec<f64>,
    /// Per chain joint, where the acceleration limit came from.
    pub acceleration_source: Vec<String>,
    /// Largest speed over its limit (at most 1), by the larger of two
    /// measures of the written rows: the `_vel` column, and the first
    /// differences of the positions at the output rate.
    pub peak_velocity_ratio: f64,
    /// Largest acceleration over its limit (at most 1), likewise: the
    /// `_acc` column, and the second differences of the positions.
    pub peak_acceleration_ratio: f64,
    /// Points reached more than one output sample after their time.
    pub late_points: usize,
    /// The largest lateness, seconds (0 when none is late).
    pub max_lateness_s: f64,
    /// Points whose re-measured features differ from the search's (beyond
    /// 1e-6 in the features' units, or another feature state).
    pub remeasure_differences: usize,
    /// Whether the features change in the same order on the timed
    /// trajectory as on the plain one (paint: the same cells, in order).
    pub same_order: bool,
}

impl TimingSummary {
    /// Where the acceleration limits came from, each source once, joined
    /// by `; ` (for summaries).
    #[must_use]
    pub fn acceleration_sources(&self) -> String {
        let sources: std::collections::BTreeSet<&str> = self
            .acceleration_source
            .iter()
            .map(String::as_str)
            .collect();
        sources.into_iter().collect::<Vec<_>>().join("; ")
    }
}

impl Solution {
    /// Assembles the solution; `achieved` are the features after each
    /// point's primitives.
    #[must_use]
    pub fn new(
        parameters: Parameters,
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
                search_time_s: None,
                arrival_s: None,
                lateness_s: None,
                remeasured: None,
                corridor_mm: None,
                earliest_s: None,
                met_on_time: None,
            })
            .collect();
        let costs: Vec<f64> = results.iter().filter_map(|p| p.cost).collect();
        let max_cost = costs.iter().copied().reduce(f64::max);
        let mean_cost = (!costs.is_empty()).then(|| costs.iter().sum::<f64>() / costs.len() as f64);
        Self {
            parameters,
            met: results.iter().filter(|p| p.met).count(),
            points: results,
            sequence: outcome.sequence.clone(),
            duration_s,
            max_cost,
            mean_cost,
            stats,
            timing: None,
            met_on_time: None,
            late_tolerance_s: None,
        }
    }

    /// Judges each timed point ([`super::TimedSolution::record`] first):
    /// met on time when met and its lateness is at most `tolerance_s`
    /// (within 10⁻⁹ relative, as the timing summary's late points); sets
    /// the total too. Points without a lateness are left as they are.
    pub fn judge_on_time(&mut self, tolerance_s: f64) {
        let mut total = 0;
        for p in &mut self.points {
            if let Some(late) = p.lateness_s {
                let on_time = p.met && late <= tolerance_s * (1.0 + 1e-9);
                p.met_on_time = Some(on_time);
                total += usize::from(on_time);
            }
        }
        self.met_on_time = Some(total);
        self.late_tolerance_s = Some(tolerance_s);
    }

    /// Records the search's arrival bounds, one per point.
    pub fn record_earliest(&mut self, earliest: &[f64]) {
        for (p, e) in self.points.iter_mut().zip(earliest) {
            p.earliest_s = Some(*e);
        }
    }
}

impl VersionedFile for Solution {
    /// 2: typed parameters with the inputs' digests (format 1's were
    /// untyped JSON).
    const FORMAT: u32 = 2;
    const WHAT: &'static str = "search solution";
    type Body = Self;

    fn body(&self) -> &Self {
        self
    }

    /// Format 1: the same fields, its parameters read by
    /// [`Parameters::from_format_1`].
    fn from_older(format: u32, text: &str, source_name: &str) -> Option<Result<Self>> {
        (format == 1).then(|| {
            let mut value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
                format::invalid(
                    source_name,
                    format!("not JSON ({e}); expected a search solution"),
                )
            })?;
            let parameters = Parameters::from_format_1(&value["parameters"], source_name)?;
            value["parameters"] = serde_json::to_value(&parameters).expect("plain data");
            let solution: Self = serde_json::from_value(value).map_err(|e| {
                format::invalid(source_name, format!("not a valid search solution: {e}"))
            })?;
            Self::from_body(solution, source_name)
        })
    }

    /// Checks that the points are numbered 1..K, that each point's depth
    /// counts its primitives and the sequence is theirs in order, that
    /// `met` counts the points met, and that every number is finite.
    fn from_body(solution: Self, source_name: &str) -> Result<Self> {
        let bad = |message: String| format::invalid(source_name, message);
        solution.parameters.check(source_name)?;
        let mut sequence = Vec::new();
        for (i, p) in solution.points.iter().enumerate() {
            let field = |name: &str| format!("points[{i}].{name}");
            if p.index != i + 1 {
                return Err(bad(format!(
                    "{} is {}, should be {}",
                    field("index"),
                    p.index,
                    i + 1
                )));
            }
            if p.depth != p.primitives.len() {
                return Err(bad(format!(
                    "{} is {}, but the point has {} primitives",
                    field("depth"),
                    p.depth,
                    p.primitives.len()
                )));
            }
            if p.achieved.len() != p.target.len() {
                return Err(bad(format!(
                    "{} has {} values for {} target values",
                    field("achieved"),
                    p.achieved.len(),
                    p.target.len()
                )));
            }
            check_number(source_name, &field("time_s"), p.time_s)?;
            check_finite(source_name, &field("target"), &p.target)?;
            check_finite(source_name, &field("achieved"), &p.achieved)?;
            if let Some(cost) = p.cost {
                check_number(source_name, &field("cost"), cost)?;
            }
            for (name, value) in [
                ("search_time_s", p.search_time_s),
                ("arrival_s", p.arrival_s),
                ("lateness_s", p.lateness_s),
                ("earliest_s", p.earliest_s),
            ] {
                if let Some(v) = value {
                    check_number(source_name, &field(name), v)?;
                }
            }
            if let Some(c) = p.corridor_mm {
                check_finite(source_name, &field("corridor_mm"), &[c])?;
            }
            if let Some(values) = &p.remeasured {
                check_finite(source_name, &field("remeasured"), values)?;
            }
            sequence.extend_from_slice(&p.primitives);
        }
        if solution.sequence != sequence {
            return Err(bad("sequence is not the points' primitives in order".into()));
        }
        let met = solution.points.iter().filter(|p| p.met).count();
        if solution.met != met {
            return Err(bad(format!(
                "met is {}, but {met} points are met",
                solution.met
            )));
        }
        check_number(source_name, "duration_s", solution.duration_s)?;
        for (field, cost) in [
            ("max_cost", solution.max_cost),
            ("mean_cost", solution.mean_cost),
        ] {
            if let Some(cost) = cost {
                check_number(source_name, field, cost)?;
            }
        }
        Ok(solution)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use serde_json::{Value, json};

    /// A format 2 solution's parameters (no inputs recorded).
    fn parameters() -> Value {
        json!({
            "task": "teo-paint", "scene": "teo-paint", "library": "lib.json",
            "reference": "ref.csv", "epsilon": 0.1, "depth": 2, "points": 2, "snap": true,
            "engine": "incremental", "threads": 1, "max_nodes": 50_000_000,
            "time_limit_s": null, "prune": true, "candidates": 10, "width": 8,
            "deterministic": true, "timing": "off", "late_tolerance_s": 0.02,
        })
    }

    /// A two-point solution file: primitives 3 then 1, 4; one point met.
    fn file() -> Value {
        let point = |index: usize, primitives: &[usize], met: bool| {
            json!({
                "index": index, "time_s": 1.5 * index as f64, "target": [10.0],
                "achieved": [10.05], "primitives": primitives, "depth": primitives.len(),
                "cost": 0.05, "met": met, "nodes": 12, "time_limited": false,
            })
        };
        json!({
            "format": 2,
            "parameters": parameters(),
            "points": [point(1, &[3], true), point(2, &[1, 4], false)],
            "sequence": [3, 1, 4], "duration_s": 1.5, "met": 1,
            "max_cost": 0.05, "mean_cost": 0.05,
            "stats": {
                "nodes": 24, "primitives_executed": 30, "fk_samples": 750,
                "seconds": 0.01, "engine": "incremental", "threads": 1,
                "nodes_per_second": 2400.0,
            },
        })
    }

    #[test]
    fn solution_file_round_trips() {
        let text = serde_json::to_string_pretty(&file()).unwrap();
        let solution = Solution::from_json(&text, "sol.json").unwrap();
        let written = solution.to_json();
        assert!(
            written.starts_with("{\n  \"format\": 2,\n  \"parameters\""),
            "{written}"
        );
        assert_eq!(serde_json::from_str::<Value>(&written).unwrap(), file());
        assert_eq!(solution.sequence, [3, 1, 4]);
    }

    #[test]
    fn a_format_1_solution_reads_with_its_parameters_typed() {
        let mut old = file();
        old["format"] = json!(1);
        // Format 1's parameters were untyped: any of them may be missing.
        old["parameters"] = json!({"epsilon": 0.1, "task": "teo-paint", "threads": 2});
        let solution = Solution::from_json(&old.to_string(), "old.json").unwrap();
        let p = &solution.parameters;
        assert_eq!((p.epsilon, p.threads), (0.1, 2));
        assert_eq!(p.task.as_deref(), Some("teo-paint"));
        assert_eq!(p.timing, super::super::Switch::Off);
        assert!(p.inputs.is_none());
        // It writes format 2, which reads back as itself.
        let again = Solution::from_json(&solution.to_json(), "new.json").unwrap();
        assert_eq!(again, solution);
        // A format 1 parameter of the wrong type names the file.
        old["parameters"] = json!({"epsilon": "small"});
        let e = Solution::from_json(&old.to_string(), "old.json").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("old.json: parameters are not valid"),
            "{e}"
        );
    }

    #[test]
    fn bad_solution_files_name_the_file_and_the_field() {
        type Edit = fn(&mut Value);
        let cases: &[(Edit, &str)] = &[
            (
                |v| v["points"][1]["index"] = json!(3),
                "points[1].index is 3, should be 2",
            ),
            (
                |v| v["points"][0]["depth"] = json!(2),
                "points[0].depth is 2, but the point has 1 primitives",
            ),
            (
                |v| v["points"][1]["achieved"] = json!([1.0, 2.0]),
                "points[1].achieved has 2 values for 1 target values",
            ),
            (
                |v| v["sequence"] = json!([3, 4, 1]),
                "sequence is not the points' primitives",
            ),
            (|v| v["met"] = json!(2), "met is 2, but 1 points are met"),
            (|v| v["format"] = json!(7), "search solution format 7"),
            (
                |v| v["points"] = json!({}),
                "not a valid search solution: invalid type: map",
            ),
        ];
        for (edit, needle) in cases {
            let mut value = file();
            edit(&mut value);
            let e = Solution::from_json(&value.to_string(), "sol.json").unwrap_err();
            let message = e.to_string();
            assert!(
                matches!(e, Error::InvalidValue { .. })
                    && message.starts_with("sol.json: ")
                    && message.contains(needle),
                "{message} (wanted {needle})"
            );
        }
        // JSON has no NaN: a non-finite value only comes from code.
        let mut solution: Solution = serde_json::from_value(file()).unwrap();
        solution.points[1].cost = Some(f64::NAN);
        let e = Solution::from_body(solution, "built")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("built: points[1].cost must be a finite number"),
            "{e}"
        );
    }
}
