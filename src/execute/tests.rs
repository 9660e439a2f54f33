//! The kernel's tests: execution, screening, and `advance` against `step`.

use super::*;
use crate::guide::{SimulateOptions, simulate};
use crate::primitives::extract;
use crate::robot::preset::TEO;
use crate::scene::FeatureState;
use proptest::prelude::*;

fn paint_setup() -> (Scene, Motions) {
    let scene = Scene::load("teo-paint").unwrap();
    let guided = simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap();
    let library = extract(&guided, 0.5, 1.2).unwrap();
    let motions = Motions::bind(&scene, &library, "lib.json").unwrap();
    (scene, motions)
}

#[test]
fn trajectory_is_continuous_and_unmoved_joints_stay() {
    let (scene, motions) = paint_setup();
    let run = execute(&scene, &motions, &[0, 1, 2]).unwrap();
    assert_eq!(run.joints.len(), 1 + 3 * motions.steps);
    let wrist = scene.chain.joint_index("AxialRightWrist", "test").unwrap();
    assert!(run.joints.column(wrist).all(|v| v == scene.initial[wrist]));
    for j in 0..scene.chain.dof() {
        let col: Vec<f64> = run.joints.column(j).collect();
        let jump = col
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(jump < 0.02, "joint {j} jumps {jump} rad between samples");
    }
    assert!((run.joints.times()[1] - 0.02).abs() < 1e-15);
}

#[test]
fn infeasible_sequence_names_primitive_and_joint() {
    let (scene, motions) = paint_setup();
    // Repeating one primitive eventually leaves the limits.
    let id = (0..motions.len())
        .max_by(|a, b| {
            let n = |i: usize| motions.deltas(i).iter().map(|v| v.abs()).sum::<f64>();
            n(*a).total_cmp(&n(*b))
        })
        .unwrap();
    let e = execute(&scene, &motions, &vec![id; 200]).unwrap_err();
    assert!(
        matches!(e, Error::Infeasible { primitive, .. } if primitive == id),
        "{e}"
    );
    assert!(e.to_string().contains("outside its limits"), "{e}");
}

#[test]
fn bad_sequences_and_libraries() {
    let (scene, motions) = paint_setup();
    assert!(
        execute(&scene, &motions, &[])
            .unwrap_err()
            .to_string()
            .contains("empty")
    );
    let e = execute(&scene, &motions, &[0, motions.len()]).unwrap_err();
    assert!(e.to_string().contains("out of range"), "{e}");
    assert!(parse_sequence("3,x").is_err());
    assert_eq!(parse_sequence("3, 1,4").unwrap(), [3, 1, 4]);
    let library = extract(
        &simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap(),
        0.5,
        1.2,
    )
    .unwrap();
    let mut parts = library.into_parts();
    parts.joints[0] = "Knee".into();
    let library = Library::new(parts, "lib.json").unwrap();
    let e = Motions::bind(&scene, &library, "lib.json").unwrap_err();
    assert!(
        e.to_string().contains("Knee") && e.to_string().contains("lib.json"),
        "{e}"
    );
    // An empty library cannot be bound: it is not even a library.
    let mut parts = library.into_parts();
    parts.primitives.clear();
    assert!(Library::new(parts, "lib.json").is_err());
}

/// A task's scene and a library of `count` primitives from its guided
/// motion.
fn task_setup(spec: &str, count: usize) -> (Scene, Motions, Library) {
    let t = crate::task::Task::load(spec).unwrap().instance().unwrap();
    let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
    let segments = crate::primitives::segment(&guided, t.task.primitives.tau_s).unwrap();
    let xi = crate::primitives::xi_for_count(&segments, count)
        .unwrap()
        .xi;
    let library = crate::primitives::library(&segments, xi, "guided").unwrap();
    let motions = Motions::bind(&t.scene, &library, "library").unwrap();
    (t.scene, motions, library)
}

/// The embedded tasks, the paper's paint scene, the UR5 examples
/// (rotated joint origins) and the clean scene with an orientation
/// feature, each with a library.
fn kernel_setups() -> &'static [(Scene, Motions)] {
    static CELL: std::sync::OnceLock<Vec<(Scene, Motions)>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let ur5 = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5/");
        let (paint, paint_motions, library) = task_setup("teo-paint", 15);
        let paper = Scene::parse(crate::scene::TEO_PAINT_PAPER, "paper", None).unwrap();
        let paper_motions = Motions::bind(&paper, &library, "library").unwrap();
        let (clean, clean_motions, clean_library) = task_setup("teo-clean", 20);
        // The clean scene with the hand's orientation measured too.
        let text = format!(
            "{}\n[[features]]\nkind = \"orientation\"\n",
            crate::scene::TEO_CLEAN
        );
        let oriented = Scene::parse(&text, "oriented", None).unwrap();
        let oriented_motions = Motions::bind(&oriented, &clean_library, "library").unwrap();
        let [ur5_paint, ur5_clean] = [
            task_setup(&format!("{ur5}ur5-paint.toml"), 15),
            task_setup(&format!("{ur5}ur5-clean.toml"), 15),
        ]
        .map(|(s, m, _)| (s, m));
        vec![
            (clean, clean_motions),
            (paint, paint_motions),
            ur5_paint,
            ur5_clean,
            (paper, paper_motions),
            (oriented, oriented_motions),
        ]
    })
}

