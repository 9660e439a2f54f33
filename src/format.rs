//! Versioned files: one trait for every JSON file `cgda` writes and reads
//! back (the primitive library, the generalization sidecar, the search
//! solution).
//!
//! Each file has a top-level `"format": N` field. Reading checks it once,
//! here, before anything else, so an old or foreign file says so plainly;
//! then serde parses the fields; then the type validates what it read
//! (sizes agree, values are finite, …). Every error names the file and the
//! field at fault.
//!
//! A file's body is plain data with public fields (e.g.
//! [`LibraryParts`](crate::primitives::LibraryParts)); the domain types
//! behind it ([`Library`](crate::primitives::Library),
//! [`Generalization`](crate::generalize::Generalization)) keep their fields
//! private and are built only through the check, so a value in hand is a
//! valid one.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// A file with a `format` version field, written as pretty JSON and read
/// back with validation.
///
/// A type says what follows `format` in its file ([`Body`](Self::Body),
/// plain serde data) and how to check a parsed body into a value
/// ([`from_body`](Self::from_body)); [`to_json`](Self::to_json) and
/// [`from_json`](Self::from_json) do the rest, the same way for every file.
pub trait VersionedFile: Sized {
    /// The version written in the `format` field, and the only one read.
    const FORMAT: u32;
    /// What the file is, for messages ("primitive library").
    const WHAT: &'static str;
    /// The file's fields after `format`, as serde writes and reads them.
    type Body: Serialize + DeserializeOwned;

    /// The value's file fields.
    fn body(&self) -> &Self::Body;

    /// Checks a parsed body; `source_name` names the file in errors.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming `source_name` and the field at fault.
    fn from_body(body: Self::Body, source_name: &str) -> Result<Self>;

    /// The file's text: pretty JSON, `format` first, then the body's
    /// fields in order.
    ///
    /// # Panics
    /// Never for the crate's file types: they are plain data.
    #[must_use]
    fn to_json(&self) -> String {
        versioned_json(Self::FORMAT, self.body())
    }

    /// Parses and validates a file's text; `source_name` (usually the
    /// path) names it in errors. The version is checked first, so an old
    /// or foreign file says so plainly; then the fields; then
    /// [`from_body`](Self::from_body).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming `source_name`: not JSON, another
    /// format version, a missing or mistyped field, or a value that fails
    /// validation (the message names the field).
    fn from_json(text: &str, source_name: &str) -> Result<Self> {
        if let Some(read) =
            older_format::<Self>(text).and_then(|f| Self::from_older(f, text, source_name))
        {
            return read;
        }
        let body = parse::<Self>(text, source_name)?;
        Self::from_body(body, source_name)
    }

    /// Reads a file of an older `format` version, for a type that still
    /// reads one; `None` (the default) for a version it does not read,
    /// which [`from_json`](Self::from_json) then refuses by its number.
    ///
    /// # Errors
    /// As [`from_json`](Self::from_json).
    #[must_use]
    fn from_older(_format: u32, _text: &str, _source_name: &str) -> Option<Result<Self>> {
        None
    }
}

/// A versioned file's text: pretty JSON, `format` first, then `body`'s
/// fields in order ([`VersionedFile::to_json`]; a type that writes an older
/// version for a value it can hold calls it with that version).
///
/// # Panics
/// Never for plain data.
#[must_use]
pub fn versioned_json<B: Serialize>(format: u32, body: &B) -> String {
    #[derive(Serialize)]
    struct Versioned<'a, B> {
        format: u32,
        #[serde(flatten)]
        body: &'a B,
    }
    serde_json::to_string_pretty(&Versioned { format, body }).expect("plain data serializes")
}

/// The `format` of `text` when it is a JSON object whose version is below
/// `T`'s (`None` otherwise, and for text that is not JSON: [`parse`] says
/// what is wrong with it).
fn older_format<T: VersionedFile>(text: &str) -> Option<u32> {
    #[derive(serde::Deserialize)]
    struct Version {
        format: u32,
    }
    serde_json::from_str::<Version>(text)
        .ok()
        .map(|v| v.format)
        .filter(|f| *f < T::FORMAT)
}

/// The body of the versioned file `T`: checks `T`'s format version first,
/// then parses the fields (serde ignores `format` itself, which is no field
/// of the body).
fn parse<T: VersionedFile>(text: &str, source_name: &str) -> Result<T::Body> {
    let (what, format) = (T::WHAT, T::FORMAT);
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| invalid(source_name, format!("not JSON ({e}); expected a {what}")))?;
    match value.get("format").and_then(serde_json::Value::as_u64) {
        Some(f) if f == u64::from(format) => {}
        Some(f) => {
            return Err(invalid(
                source_name,
                format!("{what} format {f}; this version of cgda reads format {format}"),
            ));
        }
        None => {
            return Err(invalid(
                source_name,
                format!("no `format` field: not a {what}"),
            ));
        }
    }
    // From the text again, not the value: serde's errors then carry the
    // line and column.
    serde_json::from_str(text).map_err(|e| invalid(source_name, format!("not a valid {what}: {e}")))
}

