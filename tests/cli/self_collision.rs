//! Self-collision: the arm against TEO's fixed body (torso, head, legs,
//! the left arm), capsules fitted to its meshes (tests/fixtures/teo-body,
//! fixed.toml and fixed.bin; see its NOTICE).

use super::{cgda, stderr};

use cgda::robot::{preset::TEO, teo};
use cgda::scene::Scene;

/// A scene with the fixed body checked (off by default).
fn on(scene: &str) -> String {
    scene.replacen("[collision]", "[collision]\nself_collision = true", 1)
}

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/teo-body");

/// Each fixed mesh: its (cgda) link and its vertices in the base frame.
fn fixed_meshes() -> Vec<(String, Vec<[f64; 3]>)> {
    let manifest: toml::Table = std::fs::read_to_string(format!("{FIXTURES}/fixed.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let blob = std::fs::read(format!("{FIXTURES}/fixed.bin")).unwrap();
    let floats: Vec<f64> = blob
        .chunks_exact(4)
        .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        .collect();
    let mut at = 0;
    let mut out = Vec::new();
    for m in manifest["meshes"].as_array().unwrap() {
        let n = usize::try_from(m["vertices"].as_integer().unwrap()).unwrap();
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
        out.push((m["link"].as_str().unwrap().to_owned(), vertices));
    }
    assert_eq!(3 * at, floats.len(), "the manifest covers fixed.bin");
    out
}

#[test]
fn every_vertex_of_teos_fixed_body_lies_inside_its_links_capsules() {
    let capsules = TEO.capsules(&teo()).unwrap();
    let meshes = fixed_meshes();
    assert_eq!(meshes.len(), 39);
    let mut vertices = 0;
    for (link, points) in &meshes {
        let own: Vec<_> = capsules
            .iter()
            .filter(|c| c.joints == 0 && &c.link == link)
            .collect();
        assert!(!own.is_empty(), "{link}: no capsule");
        for &v in points {
            let beyond = own
                .iter()
                .map(|c| c.axis_distance(v) - c.radius)
                .fold(f64::INFINITY, f64::min);
            assert!(beyond <= 1e-7, "{link}: {v:?} is {beyond} m outside");
        }
        vertices += points.len();
    }
    assert!(vertices > 70_000, "{vertices}");
}

/// A start pose with the right hand in the torso: the upper arm turned
/// inwards (axial shoulder 57°, its limit) and towards the body (sagittal
/// 20°), the elbow bent at −99°. Found by sweeping those joints against
/// the fixed body's capsules (the hand's palm capsule ends 82 mm into the
/// torso's).
const INTO_TORSO: &str = r#"format = 1
[robot]
preset = "teo"
[initial_deg]
SagittalRightShoulder = 20.0
AxialRightShoulder = 57.0
FrontalRightElbow = -99.0
[collision]
self_collision = true
[[features]]
kind = "position"
"#;

#[test]
fn a_pose_with_the_hand_in_the_torso_is_refused_and_the_reference_starts_are_not() {
    let scene = Scene::parse(INTO_TORSO, "torso.toml", None).unwrap();
    let start = scene.start();
    let deep: Vec<_> = start.penetrating().collect();
    assert!(
        deep.iter().any(
            |(part, o, _)| part.starts_with("link right_wrist_frontal_link")
                && o.starts_with("own body: waist_pitch_link.torso")
        ),
        "{deep:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("torso.toml"), INTO_TORSO).unwrap();
    let o = cgda(&["scene", "check", "torso.toml"], dir.path());
    assert_ne!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("own body: waist_pitch_link.torso"),
        "{}",
        stderr(&o)
    );
    // The reference scenes' start poses: accepted.
    for (name, text) in [
        ("clean.toml", cgda::scene::TEO_CLEAN),
        ("paint.toml", cgda::scene::TEO_PAINT),
    ] {
        let text = on(text);
        std::fs::write(dir.path().join(name), &text).unwrap();
        let scene = Scene::parse(&text, name, None).unwrap();
        let start = scene.start();
        assert!(start.penetrating().next().is_none(), "{name}");
        // The fixed body is checked there: its capsules are obstacles.
        let own = start
            .clearances
            .iter()
            .filter(|c| c.1.starts_with("own body: "))
            .count();
        assert!(own > 100, "{name}: {own} pairs with the fixed body");
        let o = cgda(&["scene", "check", name], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            super::stdout(&o).contains("start: self clearance: "),
            "{}",
            super::stdout(&o)
        );
    }
}

/// The spared pairs are those touching at the zero pose: the three
/// shoulder links' capsules against the torso's, and no link beyond the
/// elbow.
#[test]
fn only_the_shoulder_links_are_spared_against_the_torso() {
    let scene = Scene::parse(&on(cgda::scene::TEO_CLEAN), "clean.toml", None).unwrap();
    let body = &scene.body;
    let mut spared = Vec::new();
    for (p, part) in body.parts.iter().enumerate() {
        for (o, obstacle) in body.obstacles.iter().enumerate() {
            if body.is_spared(p, o) {
                spared.push((part.name.clone(), obstacle.name.clone()));
            }
        }
    }
    assert!(!spared.is_empty());
    for (part, obstacle) in &spared {
        assert!(
            [
                "link right_shoulder_frontal_link",
                "link right_shoulder_sagittal_link",
                "link right_shoulder_axial_link"
            ]
            .iter()
            .any(|l| part.starts_with(l)),
            "{part}"
        );
        assert!(
            obstacle.starts_with("own body: waist_pitch_link."),
            "{obstacle}"
        );
    }
}
