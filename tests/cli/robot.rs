//! `cgda robot info|fk` and URDF loading.

use super::*;

#[test]
fn robot_info_lists_teo_joints_with_limits() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["robot", "info"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for name in [
        "FrontalRightShoulder",
        "FrontalRightElbow",
        "FrontalRightWrist",
        "-99.6000",
        "30.0 deg/s",
    ] {
        assert!(out.contains(name), "{name} missing:\n{out}");
    }
}

#[test]
fn robot_info_reads_a_urdf_with_transmissions_and_missing_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ur5.urdf");
    let o = cgda(
        &[
            "robot",
            "info",
            "--robot",
            urdf.to_str().unwrap(),
            "--tip",
            "tool0",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("shoulder_pan_joint"));
    assert!(stdout(&o).contains("6 moving joints"));
}

#[test]
fn robot_fk_writes_poses_with_time() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.csv"),
        "t,FrontalRightShoulder,FrontalRightElbow\n0,0,0\n0.02,-0.5,-1.0\n",
    )
    .unwrap();
    let o = cgda(&["robot", "fk", "q.csv", "-o", "poses.csv"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("poses.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,qx,qy,qz,qw"));
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // Arm hanging down: hand at (0, -0.338, 0), identity orientation.
    assert!(
        (first[2] + 0.338).abs() < 1e-12 && first[3].abs() < 1e-12,
        "{first:?}"
    );
    assert!((first[7] - 1.0).abs() < 1e-12);
    assert_eq!(lines.count(), 1);
}

#[test]
fn robot_fk_without_time_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.csv"),
        "FrontalRightElbow\n0.1\n0.2\n0.3\n",
    )
    .unwrap();
    let o = cgda(
        &["robot", "fk", "q.csv", "-o", "p.csv", "--tool", "0,0,-0.2"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert!(text.starts_with("x,y,z,qx,qy,qz,qw\n"));
    assert_eq!(text.lines().count(), 4);
}

#[test]
fn robot_fk_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let cases: &[(&str, &[&str])] = &[
        ("", &["empty"]),
        ("t,FrontalRightElbow\n", &["only a header"]),
        ("t,FrontalRightElbow\n0,1\n1,2,3\n", &["line 3", "3 fields"]),
        (
            "t,FrontalRightElbow\n0,abc\n",
            &["line 2", "`abc` is not a number"],
        ),
        ("t,FrontalRightElbow\n0,NaN\n", &["line 2", "not finite"]),
        (
            "t,FrontalRightElbow\n0,0\n0,1\n",
            &["line 3", "strictly increasing"],
        ),
        (
            "t,FrontalRightElbow,FrontalRightElbow\n0,0,0\n",
            &["more than once"],
        ),
        ("t,Elbow\n0,0\n", &["no joint `Elbow`", "FrontalRightElbow"]),
    ];
    for (text, needles) in cases {
        std::fs::write(dir.path().join("in.csv"), text).unwrap();
        let o = cgda(&["robot", "fk", "in.csv", "-o", "out.csv"], dir.path());
        assert_bad_input(&o, needles, &out);
        assert!(
            stderr(&o).contains("in.csv"),
            "file not named: {}",
            stderr(&o)
        );
    }
}

#[test]
fn bad_urdf_and_links_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.urdf"),
        "<robot name=\"x\"><link name=\"a\">",
    )
    .unwrap();
    let o = cgda(&["robot", "info", "--robot", "bad.urdf"], dir.path());
    assert_bad_input(
        &o,
        &["bad.urdf", "not a valid URDF"],
        &dir.path().join("none"),
    );
    let o = cgda(&["robot", "info", "--tip", "nowhere"], dir.path());
    assert_bad_input(&o, &["no link `nowhere`"], &dir.path().join("none"));
    let o = cgda(&["robot", "info", "--robot", "missing.urdf"], dir.path());
    assert_bad_input(&o, &["missing.urdf"], &dir.path().join("none"));
    let o = cgda(&["robot", "info", "--tool", "1,2"], dir.path());
    assert_bad_input(&o, &["x,y,z"], &dir.path().join("none"));
}
