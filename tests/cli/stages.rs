//! `cgda demos`, `generalize`, `guide simulate` and `primitives`.

use super::*;

#[test]
fn demos_then_generalize_writes_trajectory_sidecar_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(
        &["demos", "clean", "--repetitions", "3", "-o", "demos"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &[
            "generalize",
            "demos/clean_0.csv",
            "demos/clean_1.csv",
            "demos/clean_2.csv",
            "--columns",
            "x_mm,2",
            "-o",
            "action.csv",
            "--plot",
            "action.svg",
            "--samples",
            "50",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("action.csv")).unwrap();
    assert!(csv.starts_with("t,x_mm,z_mm\n"), "{csv}");
    assert_eq!(csv.lines().count(), 51);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("action.json")).unwrap())
            .unwrap();
    assert_eq!(json["format"], 1);
    assert_eq!(json["features"], serde_json::json!(["x_mm", "z_mm"]));
    assert!(json["intervals"].as_u64().unwrap() >= 8);
    let svg = std::fs::read_to_string(dir.path().join("action.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("x (mm)"));
    let o = cgda(&["demos", "paint", "-o", "paint"], dir.path());
    assert!(o.status.success());
    assert!(stdout(&o).starts_with("4 repetitions"), "{}", stdout(&o));
}

/// The clean task's demonstrations: extrapolated, the reference ends
/// farther than ε = 20 mm from every demonstration, and `generalize`
/// warns; held, it stays within it, and the sidecar says so.
#[test]
fn generalize_ends_extrapolate_or_hold_and_warns_of_a_reference_far_from_the_demonstrations() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = cgda(&["demos", "task", "teo-clean", "-o", "demos"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let demos: Vec<String> = (0..7).map(|i| format!("demos/clean_{i}.csv")).collect();
    let run = |ends: &str| {
        let mut args: Vec<&str> = vec!["generalize", "--ends", ends, "--warn-distance", "20"];
        args.extend(demos.iter().map(String::as_str));
        let out = format!("{ends}.csv");
        args.extend(["-o", &out]);
        let o = cgda(&args, d);
        assert!(o.status.success(), "{}", stderr(&o));
        let last = std::fs::read_to_string(d.join(&out)).unwrap();
        let last: Vec<f64> = last
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        (stderr(&o), stdout(&o), last)
    };
    let (warned, said, extrapolated) = run("extrapolate");
    assert!(
        warned.contains("more than --warn-distance 20") && warned.contains("--ends hold"),
        "{warned}"
    );
    assert!(said.contains("ends extrapolate"), "{said}");
    let (quiet, said, held) = run("hold");
    assert!(!quiet.contains("warning"), "{quiet}");
    assert!(said.contains("ends hold"), "{said}");
    let sidecar = std::fs::read_to_string(d.join("hold.json")).unwrap();
    assert!(sidecar.contains(r#""ends": "hold""#), "{sidecar}");
    // The demonstrations' circle is at z = 350 mm: extrapolated, the last
    // target rises far above it; held, it stays near.
    assert!(extrapolated[3] - 350.0 > 20.0, "{extrapolated:?}");
    assert!((held[3] - 350.0).abs() < 20.0, "{held:?}");
    let o = cgda(
        &[
            "generalize",
            "--warn-distance=0",
            "demos/clean_0.csv",
            "-o",
            "x.csv",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--warn-distance: must be a positive distance"));
    assert!(!d.join("x.csv").exists());
}

#[test]
fn generalize_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write("good.csv", "t,x_mm\n0,1\n0.5,2\n1,3\n1.5,4\n2,5\n");
    write("single.csv", "t,x_mm\n0,1\n");
    write("other.csv", "t,y_mm\n0,1\n1,2\n2,3\n");
    write("sparse.csv", "t,x_mm\n0,1\n10,2\n");
    write("flat.csv", "t,x_mm\n3,1\n3,1\n");
    let out = dir.path().join("action.csv");
    let cases: &[(&[&str], &[&str])] = &[
        (&["single.csv"], &["single.csv", "at least 2 samples"]),
        (&["good.csv", "other.csv"], &["other.csv", "y_mm", "x_mm"]),
        (&["sparse.csv"], &["interval 1", "--interval"]),
        (
            &["flat.csv"],
            &["flat.csv", "line 3", "strictly increasing"],
        ),
        (&["good.csv", "--interval", "0"], &["--interval"]),
        (&["good.csv", "--columns", "z"], &["no column `z`"]),
    ];
    for (args, needles) in cases {
        let mut all = vec!["generalize"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", "action.csv", "--plot", "action.svg"]);
        let o = cgda(&all, dir.path());
        assert_bad_input(&o, needles, &out);
        assert!(
            !dir.path().join("action.json").exists() && !dir.path().join("action.svg").exists()
        );
    }
    let o = cgda(&["generalize", "-o", "action.csv"], dir.path());
    assert_bad_input(&o, &["DEMOS"], &out);
}

#[test]
fn guide_then_primitives_by_count_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(
        &[
            "guide",
            "simulate",
            "-o",
            "guided.csv",
            "--plot",
            "guided.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "12",
            "-o",
            "lib.json",
            "--plot",
            "lib.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("94 segments"), "{}", stdout(&o));
    let lib: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("lib.json")).unwrap())
            .unwrap();
    assert_eq!(lib["format"], 1);
    assert_eq!(lib["primitives"].as_array().unwrap().len(), 12);
    assert_eq!(
        lib["primitives"][0]["samples"].as_array().unwrap().len(),
        26
    );
    assert!(
        std::fs::read_to_string(dir.path().join("lib.svg"))
            .unwrap()
            .contains("<svg")
    );
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--sweep",
            "--tau",
            "1",
            "-o",
            "sweep.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let sweep = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    assert!(sweep.starts_with("xi_rad,primitives\n"));
    assert!(sweep.lines().nth(1).unwrap().ends_with(",47.0"), "{sweep}");
}

#[test]
fn primitives_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    let rows = (0..=20).fold(String::new(), |mut s, i| {
        let _ = writeln!(s, "{},{}", f64::from(i) * 0.02, -0.01 * f64::from(i));
        s
    });
    write("short.csv", &format!("t,FrontalRightElbow\n{rows}"));
    write("other.csv", &format!("t,Knee\n{rows}"));
    write("far.csv", "t,FrontalRightElbow\n0,0\n0.5,-2.5\n1,0\n");
    write("nan.csv", "t,FrontalRightElbow\n0,0\n0.5,nan\n1,0\n");
    let out = dir.path().join("lib.json");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["short.csv", "--xi", "1"],
            &["short.csv", "shorter than one segment"],
        ),
        (&["other.csv", "--xi", "1"], &["no joint `Knee`"]),
        (&["short.csv", "--tau", "0", "--xi", "1"], &["--tau"]),
        (&["short.csv", "--tau", "-1", "--xi", "1"], &["--tau"]),
        (&["short.csv", "--tau", "0.1", "--xi", "0"], &["--xi"]),
        (&["short.csv", "--tau", "0.1", "--xi", "-1"], &["--xi"]),
        (
            &["far.csv", "--tau", "0.5", "--xi", "1"],
            &["far.csv", "outside its limits", "--allow-out-of-limits"],
        ),
        (
            &["nan.csv", "--xi", "1"],
            &["nan.csv", "line 3", "not finite"],
        ),
    ];
    for (args, needles) in cases {
        let mut all = vec!["primitives"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", "lib.json"]);
        assert_bad_input(&cgda(&all, dir.path()), needles, &out);
    }
    let o = cgda(
        &[
            "primitives",
            "far.csv",
            "--tau",
            "0.5",
            "--xi",
            "1",
            "--allow-out-of-limits",
            "-o",
            "lib.json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning"), "{}", stderr(&o));
}

/// Real-like recordings made from `demos clean`: each repetition gets an
/// idle lead-in (`leads` seconds, the first sample ± 0.8 mm of jitter at
/// 30 Hz), absolute timestamps, and metres (`t,x_m,y_m,z_m`); the last
/// file is a byte copy of the second.
fn real_like_recordings(dir: &Path, leads: &[f64]) -> Vec<String> {
    let reps = leads.len().to_string();
    let o = cgda(
        &[
            "demos",
            "clean",
            "--repetitions",
            &reps,
            "--noise-mm",
            "1",
            "-o",
            "demos",
        ],
        dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names = Vec::new();
    for (i, lead) in leads.iter().enumerate() {
        let text = std::fs::read_to_string(dir.join(format!("demos/clean_{i}.csv"))).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let t0 = 1.7e9 + 1000.0 * i as f64;
        let mut out = String::from("t,x_m,y_m,z_m\n");
        let idle = (lead * 30.0).round() as usize;
        for k in 0..idle {
            let jitter = if k % 2 == 0 { -0.8 } else { 0.8 };
            let p: Vec<String> = rows[0][1..]
                .iter()
                .map(|v| format!("{:?}", (v + jitter) / 1000.0))
                .collect();
            writeln!(out, "{:?},{}", t0 + k as f64 / 30.0, p.join(",")).unwrap();
        }
        for r in &rows {
            let p: Vec<String> = r[1..].iter().map(|v| format!("{:?}", v / 1000.0)).collect();
            writeln!(out, "{:?},{}", t0 + lead + r[0], p.join(",")).unwrap();
        }
        let name = format!("rec_{i}.csv");
        std::fs::write(dir.join(&name), out).unwrap();
        names.push(name);
    }
    let copy = format!("rec_{}.csv", leads.len());
    std::fs::copy(dir.join(&names[1]), dir.join(&copy)).unwrap();
    names.push(copy);
    names
}

/// Met points among a solution's points up to `until` seconds, and in all.
fn met_until(solution: &Path, until: f64) -> (usize, usize, usize) {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(solution).unwrap()).unwrap();
    let points = s["points"].as_array().unwrap();
    let met = |p: &serde_json::Value| p["met"].as_bool().unwrap();
    let idle: Vec<&serde_json::Value> = points
        .iter()
        .filter(|p| p["time_s"].as_f64().unwrap() <= until)
        .collect();
    (
        idle.iter().filter(|p| met(p)).count(),
        idle.len(),
        points.iter().filter(|p| met(p)).count(),
    )
}

/// One seed's regression (guided seed 8, depth 2; the population is in the
/// notes): real-like recordings with an idle lead-in, in metres, one of
/// them a copy, go through `generalize --units mm --trim-idle` with the
/// warning printed, and the reference they make without trimming has an
/// idle start that a search meets with the hold primitive and misses
/// without it.
#[test]
fn real_like_recordings_regression_trim_warn_convert_and_hold() {
    let dir = tempfile::tempdir().unwrap();
    let leads = [4.0, 5.0, 6.0, 5.0];
    let files = real_like_recordings(dir.path(), &leads);
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        o
    };
    let generalize = |files: &[String], extra: &[&str], output: &str| {
        let mut args = vec!["generalize"];
        args.extend(files.iter().map(String::as_str));
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", output]);
        run(&args)
    };
    // Trimmed: per file, the seconds dropped at each end; the copy warned of.
    let o = generalize(
        &files,
        &["--units", "mm", "--trim-idle", "5mm"],
        "trimmed.csv",
    );
    let out = stdout(&o);
    for (i, lead) in leads.iter().enumerate() {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("rec_{i}.csv: idle trimmed")))
            .unwrap_or_else(|| panic!("no trim line for rec_{i}: {out}"));
        let dropped: f64 = line
            .split("5 mm): ")
            .nth(1)
            .and_then(|r| r.split(" s at the start").next())
            .unwrap()
            .parse()
            .unwrap();
        // The idle lead-in and the first few mm of a minimum-jerk start.
        assert!(
            (*lead..lead + 2.0).contains(&dropped),
            "rec_{i}: {dropped} s dropped for a {lead} s lead-in"
        );
    }
    let err = stderr(&o);
    assert!(
        err.contains("warning: rec_4.csv: the same samples as rec_1.csv"),
        "{err}"
    );
    let trimmed = std::fs::read_to_string(dir.path().join("trimmed.csv")).unwrap();
    assert!(trimmed.starts_with("t,x_mm,y_mm,z_mm\n"), "{trimmed}");
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("trimmed.json")).unwrap())
            .unwrap();
    let d = sidecar["duration_s"].as_f64().unwrap();
    assert!((8.0..12.0).contains(&d), "D = {d} s after trimming");

    // Untrimmed, the reference keeps the lead-in: at least 4.0 s of each
    // repetition's ~15 s, so its first 4 s of generalized time are idle.
    let originals = &files[..leads.len()]; // without the copy
    generalize(originals, &["--units", "mm"], "ref.csv");
    generalize(originals, &[], "ref_m.csv");
    run(&["guide", "simulate", "--seed", "8", "-o", "guided.csv"]);
    run(&[
        "primitives",
        "guided.csv",
        "--tau",
        "0.5",
        "--count",
        "20",
        "-o",
        "lib.json",
    ]);
    run(&[
        "primitives",
        "guided.csv",
        "--tau",
        "0.5",
        "--count",
        "20",
        "--hold",
        "-o",
        "hold.json",
    ]);
    let search = |library: &str, reference: &str, output: &str| {
        cgda(
            &[
                "search",
                "--task",
                "teo-clean",
                "--depth",
                "2",
                "--library",
                library,
                "--reference",
                reference,
                "-o",
                output,
                "-q",
            ],
            dir.path(),
        )
    };
    // A reference in metres: the message says what to pass.
    let o = search("lib.json", "ref_m.csv", "m.json");
    assert_bad_input(
        &o,
        &["ref_m.csv", "`x_m` is in m", "x_mm", "pass --units mm"],
        &dir.path().join("m.json"),
    );
    let o = search("lib.json", "ref.csv", "plain.json");
    assert!(o.status.success(), "{}", stderr(&o));
    let o = search("hold.json", "ref.csv", "hold-sol.json");
    assert!(o.status.success(), "{}", stderr(&o));
    let (plain_idle, idle, plain_all) = met_until(&dir.path().join("plain.json"), 4.0);
    let (hold_idle, _, hold_all) = met_until(&dir.path().join("hold-sol.json"), 4.0);
    assert_eq!(idle, 4, "points in the idle interval");
    assert_eq!(hold_idle, idle, "the hold meets every idle point");
    assert!(
        plain_idle < idle,
        "without the hold {plain_idle} of {idle} idle points met"
    );
    assert!(hold_all > plain_all, "{hold_all} vs {plain_all} in all");
}

