//! The grid file: TOML, versioned, every key checked.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

use super::{Grid, GridTask, LibraryOptions, MAX_RUNS, Selection, Source};
use crate::error::{Error, Result};
use crate::search;
use crate::task::Task;

/// Grid file format version.
pub const FORMAT: u32 = 1;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    format: u32,
    guided: GuidedKeys,
    primitives: PrimitivesKeys,
    search: SearchKeys,
    tasks: Vec<TaskKeys>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GuidedKeys {
    #[serde(default)]
    seeds: Seeds,
    #[serde(default)]
    files: Vec<String>,
    /// Issue 31: `guide simulate --cover` seeds, after `seeds`.
    #[serde(default)]
    cover_seeds: Seeds,
}

/// The library keys. A new library option is a field here (a list of
/// values), a field of [`LibraryOptions`] and a line in
/// [`PrimitivesKeys::library_options`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PrimitivesKeys {
    tau_s: Vec<f64>,
    #[serde(default)]
    counts: Vec<usize>,
    #[serde(default)]
    xi_rad: Vec<f64>,
    /// Time-reversed copies: `[false]` (the paper's), `[true]` or both.
    #[serde(default = "paper")]
    reversible: Vec<bool>,
    /// A hold primitive, likewise.
    #[serde(default = "paper")]
    hold: Vec<bool>,
}

/// A library option's default: off, as in the paper.
fn paper() -> Vec<bool> {
    vec![false]
}

impl PrimitivesKeys {
    /// Every combination of the library options' values, in order
    /// (`reversible` outer, `hold` inner).
    fn library_options(&self) -> Vec<LibraryOptions> {
        self.reversible
            .iter()
            .flat_map(|&reversible| {
                self.hold
                    .iter()
                    .map(move |&hold| LibraryOptions { reversible, hold })
            })
            .collect()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchKeys {
    engines: Vec<String>,
    max_nodes: Option<u64>,
    timing: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskKeys {
    task: String,
    depths: Option<Vec<usize>>,
}

/// `seeds = [1, 2, 5]` or `seeds = "1..40"` (inclusive).
#[derive(Default)]
struct Seeds(Vec<u64>);

impl<'de> Deserialize<'de> for Seeds {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct SeedsVisitor;
        impl<'de> Visitor<'de> for SeedsVisitor {
            type Value = Seeds;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a list of seeds like [1, 2, 5] or an inclusive range like \"1..40\"")
            }
            fn visit_seq<A: SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<Seeds, A::Error> {
                let mut seeds = Vec::new();
                while let Some(s) = seq.next_element::<u64>()? {
                    seeds.push(s);
                }
                Ok(Seeds(seeds))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<Seeds, E> {
                parse_range(v).map(Seeds).map_err(E::custom)
            }
        }
        deserializer.deserialize_any(SeedsVisitor)
    }
}

/// "a..b", both ends included.
fn parse_range(text: &str) -> std::result::Result<Vec<u64>, String> {
    let bad = || format!("`{text}` is not a range of seeds like \"1..40\" (both ends included)");
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let (a, b): (u64, u64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a > b {
        return Err(format!(
            "the range `{text}` is empty: its first seed is above its last"
        ));
    }
    if b - a >= MAX_RUNS as u64 {
        return Err(format!(
            "the range `{text}` has more seeds than a sweep's {MAX_RUNS} runs"
        ));
    }
    Ok((a..=b).collect())
}

/// Refuses a list with a value twice: it would run the same runs twice.
fn distinct<T: fmt::Display>(
    values: &[T],
    key: impl Fn(&T) -> String,
    bad: &dyn Fn(String) -> Error,
) -> Result<()> {
    let mut seen = BTreeSet::new();
    for v in values {
        if !seen.insert(key(v)) {
            return Err(bad(format!("{v} is listed twice; list each value once")));
        }
    }
    Ok(())
}

/// Whether a path or name can be a CSV cell as it is.
fn plain_cell(text: &str) -> bool {
    !text.is_empty() && !text.contains([',', '"', '\n', '\r'])
}

impl Grid {
    /// Reads a grid file; task files and guided files it names are
    /// relative to its directory. Every file it reads is read here, the
    /// scenes the tasks name and their URDFs and meshes too, for the
    /// fingerprint.
    ///
    /// # Errors
    /// [`Error::Io`] if it cannot be read; otherwise as [`Grid::parse`].
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::input::read_text(path)?;
        Self::parse(&text, &path.display().to_string(), path.parent())
    }

    /// Parses grid TOML (see the module docs); `dir` resolves relative
    /// paths.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the file and the key at fault (TOML
    /// errors, unknown keys among them, with line and column); the errors of
    /// loading a task it names; [`Error::Io`] for a guided file that cannot
    /// be read.
    pub fn parse(text: &str, name: &str, dir: Option<&Path>) -> Result<Self> {
        let file: GridFile = toml::from_str(text).map_err(|e| Error::InvalidValue {
            name: name.to_owned(),
            message: format!("not a valid sweep grid: {e}"),
        })?;
        let bad = Complaint(name);
        if file.format != FORMAT {
            return Err(bad.at("format")(format!(
                "{} is not the supported {FORMAT}",
                file.format
            )));
        }
        let resolve = |p: &str| dir.map_or_else(|| PathBuf::from(p), |d| d.join(p));
        let sources = sources(&file.guided, bad, &resolve)?;
        let p = &file.primitives;
        let selections = selections(p, bad)?;
        let s = &file.search;
        check_engines(&s.engines, bad)?;
        if s.max_nodes == Some(0) {
            return Err(bad.at("[search] max_nodes")("must be at least 1".into()));
        }
        let tasks = tasks(&file.tasks, bad, &resolve)?;
        let grid = Grid {
            name: name.to_owned(),
            tasks,
            sources,
            taus: p.tau_s.clone(),
            selections,
            library: p.library_options(),
            engines: s.engines.clone(),
            max_nodes: s.max_nodes.unwrap_or(search::Options::default().max_nodes),
            timing: s.timing,
        };
        let runs = grid.run_count();
        if runs > MAX_RUNS {
            return Err(bad.at("the grid")(format!(
                "{runs} runs, more than the {MAX_RUNS} a sweep runs; split it into several grids"
            )));
        }
        Ok(grid)
    }
}

/// Makes the errors of a grid file: its name, then the key.
#[derive(Clone, Copy)]
struct Complaint<'a>(&'a str);

