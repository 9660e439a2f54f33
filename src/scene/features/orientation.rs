//! `kind = "orientation"`: the tool frame's orientation, compared by the
//! angle of the rotation between the measured frame and the target's.
//!
//! ## What is measured
//! The tool frame is the chain's tip frame (the `tip` link's frame with the
//! chain's fixed tip offset; the tool point is a point in it, so it does not
//! change the orientation). Its rotation R in the world frame (the chain's
//! base) comes from the forward kinematics of the state's joints at its last
//! sample, like the position feature's tool point, as a unit Hamilton
//! quaternion q = (x, y, z, w) ([`crate::robot::kinematics::Pose::quaternion`]).
//!
//! The columns describe R·R₀ᵀ, the rotation (in world axes) that carries a
//! reference orientation R₀ to the tool's: with the default reference, the
//! identity, that is the tool frame's own orientation in the world frame, as
//! an arm's Cartesian log gives it. In quaternions it is q ⊗ q₀⁻¹, written
//! with w ≥ 0, in one of two forms (`form`):
//! - `"rotation_vector"` (the default): `rx_deg, ry_deg, rz_deg`, the
//!   rotation vector (unit axis × angle, the angle in [0°, 180°]) in
//!   degrees: SciPy's `Rotation.as_rotvec(degrees=True)`. A log with an axis
//!   (ax, ay, az) and an angle θ gives it as θ·(ax, ay, az); a log in radians
//!   named `rx_rad, …` is converted on read by `--units deg`.
//! - `"quaternion"`: `qx, qy, qz, qw` (w ≥ 0), SciPy's `Rotation.as_quat()`
//!   up to that sign.
//!
//! ## The cost
//! The search's cost is √(Σ over features of each one's squared distance):
//! for position columns the squared difference in mm, and for this feature
//! (weight · θ)², θ being the angle in degrees of the rotation between the
//! measured frame and the target's (the geodesic distance on the rotation
//! group, 2·atan2(|v|, |w|) of q_target⁻¹ ⊗ q_measured). The target's values
//! are decoded as a rotation whatever their size: a rotation vector of any
//! length, a quaternion of any non-zero norm (normalized; q and −q are the
//! same rotation). So the cost is that of the rotations, not of their
//! coordinates: it does not jump where the rotation vector flips, and it is
//! the same in both forms. Mixing millimetres and degrees in one ε is the
//! user's weighting: `weight` (default 1, so 1° counts as 1 mm) is how many
//! of the other columns' units one degree is worth; ε applies to the whole
//! cost.
//!
//! ## Where the representation still matters: 180°
//! A rotation vector flips where the angle passes 180° (r and a vector of
//! length 360° − |r| the other way are the same rotation), and a w ≥ 0
//! quaternion flips its sign there. The search's cost does not care, but
//! generalizing does: `cgda generalize` averages and interpolates columns,
//! and the average of 179° about an axis and 179° about its opposite is no
//! rotation at all. A tool pointing down (a UR5 wiping a table) is 180° from
//! the world frame, exactly there. So: recordings within
//! [`crate::series::FLIP_MARGIN_DEG`] of 180° are warned about when
//! generalized (see [`crate::series::rotation_flips`]), and the cure is a
//! `reference` near the task's orientations (the start pose's quaternion,
//! which `cgda robot fk` prints), with the recordings' rotation vectors made
//! relative to it (SciPy: `(Rotation.from_rotvec(r, degrees=True) *
//! R0.inv()).as_rotvec(degrees=True)`), so that the angles stay far from
//! 180°. A quaternion target whose norm is under [`MIN_TARGET_NORM`] (an
//! average of quaternions of opposite signs) is refused.
//!
//! ## Bounds
//! The search's exact pruning ([`crate::task`]'s bounds) has no bound for
//! this kind: it contributes 0 to the lower bound, which stays a lower bound
//! of the whole cost.

use serde::Deserialize;

use super::{Feature, Sample};

/// A quaternion target shorter than this is refused (see the module docs).
pub const MIN_TARGET_NORM: f64 = 0.5;

/// The `[[features]]` fields of an orientation feature.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrientationSpec {
    /// `"rotation_vector"` (default) or `"quaternion"`.
    pub form: Option<String>,
    /// The reference orientation R₀, a quaternion `[x, y, z, w]` in the
    /// world frame (normalized here); the identity by default.
    pub reference: Option<Vec<f64>>,
    /// What one degree is worth in the cost, in the other columns' units
    /// (mm); 1 by default.
    pub weight: Option<f64>,
}

/// How the orientation is written in columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// `rx_deg, ry_deg, rz_deg`.
    RotationVector,
    /// `qx, qy, qz, qw`.
    Quaternion,
}

