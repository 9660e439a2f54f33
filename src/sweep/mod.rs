//! Sweeps: one experiment over a population of inputs, so that a result
//! is a rate over many guided recordings rather than one seed's outcome.
//!
//! ## The grid
//! A grid is a TOML file ([`Grid::load`]):
//!
//! ```toml
//! format = 1
//!
//! [guided]                  # the guided recordings the libraries come from
//! seeds = "1..40"           # `guide simulate` seeds: a list [1, 2, 5] or an inclusive range
//! files = ["guided.csv"]    # recorded guided trajectories, relative to this file
//! cover_seeds = "1..40"     # `guide simulate --cover` seeds (the `source` column says `cover`)
//!
//! [primitives]
//! tau_s = [0.5]             # segment lengths τ, s
//! counts = [10, 15, 20]     # primitives kept (ξ chosen for each count)
//! xi_rad = [0.5]            # and/or thresholds ξ, rad
//!
//! [search]
//! engines = ["incremental"] # names from `search::ENGINES`
//! max_nodes = 50000000      # optional: the node budget per point
//! timing = false            # optional: time in the search on or off, over the tasks' own
//!
//! [[tasks]]
//! task = "teo-paint"        # an embedded task or a task file, relative to this file
//! depths = [3]              # optional: the task's own depth
//!
//! [[tasks]]
//! task = "teo-clean"
//! depths = [4]
//! ```
//!
//! Unknown keys, values listed twice, and engines, tasks or depths that do
//! not exist are refused, naming the file and the key (TOML errors with
//! line and column). A seed source is `guide simulate --seed N` with the
//! task's `[guide]` settings (for the embedded tasks, `guide simulate`'s
//! defaults); a file source is read like `cgda primitives` reads it, for
//! the task's robot. Each task's ε, points and snapping are its own.
//!
//! ## Runs and their order
//! The runs are the cartesian product, nested in this order, outermost
//! first: task (in the file's order), guided source (files, seeds, then cover seeds,
//! each in the file's order), τ, library size (counts, then ξ), library
//! options, engine, depth (the task's list). A run's id is its index in
//! that order, from 0; the same grid always gives the same ids.
//!
//! A library is a function of the robot, the source, τ, the size and the
//! library options: runs that share them (engines, depths, tasks of one
//! robot and guided motion) share one library, built once. A count that
//! no ξ gives exactly gets the nearest count below
//! ([`primitives::xi_for_count`]); the run goes ahead with that library,
//! and `library_primitives` records how many it really has.
//!
//! ## Results
//! One CSV row per run ([`results`]): its inputs, then what it found
//! (points, points met, every point met, nodes, the library's real size
//! and ξ, the largest point cost), then the two columns that depend on
//! the machine and the thread count: `applied` (actions applied, work in
//! parallel past the accepted node included) and `seconds` (the search's
//! wall time). The `grid` column holds the grid's fingerprint: a hash
//! of its runs and of the bytes of every file it reads (the task files,
//! the scene files they name, the scenes' URDFs and meshes, the guided
//! files), so rows of different grids, or of one grid over edited files,
//! are never mixed. The `runs` column holds the grid's number of runs, so
//! a merge can tell which are missing.
//!
//! A run whose search tree is over the node budget is recorded, with
//! nothing met and the reason in its `failed` cell, and the sweep goes on;
//! any other error of a run is bad input and ends the sweep, naming the
//! run.
//!
//! ## Resuming, shards and merging
//! Rows are appended to the output as runs finish, each written whole and
//! flushed; a run whose row is already there (same id, same inputs) is
//! skipped, so a sweep stopped by Ctrl-C, a kill or a lost machine goes on
//! where it stopped when run again. A kill can leave a partial last line:
//! it is dropped (and said so) before the first new row is written. One
//! sweep at a time writes an output: it holds a lock on it
//! (`.NAME.lock` beside it, removed when the sweep ends), and a second
//! sweep on the same output is refused ([`Error::OutputLocked`]) before it
//! reads or changes anything. A sweep refused for any reason before its
//! first row leaves the output as it was. When every run of the
//! sweep is in the file, it is rewritten in run order (atomically), so the
//! finished file does not depend on which run finished first.
//!
//! A shard `i/n` runs the runs whose id is congruent to i modulo n
//! (round-robin rather than contiguous blocks: neighbouring runs share a
//! task and a source and so cost alike, and every shard gets a fair part
//! of each). [`results::merge`] joins the parts into the file a single run
//! writes: the same header, the rows in run order, refusing parts of
//! other grids, overlapping rows that disagree, and gaps.
//!
//! ## Determinism
//! Every column but `applied` and `seconds` is a function of the grid and
//! the files it names: the search is deterministic whatever the thread count
//! ([`crate::search`]), the guided motion is seeded, and the runs are
//! independent. Runs go in parallel over the rayon pool the caller
//! installs, and each search's own parallelism nests inside it; with one
//! thread, `seconds` is a run's time on one core.
//!
//! ## Memory and stopping
//! Libraries are built in batches of [`LIBRARY_BATCH`] (the runs ordered
//! by the library they use), each batch's runs searched, and the batch's
//! libraries dropped before the next: memory is bounded whatever the
//! number of seeds, and a stop request is seen before each library is
//! built and by every search, so within one library's build or one search
//! step. The batch size is fixed, not the thread count's, so the first
//! error is the same with any number of threads.

