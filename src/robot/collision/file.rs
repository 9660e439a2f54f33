//! Fitted capsules as a file: what a preset carries as its body, with
//! where its geometry came from.
//!
//! ```toml
//! format = 1
//! robot = "teo"
//! [source]                       # optional: the geometry's provenance
//! repository = "owner/name"
//! commit = "…"
//! files = ["meshes/arm.stl"]
//! licence = "LGPL-2.1"
//! [[capsules]]
//! link = "right_elbow_frontal_link"
//! joints = 4                     # carried by the chain's first 4 joints
//! a = [0.0, 0.0, 0.03]           # ends in that frame, metres
//! b = [0.0, 0.0, -0.2]
//! radius = 0.04
//! ```

use serde::{Deserialize, Serialize};

use super::Capsule;
use crate::error::{Error, Result};

/// The version [`BodyFile`] reads and writes.
pub const FORMAT: u32 = 1;

/// Where a body's geometry came from.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The repository the meshes are from.
    pub repository: String,
    /// Its commit.
    pub commit: String,
    /// The files read, as the repository names them.
    pub files: Vec<String>,
    /// The files' licence.
    pub licence: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    link: String,
    joints: usize,
    a: [f64; 3],
    b: [f64; 3],
    radius: f64,
}

/// A body file: a robot's capsules and their provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    format: u32,
    /// The robot they fit.
    pub robot: String,
    /// Where the geometry came from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Provenance>,
    capsules: Vec<Entry>,
}

impl BodyFile {
    /// A file of `capsules`.
    #[must_use]
    pub fn new(robot: &str, source: Option<Provenance>, capsules: &[Capsule]) -> Self {
        Self {
            format: FORMAT,
            robot: robot.to_owned(),
            source,
            capsules: capsules
                .iter()
                .map(|c| Entry {
                    link: c.link.clone(),
                    joints: c.joints,
                    a: c.a,
                    b: c.b,
                    radius: c.radius,
                })
                .collect(),
        }
    }

    /// Parses body TOML, named `source_name` in errors.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the file and the capsule: not this
    /// format, a non-finite end, a negative or non-finite radius.
    pub fn parse(text: &str, source_name: &str) -> Result<Self> {
        let bad = |message: String| Error::InvalidValue {
            name: source_name.to_owned(),
            message,
        };
        let file: Self =
            toml::from_str(text).map_err(|e| bad(format!("not a valid body file: {e}")))?;
        if file.format != FORMAT {
            return Err(bad(format!(
                "format {} is not the supported {FORMAT}",
                file.format
            )));
        }
        for (i, c) in file.capsules.iter().enumerate() {
            if !(c.a.iter().chain(&c.b).all(|v| v.is_finite())
                && c.radius.is_finite()
                && c.radius >= 0.0)
            {
                return Err(bad(format!(
                    "capsules[{i}] (link `{}`): ends must be finite and the radius a non-negative number of metres",
                    c.link
                )));
            }
        }
        Ok(file)
    }

    /// The capsules.
    #[must_use]
    pub fn capsules(&self) -> Vec<Capsule> {
        self.capsules
            .iter()
            .map(|e| Capsule {
                link: e.link.clone(),
                joints: e.joints,
                a: e.a,
                b: e.b,
                radius: e.radius,
            })
            .collect()
    }

    /// The file's TOML text.
    ///
    /// # Errors
    /// [`Error::Encode`] if serialization fails.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Encode {
            what: "body file".into(),
            message: e.to_string(),
        })
    }
}
