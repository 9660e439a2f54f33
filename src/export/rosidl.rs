//! Test support: the ROS 2 interface definition grammar (`.msg`, and the
//! goal, result and feedback of an `.action`), and a check of a parsed
//! YAML or JSON document against a message type, the way
//! `rosidl_runtime_py.set_message_fields` fills a message (what
//! `ros2 topic pub` and `ros2 action send_goal` do with their YAML).
//!
//! ## The grammar (the subset the vendored files use, and the rest of it)
//! A line is a field `TYPE NAME [DEFAULT]` or a constant
//! `TYPE NAME=VALUE`; `#` starts a comment; blank lines are ignored. An
//! action is three such blocks separated by `---` lines: goal, result,
//! feedback. `TYPE` is a primitive (`bool`, `byte`, `char`, `float32`,
//! `float64`, `int8`…`uint64`, `string`, `wstring`, `string<=N`), or a
//! message `pkg/Name` or `Name` (same package), with an optional array
//! suffix `[]` (unbounded), `[<=N]` (bounded) or `[N]` (fixed).
//!
//! ## The check
//! - A message is a map. A key that is not one of its fields is an error
//!   (rosidl: `AttributeError`); a field left out keeps its default.
//! - Integers must be integers within their type's range (`int32 sec`,
//!   `uint32 nanosec`). Floats must be written as floats: rosidl's
//!   Python would convert an integer, but a typed reader need not, so
//!   this check is stricter on purpose. Strings must be strings, lists
//!   lists (a fixed array of exactly its length, a bounded one within its
//!   bound).
//!
//! ## References
//! - ROS 2 design, "Interface definition and language mapping"
//!   (<https://design.ros2.org/articles/legacy_interface_definition.html>).
//! - `rosidl_runtime_py/set_message.py` (`set_message_fields`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// A value read from YAML or JSON, with the distinctions a typed reader
/// makes: an integer is not a float.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Map(Vec<(String, Value)>),
    List(Vec<Value>),
    Int(i128),
    Real(f64),
    Str(String),
    Bool(bool),
    Null,
}

impl Value {
    /// From `yaml_rust2`'s tree.
    pub fn from_yaml(y: &yaml_rust2::Yaml) -> Self {
        use yaml_rust2::Yaml;
        match y {
            Yaml::Hash(h) => Self::Map(
                h.iter()
                    .map(|(k, v)| {
                        let key = match k {
                            Yaml::String(s) => s.clone(),
                            other => format!("{other:?}"),
                        };
                        (key, Self::from_yaml(v))
                    })
                    .collect(),
            ),
            Yaml::Array(a) => Self::List(a.iter().map(Self::from_yaml).collect()),
            Yaml::Integer(i) => Self::Int(i128::from(*i)),
            Yaml::Real(text) => text.parse().map_or(Self::Str(text.clone()), Self::Real),
            Yaml::String(s) => Self::Str(s.clone()),
            Yaml::Boolean(b) => Self::Bool(*b),
            _ => Self::Null,
        }
    }

    /// From `serde_json`'s tree (a number with a point or an exponent is
    /// a float, as JSON readers with typed integers take it).
    pub fn from_json(j: &serde_json::Value) -> Self {
        use serde_json::Value as J;
        match j {
            J::Object(o) => Self::Map(
                o.iter()
                    .map(|(k, v)| (k.clone(), Self::from_json(v)))
                    .collect(),
            ),
            J::Array(a) => Self::List(a.iter().map(Self::from_json).collect()),
            J::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
                (Some(i), _, _) => Self::Int(i128::from(i)),
                (_, Some(u), _) => Self::Int(i128::from(u)),
                (_, _, Some(f)) => Self::Real(f),
                _ => Self::Null,
            },
            J::String(s) => Self::Str(s.clone()),
            J::Bool(b) => Self::Bool(*b),
            J::Null => Self::Null,
        }
    }

    /// The entry `key` of a map.
    pub fn get(&self, key: &str) -> Option<&Value> {
        match self {
            Self::Map(entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
}

/// A field's base type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Base {
    Bool,
    /// An integer type's inclusive range.
    Integer(i128, i128),
    /// A float of so many bits (32 or 64).
    Float(u32),
    /// A string, with its bound if any.
    Str(Option<usize>),
    /// A message, `pkg/Name`.
    Message(String),
}

/// A field's array-ness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Array {
    Scalar,
    Unbounded,
    Bounded(usize),
    Fixed(usize),
}

/// One field of a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    pub name: String,
    pub base: Base,
    pub array: Array,
}