mod grid;
mod lock;
pub mod results;
mod timeliness;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

pub use grid::FORMAT;
pub use results::{Record, Summary, summarize};
pub use timeliness::Timeliness;

use crate::error::{Error, Result};
use crate::guide::{self, Guided};
use crate::primitives::{self, Library};
use crate::search::{self, Silent};
use crate::series;
use crate::task::{Instance, Task};

/// The most runs a grid may have: refuses a typo like `seeds = "1..4000000"`
/// before anything is built.
pub const MAX_RUNS: usize = 1_000_000;

/// The most libraries held at once (see the module docs): 256 of a few
/// hundred kilobytes each at most, enough to keep 256 threads busy.
pub const LIBRARY_BATCH: usize = 256;

/// A sweep: the lists whose product is its runs (see the module docs).
#[derive(Debug, Clone)]
pub struct Grid {
    /// Where it came from, for messages.
    pub name: String,
    /// The tasks, each with its depths.
    pub tasks: Vec<GridTask>,
    /// The guided sources.
    pub sources: Vec<Source>,
    /// Segment lengths τ, seconds.
    pub taus: Vec<f64>,
    /// Library sizes.
    pub selections: Vec<Selection>,
    /// Library options, each combination once.
    pub library: Vec<LibraryOptions>,
    /// Engine names, registered in [`search::ENGINES`].
    pub engines: Vec<String>,
    /// The node budget per point ([`search::Options::max_nodes`]).
    pub max_nodes: u64,
    /// Time in the search for every run, over the tasks' own
    /// ([`crate::task::SearchSettings::timing`]); `None` for theirs.
    pub timing: Option<bool>,
}

/// A task of a grid.
#[derive(Debug, Clone)]
pub struct GridTask {
    /// The task as the grid names it (the `task` column).
    pub spec: String,
    /// The task.
    pub task: Task,
    /// Its depths d.
    pub depths: Vec<usize>,
    /// FNV-1a of the task file's text, for the fingerprint.
    pub digest: u64,
    /// The files read through the task, with FNV-1a of each one's bytes,
    /// for the fingerprint and the outputs' checks: its scene file, the
    /// scene's URDF and meshes ([`crate::scene::Scene::inputs`]; none for
    /// an embedded scene of a preset).
    pub files: Vec<(PathBuf, u64)>,
}

impl GridTask {
    /// An embedded task at `depths` (its own depth if empty).
    ///
    /// # Errors
    /// [`Error::NotFileNorEmbedded`] for a name that is not embedded.
    pub fn embedded(name: &str, depths: &[usize]) -> Result<Self> {
        let (_, text) = crate::task::EMBEDDED
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| Error::NotFileNorEmbedded {
                name: name.to_owned(),
                available: crate::task::EMBEDDED
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
                source: std::io::ErrorKind::NotFound.into(),
            })?;
        let task = Task::parse(text, name, None)?;
        Ok(Self {
            spec: name.to_owned(),
            depths: if depths.is_empty() {
                vec![task.search.depth]
            } else {
                depths.to_vec()
            },
            task,
            digest: fnv1a(text.as_bytes()),
            files: Vec::new(),
        })
    }
}

/// Where a library's guided trajectory comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// `guide simulate` with this seed and the task's `[guide]` settings.
    Seed(u64),
    /// `guide simulate --cover` (issue 31: covering guidance through the
    /// configurations of the scene's targets) with this seed and the
    /// task's `[guide]` settings; its library is the task's own, since the
    /// targets are its scene's.
    Cover(u64),
    /// A recorded guided trajectory.
    File {
        /// As the grid names it (the `source` column).
        name: String,
        /// Resolved against the grid's directory.
        path: PathBuf,
        /// FNV-1a of its bytes, for the fingerprint.
        digest: u64,
    },
}

/// How a library's size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selection {
    /// The largest ξ that keeps this many primitives.
    Count(usize),
    /// This ξ, radians.
    Xi(f64),
}

