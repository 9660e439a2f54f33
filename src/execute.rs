//! Stage 3: executing primitive sequences in a scene.
//!
//! ## Semantics
//! - A sequence of primitive ids runs from the scene's initial state.
//! - Primitive p's samples are relative offsets `Δ_p[0..m]` (`Δ_p[0] = 0`).
//!   They are added to the configuration at which the previous primitive
//!   ended; sample 0 is that end itself, so it is not repeated. The joint
//!   trajectory is continuous by construction, and joints the library does
//!   not move stay where they are.
//! - Features see the tool point at every sample; "the features after a
//!   sequence" are those of its last sample.
//! - If any sample leaves the joint limits the sequence is infeasible: the
//!   error says which primitive, which joint and which sample.
//! - So is a sample at which the tool point or a link of the arm goes
//!   into one of the scene's obstacles deeper than its margin (see
//!   [`crate::scene::obstacles`]): the error names the part, the obstacle
//!   and the depth. The check runs after the joint limits and before the
//!   features see any sample of the primitive.
//! - The [`State`] after a sequence alone determines everything that
//!   follows: executing P and then C from the state after P gives, bit for
//!   bit, what executing P+C from the start gives. The search relies on it.
//!
//! [`step`] is the kernel both search engines share: one primitive from one
//! state, with the batched forward kinematics of [`crate::robot::kinematics`]
//! over the primitive's samples, no allocation. The samples' sines and
//! cosines come by angle addition from the start configuration's and the
//! offsets' (precomputed when the library is bound): the tool points agree
//! with [`kinematics::tool_point`] to about 1e-15 m, not bit for bit.

use crate::error::{Error, Field, Result};
use crate::primitives::Library;
use crate::robot::kinematics;
use crate::scene::{MAX_JOINTS, Scene, State};
use crate::series::TimeSeries;

/// A library bound to a scene's chain: offsets laid out for the kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    /// Chain index of each library joint.
    pub joints: Vec<usize>,
    /// Samples after sample 0, per primitive (m − 1).
    pub steps: usize,
    /// Sampling rate, Hz.
    pub rate: f64,
    /// Offsets `[primitive][step][library joint]`, steps 1..m.
    deltas: Vec<f64>,
    /// Their sines and cosines, for the angle-addition formulas.
    sin_deltas: Vec<f64>,
    cos_deltas: Vec<f64>,
    count: usize,
}

impl Motions {
    /// Binds `library` to `scene`'s robot. A [`Library`] is checked when
    /// built: it has primitives, all of one length.
    ///
    /// # Errors
    /// [`Error::NotInChain`] when the library moves a joint the chain
    /// lacks.
    pub fn bind(scene: &Scene, library: &Library, source_name: &str) -> Result<Self> {
        let context =
            format!("{source_name} (a library for other joints than the scene's robot has?)");
        let joints = library
            .joints()
            .iter()
            .map(|n| scene.chain.file_joint_index(n, &context))
            .collect::<Result<Vec<_>>>()?;
        let m = library.samples();
        let deltas: Vec<f64> = library
            .primitives()
            .iter()
            .flat_map(|p| p.samples[1..].iter().flatten().copied())
            .collect();
        let (sin_deltas, cos_deltas) = deltas.iter().map(|d| kinematics::sin_cos(*d)).unzip();
        Ok(Self {
            joints,
            steps: m - 1,
            rate: library.rate_hz(),
            deltas,
            sin_deltas,
            cos_deltas,
            count: library.len(),
        })
    }

    /// Number of primitives.
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are none (never, once bound).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Offsets of primitive `id`, step-major.
    #[must_use]
    pub fn deltas(&self, id: usize) -> &[f64] {
        let size = self.steps * self.joints.len();
        &self.deltas[id * size..(id + 1) * size]
    }

    /// The offsets of primitive `id`'s last sample, with their sines and
    /// cosines: where it ends, relative to where it starts.
    pub(crate) fn last(&self, id: usize) -> (&[f64], &[f64], &[f64]) {
        let width = self.joints.len();
        let end = (id + 1) * self.steps * width;
        let range = end - width..end;
        (
            &self.deltas[range.clone()],
            &self.sin_deltas[range.clone()],
            &self.cos_deltas[range],
        )
    }
}

