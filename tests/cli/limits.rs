//! Selectable joint-limit sets (`[robot] limits`): the set a scene names
//! is the one every stage keeps to, read against models/teo-limits.toml
//! itself.

use super::{cgda, stderr};

use cgda::scene::Scene;
use cgda::series::parse_table;

/// The set `name` of models/teo-limits.toml, joint → [lower, upper] in
/// degrees, read as plain TOML (not through the library's reader).
fn set(name: &str) -> Vec<(String, [f64; 2])> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/teo-limits.toml"
    ))
    .unwrap();
    let file: toml::Table = text.parse().unwrap();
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
}

/// A scene inside `bullet_hard` (its start pose within those limits).
const HARD: &str = r#"format = 1
name = "hard"
[robot]
preset = "teo"
limits = "bullet_hard"
[initial_deg]
FrontalRightShoulder = -20.0
SagittalRightShoulder = -20.0
FrontalRightElbow = -45.0
[collision]
margin = 0.005
hand_radius = 0.0
[[obstacles]]
kind = "half_space"
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[features]]
kind = "position"
axes = ["x", "y", "z"]
"#;

#[test]
fn the_selected_sets_limits_are_the_files() {
    for (name, text) in [
        ("bullet_hard", HARD.to_owned()),
        ("drives", HARD.replace("bullet_hard", "drives")),
    ] {
        let scene = Scene::parse(&text, "hard.toml", None).unwrap();
        let want = set(name);
        assert_eq!(want.len(), scene.chain.dof());
        for joint in scene.chain.joints() {
            let [lo, hi] = want.iter().find(|(n, _)| n == joint.name()).unwrap().1;
            assert!(
                (joint.lower().to_degrees() - lo).abs() < 1e-9
                    && (joint.upper().to_degrees() - hi).abs() < 1e-9,
                "{name}: {}",
                joint.name()
            );
        }
        assert!(scene.limit_set.contains(name), "{}", scene.limit_set);
    }
}

#[test]
fn an_unknown_set_is_refused_naming_the_file_the_key_and_the_sets() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        HARD.replace("bullet_hard", "soft"),
    )
    .unwrap();
    let o = cgda(&["scene", "check", "s.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    for part in [
        "s.toml: [robot] limits = \"soft\"",
        "models/teo-limits.toml",
        "bullet_hard, drives",
    ] {
        assert!(stderr(&o).contains(part), "{part}: {}", stderr(&o));
    }
    // A URDF robot has its own limits only.
    let urdf = r#"<robot name="a"><link name="b"/><link name="c"/>
<joint name="j" type="revolute"><parent link="b"/><child link="c"/>
<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#;
    std::fs::write(dir.path().join("a.urdf"), urdf).unwrap();
    let scene = "format = 1\n[robot]\nmodel = \"a.urdf\"\nlimits = \"drives\"\n[[features]]\nkind = \"position\"\n";
    std::fs::write(dir.path().join("u.toml"), scene).unwrap();
    let o = cgda(&["scene", "check", "u.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("a.urdf") && stderr(&o).contains("urdf (the URDF's own"),
        "{}",
        stderr(&o)
    );
}

/// The reference scenes start outside `bullet_hard` (the elbow at −90.9°
/// and −94.3°, its hard lower limit −52.3°): refused at once.
#[test]
fn bullet_hard_refuses_the_clean_start_and_a_run_keeps_within_it() {
    let dir = tempfile::tempdir().unwrap();
    let clean = cgda::scene::TEO_CLEAN.replace(
        "preset = \"teo\"",
        "preset = \"teo\"\nlimits = \"bullet_hard\"",
    );
    std::fs::write(dir.path().join("clean.toml"), clean).unwrap();
    let o = cgda(&["scene", "check", "clean.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("FrontalRightElbow") && stderr(&o).contains("outside its limits"),
        "{}",
        stderr(&o)
    );

    std::fs::write(dir.path().join("hard.toml"), HARD).unwrap();
    std::fs::write(
        dir.path().join("drives.toml"),
        HARD.replace("limits = \"bullet_hard\"\n", ""),
    )
    .unwrap();
    let ok = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    ok(&["demos", "clean", "-o", "clean"]);
    ok(&[
        "generalize",
        "clean/clean_0.csv",
        "clean/clean_1.csv",
        "clean/clean_2.csv",
        "-o",
        "ref.csv",
    ]);
    let hard = set("bullet_hard");
    // Per joint, the least and greatest value of a CSV's joint columns, deg.
    let span = |file: &str| -> Vec<(String, f64, f64)> {
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        let table = parse_table(&text, file).unwrap();
        hard.iter()
            .filter_map(|(joint, _)| {
                let c = table.position(joint)?;
                let v = (0..table.len()).map(|i| table.row(i)[c].to_degrees());
                Some((
                    joint.clone(),
                    v.clone().fold(f64::INFINITY, f64::min),
                    v.fold(f64::NEG_INFINITY, f64::max),
                ))
            })
            .collect()
    };
    let limit = |joint: &str| hard.iter().find(|(n, _)| n == joint).unwrap().1;
    // With the drives' limits the same seed's guide leaves bullet_hard, so
    // the check below can fail.
    ok(&[
        "guide",
        "simulate",
        "--scene",
        "drives.toml",
        "--seed",
        "1",
        "-o",
        "g.csv",
    ]);
    assert!(
        span("g.csv")
            .iter()
            .any(|(j, lo, hi)| *lo < limit(j)[0] - 1.0 || *hi > limit(j)[1] + 1.0),
        "{:?}",
        span("g.csv")
    );
    ok(&[
        "guide",
        "simulate",
        "--scene",
        "hard.toml",
        "--seed",
        "1",
        "-o",
        "g.csv",
    ]);
    ok(&[
        "primitives",
        "g.csv",
        "--tau",
        "0.5",
        "--count",
        "20",
        "-o",
        "lib.json",
    ]);
    let o = cgda(
        &[
            "search",
            "--task",
            "teo-clean",
            "--scene",
            "hard.toml",
            "--library",
            "lib.json",
            "--reference",
            "ref.csv",
            "-o",
            "sol.json",
            "--joints",
            "joints.csv",
        ],
        dir.path(),
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    for file in ["g.csv", "joints.csv"] {
        let spans = span(file);
        assert!(spans.len() >= 4, "{file}: {spans:?}");
        for (joint, lo, hi) in &spans {
            let [a, b] = limit(joint);
            assert!(
                *lo >= a - 1e-6 && *hi <= b + 1e-6,
                "{file}: {joint} [{lo}, {hi}]"
            );
        }
    }
    // The motion meets a hard limit: the elbow at its lower one.
    let elbow = span("joints.csv")
        .into_iter()
        .find(|s| s.0 == "FrontalRightElbow")
        .unwrap();
    assert!(elbow.1 < limit("FrontalRightElbow")[0] + 1.0, "{elbow:?}");
}
