//! `results.csv`: one row per run, resumable, mergeable.
//!
//! Columns, in order: `run` (the id), `grid` (the fingerprint), `runs`
//! (the grid's number of runs); the inputs `task`, `source` (`simulate`
//! or the guided file as the grid names it), `seed` (empty for a file),
//! `tau_s`, `count` and `xi_rad` (the size asked, one of them empty), the
//! library options ([`LibraryOptions::COLUMNS`]), `engine`, `depth`; what
//! the run found: `points`, `met`, `all_met` (`true` when every point is
//! met), `nodes` (evaluated, [`crate::search::Work::nodes`]: the same with
//! any thread count), `library_primitives` and `library_xi_rad` (the
//! library's real size and ξ), `max_cost` (the largest point cost; empty
//! if no sequence was feasible), then what timing its path said
//! ([`super::Timeliness`]): `met_on_time` (points met and on time within
//! the task's late tolerance), `late_points`, `max_lateness_s` and
//! `all_met_on_time`; `failed`, empty for a run that searched and else why
//! it could not (a tree over the node budget: the run is recorded, nothing
//! met, and the sweep goes on); and last the [`MACHINE_COLUMNS`], which
//! depend on the machine and the thread count: `applied` (actions applied,
//! [`crate::search::Work::applied`], which counts the work done in
//! parallel past the accepted node) and `seconds`, the search's wall
//! time. Numbers are written in Rust's shortest round-trip form, so
//! reading and writing a row again gives the same bytes.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::{Grid, LibraryOptions, Run, Selection, Source};
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::primitives::Library;
use crate::search::Outcome;

/// The columns before the library options.
const LEADING: [&str; 9] = [
    "run", "grid", "runs", "task", "source", "seed", "tau_s", "count", "xi_rad",
];
/// The columns after them.
const TRAILING: [&str; 16] = [
    "engine",
    "depth",
    "points",
    "met",
    "all_met",
    "nodes",
    "library_primitives",
    "library_xi_rad",
    "max_cost",
    "met_on_time",
    "late_points",
    "max_lateness_s",
    "all_met_on_time",
    "failed",
    "applied",
    "seconds",
];
/// The last columns, which depend on the machine and the thread count.
pub const MACHINE_COLUMNS: [&str; 2] = ["applied", "seconds"];

/// The header's columns.
#[must_use]
pub fn columns() -> Vec<&'static str> {
    LEADING
        .iter()
        .chain(LibraryOptions::COLUMNS)
        .chain(&TRAILING)
        .copied()
        .collect()
}

/// The header line, without its line break.
#[must_use]
pub fn header() -> String {
    columns().join(",")
}

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The run's id.
    pub run: usize,
    /// The grid's fingerprint.
    pub grid: String,
    /// The grid's number of runs.
    pub runs: usize,
    /// The task, as the grid names it.
    pub task: String,
    /// `simulate`, or the guided file as the grid names it.
    pub source: String,
    /// The `guide simulate` seed, for a simulated source.
    pub seed: Option<u64>,
    /// τ, seconds.
    pub tau_s: f64,
    /// The count asked, if the size was asked as a count.
    pub count: Option<usize>,
    /// The ξ asked, if the size was asked as a threshold.
    pub xi_rad: Option<f64>,
    /// The library options.
    pub library: LibraryOptions,
    /// The engine.
    pub engine: String,
    /// The depth d.
    pub depth: usize,
    /// Points searched.
    pub points: usize,
    /// Points met.
    pub met: usize,
    /// Whether every point was met.
    pub all_met: bool,
    /// Nodes evaluated.
    pub nodes: u64,
    /// Actions applied.
    pub applied: u64,
    /// Primitives the library really has.
    pub library_primitives: usize,
    /// The library's ξ, radians.
    pub library_xi_rad: f64,
    /// The largest point cost, in the task's feature units.
    pub max_cost: Option<f64>,
    /// Points met and, timed, on time.
    pub met_on_time: usize,
    /// Points timed late.
    pub late_points: usize,
    /// The largest lateness, seconds (0 when none is late).
    pub max_lateness_s: f64,
    /// Whether every point was met on time.
    pub all_met_on_time: bool,
    /// Why the run could not search (`None` for one that did): a CSV cell
    /// without commas, quotes or line breaks.
    pub failed: Option<String>,
    /// The search's wall time, seconds.
    pub seconds: f64,
}