/// Why a primitive cannot run from a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Infeasible {
    /// The primitive.
    pub primitive: usize,
    /// Chain index of the joint that left its limits.
    pub joint: usize,
    /// The sample (1-based within the primitive).
    pub sample: usize,
    /// The value it would have had.
    pub value: f64,
    /// If the sample penetrates an obstacle rather than leaving a joint's
    /// limits: the part and the obstacle, indices into
    /// [`crate::scene::Body::parts`] and [`crate::scene::Body::obstacles`]
    /// (`joint` and `value` are then 0).
    pub collision: Option<(usize, usize)>,
}

/// Reusable buffers for [`step`]: one per thread.
#[derive(Debug, Clone)]
pub struct Scratch {
    q: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// The arm's joint origins, for the obstacle check.
    body: Vec<f64>,
}

impl Scratch {
    /// Buffers for `motions` in `scene`.
    #[must_use]
    pub fn new(scene: &Scene, motions: &Motions) -> Self {
        let n = motions.steps;
        Self {
            q: vec![0.0; scene.chain.dof() * n],
            sin: vec![0.0; scene.chain.dof() * n],
            cos: vec![0.0; scene.chain.dof() * n],
            x: vec![0.0; n],
            y: vec![0.0; n],
            z: vec![0.0; n],
            body: vec![0.0; scene.body.buffer_len(n)],
        }
    }
}

/// Runs primitive `id` from `state`: the next state, or why it cannot run.
/// Calls `on_sample(q, point, state)` after each sample (pass `|_, _, _| {}`
/// on hot paths: it compiles away).
///
/// # Errors
/// [`Infeasible`] when a sample leaves a joint's limits.
///
/// # Panics
/// If `id` is out of range or `scratch` was made for other motions.
#[inline]
pub fn step(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    id: usize,
    scratch: &mut Scratch,
    mut on_sample: impl FnMut(&[f64], [f64; 3], &State),
) -> Result<State, Infeasible> {
    let dof = scene.chain.dof();
    let n = motions.steps;
    let size = n * motions.joints.len();
    let range = id * size..(id + 1) * size;
    let (deltas, sin_d, cos_d) = (
        &motions.deltas[range.clone()],
        &motions.sin_deltas[range.clone()],
        &motions.cos_deltas[range],
    );
    let moving = motions.joints.len();
    // Fixed joints hold their value (and its trig) over the primitive.
    for j in 0..dof {
        let (s0, c0) = kinematics::sin_cos(state.q[j]);
        scratch.q[j * n..(j + 1) * n].fill(state.q[j]);
        scratch.sin[j * n..(j + 1) * n].fill(s0);
        scratch.cos[j * n..(j + 1) * n].fill(c0);
    }
    for (c, &j) in motions.joints.iter().enumerate() {
        let joint = &scene.chain.joints()[j];
        let start = state.q[j];
        let (s0, c0) = (scratch.sin[j * n], scratch.cos[j * n]);
        for k in 0..n {
            let i = k * moving + c;
            let v = start + deltas[i];
            if !joint.admits(v) {
                return Err(Infeasible {
                    primitive: id,
                    joint: j,
                    sample: k + 1,
                    value: v,
                    collision: None,
                });
            }
            scratch.q[j * n + k] = v;
            // sin(q0 + Δ) and cos(q0 + Δ) by angle addition: a few
            // products instead of a polynomial per sample.
            scratch.sin[j * n + k] = s0 * cos_d[i] + c0 * sin_d[i];
            scratch.cos[j * n + k] = c0 * cos_d[i] - s0 * sin_d[i];
        }
    }
    kinematics::tool_points_with_trig(
        &scene.chain,
        &scratch.q,
        &scratch.sin,
        &scratch.cos,
        &mut scratch.x,
        &mut scratch.y,
        &mut scratch.z,
    );
    if let Some((k, part, obstacle)) = scene.body.first_hit(
        n,
        &scratch.q,
        &scratch.sin,
        &scratch.cos,
        [&scratch.x, &scratch.y, &scratch.z],
        &mut scratch.body,
    ) {
        return Err(Infeasible {
            primitive: id,
            joint: 0,
            sample: k + 1,
            value: 0.0,
            collision: Some((part, obstacle)),
        });
    }
    let mut next = *state;
    let mut q = [0.0; MAX_JOINTS];
    for k in 0..n {
        let point = [scratch.x[k], scratch.y[k], scratch.z[k]];
        scene.observe(point, &mut next.features);
        next.point = point;
        for (j, v) in q[..dof].iter_mut().enumerate() {
            *v = scratch.q[j * n + k];
        }
        on_sample(&q[..dof], point, &next);
    }
    for j in 0..dof {
        next.q[j] = scratch.q[j * n + n - 1];
    }
    Ok(next)
}

