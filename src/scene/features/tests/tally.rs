//! `kind = "tally"`, a test-only kind: how many samples the features saw,
//! how many of them were above a height, and the highest z so far. Its
//! state is a counter and a running value, not bits.

use serde::Deserialize;

use crate::scene::features::{Feature, Sample};

/// The `[[features]]` fields of a tally.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TallySpec {
    /// The height samples are counted above, mm.
    pub above_mm: f64,
}

/// Counts samples and keeps the highest z.
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    above_mm: f64,
}

/// What a tally remembers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TallyState {
    /// Samples seen.
    pub samples: u32,
    /// Samples seen above the height.
    pub above: u32,
    /// The highest z seen, metres.
    pub max_z: f64,
}

impl Default for TallyState {
    fn default() -> Self {
        Self {
            samples: 0,
            above: 0,
            max_z: f64::NEG_INFINITY,
        }
    }
}

impl Feature for Tally {
    type Spec = TallySpec;
    type State = TallyState;

    fn from_spec(spec: TallySpec) -> Result<Self, String> {
        if !spec.above_mm.is_finite() {
            return Err(format!("above_mm ({}) must be finite", spec.above_mm));
        }
        Ok(Self {
            above_mm: spec.above_mm,
        })
    }

    fn columns(&self) -> Vec<String> {
        vec!["samples".into(), "samples_above".into(), "max_z_mm".into()]
    }

    fn observe(&self, point: [f64; 3], state: &mut TallyState) {
        state.samples += 1;
        state.above += u32::from(point[2] * 1000.0 > self.above_mm);
        state.max_z = state.max_z.max(point[2]);
    }

    fn measure(&self, _at: &Sample<'_>, state: &TallyState, out: &mut [f64]) {
        out[0] = f64::from(state.samples);
        out[1] = f64::from(state.above);
        out[2] = state.max_z * 1000.0;
    }
}
