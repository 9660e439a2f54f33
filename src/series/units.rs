//! Unit conversion on read, by the column-suffix convention.
//!
//! A column states its unit by its name's suffix ([`unit`]: `x_mm`, `x_m`,
//! `wrist_deg`). Converting a series to target units ([`Units`], e.g. `mm`
//! or `mm,deg`) rescales every column whose suffix is *another* unit of
//! the same quantity and renames it: with `mm` as a target, `x_m` becomes
//! `x_mm` with its values × 1000, and `x_cm` becomes `x_mm` × 10. The
//! quantities and their units:
//!
//! | quantity | units (suffix) |
//! |---|---|
//! | length | `m` (`_m`), `cm` (`_cm`), `mm` (`_mm`) |
//! | angle | `rad` (`_rad`), `deg` (`_deg`) |
//!
//! Columns in other units (`_pct`, `_px`, `_s`) or without a suffix are
//! left as they are, and so is time. The convention needs no per-column
//! option: a recording says its units in its header, the scene says the
//! units it wants in its feature names, and [`mismatch`] finds a column
//! that differs only in its unit, so that the error can say which target
//! converts it.
//!
//! Why not a scale per column: a factor is easy to get wrong by 10³ and
//! leaves the name stating the old unit; a conversion by unit keeps name
//! and values consistent.

use super::{TimeSeries, check_unique, unit};
use crate::error::{Error, Field, Result};

/// The units one quantity can be stated in, with each unit's size in the
/// quantity's SI unit.
const QUANTITIES: [(&str, &[(&str, f64)]); 2] = [
    ("length", &[("m", 1.0), ("cm", 0.01), ("mm", 0.001)]),
    (
        "angle",
        &[("rad", 1.0), ("deg", std::f64::consts::PI / 180.0)],
    ),
];

/// The quantity a unit measures and its size in the quantity's SI unit;
/// `None` for a unit [`Units`] does not convert.
fn quantity(unit: &str) -> Option<(&'static str, &'static str, f64)> {
    QUANTITIES.iter().find_map(|(quantity, units)| {
        units
            .iter()
            .find(|(u, _)| *u == unit)
            .map(|(u, size)| (*quantity, *u, *size))
    })
}

/// Target units for a conversion on read, at most one per quantity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Units {
    targets: Vec<&'static str>,
}

impl Units {
    /// Parses a comma-separated list of units such as `mm` or `mm,deg`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] ([`Field::Units`]) for a unit that is
    /// not one of the convertible ones, or two units of one quantity.
    pub fn parse(list: &str) -> Result<Self> {
        let mut targets: Vec<&'static str> = Vec::new();
        for token in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let Some((q, u, _)) = quantity(token) else {
                return Err(Error::InvalidParameter {
                    field: Field::Units,
                    message: format!(
                        "`{token}` is not a unit that columns are converted to; use one of m, cm, mm (lengths) or rad, deg (angles)"
                    ),
                });
            };
            if let Some(other) = targets
                .iter()
                .find(|t| quantity(t).is_some_and(|o| o.0 == q))
            {
                return Err(Error::InvalidParameter {
                    field: Field::Units,
                    message: format!("`{other}` and `{u}` are both units of {q}; give one"),
                });
            }
            targets.push(u);
        }
        if targets.is_empty() {
            return Err(Error::InvalidParameter {
                field: Field::Units,
                message: "needs at least one unit, such as mm or mm,deg".into(),
            });
        }
        Ok(Self { targets })
    }

    /// The target units, in the order given.
    #[must_use]
    pub fn targets(&self) -> &[&'static str] {
        &self.targets
    }

    /// The name and factor a column gets: `Some` when its suffix is
    /// another unit of a target's quantity.
    fn converted(&self, name: &str) -> Option<(String, f64)> {
        let (base, from) = unit(name)?;
        let (q, _, from_size) = quantity(from)?;
        self.targets.iter().find_map(|&to| {
            let (tq, _, to_size) = quantity(to)?;
            (tq == q && to != from).then(|| (format!("{base}_{to}"), from_size / to_size))
        })
    }

    /// `series` with every column in another unit of a target's quantity
    /// converted and renamed (see the module docs).
    ///
    /// # Errors
    /// [`Error::DuplicateColumn`] when a converted name is already taken
    /// (a file with both `x_m` and `x_mm`).
    pub fn convert(&self, series: &TimeSeries) -> Result<TimeSeries> {
        let plan: Vec<(String, f64)> = series
            .names
            .iter()
            .map(|n| self.converted(n).unwrap_or_else(|| (n.clone(), 1.0)))
            .collect();
        let names: Vec<String> = plan.iter().map(|(n, _)| n.clone()).collect();
        check_unique(&names, &series.source)?;
        let w = series.width().max(1);
        let values = series
            .values
            .iter()
            .enumerate()
            .map(|(i, v)| v * plan[i % w].1)
            .collect();
        Ok(TimeSeries {
            source: series.source.clone(),
            names,
            times: series.times.clone(),
            values,
        })
    }
}

