//! `cgda.Robot`: a kinematic chain (an embedded preset or a URDF) with
//! forward kinematics on arrays of configurations and damped
//! least-squares inverse kinematics (`cgda::robot::ik`).

use std::path::PathBuf;

use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use cgda::robot::{self, Chain, Preset, RobotSource, ik, kinematics};

use crate::convert::{error, invalid, matrix, vector};

/// A serial chain from a base link to a tip link, with a tool point in the
/// tip frame. Joint values are radians (metres for prismatic joints);
/// positions are metres in the base frame.
#[pyclass(frozen, module = "cgda")]
pub(crate) struct Robot {
    pub(crate) chain: Chain,
}

impl Robot {
    /// A chain's configuration from Python, checked to have one value per
    /// joint.
    fn configuration(&self, values: Vec<f64>, what: &str) -> PyResult<Vec<f64>> {
        if values.len() == self.chain.dof() {
            Ok(values)
        } else {
            Err(invalid(format!(
                "{what}: {} values for {} joints ({}); give one per joint",
                values.len(),
                self.chain.dof(),
                self.joint_names().join(", ")
            )))
        }
    }
}

#[pymethods]
impl Robot {
    /// TEO's right arm (the embedded preset `teo`), its tool point the
    /// hand-held object.
    #[staticmethod]
    fn teo() -> Self {
        Self {
            chain: robot::teo(),
        }
    }

    /// An embedded robot by name (`teo`), with optional `base`, `tip` and
    /// `tool` (x, y, z metres in the tip frame) over the preset's.
    #[staticmethod]
    #[pyo3(signature = (name, base=None, tip=None, tool=None))]
    fn preset(
        name: &str,
        base: Option<&str>,
        tip: Option<&str>,
        tool: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let preset = Preset::named(name).map_err(error)?;
        let chain = robot::load(&RobotSource::Preset(preset), base, tip, tool).map_err(error)?;
        Ok(Self { chain })
    }

    /// A chain of a URDF file from `base` (default: the root link) to `tip`
    /// (default: the only leaf), with the tool point `tool` (x, y, z
    /// metres in the tip frame; default: the tip's origin). Meshes are not
    /// needed.
    #[staticmethod]
    #[pyo3(signature = (path, base=None, tip=None, tool=None))]
    fn from_urdf(
        path: PathBuf,
        base: Option<&str>,
        tip: Option<&str>,
        tool: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let chain = robot::load(&RobotSource::Urdf(&path), base, tip, tool).map_err(error)?;
        Ok(Self { chain })
    }

    /// The robot's name in its URDF.
    #[getter]
    fn name(&self) -> String {
        self.chain.robot().to_owned()
    }

    /// The base link: its frame is the world.
    #[getter]
    fn base(&self) -> String {
        self.chain.base().to_owned()
    }

    /// The tip link.
    #[getter]
    fn tip(&self) -> String {
        self.chain.tip().to_owned()
    }

    /// The tool point in the tip frame, metres.
    #[getter]
    fn tool(&self) -> (f64, f64, f64) {
        let [x, y, z] = self.chain.tool();
        (x, y, z)
    }

