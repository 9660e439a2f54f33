//! Time series and their files.
//!
//! Every stage of the pipeline reads or writes a [`TimeSeries`]: sample
//! times in seconds plus named columns of `f64`.
//!
//! Two input formats are accepted and told apart by their content:
//!
//! - **CSV with a header row.** The first line has at least one field that
//!   is not a number. Its first column is `t` (seconds); the other columns
//!   carry names, ideally with their unit (`x_mm`, `painted_pct`).
//! - **YARP `dataDumper` logs.** No header; each line is
//!   `<seq> <timestamp> <v0> <v1> …`, separated by white space or commas.
//!   The timestamp (absolute seconds) becomes the time; `seq` is dropped.
//!   Value columns are named `v0, v1, …` unless [`ReadOptions::names`]
//!   names them.
//!
//! Blank lines and lines starting with `#` are skipped in both formats.
//! Every value must be finite and times must increase strictly; errors
//! name the file, the 1-based line and the column.
//!
//! Output is always CSV with a header, every value written with the
//! shortest representation that reads back to the same `f64`, atomically.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Error, Field, Result};
use crate::output::write_atomic;

mod read;
pub mod recording;
mod units;

pub use read::{has_header, parse, parse_table, read, read_table};
pub use recording::{FLIP_MARGIN_DEG, clocks, rotation_flips};
pub use recording::{
    Stillness, Trimmed, Warning, durations, identical, inspect, time_jumps, trim_idle,
};
pub(crate) use units::column_mismatch;
pub use units::{Units, mismatch};

/// Most samples in a series `cgda` computes (a simulated, resampled or
/// generalized trajectory): over 5 hours at 50 Hz. Series read from files
/// are bounded by the file's size instead.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The number of samples at `rate` Hz over `span` seconds, both ends
/// included: ⌊span · rate⌋ + 1, counted in `f64` so that no size
/// overflows, and checked before anything is allocated. `field` is the
/// parameter the error names.
///
/// # Errors
/// [`Error::InvalidParameter`] for fewer than 2 samples or more than
/// [`MAX_SAMPLES`].
pub(crate) fn sample_count(span: f64, rate: f64, field: Field) -> Result<usize> {
    let n = (span * rate + 1e-9).floor() + 1.0;
    let at = || {
        format!(
            "{} s at {} Hz",
            crate::format::number(span),
            crate::format::number(rate)
        )
    };
    if n.is_nan() || n > MAX_SAMPLES as f64 {
        return Err(Error::InvalidParameter {
            field,
            message: format!(
                "{} makes {} samples; at most {MAX_SAMPLES} are supported",
                at(),
                crate::format::number(n)
            ),
        });
    }
    if n < 2.0 {
        return Err(Error::InvalidParameter {
            field,
            message: format!(
                "{} is a single sample; a trajectory needs at least 2 (a duration of at least one sample period)",
                at()
            ),
        });
    }
    Ok(n as usize)
}

/// Sample times in seconds plus named columns of values, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    source: String,
    names: Vec<String>,
    times: Vec<f64>,
    values: Vec<f64>,
}

/// A column picked by name, or by 0-based index among the value columns
/// (index 0 is the first column after time, never `seq` or the timestamp).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    /// By name.
    Name(String),
    /// By 0-based index among the value columns.
    Index(usize),
}

impl Column {
    /// Parses a comma-separated list such as `x_mm,z_mm` or `0,2`: a token
    /// that is a whole number is an index, anything else a name.
    #[must_use]
    pub fn parse_list(list: &str) -> Vec<Self> {
        list.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|s| {
                s.parse::<usize>()
                    .map_or_else(|_| Self::Name(s.to_owned()), Self::Index)
            })
            .collect()
    }
}

/// How to read a file.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Names for a YARP log's value columns, in order. Ignored for CSV
    /// files, whose header names the columns.
    pub names: Option<Vec<String>>,
}

/// A CSV table with a header row, validated but without any meaning
/// given to its columns yet (for inputs where `t` is optional).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    source: String,
    names: Vec<String>,
    values: Vec<f64>,
    lines: Vec<usize>,
}

