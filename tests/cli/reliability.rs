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
