use proptest::prelude::*;

use super::*;

fn boxed(center: [f64; 3], size: [f64; 3]) -> Shape {
    Obstacle::from_spec(
        &ObstacleSpec::Box {
            name: None,
            center,
            size,
            x_axis: Some([1.0, 1.0, 0.0]),
            z_axis: Some([0.0, 0.3, 1.0]),
        },
        0,
    )
    .unwrap()
    .shape
}

/// The clearance by brute force: the least of the exact signed distance
/// (a point's) over 20,001 points of the segment, less the radius.
fn sampled_clearance(shape: &Shape, a: [f64; 3], b: [f64; 3], r: f64) -> f64 {
    (0..=20_000)
        .map(|i| {
            let t = f64::from(i) / 20_000.0;
            let p = [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]));
            shape.clearance(p, p, 0.0)
        })
        .fold(f64::INFINITY, f64::min)
        - r
}

#[test]
fn point_clearances_are_the_signed_distances() {
    let floor = Shape::HalfSpace {
        normal: [0.0, 0.0, 1.0],
        offset: 0.0,
    };
    assert_eq!(
        floor.clearance([1.0, 2.0, 0.25], [1.0, 2.0, 0.25], 0.0),
        0.25
    );
    assert!((floor.clearance([0.0, 0.0, -0.1], [0.0, 0.0, 0.5], 0.05) + 0.15).abs() < 1e-15);
    let cube = Shape::Box {
        center: [0.0; 3],
        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        half: [0.5; 3],
    };
    // Outside a corner: the Euclidean distance; inside: to the nearest face.
    let p = [1.5, 1.5, 0.0];
    assert!((cube.clearance(p, p, 0.0) - 2f64.sqrt()).abs() < 1e-15);
    assert_eq!(
        cube.clearance([0.25, 0.0, 0.0], [0.25, 0.0, 0.0], 0.0),
        -0.25
    );
    // A segment through the cube: as deep as its centre.
    assert_eq!(cube.clearance([-2.0, 0.0, 0.0], [2.0, 0.0, 0.0], 0.0), -0.5);
    let torso = Shape::Capsule {
        a: [0.0, 0.0, 0.0],
        b: [0.0, 0.0, 1.0],
        radius: 0.1,
    };
    assert!((torso.clearance([0.3, 0.0, 0.5], [0.3, 0.0, 2.0], 0.05) - 0.15).abs() < 1e-15);
}

#[test]
fn bad_obstacles_name_the_field() {
    let e = Obstacle::from_spec(
        &ObstacleSpec::HalfSpace {
            name: None,
            point: [0.0; 3],
            normal: [0.0; 3],
        },
        0,
    )
    .unwrap_err();
    assert!(e.contains("normal"), "{e}");
    let e = Obstacle::from_spec(
        &ObstacleSpec::Box {
            name: None,
            center: [0.0; 3],
            size: [1.0, -1.0, 1.0],
            x_axis: None,
            z_axis: None,
        },
        0,
    )
    .unwrap_err();
    assert!(e.contains("size"), "{e}");
    let e = Obstacle::from_spec(
        &ObstacleSpec::Capsule {
            name: None,
            a: [f64::NAN, 0.0, 0.0],
            b: [0.0; 3],
            radius: 0.1,
        },
        0,
    )
    .unwrap_err();
    assert!(e.contains("a [NaN"), "{e}");
}