impl Table {
    /// The file or other source the table came from.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }
    /// Column names, in file order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Number of data rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lines.len()
    }
    /// Whether there are no rows (never true for a parsed table).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
    /// Row `i`, one value per column.
    #[must_use]
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.names.len();
        &self.values[i * w..(i + 1) * w]
    }
    /// The index of a column by name.
    #[must_use]
    pub fn position(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Builds a table from names and row-major values.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the values do not fill whole rows,
    /// [`Error::DuplicateColumn`] for a repeated name.
    pub fn new(source: impl Into<String>, names: Vec<String>, values: Vec<f64>) -> Result<Self> {
        let source = source.into();
        check_unique(&names, &source)?;
        let width = names.len().max(1);
        if !values.len().is_multiple_of(width) {
            return Err(Error::LengthMismatch {
                what: format!("{source}: values in rows of {width}"),
                expected: values.len().next_multiple_of(width),
                found: values.len(),
            });
        }
        let lines = (2..values.len() / width + 2).collect();
        Ok(Self {
            source,
            names,
            values,
            lines,
        })
    }

    /// The table as CSV text with a header row, values in shortest
    /// round-trip form.
    #[must_use]
    pub fn to_csv(&self) -> String {
        csv_text(
            self.names.iter().map(String::as_str),
            (0..self.len()).map(|i| self.row(i).iter().copied()),
        )
    }
}

/// CSV text from a header and rows of values.
fn csv_text<'a, R: Iterator<Item = f64>>(
    header: impl Iterator<Item = &'a str>,
    rows: impl Iterator<Item = R>,
) -> String {
    let mut out = String::new();
    for (i, name) in header.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(name);
    }
    out.push('\n');
    for row in rows {
        for (i, v) in row.enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{v:?}");
        }
        out.push('\n');
    }
    out
}

/// The unit a column name states by its suffix (`x_mm` → `mm`,
/// `painted_pct` → `%`), with the name before it; `None` without a known
/// suffix.
#[must_use]
pub fn unit(name: &str) -> Option<(&str, &'static str)> {
    const UNITS: [(&str, &str); 8] = [
        ("_mm", "mm"),
        ("_pct", "%"),
        ("_m", "m"),
        ("_rad", "rad"),
        ("_deg", "deg"),
        ("_s", "s"),
        ("_cm", "cm"),
        ("_px", "px"),
    ];
    UNITS.iter().find_map(|(suffix, unit)| {
        name.strip_suffix(suffix)
            .filter(|base| !base.is_empty())
            .map(|base| (base, *unit))
    })
}

impl TimeSeries {
    /// Builds a series from times and row-major values, checking that the
    /// sizes agree, every value is finite and times increase strictly.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::NonFinite`],
    /// [`Error::TimeNotIncreasing`] or [`Error::DuplicateColumn`].
    pub fn new(
        source: impl Into<String>,
        names: Vec<String>,
        times: Vec<f64>,
        values: Vec<f64>,
    ) -> Result<Self> {
        let source = source.into();
        check_unique(&names, &source)?;
        if values.len() != times.len() * names.len() {
            return Err(Error::LengthMismatch {
                what: format!(
                    "{source}: values for {} samples of {} columns",
                    times.len(),
                    names.len()
                ),
                expected: times.len() * names.len(),
                found: values.len(),
            });
        }
        if let Some(i) = times.iter().position(|t| !t.is_finite()) {
            return Err(Error::NonFinite {
                source_name: source,
                line: i + 1,
                column: "t".into(),
                value: times[i],
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                source_name: source,
                line: i / names.len().max(1) + 1,
                column: names[i % names.len()].clone(),
                value: values[i],
            });
        }
        Self::checked(source, names, times, values, None)
    }