/// Library options beyond τ and the size: one value of each. A new option
/// is a field here, its column in [`LibraryOptions::COLUMNS`] and
/// [`LibraryOptions::cells`], its parsing in [`LibraryOptions::parse`],
/// its grid key, and its use in [`LibraryOptions::build`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct LibraryOptions {
    /// Time-reversed copies of the primitives
    /// ([`Library::with_reversed`]).
    pub reversible: bool,
    /// A hold primitive ([`Library::with_hold`]).
    pub hold: bool,
}

impl LibraryOptions {
    /// The options' columns in `results.csv`, after `xi_rad`.
    pub const COLUMNS: &'static [&'static str] = &["reversible", "hold"];

    /// The cells of [`Self::COLUMNS`].
    #[must_use]
    pub fn cells(&self) -> Vec<String> {
        vec![self.reversible.to_string(), self.hold.to_string()]
    }

    /// The options from the cells of [`Self::COLUMNS`] (one per column).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a cell that is no value of its option.
    pub fn parse(cells: &[&str]) -> Result<Self> {
        let flag = |i: usize| -> Result<bool> {
            cells
                .get(i)
                .and_then(|c| c.parse().ok())
                .ok_or_else(|| Error::InvalidValue {
                    name: Self::COLUMNS[i].into(),
                    message: format!("`{}` is not `true` or `false`", cells.get(i).unwrap_or(&"")),
                })
        };
        Ok(Self {
            reversible: flag(0)?,
            hold: flag(1)?,
        })
    }

    /// The library of `segments` at threshold `xi` with these options.
    ///
    /// # Errors
    /// As [`primitives::library`].
    pub fn build(&self, segments: &primitives::Segments, xi: f64, source: &str) -> Result<Library> {
        let mut library = primitives::library(segments, xi, source)?;
        if self.reversible {
            library = library.with_reversed();
        }
        if self.hold {
            library = library.with_hold();
        }
        Ok(library)
    }
}

/// One run: indices into the grid's lists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    /// Its id: its index in the grid's order.
    pub id: usize,
    /// Index into [`Grid::tasks`].
    pub task: usize,
    /// Index into [`Grid::sources`].
    pub source: usize,
    /// Index into [`Grid::taus`].
    pub tau: usize,
    /// Index into [`Grid::selections`].
    pub selection: usize,
    /// Index into [`Grid::library`].
    pub library: usize,
    /// Index into [`Grid::engines`].
    pub engine: usize,
    /// The depth d.
    pub depth: usize,
}

/// A part of a grid: the runs whose id is `index` modulo `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 0 ≤ index < count.
    pub index: usize,
    /// How many parts.
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// Parses `i/n`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] unless it is two whole numbers with
    /// 0 ≤ i < n.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |message: String| Error::InvalidValue {
            name: format!("shard `{text}`"),
            message,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected i/n, like 0/4: part i of n, counted from 0".into()))?;
        let (Ok(index), Ok(count)) = (i.trim().parse::<usize>(), n.trim().parse::<usize>()) else {
            return Err(bad("expected i/n with whole numbers, like 0/4".into()));
        };
        if count == 0 || index >= count {
            return Err(bad(format!(
                "expected 0 ≤ i < n, got i = {index}, n = {count} (parts are counted from 0)"
            )));
        }
        Ok(Self { index, count })
    }

    /// Whether run `id` is in this part.
    #[must_use]
    pub fn contains(&self, id: usize) -> bool {
        id % self.count == self.index
    }
}

/// FNV-1a, 64 bits: a hash that is the same on every machine and version.
#[must_use]
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = Fnv::default();
    h.bytes(bytes);
    h.0
}

/// [`fnv1a`] fed piece by piece: the hash of the pieces joined.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

impl std::fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.bytes(s.as_bytes());
        Ok(())
    }
}

impl Grid {
    /// How many runs the grid has.
    #[must_use]
    pub fn run_count(&self) -> usize {
        let per_task = self.sources.len()
            * self.taus.len()
            * self.selections.len()
            * self.library.len()
            * self.engines.len();
        self.tasks
            .iter()
            .map(|t| per_task.saturating_mul(t.depths.len()))
            .fold(0, usize::saturating_add)
    }

    /// Every run, in the grid's order (see the module docs).
    #[must_use]
    pub fn runs(&self) -> Vec<Run> {
        let mut runs = Vec::with_capacity(self.run_count());
        self.each_run(|run| runs.push(run));
        runs
    }