/// Message types by `pkg/Name` (an action's parts as `pkg/Name_Goal`,
/// `pkg/Name_Result`, `pkg/Name_Feedback`).
#[derive(Debug, Default, Clone)]
pub struct Registry {
    pub messages: BTreeMap<String, Vec<Field>>,
}

fn base(ty: &str, package: &str) -> Result<Base, String> {
    let int = |bits: u32, signed: bool| {
        if signed {
            Base::Integer(-(1_i128 << (bits - 1)), (1_i128 << (bits - 1)) - 1)
        } else {
            Base::Integer(0, (1_i128 << bits) - 1)
        }
    };
    Ok(match ty {
        "bool" => Base::Bool,
        "byte" | "uint8" | "char" => int(8, false),
        "int8" => int(8, true),
        "int16" => int(16, true),
        "uint16" => int(16, false),
        "int32" => int(32, true),
        "uint32" => int(32, false),
        "int64" => int(64, true),
        "uint64" => int(64, false),
        "float32" => Base::Float(32),
        "float64" => Base::Float(64),
        "string" | "wstring" => Base::Str(None),
        _ => {
            if let Some(bound) = ty
                .strip_prefix("string<=")
                .or_else(|| ty.strip_prefix("wstring<="))
            {
                Base::Str(Some(bound.parse().map_err(|_| format!("bad bound {ty}"))?))
            } else if let Some((pkg, name)) = ty.split_once('/') {
                // `pkg/msg/Name` is accepted as `pkg/Name`.
                let name = name.rsplit('/').next().unwrap_or(name);
                check_name(name)?;
                Base::Message(format!("{pkg}/{name}"))
            } else {
                check_name(ty)?;
                Base::Message(format!("{package}/{ty}"))
            }
        }
    })
}

fn check_name(name: &str) -> Result<(), String> {
    let mut chars = name.chars();
    if chars.next().is_some_and(|c| c.is_ascii_uppercase())
        && chars.all(|c| c.is_ascii_alphanumeric())
    {
        Ok(())
    } else {
        Err(format!("`{name}` is not a type name"))
    }
}

/// Parses one block of field and constant lines.
pub fn parse_block(text: &str, package: &str) -> Result<Vec<Field>, String> {
    let mut fields = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (ty, rest) = line
            .split_once(char::is_whitespace)
            .ok_or_else(|| format!("line {}: no field name in `{line}`", number + 1))?;
        let rest = rest.trim();
        let name_end = rest
            .find(|c: char| c == '=' || c.is_whitespace())
            .unwrap_or(rest.len());
        let name = &rest[..name_end];
        if rest[name_end..].trim_start().starts_with('=') {
            continue; // a constant, not a field
        }
        if name.is_empty()
            || !name.starts_with(|c: char| c.is_ascii_lowercase())
            || !name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        {
            return Err(format!("line {}: `{name}` is not a field name", number + 1));
        }
        let (ty, array) = match ty.split_once('[') {
            None => (ty, Array::Scalar),
            Some((t, suffix)) => {
                let inner = suffix
                    .strip_suffix(']')
                    .ok_or_else(|| format!("line {}: bad array `{ty}`", number + 1))?;
                let bad = |_| format!("line {}: bad array bound `{ty}`", number + 1);
                let array = if inner.is_empty() {
                    Array::Unbounded
                } else if let Some(n) = inner.strip_prefix("<=") {
                    Array::Bounded(n.parse().map_err(bad)?)
                } else {
                    Array::Fixed(inner.parse().map_err(bad)?)
                };
                (t, array)
            }
        };
        fields.push(Field {
            name: name.to_owned(),
            base: base(ty, package).map_err(|e| format!("line {}: {e}", number + 1))?,
            array,
        });
    }
    Ok(fields)
}

impl Registry {
    /// Reads every `pkg/msg/*.msg` and `pkg/action/*.action` under `root`.
    pub fn load(root: &Path) -> Result<Self, String> {
        let mut registry = Self::default();
        let mut packages: Vec<_> = std::fs::read_dir(root)
            .map_err(|e| format!("{}: {e}", root.display()))?
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        packages.sort();
        for package_dir in packages {
            let package = package_dir
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned();
            for kind in ["msg", "action"] {
                let Ok(entries) = std::fs::read_dir(package_dir.join(kind)) else {
                    continue;
                };
                for entry in entries.filter_map(Result::ok) {
                    let path = entry.path();
                    let text = std::fs::read_to_string(&path)
                        .map_err(|e| format!("{}: {e}", path.display()))?;
                    let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
                    let at = |e: String| format!("{}: {e}", path.display());
                    if kind == "msg" {
                        registry.messages.insert(
                            format!("{package}/{stem}"),
                            parse_block(&text, &package).map_err(at)?,
                        );
                    } else {
                        let blocks: Vec<&str> = split_action(&text);
                        if blocks.len() != 3 {
                            return Err(at(format!("{} blocks, not 3", blocks.len())));
                        }
                        for (part, block) in ["Goal", "Result", "Feedback"].iter().zip(blocks) {
                            registry.messages.insert(
                                format!("{package}/{stem}_{part}"),
                                parse_block(block, &package).map_err(at)?,
                            );
                        }
                    }
                }
            }
        }
        Ok(registry)
    }