/// `text` as a CSV cell: commas, quotes and line breaks made spaces.
pub(super) fn cell(text: &str) -> String {
    text.replace([',', '"', '\n', '\r'], " ")
}

fn optional<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

impl Record {
    /// The row of `run` of `grid`, searched with `library` in `seconds`.
    #[must_use]
    pub fn of(
        grid: &Grid,
        fingerprint: &str,
        runs: usize,
        run: &Run,
        library: &Library,
        outcome: &Outcome,
        seconds: f64,
    ) -> Self {
        let (source, seed) = match &grid.sources[run.source] {
            Source::Seed(s) => ("simulate".to_owned(), Some(*s)),
            Source::Cover(s) => ("cover".to_owned(), Some(*s)),
            Source::File { name, .. } => (name.clone(), None),
        };
        let (count, xi_rad) = match grid.selections[run.selection] {
            Selection::Count(n) => (Some(n), None),
            Selection::Xi(x) => (None, Some(x)),
        };
        let met = outcome.steps.iter().filter(|s| s.met).count();
        let costs: Vec<f64> = outcome.steps.iter().filter_map(|s| s.cost).collect();
        Self {
            run: run.id,
            grid: fingerprint.to_owned(),
            runs,
            task: grid.tasks[run.task].spec.clone(),
            source,
            seed,
            tau_s: grid.taus[run.tau],
            count,
            xi_rad,
            library: grid.library[run.library],
            engine: grid.engines[run.engine].clone(),
            depth: run.depth,
            points: outcome.steps.len(),
            met,
            all_met: met == outcome.steps.len(),
            nodes: outcome.work.nodes,
            applied: outcome.work.applied,
            library_primitives: library.len(),
            library_xi_rad: library.xi_rad(),
            max_cost: (!costs.is_empty()).then(|| costs.iter().copied().fold(f64::MIN, f64::max)),
            met_on_time: 0,
            late_points: 0,
            max_lateness_s: 0.0,
            all_met_on_time: false,
            failed: None,
            seconds,
        }
    }

    /// The row of `run` of `grid` that could not search for `reason`: its
    /// `points` targets, none met.
    #[must_use]
    pub fn failed(
        grid: &Grid,
        fingerprint: &str,
        (runs, run): (usize, &Run),
        library: &Library,
        points: usize,
        reason: &str,
    ) -> Self {
        let nothing = Outcome {
            steps: Vec::new(),
            sequence: Vec::new(),
            work: crate::search::Work::default(),
        };
        Self {
            points,
            all_met: false,
            failed: Some(cell(reason)),
            ..Self::of(grid, fingerprint, runs, run, library, &nothing, 0.0)
        }
    }

    /// The row with what timing its path said.
    #[must_use]
    pub fn with_timeliness(mut self, t: &super::Timeliness) -> Self {
        self.met_on_time = t.met_on_time;
        self.late_points = t.late_points;
        self.max_lateness_s = t.max_lateness_s;
        self.all_met_on_time = t.met_on_time == self.points && self.failed.is_none();
        self
    }

    /// The input cells: task to depth (what identifies the run in its
    /// grid).
    #[must_use]
    pub fn input_cells(&self) -> Vec<String> {
        let mut cells = vec![
            self.task.clone(),
            self.source.clone(),
            optional(self.seed),
            self.tau_s.to_string(),
            optional(self.count),
            optional(self.xi_rad),
        ];
        cells.extend(self.library.cells());
        cells.push(self.engine.clone());
        cells.push(self.depth.to_string());
        cells
    }

    /// Every cell, in the header's order.
    #[must_use]
    pub fn cells(&self) -> Vec<String> {
        let mut cells = vec![
            self.run.to_string(),
            self.grid.clone(),
            self.runs.to_string(),
        ];
        cells.extend(self.input_cells());
        cells.extend([
            self.points.to_string(),
            self.met.to_string(),
            self.all_met.to_string(),
            self.nodes.to_string(),
            self.library_primitives.to_string(),
            self.library_xi_rad.to_string(),
            optional(self.max_cost),
            self.met_on_time.to_string(),
            self.late_points.to_string(),
            self.max_lateness_s.to_string(),
            self.all_met_on_time.to_string(),
            optional(self.failed.as_deref()),
            self.applied.to_string(),
            format!("{:.6}", self.seconds),
        ]);
        cells
    }

