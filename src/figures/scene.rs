//! Drawing a scene: the arm at a configuration, the wall's cells (painted
//! or not), the reach targets (the clean circle), and optionally the hand's
//! path, in two orthographic views.

use crate::plot::{Figure, Panel, Series, Style};
use crate::robot::kinematics::joint_points;
use crate::scene::{Scene, State};

/// The two views: front (y–z, looking along x at the robot) and side (x–z).
const VIEWS: [(&str, usize, usize); 2] = [("front view", 1, 2), ("side view", 0, 2)];

/// The scene at `state` (the arm at its configuration, the cells it has
/// painted), with the hand's `path` if given: the paper's Fig. 8.
#[must_use]
pub fn scene(scene: &Scene, state: &State, path: Option<&[[f64; 3]]>, title: &str) -> Figure {
    let q = &state.q[..scene.chain.dof()];
    // From the first joint on: the base origin is the floor under the
    // robot, and a line from it would cross the view.
    let arm: Vec<[f64; 3]> = joint_points(&scene.chain, q).split_off(1);
    let markers: Vec<_> = scene
        .features
        .iter()
        .zip(&state.features)
        .flat_map(|(f, s)| f.markers(s))
        .collect();
    let targets = scene.reach.clone();
    let capsules = capsules(scene, q);
    let panels = VIEWS
        .iter()
        .map(|&(view, a, b)| {
            let mut series = Vec::new();
            for (i, m) in markers.iter().enumerate() {
                let mut corners: Vec<(f64, f64)> = m.corners.iter().map(|c| (c[a], c[b])).collect();
                corners.push(corners[0]);
                series.push(Series {
                    label: (i == 0).then(|| "wall cells (red: painted)".into()),
                    points: corners.clone(),
                    style: Style::Thin,
                    color: 7,
                });
                if m.active {
                    series.push(Series {
                        label: None,
                        points: corners,
                        style: Style::Area,
                        color: 1,
                    });
                }
            }
            if !targets.is_empty() {
                let mut ring: Vec<(f64, f64)> =
                    targets.iter().map(|t| (t.point[a], t.point[b])).collect();
                ring.push(ring[0]);
                series.push(Series {
                    label: Some("targets to reach".into()),
                    points: ring,
                    style: Style::Dotted,
                    color: 2,
                });
            }
            if let Some(path) = path {
                series.push(Series {
                    label: Some("hand path".into()),
                    points: path.iter().map(|p| (p[a], p[b])).collect(),
                    style: Style::Thin,
                    color: 3,
                });
            }
            for (i, &(p, q, r)) in capsules.iter().enumerate() {
                series.push(Series {
                    label: (i == 0).then(|| "body (capsules)".into()),
                    points: outline((p[a], p[b]), (q[a], q[b]), r),
                    style: Style::Thin,
                    color: 4,
                });
            }
            series.push(Series {
                label: Some("arm".into()),
                points: arm.iter().map(|p| (p[a], p[b])).collect(),
                style: Style::Thick,
                color: 0,
            });
            series.push(Series {
                label: None,
                points: arm.iter().map(|p| (p[a], p[b])).collect(),
                style: Style::Dots,
                color: 0,
            });
            series.push(Series {
                label: Some("hand".into()),
                points: vec![(state.point[a], state.point[b])],
                style: Style::Crosses,
                color: 1,
            });
            let axis = |i: usize| format!("{} (m)", ["x", "y", "z"][i]);
            Panel {
                title: format!(
                    "{view} ({} against {})",
                    ["x", "y", "z"][b],
                    ["x", "y", "z"][a]
                ),
                x_label: axis(a),
                y_label: axis(b),
                series,
                equal_axes: true,
                y_range: None,
            }
        })
        .collect();
    let mut figure = Figure::new(title, panels, 2);
    figure.panel_size = (480, 440);
    figure
}

/// The body's capsules (the parts with a radius) at `q`: ends and radius.
fn capsules(scene: &Scene, q: &[f64]) -> Vec<([f64; 3], [f64; 3], f64)> {
    scene
        .body
        .part_ends(&scene.chain, q)
        .into_iter()
        .zip(&scene.body.parts)
        .filter(|(_, part)| part.radius > 0.0)
        .map(|((a, b), part)| (a, b, part.radius))
        .collect()
}

/// The outline of a capsule's orthographic projection, ends `p`, `q`
/// (projected) and radius `r`: two half circles joined by the tangents, a
/// closed polyline.
fn outline(p: (f64, f64), q: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    const STEPS: u32 = 16;
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    // The axis' direction in the view; any for an end-on view.
    let angle = if dx == 0.0 && dy == 0.0 {
        0.0
    } else {
        dy.atan2(dx)
    };
    let half = |c: (f64, f64), from: f64| {
        (0..=STEPS).map(move |k| {
            let t = from + std::f64::consts::PI * f64::from(k) / f64::from(STEPS);
            (c.0 + r * t.cos(), c.1 + r * t.sin())
        })
    };
    let quarter = std::f64::consts::FRAC_PI_2;
    let mut points: Vec<(f64, f64)> = half(q, angle - quarter)
        .chain(half(p, angle + quarter))
        .collect();
    points.push(points[0]);
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paint_scene_figure_shows_wall_and_arm() {
        let scene = Scene::load("teo-paint").unwrap();
        let svg = super::scene(&scene, &scene.initial_state(), None, "teo-paint")
            .to_svg()
            .unwrap();
        for text in [
            "teo-paint",
            "front view",
            "side view",
            "wall cells",
            "arm",
            "body (capsules)",
            "y (m)",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        // The start paints nothing: no filled cell in either view.
        assert_eq!(svg.matches("<polygon").count(), 0, "no painted cell");
    }

    /// A capsule's outline lies at its radius from its projected axis,
    /// and goes round it (both ends' far sides are on it).
    #[test]
    fn a_capsules_outline_is_its_radius_from_its_axis() {
        let (p, q, r) = ((0.1, -0.2), (0.4, 0.2), 0.05);
        let points = outline(p, q, r);
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let l2 = dx * dx + dy * dy;
        for &(x, y) in &points {
            let t = (((x - p.0) * dx + (y - p.1) * dy) / l2).clamp(0.0, 1.0);
            let (ex, ey) = (x - p.0 - t * dx, y - p.1 - t * dy);
            assert!(((ex * ex + ey * ey).sqrt() - r).abs() < 1e-12);
        }
        let l = l2.sqrt();
        let beyond = |c: (f64, f64), s: f64| (c.0 + s * r * dx / l, c.1 + s * r * dy / l);
        for far in [beyond(q, 1.0), beyond(p, -1.0)] {
            assert!(
                points
                    .iter()
                    .any(|&(x, y)| (x - far.0).hypot(y - far.1) < 1e-12)
            );
        }
        assert_eq!(points.first(), points.last(), "closed");
    }
}
