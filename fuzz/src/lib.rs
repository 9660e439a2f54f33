//! What each fuzz target does with its input, shared by the `cargo fuzz`
//! targets (`fuzz_targets/*.rs`, nightly) and the regression test that
//! replays `tests/fuzz_regressions/<target>/*` on stable (`cargo test`,
//! which includes this file by path).
//!
//! Each function takes raw bytes, skips input that is not UTF-8 where the
//! API takes text, and must return for any input: errors are fine, panics,
//! aborts and hangs are findings. Where a parse succeeds, the result is
//! exercised a little so that panics deeper in the library show too.

use std::path::Path;

use cgda::Error;
use cgda::format::VersionedFile;
use cgda::primitives::Library;
use cgda::robot::{self, Chain, ik, kinematics};
use cgda::scene::Scene;
use cgda::series::{self, Column, ReadOptions, TimeSeries};
use cgda::sweep::Record;
use cgda::task::{Solution, Task};

/// The embedded paint scene, built once per call (cheap).
fn paint_scene() -> Scene {
    Scene::load("teo-paint").expect("the embedded scene is valid")
}

/// The time-series reader (CSV with a header, or a YARP log), then a
/// round trip through [`TimeSeries::to_csv`], a column selection, and a
/// generalization of the series as one repetition.
pub fn series(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // A first line `# names: a b c` picks YARP column names, so the option
    // is fuzzed too.
    let names = text
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("# names:"))
        .map(|l| l.split_whitespace().map(str::to_owned).collect());
    let options = ReadOptions { names };
    let _ = series::parse_table(text, "fuzz.csv");
    let Ok(s) = series::parse(text, "fuzz.csv", &options) else {
        return;
    };
    exercise_series(&s);
}

fn exercise_series(s: &TimeSeries) {
    let csv = s.to_csv();
    // Names may read back differently (quotes are stripped on reading,
    // not added on writing), but the numbers are written in shortest
    // round-trip form and must come back bit for bit.
    if let Ok(back) = series::parse(&csv, "round-trip.csv", &ReadOptions::default()) {
        assert_eq!(back.times(), s.times(), "times survive a CSV round trip");
        assert_eq!(back.values(), s.values(), "values survive a CSV round trip");
    }
    if s.width() > 0 {
        let picked = s
            .select(&[Column::Index(s.width() - 1), Column::Index(0)])
            .or_else(|_| s.select(&[Column::Index(0)]))
            .expect("index 0 exists");
        assert_eq!(picked.len(), s.len());
    }
    if let Ok(g) = cgda::generalize::generalize(std::slice::from_ref(s), 1.0) {
        let _ = g.evaluate(0.5);
        let _ = g.sample(7);
        let _ = g.to_json();
    }
}

/// The URDF loader, with the default base and tip and then with each leaf
/// link as the tip; every chain gets forward kinematics at zero and at a
/// few configurations within its limits.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match robot::parse_chain(text, "fuzz.urdf", None, None) {
        Ok(chain) => exercise_chain(&chain),
        // Past the XML: try the leaves as tips (at most a few).
        Err(Error::InvalidParameter { .. }) => {
            let Ok(model) = urdf_rs::read_from_string(text) else {
                return;
            };
            let leaves = model
                .links
                .iter()
                .map(|l| l.name.as_str())
                .filter(|l| !model.joints.iter().any(|j| j.parent.link == *l))
                .take(4);
            for tip in leaves {
                if let Ok(chain) = robot::parse_chain(text, "fuzz.urdf", None, Some(tip)) {
                    exercise_chain(&chain);
                }
            }
        }
        Err(_) => {}
    }
}