    /// The row as a line, with its line break.
    #[must_use]
    pub fn line(&self) -> String {
        let mut line = self.cells().join(",");
        line.push('\n');
        line
    }

    /// Parses a row (without its line break) of `source_name` at 1-based
    /// `line`.
    ///
    /// # Errors
    /// [`Error::RaggedRow`] for a wrong number of cells, [`Error::NotANumber`]
    /// or [`Error::InvalidValue`] for a cell that is not its column's kind.
    pub fn parse(text: &str, source_name: &str, line: usize) -> Result<Self> {
        let names = columns();
        let cells: Vec<&str> = text.split(',').collect();
        if cells.len() != names.len() {
            return Err(Error::RaggedRow {
                source_name: source_name.to_owned(),
                line,
                expected: names.len(),
                found: cells.len(),
                reference: "header",
            });
        }
        let at = |i: usize| -> (&str, &str) { (names[i], cells[i]) };
        let number = |i: usize| -> Result<f64> {
            let (column, value) = at(i);
            value.parse::<f64>().map_err(|_| Error::NotANumber {
                source_name: source_name.to_owned(),
                line,
                column: column.to_owned(),
                value: value.to_owned(),
            })
        };
        let whole = |i: usize| -> Result<u64> {
            let (column, value) = at(i);
            value.parse::<u64>().map_err(|_| Error::NotANumber {
                source_name: source_name.to_owned(),
                line,
                column: column.to_owned(),
                value: value.to_owned(),
            })
        };
        let maybe = |i: usize| cells[i].is_empty();
        let o = LEADING.len() + LibraryOptions::COLUMNS.len();
        let library =
            LibraryOptions::parse(&cells[LEADING.len()..o]).map_err(|e| Error::InvalidValue {
                name: format!("{source_name}: line {line}"),
                message: e.to_string(),
            })?;
        let flag = |i: usize| match cells[i] {
            "true" => Ok(true),
            "false" => Ok(false),
            other => Err(Error::InvalidValue {
                name: format!("{source_name}: line {line}, column `{}`", names[i]),
                message: format!("`{other}` is neither true nor false"),
            }),
        };
        let all_met = flag(o + 4)?;
        Ok(Self {
            run: whole(0)? as usize,
            grid: cells[1].to_owned(),
            runs: whole(2)? as usize,
            task: cells[3].to_owned(),
            source: cells[4].to_owned(),
            seed: if maybe(5) { None } else { Some(whole(5)?) },
            tau_s: number(6)?,
            count: if maybe(7) {
                None
            } else {
                Some(whole(7)? as usize)
            },
            xi_rad: if maybe(8) { None } else { Some(number(8)?) },
            library,
            engine: cells[o].to_owned(),
            depth: whole(o + 1)? as usize,
            points: whole(o + 2)? as usize,
            met: whole(o + 3)? as usize,
            all_met,
            nodes: whole(o + 5)?,
            library_primitives: whole(o + 6)? as usize,
            library_xi_rad: number(o + 7)?,
            max_cost: if maybe(o + 8) {
                None
            } else {
                Some(number(o + 8)?)
            },
            met_on_time: whole(o + 9)? as usize,
            late_points: whole(o + 10)? as usize,
            max_lateness_s: number(o + 11)?,
            all_met_on_time: flag(o + 12)?,
            failed: (!maybe(o + 13)).then(|| cells[o + 13].to_owned()),
            applied: whole(o + 14)?,
            seconds: number(o + 15)?,
        })
    }

    /// Whether `other` is the same row apart from the
    /// [`MACHINE_COLUMNS`]; if not, the first column that differs and both
    /// values.
    fn difference(&self, other: &Self) -> Option<(&'static str, String, String)> {
        let names = columns();
        let (a, b) = (self.cells(), other.cells());
        let last = names.len() - MACHINE_COLUMNS.len();
        (0..last)
            .find(|&i| a[i] != b[i])
            .map(|i| (names[i], a[i].clone(), b[i].clone()))
    }
}

/// The whole file: the header and the rows, in order.
#[must_use]
pub fn to_csv(records: &[Record]) -> String {
    let mut text = header();
    text.push('\n');
    for r in records {
        text.push_str(&r.line());
    }
    text
}