    /// Every message type that a field of a loaded type names is loaded.
    pub fn unresolved(&self) -> Vec<String> {
        let mut missing = Vec::new();
        for fields in self.messages.values() {
            for f in fields {
                if let Base::Message(m) = &f.base
                    && !self.messages.contains_key(m)
                    && !missing.contains(m)
                {
                    missing.push(m.clone());
                }
            }
        }
        missing
    }

    /// Checks `value` as a message of type `ty`; the error names the path
    /// to the first offending field.
    pub fn check(&self, value: &Value, ty: &str) -> Result<(), String> {
        let mut path = String::new();
        self.message(value, ty, &mut path)
    }

    fn message(&self, value: &Value, ty: &str, path: &mut String) -> Result<(), String> {
        let fields = self
            .messages
            .get(ty)
            .ok_or_else(|| format!("{path}: no definition of {ty}"))?;
        let Value::Map(entries) = value else {
            return Err(format!("{path}: a {ty} must be a map, not {value:?}"));
        };
        for (i, (key, v)) in entries.iter().enumerate() {
            if entries[..i].iter().any(|(k, _)| k == key) {
                return Err(format!("{path}.{key}: given twice"));
            }
            let field = fields.iter().find(|f| &f.name == key).ok_or_else(|| {
                let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
                format!("{path}.{key}: {ty} has no field `{key}` (it has {names:?})")
            })?;
            let len = path.len();
            let _ = write!(path, ".{key}");
            self.field(v, field, path)?;
            path.truncate(len);
        }
        Ok(())
    }

    fn field(&self, value: &Value, field: &Field, path: &mut String) -> Result<(), String> {
        if field.array == Array::Scalar {
            return self.scalar(value, &field.base, path);
        }
        let Value::List(items) = value else {
            return Err(format!("{path}: must be a list, not {value:?}"));
        };
        match field.array {
            Array::Fixed(n) if items.len() != n => {
                return Err(format!(
                    "{path}: {} items, the array holds {n}",
                    items.len()
                ));
            }
            Array::Bounded(n) if items.len() > n => {
                return Err(format!("{path}: {} items, more than {n}", items.len()));
            }
            _ => {}
        }
        for (i, item) in items.iter().enumerate() {
            let len = path.len();
            let _ = write!(path, "[{i}]");
            self.scalar(item, &field.base, path)?;
            path.truncate(len);
        }
        Ok(())
    }

    fn scalar(&self, value: &Value, base: &Base, path: &mut String) -> Result<(), String> {
        let ok = match (base, value) {
            (Base::Message(ty), v) => return self.message(v, ty, path),
            (Base::Bool, Value::Bool(_)) | (Base::Float(_), Value::Real(_)) => true,
            (Base::Integer(lo, hi), Value::Int(i)) => {
                if !(lo..=hi).contains(&i) {
                    return Err(format!("{path}: {i} is outside [{lo}, {hi}]"));
                }
                true
            }
            (Base::Str(bound), Value::Str(s)) => bound.is_none_or(|n| s.chars().count() <= n),
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(format!("{path}: {value:?} is not a {base:?}"))
        }
    }
}

/// An action's three blocks, split at its `---` lines.
fn split_action(text: &str) -> Vec<&str> {
    let mut blocks = Vec::new();
    let mut start = 0;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if line.trim() == "---" {
            blocks.push(&text[start..offset]);
            start = offset + line.len();
        }
        offset += line.len();
    }
    blocks.push(&text[start..]);
    blocks
}

/// The vendored definitions of `distro` (test data).
pub fn distro(distro: &str) -> Registry {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/ros2")
        .join(distro);
    let registry = Registry::load(&root).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        registry.unresolved().is_empty(),
        "{distro}: {:?}",
        registry.unresolved()
    );
    registry
}

/// The distros vendored.
pub const DISTROS: [&str; 3] = ["humble", "jazzy", "rolling"];

