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

use crate::error::{Error, Result};
use crate::output::write_atomic;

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

/// Reads a time series from a file, detecting CSV or YARP log by content.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read, or any of the format errors
/// described in the module docs.
pub fn read(path: &Path, options: &ReadOptions) -> Result<TimeSeries> {
    let text = read_text(path)?;
    parse(&text, &path.display().to_string(), options)
}

/// Reads a CSV file with a header row as a [`Table`].
///
/// # Errors
/// As [`read`]; a file without a header is [`Error::BadHeader`].
pub fn read_table(path: &Path) -> Result<Table> {
    let text = read_text(path)?;
    parse_table(&text, &path.display().to_string())
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Parses the text of a time-series file; `source_name` is used in errors.
///
/// # Errors
/// See [`read`].
pub fn parse(text: &str, source_name: &str, options: &ReadOptions) -> Result<TimeSeries> {
    let lines = content_lines(text);
    let Some(&(_, first)) = lines.first() else {
        return Err(Error::EmptyFile {
            source_name: source_name.to_owned(),
        });
    };
    if is_header(first) {
        TimeSeries::from_table(parse_table(text, source_name)?)
    } else {
        parse_log(&lines, source_name, options)
    }
}

/// Parses CSV text with a header row into a [`Table`].
///
/// # Errors
/// See [`read`].
pub fn parse_table(text: &str, source_name: &str) -> Result<Table> {
    let lines = content_lines(text);
    let src = || source_name.to_owned();
    let Some(&(header_line, header)) = lines.first() else {
        return Err(Error::EmptyFile { source_name: src() });
    };
    if !is_header(header) {
        return Err(Error::BadHeader {
            source_name: src(),
            line: header_line,
            message: "expected a header row of column names, found numbers".into(),
        });
    }
    let names: Vec<String> = header.split(',').map(|f| unquote(f).to_owned()).collect();
    if let Some(i) = names.iter().position(String::is_empty) {
        return Err(Error::BadHeader {
            source_name: src(),
            line: header_line,
            message: format!("column {} has an empty name", i + 1),
        });
    }
    check_unique(&names, source_name)?;
    if lines.len() == 1 {
        return Err(Error::HeaderOnly { source_name: src() });
    }
    let mut values = Vec::with_capacity(names.len() * (lines.len() - 1));
    let mut row_lines = Vec::with_capacity(lines.len() - 1);
    for &(line, text) in &lines[1..] {
        let fields: Vec<&str> = text.split(',').collect();
        if fields.len() != names.len() {
            return Err(Error::RaggedRow {
                source_name: src(),
                line,
                expected: names.len(),
                found: fields.len(),
                reference: "header",
            });
        }
        for (field, name) in fields.iter().zip(&names) {
            values.push(parse_cell(field, source_name, line, name)?);
        }
        row_lines.push(line);
    }
    Ok(Table {
        source: src(),
        names,
        values,
        lines: row_lines,
    })
}

fn parse_log(
    lines: &[(usize, &str)],
    source_name: &str,
    options: &ReadOptions,
) -> Result<TimeSeries> {
    let src = || source_name.to_owned();
    let width = split_log(lines[0].1).count();
    if width < 3 {
        return Err(Error::BadHeader {
            source_name: src(),
            line: lines[0].0,
            message: format!(
                "a header-less file is read as a YARP log `<seq> <timestamp> <values…>`, which needs at least 3 fields; found {width}. For CSV, add a header row `t,...`"
            ),
        });
    }
    let names = match &options.names {
        Some(names) if names.len() != width - 2 => {
            return Err(Error::InvalidValue {
                name: "--names".into(),
                message: format!(
                    "{} names given, but {source_name} has {} value columns after seq and timestamp",
                    names.len(),
                    width - 2
                ),
            });
        }
        Some(names) => names.clone(),
        None => (0..width - 2).map(|i| format!("v{i}")).collect(),
    };
    check_unique(&names, source_name)?;
    let mut times = Vec::with_capacity(lines.len());
    let mut values = Vec::with_capacity(lines.len() * (width - 2));
    let mut row_lines = Vec::with_capacity(lines.len());
    for &(line, text) in lines {
        let fields: Vec<&str> = split_log(text).collect();
        if fields.len() != width {
            return Err(Error::RaggedRow {
                source_name: src(),
                line,
                expected: width,
                found: fields.len(),
                reference: "first line",
            });
        }
        parse_cell(fields[0], source_name, line, "seq")?;
        times.push(parse_cell(fields[1], source_name, line, "timestamp")?);
        for (field, name) in fields[2..].iter().zip(&names) {
            values.push(parse_cell(field, source_name, line, name)?);
        }
        row_lines.push(line);
    }
    TimeSeries::checked(src(), names, times, values, Some(&row_lines))
}

/// Non-blank, non-comment lines with their 1-based numbers.
fn content_lines(text: &str) -> Vec<(usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .collect()
}

fn split_log(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|f| !f.is_empty())
}