/// The rows of a results file, and the 1-based line of a partial last
/// row (a line without its line break: a run killed while writing), which
/// is left out.
///
/// # Errors
/// [`Error::Io`]; [`Error::BadHeader`] for a file that is not a sweep's
/// results; as [`Record::parse`] for a bad row.
pub fn read(path: &Path) -> Result<(Vec<Record>, Option<usize>)> {
    let text = crate::input::read_text(path)?;
    parse(&text, &path.display().to_string())
}

fn parse(text: &str, source_name: &str) -> Result<(Vec<Record>, Option<usize>)> {
    if text.is_empty() {
        return Ok((Vec::new(), None));
    }
    let mut lines: Vec<&str> = text.split('\n').collect();
    // A complete file ends with a line break: the split's last piece is
    // empty. Anything else there is a row cut short.
    let tail = lines.pop().filter(|l| !l.is_empty());
    let partial = tail.map(|_| lines.len() + 1);
    let Some((first, rows)) = lines.split_first() else {
        // Only a partial header: nothing was written whole.
        return Ok((Vec::new(), partial));
    };
    let expected = header();
    if *first != expected {
        return Err(Error::BadHeader {
            source_name: source_name.to_owned(),
            line: 1,
            message: format!(
                "not the results of `cgda sweep` (of this version): expected the header `{expected}`"
            ),
        });
    }
    let records = rows
        .iter()
        .enumerate()
        .map(|(i, row)| Record::parse(row, source_name, i + 2))
        .collect::<Result<_>>()?;
    Ok((records, partial))
}

/// What [`resume`] found in an output.
pub(super) struct Resumed {
    /// Its rows, each run once, in run order.
    pub records: Vec<Record>,
    /// The length of its whole rows, where a partial last row follows
    /// them: the appender cuts the file there before its first row.
    pub keep: Option<u64>,
}

/// The rows already in `output` for the grid of `fingerprint`, for
/// resuming, and where a partial last row starts (noted). Reads only:
/// a sweep refused here, or before its first row, changes nothing.
///
/// # Errors
/// As [`read`]; [`Error::GridMismatch`] for rows of another grid;
/// [`Error::ConflictingRows`] for a run written twice with different
/// results.
pub(super) fn resume(output: &Path, fingerprint: &str, notes: &mut Vec<String>) -> Result<Resumed> {
    if !output.exists() {
        return Ok(Resumed {
            records: Vec::new(),
            keep: None,
        });
    }
    let text = crate::input::read_text(output)?;
    let (records, partial) = parse(&text, &output.display().to_string())?;
    let keep = partial.map(|_| text.rfind('\n').map_or(0, |i| i + 1) as u64);
    if let Some(other) = records.iter().find(|r| r.grid != fingerprint) {
        return Err(Error::GridMismatch {
            path: output.to_owned(),
            found: format!("rows of grid {}", other.grid),
            expected: format!("grid {fingerprint}"),
        });
    }
    let mut seen: BTreeMap<usize, Record> = BTreeMap::new();
    for r in records {
        if let Some(first) = seen.get(&r.run) {
            if let Some((column, a, b)) = first.difference(&r) {
                return Err(Error::ConflictingRows {
                    run: r.run,
                    parts: format!("{} twice", output.display()),
                    column: column.to_owned(),
                    values: format!("`{a}` and `{b}`"),
                });
            }
        } else {
            seen.insert(r.run, r);
        }
    }
    if let Some(line) = partial {
        notes.push(format!(
            "{}: dropped line {line}, a row cut short (a run killed while writing it); that run runs again",
            output.display()
        ));
    }
    Ok(Resumed {
        records: seen.into_values().collect(),
        keep,
    })
}

/// Appends rows to a results file, each whole and flushed.
pub(super) struct Appender {
    file: File,
    path: PathBuf,
}

impl Appender {
    /// Opens `path` for appending, first cutting it to `keep` bytes (a
    /// partial last row dropped), and writes the header if it is empty.
    pub(super) fn open(path: &Path, keep: Option<u64>) -> Result<Self> {
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        if let Some(keep) = keep {
            file.set_len(keep).map_err(|e| Error::io(path, e))?;
        }
        let empty = file.metadata().map_err(|e| Error::io(path, e))?.len() == 0;
        if empty {
            let mut h = header();
            h.push('\n');
            file.write_all(h.as_bytes())
                .and_then(|()| file.flush())
                .map_err(|e| Error::io(path, e))?;
        }
        Ok(Self {
            file,
            path: path.to_owned(),
        })
    }

