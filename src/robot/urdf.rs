//! URDF → [`Chain`].

use std::collections::HashMap;

use nalgebra::Rotation3;

use super::{Axis, Chain, Joint, JointKind, Transform};
use crate::error::{Error, Field, Result};

/// Deepest element nesting read. URDF needs about five levels (robot,
/// link, visual, geometry, mesh); the XML parser recurses per level, so a
/// deeper file is refused before it is parsed rather than overflowing the
/// stack.
pub const MAX_XML_DEPTH: usize = 64;

/// Parses URDF text and extracts the chain from `base` down to `tip`.
///
/// `base` defaults to the root link and `tip` to the only leaf link.
/// `source_name` names the text in errors. The tool point is left at the
/// tip link's origin.
///
/// # Errors
/// [`Error::MalformedUrdf`], [`Error::UnknownLink`], [`Error::NoPath`],
/// [`Error::ZeroAxis`], [`Error::UnsupportedJoint`], or
/// [`Error::InvalidParameter`] when the tip is ambiguous, or
/// [`Error::InvalidValue`] when the path has no moving joint, or
/// [`Joint::new`] or [`Chain::new`] refuses what the file says (limits
/// with `lower > upper` or NaN, a NaN speed limit, a non-finite origin);
/// the message then names the file and the joint.
pub fn parse_chain(
    text: &str,
    source_name: &str,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<Chain> {
    let src = || source_name.to_owned();
    check_depth(text, source_name)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::MalformedUrdf {
        source_name: src(),
        message: e.to_string(),
    })?;
    check_names(&robot, source_name)?;
    let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    // child link -> the joint that has it as child
    let parent_joint: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    let check_link = |link: &str| {
        if links.contains(&link) {
            Ok(())
        } else {
            Err(Error::UnknownLink {
                source_name: src(),
                link: link.to_owned(),
                available: links.join(", "),
            })
        }
    };
    let base = match base {
        Some(b) => b,
        None => *links
            .iter()
            .find(|l| !parent_joint.contains_key(*l))
            .ok_or_else(|| Error::MalformedUrdf {
                source_name: src(),
                message: "no root link (every link is some joint's child)".into(),
            })?,
    };
    let tip = match tip {
        Some(t) => t,
        None => default_tip(&robot, &links, source_name)?,
    };
    check_link(base)?;
    check_link(tip)?;

    let path = path_between(&robot, base, tip, source_name)?;
    let mut joints = Vec::new();
    let mut pending = Transform::IDENTITY;
    for j in path {
        check_joint_numbers(j, source_name)?;
        let origin = pending.compose(&transform_of(&j.origin));
        match moving_joint(j, origin, source_name)? {
            Some(joint) => {
                joints.push(joint);
                pending = Transform::IDENTITY;
            }
            None => pending = origin,
        }
    }
    if joints.is_empty() {
        return Err(Error::InvalidValue {
            name: format!("{source_name}: chain `{base}` → `{tip}`"),
            message: "has no moving joint; pick a tip further from the base".into(),
        });
    }
    Chain::new(&robot.name, base, tip, joints, pending, [0.0; 3])
        .map_err(|e| in_file(e, source_name))
}

/// Puts the file's name in front of a constructor's [`Error::InvalidValue`].
fn in_file(e: Error, source_name: &str) -> Error {
    match e {
        Error::InvalidValue { name, message } => Error::InvalidValue {
            name: format!("{source_name}: {name}"),
            message,
        },
        other => other,
    }
}

