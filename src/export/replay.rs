//! An animated replay of a timed trajectory: one self-contained HTML page.
//!
//! The page draws, frame by frame, the arm (the polyline of its joint
//! frames from forward kinematics, as in the scene figures), the wall's
//! cells turning red as they are painted, the hand's trail and the targets
//! (cell centres, the clean circle's points), in a front view (y–z), a
//! side view (x–z) and a top view (x–y), with a time slider, play/pause and the time in seconds
//! on the reference's clock. It needs no network and no external script:
//! the data are embedded as JSON and drawn on two canvases by a small
//! inline script.
//!
//! **Frames.** The timed trajectory is decimated to about `fps` frames per
//! second: frame `f` is row `min(f · step, last)` with
//! `step = max(1, round(rate / fps))`, so the last row is always the
//! last frame. A time `t` (the slider, or `#t=12.5` in the address) shows
//! frame `round(t · rate / step)`; [`state_at`] computes the same frame
//! and its painted cells in Rust, which is how the browser test checks
//! the page.
//!
//! **Checked state.** The page writes what it shows into the attributes of
//! `<div id="state">`: `data-frame`, `data-time` (seconds), `data-painted`
//! (the painted cells, comma-separated, numbered row-major wall after
//! wall) and `data-errors` (how many script errors or `console.error`
//! calls happened; their messages go into `<pre id="errors">`).

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::{PointTarget, Track};
use crate::robot::kinematics::joint_points;
use crate::scene::{AnyFeature, Scene};
use crate::task::TimedSolution;

/// How the page is made.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The page's title.
    pub title: String,
    /// Frames per second to decimate to.
    pub fps: f64,
}

/// Rows between frames at `rate_hz` for about `fps` frames per second.
#[must_use]
pub fn step(rate_hz: f64, fps: f64) -> usize {
    ((rate_hz / fps).round() as usize).max(1)
}

/// The frames' rows: every `step`-th and the last.
fn frame_rows(rows: usize, step: usize) -> Vec<usize> {
    super::ros2::rows(rows, step)
}

/// What the page shows at time `t_s`: the frame, its time in seconds and
/// the painted cells (numbered row-major, wall after wall), as the page's
/// `data-frame`, `data-time` and `data-painted` say.
#[must_use]
pub fn state_at(track: &Track, fps: f64, t_s: f64) -> (usize, f64, Vec<usize>) {
    let step = step(track.rate_hz, fps);
    let rows = frame_rows(track.tool.len(), step);
    let frame = ((t_s * track.rate_hz / step as f64).round().max(0.0) as usize).min(rows.len() - 1);
    let row = rows[frame];
    let mut painted = Vec::new();
    let mut offset = 0;
    for wall in &track.walls {
        painted.extend(wall.painted(row).into_iter().map(|c| c + offset));
        offset += wall.corners.len();
    }
    (frame, row as f64 / track.rate_hz, painted)
}

/// Rounds to 0.1 mm: the page draws at well under that, and the file is
/// half the size.
fn mm(p: [f64; 3]) -> [f64; 3] {
    p.map(|v| (v * 1e4).round() / 1e4)
}

/// The page's data.
fn data(scene: &Scene, timed: &TimedSolution, targets: &[PointTarget], options: &Options) -> Value {
    let track = Track::new(scene, timed);
    let t = &timed.timed;
    let rate = t.rate_hz();
    let step = step(rate, options.fps);
    let rows = frame_rows(t.len(), step);
    // From the first joint on, as the scene figures draw it: the base
    // origin is the floor under the robot.
    let arm: Vec<Vec<[f64; 3]>> = rows
        .iter()
        .map(|&r| {
            joint_points(&scene.chain, t.position(r))
                .split_off(1)
                .into_iter()
                .map(mm)
                .collect()
        })
        .collect();
    let tool: Vec<[f64; 3]> = rows.iter().map(|&r| mm(track.tool[r])).collect();
    let cells: Vec<Value> = track
        .walls
        .iter()
        .flat_map(|w| {
            w.corners
                .iter()
                .zip(&w.painted_row)
                .map(|(c, p)| json!({"corners": c.map(mm), "painted_row": p}))
        })
        .collect();
    let scene_points: Vec<[f64; 3]> = scene.targets().iter().map(|t| mm(t.point)).collect();
    let mut points: Vec<[f64; 3]> = Vec::new();
    // A position feature with all three axes: its targets are points.
    let mut at = 0;
    for f in &scene.features {
        let width = f.columns().len();
        if let AnyFeature::Position(p) = f
            && p.axes == [0, 1, 2]
        {
            points.extend(targets.iter().map(|k| {
                mm([0, 1, 2].map(|i| k.values.get(at + i).copied().unwrap_or(0.0) / 1e3))
            }));
        }
        at += width;
    }
    let columns = scene.columns();
    let features: Vec<Vec<f64>> = rows
        .iter()
        .map(|&r| {
            timed
                .features
                .row(r)
                .iter()
                .map(|v| (v * 100.0).round() / 100.0)
                .collect()
        })
        .collect();
    let duration = t.duration_s();
    json!({
        "title": options.title,
        "rate": rate,
        "step": step,
        "rows": rows,
        "duration": duration,
        "arm": arm,
        "tool": tool,
        "cells": cells,
        "targets": points,
        "scene_targets": scene_points,
        "columns": columns,
        "features": features,
        "points": targets.iter().map(|k| k.time_s).collect::<Vec<_>>(),
    })
}

