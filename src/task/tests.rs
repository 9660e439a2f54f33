use super::*;
use crate::robot::preset::TEO;

fn bad(text: &str) -> String {
    Task::parse(text, "bad.toml", None).unwrap_err().to_string()
}

const PAINT: &str = EMBEDDED[1].1;

#[test]
fn embedded_tasks_parse_with_the_reference_settings() {
    let tasks = Task::embedded();
    let names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["teo-clean", "teo-paint"]);
    let (clean, paint) = (&tasks[0], &tasks[1]);
    assert_eq!(clean.search.epsilon, 20.0);
    assert_eq!(clean.search.points, None);
    assert_eq!(paint.search.points, Some(16));
    assert!(paint.search.snap && !clean.search.snap);
    assert_eq!(clean.demonstrations.repetitions(), 7);
    assert_eq!(paint.demonstrations.kind(), "paint");
    assert_eq!(Task::load("teo-paint").unwrap(), *paint);
}

#[test]
fn instances_of_the_embedded_tasks() {
    let paint = Task::load("teo-paint").unwrap().instance().unwrap();
    assert_eq!(paint.repetitions.len(), 4);
    assert_eq!(paint.points.values.len(), 16);
    // Snapped: every target is a whole number of the 16 cells.
    assert!(
        paint
            .points
            .values
            .iter()
            .all(|v| (v[0] / 6.25).fract() == 0.0)
    );
    let clean = Task::load("teo-clean").unwrap().instance().unwrap();
    assert_eq!(clean.repetitions.len(), 7);
    assert_eq!(clean.scene.columns(), ["x_mm", "y_mm", "z_mm"]);
    // One point per second of the reference.
    let d = clean.generalization.duration_s();
    assert_eq!(clean.points.values.len(), d.round() as usize);
}

#[test]
fn guide_options_come_from_the_preset_then_the_task() {
    let task = Task::load("teo-paint").unwrap();
    let scene = task.load_scene().unwrap();
    let options = task.guide_options(&scene);
    assert_eq!(
        options,
        SimulateOptions {
            seed: 11,
            ..SimulateOptions::for_preset(&TEO)
        }
    );
    let text = format!(
        "{PAINT}speed_fraction = 0.5\njoints = [\"FrontalRightElbow\"]\n[guide.ranges_deg]\nFrontalRightElbow = [-60.0, -20.0]\n"
    );
    let task = Task::parse(&text, "t.toml", None).unwrap();
    let options = task.guide_options(&scene);
    assert_eq!(
        options.joints.as_deref(),
        Some(&["FrontalRightElbow".into()][..])
    );
    assert_eq!(options.speed_fraction, 0.5);
    let elbow = options
        .ranges
        .iter()
        .find(|r| r.0 == "FrontalRightElbow")
        .unwrap();
    assert_eq!(
        (elbow.1, elbow.2),
        ((-60f64).to_radians(), (-20f64).to_radians())
    );
    assert_eq!(options.ranges.len(), TEO.guide_ranges_deg.len());
}

#[test]
fn a_relative_scene_is_found_beside_the_task() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("wall.toml"),
        crate::scene::TEO_PAINT.replace("name = \"teo-paint\"", "name = \"my-wall\""),
    )
    .unwrap();
    let path = dir.path().join("task.toml");
    std::fs::write(
        &path,
        PAINT.replace("scene = \"teo-paint\"", "scene = \"wall.toml\""),
    )
    .unwrap();
    let task = Task::load(path.to_str().unwrap()).unwrap();
    assert_eq!(task.load_scene().unwrap().name, "my-wall");
}