fn v3() -> impl Strategy<Value = [f64; 3]> {
    [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn box_clearance_is_the_least_distance_along_the_segment(
        a in v3(), b in v3(), c in v3(), size in [0.05f64..0.8, 0.05f64..0.8, 0.05f64..0.8],
    ) {
        let shape = boxed(c, size);
        let exact = shape.clearance(a, b, 0.0);
        let sampled = sampled_clearance(&shape, a, b, 0.0);
        // Sampling finds at most the least, within the step's reach.
        prop_assert!(exact <= sampled + 1e-12 && sampled - exact < 4e-4, "{exact} {sampled}");
    }

    #[test]
    fn capsule_clearance_is_the_least_distance_along_the_segment(
        a in v3(), b in v3(), p in v3(), q in v3(), radius in 0.01f64..0.3,
    ) {
        let shape = Shape::Capsule { a: p, b: q, radius };
        let exact = shape.clearance(a, b, 0.02);
        let sampled = sampled_clearance(&shape, a, b, 0.02);
        prop_assert!(exact <= sampled + 1e-12 && sampled - exact < 4e-4, "{exact} {sampled}");
    }

    #[test]
    fn penetrates_says_what_clearance_says(
        a in v3(), b in v3(), c in v3(), size in [0.05f64..0.8, 0.05f64..0.8, 0.05f64..0.8],
        r in 0.0f64..0.1, margin in 0.0f64..0.02, point in proptest::bool::ANY,
    ) {
        let b = if point { a } else { b };
        for shape in [
            boxed(c, size),
            Shape::Capsule { a: c, b: size, radius: 0.1 },
            Shape::HalfSpace { normal: unit(c).unwrap_or([0.0, 0.0, 1.0]), offset: 0.1 },
        ] {
            let clearance = shape.clearance(a, b, r);
            // Away from the boundary, where rounding may decide either way.
            prop_assume!((clearance + margin).abs() > 1e-9);
            prop_assert_eq!(shape.penetrates(a, b, r - margin), clearance < -margin, "{:?} {}", shape, clearance);
        }
    }
}

fn aligned(center: [f64; 3], size: [f64; 3]) -> Shape {
    Obstacle::from_spec(
        &ObstacleSpec::Box {
            name: None,
            center,
            size,
            x_axis: None,
            z_axis: None,
        },
        0,
    )
    .unwrap()
    .shape
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// What [`Body::settle`] relies on: every point within `d` of `p`
    /// lies beyond the faces [`Shape::faces_beyond`] names, so a segment
    /// from any of them to tool points that [`Shape::always_beyond`]
    /// passes is cleared by the cheap stage at every sample.
    #[test]
    fn a_far_end_beyond_a_face_and_the_tool_point_beyond_it_clear_the_segment(
        p in v3(), d in 0.0f64..0.3, c in -0.01f64..0.05, centre in v3(),
        size in [0.05f64..0.8, 0.05f64..0.8, 0.05f64..0.8],
        tool in prop::collection::vec(v3(), 1..20), far in prop::collection::vec((v3(), 0.0f64..1.0), 20),
    ) {
        let n = tool.len();
        let (x, y, z): (Vec<f64>, Vec<f64>, Vec<f64>) = tool.iter().map(|t| (t[0], t[1], t[2])).fold(
            (Vec::new(), Vec::new(), Vec::new()),
            |(mut x, mut y, mut z), t| { x.push(t.0); y.push(t.1); z.push(t.2); (x, y, z) },
        );
        // Far ends within d of p, one per sample.
        let ends: Vec<[f64; 3]> = far[..n].iter().map(|(u, r)| {
            let l = dot(*u, *u).sqrt().max(1e-9);
            [0, 1, 2].map(|j| p[j] + u[j] / l * d * r)
        }).collect();
        let (ax, ay, az): (Vec<f64>, Vec<f64>, Vec<f64>) = (
            ends.iter().map(|e| e[0]).collect(),
            ends.iter().map(|e| e[1]).collect(),
            ends.iter().map(|e| e[2]).collect(),
        );
        let mut named = 0;
        for shape in [
            boxed(centre, size),
            aligned(centre, size),
            Shape::HalfSpace { normal: unit(centre).unwrap_or([0.0, 0.0, 1.0]), offset: 0.1 },
            Shape::Capsule { a: centre, b: size, radius: 0.1 },
        ] {
            let faces = shape.faces_beyond(p, d + 1e-12, c);
            named += usize::from(faces != 0);
            if faces == 0 || !shape.always_beyond(faces, c, [&x, &y, &z]) {
                continue;
            }
            let mut clear = vec![false; n];
            shape.clear_samples(c, [&ax, &ay, &az], [&x, &y, &z], &mut clear);
            prop_assert!(clear.iter().all(|c| *c), "{:?}: faces {:b}", shape, faces);
            for k in 0..n {
                prop_assert!(!shape.penetrates(ends[k], tool[k], c));
            }
        }
        // Capsules name no face.
        prop_assert!(named <= 3);
    }
}

#[test]
fn faces_beyond_names_the_faces_a_ball_is_beyond() {
    let table = aligned([0.5, -0.35, 0.15], [0.5, 0.6, 0.3]);
    // 0.3 m above the top (z = 0.3), by less than that: the + z face.
    assert_eq!(table.faces_beyond([0.5, -0.35, 0.6], 0.2, 0.0), 1 << 4);
    assert_eq!(table.faces_beyond([0.5, -0.35, 0.6], 0.31, 0.0), 0);
    // Beyond x's − face and z's + face at once.
    assert_eq!(
        table.faces_beyond([0.0, -0.35, 0.6], 0.1, 0.0),
        (1 << 1) | (1 << 4)
    );
    let floor = Shape::HalfSpace {
        normal: [0.0, 0.0, 1.0],
        offset: 0.0,
    };
    assert_eq!(floor.faces_beyond([0.0, 0.0, 0.2], 0.1, 0.05), 1);
    assert_eq!(floor.faces_beyond([0.0, 0.0, 0.2], 0.1, 0.15), 0);
    // A tool point below the top at one sample of three is not always beyond.
    let (x, y, z) = ([0.5; 3], [-0.35; 3], [0.4, 0.29, 0.4]);
    assert!(!table.always_beyond(1 << 4, 0.0, [&x, &y, &z]));
    assert!(table.always_beyond(1 << 4, -0.02, [&x, &y, &z]));
}

mod kernel {
    use std::sync::OnceLock;

    use proptest::prelude::*;

    use crate::execute::{Motions, Scratch, advance, step};
    use crate::guide::{SimulateOptions, simulate};
    use crate::primitives::extract;
    use crate::robot::kinematics;
    use crate::robot::preset::TEO;
    use crate::scene::{Scene, State, TEO_PAINT};

    /// The paint scene with a table, a torso and a ceiling too: every kind,
    /// and obstacles the arm meets often; its arm the radii model's
    /// capsules (`robot = false`) or TEO's fitted body.
    fn crowded_with(robot: bool) -> (Scene, Motions) {
        let extra = "\n[[obstacles]]\nkind = \"box\"\nname = \"table\"\ncenter = [0.45, -0.45, 0.2]\nsize = [0.4, 0.5, 0.4]\nx_axis = [1.0, 0.2, 0.0]\n[[obstacles]]\nkind = \"capsule\"\nname = \"torso\"\na = [0.0, 0.0, 0.3]\nb = [0.0, 0.0, 0.9]\nradius = 0.22\n[[obstacles]]\nkind = \"half_space\"\nname = \"ceiling\"\npoint = [0.0, 0.0, 1.05]\nnormal = [0.0, 0.0, -1.0]\n";
        let text = if robot {
            TEO_PAINT.to_owned()
        } else {
            TEO_PAINT.replace(
                "[collision]\n",
                "[collision]\nbody = \"radii\"\nlink_radius = 0.04\n",
            )
        };
        // And a block just outside the elbow, which the arm's links
        // meet where the tool point does not.
        let plain = Scene::parse(&text, "plain.toml", None).unwrap();
        let upper = plain
            .body
            .parts
            .iter()
            .position(|p| {
                p.name == "link SagittalRightShoulder → AxialRightShoulder"
                    || p.name == "link right_shoulder_axial_link capsule 0"
            })
            .unwrap();
        let ends = plain.body.part_ends(&plain.chain, &plain.initial)[upper];
        // The elbow's end: the lower of the two.
        let e = if ends.0[2] < ends.1[2] {
            ends.0
        } else {
            ends.1
        };
        let block = format!(
            "[[obstacles]]\nkind = \"box\"\nname = \"block\"\ncenter = {:?}\nsize = [0.2, 0.1, 0.2]\n",
            [e[0], e[1] - 0.12, e[2]]
        );
        let scene = Scene::parse(&format!("{text}{extra}{block}"), "crowded.toml", None).unwrap();
        let guided = simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap();
        let library = extract(&guided, 0.5, 1.2).unwrap();
        let motions = Motions::bind(&scene, &library, "lib.json").unwrap();
        (scene, motions)
    }

    fn crowded() -> &'static (Scene, Motions) {
        static CELL: OnceLock<(Scene, Motions)> = OnceLock::new();
        CELL.get_or_init(|| crowded_with(false))
    }

    fn crowded_robot() -> &'static (Scene, Motions) {
        static CELL: OnceLock<(Scene, Motions)> = OnceLock::new();
        CELL.get_or_init(|| crowded_with(true))
    }

    /// What the brute force says of a primitive.
    #[derive(Debug, PartialEq)]
    enum Verdict {
        Limit,
        Hit(usize, usize, usize),
        Clear,
    }

    /// What checking every part against every obstacle at every sample,
    /// by scalar kinematics, says of primitive `id` from `state`: a joint
    /// limit, else the first (sample, part, obstacle) hit, if any.
    fn brute(scene: &Scene, motions: &Motions, state: &State, id: usize) -> Verdict {
        let dof = scene.chain.dof();
        let width = motions.joints.len();
        let configs: Vec<Vec<f64>> = motions
            .deltas(id)
            .chunks_exact(width)
            .map(|row| {
                let mut q = state.q[..dof].to_vec();
                for (d, &j) in row.iter().zip(&motions.joints) {
                    q[j] += d;
                }
                q
            })
            .collect();
        if configs.iter().any(|q| scene.chain.check_limits(q).is_err()) {
            return Verdict::Limit;
        }
        let margin = scene.body.margin;
        for (k, q) in configs.iter().enumerate() {
            for (p, row) in scene.body.clearances(&scene.chain, q).iter().enumerate() {
                if let Some(o) = row.iter().position(|c| *c < -margin) {
                    return Verdict::Hit(k, p, o);
                }
            }
        }
        Verdict::Clear
    }

    /// Runs `seq` while the fast and the brute check agree; the
    /// verdicts, or the first disagreement.
    fn compare(seq: &[usize]) -> Result<Vec<Verdict>, String> {
        compare_in(crowded(), seq)
    }

    fn compare_in(
        (scene, motions): &(Scene, Motions),
        seq: &[usize],
    ) -> Result<Vec<Verdict>, String> {
        let mut scratch = Scratch::new(scene, motions);
        let mut state = scene.initial_state();
        let mut verdicts = Vec::new();
        for id in seq.iter().map(|i| i % motions.len()) {
            let expected = brute(scene, motions, &state, id);
            let full = step(scene, motions, &state, id, &mut scratch, |_, _, _| {});
            if advance(scene, motions, &state, id, &mut scratch) != full {
                return Err(format!("primitive {id}: advance differs from step"));
            }
            let got = match full {
                Ok(next) => {
                    state = next;
                    Verdict::Clear
                }
                Err(e) => e
                    .collision
                    .map_or(Verdict::Limit, |(p, o)| Verdict::Hit(e.sample - 1, p, o)),
            };
            if got != expected {
                return Err(format!("primitive {id}: fast {got:?}, brute {expected:?}"));
            }
            verdicts.push(got);
        }
        Ok(verdicts)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn the_fast_check_equals_every_link_against_every_obstacle(seq in prop::collection::vec(0usize..64, 1..12)) {
            let (scene, _) = crowded();
            prop_assert!(scene.body.pairs() < scene.body.parts.len() * scene.body.obstacles.len(), "some pairs are skipped");
            compare(&seq).map_err(TestCaseError::fail)?;
        }

        #[test]
        fn the_fast_check_equals_every_capsule_against_every_obstacle_on_teos_body(seq in prop::collection::vec(0usize..64, 1..12)) {
            compare_in(crowded_robot(), &seq).map_err(TestCaseError::fail)?;
        }
    }

    #[test]
    fn the_comparison_on_teos_body_sees_hits_on_capsules_and_the_tool_point() {
        let mut hits = Vec::new();
        for start in 0..40 {
            let seq: Vec<usize> = (0..10).map(|i| (start * 7 + i * 13) % 64).collect();
            for v in compare_in(crowded_robot(), &seq).unwrap() {
                if let Verdict::Hit(_, p, _) = v {
                    hits.push(p);
                }
            }
        }
        let (scene, _) = crowded_robot();
        let names: Vec<&str> = hits
            .iter()
            .map(|&p| scene.body.parts[p].name.as_str())
            .collect();
        assert!(names.iter().any(|n| n.contains("capsule")), "{names:?}");
    }

    #[test]
    fn the_comparison_sees_hits_on_links_and_the_tool_point() {
        let mut verdicts = Vec::new();
        for start in 0..40 {
            let seq: Vec<usize> = (0..10).map(|i| (start * 7 + i * 13) % 64).collect();
            verdicts.extend(compare(&seq).unwrap());
        }
        let hits: Vec<usize> = verdicts
            .iter()
            .filter_map(|v| match v {
                Verdict::Hit(_, p, _) => Some(*p),
                _ => None,
            })
            .collect();
        assert!(hits.contains(&0), "the tool point is hit");
        assert!(hits.iter().any(|p| *p > 0), "a link is hit");
        let (scene, _) = crowded();
        assert!(
            scene.body.implied_by.iter().any(Option::is_some),
            "tool-point pairs are scanned with the last segment's"
        );
        assert!(verdicts.contains(&Verdict::Clear));
    }

    /// The comparison above covers the links settled on their far ends'
    /// points (a joint origin, [`Body::settle`] inside
    /// [`Body::first_hit`]): on the crowded scene, from the states random
    /// sequences reach, some primitives' link pairs are settled so, and
    /// some that could be (their near end stays beyond a face) are not.
    #[test]
    fn links_are_settled_on_their_far_ends_in_the_comparison() {
        let (scene, motions) = crowded();
        let (body, chain) = (&scene.body, &scene.chain);
        let (dof, width) = (chain.dof(), motions.joints.len());
        let mut scratch = Scratch::new(scene, motions);
        let pairs = body.pairs();
        let (mut active, mut beyond) = (vec![true; pairs], vec![0u8; pairs]);
        let mut standing = vec![super::super::Standing::default(); pairs];
        let mut at = vec![[0.0; 3]; body.points()];
        let mut buffer = vec![0.0; body.buffer_len(motions.steps)];
        let (mut settled, mut left) = (0, 0);
        for start in 0..20 {
            let mut state = scene.initial_state();
            for k in 0..8 {
                let id = (start * 11 + k * 17) % motions.len();
                let n = motions.steps;
                let mut q = vec![0.0; dof * n];
                for (i, row) in motions.deltas(id).chunks_exact(width).enumerate() {
                    for j in 0..dof {
                        q[j * n + i] = state.q[j];
                    }
                    for (d, &j) in row.iter().zip(&motions.joints) {
                        q[j * n + i] += d;
                    }
                }
                let (sin, cos): (Vec<f64>, Vec<f64>) =
                    q.iter().map(|v| kinematics::sin_cos(*v)).unzip();
                let (mut x, mut y, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                kinematics::tool_points_with_trig(chain, &q, &sin, &cos, &mut x, &mut y, &mut z);
                let (s0, c0): (Vec<f64>, Vec<f64>) = state.q[..dof]
                    .iter()
                    .map(|v| kinematics::sin_cos(*v))
                    .unzip();
                body.locate(chain, &state.q, &s0, &c0, state.point, &mut at);
                body.stand(&at, motions.most_reach(), &mut standing);
                body.screen(&at, &standing, motions.reach(id), &mut active, &mut beyond);
                body.settle(body.tool(), [&x, &y, &z], &beyond, &mut active);
                let before = active.clone();
                body.first_hit(
                    n,
                    &q,
                    &sin,
                    &cos,
                    [&x, &y, &z],
                    &beyond,
                    &mut active,
                    &mut buffer,
                    None,
                );
                for p in 0..pairs {
                    let far = body.pairs[p].ends.1;
                    if before[p] && beyond[p] != 0 && far != body.tool() {
                        if active[p] {
                            left += 1;
                        } else {
                            settled += 1;
                        }
                    }
                }
                match step(scene, motions, &state, id, &mut scratch, |_, _, _| {}) {
                    Ok(next) => state = next,
                    Err(_) => break,
                }
            }
        }
        assert!(
            settled > 0 && left > 0,
            "{settled} link pairs settled, {left} left"
        );
    }

    #[test]
    fn a_path_into_the_floor_the_table_or_the_wall_is_infeasible() {
        let (scene, _) = crowded();
        let body = &scene.body;
        let find = |name: &str| body.obstacles.iter().position(|o| o.name == name).unwrap();
        let names: Vec<&str> = body.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names[0], "tool point");
        // The wall slab and the floor are obstacles of the scene.
        let wall = find("paint wall features[0]");
        let _ = find("floor");
        // The tool point 1 cm past the wall's face penetrates; 4 mm does not.
        let w = &body.obstacles[wall].shape;
        assert!(w.clearance([0.61, -0.5, 0.6], [0.61, -0.5, 0.6], 0.0) < -body.margin);
        assert!(w.clearance([0.604, -0.5, 0.6], [0.604, -0.5, 0.6], 0.0) > -body.margin);
    }
}

