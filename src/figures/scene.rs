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
            "y (m)",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        // The start paints nothing: no filled cell in either view.
        assert_eq!(svg.matches("<polygon").count(), 0, "no painted cell");
    }
}