#[test]
fn bad_tasks_name_the_file_and_the_field() {
    let e = bad(&PAINT.replace("epsilon = 0.1", "epsilon = 0.0"));
    assert!(e.contains("bad.toml") && e.contains("epsilon"), "{e}");
    let e = bad(&PAINT.replace("depth = 3", "depth = 0"));
    assert!(e.contains("depth") && e.contains("between 1"), "{e}");
    let e = bad(&PAINT.replace("points = 16", "points = 0"));
    assert!(e.contains("points"), "{e}");
    // 2³² points would be a 32 GiB allocation (was an abort).
    let e = bad(&PAINT.replace("points = 16", "points = 4294967296"));
    assert!(e.contains("[search] points") && e.contains("100000"), "{e}");
    let e = bad(&PAINT.replace("format = 1", "format = 2"));
    assert!(e.contains("format") && e.contains('2'), "{e}");
    let e = bad(&PAINT.replace("snap = true", "snap = true\nsnp = 1"));
    assert!(e.contains("snp") && e.contains("line"), "{e}");
    let e = bad(&PAINT.replace("kind = \"paint\"", "kind = \"sweep\""));
    assert!(e.contains("sweep"), "{e}");
    let e = bad(&PAINT.replace("repetitions = 4", "repetitions = 0"));
    assert!(e.contains("repetitions"), "{e}");
    let e = bad(&PAINT.replace("rate_hz = 50.0", "rate_hz = -1.0"));
    assert!(e.contains("rate_hz"), "{e}");
    let e = bad(&PAINT.replace("tau_s = 0.5", "tau_s = 0.0"));
    assert!(e.contains("[primitives]"), "{e}");
    let e = Task::load("no/such/task.toml").unwrap_err().to_string();
    assert!(e.contains("no/such/task.toml"), "{e}");
    for bad_corridor in ["0.0", "-5.0", "nan", "inf"] {
        let e = bad(&PAINT.replace(
            "snap = true",
            &format!("snap = true\ncorridor_mm = {bad_corridor}"),
        ));
        assert!(
            e.contains("[search] corridor_mm") && e.contains("positive"),
            "{e}"
        );
    }
}

#[test]
fn a_task_may_ask_for_a_corridor() {
    assert!(
        EMBEDDED
            .iter()
            .all(|(name, _)| Task::load(name).unwrap().search.corridor_mm.is_none())
    );
    let text = EMBEDDED[0]
        .1
        .replace("depth = 4", "depth = 4\ncorridor_mm = 40.0");
    let task = Task::parse(&text, "t.toml", None).unwrap();
    assert_eq!(task.search.corridor_mm, Some(40.0));
}

#[test]
fn paint_demonstrations_need_a_wall() {
    let text = PAINT.replace("scene = \"teo-paint\"", "scene = \"teo-clean\"");
    let task = Task::parse(&text, "t.toml", None).unwrap();
    let e = task.instance().unwrap_err().to_string();
    assert!(e.contains("t.toml") && e.contains("paint wall"), "{e}");
}

#[test]
fn points_are_capped_before_allocating() {
    let reference = TimeSeries::new(
        "long.csv",
        vec!["painted_pct".into()],
        vec![0.0, 1e12],
        vec![0.0, 100.0],
    )
    .unwrap();
    let columns = ["painted_pct".to_owned()];
    for points in [None, Some(MAX_POINTS + 1), Some(usize::MAX)] {
        let e = points_from_reference(&reference, &columns, points, None).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: crate::error::Field::Points,
                    ..
                }
            ) && e.to_string().contains("at most 100000"),
            "{e}"
        );
    }
    assert_eq!(
        points_from_reference(&reference, &columns, Some(MAX_POINTS), None)
            .unwrap()
            .times
            .len(),
        MAX_POINTS
    );
}

#[test]
fn task_sizes_are_capped_and_numbers_finite_at_load_time() {
    let clean = crate::task::EMBEDDED[0].1;
    assert!(clean.contains("noise_mm = 5.0"), "the clean task");
    for (from, to, says) in [
        ("samples = 200", "samples = 1000001", "[generalize] samples"),
        (
            "repetitions = 7",
            "repetitions = 1001",
            "[demonstrations] repetitions",
        ),
        (
            "noise_mm = 5.0",
            "noise_mm = nan",
            "[demonstrations] noise_mm",
        ),
        ("radius = 0.15", "radius = inf", "[demonstrations] radius"),
        (
            "center = [0.5,",
            "center = [nan,",
            "[demonstrations] center[0]",
        ),
        (
            "duration_s = 47.0",
            "duration_s = 1e9",
            "[guide] duration_s × rate_hz",
        ),
        (
            "seed = 11",
            "seed = 11\nspeed_fraction = nan",
            "[guide] speed_fraction",
        ),
    ] {
        let text = clean.replace(from, to);
        assert_ne!(text, clean, "{from}");
        let e = Task::parse(&text, "bad.toml", None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.toml") && e.contains(says),
            "{e} (wanted {says})"
        );
    }
    let text = format!("{PAINT}\n[guide.ranges_deg]\nFrontalRightElbow = [-10.0, inf]\n");
    let e = bad(&text);
    assert!(e.contains("[guide.ranges_deg] FrontalRightElbow[1]"), "{e}");
}
