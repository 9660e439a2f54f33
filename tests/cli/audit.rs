//! The examples of the reliability audit (issue 13), one case each: what
//! once panicked, aborted, hung or wrote nonsense now exits 2 with a
//! message naming the problem and writes nothing, or, where the input is
//! valid, exits 0 in time. Outputs, exit codes and threads: `outputs.rs`.

use std::path::Path;

use super::numeric_flags::run;
use super::pipeline_dir;

/// A two-joint URDF to break in one place per case.
const URDF: &str = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

const SCENE: &str = "format = 1\n[robot]\npreset = \"teo\"\n";
const WALL: &str = "[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.62]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nrows = 4\ncolumns = 4\ncell = 0.2\nradius = 0.12\n";
const REACH: &str = "[[features]]\nkind = \"position\"\n[[reach]]\nkind = \"circle\"\ncenter = [0.5, -0.35, 0.35]\nradius = 0.15\nnormal = [0.0, 0.0, 1.0]\npoints = 36\ntolerance = 0.005\n";

/// `text` with `from` replaced by `to`, which must be there.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` not in the text");
    text.replacen(from, to, 1)
}

/// The files every case may read, beside the pipeline's.
fn inputs(dir: &Path) {
    let nested = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<a>".repeat(20_000),
        "</a>".repeat(20_000)
    );
    let files = [
        ("t_only.csv", "t\n0\n1\n2\n".to_owned()),
        ("t1e300.csv", "t,x_mm\n0,1\n1e300,2\n".into()),
        ("t1e12.csv", "t,x_mm\n0,1\n1e12,2\n".into()),
        ("ref1e12.csv", "t,painted_pct\n0,0\n1e12,100\n".into()),
        (
            "metres.csv",
            "t,x_m,y_m,z_m\n0,0.5,-0.35,0.35\n1,0.5,-0.3,0.35\n".into(),
        ),
        ("bom.csv", "\u{feff}t,x_mm\n0,1\n1,2\n2,3\n".into()),
        (
            "huge.csv",
            "t,x_mm\n0,1e308\n1,-1e308\n2,1.7976931348623157e308\n".into(),
        ),
        ("q1e18.csv", "t,FrontalRightShoulder\n0,1e18\n".into()),
        (
            "inf_centre.toml",
            format!("{SCENE}{}", edit(WALL, "center = [0.6,", "center = [inf,")),
        ),
        (
            "inf_tool.toml",
            format!(
                "{}{WALL}",
                edit(SCENE, "\"teo\"\n", "\"teo\"\ntool = [0.0, inf, 0.0]\n")
            ),
        ),
        (
            "rows.toml",
            format!(
                "{SCENE}{}",
                edit(WALL, "rows = 4", "rows = 4611686018427387904")
            ),
        ),
        (
            "reach_points.toml",
            format!(
                "{SCENE}{}",
                edit(REACH, "points = 36", "points = 1000000000000")
            ),
        ),
        (
            "reach_nan.toml",
            format!("{SCENE}{}", edit(REACH, "center = [0.5,", "center = [nan,")),
        ),
        (
            "wall_nan.toml",
            format!("{SCENE}{}", edit(WALL, "center = [0.6,", "center = [nan,")),
        ),
        ("deep.urdf", nested),
        (
            "rpy_nan.urdf",
            edit(URDF, r#"rpy="0 0 0""#, r#"rpy="nan 0 0""#),
        ),
        (
            "rpy_inf.urdf",
            edit(URDF, r#"rpy="0 0 0""#, r#"rpy="0 inf 0""#),
        ),
        (
            "no_limit.urdf",
            edit(
                URDF,
                r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
                "",
            ),
        ),
        (
            "lower_nan.urdf",
            edit(URDF, r#"lower="-1""#, r#"lower="nan""#),
        ),
        (
            "lower_above.urdf",
            edit(URDF, r#"lower="-1" upper="1""#, r#"lower="2" upper="1""#),
        ),
        (
            "same_name.urdf",
            edit(URDF, r#"joint name="j2""#, r#"joint name="j1""#),
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
}

/// Each case: the arguments, and what the message must say.
type Case = (&'static [&'static str], &'static [&'static str]);

const SEARCH: &[&str] = &["search", "--library", "lib.json", "-q", "-o", "out.json"];

const REFUSED: &[Case] = &[
    // Panics (exit 101) once.
    (
        &["generalize", "t_only.csv", "-o", "out.csv"],
        &["t_only.csv", "no feature column"],
    ),
    (
        &[
            "generalize",
            "paint/paint_0.csv",
            "--columns",
            "",
            "-o",
            "out.csv",
        ],
        &["no feature column"],
    ),
    (
        &["generalize", "t1e300.csv", "-o", "out.csv"],
        &["--interval", "1e300 intervals", "at most 1000"],
    ),
    (
        &[
            "generalize",
            "paint/paint_0.csv",
            "--interval",
            "1e-300",
            "-o",
            "out.csv",
        ],
        &["--interval", "at most 1000"],
    ),
    (
        &[
            "generalize",
            "paint/paint_0.csv",
            "--samples",
            "18446744073709551615",
            "-o",
            "out.csv",
        ],
        &["--samples", "at most 1000000"],
    ),
    (
        &[
            "--task",
            "teo-paint",
            "--reference",
            "paint.csv",
            "--points",
            "18446744073709551615",
        ],
        &["--points", "at most 100000"],
    ),
    (
        &[
            "--task",
            "teo-paint",
            "--reference",
            "paint.csv",
            "--time-limit",
            "1e300",
        ],
        &["--time-limit", "1e300 s", "leave the option out"],
    ),
    (
        &["scene", "show", "inf_centre.toml", "-o", "out.svg"],
        &["inf_centre.toml", "center [inf"],
    ),
    (
        &["scene", "show", "inf_tool.toml", "-o", "out.svg"],
        &["tool point", "inf"],
    ),
    // Aborts (exit 134) from allocation once.
    (
        &["generalize", "t1e12.csv", "-o", "out.csv"],
        &["--interval", "at most 1000"],
    ),
    (
        &[
            "--scene",
            "teo-paint",
            "--epsilon",
            "0.1",
            "--depth",
            "2",
            "--reference",
            "ref1e12.csv",
        ],
        &["--points", "one per second", "at most 100000"],
    ),
    (
        &["guide", "simulate", "--duration", "1e9", "-o", "out.csv"],
        &["--duration", "50000000001 samples", "at most 1000000"],
    ),
    (
        &[
            "primitives",
            "guided.csv",
            "--xi",
            "1",
            "--rate",
            "1e12",
            "-o",
            "out.json",
        ],
        &["--rate", "at most 1000000"],
    ),
    (
        &["scene", "show", "rows.toml", "-o", "out.svg"],
        &["rows.toml", "at most 256 cells"],
    ),
    (
        &["scene", "check", "reach_points.toml"],
        &["reach[0]", "at most 3600"],
    ),
    (
        &["robot", "info", "--robot", "deep.urdf"],
        &["deep.urdf", "nested more than 64"],
    ),
    // Hangs once.
    (
        &["robot", "info", "--robot", "rpy_nan.urdf"],
        &["joint `j1` <origin> rpy", "finite"],
    ),
    (
        &["robot", "info", "--robot", "rpy_inf.urdf"],
        &["joint `j1` <origin> rpy", "finite"],
    ),
    // Silent nonsense with exit 0 once.
    (
        &["guide", "simulate", "--duration", "1e20", "-o", "out.csv"],
        &["--duration", "5e21 samples"],
    ),
    (
        &["robot", "info", "--robot", "no_limit.urdf"],
        &["joint `j1`", "needs `<limit"],
    ),
    (
        &["robot", "info", "--robot", "lower_nan.urdf"],
        &["joint `j1`", "NaN"],
    ),
    (
        &["robot", "info", "--robot", "lower_above.urdf"],
        &["lower 2 is above upper 1"],
    ),
    (
        &["robot", "info", "--robot", "same_name.urdf"],
        &["joint `j1` is defined twice"],
    ),
    (
        &["scene", "check", "reach_nan.toml"],
        &["reach[0]: center [NaN"],
    ),
    (
        &["scene", "check", "wall_nan.toml"],
        &["features[0]: center [NaN"],
    ),
    // Messages.
    (
        &[
            "execute",
            "--scene",
            "teo-pain",
            "--library",
            "lib.json",
            "--sequence",
            "0",
            "-o",
            "out.csv",
        ],
        &["teo-pain: no such file", "teo-clean, teo-paint"],
    ),
    (
        &["--task", "teo-clean", "--reference", "metres.csv"],
        &[
            "metres.csv",
            "`x_m` is in m",
            "`x_mm` (mm)",
            "pass --units mm",
        ],
    ),
];

#[test]
fn audited_bad_inputs_exit_2_naming_the_problem_and_write_nothing() {
    let dir = pipeline_dir();
    inputs(dir.path());
    for (args, needles) in REFUSED {
        // Search cases give only what differs.
        let all: Vec<String> = if args[0].starts_with("--") {
            SEARCH
                .iter()
                .chain(args.iter())
                .map(|a| (*a).to_owned())
                .collect()
        } else {
            args.iter().map(|a| (*a).to_owned()).collect()
        };
        let (code, stderr, _) = run(&all, dir.path());
        let line = all.join(" ");
        assert_eq!(code, Some(2), "cgda {line}: {stderr}");
        assert!(stderr.starts_with("error: "), "cgda {line}: {stderr}");
        assert!(!stderr.contains("panicked"), "cgda {line}: {stderr}");
        assert!(!stderr.contains("--columns"), "cgda {line}: {stderr}");
        for n in *needles {
            assert!(stderr.contains(n), "cgda {line}: `{n}` not in: {stderr}");
        }
        for out in ["out.csv", "out.json", "out.svg"] {
            assert!(!dir.path().join(out).exists(), "cgda {line} wrote {out}");
        }
    }
}

#[test]
fn audited_valid_inputs_finish_with_sane_output() {
    let dir = pipeline_dir();
    inputs(dir.path());
    let d = dir.path();
    let ok = |args: &[&str]| {
        let args: Vec<String> = args.iter().map(|a| (*a).to_owned()).collect();
        let (code, stderr, _) = run(&args, d);
        assert_eq!(code, Some(0), "cgda {}: {stderr}", args.join(" "));
    };
    // A joint value of 1e18 rad hung the orientation's extraction.
    ok(&["robot", "fk", "q1e18.csv", "-o", "fk.csv"]);
    let fk = std::fs::read_to_string(d.join("fk.csv")).unwrap();
    let row: Vec<f64> = fk
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let norm: f64 = row[4..8].iter().map(|q| q * q).sum();
    assert!(
        (norm - 1.0).abs() < 1e-12 && row[1..4].iter().all(|x| x.abs() < 2.0),
        "{fk}"
    );
    // Values near f64::MAX hung the plot's ticks.
    ok(&[
        "generalize",
        "huge.csv",
        "-o",
        "huge_g.csv",
        "--plot",
        "huge.svg",
    ]);
    let svg = std::fs::read_to_string(d.join("huge.svg")).unwrap();
    assert!(svg.trim_end().ends_with("</svg>"));
    // A UTF-8 byte-order mark was read as part of `t`.
    ok(&["generalize", "bom.csv", "-o", "bom_g.csv"]);
    let g = std::fs::read_to_string(d.join("bom_g.csv")).unwrap();
    assert!(g.starts_with("t,x_mm\n"), "{g}");
}