/// A little-endian CDR message being read by [`Registry::decode_cdr`].
struct Cdr<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cdr<'_> {
    fn take(&mut self, size: usize, path: &str) -> Result<&[u8], String> {
        // Aligned to the size, counted from after the 4-byte header.
        let pad = (size - (self.at - 4) % size) % size;
        if let Some(p) = self.bytes.get(self.at..self.at + pad)
            && p.iter().any(|b| *b != 0)
        {
            return Err(format!("{path}: padding at byte {} is not zero", self.at));
        }
        let start = self.at + pad;
        let end = start + size;
        let slice = self
            .bytes
            .get(start..end)
            .ok_or_else(|| format!("{path}: the message ends at byte {}", self.bytes.len()))?;
        self.at = end;
        Ok(slice)
    }

    fn u32(&mut self, path: &str) -> Result<usize, String> {
        let b = self.take(4, path)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    }
}

/// An integer type's size in bytes, from its range.
fn integer_size(lo: i128, hi: i128) -> usize {
    let bits = (hi + 1).ilog2() + u32::from(lo < 0);
    (bits / 8) as usize
}

impl Registry {
    /// Decodes `bytes` as a CDR message (the encapsulation header
    /// `00 01 00 00`, little-endian) of type `ty`, field by field as the
    /// definitions lay them out; every byte must be read.
    pub fn decode_cdr(&self, bytes: &[u8], ty: &str) -> Result<Value, String> {
        if bytes.get(..4) != Some(&[0, 1, 0, 0][..]) {
            return Err(format!("not a CDR_LE header: {:?}", bytes.get(..4)));
        }
        let mut cdr = Cdr { bytes, at: 4 };
        let mut path = String::new();
        let value = self.read_message(&mut cdr, ty, &mut path)?;
        if cdr.at != bytes.len() {
            return Err(format!(
                "{ty}: {} bytes left after the message",
                bytes.len() - cdr.at
            ));
        }
        Ok(value)
    }

    fn read_message(&self, cdr: &mut Cdr, ty: &str, path: &mut String) -> Result<Value, String> {
        let fields = self
            .messages
            .get(ty)
            .ok_or_else(|| format!("{path}: no definition of {ty}"))?;
        let mut entries = Vec::new();
        for field in fields {
            let len = path.len();
            let _ = write!(path, ".{}", field.name);
            let value = match field.array {
                Array::Scalar => self.read_scalar(cdr, &field.base, path)?,
                Array::Fixed(n) => Value::List(
                    (0..n)
                        .map(|_| self.read_scalar(cdr, &field.base, path))
                        .collect::<Result<_, _>>()?,
                ),
                Array::Unbounded | Array::Bounded(_) => {
                    let n = cdr.u32(path)?;
                    if let Array::Bounded(bound) = field.array
                        && n > bound
                    {
                        return Err(format!("{path}: {n} items, more than {bound}"));
                    }
                    Value::List(
                        (0..n)
                            .map(|_| self.read_scalar(cdr, &field.base, path))
                            .collect::<Result<_, _>>()?,
                    )
                }
            };
            path.truncate(len);
            entries.push((field.name.clone(), value));
        }
        Ok(Value::Map(entries))
    }

    fn read_scalar(&self, cdr: &mut Cdr, base: &Base, path: &mut String) -> Result<Value, String> {
        Ok(match base {
            Base::Message(ty) => return self.read_message(cdr, ty, path),
            Base::Bool => Value::Bool(cdr.take(1, path)?[0] != 0),
            Base::Integer(lo, hi) => {
                let size = integer_size(*lo, *hi);
                let b = cdr.take(size, path)?;
                let mut raw = [0u8; 16];
                raw[..size].copy_from_slice(b);
                if *lo < 0 && b[size - 1] & 0x80 != 0 {
                    raw[size..].fill(0xff);
                }
                Value::Int(i128::from_le_bytes(raw))
            }
            Base::Float(32) => {
                let b = cdr.take(4, path)?;
                Value::Real(f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
            }
            Base::Float(_) => {
                let b = cdr.take(8, path)?;
                let mut raw = [0u8; 8];
                raw.copy_from_slice(b);
                Value::Real(f64::from_le_bytes(raw))
            }
            Base::Str(_) => {
                let n = cdr.u32(path)?;
                if n == 0 {
                    return Err(format!(
                        "{path}: a string's length counts its NUL, so is ≥ 1"
                    ));
                }
                let start = cdr.at;
                let b = cdr
                    .bytes
                    .get(start..start + n)
                    .ok_or_else(|| format!("{path}: the string runs past the message"))?;
                if b[n - 1] != 0 || b[..n - 1].contains(&0) {
                    return Err(format!(
                        "{path}: the string's length does not end it at its one NUL"
                    ));
                }
                cdr.at += n;
                Value::Str(
                    String::from_utf8(b[..n - 1].to_vec()).map_err(|e| format!("{path}: {e}"))?,
                )
            }
        })
    }
}
