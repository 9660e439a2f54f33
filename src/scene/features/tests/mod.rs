//! Adding a kind in test code: [`tally::Tally`] lives here and is
//! registered by the one `#[cfg(test)]` line of the `features!` list.

pub mod tally;

use tally::TallyState;

use super::FeatureState;
use crate::execute::{Motions, Scratch, execute, step};
use crate::guide::{SimulateOptions, simulate};
use crate::primitives::extract;
use crate::scene::{Scene, TEO_PAINT, TEO_PAINT_PAPER};

/// The paper's paint scene (its start paints a cell) with a tally after
/// the wall.
fn paint_and_tally(above_mm: f64) -> Scene {
    let text =
        format!("{TEO_PAINT_PAPER}\n[[features]]\nkind = \"tally\"\nabove_mm = {above_mm:?}\n");
    Scene::parse(&text, "tally.toml", None).unwrap()
}

fn motions(scene: &Scene) -> Motions {
    let guided = simulate(&scene.chain, &SimulateOptions::default()).unwrap();
    let library = extract(&guided, 0.5, 1.2).unwrap();
    Motions::bind(scene, &library, "lib.json").unwrap()
}

#[test]
fn a_test_only_kind_parses_executes_and_measures() {
    const SEQUENCE: [usize; 3] = [0, 1, 2];
    let paint = Scene::parse(TEO_PAINT_PAPER, "paper.toml", None).unwrap();
    let alone = execute(&paint, &motions(&paint), &SEQUENCE).unwrap();
    // A height halfway up the path, so that both counts are non-trivial.
    let (low, high) = alone
        .path
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p[2]), h.max(p[2]))
        });
    let above_mm = (500.0 * (low + high)).round();

    let scene = paint_and_tally(above_mm);
    assert_eq!(
        scene.columns(),
        ["painted_pct", "samples", "samples_above", "max_z_mm"]
    );
    assert_eq!(scene.quanta(), [Some(6.25), None, None, None]);
    let motions = motions(&scene);
    let run = execute(&scene, &motions, &SEQUENCE).unwrap();
    assert_eq!(run.path, alone.path, "a feature does not move the robot");

    // Sample by sample: the count runs 1, 2, …, the maximum never drops,
    // and the wall is painted as without the tally.
    let n = run.path.len();
    assert_eq!(n, 1 + SEQUENCE.len() * motions.steps);
    let mut above = 0;
    let mut max_z = f64::NEG_INFINITY;
    for (k, p) in run.path.iter().enumerate() {
        above += u32::from(p[2] * 1000.0 > above_mm);
        max_z = max_z.max(p[2]);
        let row = run.features.row(k);
        assert_eq!(row[0], alone.features.row(k)[0], "sample {k}");
        assert_eq!(row[1..], [(k + 1) as f64, f64::from(above), max_z * 1000.0]);
    }
    assert!(0 < above && (above as usize) < n, "{above} of {n} above");

    // The typed states side by side, the unused slots left alone.
    let tally = TallyState {
        samples: n as u32,
        above,
        max_z,
    };
    assert_eq!(run.state.features[0], alone.state.features[0]);
    assert!(matches!(run.state.features[0], FeatureState::Paint(c) if !c.is_empty()));
    assert_eq!(run.state.features[1], FeatureState::Tally(tally));
    assert!(
        run.state.features[2..]
            .iter()
            .all(|s| *s == FeatureState::Unused)
    );
    let mut out = [0.0; 4];
    scene.measure(&run.state, &mut out);
    assert_eq!(out[1..], [n as f64, f64::from(above), max_z * 1000.0]);

    // The state carries the tally: continuing from the state after a prefix
    // gives the whole sequence's state.
    let mut scratch = Scratch::new(&scene, &motions);
    let prefix = execute(&scene, &motions, &SEQUENCE[..2]).unwrap();
    let next = step(
        &scene,
        &motions,
        &prefix.state,
        2,
        &mut scratch,
        |_, _, _| {},
    )
    .unwrap();
    assert_eq!(next, run.state);
}

#[test]
fn the_initial_state_has_seen_the_initial_sample() {
    let scene = paint_and_tally(0.0);
    let state = scene.initial_state();
    let FeatureState::Tally(t) = state.features[1] else {
        panic!("{:?}", state.features[1]);
    };
    assert_eq!((t.samples, t.above, t.max_z), (1, 1, state.point[2]));
    let FeatureState::Paint(cells) = state.features[0] else {
        panic!("{:?}", state.features[0]);
    };
    assert_eq!(cells.len(), 1, "the hand starts in one cell");
}

#[test]
fn a_kinds_errors_name_the_feature() {
    let bad = |tail: &str| {
        Scene::parse(&format!("{TEO_PAINT}{tail}"), "bad.toml", None)
            .unwrap_err()
            .to_string()
    };
    let e = bad("\n[[features]]\nkind = \"tally\"\nabove_mm = nan\n");
    assert!(e.contains("bad.toml: features[1]: above_mm (NaN)"), "{e}");
    let e = bad("\n[[features]]\nkind = \"tally\"\nbelow_mm = 3.0\n");
    assert!(e.contains("unknown field `below_mm`"), "{e}");
    let e = bad("\n[[features]]\nkind = \"colour\"\n");
    assert!(e.contains("`tally`"), "{e}");
}