    /// Appends one row in one write, and flushes it.
    pub(super) fn append(&mut self, record: &Record) -> Result<()> {
        self.file
            .write_all(record.line().as_bytes())
            .and_then(|()| self.file.flush())
            .map_err(|e| Error::io(&self.path, e))
    }
}

/// Writes `records` (in run order) as the whole file, atomically.
///
/// # Errors
/// [`Error::Io`].
pub fn write(path: &Path, records: &[Record]) -> Result<()> {
    write_atomic(path, to_csv(records).as_bytes())
}

/// `3, 7-9, 12`.
/// The runs in `0..runs` that `present` (ascending, each below `runs`)
/// lacks, as ranges (`3, 7-9`), the first [`MAX_RANGES`] of them. Computed
/// from the gaps, so that a part claiming a huge grid costs nothing.
fn missing_ranges(present: impl Iterator<Item = usize>, runs: usize) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut next = 0;
    for id in present.chain(std::iter::once(runs)) {
        if id > next {
            if parts.len() == MAX_RANGES {
                parts.push("…".to_owned());
                break;
            }
            parts.push(if id == next + 1 {
                next.to_string()
            } else {
                format!("{next}-{}", id - 1)
            });
        }
        next = id + 1;
    }
    parts.join(", ")
}

/// How many ranges of missing runs [`merge`] lists.
const MAX_RANGES: usize = 20;

/// Joins the parts of a sharded sweep into the rows a single run writes:
/// every run of the grid once, in run order. A run in several parts must
/// have the same row in each apart from the [`MACHINE_COLUMNS`] (the
/// first part's are kept). A partial last row of a part is left out, like a missing one.
///
/// # Errors
/// As [`read`]; [`Error::GridMismatch`] for a part of another grid than
/// the first part's; [`Error::ConflictingRows`]; [`Error::MissingRuns`]
/// for runs in no part; [`Error::NoInput`] when no part has a row.
pub fn merge(parts: &[PathBuf]) -> Result<Vec<Record>> {
    let mut rows: BTreeMap<usize, (Record, &Path)> = BTreeMap::new();
    let mut grid: Option<(String, usize, &Path)> = None;
    for part in parts {
        let (records, _) = read(part)?;
        for r in records {
            match &grid {
                None => grid = Some((r.grid.clone(), r.runs, part)),
                Some((fingerprint, runs, first)) => {
                    if r.grid != *fingerprint || r.runs != *runs {
                        return Err(Error::GridMismatch {
                            path: part.clone(),
                            found: format!("rows of grid {} ({} runs)", r.grid, r.runs),
                            expected: format!(
                                "grid {fingerprint} ({runs} runs) like {}",
                                first.display()
                            ),
                        });
                    }
                }
            }
            if let Some((first, at)) = rows.get(&r.run) {
                if let Some((column, a, b)) = first.difference(&r) {
                    return Err(Error::ConflictingRows {
                        run: r.run,
                        parts: format!("{} and {}", at.display(), part.display()),
                        column: column.to_owned(),
                        values: format!("`{a}` and `{b}`"),
                    });
                }
            } else {
                rows.insert(r.run, (r, part));
            }
        }
    }
    let Some((_, runs, _)) = grid else {
        return Err(Error::NoInput {
            what: "row to merge",
            hint: "every part is empty; run the shards first",
        });
    };
    if let Some(&extra) = rows.keys().find(|&&i| i >= runs) {
        return Err(Error::GridMismatch {
            path: rows[&extra].1.to_path_buf(),
            found: format!("run {extra}"),
            expected: format!("runs 0 to {} of its grid", runs.saturating_sub(1)),
        });
    }
    // Every key is below `runs` now, so the count is exact.
    if rows.len() < runs {
        return Err(Error::MissingRuns {
            runs,
            missing_count: runs - rows.len(),
            missing: missing_ranges(rows.keys().copied(), runs),
        });
    }
    Ok(rows.into_values().map(|(r, _)| r).collect())
}