fn exercise_chain(chain: &Chain) {
    let n = chain.dof();
    let _ = chain.joint_names().count();
    let zero = vec![0.0; n];
    let mut configurations = Vec::new();
    if chain.check_limits(&zero).is_ok() {
        configurations.push(zero.clone());
    }
    // Per joint, the first candidate the limits admit (only the chain's
    // own check is used, so the harness needs no joint accessors).
    for candidates in [[0.5, 0.1, -0.1, 0.01], [-1.0, -0.3, 0.3, -0.01]] {
        let mut q = zero.clone();
        for j in 0..n {
            for v in candidates {
                q[j] = v;
                if chain.check_limits(&q).is_ok() {
                    break;
                }
                q[j] = 0.0;
            }
        }
        if chain.check_limits(&q).is_ok() {
            configurations.push(q);
        }
    }
    for q in &configurations {
        let p = kinematics::tool_point(chain, q);
        let pose = kinematics::pose(chain, q);
        let _ = pose.quaternion();
        let _ = kinematics::joint_points(chain, q);
        // The batched kernel over two samples, joint-major.
        let batch: Vec<f64> = q.iter().flat_map(|v| [*v, *v]).collect();
        let (mut x, mut y, mut z) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        kinematics::tool_points(chain, &batch, &mut x, &mut y, &mut z);
        if p.iter().all(|v| v.is_finite()) {
            assert_eq!(
                [x[0], y[0], z[0]].map(f64::to_bits),
                p.map(f64::to_bits),
                "batched and single FK agree bit for bit"
            );
        }
    }
    // Zero is FK's one configuration regardless of limits.
    let _ = kinematics::pose(chain, &zero).quaternion();
    // A short IK run (it clamps to the limits) from the first admitted
    // configuration towards a point near the base.
    if let Some(seed) = configurations.first() {
        let options = ik::Options {
            starts: 2,
            iterations: 10,
            ..ik::Options::default()
        };
        let _ = ik::solve(chain, [0.3, -0.2, 0.4], seed, None, &options);
    }
}

/// The scene TOML (a URDF `model` may name only a file of the project's
/// `models/` folder), then the initial state, its measure, the targets
/// and IK towards the first two of them.
pub fn scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if !model_is_a_plain_name(text) {
        return;
    }
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let Ok(scene) = Scene::parse(text, "fuzz.toml", Some(&models)) else {
        return;
    };
    exercise_scene(&scene);
}

/// Whether the scene's `[robot] model`, if any, is a bare file name: the
/// fuzzer must not read `/dev/zero` or the rest of the disk.
fn model_is_a_plain_name(text: &str) -> bool {
    let Ok(value) = text.parse::<toml::Table>() else {
        // Scene::parse refuses it as well.
        return true;
    };
    if let Some(toml::Value::String(m)) = value.get("robot").and_then(|r| r.get("model")) {
        !m.is_empty() && !m.contains(['/', '\\', ':']) && !m.starts_with('.')
    } else {
        // No model, or not a string (which Scene::parse refuses).
        true
    }
}

fn exercise_scene(scene: &Scene) {
    let state = scene.initial_state();
    let mut out = vec![0.0; scene.width()];
    scene.measure(&state, &mut out);
    let _ = scene.quanta();
    for f in &scene.features {
        let _ = f.markers(&f.initial_state());
    }
    let targets = scene.targets();
    let options = ik::Options {
        starts: 2,
        iterations: 20,
        ..ik::Options::default()
    };
    for t in targets.iter().take(2) {
        let _ = ik::solve(&scene.chain, t.point, &scene.initial, None, &options);
    }
    exercise_chain(&scene.chain);
}

/// Longest guided motion the `task` target simulates, seconds.
const GUIDE_DURATION_S: f64 = 2.0;
/// Highest rate the `task` target simulates a guided motion at, Hz.
const GUIDE_RATE: f64 = 50.0;

/// The task TOML, then what a task gives without a long run: its search
/// and guide options, its demonstrations, a short guided motion, and its
/// points on a short reference, in its scene when that is an embedded one
/// (a path is not read) or else the paint scene.
pub fn task(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(task) = Task::parse(text, "fuzz.toml", None) else {
        return;
    };
    let _ = task.search_options();
    let _ = task.demonstrations.kind();
    let scene = if cgda::scene::is_embedded(&task.scene) {
        Scene::load(&task.scene).expect("the embedded scenes are valid")
    } else {
        paint_scene()
    };
    // The demonstrations (`duration_s = [1e300, 1e300]` once panicked
    // here); the synthesizer's caps bound their size.
    let _ = task.synthesize(&scene);
    // A guided motion from the task's `[guide]`, cut short so that a run
    // stays cheap: at most 2 s at 50 Hz (a NaN or negative duration or
    // rate is kept, for the check to refuse).
    let mut guide = task.guide_options(&scene);
    if guide.duration > GUIDE_DURATION_S {
        guide.duration = GUIDE_DURATION_S;
    }
    if guide.rate > GUIDE_RATE {
        guide.rate = GUIDE_RATE;
    }
    let _ = cgda::guide::simulate(&scene.chain, &guide);
    let names = scene.columns().to_vec();
    let times = vec![0.0, 0.5, 1.5, 3.0];
    let values = (0..times.len() * names.len()).map(|i| i as f64).collect();
    let reference =
        TimeSeries::new("reference.csv", names, times, values).expect("a valid reference");
    let _ = task.points(&scene, &reference);
}

