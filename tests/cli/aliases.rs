//! Random command lines over the subcommands with their outputs aliased to
//! files they read (named on the line, or named inside another input, or
//! spelled another way: `./f`, `sub/../f`, a symbolic link): every line
//! whose output is one of its inputs is refused with exit 2 and no file
//! changed; any other runs, or is refused, without changing any file but
//! its outputs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;

use super::{cgda, stderr};

/// The folder every case runs in, built once: the pipeline's files, a task
/// naming its own scene file, a solution recording that task, an arm scene
/// whose URDF names a mesh, a one-run grid over the task and the guided
/// file, and its results.
fn fixture() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = super::pipeline_dir();
        let d = dir.path();
        let run = |args: &[&str]| {
            let o = cgda(args, d);
            assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        };
        let paint = include_str!("../../tasks/teo-paint.toml");
        std::fs::write(
            d.join("t.toml"),
            paint.replace("scene = \"teo-paint\"", "scene = \"s.toml\""),
        )
        .unwrap();
        std::fs::write(
            d.join("s.toml"),
            include_str!("../../scenes/teo-paint.toml"),
        )
        .unwrap();
        super::reliability::arm_with_a_mesh(d);
        std::fs::write(
            d.join("g.toml"),
            "format = 1\n[guided]\nfiles = [\"guided.csv\"]\n\
             [primitives]\ntau_s = [0.5]\ncounts = [6]\n\
             [search]\nengines = [\"incremental\"]\n\
             [[tasks]]\ntask = \"t.toml\"\ndepths = [2]\n",
        )
        .unwrap();
        run(&[
            "search",
            "--task",
            "t.toml",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-o",
            "sol.json",
        ]);
        run(&["sweep", "g.toml", "-o", "r.csv"]);
        std::fs::create_dir(d.join("sub")).unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink("s.toml", d.join("link.toml")).unwrap();
        dir
    })
    .path()
}

/// The command lines: the arguments before the outputs, the output flags,
/// and every file the line reads, named inside its inputs too.
const LINES: &[(&[&str], &[&str], &[&str])] = &[
    (
        &["guide", "simulate", "--task", "t.toml"],
        &["-o"],
        &["t.toml", "s.toml"],
    ),
    (
        &["scene", "show", "arm.toml"],
        &["-o"],
        &["arm.toml", "arm.urdf", "arm.obj"],
    ),
    (
        &["primitives", "guided.csv", "--count", "6"],
        &["-o"],
        &["guided.csv"],
    ),
    (
        &["retime", "--solution", "sol.json", "--library", "lib.json"],
        &["-o"],
        &["sol.json", "lib.json", "t.toml", "s.toml"],
    ),
    (
        &[
            "export",
            "--solution",
            "sol.json",
            "--library",
            "lib.json",
            "--to",
            "csv",
        ],
        &["-o"],
        &["sol.json", "lib.json", "t.toml", "s.toml"],
    ),
    (
        &["replay", "--solution", "sol.json", "--library", "lib.json"],
        &["-o"],
        &["sol.json", "lib.json", "t.toml", "s.toml"],
    ),
    (
        &["sweep", "g.toml"],
        &["-o", "--plot"],
        &["g.toml", "t.toml", "s.toml", "guided.csv"],
    ),
    (&["sweep", "merge", "r.csv"], &["-o", "--plot"], &["r.csv"]),
    (&["demos", "task", "t.toml"], &["-o"], &["t.toml", "s.toml"]),
    (
        &[
            "search",
            "--task",
            "t.toml",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
        ],
        &["-o"],
        &["t.toml", "s.toml", "lib.json", "paint.csv"],
    ),
];

/// The files an output may be aliased to.
const FILES: &[&str] = &[
    "t.toml",
    "s.toml",
    "arm.toml",
    "arm.urdf",
    "arm.obj",
    "guided.csv",
    "lib.json",
    "sol.json",
    "paint.csv",
    "g.toml",
    "r.csv",
];

/// An output path and the fixture file it names (`None` for a new one).
fn spelling(file: usize, form: usize) -> (String, Option<&'static str>) {
    match FILES.get(file) {
        Some(&f) => match form {
            0 => (f.to_owned(), Some(f)),
            1 => (format!("./{f}"), Some(f)),
            2 => (format!("sub/../{f}"), Some(f)),
            // Unix only: elsewhere the link is not made and the name is new.
            _ if cfg!(unix) => ("link.toml".to_owned(), Some("s.toml")),
            _ => ("link.toml".to_owned(), None),
        },
        None => (format!("{}new{form}.out", ["", "sub/"][form % 2]), None),
    }
}

