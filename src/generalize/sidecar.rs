//! The `action.json` sidecar: the checked fields behind a
//! [`Generalization`].

use serde::{Deserialize, Serialize};

use super::Generalization;
use crate::error::Result;
use crate::format::{self, VersionedFile, check_finite, check_positive};

/// The fields of a generalization, unchecked: what [`Generalization::new`]
/// checks, and what follows `format` in the `action.json` sidecar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeneralizationParts {
    /// The repetitions' names (files), in input order.
    pub inputs: Vec<String>,
    /// Feature column names.
    pub features: Vec<String>,
    /// Requested interval length, seconds.
    pub interval_s: f64,
    /// Mean duration D of the repetitions, seconds.
    pub duration_s: f64,
    /// Number of intervals N.
    pub intervals: usize,
    /// Node times t_k, seconds.
    pub node_times_s: Vec<f64>,
    /// Interval averages, one row of F features per node.
    pub averages: Vec<Vec<f64>>,
    /// Pooled samples per interval.
    pub samples: Vec<usize>,
    /// RBF weights, one row of N per feature.
    pub weights: Vec<Vec<f64>>,
    /// What the trajectory is outside the end nodes (absent in files
    /// written before it existed: the RBF's extrapolation).
    #[serde(default)]
    pub ends: super::Ends,
}

impl VersionedFile for Generalization {
    const FORMAT: u32 = 1;
    const WHAT: &'static str = "generalization sidecar";
    type Body = GeneralizationParts;

    fn body(&self) -> &GeneralizationParts {
        &self.parts
    }

    fn from_body(body: GeneralizationParts, source_name: &str) -> Result<Self> {
        Self::new(body, source_name)
    }
}

impl Generalization {
    /// Checks `parts` into a generalization; `source_name` names them in
    /// errors (the file they came from).
    ///
    /// # Errors
    /// [`Error::InvalidValue`](crate::Error::InvalidValue) naming
    /// `source_name` and the field at fault (see the type's docs for what
    /// is checked).
    pub fn new(parts: GeneralizationParts, source_name: &str) -> Result<Self> {
        let bad = |message: String| format::invalid(source_name, message);
        let (f, n) = (parts.features.len(), parts.intervals);
        if f == 0 {
            return Err(bad(
                "features is empty: a generalization has at least one feature".into(),
            ));
        }
        if n < 2 {
            return Err(bad(format!("intervals must be at least 2, got {n}")));
        }
        check_positive(source_name, "interval_s", parts.interval_s)?;
        check_positive(source_name, "duration_s", parts.duration_s)?;
        let rows = |field: &str, found: usize, expected: usize, what: &str| {
            if found == expected {
                Ok(())
            } else {
                Err(bad(format!(
                    "{field} has {found} entries, needs {expected} ({what})"
                )))
            }
        };
        rows(
            "node_times_s",
            parts.node_times_s.len(),
            n,
            "one per interval",
        )?;
        rows("samples", parts.samples.len(), n, "one per interval")?;
        rows("averages", parts.averages.len(), n, "one row per interval")?;
        rows("weights", parts.weights.len(), f, "one row per feature")?;
        check_finite(source_name, "node_times_s", &parts.node_times_s)?;
        for (k, row) in parts.averages.iter().enumerate() {
            let field = format!("averages[{k}]");
            rows(&field, row.len(), f, "one per feature")?;
            check_finite(source_name, &field, row)?;
        }
        for (j, row) in parts.weights.iter().enumerate() {
            let field = format!("weights[{j}]");
            rows(&field, row.len(), n, "one per interval")?;
            check_finite(source_name, &field, row)?;
        }
        Ok(Self { parts })
    }

    /// The unchecked fields back.
    #[must_use]
    pub fn into_parts(self) -> GeneralizationParts {
        self.parts
    }

    /// The repetitions' names (files), in input order.
    #[must_use]
    pub fn inputs(&self) -> &[String] {
        &self.parts.inputs
    }