/// A column of `found` that states another unit of the same quantity as a
/// column of `expected` that `found` lacks, with the same name before the
/// suffix: `(found column, its unit, expected column, its unit)`. This is
/// what [`Error::UnitMismatch`] reports.
#[must_use]
pub fn mismatch(
    found: &[String],
    expected: &[String],
) -> Option<(String, &'static str, String, &'static str)> {
    expected
        .iter()
        .filter(|e| !found.contains(e))
        .find_map(|e| {
            let (base, to) = unit(e)?;
            let (q, to, _) = quantity(to)?;
            found.iter().find_map(|f| {
                let (fbase, from) = unit(f)?;
                let (fq, from, _) = quantity(from)?;
                (fbase == base && fq == q).then(|| (f.clone(), from, e.clone(), to))
            })
        })
}

/// The error for a file whose columns `found` are not the `expected` ones
/// (`source_name` the file, `reference` where `expected` came from):
/// [`Error::UnitMismatch`] when a column differs by its unit only
/// ([`mismatch`]), so that the message can say what converts it, else
/// [`Error::ColumnMismatch`].
pub(crate) fn column_mismatch(
    source_name: &str,
    found: &[String],
    expected: &[String],
    reference: &str,
) -> Error {
    match mismatch(found, expected) {
        Some((column, _, wanted, unit)) => Error::UnitMismatch {
            source_name: source_name.to_owned(),
            found: column,
            expected: wanted,
            unit,
            reference: reference.to_owned(),
        },
        None => Error::ColumnMismatch {
            source_name: source_name.to_owned(),
            found: found.join(","),
            expected: expected.join(","),
            reference: reference.to_owned(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(names: &[&str], values: Vec<f64>) -> TimeSeries {
        let names: Vec<String> = names.iter().map(|&n| n.to_owned()).collect();
        let rows = values.len() / names.len();
        let times = (0..rows).map(|i| i as f64).collect();
        TimeSeries::new("rec.csv", names, times, values).unwrap()
    }

    #[test]
    fn metres_become_millimetres_and_other_columns_stay() {
        let s = series(
            &["x_m", "y_cm", "painted_pct", "q"],
            vec![0.5, 2.0, 10.0, 1.0, -0.25, 3.5, 20.0, 2.0],
        );
        let mm = Units::parse("mm").unwrap().convert(&s).unwrap();
        assert_eq!(mm.names(), ["x_mm", "y_mm", "painted_pct", "q"]);
        assert_eq!(
            mm.values(),
            [500.0, 20.0, 10.0, 1.0, -250.0, 35.0, 20.0, 2.0]
        );
        assert_eq!(mm.times(), s.times());
    }

    #[test]
    fn angles_convert_both_ways() {
        let s = series(&["a_deg", "b_rad"], vec![180.0, std::f64::consts::PI]);
        let rad = Units::parse("rad").unwrap().convert(&s).unwrap();
        assert_eq!(rad.names(), ["a_rad", "b_rad"]);
        assert!((rad.values()[0] - std::f64::consts::PI).abs() < 1e-15);
        let deg = Units::parse("mm, deg").unwrap().convert(&s).unwrap();
        assert_eq!(deg.names(), ["a_deg", "b_deg"]);
        assert!((deg.values()[1] - 180.0).abs() < 1e-12);
    }

    #[test]
    fn bad_unit_lists_are_refused_with_the_choices() {
        for (list, wanted) in [
            ("inch", "m, cm, mm"),
            ("mm,m", "both units of length"),
            ("", "at least one unit"),
            ("pct", "not a unit"),
        ] {
            let e = Units::parse(list).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        field: Field::Units,
                        ..
                    }
                ) && e.to_string().contains(wanted),
                "{list}: {e}"
            );
        }
    }

    #[test]
    fn a_converted_name_that_is_taken_is_refused() {
        let s = series(&["x_m", "x_mm"], vec![1.0, 2.0]);
        let e = Units::parse("mm").unwrap().convert(&s).unwrap_err();
        assert!(matches!(e, Error::DuplicateColumn { .. }), "{e}");
    }

    #[test]
    fn a_unit_mismatch_names_the_columns_and_the_target() {
        let names = |l: &[&str]| l.iter().map(|&n| n.to_owned()).collect::<Vec<_>>();
        let found = names(&["x_m", "y_m", "z_m"]);
        let expected = names(&["x_mm", "y_mm", "z_mm"]);
        assert_eq!(
            mismatch(&found, &expected),
            Some(("x_m".into(), "m", "x_mm".into(), "mm"))
        );
        // Another name before the suffix, or another quantity: no match.
        assert_eq!(mismatch(&names(&["u_m"]), &names(&["x_mm"])), None);
        assert_eq!(mismatch(&names(&["x_deg"]), &names(&["x_mm"])), None);
        assert_eq!(mismatch(&expected, &expected), None);
        let e = column_mismatch("arm.csv", &found, &expected, "the scene's features");
        let text = e.to_string();
        assert!(
            matches!(e, Error::UnitMismatch { unit: "mm", .. })
                && text.contains("`x_m` is in m")
                && text.contains("to mm"),
            "{text}"
        );
        let e = column_mismatch(
            "arm.csv",
            &names(&["u_m"]),
            &expected,
            "the scene's features",
        );
        assert!(matches!(e, Error::ColumnMismatch { .. }), "{e}");
    }
}