/// The runs of one task, engine, τ, library size, library options and
/// depth, over every guided source.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The task.
    pub task: String,
    /// The engine.
    pub engine: String,
    /// τ, seconds.
    pub tau_s: f64,
    /// The count asked, if any.
    pub count: Option<usize>,
    /// The ξ asked, if any.
    pub xi_rad: Option<f64>,
    /// The library options.
    pub library: LibraryOptions,
    /// The depth d.
    pub depth: usize,
    /// Runs (guided sources).
    pub runs: usize,
    /// Runs meeting every point.
    pub all_met: usize,
    /// Runs meeting every point on time (timed).
    pub all_met_on_time: usize,
    /// Points met on time, over all runs.
    pub points_on_time: usize,
    /// Points, over all runs.
    pub points: usize,
    /// Median nodes evaluated.
    pub median_nodes: f64,
    /// Median search seconds.
    pub median_seconds: f64,
    /// Largest search seconds.
    pub max_seconds: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => f64::midpoint(v[n / 2 - 1], v[n / 2]),
    }
}

/// One [`Summary`] per task, engine, τ, size, options and depth, ordered
/// by task, engine, then τ, size, options and depth, each in the order it
/// first appears in `records`.
#[must_use]
pub fn summarize(records: &[Record]) -> Vec<Summary> {
    // The rank of each value of a column: its first appearance.
    fn rank(records: &[Record], key: impl Fn(&Record) -> String) -> BTreeMap<String, usize> {
        let mut ranks = BTreeMap::new();
        for r in records {
            let n = ranks.len();
            ranks.entry(key(r)).or_insert(n);
        }
        ranks
    }
    let task = rank(records, |r| r.task.clone());
    let engine = rank(records, |r| r.engine.clone());
    let tau = rank(records, |r| r.tau_s.to_string());
    let size = rank(records, |r| format!("{:?}/{:?}", r.count, r.xi_rad));
    let options = rank(records, |r| r.library.cells().join(","));
    let depth = rank(records, |r| r.depth.to_string());
    let key = |r: &Record| {
        [
            task[&r.task],
            engine[&r.engine],
            tau[&r.tau_s.to_string()],
            size[&format!("{:?}/{:?}", r.count, r.xi_rad)],
            options[&r.library.cells().join(",")],
            depth[&r.depth.to_string()],
        ]
    };
    let mut groups: BTreeMap<[usize; 6], Vec<&Record>> = BTreeMap::new();
    for r in records {
        groups.entry(key(r)).or_default().push(r);
    }
    groups
        .into_values()
        .map(|g| {
            let first = g[0];
            Summary {
                task: first.task.clone(),
                engine: first.engine.clone(),
                tau_s: first.tau_s,
                count: first.count,
                xi_rad: first.xi_rad,
                library: first.library,
                depth: first.depth,
                runs: g.len(),
                all_met: g.iter().filter(|r| r.all_met).count(),
                all_met_on_time: g.iter().filter(|r| r.all_met_on_time).count(),
                points_on_time: g.iter().map(|r| r.met_on_time).sum(),
                points: g.iter().map(|r| r.points).sum(),
                median_nodes: median(g.iter().map(|r| r.nodes as f64).collect()),
                median_seconds: median(g.iter().map(|r| r.seconds).collect()),
                max_seconds: g.iter().map(|r| r.seconds).fold(0.0, f64::max),
            }
        })
        .collect()
}

/// The summaries as a plain-text table (also valid Markdown).
#[must_use]
pub fn summary_table(summaries: &[Summary]) -> String {
    use std::fmt::Write as _;
    let mut text = String::from("| task | engine | τ (s) | size |");
    for c in LibraryOptions::COLUMNS {
        let _ = write!(text, " {c} |");
    }
    text.push_str(
        " d | every point met on time | points on time | every point met | median nodes | median s | max s |\n|---|---|---|---|",
    );
    for _ in LibraryOptions::COLUMNS {
        text.push_str("---|");
    }
    text.push_str("---|---|---|---|---|---|---|\n");
    for s in summaries {
        let size = match (s.count, s.xi_rad) {
            (Some(n), _) => format!("{n} primitives"),
            (None, Some(x)) => format!("ξ = {x} rad"),
            (None, None) => "-".into(),
        };
        let _ = write!(text, "| {} | {} | {} | {size} |", s.task, s.engine, s.tau_s);
        for c in s.library.cells() {
            let _ = write!(text, " {c} |");
        }
        let _ = writeln!(
            text,
            " {} | {} / {} | {} / {} | {} / {} | {:.0} | {:.3} | {:.3} |",
            s.depth,
            s.all_met_on_time,
            s.runs,
            s.points_on_time,
            s.points,
            s.all_met,
            s.runs,
            s.median_nodes,
            s.median_seconds,
            s.max_seconds
        );
    }
    text
}
