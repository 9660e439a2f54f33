//! Every numeric flag of every command, given special and random values:
//! the binary exits 0 or 2 (never a panic's 101, an abort's 134 or a
//! signal), says what is wrong when it refuses, and finishes in seconds.

use std::fs::File;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::pipeline_dir;

/// How a flag's value is written.
#[derive(Clone, Copy)]
enum Kind {
    /// The value itself.
    Number,
    /// A point `x,y,z`: the value as `x`.
    Point,
}

/// A command with everything it needs but the flag under test.
struct Case {
    base: &'static [&'static str],
    flag: &'static str,
    kind: Kind,
}

const fn case(base: &'static [&'static str], flag: &'static str) -> Case {
    Case {
        base,
        flag,
        kind: Kind::Number,
    }
}

const GENERALIZE: &[&str] = &[
    "generalize",
    "paint/paint_0.csv",
    "paint/paint_1.csv",
    "-o",
    "g.csv",
];
const PRIMITIVES: &[&str] = &["primitives", "guided.csv", "--xi", "1", "-o", "p.json"];
const GUIDE: &[&str] = &["guide", "simulate", "--duration", "5", "-o", "s.csv"];
const DEMOS: [&[&str]; 3] = [
    &["demos", "clean", "-o", "dc"],
    &["demos", "paint", "-o", "dp"],
    &["demos", "task", "teo-clean", "-o", "dt"],
];
/// A node budget that keeps every accepted depth quick.
const SEARCH: &[&str] = &[
    "search",
    "--task",
    "teo-paint",
    "--library",
    "lib.json",
    "--reference",
    "paint.csv",
    "-q",
    "--max-nodes",
    "100000",
    "-o",
    "sol.json",
];

/// Re-timing the solution the test's setup writes.
const RETIME: &[&str] = &[
    "retime",
    "--solution",
    "base.json",
    "--library",
    "lib.json",
    "-o",
    "r.csv",
];

/// Exporting the solution the test's setup writes.
const EXPORT: &[&str] = &[
    "export",
    "--solution",
    "base.json",
    "--library",
    "lib.json",
    "--to",
    "ros2-yaml",
    "-o",
    "e.yaml",
];

/// Replaying the solution the test's setup writes.
const REPLAY: &[&str] = &[
    "replay",
    "--solution",
    "base.json",
    "--library",
    "lib.json",
    "-o",
    "r.html",
];

/// Every numeric flag of every command (`demo` and `scene check` have
/// none); `every_numeric_flag_is_covered` checks the list against clap.
fn cases() -> Vec<Case> {
    let point = |base, flag| Case {
        base,
        flag,
        kind: Kind::Point,
    };
    let mut cases = vec![
        case(GENERALIZE, "--interval"),
        case(GENERALIZE, "--samples"),
        case(PRIMITIVES, "--tau"),
        case(PRIMITIVES, "--rate"),
        case(&["primitives", "guided.csv", "-o", "p.json"], "--xi"),
        case(&["primitives", "guided.csv", "-o", "p.json"], "--count"),
        case(&["primitives", "guided.csv", "--sweep"], "--steps"),
        point(PRIMITIVES, "--tool"),
        case(&["guide", "simulate", "-o", "s.csv"], "--duration"),
        case(GUIDE, "--rate"),
        case(GUIDE, "--seed"),
        case(GUIDE, "--range-deg"),
        case(GUIDE, "--speed-fraction"),
        case(GUIDE, "--max-speed-deg"),
        point(GUIDE, "--tool"),
        point(&["robot", "info"], "--tool"),
        point(&["robot", "fk", "q.csv", "-o", "fk.csv"], "--tool"),
        case(SEARCH, "--points"),
        case(SEARCH, "--epsilon"),
        case(SEARCH, "--depth"),
        case(SEARCH, "--threads"),
        case(SEARCH, "--time-limit"),
        case(&SEARCH[..8], "--max-nodes"),
        case(SEARCH, "--rate"),
        case(SEARCH, "--acceleration"),
        case(SEARCH, "--velocity"),
        case(RETIME, "--rate"),
        case(RETIME, "--acceleration"),
        case(RETIME, "--velocity"),
        case(SEARCH, "--candidates"),
        case(SEARCH, "--width"),
        case(SEARCH, "--corridor"),
        case(EXPORT, "--rate"),
        case(EXPORT, "--acceleration"),
        case(EXPORT, "--velocity"),
        case(EXPORT, "--every"),
        case(EXPORT, "--goal-tolerance"),
        case(EXPORT, "--goal-time-tolerance"),
        case(REPLAY, "--rate"),
        case(REPLAY, "--acceleration"),
        case(REPLAY, "--velocity"),
        case(REPLAY, "--fps"),
        case(REPLAY, "--state-at"),
        case(
            &["execute", "--scene", "teo-paint", "--library", "lib.json"],
            "--sequence",
        ),
        case(
            &[
                "scene",
                "show",
                "teo-paint",
                "--library",
                "lib.json",
                "-o",
                "v.svg",
            ],
            "--sequence",
        ),
    ];
    for base in DEMOS {
        for flag in ["--repetitions", "--seed", "--noise-mm"] {
            cases.push(case(base, flag));
        }
    }
    cases.push(case(RECOGNIZE, "--samples"));
    cases.push(case(RECOGNIZE, "--window"));
    cases.push(case(
        &["recognize", "--leave-one-out", "paint"],
        "--interval",
    ));
    cases.push(case(SEARCH, "--late-tolerance"));
    cases
}