/// A state of `scene` with the library's joints at fractions `at` of
/// their ranges (the others where the scene starts them), its tool
/// point, and the paint cells in `painted` set.
fn state_at(scene: &Scene, motions: &Motions, at: &[f64], painted: u64) -> State {
    let mut state = scene.initial_state();
    for (&j, f) in motions.joints.iter().zip(at) {
        let joint = &scene.chain.joints()[j];
        let (lo, hi) = (joint.lower().max(-4.0), joint.upper().min(4.0));
        state.q[j] = lo + f * (hi - lo);
    }
    state.point = crate::robot::kinematics::tool_point(&scene.chain, &state.q[..scene.chain.dof()]);
    for s in &mut state.features {
        if let FeatureState::Paint(cells) = s {
            for i in 0..64 {
                if painted & (1 << i) != 0 {
                    cells.insert(i % 16);
                }
            }
        }
    }
    state
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    /// `advance` is `step`, bit for bit, whether it skips the samples
    /// or not: from random configurations (any painted cells) and
    /// from states that random sequences reach.
    #[test]
    fn advance_equals_step_bit_for_bit(
        which in 0usize..6,
        at in prop::collection::vec(0.0f64..1.0, 7),
        painted in any::<u64>(),
        ids in prop::collection::vec(0usize..40, 1..6),
    ) {
        let (scene, motions) = &kernel_setups()[which];
        let mut scratch = Scratch::new(scene, motions);
        let painted = if painted % 3 == 0 { 0 } else { painted };
        let mut state = state_at(scene, motions, &at, painted);
        for (k, id) in ids.iter().map(|i| i % motions.len()).enumerate() {
            let full = step(scene, motions, &state, id, &mut scratch, |_, _, _| {});
            let fast = advance(scene, motions, &state, id, &mut scratch);
            prop_assert_eq!(&fast, &full, "primitive {} (position {}) from {:?}", id, k, state.q);
            // Also from the start, where every search begins.
            let initial = scene.initial_state();
            prop_assert_eq!(
                advance(scene, motions, &initial, id, &mut scratch),
                step(scene, motions, &initial, id, &mut scratch, |_, _, _| {})
            );
            match full {
                Ok(next) => state = next,
                Err(_) => break,
            }
        }
    }

    /// A scratch keeps what screening computed of the last start state
    /// (for the siblings run from it next): whatever ran before, every
    /// primitive from every state gives what a fresh scratch gives.
    #[test]
    fn a_used_scratch_runs_as_a_fresh_one(
        which in 0usize..6,
        at in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 7), 2..4),
        ids in prop::collection::vec(0usize..40, 1..12),
    ) {
        let (scene, motions) = &kernel_setups()[which];
        let states: Vec<State> = at.iter().map(|a| state_at(scene, motions, a, 0)).collect();
        let mut used = Scratch::new(scene, motions);
        for (k, id) in ids.iter().enumerate() {
            // Siblings from one state, then another state, and back.
            let state = &states[k / 3 % states.len()];
            let id = id % motions.len();
            let fresh = advance(scene, motions, state, id, &mut Scratch::new(scene, motions));
            prop_assert_eq!(advance(scene, motions, state, id, &mut used), fresh);
            let fresh = step(scene, motions, state, id, &mut Scratch::new(scene, motions), |_, _, _| {});
            prop_assert_eq!(step(scene, motions, state, id, &mut used, |_, _, _| {}), fresh);
        }
    }
}

