//! The figures of the primitive stage: the library, the ξ sweep, and the
//! discrepancy between two segments.

use crate::error::Result;
use crate::plot::{Figure, Panel, Series, Style};
use crate::primitives::{self, Library, Segments};

/// A joint name cut to fit a caption.
fn short(name: &str) -> &str {
    name.get(..name.len().min(14)).unwrap_or(name)
}

/// One thin line per primitive of `lib`, each sample mapped by `point`.
fn series_of(lib: &Library, point: impl Fn(usize, &[f64]) -> (f64, f64)) -> Vec<Series> {
    lib.primitives()
        .iter()
        .map(|p| Series {
            label: None,
            points: p
                .samples
                .iter()
                .enumerate()
                .map(|(k, s)| point(k, s))
                .collect(),
            style: Style::Thin,
            color: p.id,
        })
        .collect()
}

/// The paper's Fig. 4: every primitive against time per joint, in
/// degrees, plus an oblique projection of the first three joints.
#[must_use]
pub fn library(lib: &Library) -> Figure {
    let joints = lib.joints();
    let dt = 1.0 / lib.rate_hz();
    let mut panels: Vec<Panel> = joints
        .iter()
        .enumerate()
        .map(|(j, name)| Panel {
            title: name.clone(),
            x_label: "t within the primitive (s)".into(),
            y_label: "relative angle (deg)".into(),
            series: series_of(lib, |k, s| (k as f64 * dt, s[j].to_degrees())),
            ..Panel::default()
        })
        .collect();
    if joints.len() >= 3 {
        let (c, s) = (
            30f64.to_radians().cos() * 0.6,
            30f64.to_radians().sin() * 0.6,
        );
        panels.push(Panel {
            title: format!(
                "oblique view: {} across, {} up, {} in depth",
                short(&joints[0]),
                short(&joints[1]),
                short(&joints[2])
            ),
            x_label: "first joint + 0.52 × third (deg)".into(),
            y_label: "second joint + 0.3 × third (deg)".into(),
            series: series_of(lib, |_, q| {
                let q = [q[0].to_degrees(), q[1].to_degrees(), q[2].to_degrees()];
                (q[0] + c * q[2], q[1] + s * q[2])
            }),
            equal_axes: true,
            y_range: None,
        });
    }
    let title = format!(
        "{} primitives (τ = {} s, ξ = {:.4} rad) from {} segments",
        lib.len(),
        lib.tau_s(),
        lib.xi_rad(),
        lib.segments()
    );
    Figure::new(title, panels, 2)
}

/// The primitives kept against ξ, one line per segmentation (one per τ),
/// each over `steps` values of ξ ([`primitives::sweep`]).
///
/// # Errors
/// As [`primitives::sweep`], for a bad number of steps.
pub fn sweep(segmentations: &[Segments], steps: usize) -> Result<Figure> {
    let series = segmentations
        .iter()
        .enumerate()
        .map(|(i, s)| {
            Ok(Series {
                label: Some(format!("τ = {} s ({} segments)", s.tau, s.len())),
                points: primitives::sweep(s, steps)?
                    .into_iter()
                    .map(|(xi, n)| (xi, n as f64))
                    .collect(),
                style: Style::Thin,
                color: i,
            })
        })
        .collect::<Result<_>>()?;
    let panel = Panel {
        title: "primitives kept against ξ".into(),
        x_label: "ξ (rad)".into(),
        y_label: "primitives".into(),
        series,
        ..Panel::default()
    };
    Ok(Figure::new("Choosing ξ", vec![panel], 1))
}

/// The paper's Fig. 3: segments `a` and `b` in the plane of the first two
/// joints, with the distances between time-aligned samples whose sum
/// (over all joints) is J.
///
/// # Panics
/// If `a` or `b` is not a segment, or there are fewer than two joints.
#[must_use]
pub fn comparison(segments: &Segments, a: usize, b: usize) -> Figure {
    let s = segments;
    let d = s.joints.len();
    let points = |i: usize| -> Vec<(f64, f64)> {
        s.get(i)
            .chunks_exact(d)
            .map(|q| (q[0].to_degrees(), q[1].to_degrees()))
            .collect()
    };
    let (pa, pb) = (points(a), points(b));
    let mut series = vec![
        Series {
            label: Some(format!("segment {a}")),
            points: pa.clone(),
            style: Style::Thick,
            color: 0,
        },
        Series {
            label: Some(format!("segment {b}")),
            points: pb.clone(),
            style: Style::Thick,
            color: 1,
        },
    ];
    for (k, (p, q)) in pa.iter().zip(&pb).enumerate() {
        series.push(Series {
            label: (k == 1).then(|| "time-aligned distances".into()),
            points: vec![*p, *q],
            style: Style::Thin,
            color: 7,
        });
    }
    let panel = Panel {
        title: format!(
            "J = {:.3} rad over {} samples (all {} joints)",
            s.discrepancy(a, b),
            s.samples,
            d
        ),
        x_label: format!("{} (deg, relative)", s.joints[0]),
        y_label: format!("{} (deg, relative)", s.joints[1]),
        series,
        equal_axes: true,
        y_range: None,
    };
    Figure::new("Discrepancy between two segments", vec![panel], 1)
}