const RECOGNIZE: &[&str] = &[
    "recognize",
    "paint/paint_0.csv",
    "--action",
    "paint=paint.csv",
];

/// Values every flag gets: zero, negatives, NaN, infinities, the huge and
/// the tiny, u64::MAX and one past it, a fraction.
const SPECIAL: &[&str] = &[
    "0",
    "-1",
    "-0.5",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "18446744073709551615",
    "18446744073709551616",
    "1.5",
];

/// Random values per flag, beside the special ones.
const RANDOM: usize = 3;

/// Longest a run may take before it counts as a hang. This guards against
/// runs that never end, not a speed target: the slowest run takes about
/// 6 s alone, and a loaded CI machine once took it past an earlier 10 s.
const LIMIT: Duration = Duration::from_mins(1);

/// SplitMix64: a fixed seed, so every run of the test tries the same values.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A whole number below 200, or a number of either sign between 1e-3
    /// and 1e3, uniform in its logarithm.
    fn value(&mut self) -> String {
        if self.next().is_multiple_of(2) {
            (self.next() % 200).to_string()
        } else {
            let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
            let sign = if self.next().is_multiple_of(4) {
                "-"
            } else {
                ""
            };
            format!("{sign}{}", 10f64.powf(6.0 * u - 3.0))
        }
    }
}

