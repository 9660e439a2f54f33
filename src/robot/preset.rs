//! Robot presets: embedded robots as data.
//!
//! A [`Preset`] holds everything the pipeline needs to know about a robot
//! that URDF does not say: which links bound the arm's chain, where the
//! tool point is, which joints a person moves when guiding the arm, and the
//! ranges a simulated guide draws its via-points from. Scenes name a preset
//! with `preset = "teo"`; a `model` is always a URDF path. Adding a robot
//! is one constant and one entry of [`PRESETS`].

use crate::error::{Error, Result};

use super::{Chain, parse_chain};

/// An embedded robot: its URDF and the settings URDF cannot carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// The name scenes and the command line use.
    pub name: &'static str,
    /// What it is, in a few words.
    pub description: &'static str,
    /// The URDF text.
    pub urdf: &'static str,
    /// Base link: its frame is the world frame.
    pub base: &'static str,
    /// Tip link of the arm's chain.
    pub tip: &'static str,
    /// Tool point in the tip frame, metres (used when the tip is `tip`).
    pub tool: [f64; 3],
    /// The joints a person moves when guiding the arm.
    pub guided: &'static [&'static str],
    /// Via-point ranges of a simulated guide, degrees, per joint: the
    /// workspace a person would explore. Joints not listed use the central
    /// 80 % of their range.
    pub guide_ranges_deg: &'static [(&'static str, f64, f64)],
    /// Acceleration limit of every joint, deg/s², where the maker gives
    /// none in the URDF: a stated assumption (see `timing::limits`).
    pub acceleration_deg_s2: Option<f64>,
    /// The body: capsules fitted to the robot's collision meshes, as a
    /// body file ([`super::collision::file`]) for the chain from `base` to
    /// `tip`; `None` where the preset has no geometry.
    pub body: Option<&'static str>,
    /// The joint-limit sets a scene may select (`[robot] limits`): the
    /// file's name and text ([`super::limit_sets`]), and the set the URDF's
    /// limits are; `None` where the URDF's limits are the only ones.
    pub limits: Option<(&'static str, &'static str, &'static str)>,
}

/// The right arm of the humanoid TEO, from its public `OpenRAVE` model (see
/// `models/teo.urdf`).
pub const TEO: Preset = Preset {
    name: "teo",
    description: "the right arm of the humanoid TEO",
    urdf: include_str!("../../models/teo.urdf"),
    base: "world",
    tip: "right_wrist_frontal_link",
    // The hand-held object of the reference CGDA scenes; the bare
    // gripper's TCP would be (0, 0, -0.2).
    tool: [0.0, 0.008_92, -0.2672],
    // The three shoulder joints and the elbow place the hand.
    guided: &[
        "FrontalRightShoulder",
        "SagittalRightShoulder",
        "AxialRightShoulder",
        "FrontalRightElbow",
    ],
    // The workspace in front of the robot: negative frontal = arm forward,
    // negative sagittal = arm out, negative elbow = forearm forward.
    guide_ranges_deg: &[
        ("FrontalRightShoulder", -70.0, 0.0),
        ("SagittalRightShoulder", -40.0, 0.0),
        ("AxialRightShoulder", -45.0, 45.0),
        ("FrontalRightElbow", -80.0, -10.0),
        ("AxialRightWrist", -60.0, 60.0),
        ("FrontalRightWrist", -60.0, 30.0),
    ],
    // An assumption: TEO's drivers publish no acceleration limit. 100
    // deg/s² reaches the 30 deg/s speed limit in 0.3 s: a third of the
    // 300 deg/s² (full speed in 0.1 s) past which it is not credible for
    // these joints, and above the 67 deg/s² the simulated guide itself
    // reaches with the embedded tasks' settings.
    acceleration_deg_s2: Some(100.0),
    // TEO's public meshes (roboticslab-uc3m/teo-bullet-models), fitted by
    // tools/teo_body.py; see models/teo-body.toml for the provenance.
    body: Some(include_str!("../../models/teo-body.toml")),
    // TEO's drivers' limits (the URDF's, the default) and teo-bullet-models'
    // hard limits, with their sources in the file.
    limits: Some((
        "models/teo-limits.toml",
        include_str!("../../models/teo-limits.toml"),
        "drives",
    )),
};

