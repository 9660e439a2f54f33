//! Round 3's reliability classes: caps before allocation and inputs that
//! are not what they claim. Each case: exit 2, the problem named, nothing
//! written.

use super::{assert_bad_input, cgda};

#[cfg(unix)]
#[test]
fn an_endless_device_as_a_scene_is_refused_at_the_size_cap() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["scene", "check", "/dev/zero"], dir.path());
    assert_bad_input(
        &o,
        &["/dev/zero", "holds more than 268435456 bytes"],
        &dir.path().join("nothing"),
    );
}

#[test]
fn a_demonstration_of_1e300_seconds_is_refused_before_allocation() {
    // Once "capacity overflow" (a panic); 1e6 s grew past 20 GB.
    let dir = tempfile::tempdir().unwrap();
    for durations in ["1e300,1e300", "1e6,1e6"] {
        let out = dir.path().join("demos");
        let o = cgda(
            &["demos", "clean", "--duration-s", durations, "-o", "demos"],
            dir.path(),
        );
        assert_bad_input(&o, &["circle duration", "<= 3600 seconds"], &out);
    }
}

#[test]
fn a_task_whose_demonstrations_last_1e300_seconds_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../../tasks/teo-clean.toml").replace(
        "radius = 0.15",
        "radius = 0.15\nduration_s = [1e300, 1e300]",
    );
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let out = dir.path().join("demos");
    let o = cgda(&["demos", "task", "t.toml", "-o", "demos"], dir.path());
    assert_bad_input(&o, &["<= 3600 seconds"], &out);
}

#[test]
fn scene_check_refuses_a_start_pose_inside_an_obstacle() {
    // Once exit 0 with a "PENETRATES" line only.
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../../scenes/teo-clean.toml").replace(
        "center = [0.5, -0.35, 0.125]\nsize = [0.5, 0.6, 0.25]",
        "center = [0.5, -0.35, 0.25]\nsize = [0.5, 0.6, 0.25]",
    );
    assert!(text.contains("0.35, 0.25]"), "the table's centre moved up");
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let o = cgda(&["scene", "check", "s.toml"], dir.path());
    assert_bad_input(
        &o,
        &[
            "the start pose puts the",
            "into `table`",
            "move the scene's initial configuration",
        ],
        &dir.path().join("nothing"),
    );
    let fine = cgda(&["scene", "check", "teo-clean"], dir.path());
    assert!(fine.status.success(), "{}", super::stderr(&fine));
}

#[test]
fn a_task_that_guides_no_joint_is_refused_naming_the_joints() {
    // Once a file of only `t` at exit 0.
    let dir = tempfile::tempdir().unwrap();
    let text =
        include_str!("../../tasks/teo-clean.toml").replace("[guide]\n", "[guide]\njoints = []\n");
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let out = dir.path().join("g.csv");
    let o = cgda(
        &["guide", "simulate", "--task", "t.toml", "-o", "g.csv"],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &["guided joints: needs at least one", "FrontalRightElbow"],
        &out,
    );
}

#[test]
fn scene_check_refuses_a_tool_point_1e300_m_away_and_a_negative_reach_tolerance() {
    // Both once exit 0: "max cost inf", and every target unreachable.
    let dir = tempfile::tempdir().unwrap();
    let clean = include_str!("../../scenes/teo-clean.toml");
    for (from, to, says) in [
        (
            "preset = \"teo\"\n",
            "preset = \"teo\"\ntool = [1e300, 0.0, 0.0]\n",
            "more than 100 m from the tip link",
        ),
        (
            "[[obstacles]]",
            "[[reach]]\nkind = \"point\"\npoint = [0.5, -0.35, 0.35]\ntolerance = -1.0\n\n[[obstacles]]",
            "tolerance -1 must be a positive distance",
        ),
    ] {
        let text = clean.replacen(from, to, 1);
        assert_ne!(text, clean, "{from}");
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let o = cgda(&["scene", "check", "s.toml"], dir.path());
        assert_bad_input(&o, &[says], &dir.path().join("nothing"));
    }
}

/// Runs `args` in `dir` and sends it SIGINT after `delay`; its exit code,
/// or `None` when the signal ended it before its handler was installed.
#[cfg(unix)]
fn interrupted(args: &[&str], dir: &std::path::Path, delay: std::time::Duration) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cgda"))
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    let _ = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    if let Some(code) = status.code() {
        return Some(code);
    }
    assert_eq!(status.signal(), Some(2), "ended by another signal");
    None
}