/// The library JSON, then a JSON round trip and binding to the embedded
/// paint scene with a short execution.
pub fn library(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(library) = Library::from_json(text, "fuzz.json") else {
        return;
    };
    let back = Library::from_json(&library.to_json(), "round-trip.json")
        .expect("a library reads back what it writes");
    assert_eq!(back, library, "library JSON round trip");
    let _ = library.kept_j_range();
    let scene = paint_scene();
    if let Ok(motions) = cgda::execute::Motions::bind(&scene, &library, "fuzz.json") {
        let last = motions.len() - 1;
        let _ = cgda::execute::execute(&scene, &motions, &[0, last]);
        let _ = cgda::execute::execute(&scene, &motions, &[last + 1]);
    }
}

/// The solution JSON, then a JSON round trip.
pub fn solution(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(solution) = Solution::from_json(text, "fuzz.json") else {
        return;
    };
    let back = Solution::from_json(&solution.to_json(), "round-trip.json")
        .expect("a solution reads back what it writes");
    assert_eq!(back.points, solution.points, "solution JSON round trip");
    assert_eq!(back.sequence, solution.sequence);
}

/// The sweep's grid TOML (files resolved against no folder), its runs,
/// and the rows of a results file: each line read as a row.
pub fn sweep(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(grid) = cgda::sweep::Grid::parse(text, "fuzz.toml", None) {
        let runs = grid.runs();
        assert_eq!(runs.len(), grid.run_count(), "one run per combination");
        assert!(
            runs.iter().enumerate().all(|(i, r)| r.id == i),
            "ids in order"
        );
    }
    for (i, line) in text.lines().enumerate() {
        if let Ok(record) = Record::parse(line, "fuzz.csv", i + 1) {
            let back = Record::parse(record.line().trim_end(), "again.csv", 1)
                .expect("a row reads back what it writes");
            // `seconds` is written to the microsecond, so a row read from
            // the input may differ from it there; what is written reads
            // back as itself.
            assert_eq!(
                Record {
                    seconds: 0.0,
                    ..back.clone()
                },
                Record {
                    seconds: 0.0,
                    ..record.clone()
                },
                "results row round trip"
            );
            assert_eq!(back.line(), record.line(), "a written row is stable");
        }
    }
}

/// The line that separates the parts of a `merge` input.
pub const PART_MARKER: &str = "=== part ===";

/// The parts of a sharded sweep's results: the input split on
/// [`PART_MARKER`] lines into one to three files of a fresh temporary
/// folder, joined by `cgda::sweep::results::merge`. Where the merge
/// succeeds, its rows are every run of the grid once, in run order.
pub fn merge(data: &[u8]) {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut parts = vec![String::new()];
    for line in text.split_inclusive('\n') {
        if line.trim_end_matches(['\r', '\n']) == PART_MARKER && parts.len() < 3 {
            parts.push(String::new());
        } else {
            parts.last_mut().expect("one part at least").push_str(line);
        }
    }
    let dir = std::env::temp_dir().join(format!(
        "cgda-fuzz-merge-{}-{}",
        std::process::id(),
        CALLS.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let paths: Vec<_> = parts
        .iter()
        .enumerate()
        .map(|(i, part)| {
            let path = dir.join(format!("part-{i}.csv"));
            std::fs::write(&path, part).expect("a temporary part");
            path
        })
        .collect();
    let merged = cgda::sweep::results::merge(&paths);
    std::fs::remove_dir_all(&dir).expect("the temporary folder removed");
    if let Ok(records) = merged {
        assert!(!records.is_empty(), "a merge that succeeds has rows");
        assert!(
            records.iter().enumerate().all(|(i, r)| r.run == i),
            "every run once, in run order"
        );
        assert!(
            records.iter().all(|r| r.runs == records.len()),
            "as many rows as the grid has runs"
        );
    }
}