#[test]
fn tau_off_the_sample_grid_is_refused_and_a_sweep_plot_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        o
    };
    run(&["guide", "simulate", "--rate", "12.5", "-o", "slow.csv"]);
    // At 12.5 Hz, 0.5 s is 6.25 periods: rounding would cut 0.48 s.
    let o = cgda(
        &[
            "primitives",
            "slow.csv",
            "--tau",
            "0.5",
            "--xi",
            "0.1",
            "-o",
            "lib.json",
        ],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &[
            "--tau",
            "6.25 sample periods at 12.5 Hz",
            "0.48 s (6 samples) or 0.56 s (7 samples)",
        ],
        &dir.path().join("lib.json"),
    );
    let o = run(&[
        "primitives",
        "slow.csv",
        "--tau",
        "0.48",
        "--xi",
        "0.1",
        "-o",
        "lib.json",
    ]);
    assert!(stdout(&o).contains("segments of 0.48 s"), "{}", stdout(&o));

    run(&["guide", "simulate", "-o", "guided.csv"]);
    let o = run(&[
        "primitives",
        "guided.csv",
        "--sweep",
        "--tau",
        "0.5",
        "--plot",
        "sweep.svg",
        "-o",
        "sweep.csv",
    ]);
    assert!(stdout(&o).contains("sweep.svg"), "{}", stdout(&o));
    let svg = std::fs::read_to_string(dir.path().join("sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "{svg}");
    assert!(svg.contains("ξ"), "the sweep's axis: {svg}");
    let csv = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    assert!(csv.starts_with("xi_rad,primitives\n"), "{csv}");
    // Without -o the sweep is still drawn.
    std::fs::remove_file(dir.path().join("sweep.svg")).unwrap();
    run(&[
        "primitives",
        "guided.csv",
        "--sweep",
        "--tau",
        "0.5",
        "--plot",
        "sweep.svg",
    ]);
    assert!(dir.path().join("sweep.svg").exists());
}

#[test]
fn demos_take_the_circle_from_flags_and_generalize_names_the_units_to_pass() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    // A vertical circle on a wall facing the robot, 20 cm across, 5-6 s.
    run(&[
        "demos",
        "clean",
        "--repetitions",
        "2",
        "--noise-mm",
        "0",
        "--center",
        "0.4,-0.2,0.6",
        "--radius",
        "0.1",
        "--normal",
        "-1,0,0",
        "--duration-s",
        "5,6",
        "-o",
        "wall",
    ]);
    for i in 0..2 {
        let text = std::fs::read_to_string(dir.path().join(format!("wall/clean_{i}.csv"))).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let last = rows.last().unwrap()[0];
        assert!((4.9..=6.0).contains(&last), "{last} s");
        for r in &rows {
            assert!((r[1] - 400.0).abs() < 25.0, "{r:?}");
            let radius = (r[2] + 200.0).hypot(r[3] - 600.0);
            assert!((radius - 100.0).abs() < 30.0, "{r:?}");
        }
    }
    // The embedded task's defaults, given as flags, change nothing.
    run(&["demos", "clean", "--repetitions", "2", "-o", "plain"]);
    run(&[
        "demos",
        "clean",
        "--repetitions",
        "2",
        "--center",
        "0.5,-0.35,0.35",
        "--radius",
        "0.15",
        "--normal",
        "0,0,1",
        "--duration-s",
        "8,12",
        "-o",
        "flags",
    ]);
    for i in 0..2 {
        let name = format!("clean_{i}.csv");
        assert_eq!(
            std::fs::read(dir.path().join("plain").join(&name)).unwrap(),
            std::fs::read(dir.path().join("flags").join(&name)).unwrap()
        );
    }
    let o = cgda(
        &["demos", "paint", "--radius", "0.1", "-o", "p"],
        dir.path(),
    );
    assert_bad_input(&o, &["--radius", "paint a wall"], &dir.path().join("p"));
    let o = cgda(
        &["demos", "clean", "--normal", "0,0", "-o", "n"],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &["--normal", "3 comma-separated numbers"],
        &dir.path().join("n"),
    );

    // Repetitions in metres and in millimetres: the message says what to pass.
    std::fs::write(dir.path().join("m.csv"), "t,x_m\n0,0.1\n1,0.2\n2,0.3\n").unwrap();
    let o = cgda(
        &[
            "generalize",
            "plain/clean_0.csv",
            "m.csv",
            "--columns",
            "0",
            "-o",
            "g.csv",
        ],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &["m.csv", "`x_m` is in m", "pass --units mm"],
        &dir.path().join("g.csv"),
    );
    run(&[
        "generalize",
        "plain/clean_0.csv",
        "m.csv",
        "--units",
        "mm",
        "--columns",
        "x_mm",
        "-o",
        "g.csv",
    ]);
}

