//! The generalization figure.

use crate::error::Result;
use crate::generalize::Generalization;
use crate::plot::{Figure, Panel, Series, Style, label_with_unit};
use crate::series::TimeSeries;

/// The paper's generalization figure: per feature, every repetition
/// against rescaled time (thin), the interval averages (dots) and the
/// generalized trajectory sampled at `samples` times (thick); for three
/// features also the X–Y and X–Z projections.
///
/// # Errors
/// [`Error::InvalidValue`](crate::Error::InvalidValue) if `samples < 2`.
pub fn generalization(
    repetitions: &[TimeSeries],
    g: &Generalization,
    samples: usize,
) -> Result<Figure> {
    let result = g.sample(samples)?;
    let features = g.features();
    let rescaled = |rep: &TimeSeries, f: usize| -> Vec<(f64, f64)> {
        let t0 = rep.times()[0];
        let d = rep.times()[rep.len() - 1] - t0;
        rep.times()
            .iter()
            .zip(rep.column(f))
            .map(|(t, v)| ((t - t0) / d * g.duration_s(), v))
            .collect()
    };
    let mut panels: Vec<Panel> = (0..g.width())
        .map(|f| {
            let mut series: Vec<Series> = repetitions
                .iter()
                .enumerate()
                .map(|(i, rep)| Series {
                    label: (i == 0).then(|| format!("repetitions ({})", repetitions.len())),
                    points: rescaled(rep, f),
                    style: Style::Thin,
                    color: 7,
                })
                .collect();
            series.push(Series {
                label: Some(format!("interval averages (N = {})", g.intervals())),
                points: g
                    .node_times_s()
                    .iter()
                    .zip(g.averages())
                    .map(|(t, a)| (*t, a[f]))
                    .collect(),
                style: Style::Dots,
                color: 1,
            });
            series.push(Series {
                label: Some("generalized (linear RBF)".into()),
                points: result
                    .times()
                    .iter()
                    .copied()
                    .zip(result.column(f))
                    .collect(),
                style: Style::Thick,
                color: 0,
            });
            Panel {
                title: format!("{} against time", label_with_unit(&features[f])),
                x_label: "rescaled time (s of the mean duration)".into(),
                y_label: label_with_unit(&features[f]),
                series,
                ..Panel::default()
            }
        })
        .collect();
    if g.width() == 3 {
        for (a, b, view) in [(0, 1, "top view"), (0, 2, "side view")] {
            let mut series: Vec<Series> = repetitions
                .iter()
                .map(|rep| Series {
                    label: None,
                    points: rep.column(a).zip(rep.column(b)).collect(),
                    style: Style::Thin,
                    color: 7,
                })
                .collect();
            series.push(Series {
                label: None,
                points: g.averages().iter().map(|v| (v[a], v[b])).collect(),
                style: Style::Dots,
                color: 1,
            });
            series.push(Series {
                label: Some("generalized".into()),
                points: result.column(a).zip(result.column(b)).collect(),
                style: Style::Thick,
                color: 0,
            });
            panels.push(Panel {
                title: format!("{} against {} ({view})", features[b], features[a]),
                x_label: label_with_unit(&features[a]),
                y_label: label_with_unit(&features[b]),
                series,
                equal_axes: true,
                y_range: None,
            });
        }
    }
    let title = format!(
        "Generalization of {} repetitions: D = {:.2} s, {} intervals",
        repetitions.len(),
        g.duration_s(),
        g.intervals()
    );
    Ok(Figure::new(title, panels, 2))
}