/// The replay page of `timed` in `scene`, with the reference's `targets`.
#[must_use]
pub fn to_html(
    scene: &Scene,
    timed: &TimedSolution,
    targets: &[PointTarget],
    options: &Options,
) -> String {
    let data = data(scene, timed, targets, options);
    let legend = legend(scene, &data);
    let data = data.to_string();
    // `</script>` inside the JSON would end the element.
    let data = data.replace("</", "<\\/");
    let title = escape(&options.title);
    let mut html = String::with_capacity(data.len() + SCRIPT.len() + 2048);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n<style>{STYLE}</style></head><body>\n\
         <h1>{title}</h1>\n\
         <div id=\"views\"><figure><canvas id=\"front\" width=\"360\" height=\"330\"></canvas><figcaption>front view (y–z)</figcaption></figure>\
         <figure><canvas id=\"side\" width=\"360\" height=\"330\"></canvas><figcaption>side view (x–z)</figcaption></figure>\
         <figure><canvas id=\"top\" width=\"360\" height=\"330\"></canvas><figcaption>top view (x–y)</figcaption></figure></div>\n\
         <div id=\"controls\"><button id=\"play\" type=\"button\">play</button> \
         <input id=\"slider\" type=\"range\" min=\"0\" value=\"0\" step=\"1\"> \
         <span id=\"clock\"></span> <span id=\"values\"></span></div>\n\
         <p class=\"legend\">{legend}</p>\n\
         <div id=\"state\" data-frame=\"\" data-time=\"\" data-painted=\"\" data-errors=\"0\"></div>\n\
         <pre id=\"errors\"></pre>\n\
         <script type=\"application/json\" id=\"data\">{data}</script>\n\
         <script>{SCRIPT}</script>\n</body></html>\n"
    );
    html
}

/// The legend of what this scene's page draws, and only that.
fn legend(scene: &Scene, data: &Value) -> String {
    let has = |key: &str| data[key].as_array().is_some_and(|a| !a.is_empty());
    let mut items = vec![
        ("#222", "■", "arm"),
        ("#ff7f0e", "●", "hand"),
        ("#1f77b4", "■", "hand's trail"),
    ];
    if has("cells") {
        items.push(("#d62728", "■", "painted cell"));
    }
    if has("scene_targets") {
        let what = if has("cells") {
            "cell centres"
        } else if scene
            .features
            .iter()
            .any(|f| matches!(f, AnyFeature::Position(_)))
        {
            "the scene's target points"
        } else {
            "scene targets"
        };
        items.push(("#9467bd", "○", what));
    }
    if has("targets") {
        items.push(("#2ca02c", "●", "reference targets"));
    }
    items
        .iter()
        .map(|(color, mark, what)| format!("<span style=\"color:{color}\">{mark}</span> {what}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;margin:1em;color:#222}h1{font-size:1.2em}\
#views{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}figcaption{font-size:.9em;color:#555;text-align:center}\
canvas{border:1px solid #ccc;background:#fff}#controls{margin:.5em 0;display:flex;align-items:center;gap:.6em}\
#slider{width:600px}#clock{font-variant-numeric:tabular-nums}.legend{font-size:.9em;color:#555}#errors{color:#b00}";

/// The page's script: reads the JSON, draws a frame, plays.
const SCRIPT: &str = include_str!("replay.js");
