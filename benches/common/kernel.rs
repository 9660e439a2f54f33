//! The step kernel's workload, shared by `benches/execute.rs` (criterion,
//! wall time) and `examples/kernel_cost.rs` (a fixed number of steps, for
//! `valgrind --tool=callgrind`'s instruction counts).

use cgda::execute::{Motions, Scratch, step};
use cgda::primitives::{Library, LibraryParts, Primitive};
use cgda::scene::{Scene, State};

/// Two primitives that undo each other (a 5° swing of the shoulder and
/// elbow, there and back), so 1,000 of them stay within the limits.
pub fn library() -> Library {
    let forward: Vec<Vec<f64>> = (0..26)
        .map(|k| {
            let s = (f64::from(k) / 25.0) * 5f64.to_radians();
            vec![-s, 0.5 * s, 0.2 * s, -s]
        })
        .collect();
    let back: Vec<Vec<f64>> = forward
        .iter()
        .map(|r| r.iter().map(|v| -v).collect())
        .collect();
    let parts = LibraryParts {
        source: "bench".into(),
        sources: Vec::new(),
        tau_s: 0.5,
        rate_hz: 50.0,
        joints: cgda::robot::preset::TEO
            .guided
            .iter()
            .map(|j| (*j).to_owned())
            .collect(),
        xi_rad: 1.0,
        segments: 2,
        kept_j_range: None,
        primitives: [forward, back]
            .into_iter()
            .enumerate()
            .map(|(id, samples)| Primitive {
                id,
                segment: id,
                start_s: 0.0,
                source: None,
                samples,
                derived: None,
            })
            .collect(),
    };
    Library::new(parts, "bench library").unwrap()
}

/// A scene's TOML without its `[[obstacles]]` tables and with the paper's
/// paint rule (`contact = "none"`, no solid wall).
pub fn without_obstacles(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line == "[[obstacles]]";
        }
        if skipping || line.starts_with("thickness") {
            continue;
        }
        if line.starts_with("contact") {
            out.push_str("contact = \"none\"\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The embedded scenes, each as it is and without its obstacles
/// (`<name>_no_obstacles`).
pub fn scenes() -> Vec<(String, Scene)> {
    let mut out = Vec::new();
    for (name, text) in cgda::scene::EMBEDDED {
        let scene = Scene::load(name).unwrap();
        assert!(scene.body.pairs() > 0, "{name} checks obstacles");
        let bare = Scene::parse(&without_obstacles(text), name, None).unwrap();
        assert_eq!(bare.body.pairs(), 0);
        out.push(((*name).to_owned(), scene));
        out.push((format!("{name}_no_obstacles"), bare));
    }
    out
}

/// `steps` primitives from the start, alternating the library's two.
pub fn run_steps(scene: &Scene, motions: &Motions, scratch: &mut Scratch, steps: usize) -> State {
    let mut state = scene.initial_state();
    for i in 0..steps {
        state = step(
            scene,
            motions,
            std::hint::black_box(&state),
            i % 2,
            scratch,
            |_, _, _| {},
        )
        .unwrap();
    }
    state
}
