//! `kind = "position"`: the tool point's world coordinates in
//! millimetres, some or all axes (`axes = ["x", "z"]`; all by default).

use serde::Deserialize;

use super::{Feature, Sample};

/// The `[[features]]` fields of a position feature.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionSpec {
    /// Axes to report, in order (`"x"`, `"y"`, `"z"`); all by default.
    pub axes: Option<Vec<String>>,
}

/// The tool point's world coordinates in millimetres, some or all axes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Position {
    /// Axis indices (0 = x, 1 = y, 2 = z), in output order.
    pub axes: Vec<usize>,
}

impl Feature for Position {
    type Spec = PositionSpec;
    // The last tool point is the scene state's own.
    type State = ();

    fn from_spec(spec: PositionSpec) -> Result<Self, String> {
        let axes = spec
            .axes
            .unwrap_or_else(|| vec!["x".into(), "y".into(), "z".into()]);
        let axes = axes
            .iter()
            .map(|a| match a.as_str() {
                "x" => Ok(0),
                "y" => Ok(1),
                "z" => Ok(2),
                other => Err(format!("axis `{other}` is not x, y or z")),
            })
            .collect::<Result<Vec<_>, _>>()?;
        if axes.is_empty() {
            return Err("axes is empty".into());
        }
        Ok(Self { axes })
    }

    fn columns(&self) -> Vec<String> {
        self.axes
            .iter()
            .map(|a| format!("{}_mm", ["x", "y", "z"][*a]))
            .collect()
    }

    // Nothing to observe: the values are the last sample's.
    fn unaffected(&self, _point: [f64; 3], _reach: f64, (): &()) -> bool {
        true
    }

    fn measure(&self, at: &Sample<'_>, (): &(), out: &mut [f64]) {
        let point = at.point();
        for (o, a) in out.iter_mut().zip(&self.axes) {
            *o = point[*a] * 1000.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_in_millimetres() {
        let f = Position { axes: vec![2, 0] };
        assert_eq!(f.columns(), ["z_mm", "x_mm"]);
        let mut out = [0.0; 2];
        f.measure(&Sample::at_point([0.5, -0.25, 0.125]), &(), &mut out);
        assert_eq!(out, [125.0, 500.0]);
    }

    #[test]
    fn axes_from_the_spec() {
        let spec = |axes: &[&str]| PositionSpec {
            axes: Some(axes.iter().map(|a| (*a).to_owned()).collect()),
        };
        assert_eq!(
            Position::from_spec(PositionSpec { axes: None })
                .unwrap()
                .axes,
            [0, 1, 2]
        );
        assert_eq!(Position::from_spec(spec(&["z", "x"])).unwrap().axes, [2, 0]);
        assert!(
            Position::from_spec(spec(&["w"]))
                .unwrap_err()
                .contains("`w`")
        );
        assert_eq!(Position::from_spec(spec(&[])).unwrap_err(), "axes is empty");
    }
}
