//! The search figure: reference and achieved features.

use crate::error::Result;
use crate::plot::{Figure, Panel, Series, Style, label_with_unit};
use crate::scene::Scene;
use crate::series::TimeSeries;
use crate::task::ScenePoints;

/// One achieved trajectory to draw.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// Legend entry.
    pub label: &'a str,
    /// The features, sample by sample.
    pub features: &'a TimeSeries,
    /// The features after each point's primitives, if known.
    pub at_points: Option<&'a [Vec<f64>]>,
    /// When each point was reached on this run's clock [default: the
    /// points' times].
    pub arrivals: Option<&'a [f64]>,
}

/// The paper's Figs. 6 and 7: per feature, the reference and the achieved
/// trajectories against time, with each point's target (dots) and achieved
/// value (crosses); a 3-feature spatial task also gets its top view.
///
/// # Errors
/// Never for finite data.
pub fn features(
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
                        points: run
                            .arrivals
                            .unwrap_or(&points.times)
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