/// The tool frame's orientation relative to a reference (see the module
/// docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Orientation {
    /// The columns' form.
    pub form: Form,
    /// The reference orientation, a unit quaternion `[x, y, z, w]`.
    pub reference: [f64; 4],
    /// Cost per degree.
    pub weight: f64,
}

/// The Hamilton product a ⊗ b of quaternions `[x, y, z, w]`.
#[must_use]
pub fn multiply(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + bw * ax + ay * bz - az * by,
        aw * by + bw * ay + az * bx - ax * bz,
        aw * bz + bw * az + ax * by - ay * bx,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

fn conjugate([x, y, z, w]: [f64; 4]) -> [f64; 4] {
    [-x, -y, -z, w]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The rotation vector, degrees, of a unit quaternion: the angle
/// 2·atan2(|v|, |w|) in [0°, 180°] along v (of the w ≥ 0 sign).
#[must_use]
pub fn rotation_vector(q: [f64; 4]) -> [f64; 3] {
    let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
    let v = [q[0] * sign, q[1] * sign, q[2] * sign];
    let s = norm(&v);
    if s == 0.0 {
        return [0.0; 3];
    }
    let angle = 2.0 * s.atan2(q[3] * sign);
    v.map(|c| (c * angle / s).to_degrees())
}

/// The unit quaternion of a rotation vector in degrees, of any length.
#[must_use]
pub fn from_rotation_vector(r: [f64; 3]) -> [f64; 4] {
    let r = r.map(f64::to_radians);
    let angle = norm(&r);
    if angle == 0.0 {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let k = (angle / 2.0).sin() / angle;
    [r[0] * k, r[1] * k, r[2] * k, (angle / 2.0).cos()]
}

/// The angle, degrees, of the rotation between two orientations given as
/// quaternions of any non-zero norms: 2·atan2(|v|, |w|) of a⁻¹ ⊗ b, in
/// [0°, 180°]; q and −q are the same orientation.
#[must_use]
pub fn angle_between(a: [f64; 4], b: [f64; 4]) -> f64 {
    let d = multiply(conjugate(a), b);
    (2.0 * norm(&d[..3]).atan2(d[3].abs())).to_degrees()
}

impl Orientation {
    /// The orientation the values of this feature's columns describe,
    /// relative to the reference (a quaternion, not necessarily of unit
    /// norm).
    fn decode(&self, values: &[f64]) -> [f64; 4] {
        match self.form {
            Form::RotationVector => from_rotation_vector([values[0], values[1], values[2]]),
            Form::Quaternion => [values[0], values[1], values[2], values[3]],
        }
    }
}

impl Feature for Orientation {
    type Spec = OrientationSpec;
    // The pose comes from the state's joints (the sample's).
    type State = ();

    fn from_spec(spec: OrientationSpec) -> Result<Self, String> {
        let form = match spec.form.as_deref() {
            None | Some("rotation_vector") => Form::RotationVector,
            Some("quaternion") => Form::Quaternion,
            Some(other) => {
                return Err(format!(
                    "form `{other}` is not \"rotation_vector\" (rx_deg, ry_deg, rz_deg) or \"quaternion\" (qx, qy, qz, qw)"
                ));
            }
        };
        let reference = match spec.reference {
            None => [0.0, 0.0, 0.0, 1.0],
            Some(q) => {
                let n = norm(&q);
                if q.len() != 4 || !(n.is_finite() && n > 1e-9) {
                    return Err(format!(
                        "reference {q:?} must be a quaternion [x, y, z, w] of finite, non-zero norm (the start pose's, from `cgda robot fk`)"
                    ));
                }
                [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
            }
        };
        let weight = spec.weight.unwrap_or(1.0);
        if !(weight.is_finite() && weight > 0.0) {
            return Err(format!(
                "weight ({weight}) must be a positive number: what one degree is worth in the cost, in the other columns' units (1: 1° counts as 1 mm)"
            ));
        }
        Ok(Self {
            form,
            reference,
            weight,
        })
    }

    fn columns(&self) -> Vec<String> {
        match self.form {
            Form::RotationVector => vec!["rx_deg".into(), "ry_deg".into(), "rz_deg".into()],
            Form::Quaternion => vec!["qx".into(), "qy".into(), "qz".into(), "qw".into()],
        }
    }

    // Nothing to observe: the values are the last sample's pose.
    fn unaffected(&self, _point: [f64; 3], _reach: f64, (): &()) -> bool {
        true
    }

    fn measure(&self, at: &Sample<'_>, (): &(), out: &mut [f64]) {
        let q = multiply(at.quaternion(), conjugate(self.reference));
        match self.form {
            Form::RotationVector => out.copy_from_slice(&rotation_vector(q)),
            Form::Quaternion => {
                let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
                let n = norm(&q);
                for (o, c) in out.iter_mut().zip(q) {
                    *o = sign * c / n;
                }
            }
        }
    }

    fn is_euclidean(&self) -> bool {
        false
    }

    fn distance_squared(&self, measured: &[f64], target: &[f64]) -> f64 {
        let angle = self.weight * angle_between(self.decode(target), self.decode(measured));
        angle * angle
    }

    fn check_target(&self, target: &[f64]) -> Result<(), String> {
        let columns = self.columns();
        if let Some((name, v)) = columns.iter().zip(target).find(|(_, v)| !v.is_finite()) {
            return Err(format!("{name} is {v}, not a number"));
        }
        if self.form == Form::Quaternion {
            let n = norm(target);
            if n < MIN_TARGET_NORM {
                return Err(format!(
                    "the quaternion (qx, qy, qz, qw) = {target:?} has norm {n:.3}, under {MIN_TARGET_NORM}: an average of quaternions of opposite signs (q and -q are one rotation)? Give the recordings' quaternions one sign throughout (each nearest the previous sample's) before generalizing"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{self, kinematics, parse_chain};

    fn spec(
        form: Option<&str>,
        reference: Option<[f64; 4]>,
        weight: Option<f64>,
    ) -> OrientationSpec {
        OrientationSpec {
            form: form.map(str::to_owned),
            reference: reference.map(Vec::from),
            weight,
        }
    }

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn rotation_vectors_of_known_rotations() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // 90° about z, 180° about x, none.
        assert!(close(
            &rotation_vector([0.0, 0.0, h, h]),
            &[0.0, 0.0, 90.0],
            1e-12
        ));
        assert!(close(
            &rotation_vector([1.0, 0.0, 0.0, 0.0]),
            &[180.0, 0.0, 0.0],
            1e-12
        ));
        assert_eq!(rotation_vector([0.0, 0.0, 0.0, 1.0]), [0.0; 3]);
        // The w < 0 sign is the same rotation.
        assert!(close(
            &rotation_vector([0.0, 0.0, -h, -h]),
            &[0.0, 0.0, 90.0],
            1e-12
        ));
        // Tiny angles keep their precision.
        let tiny = from_rotation_vector([1e-9, 0.0, 0.0]);
        assert!(close(&rotation_vector(tiny), &[1e-9, 0.0, 0.0], 1e-24));
        // Round trips below 180°; a vector past 180° is the shorter one the
        // other way.
        for r in [[10.0, -20.0, 30.0], [0.0, 179.0, 0.0], [-50.0, 60.0, 120.0]] {
            assert!(
                close(&rotation_vector(from_rotation_vector(r)), &r, 1e-9),
                "{r:?}"
            );
        }
        assert!(close(
            &rotation_vector(from_rotation_vector([0.0, 0.0, 270.0])),
            &[0.0, 0.0, -90.0],
            1e-9
        ));
    }

    #[test]
    fn the_angle_between_frames_is_the_rotation_group_distance() {
        let a = from_rotation_vector([0.0, 0.0, 179.0]);
        let b = from_rotation_vector([0.0, 0.0, -179.0]);
        // 2° apart, though their rotation vectors are 358° apart.
        assert!((angle_between(a, b) - 2.0).abs() < 1e-9);
        assert!((angle_between(a, b.map(|c| -3.0 * c)) - 2.0).abs() < 1e-9);
        assert!(angle_between(a, a) < 1e-12);
        let f = Orientation::from_spec(spec(None, None, Some(2.5))).unwrap();
        let d = f.distance_squared(&[0.0, 0.0, 179.0], &[0.0, 0.0, -179.0]);
        assert!((d - 25.0).abs() < 1e-6, "{d}");
        let q = Orientation::from_spec(spec(Some("quaternion"), None, None)).unwrap();
        let d = q.distance_squared(&a, &b.map(|c| -c));
        assert!((d - 4.0).abs() < 1e-6, "{d}");
    }

    #[test]
    fn spec_fields_are_checked() {
        let f = Orientation::from_spec(spec(None, None, None)).unwrap();
        assert_eq!(f.columns(), ["rx_deg", "ry_deg", "rz_deg"]);
        assert_eq!((f.reference, f.weight), ([0.0, 0.0, 0.0, 1.0], 1.0));
        let f = Orientation::from_spec(spec(Some("quaternion"), Some([0.0, 0.0, 0.0, 2.0]), None))
            .unwrap();
        assert_eq!(f.columns(), ["qx", "qy", "qz", "qw"]);
        assert_eq!(f.reference, [0.0, 0.0, 0.0, 1.0]);
        let e = Orientation::from_spec(spec(Some("euler"), None, None)).unwrap_err();
        assert!(
            e.contains("form `euler`") && e.contains("rotation_vector"),
            "{e}"
        );
        let e = Orientation::from_spec(spec(None, Some([0.0; 4]), None)).unwrap_err();
        assert!(e.contains("reference [0.0, 0.0, 0.0, 0.0]"), "{e}");
        let e =
            Orientation::from_spec(spec(None, Some([f64::NAN, 0.0, 0.0, 1.0]), None)).unwrap_err();
        assert!(e.contains("reference [NaN"), "{e}");
        for w in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            let e = Orientation::from_spec(spec(None, None, Some(w))).unwrap_err();
            assert!(e.starts_with("weight ("), "{e}");
        }
    }

    #[test]
    fn targets_that_cannot_be_compared_are_refused() {
        let f = Orientation::from_spec(spec(Some("quaternion"), None, None)).unwrap();
        assert!(f.check_target(&[0.0, 0.0, 0.6, 0.0]).is_ok());
        let e = f.check_target(&[0.1, 0.0, 0.2, 0.1]).unwrap_err();
        assert!(
            e.contains("norm 0.245") && e.contains("opposite signs"),
            "{e}"
        );
        let e = f.check_target(&[0.1, f64::NAN, 0.2, 0.1]).unwrap_err();
        assert_eq!(e, "qy is NaN, not a number");
        let r = Orientation::from_spec(spec(None, None, None)).unwrap();
        assert!(r.check_target(&[0.0, 0.0, 0.0]).is_ok());
        assert!(
            r.check_target(&[400.0, 0.0, 0.0]).is_ok(),
            "any length is a rotation"
        );
    }

    /// SciPy's `as_rotvec`/`as_quat` of Pinocchio's tip rotations, for
    /// random configurations (`tools/orientation_golden.py`), against the
    /// feature's measure of the same configurations.
    fn check_golden(csv: &str, chain: &robot::Chain) {
        let relative = Orientation::from_spec(spec(None, Some(REFERENCE), None)).unwrap();
        let world = Orientation::from_spec(spec(None, None, None)).unwrap();
        let quat = Orientation::from_spec(spec(Some("quaternion"), None, None)).unwrap();
        let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let dof = chain.dof();
        assert_eq!(header[..dof], chain.joint_names().collect::<Vec<_>>()[..]);
        assert_eq!(
            header[dof..],
            [
                "rx_deg",
                "ry_deg",
                "rz_deg",
                "qx",
                "qy",
                "qz",
                "qw",
                "rel_rx_deg",
                "rel_ry_deg",
                "rel_rz_deg"
            ]
        );
        let mut rows = 0;
        for line in lines {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let q = &v[..dof];
            let at = Sample::new(kinematics::tool_point(chain, q), chain, q);
            let mut out = [0.0; 4];
            world.measure(&at, &(), &mut out[..3]);
            // Components to 1e-9°, except where the vector flips (SciPy may
            // take the other sign at 180°): there, the same rotation.
            let angle = norm(&v[dof..dof + 3]);
            if angle < 179.9 {
                assert!(close(&out[..3], &v[dof..dof + 3], 1e-9), "{line}: {out:?}");
            }
            assert!(
                angle_between(
                    from_rotation_vector([out[0], out[1], out[2]]),
                    from_rotation_vector([v[dof], v[dof + 1], v[dof + 2]])
                ) < 1e-9
            );
            quat.measure(&at, &(), &mut out);
            let mut expected = v[dof + 3..dof + 7].to_vec();
            if expected[3] < 0.0 {
                for c in &mut expected {
                    *c = -*c;
                }
            }
            assert!(close(&out, &expected, 1e-9), "{line}: {out:?}");
            relative.measure(&at, &(), &mut out[..3]);
            if norm(&v[dof + 7..]) < 179.9 {
                assert!(close(&out[..3], &v[dof + 7..], 1e-9), "{line}: {out:?}");
            }
            rows += 1;
        }
        assert_eq!(rows, 100);
    }

    /// The reference of the goldens' relative columns: 180° about x (a tool
    /// pointing down), the script's `REFERENCE`.
    const REFERENCE: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

    #[test]
    fn measures_match_scipy_on_teo() {
        check_golden(
            include_str!("../../../tests/fixtures/orientation_teo.csv"),
            &robot::teo(),
        );
    }

    #[test]
    fn measures_match_scipy_on_the_ur5() {
        let chain = parse_chain(
            include_str!("../../../tests/fixtures/ur5.urdf"),
            "ur5.urdf",
            None,
            Some("tool0"),
        )
        .unwrap();
        check_golden(
            include_str!("../../../tests/fixtures/orientation_ur5.csv"),
            &chain,
        );
    }
}
