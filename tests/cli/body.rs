//! TEO's real body: the preset's capsules against the meshes they were
//! fitted to (tests/fixtures/teo-body, see its NOTICE), and the timed
//! motions of both tasks against the scenes' obstacles, vertex by vertex.

use std::path::Path;

use super::{cgda, stderr};

use cgda::robot::{Chain, Transform, kinematics, teo};
use cgda::scene::Scene;
use cgda::series::parse_table;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/teo-body");

/// One vendored mesh: its link, how many joints carry it, and its
/// vertices in that link's frame (the offset applied).
struct Mesh {
    file: String,
    link: String,
    joints: usize,
    vertices: Vec<[f64; 3]>,
}

fn meshes() -> Vec<Mesh> {
    let manifest: toml::Table = std::fs::read_to_string(format!("{FIXTURES}/manifest.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let blob = std::fs::read(format!("{FIXTURES}/vertices.bin")).unwrap();
    let floats: Vec<f64> = blob
        .chunks_exact(4)
        .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        .collect();
    let mut at = 0;
    let mut out = Vec::new();
    for m in manifest["meshes"].as_array().unwrap() {
        let n = m["vertices"].as_integer().unwrap() as usize;
        let o: Vec<f64> = m["offset"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect();
        let vertices = floats[3 * at..3 * (at + n)]
            .chunks_exact(3)
            .map(|v| [v[0] + o[0], v[1] + o[1], v[2] + o[2]])
            .collect();
        at += n;
        out.push(Mesh {
            file: m["file"].as_str().unwrap().to_owned(),
            link: m["link"].as_str().unwrap().to_owned(),
            joints: m["joints"].as_integer().unwrap() as usize,
            vertices,
        });
    }
    assert_eq!(3 * at, floats.len(), "the manifest covers vertices.bin");
    out
}

/// The frames of the chain after its first k joints, k = 1..=dof, at `q`.
fn frames(chain: &Chain, q: &[f64]) -> Vec<kinematics::Pose> {
    (1..=chain.dof())
        .map(|k| {
            let prefix = Chain::new(
                chain.robot(),
                chain.base(),
                chain.tip(),
                chain.joints()[..k].to_vec(),
                Transform::IDENTITY,
                [0.0; 3],
            )
            .unwrap();
            kinematics::pose(&prefix, &q[..k])
        })
        .collect()
}

fn world(pose: &kinematics::Pose, v: [f64; 3]) -> [f64; 3] {
    let r = pose.rotation;
    [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2] + pose.position[i])
}

#[test]
fn every_vertex_of_teos_arm_meshes_lies_inside_the_presets_capsules_of_its_link() {
    let chain = teo();
    let capsules = cgda::robot::preset::TEO.capsules(&chain).unwrap();
    let meshes = meshes();
    assert_eq!(meshes.len(), 12, "the right arm's 12 collision meshes");
    for m in &meshes {
        let own: Vec<_> = capsules
            .iter()
            .filter(|c| c.link == m.link && c.joints == m.joints)
            .collect();
        assert!(!own.is_empty(), "{}: no capsule of `{}`", m.file, m.link);
        let worst = m
            .vertices
            .iter()
            .map(|&v| {
                own.iter()
                    .map(|c| c.axis_distance(v) - c.radius)
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst <= 0.0, "{}: a vertex {worst} m outside", m.file);
    }
}

#[test]
fn the_meshes_distances_to_a_box_agree_with_pybullets_convex_hulls() {
    // tools/teo_body.py: pybullet's closest distance between each link of
    // the bullet model (its meshes' convex hulls) and the clean scene's
    // former table, at random configurations. The nearest vertex can only
    // be farther than the hull, and the meshes are dense: within 1 cm.
    let chain = teo();
    let meshes = meshes();
    let table = cgda::scene::Shape::Box {
        center: [0.5, -0.35, 0.15],
        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        half: [0.25, 0.3, 0.15],
    };
    let text = std::fs::read_to_string(format!("{FIXTURES}/clearances.csv")).unwrap();
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let q: Vec<f64> = f[1..7].iter().map(|v| v.parse().unwrap()).collect();
        let (link, golden): (&str, f64) = (f[7], f[8].parse().unwrap());
        let poses = frames(&chain, &q);
        let nearest = meshes
            .iter()
            .filter(|m| m.link == link)
            .flat_map(|m| m.vertices.iter().map(|&v| world(&poses[m.joints - 1], v)))
            .map(|p| table.clearance(p, p, 0.0))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest >= golden - 1e-4 && nearest <= golden + 0.01,
            "{line}: the vertices are {nearest} m from the box"
        );
        rows += 1;
    }
    assert!(rows >= 60, "{rows}");
}

/// Every row of a timed motion (`joints.csv`) against the scene's
/// obstacles, every vertex of every arm mesh: the deepest, metres
/// (negative: inside), and where.
fn deepest(scene: &Scene, meshes: &[Mesh], joints: &Path) -> (f64, String) {
    let text = std::fs::read_to_string(joints).unwrap();
    let table = parse_table(&text, "joints.csv").unwrap();
    let columns: Vec<usize> = scene
        .chain
        .joint_names()
        .map(|j| table.position(j).unwrap())
        .collect();
    // A ball about each mesh's vertices: where it is clear of an obstacle,
    // so is every vertex (no use of the capsules under test).
    let balls: Vec<([f64; 3], f64)> = meshes
        .iter()
        .map(|m| {
            let n = m.vertices.len() as f64;
            let c = [0, 1, 2].map(|k| m.vertices.iter().map(|v| v[k]).sum::<f64>() / n);
            let r = m
                .vertices
                .iter()
                .map(|v| (0..3).map(|k| (v[k] - c[k]).powi(2)).sum::<f64>().sqrt())
                .fold(0.0, f64::max);
            (c, r)
        })
        .collect();
    let mut worst = (f64::INFINITY, String::new());
    for i in 0..table.len() {
        let q: Vec<f64> = columns.iter().map(|&c| table.row(i)[c]).collect();
        let poses = frames(&scene.chain, &q);
        for (m, (c, r)) in meshes.iter().zip(&balls) {
            let pose = &poses[m.joints - 1];
            let centre = world(pose, *c);
            for o in &scene.body.obstacles {
                if o.shape.clearance(centre, centre, *r) > worst.0.min(0.0) {
                    continue;
                }
                for &v in &m.vertices {
                    let p = world(pose, v);
                    let d = o.shape.clearance(p, p, 0.0);
                    if d < worst.0 {
                        worst = (d, format!("{} at row {i} in `{}`", m.file, o.name));
                    }
                }
            }
        }
    }
    worst
}

#[test]
fn timed_motions_of_both_tasks_over_20_guided_seeds_keep_every_mesh_vertex_within_the_margin() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| cgda(args, dir.path());
    let ok = |args: &[&str]| {
        let o = run(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    let meshes = meshes();
    for (task, kind, count, files) in [
        ("teo-clean", "clean", "20", 7),
        ("teo-paint", "paint", "15", 4),
    ] {
        ok(&["demos", kind, "-o", kind]);
        let demos: Vec<String> = (0..files)
            .map(|i| format!("{kind}/{kind}_{i}.csv"))
            .collect();
        let mut args = vec!["generalize"];
        args.extend(demos.iter().map(String::as_str));
        args.extend(["-o", "reference.csv"]);
        ok(&args);
        let scene = Scene::load(task).unwrap();
        let mut motions = 0;
        for seed in 1..=20 {
            let seed = seed.to_string();
            ok(&[
                "guide", "simulate", "--task", task, "--seed", &seed, "-o", "g.csv",
            ]);
            ok(&[
                "primitives",
                "g.csv",
                "--tau",
                "0.5",
                "--count",
                count,
                "-o",
                "lib.json",
            ]);
            let _ = std::fs::remove_file(dir.path().join("joints.csv"));
            let o = run(&[
                "search",
                "--task",
                task,
                "--library",
                "lib.json",
                "--reference",
                "reference.csv",
                "-o",
                "sol.json",
                "--joints",
                "joints.csv",
            ]);
            assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
            let joints = dir.path().join("joints.csv");
            if !joints.exists() {
                continue;
            }
            motions += 1;
            let (d, at) = deepest(&scene, &meshes, &joints);
            assert!(
                d >= -scene.body.margin,
                "{task}, seed {seed}: {} mm deep: {at}",
                -d * 1000.0
            );
        }
        assert!(
            motions >= 15,
            "{task}: {motions} of 20 seeds gave a timed motion"
        );
    }
}

#[test]
fn a_urdf_without_collision_geometry_falls_back_to_the_radii_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = |collision: &str| {
        format!(
            r#"<robot name="arm"><link name="base"/><link name="upper">{collision}</link><link name="tip"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="upper"/><child link="tip"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint></robot>"#
        )
    };
    let scene = "format = 1\n[robot]\nmodel = \"arm.urdf\"\ntip = \"tip\"\n[collision]\nlink_radius = 0.03\n[[obstacles]]\nkind = \"half_space\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n[[features]]\nkind = \"position\"\n";
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    std::fs::write(dir.path().join("arm.urdf"), urdf("")).unwrap();
    let o = cgda(&["scene", "check", "scene.toml"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: the robot has no collision geometry")
            && stderr(&o).contains("link_radius = 0.03"),
        "{}",
        stderr(&o)
    );
    // With a box on the upper link, its capsule is checked instead.
    let boxed = r#"<collision><origin xyz="0 0 -0.2"/><geometry><box size="0.05 0.05 0.4"/></geometry></collision>"#;
    std::fs::write(dir.path().join("arm.urdf"), urdf(boxed)).unwrap();
    let o = cgda(&["scene", "check", "scene.toml"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = super::stdout(&o);
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    assert!(
        out.contains("1 capsules fitted to") && out.contains("link upper capsule 0"),
        "{out}"
    );
    // A mesh that is not there: the link and the paths tried.
    let mesh = r#"<collision><geometry><mesh filename="package://arm_description/upper.stl"/></geometry></collision>"#;
    std::fs::write(dir.path().join("arm.urdf"), urdf(mesh)).unwrap();
    let o = cgda(&["scene", "check", "scene.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("link `upper`") && stderr(&o).contains("arm_description/upper.stl"),
        "{}",
        stderr(&o)
    );
}

/// The preset's joint limits are the set models/teo-limits.toml names
/// `drives` (TEO's motor drivers' configuration), to the 0.1° the file
/// gives, and differ from teo-bullet-models' hard limits there.
#[test]
fn the_presets_joint_limits_are_teos_drives_limits() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/teo-limits.toml"
    ))
    .unwrap();
    let file: toml::Table = text.parse().unwrap();
    let set = |name: &str| -> Vec<(String, [f64; 2])> {
        file[name]
            .as_table()
            .unwrap()
            .iter()
            .map(|(joint, v)| {
                let v = v.as_array().unwrap();
                (
                    joint.clone(),
                    [v[0].as_float().unwrap(), v[1].as_float().unwrap()],
                )
            })
            .collect()
    };
    let chain = teo();
    let (drives, bullet) = (set("drives"), set("bullet_hard"));
    assert_eq!(drives.len(), chain.dof());
    for joint in chain.joints() {
        let find = |s: &[(String, [f64; 2])]| {
            s.iter()
                .find(|(n, _)| n == joint.name())
                .map(|(_, v)| *v)
                .unwrap()
        };
        let [lo, hi] = find(&drives);
        let (l, u) = (joint.lower().to_degrees(), joint.upper().to_degrees());
        assert!(
            (l - lo).abs() < 0.05 && (u - hi).abs() < 0.05,
            "{}: preset [{l}, {u}] deg, drives [{lo}, {hi}]",
            joint.name()
        );
        let [blo, bhi] = find(&bullet);
        assert!(
            blo > lo && bhi < hi,
            "{}: bullet's are tighter",
            joint.name()
        );
    }
}