/// The joints from `base` down to `tip`, base first.
fn path_between<'a>(
    robot: &'a urdf_rs::Robot,
    base: &str,
    tip: &str,
    source_name: &str,
) -> Result<Vec<&'a urdf_rs::Joint>> {
    // child link -> the joint that has it as child
    let parent_joint: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    let mut path = Vec::new();
    let mut ancestors = Vec::new();
    let mut link = tip;
    while link != base {
        let Some(joint) = parent_joint.get(link) else {
            return Err(Error::NoPath {
                source_name: source_name.to_owned(),
                base: base.to_owned(),
                tip: tip.to_owned(),
                ancestors: if ancestors.is_empty() {
                    "none".into()
                } else {
                    ancestors.join(", ")
                },
            });
        };
        path.push(*joint);
        link = joint.parent.link.as_str();
        ancestors.push(link);
        if path.len() > robot.joints.len() {
            return Err(Error::MalformedUrdf {
                source_name: source_name.to_owned(),
                message: format!("the joints above link `{tip}` form a cycle"),
            });
        }
    }
    path.reverse();
    Ok(path)
}

/// The chain joint for a URDF joint, or `None` for a fixed one.
fn moving_joint(j: &urdf_rs::Joint, origin: Transform, source_name: &str) -> Result<Option<Joint>> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => return Ok(None),
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref other => {
            return Err(Error::UnsupportedJoint {
                source_name: source_name.to_owned(),
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            });
        }
    };
    let axis = Axis::from_vector(*j.axis.xyz).ok_or_else(|| Error::ZeroAxis {
        source_name: source_name.to_owned(),
        joint: j.name.clone(),
    })?;
    let (lower, upper) = if kind == JointKind::Continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        // urdf-rs fills an absent `<limit>` with zeros; one written with
        // `velocity` (required) 0 and every other field 0 cannot move either.
        let l = &j.limit;
        if [l.lower, l.upper, l.effort, l.velocity]
            .iter()
            .all(|v| *v == 0.0)
        {
            return Err(Error::InvalidValue {
                name: format!("{source_name}: joint `{}`: limits", j.name),
                message: format!(
                    "a {} joint needs `<limit lower=\"…\" upper=\"…\" effort=\"…\" velocity=\"…\"/>` (URDF requires one; this joint has none, or an all-zero one); for an unlimited rotation use type=\"continuous\"",
                    if kind == JointKind::Prismatic {
                        "prismatic"
                    } else {
                        "revolute"
                    }
                ),
            });
        }
        (l.lower, l.upper)
    };
    // URDF's default velocity of 0 means none was given; NaN goes on to be
    // refused.
    let velocity = if j.limit.velocity <= 0.0 {
        f64::INFINITY
    } else {
        j.limit.velocity
    };
    Joint::new(&j.name, kind, axis, origin, lower, upper, velocity)
        .map(Some)
        .map_err(|e| in_file(e, source_name))
}

fn default_tip<'a>(
    robot: &urdf_rs::Robot,
    links: &[&'a str],
    source_name: &str,
) -> Result<&'a str> {
    let leaves: Vec<&str> = links
        .iter()
        .copied()
        .filter(|l| !robot.joints.iter().any(|j| j.parent.link == *l))
        .collect();
    match leaves.as_slice() {
        [one] => Ok(one),
        _ => Err(Error::InvalidParameter {
            field: Field::Tip,
            message: format!(
                "{source_name} has several leaf links ({}); say which one is the tip",
                leaves.join(", ")
            ),
        }),
    }
}

/// Refuses two links or two joints of one name, and a link that is the
/// child of two joints: the tree would be ambiguous.
fn check_names(robot: &urdf_rs::Robot, source_name: &str) -> Result<()> {
    let malformed = |message: String| Error::MalformedUrdf {
        source_name: source_name.to_owned(),
        message,
    };
    let mut seen = std::collections::HashSet::new();
    for link in &robot.links {
        if !seen.insert(link.name.as_str()) {
            return Err(malformed(format!(
                "link `{}` is defined twice; link names must be unique",
                link.name
            )));
        }
    }
    let mut names = std::collections::HashSet::new();
    let mut parents: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        if !names.insert(j.name.as_str()) {
            return Err(malformed(format!(
                "joint `{}` is defined twice; joint names must be unique",
                j.name
            )));
        }
        if let Some(other) = parents.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(malformed(format!(
                "link `{}` is the child of joints `{other}` and `{}`; a link has one parent joint",
                j.child.link, j.name
            )));
        }
    }
    Ok(())
}