    /// Feature column names.
    #[must_use]
    pub fn features(&self) -> &[String] {
        &self.parts.features
    }

    /// Requested interval length, seconds.
    #[must_use]
    pub fn interval_s(&self) -> f64 {
        self.parts.interval_s
    }

    /// Mean duration D of the repetitions, seconds.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.parts.duration_s
    }

    /// Number of intervals N.
    #[must_use]
    pub fn intervals(&self) -> usize {
        self.parts.intervals
    }

    /// Node times t_k, seconds.
    #[must_use]
    pub fn node_times_s(&self) -> &[f64] {
        &self.parts.node_times_s
    }

    /// Interval averages, one row of F features per node.
    #[must_use]
    pub fn averages(&self) -> &[Vec<f64>] {
        &self.parts.averages
    }

    /// Pooled samples per interval.
    #[must_use]
    pub fn samples(&self) -> &[usize] {
        &self.parts.samples
    }

    /// RBF weights, one row of N per feature.
    #[must_use]
    pub fn weights(&self) -> &[Vec<f64>] {
        &self.parts.weights
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use crate::generalize::generalize;
    use crate::series::TimeSeries;

    #[test]
    fn bad_sidecars_name_the_file_and_the_field() {
        use serde_json::{Value, json};
        type Edit = fn(&mut Value);
        fn pop(v: &mut Value) {
            v.as_array_mut().unwrap().pop();
        }
        let times: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
        let values: Vec<f64> = times.iter().flat_map(|t| [t.sin(), t * t]).collect();
        let names = vec!["f0".into(), "f1".into()];
        let rep = TimeSeries::new("a", names, times, values).unwrap();
        let json = generalize(&[rep], 0.5).unwrap().to_json();
        let cases: &[(Edit, &str)] = &[
            (|v| v["features"] = json!([]), "features is empty"),
            (
                |v| v["intervals"] = json!(1),
                "intervals must be at least 2, got 1",
            ),
            (
                |v| v["interval_s"] = json!(0),
                "interval_s must be a positive",
            ),
            (
                |v| v["duration_s"] = json!(-4.9),
                "duration_s must be a positive",
            ),
            (
                |v| v["intervals"] = json!(11),
                "node_times_s has 10 entries, needs 11 (one per interval)",
            ),
            (
                |v| pop(&mut v["samples"]),
                "samples has 9 entries, needs 10",
            ),
            (
                |v| pop(&mut v["averages"]),
                "averages has 9 entries, needs 10",
            ),
            (
                |v| pop(&mut v["averages"][3]),
                "averages[3] has 1 entries, needs 2 (one per feature)",
            ),
            (
                |v| pop(&mut v["weights"]),
                "weights has 1 entries, needs 2 (one row per feature)",
            ),
            (
                |v| pop(&mut v["weights"][1]),
                "weights[1] has 9 entries, needs 10 (one per interval)",
            ),
            (
                |v| v["format"] = json!(0),
                "generalization sidecar format 0",
            ),
        ];
        for (edit, needle) in cases {
            let mut value: Value = serde_json::from_str(&json).unwrap();
            edit(&mut value);
            let e = Generalization::from_json(&value.to_string(), "action.json").unwrap_err();
            let message = e.to_string();
            assert!(
                matches!(e, Error::InvalidValue { .. })
                    && message.starts_with("action.json: ")
                    && message.contains(needle),
                "{message} (wanted {needle})"
            );
        }
        // JSON has no NaN: a non-finite value only comes from code.
        let mut parts = Generalization::from_json(&json, "ok.json")
            .unwrap()
            .into_parts();
        parts.weights[0][4] = f64::INFINITY;
        let e = Generalization::new(parts.clone(), "built")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("built: ") && e.contains("weights[0][4] must be a finite"),
            "{e}"
        );
        parts.weights[0][4] = 0.0;
        parts.node_times_s[2] = f64::NAN;
        let e = Generalization::new(parts, "built").unwrap_err().to_string();
        assert!(e.contains("node_times_s[2] must be a finite"), "{e}");
    }
}