/// Whether the first content line of `text` is a header row (has a field
/// that is not a number), which makes it CSV rather than a YARP log.
#[must_use]
pub fn has_header(text: &str) -> bool {
    content_lines(text)
        .first()
        .is_some_and(|&(_, l)| is_header(l))
}

fn is_header(line: &str) -> bool {
    let fields: Vec<&str> = if line.contains(',') {
        line.split(',').collect()
    } else {
        line.split_whitespace().collect()
    };
    fields.iter().any(|f| unquote(f).parse::<f64>().is_err())
}

fn unquote(field: &str) -> &str {
    let f = field.trim();
    f.strip_prefix('"')
        .and_then(|f| f.strip_suffix('"'))
        .unwrap_or(f)
        .trim()
}

fn parse_cell(field: &str, source_name: &str, line: usize, column: &str) -> Result<f64> {
    let text = unquote(field);
    let value: f64 = text.parse().map_err(|_| Error::NotANumber {
        source_name: source_name.to_owned(),
        line,
        column: column.to_owned(),
        value: text.to_owned(),
    })?;
    if !value.is_finite() {
        return Err(Error::NonFinite {
            source_name: source_name.to_owned(),
            line,
            column: column.to_owned(),
            value,
        });
    }
    Ok(value)
}

fn check_unique(names: &[String], source_name: &str) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn parse_str(text: &str) -> Result<TimeSeries> {
        parse(text, "demo.csv", &ReadOptions::default())
    }

    #[test]
    fn reads_csv_with_header() {
        let s = parse_str("t,x_mm,y_mm\n0,1,2\n0.5,3,4\n").unwrap();
        assert_eq!(s.names(), ["x_mm", "y_mm"]);
        assert_eq!(s.times(), [0.0, 0.5]);
        assert_eq!(s.row(1), [3.0, 4.0]);
        assert_eq!(s.column(0).collect::<Vec<_>>(), [1.0, 3.0]);
    }

    #[test]
    fn reads_yarp_log_with_absolute_time_and_default_names() {
        let s =
            parse_str("1 1418123.50 10 20\n2 1418123.55 11 21\n\n3 1418123.60 12 22\n").unwrap();
        assert_eq!(s.names(), ["v0", "v1"]);
        assert_eq!(s.times(), [1_418_123.50, 1_418_123.55, 1_418_123.60]);
        assert_eq!(s.row(2), [12.0, 22.0]);
    }

    #[test]
    fn reads_comma_separated_log_and_user_names() {
        let options = ReadOptions {
            names: Some(vec!["a".into(), "b".into()]),
        };
        let s = parse("0,5.0,1,2\n1,5.1,3,4\n", "log", &options).unwrap();
        assert_eq!(s.names(), ["a", "b"]);
        assert_eq!(s.row(0), [1.0, 2.0]);
    }

    #[test]
    fn wrong_number_of_names_for_log_is_refused() {
        let options = ReadOptions {
            names: Some(vec!["a".into()]),
        };
        let err = parse("0 5.0 1 2\n", "log", &options).unwrap_err();
        assert!(err.to_string().contains("--names"), "{err}");
    }

    #[test]
    fn selects_by_name_and_by_index() {
        let s = parse_str("t,a,b,c\n0,1,2,3\n1,4,5,6\n").unwrap();
        let by_name = s.select(&Column::parse_list("c,a")).unwrap();
        assert_eq!(by_name.names(), ["c", "a"]);
        assert_eq!(by_name.row(1), [6.0, 4.0]);
        let by_index = s.select(&Column::parse_list("0,2")).unwrap();
        assert_eq!(by_index.names(), ["a", "c"]);
        assert_eq!(by_index.row(0), [1.0, 3.0]);
    }

    #[test]
    fn log_index_zero_is_the_first_value_not_seq_or_timestamp() {
        let s = parse_str("7 100.0 10 20\n8 100.1 11 21\n").unwrap();
        let picked = s.select(&[Column::Index(0)]).unwrap();
        assert_eq!(picked.column(0).collect::<Vec<_>>(), [10.0, 11.0]);
    }

    fn err_of(text: &str) -> String {
        parse_str(text).unwrap_err().to_string()
    }

    #[test]
    fn empty_file_is_an_error() {
        assert!(matches!(
            parse_str("\n  \n# c\n"),
            Err(Error::EmptyFile { .. })
        ));
        assert!(err_of("").contains("demo.csv"));
    }

    #[test]
    fn header_only_is_an_error() {
        assert!(matches!(parse_str("t,x\n"), Err(Error::HeaderOnly { .. })));
    }

    #[test]
    fn ragged_row_names_line() {
        let e = parse_str("t,x,y\n0,1,2\n1,2\n").unwrap_err();
        assert!(
            matches!(
                e,
                Error::RaggedRow {
                    line: 3,
                    expected: 3,
                    found: 2,
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_str("1 0.0 1 2\n2 0.1 1\n").unwrap_err();
        assert!(matches!(e, Error::RaggedRow { line: 2, .. }), "{e}");
    }

    #[test]
    fn non_numeric_cell_names_line_and_column() {
        let e = parse_str("t,x\n0,1\n1,abc\n").unwrap_err();
        assert!(
            matches!(&e, Error::NotANumber { line: 3, column, value, .. } if column == "x" && value == "abc"),
            "{e}"
        );
        assert!(e.to_string().contains("line 3"));
    }

    #[test]
    fn nan_and_inf_are_refused() {
        for bad in ["NaN", "inf", "-inf"] {
            let e = parse_str(&format!("t,x\n0,1\n1,{bad}\n")).unwrap_err();
            assert!(matches!(e, Error::NonFinite { line: 3, .. }), "{bad}: {e}");
        }
        let e = parse_str("1 0.0 nan\n").unwrap_err();
        assert!(matches!(e, Error::NonFinite { line: 1, .. }), "{e}");
    }

    #[test]
    fn time_must_increase_strictly() {
        let e = parse_str("t,x\n0,1\n1,1\n1,2\n").unwrap_err();
        assert!(matches!(e, Error::TimeNotIncreasing { line: 4, .. }), "{e}");
        let e = parse_str("t,x\n0,1\n-1,1\n").unwrap_err();
        assert!(matches!(e, Error::TimeNotIncreasing { line: 3, .. }), "{e}");
    }

    #[test]
    fn duplicate_column_names_are_refused() {
        let e = parse_str("t,x,x\n0,1,2\n").unwrap_err();
        assert!(
            matches!(&e, Error::DuplicateColumn { name, .. } if name == "x"),
            "{e}"
        );
    }

    #[test]
    fn unknown_column_selected_lists_available() {
        let s = parse_str("t,x,y\n0,1,2\n").unwrap();
        let e = s.select(&[Column::Name("z".into())]).unwrap_err();
        assert!(matches!(e, Error::UnknownColumn { .. }));
        assert!(e.to_string().contains("0:x, 1:y"), "{e}");
        assert!(s.select(&[Column::Index(2)]).is_err());
    }

    #[test]
    fn first_column_must_be_t() {
        let e = parse_str("time,x\n0,1\n").unwrap_err();
        assert!(e.to_string().contains("`t`"), "{e}");
    }

    #[test]
    fn table_allows_missing_t() {
        let t = parse_table("a,b\n1,2\n3,4\n", "q.csv").unwrap();
        assert_eq!(t.names(), ["a", "b"]);
        assert_eq!(t.row(1), [3.0, 4.0]);
        assert_eq!(t.position("b"), Some(1));
    }

    #[test]
    fn bad_file_leaves_no_output() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, "t,x\n0,1\n0,2\n").unwrap();
        assert!(read(&input, &ReadOptions::default()).is_err());
        let missing = read(&dir.path().join("nope.csv"), &ReadOptions::default()).unwrap_err();
        assert!(missing.to_string().contains("nope.csv"));
    }

    proptest! {
        #[test]
        fn written_csv_reads_back_exactly(
            rows in prop::collection::vec(prop::collection::vec(-1e300f64..1e300, 3), 1..40),
            steps in prop::collection::vec(1e-9f64..10.0, 40),
            scale in prop::sample::select(vec![1e-12, 1e-3, 1.0, 1e6]),
        ) {
            let mut t = -3.0;
            let times: Vec<f64> = steps[..rows.len()].iter().map(|d| { t += d; t }).collect();
            let values: Vec<f64> = rows.iter().flatten().map(|v| v * scale).collect();
            let names = vec!["x_mm".to_owned(), "y".to_owned(), "painted_pct".to_owned()];
            let s = TimeSeries::new("mem", names, times, values).unwrap();
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("s.csv");
            s.write_csv(&path).unwrap();
            let back = read(&path, &ReadOptions::default()).unwrap();
            prop_assert_eq!(back.names(), s.names());
            prop_assert_eq!(back.times(), s.times());
            prop_assert_eq!(back.values(), s.values());
        }
    }
}
