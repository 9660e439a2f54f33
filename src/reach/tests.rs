use super::*;
use crate::execute::{self, Motions};
use crate::task::{ScenePoints, Task};
use crate::{guide, primitives};

/// A task's instance and the library `guide simulate --seed seed` and
/// `primitives --count count --reversible` give.
fn setup(task: &str, seed: u64, count: usize) -> (crate::Instance, crate::Library) {
    let instance = Task::load(task).unwrap().instance().unwrap();
    let options = guide::SimulateOptions {
        seed,
        ..instance.task.guide_options(&instance.scene)
    };
    let guided = guide::simulate(&instance.scene.chain, &options).unwrap();
    let segments = primitives::segment(&guided, instance.task.primitives.tau_s).unwrap();
    let xi = primitives::xi_for_count(&segments, count).unwrap().xi;
    let library = primitives::library(&segments, xi, "guided")
        .unwrap()
        .with_reversed();
    (instance, library)
}

fn budget(instance: &crate::Instance) -> Budget {
    Budget {
        depth: instance.task.search.depth,
        epsilon: instance.task.search.epsilon,
    }
}

const SMALL: Options = Options {
    bin_deg: 10.0,
    max_configurations: 20_000,
};

#[test]
fn every_paint_cell_the_walk_reaches_is_painted_by_its_witness_run_from_the_start() {
    let (instance, library) = setup("teo-paint", 1, 10);
    let scene = &instance.scene;
    let motions = Motions::bind(scene, &library, "guided").unwrap();
    let check = check(scene, &motions, &instance.points, budget(&instance), &SMALL).unwrap();
    assert_eq!(check.targets.len(), 16);
    let reached: Vec<&TargetReach> = check.targets.iter().filter(|t| t.reachable()).collect();
    assert!(reached.len() >= 8, "{} cells reached", reached.len());
    for t in reached {
        let witness = t.witness.as_ref().unwrap();
        assert_eq!(witness.len(), t.level.unwrap(), "{}", t.name);
        assert!(witness.len() <= t.budget);
        assert_eq!(t.distance, 0.0);
        // The whole sequence executed from the start (not the walk's
        // cleared states) paints the cell.
        let run = execute::execute(scene, &motions, witness).unwrap();
        let Kind::Cell { feature, cell } = t.kind else {
            panic!("{:?}", t.kind)
        };
        let FeatureState::Paint(cells) = run.state.features[feature] else {
            panic!("not a paint state")
        };
        assert!(cells.contains(cell), "{}: {witness:?}", t.name);
        // Where the witness first enters the cell's zone.
        let q = witness_configuration(scene, &motions, t).unwrap().unwrap();
        let p = crate::robot::kinematics::tool_point(&scene.chain, &q);
        let crate::scene::AnyFeature::Paint(paint) = &scene.features[feature] else {
            panic!("not a paint feature")
        };
        assert!(zone_distance(paint, cell, p) < 1e-9, "{}", t.name);
    }
    for t in check.unreachable() {
        assert!(t.witness.is_none() && t.distance > 0.0, "{}", t.name);
        assert!(t.ik_q_deg.is_some(), "{}", t.name);
    }
}

#[test]
fn every_clean_point_the_walk_reaches_is_met_by_its_witness_within_its_budget() {
    let (instance, library) = setup("teo-clean", 2, 10);
    let scene = &instance.scene;
    let motions = Motions::bind(scene, &library, "guided").unwrap();
    let b = budget(&instance);
    let check = check(scene, &motions, &instance.points, b, &SMALL).unwrap();
    assert_eq!(check.targets.len(), instance.points.values.len());
    let mut measured = vec![0.0; scene.width()];
    for (k, t) in check.targets.iter().enumerate() {
        assert_eq!(t.kind, Kind::Point { index: k });
        assert_eq!(t.budget, b.depth * (k + 1));
        assert_eq!(t.unit, "mm");
        // The point's XYZ is its reference value in metres.
        let p = t.position_m.unwrap();
        for (c, v) in p.iter().enumerate() {
            assert!((v * 1000.0 - instance.points.values[k][c]).abs() < 1e-9);
        }
        let Some(witness) = &t.witness else {
            assert!(t.distance > b.epsilon, "{}: {}", t.name, t.distance);
            continue;
        };
        assert!(witness.len() <= t.budget);
        let state = if witness.is_empty() {
            scene.initial_state()
        } else {
            execute::execute(scene, &motions, witness).unwrap().state
        };
        scene.measure(&state, &mut measured);
        let d = scene.distance(&measured, &instance.points.values[k]);
        assert!(d <= b.epsilon, "{}: {d}", t.name);
        assert!(t.distance <= d);
    }
}

#[test]
fn a_point_out_of_the_arms_reach_is_flagged_with_its_distance_and_ik() {
    let (instance, library) = setup("teo-clean", 2, 5);
    let scene = &instance.scene;
    let motions = Motions::bind(scene, &library, "guided").unwrap();
    // 10 m in front of the robot, and the start's own point.
    let start = scene.initial_state().point.map(|v| v * 1000.0);
    let points = ScenePoints {
        times: vec![1.0, 2.0],
        values: vec![vec![10_000.0, 0.0, 0.0], start.to_vec()],
    };
    let options = Options {
        bin_deg: 10.0,
        max_configurations: 2000,
    };
    let check = check(scene, &motions, &points, budget(&instance), &options).unwrap();
    let far = &check.targets[0];
    assert!(!far.reachable());
    // The arm is about a metre long: the walk stays over 8.5 m away, and
    // so does IK.
    assert!(far.distance > 8500.0, "{}", far.distance);
    assert!(far.ik_error_mm.unwrap() > 8500.0);
    assert_eq!(far.ik_q_deg.as_ref().unwrap().len(), scene.chain.dof());
    let near = &check.targets[1];
    assert_eq!(near.level, Some(0));
    assert_eq!(near.witness.as_deref(), Some(&[][..]));
    assert_eq!(near.distance, 0.0);
    assert!(near.ik_q_deg.is_none());
    assert_eq!(check.unreachable().count(), 1);
}

#[test]
fn a_bin_that_is_not_a_positive_angle_and_depth_0_are_refused() {
    let (instance, library) = setup("teo-clean", 2, 5);
    let scene = &instance.scene;
    let motions = Motions::bind(scene, &library, "guided").unwrap();
    for bin in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let options = Options {
            bin_deg: bin,
            ..Options::default()
        };
        let e = check(
            scene,
            &motions,
            &instance.points,
            budget(&instance),
            &options,
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::ReachBin,
                    ..
                }
            ),
            "{e}"
        );
    }
    let b = Budget {
        depth: 0,
        ..budget(&instance)
    };
    let e = check(scene, &motions, &instance.points, b, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("at least 1"), "{e}");
}
