//! The timing figure: joint speeds and accelerations against their limits.

use crate::plot::{Figure, Panel, Series, Style};
use crate::robot::{Chain, JointKind};
use crate::timing::{Limits, Timed};

/// Per moving joint, speed and acceleration of the timed trajectory
/// against time (degrees for revolute joints, mm for prismatic ones),
/// with the limits as dotted lines at ±limit. Joints that do not move are
/// left out.
#[must_use]
pub fn timing(chain: &Chain, timed: &Timed, limits: &Limits, title: &str) -> Figure {
    let times: Vec<f64> = (0..timed.len())
        .map(|r| r as f64 / timed.rate_hz())
        .collect();
    let end = times.last().copied().unwrap_or(0.0);
    let moving: Vec<usize> = (0..chain.dof())
        .filter(|&j| {
            (1..timed.len())
                .any(|r| timed.position(r)[j].to_bits() != timed.position(0)[j].to_bits())
        })
        .collect();
    let unit = |j: usize| match chain.joints()[j].kind() {
        JointKind::Prismatic => (1e3, "mm"),
        _ => (180.0 / std::f64::consts::PI, "deg"),
    };
    let panel = |what: &str, suffix: &str, value: &dyn Fn(usize, usize) -> f64, limit: &[f64]| {
        let mut series = Vec::new();
        for (i, &j) in moving.iter().enumerate() {
            let (scale, _) = unit(j);
            series.push(Series {
                label: Some(chain.joints()[j].name().to_owned()),
                points: times
                    .iter()
                    .enumerate()
                    .map(|(r, t)| (*t, value(r, j) * scale))
                    .collect(),
                style: Style::Thin,
                color: i,
            });
        }
        // One dotted pair of lines per distinct limit (TEO: one for all).
        let mut drawn: Vec<f64> = Vec::new();
        for &j in &moving {
            let value = limit[j] * unit(j).0;
            if !value.is_finite() || drawn.contains(&value) {
                continue;
            }
            drawn.push(value);
            for sign in [1.0, -1.0] {
                series.push(Series {
                    label: (sign > 0.0).then(|| format!("limit ±{value:.0}")),
                    points: (0..=200)
                        .map(|k| (end * f64::from(k) / 200.0, sign * value))
                        .collect(),
                    style: Style::Dotted,
                    color: 7,
                });
            }
        }
        let unit = moving.first().map_or("deg", |&j| unit(j).1);
        Panel {
            title: format!("joint {what} against time"),
            x_label: "t (s)".into(),
            y_label: format!("{what} ({unit}{suffix})"),
            series,
            ..Panel::default()
        }
    };
    let speed = panel(
        "speed",
        "/s",
        &|r, j| timed.velocity(r)[j],
        limits.velocity(),
    );
    let accel = panel(
        "acceleration",
        "/s²",
        &|r, j| timed.acceleration(r)[j],
        limits.acceleration(),
    );
    Figure::new(title, vec![speed, accel], 1)
}