mod parts {
    use crate::error::Error;
    use crate::execute::{Motions, execute};
    use crate::guide::{SimulateOptions, simulate};
    use crate::primitives::extract;
    use crate::robot::preset::TEO;
    use crate::scene::{Scene, TEO_PAINT};

    /// teo-paint with the radii model's body (4 cm capsules about the
    /// joint-to-joint segments), which these tests name the parts of.
    fn radii() -> String {
        TEO_PAINT.replace(
            "[collision]\n",
            "[collision]\nbody = \"radii\"\nlink_radius = 0.04\n",
        )
    }

    fn radii_scene() -> Scene {
        Scene::parse(&radii(), "radii.toml", None).unwrap()
    }

    /// That scene with a 10 cm cube about `at`, and the error executing
    /// the first primitive gives.
    fn hit(at: [f64; 3]) -> Error {
        let extra = format!(
            "\n[[obstacles]]\nkind = \"box\"\nname = \"cube\"\ncenter = {at:?}\nsize = [0.1, 0.1, 0.1]\n"
        );
        let scene = Scene::parse(&format!("{}{extra}", radii()), "cube.toml", None).unwrap();
        let guided = simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap();
        let library = extract(&guided, 0.5, 1.2).unwrap();
        let motions = Motions::bind(&scene, &library, "lib.json").unwrap();
        execute(&scene, &motions, &[0]).unwrap_err()
    }