/// Every plain file under `dir` and its bytes (links are not followed).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let kind = std::fs::symlink_metadata(&p).unwrap().file_type();
            if kind.is_dir() {
                stack.push(p);
            } else if kind.is_file() {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_owned(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

/// Puts the fixture back as `pristine` after a case.
fn restore(dir: &Path, pristine: &BTreeMap<PathBuf, Vec<u8>>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        let name = p.strip_prefix(dir).unwrap().to_owned();
        let kind = std::fs::symlink_metadata(&p).unwrap().file_type();
        if kind.is_dir() && !pristine.keys().any(|k| k.starts_with(&name)) {
            if name != Path::new("sub") {
                std::fs::remove_dir_all(&p).unwrap();
            }
        } else if kind.is_file() && !pristine.contains_key(&name) && name != Path::new("link.toml")
        {
            std::fs::remove_file(&p).unwrap();
        }
    }
    for entry in std::fs::read_dir(dir.join("sub")).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            std::fs::remove_dir_all(&p).unwrap();
        } else {
            std::fs::remove_file(&p).unwrap();
        }
    }
    for (name, bytes) in pristine {
        if std::fs::read(dir.join(name)).ok().as_ref() != Some(bytes) {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
    }
    #[cfg(unix)]
    {
        let link = dir.join("link.toml");
        if !std::fs::symlink_metadata(&link).is_ok_and(|m| m.file_type().is_symlink()) {
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink("s.toml", &link).unwrap();
        }
    }
}

proptest! {
    // Each case runs the binary once (up to a second for a search or a
    // sweep): a few dozen keep the suite quick; PROPTEST_CASES asks for
    // more.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn an_output_aliased_to_an_input_is_refused_and_nothing_else_changes(
        line in 0..LINES.len(),
        outputs in proptest::collection::vec((0..FILES.len() + 2, 0..4usize), 2),
    ) {
        static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let _one_at_a_time = LOCK.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let d = fixture();
        let (before_args, flags, reads) = LINES[line];
        let mut args: Vec<String> = before_args.iter().map(|a| (*a).to_owned()).collect();
        let mut named = Vec::new();
        for (flag, &(file, form)) in flags.iter().zip(&outputs) {
            let (path, target) = spelling(file, form);
            args.extend([(*flag).to_owned(), path.clone()]);
            named.push((path, target));
        }
        let aliased = named.iter().any(|(_, t)| t.is_some_and(|t| reads.contains(&t)))
            || (named.len() == 2 && named[0].1.is_some() && named[0].1 == named[1].1)
            || (named.len() == 2 && named[0].0 == named[1].0);
        let pristine = snapshot(d);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = cgda(&refs, d);
        let after = snapshot(d);
        let code = o.status.code();
        let message = stderr(&o);
        restore(d, &pristine);
        // The draws, for the note (`--nocapture`).
        println!("aliases: {args:?} aliased {aliased}: exit {code:?}");
        prop_assert!(!message.contains("panicked"), "{args:?}: {message}");
        if aliased {
            prop_assert_eq!(code, Some(2), "{:?} ran: {}", args, message);
        } else {
            prop_assert!(matches!(code, Some(0 | 2)), "{:?}: exit {:?}: {}", args, code, message);
        }
        // Refused: nothing changed. Run: nothing but its outputs changed.
        let outputs: Vec<&str> = if code == Some(0) {
            named.iter().filter_map(|(_, t)| *t).collect()
        } else {
            Vec::new()
        };
        for (name, bytes) in &pristine {
            let file = name.to_string_lossy();
            if outputs.contains(&file.as_ref()) {
                continue;
            }
            prop_assert!(
                after.get(name) == Some(bytes),
                "{:?} (exit {:?}) changed {}: {}", args, code, file, message
            );
        }
        if code != Some(0) {
            let new: Vec<&PathBuf> = after.keys().filter(|k| !pristine.contains_key(*k)).collect();
            prop_assert!(new.is_empty(), "{:?} refused but wrote {:?}", args, new);
        }
    }
}
