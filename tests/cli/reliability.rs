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
        "center = [0.5, -0.35, 0.15]\nsize = [0.5, 0.6, 0.3]",
        "center = [0.5, -0.35, 0.25]\nsize = [0.5, 0.6, 0.3]",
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