/// The error for a bad value in the file (or input) `name`; `message`
/// starts with the field.
pub(crate) fn invalid(name: &str, message: String) -> Error {
    Error::InvalidValue {
        name: name.to_owned(),
        message,
    }
}

/// Checks that every value of `values` is finite; `field` names the
/// slice, and the error gives the index.
///
/// # Errors
/// [`Error::InvalidValue`] naming `name` and `field[i]`.
pub(crate) fn check_finite(name: &str, field: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(invalid(
            name,
            format!("{field}[{i}] must be a finite number, got {}", values[i]),
        )),
    }
}

/// Checks that `value` is finite.
///
/// # Errors
/// [`Error::InvalidValue`] naming `name` and `field`.
pub(crate) fn check_number(name: &str, field: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("{field} must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and positive.
///
/// # Errors
/// [`Error::InvalidValue`] naming `name` and `field`.
pub(crate) fn check_positive(name: &str, field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("{field} must be a positive number, got {value}"),
        ))
    }
}

/// `value` for a message: as Rust writes it when that is short, else in
/// scientific notation (`1e300`, not three hundred digits).
pub(crate) fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value != 0.0 && magnitude.is_finite() && !(1e-5..1e15).contains(&magnitude) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// The text of `spec`: an embedded file by its name, or else a file on
/// disk, with the name to report and the directory relative paths in it
/// resolve against (none for an embedded file).
///
/// # Errors
/// [`Error::NotFileNorEmbedded`], listing the embedded names, for a file
/// that does not exist; [`Error::Io`] for one that cannot be read.
pub(crate) fn embedded_or_file<'a>(
    spec: &'a str,
    embedded: &[(&'static str, &'static str)],
) -> Result<(
    std::borrow::Cow<'static, str>,
    &'a str,
    Option<&'a std::path::Path>,
)> {
    if let Some((_, text)) = embedded.iter().find(|(n, _)| *n == spec) {
        return Ok(((*text).into(), spec, None));
    }
    let path = std::path::Path::new(spec);
    let text = crate::input::read_text(path).map_err(|e| match e {
        Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            Error::NotFileNorEmbedded {
                name: spec.to_owned(),
                available: embedded
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
                source,
            }
        }
        other => other,
    })?;
    Ok((text.into(), spec, path.parent()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy file: one positive number.
    #[derive(Debug, PartialEq)]
    struct Toy(ToyBody);

    #[derive(Debug, PartialEq, Serialize, serde::Deserialize)]
    struct ToyBody {
        value: f64,
    }

    impl VersionedFile for Toy {
        const FORMAT: u32 = 3;
        const WHAT: &'static str = "toy file";
        type Body = ToyBody;

        fn body(&self) -> &ToyBody {
            &self.0
        }

        fn from_body(body: ToyBody, source_name: &str) -> Result<Self> {
            check_positive(source_name, "value", body.value)?;
            Ok(Self(body))
        }
    }

    #[test]
    fn a_name_neither_file_nor_embedded_lists_the_embedded_ones() {
        let embedded = [("teo-clean", ""), ("teo-paint", "")];
        let e = embedded_or_file("teo-pain", &embedded).unwrap_err();
        assert!(matches!(e, Error::NotFileNorEmbedded { .. }), "{e}");
        let e = e.to_string();
        assert!(
            e.starts_with("teo-pain: no such file") && e.ends_with("teo-clean, teo-paint"),
            "{e}"
        );
        assert!(embedded_or_file("teo-paint", &embedded).is_ok());
    }

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(number(47.0), "47");
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(-1e-300), "-1e-300");
        assert_eq!(number(1e12), "1000000000000");
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(0.0), "0");
    }

    #[test]
    fn writes_format_first_and_checks_version_fields_then_values() {
        let toy = Toy(ToyBody { value: 2.5 });
        let text = toy.to_json();
        assert_eq!(text, "{\n  \"format\": 3,\n  \"value\": 2.5\n}");
        assert_eq!(Toy::from_json(&text, "t.json").unwrap(), toy);
        let cases = [
            ("[1, ", "t.json: not JSON"),
            (
                "{\"value\": 1.0}",
                "t.json: no `format` field: not a toy file",
            ),
            (
                "{\"format\": 2, \"value\": 1.0}",
                "t.json: toy file format 2; this version of cgda reads format 3",
            ),
            (
                "{\"format\": 3,\n \"value\": \"x\"}",
                "t.json: not a valid toy file: invalid type: string \"x\", expected f64 at line 2",
            ),
            (
                "{\"format\": 3, \"value\": -1.0}",
                "t.json: value must be a positive number, got -1",
            ),
        ];
        for (text, needle) in cases {
            let e = Toy::from_json(text, "t.json").unwrap_err().to_string();
            assert!(e.starts_with(needle), "{e} (wanted {needle})");
        }
    }
}