/// Runs the binary in `dir`, killed after [`LIMIT`]: its exit code (`None`
/// for a signal or a kill), stderr, and the time taken.
pub(super) fn run(args: &[String], dir: &Path) -> (Option<i32>, String, Duration) {
    let (out, err) = (dir.join("run.stdout"), dir.join("run.stderr"));
    let began = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_cgda"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(File::create(&out).unwrap())
        .stderr(File::create(&err).unwrap())
        .spawn()
        .expect("cgda runs");
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if began.elapsed() > LIMIT {
            child.kill().unwrap();
            child.wait().unwrap();
            break None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let elapsed = began.elapsed();
    let stderr = std::fs::read_to_string(&err).unwrap_or_default();
    (status.and_then(|s| s.code()), stderr, elapsed)
}

#[test]
fn every_numeric_flag_exits_0_or_2_quickly_for_any_value() {
    let dir = pipeline_dir();
    std::fs::write(
        dir.path().join("q.csv"),
        "t,FrontalRightShoulder,FrontalRightElbow\n0,0.1,-0.5\n1,0.2,-0.6\n",
    )
    .unwrap();
    let setup: Vec<String> = SEARCH[..8]
        .iter()
        .map(|a| (*a).to_owned())
        .chain(["-o".to_owned(), "base.json".to_owned()])
        .collect();
    assert_eq!(run(&setup, dir.path()).0, Some(0), "the setup's search");
    let mut rng = Rng(13);
    let mut failures = Vec::new();
    let (mut runs, mut refused, mut slowest) = (0, 0, (Duration::ZERO, String::new()));
    let began = Instant::now();
    for case in cases() {
        let randoms: Vec<String> = (0..RANDOM).map(|_| rng.value()).collect();
        for value in SPECIAL.iter().map(|v| (*v).to_owned()).chain(randoms) {
            let value = match case.kind {
                Kind::Number => value,
                Kind::Point => format!("{value},0,0"),
            };
            let mut args: Vec<String> = case.base.iter().map(|a| (*a).to_owned()).collect();
            args.push(case.flag.to_owned());
            args.push(value);
            let (code, stderr, took) = run(&args, dir.path());
            runs += 1;
            if took > slowest.0 {
                slowest = (took, args.join(" "));
            }
            let verdict = match code {
                Some(0) => None,
                Some(2) if stderr.starts_with("error: ") && !stderr.contains("panicked") => {
                    refused += 1;
                    None
                }
                Some(2) => Some("exit 2 without an error message".to_owned()),
                Some(c) => Some(format!("exit {c}")),
                None if took > LIMIT => Some(format!("still running after {LIMIT:?}")),
                None => Some("killed by a signal".to_owned()),
            };
            if let Some(why) = verdict {
                failures.push(format!("cgda {}: {why}\n{stderr}", args.join(" ")));
            }
        }
    }
    eprintln!(
        "{runs} runs ({refused} refused) in {:.1} s; slowest {:.2} s: cgda {}",
        began.elapsed().as_secs_f64(),
        slowest.0.as_secs_f64(),
        slowest.1
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every long flag of every subcommand that takes a number is in
/// [`cases`], so a new numeric flag cannot be missed.
#[test]
fn every_numeric_flag_is_covered() {
    let help = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_cgda"))
            .args(args)
            .arg("--help")
            .output()
            .unwrap();
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let covered: Vec<(String, &str)> = cases()
        .iter()
        .map(|c| {
            let words = c
                .base
                .iter()
                .take_while(|a| !a.contains('.') && !a.starts_with('-'));
            let command: Vec<&str> = words
                .copied()
                .filter(|w| *w != "teo-paint" && *w != "teo-clean")
                .collect();
            (command.join(" "), c.flag)
        })
        .collect();
    // Options whose value is a number, a point or a list of ids.
    let numeric = [
        "<INTERVAL>",
        "<SAMPLES>",
        "<TAU>",
        "<XI>",
        "<COUNT>",
        "<STEPS>",
        "<RATE>",
        "<TOOL>",
        "<DURATION>",
        "<SEED>",
        "<POINTS>",
        "<EPSILON>",
        "<DEPTH>",
        "<THREADS>",
        "<MAX_NODES>",
        "<TIME_LIMIT>",
        "<SEQUENCE>",
        "<REPETITIONS>",
        "<NOISE_MM>",
        "<HZ>",
        "<DEG_PER_S2>",
        "<DEG_PER_S>",
        "<CANDIDATES>",
        "<WIDTH>",
        "<N>",
        "<DEG>",
        "<S>",
        "<FPS>",
        "<SECONDS>",
        "<FRACTION>",
    ];
    let commands = [
        "generalize",
        "primitives",
        "guide simulate",
        "robot info",
        "robot fk",
        "search",
        "retime",
        "export",
        "replay",
        "execute",
        "scene show",
        "scene check",
        "demos clean",
        "demos paint",
        "demos task",
        "demo",
        "recognize",
    ];
    for command in commands {
        let text = help(&command.split(' ').collect::<Vec<_>>());
        for line in text.lines() {
            // An option's own line starts with its flags (not `Usage:`).
            let line = line.trim_start();
            if !line.starts_with('-') {
                continue;
            }
            let Some(flag) = line.split([' ', ',']).find(|w| w.starts_with("--")) else {
                continue;
            };
            if numeric.iter().any(|n| line.contains(n)) {
                assert!(
                    covered.iter().any(|(c, f)| c == command && *f == flag),
                    "`cgda {command} {flag}` takes a number but is not in cases()"
                );
            }
        }
    }
}