    /// Number of moving joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The moving joints' names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joint_names().map(str::to_owned).collect()
    }

    /// Position limits, (joints × 2): lower and upper, radians (metres);
    /// `-inf, inf` for a continuous joint.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let values = self
            .chain
            .joints()
            .iter()
            .flat_map(|j| [j.lower(), j.upper()])
            .collect();
        matrix(py, values, 2)
    }

    /// Speed limits, rad/s (m/s); `inf` where the URDF gives none.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let values: Vec<f64> = self
            .chain
            .joints()
            .iter()
            .map(cgda::robot::Joint::velocity)
            .collect();
        vector(py, &values)
    }

    /// Forward kinematics of configurations `q`, (n × joints) or one
    /// configuration (joints,): returns `(positions, quaternions)`, the tool
    /// point (n × 3, metres, base frame) and the tip orientation as unit
    /// quaternions `qx, qy, qz, qw` with `qw ≥ 0` (n × 4); 1-D results for a
    /// 1-D `q`. The same values as `cgda robot fk`.
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let dof = self.chain.dof();
        let shape = q.shape().to_vec();
        let single = match shape.as_slice() {
            [n] if *n == dof => true,
            [_, n] if *n == dof => false,
            _ => {
                return Err(invalid(format!(
                    "q: shape {shape:?}; expected (n, {dof}) or ({dof},), one column per joint ({})",
                    self.joint_names().join(", ")
                )));
            }
        };
        let values: Vec<f64> = q.as_array().iter().copied().collect();
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(invalid(format!(
                "q: row {}, joint {}: {} is not a finite joint value",
                i / dof,
                self.joint_names()[i % dof],
                values[i]
            )));
        }
        let chain = &self.chain;
        let (positions, quaternions): (Vec<f64>, Vec<f64>) = py.detach(|| {
            let mut p = Vec::with_capacity(values.len() / dof.max(1) * 3);
            let mut r = Vec::with_capacity(values.len() / dof.max(1) * 4);
            for config in values.chunks(dof.max(1)) {
                let pose = kinematics::pose(chain, config);
                p.extend(pose.position);
                r.extend(pose.quaternion());
            }
            (p, r)
        });
        let (positions, quaternions) = if single {
            (
                numpy::PyArray1::from_vec(py, positions).into_any(),
                numpy::PyArray1::from_vec(py, quaternions).into_any(),
            )
        } else {
            (
                matrix(py, positions, 3).into_any(),
                matrix(py, quaternions, 4).into_any(),
            )
        };
        PyTuple::new(py, [positions, quaternions])
    }

    /// Inverse kinematics of the tool point: moves it to `target` (x, y, z
    /// metres, base frame) from `seed` (default: every joint at 0, clamped
    /// to its limits), within the joint limits, moving only the joints
    /// marked in `free` (default: all), by damped least squares with
    /// restarts (`cgda::robot::ik`). Returns `(q, error)`: the closest
    /// configuration found and its distance to the target, metres.
    #[pyo3(signature = (target, seed=None, free=None, damping=0.02, iterations=200, starts=8, tolerance=1e-5))]
    // The library's options, one keyword each.
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: [f64; 3],
        seed: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
        free: Option<Vec<bool>>,
        damping: f64,
        iterations: usize,
        starts: usize,
        tolerance: f64,
    ) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, f64)> {
        if target.iter().any(|v| !v.is_finite()) {
            return Err(invalid(format!(
                "target: {target:?} is not three finite numbers (metres)"
            )));
        }
        if !(damping.is_finite() && damping > 0.0) {
            return Err(invalid(format!(
                "damping: must be a positive number of metres, got {damping}"
            )));
        }
        if iterations == 0 || starts == 0 {
            return Err(invalid("iterations and starts: must be at least 1"));
        }
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(invalid(format!(
                "tolerance: must be a non-negative number of metres, got {tolerance}"
            )));
        }
        let seed = match seed {
            Some(s) => self.configuration(s.as_array().iter().copied().collect(), "seed")?,
            None => self
                .chain
                .joints()
                .iter()
                .map(|j| 0f64.clamp(j.lower(), j.upper()))
                .collect(),
        };
        if seed.iter().any(|v| !v.is_finite()) {
            return Err(invalid("seed: every joint value must be finite"));
        }
        if let Some(f) = &free
            && f.len() != self.chain.dof()
        {
            return Err(invalid(format!(
                "free: {} flags for {} joints; give one per joint",
                f.len(),
                self.chain.dof()
            )));
        }
        let options = ik::Options {
            damping,
            iterations,
            starts,
            tolerance,
        };
        let chain = &self.chain;
        let solution = py.detach(|| ik::solve(chain, target, &seed, free.as_deref(), &options));
        Ok((vector(py, &solution.q), solution.error))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}: {} → {}, {} joints)",
            self.chain.robot(),
            self.chain.base(),
            self.chain.tip(),
            self.chain.dof()
        )
    }
}
