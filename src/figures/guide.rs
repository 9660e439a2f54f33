//! The guided-trajectory figure.

use crate::guide::Guided;
use crate::plot::{Figure, Panel, Series, Style};

/// The paper's Fig. 2: every joint of a guided trajectory against time, in
/// degrees.
#[must_use]
pub fn guided(guided: &Guided) -> Figure {
    let d = guided.joints.len();
    let series = (0..d)
        .map(|j| Series {
            label: Some(guided.joints[j].clone()),
            points: (0..guided.len())
                .map(|i| {
                    (
                        i as f64 / guided.rate,
                        guided.samples[i * d + j].to_degrees(),
                    )
                })
                .collect(),
            style: Style::Thin,
            color: j,
        })
        .collect();
    let panel = Panel {
        title: format!(
            "{} joints, {:.1} s at {} Hz",
            d,
            guided.duration(),
            guided.rate
        ),
        x_label: "t (s)".into(),
        y_label: "joint angle (deg)".into(),
        series,
        ..Panel::default()
    };
    Figure::new("Guided joint trajectory", vec![panel], 1)
}