/// A sequence's joint and feature trajectories, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Execution {
    /// Joint trajectory: `t` plus one column per chain joint, radians.
    pub joints: TimeSeries,
    /// Feature trajectory: `t` plus the scene's feature columns.
    pub features: TimeSeries,
    /// Tool points, metres, per sample.
    pub path: Vec<[f64; 3]>,
    /// The state after the sequence.
    pub state: State,
}

/// Runs `sequence` from the scene's initial state, recording every sample
/// (the initial one included, at t = 0).
///
/// # Errors
/// [`Error::InvalidParameter`] for an empty sequence or an id out of range;
/// [`Error::Infeasible`] naming the primitive, the joint and the sample
/// that left the limits.
pub fn execute(scene: &Scene, motions: &Motions, sequence: &[usize]) -> Result<Execution> {
    if sequence.is_empty() {
        return Err(Error::InvalidParameter {
            field: Field::Sequence,
            message: "is empty; give primitive ids such as 3,1,4".into(),
        });
    }
    if let Some(id) = sequence.iter().find(|id| **id >= motions.len()) {
        return Err(Error::InvalidParameter {
            field: Field::Sequence,
            message: format!(
                "primitive id {id} is out of range: the library has ids 0..{}",
                motions.len() - 1
            ),
        });
    }
    let width = scene.width();
    let dof = scene.chain.dof();
    let mut state = scene.initial_state();
    let mut joints = state.q[..dof].to_vec();
    let mut features = vec![0.0; width];
    scene.measure(&state, &mut features);
    let mut path = vec![state.point];
    let mut scratch = Scratch::new(scene, motions);
    let mut row = vec![0.0; width];
    for (position, &id) in sequence.iter().enumerate() {
        state = step(scene, motions, &state, id, &mut scratch, |q, point, s| {
            joints.extend_from_slice(q);
            scene.measure_at(q, s, &mut row);
            features.extend_from_slice(&row);
            path.push(point);
        })
        .map_err(|e| {
            if let Some((part, obstacle)) = e.collision {
                return collision_error(scene, motions, &state, position, &e, part, obstacle);
            }
            let joint = &scene.chain.joints()[e.joint];
            Error::Infeasible {
                position,
                primitive: e.primitive,
                joint: joint.name().to_owned(),
                sample: e.sample,
                value: e.value,
                lower: joint.lower(),
                upper: joint.upper(),
            }
        })?;
    }
    let times: Vec<f64> = (0..path.len()).map(|i| i as f64 / motions.rate).collect();
    let names = scene.chain.joint_names().map(String::from).collect();
    Ok(Execution {
        joints: TimeSeries::new("joints", names, times.clone(), joints)?,
        features: TimeSeries::new("features", scene.columns().to_vec(), times, features)?,
        path,
        state,
    })
}

/// The error for primitive `e.primitive` from `state` hitting an
/// obstacle: the sample's configuration again, by scalar kinematics, for
/// the depth.
#[cold]
fn collision_error(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    position: usize,
    e: &Infeasible,
    part: usize,
    obstacle: usize,
) -> Error {
    let dof = scene.chain.dof();
    let mut q = state.q[..dof].to_vec();
    let width = motions.joints.len();
    let row = &motions.deltas(e.primitive)[(e.sample - 1) * width..e.sample * width];
    for (d, &j) in row.iter().zip(&motions.joints) {
        q[j] += d;
    }
    let body = &scene.body;
    let depth = -body.clearances(&scene.chain, &q)[part][obstacle];
    Error::Collision {
        position,
        primitive: e.primitive,
        sample: e.sample,
        part: body.parts[part].name.clone(),
        obstacle: body.obstacles[obstacle].name.clone(),
        depth,
        margin: body.margin,
    }
}

