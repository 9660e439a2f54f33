//! The solution file and the result figure of a scene search.

use serde::{Deserialize, Serialize};

use super::{Outcome, ScenePoints};
use crate::error::Result;
use crate::plot::{Figure, Panel, Series, Style, label_with_unit};
use crate::scene::Scene;
use crate::series::TimeSeries;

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

/// One achieved trajectory to draw.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// Legend entry.
    pub label: &'a str,
    /// The features, sample by sample.
    pub features: &'a TimeSeries,
    /// The features after each point's primitives, if known.
    pub at_points: Option<&'a [Vec<f64>]>,
}

/// The paper's Figs. 6 and 7: per feature, the reference and the achieved
/// trajectories against time, with each point's target (dots) and achieved
/// value (crosses); a 3-feature spatial task also gets its top view.
///
/// # Errors
/// Never for finite data.
pub fn figure(
    scene: &Scene,
    reference: Option<(&TimeSeries, &ScenePoints)>,
    runs: &[Run<'_>],
    title: &str,
) -> Result<Figure> {
    let columns = scene.columns();
    let mut panels: Vec<Panel> = columns
        .iter()
        .enumerate()
        .map(|(f, name)| {
            let mut series = Vec::new();
            if let Some((r, points)) = reference {
                if let Some(c) = r.position(name) {
                    series.push(Series {
                        label: Some("reference".into()),
                        points: r.times().iter().copied().zip(r.column(c)).collect(),
                        style: Style::Thick,
                        color: 7,
                    });
                }
                series.push(Series {
                    label: Some(format!("targets (K = {})", points.times.len())),
                    points: points
                        .times
                        .iter()
                        .zip(&points.values)
                        .map(|(t, v)| (*t, v[f]))
                        .collect(),
                    style: Style::Dots,
                    color: 7,
                });
            }
            for (i, run) in runs.iter().enumerate() {
                let achieved = run.features;
                series.push(Series {
                    label: Some(run.label.to_owned()),
                    points: achieved
                        .times()
                        .iter()
                        .copied()
                        .zip(achieved.column(f))
                        .collect(),
                    style: Style::Thin,
                    color: i,
                });
                if let (Some(values), Some((_, points))) = (run.at_points, reference) {
                    series.push(Series {
                        label: None,
                        points: points
                            .times
                            .iter()
                            .zip(values.iter())
                            .map(|(t, v)| (*t, v[f]))
                            .collect(),
                        style: Style::Crosses,
                        color: i,
                    });
                }
            }
            Panel {
                title: format!("{} against time", label_with_unit(name)),
                x_label: "t (s)".into(),
                y_label: label_with_unit(name),
                series,
                ..Panel::default()
            }
        })
        .collect();
    if columns.len() == 3 && columns.iter().all(|c| c.ends_with("_mm")) {
        let mut series = Vec::new();
        if let Some((r, points)) = reference {
            series.push(Series {
                label: Some("reference".into()),
                points: r.column(0).zip(r.column(1)).collect(),
                style: Style::Thick,
                color: 7,
            });
            series.push(Series {
                label: None,
                points: points.values.iter().map(|v| (v[0], v[1])).collect(),
                style: Style::Dots,
                color: 7,
            });
        }
        for (i, run) in runs.iter().enumerate() {
            series.push(Series {
                label: Some(run.label.to_owned()),
                points: run.features.column(0).zip(run.features.column(1)).collect(),
                style: Style::Thin,
                color: i,
            });
        }
        panels.push(Panel {
            title: "path, top view".into(),
            x_label: label_with_unit(&columns[0]),
            y_label: label_with_unit(&columns[1]),
            series,
            equal_axes: true,
            y_range: None,
        });
    }
    Ok(Figure::new(title, panels, 2))
}