/// Every embedded robot.
pub const PRESETS: &[&Preset] = &[&TEO];

impl Preset {
    /// The preset called `name` (case-insensitive).
    ///
    /// # Errors
    /// [`Error::UnknownPreset`], listing the presets there are.
    pub fn named(name: &str) -> Result<&'static Self> {
        PRESETS
            .iter()
            .copied()
            .find(|p| p.name.eq_ignore_ascii_case(name))
            .ok_or_else(|| Error::UnknownPreset {
                name: name.to_owned(),
                available: PRESETS
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The chain from `base` (default: the preset's) to `tip` (default: the
    /// preset's), with `tool` or, when the tip is the preset's, its tool
    /// point (the tip's origin otherwise).
    ///
    /// # Errors
    /// As [`parse_chain`], for links the model lacks;
    /// [`Error::InvalidValue`] for a non-finite `tool`.
    pub fn chain(
        &self,
        base: Option<&str>,
        tip: Option<&str>,
        tool: Option<[f64; 3]>,
    ) -> Result<Chain> {
        let tip = tip.unwrap_or(self.tip);
        let chain = parse_chain(
            self.urdf,
            &format!("embedded {} model", self.name),
            Some(base.unwrap_or(self.base)),
            Some(tip),
        )?;
        let default_tool = if tip == self.tip { self.tool } else { [0.0; 3] };
        chain.with_tool(tool.unwrap_or(default_tool))
    }

    /// The capsules of the preset's body that `chain` carries: none when
    /// the preset has no body or the chain starts elsewhere than the
    /// preset's base (the capsules count joints from it); those beyond a
    /// shorter chain's joints are left to [`crate::scene::Body`] to drop.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] if the embedded body file is not valid.
    pub fn capsules(&self, chain: &Chain) -> Result<Vec<super::collision::Capsule>> {
        match self.body {
            Some(text) if chain.base() == self.base => {
                let file = super::collision::file::BodyFile::parse(
                    text,
                    &format!("embedded {} body", self.name),
                )?;
                Ok(file.capsules())
            }
            _ => Ok(Vec::new()),
        }
    }

    /// The via-point range of `joint` in radians, if the preset gives one.
    #[must_use]
    pub fn guide_range(&self, joint: &str) -> Option<(f64, f64)> {
        self.guide_ranges_deg
            .iter()
            .find(|r| r.0 == joint)
            .map(|&(_, lo, hi)| (lo.to_radians(), hi.to_radians()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_loads_and_names_joints_of_its_chain() {
        for p in PRESETS {
            let chain = p.chain(None, None, None).unwrap();
            assert_eq!(chain.tool(), p.tool);
            for name in p
                .guided
                .iter()
                .chain(p.guide_ranges_deg.iter().map(|r| &r.0))
            {
                assert!(chain.joint_index(name, p.name).is_ok(), "{name}");
            }
            for &(name, lo, hi) in p.guide_ranges_deg {
                assert!(lo < hi, "{name}");
            }
        }
    }

    #[test]
    fn lookup_is_case_insensitive_and_lists_presets() {
        assert_eq!(Preset::named("TEO").unwrap().name, "teo");
        let e = Preset::named("ur5").unwrap_err().to_string();
        assert!(e.contains("ur5") && e.contains("teo"), "{e}");
    }

    #[test]
    fn another_tip_has_no_hand() {
        let chain = TEO
            .chain(None, Some("right_elbow_frontal_link"), None)
            .unwrap();
        assert_eq!(chain.tool(), [0.0; 3]);
        assert_eq!(chain.dof(), 4);
        let tool = [0.1, 0.2, 0.3];
        assert_eq!(TEO.chain(None, None, Some(tool)).unwrap().tool(), tool);
    }
}