    #[test]
    fn the_tool_point_in_a_solid_is_infeasible() {
        let scene = radii_scene();
        let e = hit(scene.initial_state().point);
        assert!(
            matches!(&e, Error::Collision { part, obstacle, sample: 1, .. } if part == "tool point" && obstacle == "cube"),
            "{e}"
        );
        assert!(e.to_string().contains("mm into obstacle `cube`"), "{e}");
    }

    #[test]
    fn an_elbow_alone_in_a_solid_is_infeasible() {
        let scene = radii_scene();
        let ends = scene.body.part_ends(&scene.chain, &scene.initial);
        // The upper arm ends at the elbow: AxialRightShoulder's origin.
        let upper = scene
            .body
            .parts
            .iter()
            .position(|p| p.name == "link SagittalRightShoulder → AxialRightShoulder")
            .unwrap();
        let elbow = ends[upper].1;
        let tool = scene.initial_state().point;
        let d: f64 = (0..3)
            .map(|k| (elbow[k] - tool[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(d > 0.2, "the tool point is far from the cube: {d}");
        let e = hit(elbow);
        assert!(
            matches!(&e, Error::Collision { part, .. } if part.starts_with("link ") ),
            "{e}"
        );
    }

    #[test]
    fn the_last_segment_alone_in_a_solid_is_reported_before_the_tool_point() {
        // A cube about the middle of the hand (the segment to the tool
        // point, 0.27 m long): the tool point stays 8 cm outside it, so the
        // tool-point pair, scanned with the segment's, reports nothing and
        // the segment is the part hit.
        let scene = radii_scene();
        let ends = scene.body.parts.len() - 1;
        let (wrist, tool) = scene.body.part_ends(&scene.chain, &scene.initial)[ends];
        let middle = [0, 1, 2].map(|k| 0.5 * (wrist[k] + tool[k]));
        let e = hit(middle);
        assert!(
            matches!(&e, Error::Collision { part, obstacle, sample: 1, .. }
                if part.ends_with("→ tool point") && obstacle == "cube"),
            "{e}"
        );
    }
}