impl Complaint<'_> {
    fn at(self, key: &str) -> impl Fn(String) -> Error + use<> {
        let name = format!("{}: {key}", self.0);
        move |message: String| Error::InvalidValue {
            name: name.clone(),
            message,
        }
    }
}

/// The guided sources: files, then seeds.
fn sources(
    g: &GuidedKeys,
    bad: Complaint<'_>,
    resolve: &dyn Fn(&str) -> PathBuf,
) -> Result<Vec<Source>> {
    // Sorted copies, not a set of strings: a million seeds check at once.
    let mut sorted = g.seeds.0.clone();
    sorted.sort_unstable();
    if let Some(&[seed, _]) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(bad.at("[guided] seeds")(format!(
            "{seed} is listed twice; list each value once"
        )));
    }
    distinct(&g.files, Clone::clone, &bad.at("[guided] files"))?;
    let mut sources = Vec::new();
    for f in &g.files {
        if !plain_cell(f) {
            return Err(bad.at("[guided] files")(format!(
                "`{f}`: a path here becomes a CSV cell and may not be empty or hold a comma, quote or line break; rename the file"
            )));
        }
        let path = resolve(f);
        let bytes = crate::input::read_bytes(&path)?;
        sources.push(Source::File {
            name: f.clone(),
            path,
            digest: super::fnv1a(&bytes),
        });
    }
    sources.extend(g.seeds.0.iter().map(|&s| Source::Seed(s)));
    let mut sorted = g.cover_seeds.0.clone();
    sorted.sort_unstable();
    if let Some(&[seed, _]) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(bad.at("[guided] cover_seeds")(format!(
            "{seed} is listed twice; list each value once"
        )));
    }
    sources.extend(g.cover_seeds.0.iter().map(|&s| Source::Cover(s)));
    if sources.is_empty() {
        return Err(bad.at("[guided]")(
            "no guided source: give `seeds` (a list or a range like \"1..40\"), `cover_seeds` or `files`".into(),
        ));
    }
    Ok(sources)
}