/// Refuses XML nested deeper than [`MAX_XML_DEPTH`] elements. A linear
/// scan of the tags that skips comments, CDATA, processing instructions,
/// declarations and quoted attribute values; it only has to be exact for
/// well-formed XML, which the parser checks afterwards.
fn check_depth(text: &str, source_name: &str) -> Result<()> {
    let bytes = text.as_bytes();
    let skip_past = |from: usize, end: &[u8]| {
        bytes[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(bytes.len(), |i| from + i + end.len())
    };
    let (mut depth, mut i) = (0usize, 0usize);
    while i < bytes.len() {
        if bytes[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &bytes[i..];
        if rest.starts_with(b"<!--") {
            i = skip_past(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_past(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_past(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_past(i + 2, b">");
        } else {
            // A start, end or empty-element tag: find its `>` outside quotes.
            let (mut k, mut quote) = (i + 1, None);
            while k < bytes.len() {
                match (quote, bytes[k]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[k]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                k += 1;
            }
            if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
            } else if bytes[k.min(bytes.len()) - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(Error::MalformedUrdf {
                        source_name: source_name.to_owned(),
                        message: format!(
                            "elements are nested more than {MAX_XML_DEPTH} deep; a URDF needs about 5 levels"
                        ),
                    });
                }
            }
            i = k + 1;
        }
    }
    Ok(())
}

/// Refuses a joint whose origin rotation or axis holds NaN or an
/// infinity, naming the joint and the element.
fn check_joint_numbers(j: &urdf_rs::Joint, source_name: &str) -> Result<()> {
    // Origins' xyz, limits and speeds are checked by `Joint::new`; these two
    // are read before any constructor sees them (a NaN rpy never converges
    // in the rotation, a NaN axis would read as a zero-length one).
    let moving = !matches!(j.joint_type, urdf_rs::JointType::Fixed);
    let checks: [(&str, bool, &[f64]); 2] = [
        ("<origin> rpy", true, &j.origin.rpy[..]),
        ("<axis> xyz", moving, &j.axis.xyz[..]),
    ];
    for (element, applies, values) in checks {
        if applies && !values.iter().all(|v| v.is_finite()) {
            return Err(Error::InvalidValue {
                name: format!("{source_name}: joint `{}` {element}", j.name),
                message: format!("must be finite numbers, got {values:?}"),
            });
        }
    }
    Ok(())
}

pub(super) fn transform_of(pose: &urdf_rs::Pose) -> Transform {
    let [r, p, y] = *pose.rpy;
    let rotation = if r == 0.0 && p == 0.0 && y == 0.0 {
        None
    } else {
        // URDF's rpy is extrinsic X, then Y, then Z: R = Rz(y) Ry(p) Rx(r).
        let m = Rotation3::from_euler_angles(r, p, y).into_inner();
        Some([0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]))
    };
    Transform {
        rotation,
        translation: *pose.xyz,
    }
}

#[cfg(test)]
mod tests {
    use super::super::joint::Direction;
    use super::*;

    const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="a"><visual><geometry><mesh filename="package://missing/a.stl"/></geometry></visual></link>
  <link name="b"/><link name="c"/><link name="d"/><link name="side"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 1" rpy="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="2"/></joint>
  <joint name="fixed" type="fixed"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/></joint>
  <joint name="j2" type="continuous"><parent link="c"/><child link="d"/><axis xyz="1 1 0"/></joint>
  <joint name="s" type="prismatic"><parent link="a"/><child link="side"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <transmission name="t"><type>x</type></transmission>
  <gazebo reference="a"><material>Gazebo/Red</material></gazebo>
</robot>"#;

    #[test]
    fn folds_fixed_joints_and_reads_limits() {
        let chain = parse_chain(ARM, "arm.urdf", None, Some("d")).unwrap();
        assert_eq!(chain.base(), "a");
        assert_eq!(chain.dof(), 2);
        let j2 = &chain.joints()[1];
        assert_eq!(j2.kind(), JointKind::Continuous);
        assert_eq!(j2.origin().translation, [1.0, 0.0, 0.0]);
        assert!(j2.lower().is_infinite() && j2.upper().is_infinite());
        assert!(matches!(j2.axis().direction(), Direction::General(_)));
        assert_eq!(
            (chain.joints()[0].lower(), chain.joints()[0].upper()),
            (-1.0, 1.0)
        );
        assert_eq!(chain.joints()[0].velocity(), 2.0);
        assert!(chain.joints()[0].origin().rotation.is_some());
    }

    #[test]
    fn prismatic_branch() {
        let chain = parse_chain(ARM, "arm.urdf", Some("a"), Some("side")).unwrap();
        assert_eq!(chain.joints()[0].kind(), JointKind::Prismatic);
        assert_eq!(chain.joints()[0].upper(), 0.5);
    }

    #[test]
    fn several_leaves_need_a_tip() {
        let e = parse_chain(ARM, "arm.urdf", None, None).unwrap_err();
        assert!(e.to_string().contains("d, side"), "{e}");
    }

    #[test]
    fn unknown_link() {
        let e = parse_chain(ARM, "arm.urdf", None, Some("hand")).unwrap_err();
        assert!(matches!(e, Error::UnknownLink { .. }), "{e}");
        assert!(e.to_string().contains("a, b, c, d, side"));
    }

    #[test]
    fn no_path_between_branches() {
        let e = parse_chain(ARM, "arm.urdf", Some("side"), Some("d")).unwrap_err();
        assert!(matches!(e, Error::NoPath { .. }), "{e}");
        assert!(e.to_string().contains("c, b, a"), "{e}");
    }

    #[test]
    fn malformed_xml() {
        let e = parse_chain(
            "<robot name=\"x\"><link name=\"a\">",
            "bad.urdf",
            None,
            None,
        )
        .unwrap_err();
        assert!(matches!(e, Error::MalformedUrdf { .. }), "{e}");
        assert!(e.to_string().starts_with("bad.urdf"));
    }

    #[test]
    fn zero_axis() {
        let text = ARM.replace(r#"<axis xyz="1 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
        let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
        assert!(
            matches!(&e, Error::ZeroAxis { joint, .. } if joint == "j2"),
            "{e}"
        );
    }

    #[test]
    fn deep_nesting_is_refused_before_parsing() {
        let nest = |n: usize| {
            format!(
                "<robot name=\"r\">{}{}</robot>",
                "<a>".repeat(n),
                "</a>".repeat(n)
            )
        };
        assert!(check_depth(&nest(MAX_XML_DEPTH - 1), "x").is_ok());
        let e = parse_chain(&nest(20_000), "deep.urdf", None, None).unwrap_err();
        assert!(
            matches!(e, Error::MalformedUrdf { .. })
                && e.to_string().contains("nested more than 64"),
            "{e}"
        );
        // Comments, CDATA, declarations, empty elements and quoted `>` add
        // no depth.
        let text = format!(
            "<?xml version=\"1.0\"?><!DOCTYPE robot><robot name=\"a>b\">{}</robot>",
            "<!-- <a> --><![CDATA[<a>]]><a x='>'/><b/>".repeat(100)
        );
        assert!(check_depth(&text, "x").is_ok());
        assert!(check_depth(ARM, "arm.urdf").is_ok());
    }

    #[test]
    fn non_finite_numbers_are_refused_naming_the_joint() {
        for (from, to, element) in [
            (
                r#"rpy="0 0 0.5""#,
                r#"rpy="nan 0 0.5""#,
                "`j1` <origin> rpy",
            ),
            // The rest reach `Joint::new`, which names the field.
            (r#"xyz="0 0 1""#, r#"xyz="0 inf 1""#, "`j1`: origin"),
            (r#"lower="-1""#, r#"lower="nan""#, "`j1`: limits"),
            (r#"velocity="2""#, r#"velocity="nan""#, "`j1`: velocity"),
        ] {
            let text = ARM.replacen(from, to, 1);
            let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
            assert!(e.to_string().contains(element), "{e}");
        }
    }

    #[test]
    fn a_movable_joint_needs_limits_and_names_are_unique() {
        let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="2"/>"#;
        let e = parse_chain(&ARM.replace(limit, ""), "arm.urdf", None, Some("d")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("arm.urdf: joint `j1`: limits: a revolute joint needs `<limit"),
            "{e}"
        );
        let prismatic = r#"<limit lower="0" upper="0.5" effort="1" velocity="1"/>"#;
        let e = parse_chain(
            &ARM.replace(prismatic, ""),
            "arm.urdf",
            Some("a"),
            Some("side"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("a prismatic joint needs"), "{e}");
        // A continuous joint is unlimited by definition (j2 has no <limit>).
        assert!(parse_chain(ARM, "arm.urdf", None, Some("d")).is_ok());
        for (from, to, says) in [
            (
                r#"joint name="s""#,
                r#"joint name="j1""#,
                "joint `j1` is defined twice",
            ),
            (
                r#"<link name="side"/>"#,
                r#"<link name="side"/><link name="b"/>"#,
                "link `b` is defined twice",
            ),
            (
                r#"<child link="side"/>"#,
                r#"<child link="d"/>"#,
                "link `d` is the child of joints `j2` and `s`",
            ),
        ] {
            let text = ARM.replacen(from, to, 1);
            assert_ne!(text, ARM, "{from}");
            let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
            assert!(
                matches!(e, Error::MalformedUrdf { .. }) && e.to_string().contains(says),
                "{e} (wanted {says})"
            );
        }
    }

    #[test]
    fn fixed_only_chain_is_refused() {
        let e = parse_chain(ARM, "arm.urdf", Some("b"), Some("c")).unwrap_err();
        assert!(e.to_string().contains("no moving joint"), "{e}");
    }

    #[test]
    fn bad_limits_name_the_file_and_the_joint() {
        let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="2"/>"#;
        for (bad, field, says) in [
            (
                r#"lower="2" upper="1""#,
                "limits",
                "lower 2 is above upper 1",
            ),
            (r#"lower="NaN" upper="1""#, "limits", "NaN"),
            (r#"lower="-1" upper="nan""#, "limits", "NaN"),
        ] {
            let text = ARM.replace(limit, &limit.replace(r#"lower="-1" upper="1""#, bad));
            let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
            assert!(
                matches!(&e, Error::InvalidValue { name, .. } if name == &format!("arm.urdf: joint `j1`: {field}")),
                "{e}"
            );
            assert!(e.to_string().contains(says), "{e}");
        }
        let text = ARM.replace(
            limit,
            &limit.replace(r#"velocity="2""#, r#"velocity="NaN""#),
        );
        let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
        assert!(
            e.to_string().starts_with("arm.urdf: joint `j1`: velocity"),
            "{e}"
        );
        // URDF's velocity="0" means none was given: no speed limit.
        let text = ARM.replace(limit, &limit.replace(r#"velocity="2""#, r#"velocity="0""#));
        let chain = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap();
        assert_eq!(chain.joints()[0].velocity(), f64::INFINITY);
    }

    #[test]
    fn a_non_finite_origin_names_the_file_and_the_joint() {
        let text = ARM.replace(r#"<origin xyz="1 0 0"/>"#, r#"<origin xyz="1 inf 0"/>"#);
        let e = parse_chain(&text, "arm.urdf", None, Some("d")).unwrap_err();
        assert!(
            e.to_string().starts_with("arm.urdf: joint `j2`: origin"),
            "{e}"
        );
    }
}