    /// Calls `f` with every run, in the grid's order, holding none.
    fn each_run(&self, mut f: impl FnMut(Run)) {
        let mut id = 0;
        for (task, t) in self.tasks.iter().enumerate() {
            for source in 0..self.sources.len() {
                for tau in 0..self.taus.len() {
                    for selection in 0..self.selections.len() {
                        for library in 0..self.library.len() {
                            for engine in 0..self.engines.len() {
                                for &depth in &t.depths {
                                    f(Run {
                                        id,
                                        task,
                                        source,
                                        tau,
                                        selection,
                                        library,
                                        engine,
                                        depth,
                                    });
                                    id += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The grid's fingerprint: 16 hex digits of FNV-1a over its runs'
    /// inputs, its node budget, and the bytes of every file it reads: the
    /// task files' text, the files read through each task (its scene, the
    /// scene's URDF and meshes: by content, not by path, so that a moved
    /// folder keeps its results) and the guided files. Hashed as it goes:
    /// a grid of a million runs costs no text of them.
    #[must_use]
    pub fn fingerprint(&self) -> String {
        use std::fmt::Write as _;
        let mut h = Fnv::default();
        let _ = write!(
            h,
            "cgda sweep grid {FORMAT}\nmax_nodes {}\n",
            self.max_nodes
        );
        if let Some(timing) = self.timing {
            let _ = writeln!(h, "timing {timing}");
        }
        for t in &self.tasks {
            let _ = writeln!(h, "task {} {:016x}", t.spec, t.digest);
            for (_, digest) in &t.files {
                let _ = writeln!(h, "reads {digest:016x}");
            }
        }
        for s in &self.sources {
            if let Source::File { name, digest, .. } = s {
                let _ = writeln!(h, "file {name} {digest:016x}");
            }
        }
        // Each run's line is `input_cells` joined by commas: its cells
        // made once per value, not once per run.
        let join = |cells: Vec<String>| cells.join(",");
        let sources: Vec<String> = self
            .sources
            .iter()
            .map(|s| match s {
                Source::Seed(seed) => format!("simulate,{seed}"),
                Source::Cover(seed) => format!("cover,{seed}"),
                Source::File { name, .. } => format!("{name},"),
            })
            .collect();
        let sizes: Vec<String> = self
            .selections
            .iter()
            .map(|s| match s {
                Selection::Count(n) => format!("{n},"),
                Selection::Xi(x) => format!(",{x}"),
            })
            .collect();
        let options: Vec<String> = self.library.iter().map(|l| join(l.cells())).collect();
        self.each_run(|run| {
            let _ = writeln!(
                h,
                "{},{},{},{},{},{},{}",
                self.tasks[run.task].spec,
                sources[run.source],
                self.taus[run.tau],
                sizes[run.selection],
                options[run.library],
                self.engines[run.engine],
                run.depth
            );
        });
        format!("{:016x}", h.0)
    }

    /// Every file the grid reads, apart from the grid file itself: the
    /// task files and the files read through them, and the guided files,
    /// each once. No output of a sweep may be one of them.
    #[must_use]
    pub fn inputs(&self) -> Vec<&Path> {
        let mut paths: Vec<&Path> = Vec::new();
        let tasks = self.tasks.iter().flat_map(|t| {
            let embedded = crate::task::EMBEDDED.iter().any(|(n, _)| *n == t.spec);
            let file = (!embedded).then(|| Path::new(&t.task.source));
            file.into_iter()
                .chain(t.files.iter().map(|(p, _)| p.as_path()))
        });
        let guided = self.sources.iter().filter_map(|s| match s {
            Source::File { path, .. } => Some(path.as_path()),
            Source::Seed(_) | Source::Cover(_) => None,
        });
        for p in tasks.chain(guided) {
            if !paths.contains(&p) {
                paths.push(p);
            }
        }
        paths
    }

    /// The input cells of a run, after `run`, `grid` and `runs`: task,
    /// source, seed, tau_s, count, xi_rad, the library options, engine,
    /// depth.
    fn input_cells(&self, run: &Run) -> Vec<String> {
        let (source, seed) = match &self.sources[run.source] {
            Source::Seed(s) => ("simulate".to_owned(), s.to_string()),
            Source::Cover(s) => ("cover".to_owned(), s.to_string()),
            Source::File { name, .. } => (name.clone(), String::new()),
        };
        let (count, xi) = match self.selections[run.selection] {
            Selection::Count(n) => (n.to_string(), String::new()),
            Selection::Xi(x) => (String::new(), x.to_string()),
        };
        let mut cells = vec![
            self.tasks[run.task].spec.clone(),
            source,
            seed,
            self.taus[run.tau].to_string(),
            count,
            xi,
        ];
        cells.extend(self.library[run.library].cells());
        cells.push(self.engines[run.engine].clone());
        cells.push(run.depth.to_string());
        cells
    }
}

/// What [`run`] did.
#[derive(Debug, Clone)]
pub struct Done {
    /// Every row now in the output, in run order.
    pub records: Vec<Record>,
    /// Runs of the shard run now.
    pub ran: usize,
    /// Runs of the shard skipped because their row was there.
    pub skipped: usize,
    /// Runs of the shard in all.
    pub shard_runs: usize,
    /// Whether a stop request cut the sweep short.
    pub interrupted: bool,
    /// Things the user should know (a dropped partial row, libraries
    /// smaller than asked).
    pub notes: Vec<String>,
}

/// Runs the shard's runs of `grid` not yet in `output`, appending a row
/// to it as each finishes (see the module docs); `progress` hears of each
/// row with the count done and the count to do. Set `stop` to end early:
/// the runs in flight stop and the rows written stay.
///
/// # Errors
/// [`Error::OutputLocked`] while another sweep writes `output`;
/// [`Error::GridMismatch`] if `output` holds rows of another grid; the
/// errors of reading it; as [`search_runs`]; [`Error::Io`] for the output.
/// Before the first row, an error leaves `output` as it was.
///
/// # Panics
/// Never: the lock is only held to write a row.
pub fn run(
    grid: &Grid,
    output: &Path,
    shard: Shard,
    stop: &AtomicBool,
    progress: &(dyn Fn(&Record, usize, usize) + Sync),
) -> Result<Done> {
    // Held until the end: one writer per output.
    let _lock = lock::Lock::take(output)?;
    let fingerprint = grid.fingerprint();
    let mut notes = Vec::new();
    let existing = results::resume(output, &fingerprint, &mut notes)?;
    // Every run, only to check the rows already there.
    let all = if existing.records.is_empty() {
        Vec::new()
    } else {
        grid.runs()
    };
    let mut done: BTreeMap<usize, Record> = BTreeMap::new();
    for record in existing.records {
        // The fingerprint matched; the inputs are checked all the same.
        let expected = all.get(record.run).map(|r| grid.input_cells(r));
        if expected.as_ref() != Some(&record.input_cells()) {
            return Err(Error::GridMismatch {
                path: output.to_owned(),
                found: format!(
                    "run {} with inputs {}",
                    record.run,
                    record.input_cells().join(",")
                ),
                expected: expected.map_or_else(
                    || format!("at most {} runs", grid.run_count()),
                    |e| format!("{} for this grid", e.join(",")),
                ),
            });
        }
        done.insert(record.run, record);
    }
    drop(all);
    let (mut pending, mut shard_runs) = (Vec::new(), 0);
    grid.each_run(|r| {
        if shard.contains(r.id) {
            shard_runs += 1;
            if !done.contains_key(&r.id) {
                pending.push(r);
            }
        }
    });
    let skipped = shard_runs - pending.len();
    // Opened at the first row: a grid that fails before any run leaves
    // no file, and the file as it was.
    let appender: Mutex<Option<results::Appender>> = Mutex::new(None);
    let finished = AtomicUsize::new(0);
    let searched = search_with(grid, &fingerprint, &pending, stop, &|record| {
        let mut file = appender.lock().expect("not poisoned");
        if file.is_none() {
            *file = Some(results::Appender::open(output, existing.keep)?);
        }
        file.as_mut().expect("opened above").append(record)?;
        drop(file);
        let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
        progress(record, n, pending.len());
        Ok(())
    })?;
    drop(appender);
    notes.extend(searched.notes);
    let ran = searched.records.len();
    done.extend(searched.records.into_iter().map(|r| (r.run, r)));
    let records: Vec<Record> = done.into_values().collect();
    if !searched.interrupted {
        // Every run of the shard is in: the file in run order.
        results::write(output, &records)?;
    }
    Ok(Done {
        records,
        ran,
        skipped,
        shard_runs,
        interrupted: searched.interrupted,
        notes,
    })
}

/// What [`search_runs`] found.
#[derive(Debug, Clone)]
pub struct Searched {
    /// The rows of the runs that finished, in run order.
    pub records: Vec<Record>,
    /// Whether a stop request cut the runs short.
    pub interrupted: bool,
    /// Things the user should know (libraries smaller than asked, runs
    /// over the node budget).
    pub notes: Vec<String>,
}

/// A library's inputs: robot group, source, τ, selection, options.
type LibraryKey = (usize, usize, usize, usize, usize);

/// Searches `runs` of `grid` in parallel, without any file: builds the
/// task instances, then the libraries the runs need in batches of
/// [`LIBRARY_BATCH`] (each once, see the module docs), runs each search
/// and hands each row to `sink` as it finishes (in any order). A run over
/// the node budget is a row with its reason ([`Record::failed`]). Set
/// `stop` to end early: the runs in flight stop, no library is built
/// after it, and the result holds the rows of the runs that finished.
///
/// # Errors
/// The errors of building a task instance, a guided trajectory or a
/// library, and of a search, naming the run (an interruption is
/// [`Searched::interrupted`]); the first error of `sink`.
///
/// # Panics
/// Never: every run's task has its instance and library built first.
pub fn search_runs(
    grid: &Grid,
    runs: &[Run],
    stop: &AtomicBool,
    sink: &(dyn Fn(&Record) -> Result<()> + Sync),
) -> Result<Searched> {
    search_with(grid, &grid.fingerprint(), runs, stop, sink)
}

/// [`search_runs`] with the grid's fingerprint computed once.
fn search_with(
    grid: &Grid,
    fingerprint: &str,
    runs: &[Run],
    stop: &AtomicBool,
    sink: &(dyn Fn(&Record) -> Result<()> + Sync),
) -> Result<Searched> {
    let mut notes = Vec::new();
    // The tasks' instances and robot groups (same chain and guided motion:
    // one library serves them all).
    let needed: Vec<bool> = (0..grid.tasks.len())
        .map(|t| runs.iter().any(|r| r.task == t))
        .collect();
    let instances: Vec<Result<Option<Instance>>> = grid
        .tasks
        .par_iter()
        .zip(&needed)
        .map(|(t, &n)| n.then(|| t.task.instance()).transpose())
        .collect();
    let instances: Vec<Option<Instance>> = instances.into_iter().collect::<Result<_>>()?;
    let guides: Vec<Option<guide::SimulateOptions>> = instances
        .iter()
        .map(|i| i.as_ref().map(|i| i.task.guide_options(&i.scene)))
        .collect();
    let chain = |t: usize| instances[t].as_ref().map(|i| &i.scene.chain);
    let group: Vec<usize> = (0..grid.tasks.len())
        .map(|t| {
            (0..t)
                .find(|&u| guides[u].is_some() && guides[u] == guides[t] && chain(u) == chain(t))
                .unwrap_or(t)
        })
        .collect();
    let key = |r: &Run| library_key(grid, &group, r);
    // The runs by library, so that each batch holds whole libraries' runs.
    let mut order: Vec<&Run> = runs.iter().collect();
    order.sort_by_key(|r| (key(r), r.id));
    let context = Context {
        grid,
        fingerprint,
        instances: &instances,
        stop,
    };
    let mut records = Vec::new();
    let mut interrupted = false;
    let (mut libraries_built, mut short, mut over_budget) = (0, 0, 0);
    let mut rest = &order[..];
    while !rest.is_empty() && !interrupted {
        if stop.load(Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        // The runs of the next batch of libraries.
        let mut keys: Vec<LibraryKey> = Vec::new();
        let mut end = 0;
        while end < rest.len() {
            let k = key(rest[end]);
            if keys.last() != Some(&k) {
                if keys.len() == LIBRARY_BATCH {
                    break;
                }
                keys.push(k);
            }
            end += 1;
        }
        let (batch, later) = rest.split_at(end);
        rest = later;
        let Some(libraries) = build_batch(grid, &instances, &keys, stop)? else {
            interrupted = true;
            break;
        };
        libraries_built += libraries.len();
        short += short_count(grid, &libraries);
        let outcomes: Vec<Result<Option<Record>>> = batch
            .par_iter()
            .map(|run| {
                let record = context.run(run, &libraries[&key(run)])?;
                if let Some(record) = &record {
                    sink(record)?;
                }
                Ok(record)
            })
            .collect();
        for r in outcomes {
            match r? {
                Some(record) => {
                    over_budget += usize::from(record.failed.is_some());
                    records.push(record);
                }
                None => interrupted = true,
            }
        }
    }
    records.sort_by_key(|r| r.run);
    if short > 0 {
        notes.push(format!(
            "{short} of {libraries_built} libraries have fewer primitives than asked (no ξ keeps exactly that many; the nearest count below is used): see the library_primitives column"
        ));
    }
    if over_budget > 0 {
        notes.push(format!(
            "{over_budget} runs have a search tree over the node budget of {}: recorded as failed, nothing met (see the failed column)",
            grid.max_nodes
        ));
    }
    Ok(Searched {
        records,
        interrupted,
        notes,
    })
}

/// `run`'s library: the task whose instance builds it (its robot group's
/// first, or for a covering guide, issue 31, its own, since the targets
/// are its scene's), then the library's inputs.
fn library_key(grid: &Grid, group: &[usize], run: &Run) -> LibraryKey {
    let task = if matches!(grid.sources[run.source], Source::Cover(_)) {
        run.task
    } else {
        group[run.task]
    };
    (task, run.source, run.tau, run.selection, run.library)
}

/// The libraries of `keys`, in parallel; `None` when a stop request came
/// before one was built.
fn build_batch(
    grid: &Grid,
    instances: &[Option<Instance>],
    keys: &[LibraryKey],
    stop: &AtomicBool,
) -> Result<Option<BTreeMap<LibraryKey, Library>>> {
    // Collected whole, then the first error in order: the same error
    // whatever the thread count.
    let built: Vec<Result<Option<(LibraryKey, Library)>>> = keys
        .par_iter()
        .map(|&k| {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let (g, source, tau, selection, options) = k;
            let instance = instances[g].as_ref().expect("a run's task has an instance");
            build_library(grid, instance, source, tau, selection, options).map(|l| Some((k, l)))
        })
        .collect();
    let mut libraries = BTreeMap::new();
    for b in built {
        match b? {
            Some((k, l)) => {
                libraries.insert(k, l);
            }
            None => return Ok(None),
        }
    }
    Ok(Some(libraries))
}

/// What every run of [`search_runs`] shares.
struct Context<'a> {
    grid: &'a Grid,
    fingerprint: &'a str,
    instances: &'a [Option<Instance>],
    stop: &'a AtomicBool,
}

impl Context<'_> {
    /// Searches one run with its library: its row, or `None` when a stop
    /// request cut it short.
    fn run(&self, run: &Run, library: &Library) -> Result<Option<Record>> {
        let grid = self.grid;
        let total = grid.run_count();
        let task = &grid.tasks[run.task].task;
        let instance = self.instances[run.task].as_ref().expect("built above");
        let options = search::Options {
            depth: run.depth,
            max_nodes: grid.max_nodes,
            ..task.search_options()
        };
        let started = Instant::now();
        let searched = search_one(grid, instance, library, run, &options, self.stop);
        let mut seconds = started.elapsed().as_secs_f64();
        let (outcome, timed) = match searched {
            Ok((outcome, timed, search_s)) => {
                seconds = search_s;
                (outcome, timed)
            }
            Err(Error::Interrupted { .. } | Error::TimingInterrupted) => return Ok(None),
            Err(Error::BudgetExceeded {
                nodes,
                primitives,
                depth,
                max_nodes,
                ..
            }) => {
                // Its estimate of seconds depends on the machine: not in
                // the row.
                let reason = format!(
                    "search tree of {nodes} nodes per point ({primitives} primitives to depth {depth}) over the node budget of {max_nodes}"
                );
                let points = instance.points.times.len();
                let record = Record::failed(
                    grid,
                    self.fingerprint,
                    (total, run),
                    library,
                    points,
                    &reason,
                );
                return Ok(Some(Record { seconds, ..record }));
            }
            Err(e) => {
                return Err(Error::InvalidValue {
                    name: format!(
                        "{}: run {} ({})",
                        grid.name,
                        run.id,
                        grid.input_cells(run).join(",")
                    ),
                    message: e.to_string(),
                });
            }
        };
        Ok(Some(
            Record::of(
                grid,
                self.fingerprint,
                total,
                run,
                library,
                &outcome,
                seconds,
            )
            .with_timeliness(&timed),
        ))
    }
}

/// Runs `run`'s engine: a search, or an evolutionary engine (which finds
/// a trajectory, a library of its segments run in order: crate::evolve);
/// returns its outcome, what timing its path said of the points, and the
/// search's wall time, seconds (the timing's not included).
fn search_one(
    grid: &Grid,
    instance: &Instance,
    library: &Library,
    run: &Run,
    options: &search::Options,
    stop: &AtomicBool,
) -> Result<(search::Outcome, Timeliness, f64)> {
    let engine = &grid.engines[run.engine];
    if crate::evolve::is_engine(engine) {
        let started = Instant::now();
        let (motions, outcome, evolved) = evolve_run(grid, instance, library, run, options, stop)?;
        let seconds = started.elapsed().as_secs_f64();
        let timed = timeliness(instance, library, &motions, &outcome, evolved.as_ref())?;
        return Ok((outcome, timed, seconds));
    }
    let task = &grid.tasks[run.task].task;
    // Searched, replayed and timed as `cgda search` does: one chain.
    let finished = instance.search_finished(
        library,
        library.source(),
        engine,
        options,
        grid.timing.unwrap_or(task.search.timing),
        &Silent,
        stop,
    )?;
    let timed = Timeliness::of_run(&finished);
    Ok((finished.outcome, timed, finished.solution.stats.seconds))
}

/// Runs evolutionary engine `run`'s in `instance` with `library`'s shape,
/// its default budget ([`crate::evolve::default_budget`]) and seeded by
/// the run's guided seed (a file source: the file's digest): the bound
/// segments, the outcome, and the segments' library.
fn evolve_run(
    grid: &Grid,
    instance: &Instance,
    library: &Library,
    run: &Run,
    options: &search::Options,
    stop: &AtomicBool,
) -> Result<(crate::execute::Motions, search::Outcome, Option<Library>)> {
    use crate::evolve;
    let seed = match &grid.sources[run.source] {
        Source::Seed(s) | Source::Cover(s) => *s,
        Source::File { digest, .. } => *digest,
    };
    let settings = evolve::Settings::new(
        seed,
        evolve::default_budget(library.len(), options.depth, options.max_nodes),
        options.epsilon,
    );
    let evolved = evolve::run(
        &instance.scene,
        &instance.points,
        library,
        &grid.engines[run.engine],
        &settings,
        stop,
    )?;
    let motions =
        crate::execute::Motions::bind(&instance.scene, &evolved.library, evolved.library.source())?;
    Ok((motions, evolved.outcome, Some(evolved.library)))
}

/// [`Timeliness::of`] the outcome, with the segments' library for an
/// evolved one: an evolved trajectory's corners may be more than the
/// timing stage can time, and then no point of it is on time.
fn timeliness(
    instance: &Instance,
    library: &Library,
    motions: &crate::execute::Motions,
    outcome: &search::Outcome,
    evolved: Option<&Library>,
) -> Result<Timeliness> {
    match Timeliness::of(instance, evolved.unwrap_or(library), motions, outcome) {
        Err(Error::InvalidParameter {
            field: crate::error::Field::Acceleration,
            ..
        }) if evolved.is_some() => Ok(Timeliness {
            met_on_time: 0,
            late_points: outcome.steps.len(),
            max_lateness_s: f64::INFINITY,
        }),
        timed => timed,
    }
}

/// How many of `libraries` have fewer primitives than asked.
fn short_count(grid: &Grid, libraries: &BTreeMap<LibraryKey, Library>) -> usize {
    libraries
        .iter()
        .filter(|((.., s, _), l)| matches!(grid.selections[*s], Selection::Count(n) if l.len() < n))
        .count()
}

/// The guided trajectory of a source for `instance`'s robot.
fn guided(grid: &Grid, instance: &Instance, source: usize) -> Result<Guided> {
    match &grid.sources[source] {
        Source::Seed(seed) => {
            let options = guide::SimulateOptions {
                seed: *seed,
                ..instance.task.guide_options(&instance.scene)
            };
            let mut guided = guide::simulate(&instance.scene.chain, &options)?;
            guided.source = format!("simulated guided trajectory, seed {seed}");
            Ok(guided)
        }
        Source::Cover(seed) => {
            let scene = &instance.scene;
            let options = guide::SimulateOptions {
                seed: *seed,
                ..instance.task.guide_options(scene)
            };
            let points: Vec<[f64; 3]> = scene.targets().iter().map(|t| t.point).collect();
            let mut guided = guide::cover(&scene.chain, &options, &scene.initial, &points)?;
            guided.source = format!("simulated covering guidance, seed {seed}");
            Ok(guided)
        }
        Source::File { path, .. } => {
            let recorded = series::read(path, &series::ReadOptions::default())?;
            let (guided, _) = Guided::from_series(
                &recorded,
                &instance.scene.chain,
                guide::ReadOptions::default(),
            )?;
            Ok(guided)
        }
    }
}

/// A library of the grid, for `instance`'s robot; errors name the inputs.
fn build_library(
    grid: &Grid,
    instance: &Instance,
    source: usize,
    tau: usize,
    selection: usize,
    options: usize,
) -> Result<Library> {
    let build = || {
        let guided = guided(grid, instance, source)?;
        let segments = primitives::segment(&guided, grid.taus[tau])?;
        let xi = match grid.selections[selection] {
            Selection::Count(n) => primitives::xi_for_count(&segments, n)?.xi,
            Selection::Xi(x) => x,
        };
        grid.library[options].build(&segments, xi, &guided.source)
    };
    build().map_err(|e| {
        let source = match &grid.sources[source] {
            Source::Seed(s) => format!("seed {s}"),
            Source::Cover(s) => format!("cover seed {s}"),
            Source::File { name, .. } => name.clone(),
        };
        let size = match grid.selections[selection] {
            Selection::Count(n) => format!("{n} primitives"),
            Selection::Xi(x) => format!("ξ = {x} rad"),
        };
        Error::InvalidValue {
            name: format!(
                "{}: the library of {source} at τ = {} s, {size}, for {}",
                grid.name, grid.taus[tau], instance.task.name
            ),
            message: e.to_string(),
        }
    })
}

#[cfg(test)]
mod tests;