/// The τ checked, and the library sizes: counts, then ξ.
fn selections(p: &PrimitivesKeys, bad: Complaint<'_>) -> Result<Vec<Selection>> {
    let bad_tau = bad.at("[primitives] tau_s");
    if p.tau_s.is_empty() {
        return Err(bad_tau("give at least one τ, in seconds".into()));
    }
    if let Some(t) = p.tau_s.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        return Err(bad_tau(format!("must be positive seconds, got {t}")));
    }
    distinct(&p.tau_s, |t| t.to_bits().to_string(), &bad_tau)?;
    if p.counts.contains(&0) {
        return Err(bad.at("[primitives] counts")(
            "must be at least 1, got 0".into(),
        ));
    }
    distinct(
        &p.counts,
        ToString::to_string,
        &bad.at("[primitives] counts"),
    )?;
    if let Some(x) = p.xi_rad.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(bad.at("[primitives] xi_rad")(format!(
            "must be a positive discrepancy in radians, got {x}"
        )));
    }
    distinct(
        &p.xi_rad,
        |x| x.to_bits().to_string(),
        &bad.at("[primitives] xi_rad"),
    )?;
    for (key, list) in [
        ("[primitives] reversible", &p.reversible),
        ("[primitives] hold", &p.hold),
    ] {
        if list.is_empty() {
            return Err(bad.at(key)(
                "give [false] (the paper's), [true] or [false, true]".into(),
            ));
        }
        distinct(list, ToString::to_string, &bad.at(key))?;
    }
    let selections: Vec<Selection> = p
        .counts
        .iter()
        .map(|&n| Selection::Count(n))
        .chain(p.xi_rad.iter().map(|&x| Selection::Xi(x)))
        .collect();
    if selections.is_empty() {
        return Err(bad.at("[primitives]")(
            "no library size: give `counts` (primitives kept) or `xi_rad` (thresholds)".into(),
        ));
    }
    Ok(selections)
}

/// Every engine registered (the search's and the evolutionary ones), each
/// once.
fn check_engines(engines: &[String], bad: Complaint<'_>) -> Result<()> {
    let bad = bad.at("[search] engines");
    let all = || search::ENGINES.iter().chain(crate::evolve::ENGINES);
    let available = || all().map(|e| e.name).collect::<Vec<_>>().join(", ");
    if engines.is_empty() {
        return Err(bad(format!(
            "give at least one engine; available: {}",
            available()
        )));
    }
    if let Some(e) = engines
        .iter()
        .find(|e| !all().any(|r| r.name == e.as_str()))
    {
        return Err(bad(format!("no engine `{e}`; available: {}", available())));
    }
    distinct(engines, Clone::clone, &bad)
}

/// The tasks, loaded, with their depths.
fn tasks(
    keys: &[TaskKeys],
    bad: Complaint<'_>,
    resolve: &dyn Fn(&str) -> PathBuf,
) -> Result<Vec<GridTask>> {
    if keys.is_empty() {
        return Err(bad.at("[[tasks]]")(
            "no task: add a [[tasks]] table with `task = \"teo-paint\"` (an embedded task or a task file)".into(),
        ));
    }
    distinct(
        &keys.iter().map(|t| t.task.clone()).collect::<Vec<_>>(),
        Clone::clone,
        &bad.at("[[tasks]] task"),
    )?;
    let mut tasks = Vec::new();
    for t in keys {
        let bad = bad.at(&format!("[[tasks]] `{}`", t.task));
        if !plain_cell(&t.task) {
            return Err(bad(
                "a task here becomes a CSV cell and may not be empty or hold a comma, quote or line break".into(),
            ));
        }
        let embedded = crate::task::EMBEDDED.iter().find(|(n, _)| *n == t.task);
        let spec = embedded.map_or_else(
            || resolve(&t.task).display().to_string(),
            |(name, _)| (*name).to_owned(),
        );
        // Loaded first: a missing file is named with the embedded tasks.
        let task = Task::load(&spec)?;
        let text = if let Some((_, text)) = embedded {
            (*text).to_owned()
        } else {
            crate::input::read_text(Path::new(&spec))?
        };
        let depths = t.depths.clone().unwrap_or_else(|| vec![task.search.depth]);
        if depths.is_empty() {
            return Err(bad(
                "depths is empty: list at least one, or leave it out for the task's own".into(),
            ));
        }
        if let Some(d) = depths.iter().find(|d| **d == 0 || **d > search::MAX_DEPTH) {
            return Err(bad(format!(
                "depths: must be between 1 and {}, got {d}",
                search::MAX_DEPTH
            )));
        }
        distinct(&depths, ToString::to_string, &bad)?;
        // The files read through the task, by content (the fingerprint).
        let scene = task.load_scene()?;
        let files = scene
            .inputs()
            .iter()
            .map(|p| Ok((p.clone(), super::fnv1a(&crate::input::read_bytes(p)?))))
            .collect::<Result<Vec<_>>>()?;
        tasks.push(GridTask {
            spec: t.task.clone(),
            task,
            depths,
            digest: super::fnv1a(text.as_bytes()),
            files,
        });
    }
    Ok(tasks)
}