    /// Interprets a table whose first column is `t`.
    ///
    /// # Errors
    /// [`Error::BadHeader`] if the first column is not `t`, or
    /// [`Error::TimeNotIncreasing`].
    pub fn from_table(table: Table) -> Result<Self> {
        if table.names[0] != "t" {
            return Err(Error::BadHeader {
                source_name: table.source,
                line: 1,
                message: format!(
                    "the first column must be `t` (time in seconds), found `{}`",
                    table.names[0]
                ),
            });
        }
        let w = table.names.len();
        let times = table.values.iter().step_by(w).copied().collect();
        let values = table
            .values
            .chunks_exact(w)
            .flat_map(|row| row[1..].iter().copied())
            .collect();
        let names = table.names[1..].to_vec();
        Self::checked(table.source, names, times, values, Some(&table.lines))
    }

    fn checked(
        source: String,
        names: Vec<String>,
        times: Vec<f64>,
        values: Vec<f64>,
        lines: Option<&[usize]>,
    ) -> Result<Self> {
        for i in 1..times.len() {
            if times[i].is_nan() || times[i] <= times[i - 1] {
                return Err(Error::TimeNotIncreasing {
                    source_name: source,
                    line: lines.map_or(i + 1, |l| l[i]),
                    previous: times[i - 1],
                    found: times[i],
                });
            }
        }
        Ok(Self {
            source,
            names,
            times,
            values,
        })
    }

    /// The file or other source the series came from, for messages.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }
    /// Value column names (without `t`).
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Sample times in seconds.
    #[must_use]
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }
    /// Whether the series has no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
    /// Number of value columns.
    #[must_use]
    pub fn width(&self) -> usize {
        self.names.len()
    }
    /// All values, row-major.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        &self.values
    }
    /// Sample `i`'s values.
    #[must_use]
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.width();
        &self.values[i * w..(i + 1) * w]
    }
    /// Column `j`'s values over time.
    #[must_use]
    pub fn column(&self, j: usize) -> impl ExactSizeIterator<Item = f64> + '_ {
        let w = self.width();
        (0..self.len()).map(move |i| self.values[i * w + j])
    }

    /// The index of a value column by name.
    #[must_use]
    pub fn position(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// A new series with only the given columns, in the given order.
    ///
    /// # Errors
    /// [`Error::UnknownColumn`] for a name or index the series lacks,
    /// [`Error::DuplicateColumn`] if a column is picked twice.
    pub fn select(&self, columns: &[Column]) -> Result<Self> {
        let unknown = |name: String| Error::UnknownColumn {
            source_name: self.source.clone(),
            name,
            available: self
                .names
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{i}:{n}"))
                .collect::<Vec<_>>()
                .join(", "),
        };
        let picked = columns
            .iter()
            .map(|c| match c {
                Column::Name(n) => self.position(n).ok_or_else(|| unknown(n.clone())),
                Column::Index(i) if *i < self.width() => Ok(*i),
                Column::Index(i) => Err(unknown(format!("#{i}"))),
            })
            .collect::<Result<Vec<_>>>()?;
        let names: Vec<String> = picked.iter().map(|&j| self.names[j].clone()).collect();
        check_unique(&names, &self.source)?;
        let values = (0..self.len())
            .flat_map(|i| picked.iter().map(move |&j| self.row(i)[j]))
            .collect();
        Ok(Self {
            source: self.source.clone(),
            names,
            times: self.times.clone(),
            values,
        })
    }

    /// The series as CSV text: a header `t,<names>` and one line per
    /// sample, each value in its shortest round-trip form (Rust's `{:?}`
    /// for `f64`, which reads back to the same bits).
    #[must_use]
    pub fn to_csv(&self) -> String {
        csv_text(
            std::iter::once("t").chain(self.names.iter().map(String::as_str)),
            (0..self.len())
                .map(|i| std::iter::once(self.times[i]).chain(self.row(i).iter().copied())),
        )
    }

    /// Writes [`Self::to_csv`] to `path` atomically.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.to_csv().as_bytes())
    }
}

pub(crate) fn check_unique(names: &[String], source_name: &str) -> Result<()> {
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(Error::DuplicateColumn {
                source_name: source_name.to_owned(),
                name: name.clone(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