/// Parses a sequence such as `3,1,4`.
///
/// # Errors
/// [`Error::InvalidParameter`] for a token that is not a whole number.
pub fn parse_sequence(text: &str) -> Result<Vec<usize>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse().map_err(|_| Error::InvalidParameter {
                field: Field::Sequence,
                message: format!("`{s}` is not a primitive id (a whole number)"),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guide::{SimulateOptions, simulate};
    use crate::primitives::extract;
    use crate::robot::preset::TEO;
    use crate::scene::FeatureState;
    use proptest::prelude::*;

    fn paint_setup() -> (Scene, Motions) {
        let scene = Scene::load("teo-paint").unwrap();
        let guided = simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap();
        let library = extract(&guided, 0.5, 1.2).unwrap();
        let motions = Motions::bind(&scene, &library, "lib.json").unwrap();
        (scene, motions)
    }

    #[test]
    fn trajectory_is_continuous_and_unmoved_joints_stay() {
        let (scene, motions) = paint_setup();
        let run = execute(&scene, &motions, &[0, 1, 2]).unwrap();
        assert_eq!(run.joints.len(), 1 + 3 * motions.steps);
        let wrist = scene.chain.joint_index("AxialRightWrist", "test").unwrap();
        assert!(run.joints.column(wrist).all(|v| v == scene.initial[wrist]));
        for j in 0..scene.chain.dof() {
            let col: Vec<f64> = run.joints.column(j).collect();
            let jump = col
                .windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max);
            assert!(jump < 0.02, "joint {j} jumps {jump} rad between samples");
        }
        assert!((run.joints.times()[1] - 0.02).abs() < 1e-15);
    }

    #[test]
    fn infeasible_sequence_names_primitive_and_joint() {
        let (scene, motions) = paint_setup();
        // Repeating one primitive eventually leaves the limits.
        let id = (0..motions.len())
            .max_by(|a, b| {
                let n = |i: usize| motions.deltas(i).iter().map(|v| v.abs()).sum::<f64>();
                n(*a).total_cmp(&n(*b))
            })
            .unwrap();
        let e = execute(&scene, &motions, &vec![id; 200]).unwrap_err();
        assert!(
            matches!(e, Error::Infeasible { primitive, .. } if primitive == id),
            "{e}"
        );
        assert!(e.to_string().contains("outside its limits"), "{e}");
    }

    #[test]
    fn bad_sequences_and_libraries() {
        let (scene, motions) = paint_setup();
        assert!(
            execute(&scene, &motions, &[])
                .unwrap_err()
                .to_string()
                .contains("empty")
        );
        let e = execute(&scene, &motions, &[0, motions.len()]).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
        assert!(parse_sequence("3,x").is_err());
        assert_eq!(parse_sequence("3, 1,4").unwrap(), [3, 1, 4]);
        let library = extract(
            &simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap(),
            0.5,
            1.2,
        )
        .unwrap();
        let mut parts = library.into_parts();
        parts.joints[0] = "Knee".into();
        let library = Library::new(parts, "lib.json").unwrap();
        let e = Motions::bind(&scene, &library, "lib.json").unwrap_err();
        assert!(
            e.to_string().contains("Knee") && e.to_string().contains("lib.json"),
            "{e}"
        );
        // An empty library cannot be bound: it is not even a library.
        let mut parts = library.into_parts();
        parts.primitives.clear();
        assert!(Library::new(parts, "lib.json").is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn prefix_then_suffix_equals_the_whole(seq in prop::collection::vec(0usize..12, 1..8), split in 0usize..8) {
            let (scene, motions) = paint_setup();
            let seq: Vec<usize> = seq.into_iter().map(|i| i % motions.len()).collect();
            let split = split.min(seq.len());
            let whole = execute(&scene, &motions, &seq);
            let mut scratch = Scratch::new(&scene, &motions);
            let run = |from: State, ids: &[usize], scratch: &mut Scratch| {
                ids.iter().try_fold(from, |st, &id| step(&scene, &motions, &st, id, scratch, |_, _, _| {}).ok())
            };
            let prefix = run(scene.initial_state(), &seq[..split], &mut scratch);
            let end = prefix.and_then(|p| run(p, &seq[split..], &mut scratch));
            let feasible = end.is_some();
            prop_assert_eq!(feasible, whole.is_ok());
            if let (Ok(whole), Some(state), Some(after_prefix)) = (whole, end, prefix) {
                prop_assert_eq!(state, whole.state, "bit for bit, via the state after {:?}", &seq[..split]);
                let mut a = vec![0.0; scene.width()];
                let mut b = vec![0.0; scene.width()];
                scene.measure(&state, &mut a);
                scene.measure(&whole.state, &mut b);
                prop_assert_eq!(a, b);
                let cells = |s: &State| match s.features[0] {
                    FeatureState::Paint(c) => c,
                    other => panic!("{other:?}"),
                };
                prop_assert!(cells(&after_prefix).is_subset(&cells(&state)), "sticky");
            }
        }
    }
}