/// Issue 31: `guide simulate --cover` beside the random guide, then one
/// library over both recordings (format 2, each primitive's recording
/// named); recordings of other joints or rates are refused naming the
/// file, exit 2, nothing written.
#[test]
fn covering_guidance_and_one_library_over_two_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    for (out, cover) in [("random.csv", false), ("cover.csv", true)] {
        let mut args = vec![
            "guide",
            "simulate",
            "--task",
            "teo-paint",
            "--seed",
            "3",
            "--duration",
            "20",
            "-o",
            out,
        ];
        if cover {
            args.push("--cover");
        }
        let o = cgda(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    assert_ne!(read("random.csv"), read("cover.csv"));
    let o = cgda(
        &["guide", "simulate", "--cover", "-o", "none.csv"],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &["--cover", "--task or --scene"],
        &dir.path().join("none.csv"),
    );
    // What the random guide's via-points take does not apply to covering
    // guidance: refused, not silently ignored.
    for extra in [["--range-deg", "30"], ["--center", "start"]] {
        let mut args = vec!["guide", "simulate", "--task", "teo-paint", "--cover"];
        args.extend(extra);
        args.extend(["-o", "none.csv"]);
        let o = cgda(&args, dir.path());
        assert_bad_input(&o, &["--cover", extra[0]], &dir.path().join("none.csv"));
    }
    let o = cgda(
        &[
            "primitives",
            "random.csv",
            "cover.csv",
            "--count",
            "20",
            "--reversible",
            "-o",
            "lib.json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("80 segments"), "{}", stdout(&o));
    let lib: serde_json::Value = serde_json::from_str(&read("lib.json")).unwrap();
    assert_eq!(lib["format"], 2);
    assert_eq!(
        lib["sources"],
        serde_json::json!(["random.csv", "cover.csv"])
    );
    let sources: Vec<u64> = lib["primitives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["source"].as_u64().unwrap())
        .collect();
    assert_eq!(sources.len(), 40);
    assert!(sources.contains(&0) && sources.contains(&1), "{sources:?}");
    // Another rate, other joints: refused by name.
    let csv = read("cover.csv");
    let mut slow = String::from(csv.lines().next().unwrap());
    slow.push('\n');
    for (i, line) in csv.lines().skip(1).step_by(2).enumerate() {
        let rest = line.split_once(',').unwrap().1;
        let _ = writeln!(
            slow,
            "{},{rest}",
            f64::from(u32::try_from(i).unwrap()) * 0.04
        );
    }
    write("slow.csv", &slow);
    write(
        "elbow.csv",
        &csv.lines().fold(String::new(), |mut out, l| {
            let cells: Vec<&str> = l.split(',').collect();
            let _ = writeln!(out, "{},{}", cells[0], cells[4]);
            out
        }),
    );
    let out = dir.path().join("merged.json");
    for (other, needles) in [
        (
            "slow.csv",
            &[
                "slow.csv: is sampled at 25 Hz",
                "random.csv at 50 Hz",
                "--rate",
            ][..],
        ),
        (
            "elbow.csv",
            &["elbow.csv: moves the joints FrontalRightElbow"][..],
        ),
    ] {
        let o = cgda(
            &[
                "primitives",
                "random.csv",
                other,
                "--count",
                "10",
                "-o",
                "merged.json",
            ],
            dir.path(),
        );
        assert_bad_input(&o, needles, &out);
    }
}
