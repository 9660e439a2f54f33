//! Reading time series: CSV with a header or YARP `dataDumper` logs (see
//! the module docs of [`crate::series`]).

use std::path::Path;

use super::{ReadOptions, Table, TimeSeries, check_unique};
use crate::error::{Error, Field, Result};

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
    crate::input::read_text(path)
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
            return Err(Error::InvalidParameter {
                field: Field::Names,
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
    // A UTF-8 byte-order mark (spreadsheets write one) is no part of `t`.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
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