/// The equality above covers both paths: on each setup some random
/// primitives are quiet (run as their last sample) and some are not,
/// and on the scenes with obstacles screening drops some pairs and
/// keeps others.
#[test]
fn screening_takes_both_paths_on_every_setup() {
    let mut rng = crate::rng::Rng::new(7);
    for (scene, motions) in kernel_setups() {
        let mut scratch = Scratch::new(scene, motions);
        let (mut quiet, mut loud, mut dropped, mut kept) = (0, 0, 0, 0);
        let (mut settled, mut unsettled) = (0, 0);
        for _ in 0..2000 {
            let at: Vec<f64> = (0..7).map(|_| rng.uniform()).collect();
            let state = state_at(scene, motions, &at, 0);
            let id = usize::try_from(rng.next_u64() % motions.len() as u64).unwrap();
            let s = screen(scene, motions, &state, id, &mut scratch);
            if s.quiet {
                quiet += 1;
            } else {
                loud += 1;
            }
            let on = scratch.active.iter().filter(|a| **a).count();
            kept += on;
            dropped += scratch.active.len() - on;
            // Settling on the primitive's tool points drops more, or none.
            if on > 0 {
                let dof = scene.chain.dof();
                let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
                for row in motions.deltas(id).chunks_exact(motions.joints.len()) {
                    let mut q = state.q[..dof].to_vec();
                    for (d, &j) in row.iter().zip(&motions.joints) {
                        q[j] += d;
                    }
                    let p = crate::robot::kinematics::tool_point(&scene.chain, &q);
                    x.push(p[0]);
                    y.push(p[1]);
                    z.push(p[2]);
                }
                scene.body.settle(
                    scene.body.tool(),
                    [&x, &y, &z],
                    &scratch.beyond,
                    &mut scratch.active,
                );
                let left = scratch.active.iter().filter(|a| **a).count();
                settled += on - left;
                unsettled += left;
            }
        }
        if !scene.body.is_empty() {
            assert!(
                settled > 0 && unsettled > 0,
                "{}: settling dropped {settled} pairs and left {unsettled}",
                scene.name
            );
        }
        assert!(
            quiet > 0 && loud > 0,
            "{}: {quiet} quiet, {loud} not",
            scene.name
        );
        if !scene.body.is_empty() {
            assert!(
                dropped > 0 && kept > 0,
                "{}: {dropped} pairs dropped, {kept} kept",
                scene.name
            );
        }
    }
}

#[test]
fn the_last_samples_by_joint_are_the_last_samples() {
    for (_, motions) in kernel_setups() {
        for c in 0..motions.joints.len() {
            let (d, s, k) = motions.last_of_joint(c);
            for id in 0..motions.len() {
                let deltas = motions.deltas(id);
                let last = deltas[deltas.len() - motions.joints.len() + c];
                let (ls, lk) = crate::robot::kinematics::sin_cos(last);
                assert_eq!((d[id], s[id], k[id]), (last, ls, lk));
            }
        }
    }
}

/// A state whose unmoved joints are not where the scene starts them
/// is never screened quiet: the reaches assume them there.
#[test]
fn moved_fixed_joints_turn_screening_off() {
    let (scene, motions) = &kernel_setups()[0];
    let mut scratch = Scratch::new(scene, motions);
    let mut state = scene.initial_state();
    let j = motions.fixed[0];
    state.q[j] += 0.1;
    state.point = crate::robot::kinematics::tool_point(&scene.chain, &state.q[..scene.chain.dof()]);
    for id in 0..motions.len() {
        let s = screen(scene, motions, &state, id, &mut scratch);
        assert!(!s.quiet && scratch.active.iter().all(|a| *a));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn prefix_then_suffix_equals_the_whole(seq in prop::collection::vec(0usize..12, 1..8), split in 0usize..8) {
        let (scene, motions) = paint_setup();
        let seq: Vec<usize> = seq.into_iter().map(|i| i % motions.len()).collect();
        let split = split.min(seq.len());
        let whole = execute(&scene, &motions, &seq);
        let mut scratch = Scratch::new(&scene, &motions);
        let run = |from: State, ids: &[usize], scratch: &mut Scratch| {
            ids.iter().try_fold(from, |st, &id| step(&scene, &motions, &st, id, scratch, |_, _, _| {}).ok())
        };
        let prefix = run(scene.initial_state(), &seq[..split], &mut scratch);
        let end = prefix.and_then(|p| run(p, &seq[split..], &mut scratch));
        let feasible = end.is_some();
        prop_assert_eq!(feasible, whole.is_ok());
        if let (Ok(whole), Some(state), Some(after_prefix)) = (whole, end, prefix) {
            prop_assert_eq!(state, whole.state, "bit for bit, via the state after {:?}", &seq[..split]);
            let mut a = vec![0.0; scene.width()];
            let mut b = vec![0.0; scene.width()];
            scene.measure(&state, &mut a);
            scene.measure(&whole.state, &mut b);
            prop_assert_eq!(a, b);
            let cells = |s: &State| match s.features[0] {
                FeatureState::Paint(c) => c,
                other => panic!("{other:?}"),
            };
            prop_assert!(cells(&after_prefix).is_subset(&cells(&state)), "sticky");
        }
    }
}