/// Every file under `dir`, recursively, relative names.
fn files_under(dir: &std::path::Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

/// Ctrl-C at 20 moments spread over each command's run: it exits 130
/// having written nothing, or 0 having written everything (the signal came
/// once the renames had begun, or after), and never leaves a temporary.
#[cfg(unix)]
#[test]
fn ctrl_c_at_any_moment_leaves_all_or_nothing_and_no_temporary() {
    use std::time::Duration;
    let dir = super::solution_dir();
    let d = dir.path();
    let before = files_under(d);
    let solution = ["--solution", "sol.json", "--library", "lib.json"];
    let commands: [(&str, Vec<&str>); 5] = [
        (
            "demos",
            vec!["demos", "clean", "--repetitions", "100", "-o"],
        ),
        ("retime", [&solution[..], &["-o"]].concat()),
        ("export", [&solution[..], &["--to", "mcap", "-o"]].concat()),
        (
            "export",
            [&solution[..], &["--to", "ros2-yaml", "-o"]].concat(),
        ),
        ("replay", [&solution[..], &["-o"]].concat()),
    ];
    let out = "out";
    let remove = |target: &std::path::Path| {
        if target.is_dir() {
            std::fs::remove_dir_all(target).unwrap();
        } else {
            std::fs::remove_file(target).unwrap();
        }
    };
    let mut outcomes = [0usize; 3]; // nothing (130), everything (0), killed early
    for (command, rest) in &commands {
        let mut args = vec![*command];
        args.extend(rest.iter().copied().filter(|a| a != command));
        args.push(out);
        // The moments are spread over the command's own run time, measured
        // here on this machine, not assumed.
        let start = std::time::Instant::now();
        let o = cgda(&args, d);
        let span = start.elapsed();
        assert!(o.status.success(), "{args:?}: {}", super::stderr(&o));
        remove(&d.join(out));
        for i in 0..20u32 {
            // Spread over the run, in a scrambled order.
            let delay = span * (i * 7 % 20) / 20 + Duration::from_micros(200);
            let code = interrupted(&args, d, delay);
            let now = files_under(d);
            let tmp: Vec<&String> = now
                .iter()
                .filter(|f| {
                    std::path::Path::new(f)
                        .extension()
                        .is_some_and(|e| e.eq_ignore_ascii_case("tmp"))
                })
                .collect();
            assert!(
                tmp.is_empty(),
                "{args:?} after {delay:?}: temporaries {tmp:?}"
            );
            let written: Vec<&String> = now.iter().filter(|f| !before.contains(f)).collect();
            match code {
                Some(130) | None => {
                    assert!(
                        written.is_empty(),
                        "{args:?} after {delay:?}: exit {code:?} wrote {written:?}"
                    );
                    outcomes[if code.is_some() { 0 } else { 2 }] += 1;
                }
                Some(0) => {
                    let wanted = if *command == "demos" { 100 } else { 1 };
                    assert_eq!(
                        written.len(),
                        wanted,
                        "{args:?} after {delay:?}: {written:?}"
                    );
                    outcomes[1] += 1;
                    remove(&d.join(out));
                }
                other => panic!("{args:?} after {delay:?}: exit {other:?}"),
            }
        }
    }
    println!("exits 130, exits 0, killed before the handler: {outcomes:?}");
    // The moments must catch the commands mid-run, not only before or after.
    assert!(
        outcomes[0] >= 1,
        "exits 130, 0, killed before the handler: {outcomes:?}"
    );
}

/// Outputs that are files named inside the inputs (each once exit 0, the
/// input lost): refused with exit 2, the file unchanged.
#[test]
fn an_output_may_not_be_a_file_an_input_names() {
    let dir = super::pipeline_dir();
    let d = dir.path();
    // A task naming its own scene file, whose robot is a URDF beside it.
    std::fs::copy(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ur5.urdf"),
        d.join("ur5.urdf"),
    )
    .unwrap();
    let scene = "format = 1\nname = \"ur5\"\n[robot]\nmodel = \"ur5.urdf\"\ntip = \"tool0\"\n\
                 [initial_deg]\nshoulder_lift_joint = -60.0\nelbow_joint = 60.0\n\
                 [[features]]\nkind = \"position\"\n\
                 [collision]\nbody = \"radii\"\n";
    std::fs::write(d.join("scene.toml"), scene).unwrap();
    std::fs::write(d.join("ur5-scene.toml"), scene).unwrap();
    let paint = include_str!("../../tasks/teo-paint.toml");
    std::fs::write(
        d.join("t.toml"),
        paint.replace("scene = \"teo-paint\"", "scene = \"scene.toml\""),
    )
    .unwrap();
    std::fs::write(d.join("paint.toml"), paint).unwrap();
    // A paint task naming its scene file (TEO's, so a TEO library binds).
    std::fs::write(
        d.join("tp-scene.toml"),
        include_str!("../../scenes/teo-paint.toml"),
    )
    .unwrap();
    std::fs::write(
        d.join("tp.toml"),
        paint.replace("scene = \"teo-paint\"", "scene = \"tp-scene.toml\""),
    )
    .unwrap();
    let o = cgda(
        &[
            "search",
            "--task",
            "paint.toml",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-o",
            "sol.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", super::stderr(&o));
    let solution = ["--solution", "sol.json", "--library", "lib.json"];
    for (args, victim) in [
        (
            vec!["guide", "simulate", "--task", "t.toml", "-o", "scene.toml"],
            "scene.toml",
        ),
        (
            vec![
                "guide",
                "advise",
                "--task",
                "tp.toml",
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "-o",
                "tp-scene.toml",
            ],
            "tp-scene.toml",
        ),
        (
            vec!["scene", "show", "ur5-scene.toml", "-o", "ur5.urdf"],
            "ur5.urdf",
        ),
        (
            [&["retime"], &solution[..], &["-o", "paint.toml"]].concat(),
            "paint.toml",
        ),
        (
            [&["replay"], &solution[..], &["-o", "paint.toml"]].concat(),
            "paint.toml",
        ),
        (
            [
                &["export"],
                &solution[..],
                &["--to", "csv", "-o", "paint.toml"],
            ]
            .concat(),
            "paint.toml",
        ),
    ] {
        let before = std::fs::read(d.join(victim)).unwrap();
        let o = cgda(&args, d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", super::stderr(&o));
        assert!(
            super::stderr(&o).contains(&format!("{victim} ("))
                && super::stderr(&o).contains("an input"),
            "{args:?}: {}",
            super::stderr(&o)
        );
        assert_eq!(
            std::fs::read(d.join(victim)).unwrap(),
            before,
            "{args:?} changed {victim}"
        );
    }
}

/// Values outside what a message format or a trajectory can hold (both
/// once exit 0: one row, and a `sec` outside int32).
#[test]
fn export_refuses_a_rate_of_one_row_and_a_tolerance_outside_int32() {
    let dir = super::solution_dir();
    let d = dir.path();
    let solution = [
        "--solution",
        "sol.json",
        "--library",
        "lib.json",
        "-o",
        "out",
    ];
    for (extra, says) in [
        (
            vec!["--to", "csv", "--rate", "5e-324"],
            "a timed trajectory needs its start and its end",
        ),
        (
            vec!["--to", "ros2-yaml", "--goal-time-tolerance", "1e300"],
            "whose sec is an int32 (at most 2147483647 s)",
        ),
    ] {
        let args = [&["export"], &solution[..], &extra[..]].concat();
        let o = cgda(&args, d);
        assert_bad_input(&o, &[says], &d.join("out"));
    }
}

/// A two-joint arm whose upper link's collision is a mesh (`arm.obj`), and
/// a scene of it (`arm.toml`), in `dir`.
pub(super) fn arm_with_a_mesh(dir: &std::path::Path) {
    let limit = "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>";
    let urdf = format!(
        "<robot name=\"arm\">\n\
         <link name=\"base\"/>\n\
         <link name=\"upper\"><collision><geometry><mesh filename=\"arm.obj\"/></geometry></collision></link>\n\
         <link name=\"tip\"/>\n\
         <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"upper\"/>\
         <axis xyz=\"0 0 1\"/>{limit}</joint>\n\
         <joint name=\"j2\" type=\"revolute\"><parent link=\"upper\"/><child link=\"tip\"/>\
         <origin xyz=\"0.3 0 0\"/><axis xyz=\"0 0 1\"/>{limit}</joint>\n\
         </robot>\n"
    );
    std::fs::write(dir.join("arm.urdf"), urdf).unwrap();
    std::fs::write(
        dir.join("arm.obj"),
        "v 0 0 0\nv 0.3 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("arm.toml"),
        "format = 1\n[robot]\nmodel = \"arm.urdf\"\ntip = \"tip\"\n[[features]]\nkind = \"position\"\n",
    )
    .unwrap();
}

/// The meshes a scene's URDF names are read (the body is fitted to them):
/// inputs too, so no output may overwrite them.
#[test]
fn an_output_may_not_be_a_mesh_the_scenes_urdf_names() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    arm_with_a_mesh(d);
    let fine = cgda(&["scene", "check", "arm.toml"], d);
    assert!(fine.status.success(), "{}", super::stderr(&fine));
    assert!(
        super::stdout(&fine).contains("1 capsules fitted to arm.urdf's <collision> geometry"),
        "the body comes from the mesh: {}",
        super::stdout(&fine)
    );
    let mesh = std::fs::read(d.join("arm.obj")).unwrap();
    let o = cgda(&["scene", "show", "arm.toml", "-o", "arm.obj"], d);
    assert_eq!(o.status.code(), Some(2), "{}", super::stderr(&o));
    assert!(
        super::stderr(&o).contains("arm.obj (") && super::stderr(&o).contains("an input"),
        "{}",
        super::stderr(&o)
    );
    assert_eq!(std::fs::read(d.join("arm.obj")).unwrap(), mesh);
}

#[test]
fn a_task_of_too_many_samples_is_refused_naming_the_task_file() {
    // 1000 one-hour repetitions: each within its own cap, 108 M samples in
    // all; the message once said "circle repetitions × duration".
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../../tasks/teo-clean.toml")
        .replace(
            "radius = 0.15",
            "radius = 0.15\nduration_s = [3000.0, 3600.0]",
        )
        .replacen("repetitions = ", "repetitions = 1000 #", 1);
    assert!(text.contains("repetitions = 1000 #"), "{text}");
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    for args in [
        vec!["demos", "task", "t.toml", "-o", "demos"],
        vec!["guide", "simulate", "--task", "t.toml", "-o", "demos"],
    ] {
        let o = cgda(&args, dir.path());
        assert_bad_input(
            &o,
            &[
                "t.toml: [demonstrations] repetitions × duration_s",
                "1000 repetitions of up to 3600 s",
                "at most 10000000 in all",
            ],
            &dir.path().join("demos"),
        );
    }
}

/// A results file holds only whole rows, each run once: every line ends
/// with its line break and has the header's cells.
fn whole_rows(text: &str) -> Result<usize, String> {
    if text.is_empty() {
        return Ok(0);
    }
    if !text.ends_with('\n') {
        return Err("a partial last row".into());
    }
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let width = header.split(',').count();
    let mut runs = std::collections::BTreeSet::new();
    for line in lines {
        if line.split(',').count() != width {
            return Err(format!("a ragged row: {line}"));
        }
        if !runs.insert(line.split(',').next().unwrap_or_default().to_owned()) {
            return Err(format!("a run twice: {line}"));
        }
    }
    Ok(runs.len())
}

/// Ctrl-C at 24 moments spread over a sweep's run, each resuming the
/// last: exit 130 (or 0 once done), never a temporary or a lock left, the
/// output untouched or holding only whole rows; resumed to the end, the
/// file one uninterrupted run writes.
#[cfg(unix)]
#[test]
fn ctrl_c_at_any_moment_of_a_sweep_leaves_whole_rows_and_no_temporary() {
    use std::time::Duration;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("grid.toml"),
        "format = 1\n[guided]\nseeds = \"1..4\"\n[primitives]\ntau_s = [0.5]\ncounts = [6, 8]\n\
         [search]\nengines = [\"incremental\"]\n[[tasks]]\ntask = \"teo-paint\"\ndepths = [2]\n\
         [[tasks]]\ntask = \"teo-clean\"\ndepths = [2]\n",
    )
    .unwrap();
    let args = ["sweep", "grid.toml", "-o", "r.csv", "--threads", "1"];
    let start = std::time::Instant::now();
    let o = cgda(&args, d);
    let span = start.elapsed();
    assert!(o.status.success(), "{}", super::stderr(&o));
    let untimed = |text: &str| -> Vec<String> {
        text.lines()
            .map(|l| l.rsplitn(3, ',').nth(2).unwrap_or_default().to_owned())
            .collect()
    };
    let single = untimed(&std::fs::read_to_string(d.join("r.csv")).unwrap());
    std::fs::remove_file(d.join("r.csv")).unwrap();
    // The moments: a fixed pseudo-random draw over the run's span.
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut outcomes = [0usize; 3]; // 130, 0, killed before the handler
    for _ in 0..24 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let delay = span.mul_f64((state % 1000) as f64 / 1000.0) + Duration::from_micros(200);
        let before = std::fs::read(d.join("r.csv")).ok();
        let code = interrupted(&args, d, delay);
        let now = files_under(d);
        assert!(
            now.iter().all(|f| f == "grid.toml" || f == "r.csv"),
            "after {delay:?}: {now:?}"
        );
        let after = std::fs::read(d.join("r.csv")).ok();
        if after != before {
            let text = String::from_utf8(after.unwrap_or_default()).unwrap();
            whole_rows(&text).unwrap_or_else(|e| panic!("after {delay:?}: {e}"));
        }
        match code {
            Some(130) => outcomes[0] += 1,
            Some(0) => {
                outcomes[1] += 1;
                std::fs::remove_file(d.join("r.csv")).unwrap();
            }
            None => outcomes[2] += 1,
            other => panic!("after {delay:?}: exit {other:?}"),
        }
    }
    println!("sweep: exits 130, exits 0, killed before the handler: {outcomes:?}");
    assert!(outcomes[0] >= 1, "{outcomes:?}");
    let o = cgda(&args, d);
    assert!(o.status.success(), "{}", super::stderr(&o));
    let resumed = untimed(&std::fs::read_to_string(d.join("r.csv")).unwrap());
    assert_eq!(resumed, single, "resumed = one run");
}
