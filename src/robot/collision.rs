//! The robot's body: the `<collision>` geometry of a URDF's links, where
//! the chain carries them, and the capsules fitted to it.
//!
//! ## What is read
//! Every link that moves rigidly with one of the chain's frames: the links
//! on the path from the base to the tip, and the links hanging from them
//! by fixed joints only. Each `<collision>` element gives a geometry in the
//! link's frame (its `<origin>`): a box, a cylinder (along its z axis), a
//! sphere, a capsule (a cylinder with hemispherical ends, as urdf-rs reads
//! it), or a mesh file with an optional per-axis `scale`. Meshes are
//! binary or ASCII STL, or Wavefront OBJ (by the file's extension); only
//! their vertices matter, since a convex shape that holds every vertex
//! holds the mesh.
//!
//! A mesh's `filename` is `package://<package>/<path>`, `file://<path>` or
//! a path relative to the URDF's folder. A package is looked for, in
//! order, in the URDF's folder, its parent, and each folder of the search
//! path the caller gives (a folder holding the package, or the package's
//! own folder); the first file found is taken. A mesh found nowhere is
//! [`Error::MissingMesh`], naming the link and every path tried.
//!
//! ## Where a link is
//! The chain's frame after its first `k` moving joints (their origins and
//! motions) is the frame of the moving joint `k − 1`'s child link; a link
//! hanging from it by fixed joints sits at the fixed joints' transforms in
//! it. So each link is `(k, transform)`: [`LinkGeometry::joints`] and
//! [`LinkGeometry::frame`]. Links before the first moving joint (`k = 0`)
//! are the robot's fixed body.
//!
//! ## The fit
//! The search checks capsules ([`crate::scene::obstacles`]), so each link's
//! points (every mesh vertex, and points whose convex hull holds each
//! primitive) get a few capsules that hold them all ([`fit`]).
//!
//! ## References
//! - URDF link specification, <https://wiki.ros.org/urdf/XML/link>.
//! - ROS package resolution (`package://`),
//!   <https://wiki.ros.org/ROS/EnvironmentVariables#ROS_PACKAGE_PATH>.

pub mod file;
pub mod fit;
mod mesh;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::{Chain, Transform};
use crate::error::{Error, Result};

pub use fit::{Capsule, FitOptions, LinkFit};

/// One `<collision>` geometry, in its element's frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box of these full edge lengths, centred.
    Box {
        /// Edge lengths along x, y, z, metres.
        size: [f64; 3],
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius, metres.
        radius: f64,
        /// Length along z, metres.
        length: f64,
    },
    /// A capsule along z, centred: a cylinder of `length` with
    /// hemispheres of `radius` on its ends.
    Capsule {
        /// Radius, metres.
        radius: f64,
        /// Length of the cylinder part, metres.
        length: f64,
    },
    /// A sphere, centred.
    Sphere {
        /// Radius, metres.
        radius: f64,
    },
    /// A mesh file's vertices, scaled.
    Mesh {
        /// The file the name resolved to.
        path: PathBuf,
        /// Per-axis scale.
        scale: [f64; 3],
        /// Its distinct vertices, scaled, in the element's frame.
        vertices: Vec<[f64; 3]>,
        /// Its triangles, as indices into `vertices`.
        faces: Vec<[usize; 3]>,
    },
}

/// One `<collision>` element: a geometry and where it is in its link.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// The geometry.
    pub geometry: Geometry,
    /// Its frame in the link's frame (the element's `<origin>`).
    pub origin: Transform,
}

/// A link's collision elements and where the chain carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkGeometry {
    /// The link's name.
    pub link: String,
    /// How many of the chain's moving joints lie between the base and the
    /// link (0: the fixed body).
    pub joints: usize,
    /// The link's frame in the chain's frame after those joints.
    pub frame: Transform,
    /// Its `<collision>` elements (possibly none).
    pub elements: Vec<Element>,
}

impl Element {
    /// The element as convex pieces, each as indices into the points of
    /// [`Element::hull_points`]: a mesh's triangles, or a primitive whole.
    /// A capsule that holds a piece's points holds the piece.
    #[must_use]
    pub fn pieces(&self) -> Vec<Vec<usize>> {
        match &self.geometry {
            Geometry::Mesh { faces, .. } => faces.iter().map(|f| f.to_vec()).collect(),
            _ => vec![(0..self.hull_points().len()).collect()],
        }
    }

    /// Points in the element's link frame whose convex hull holds the
    /// geometry: a mesh's vertices, a box's corners, and for round shapes
    /// the corners of polygons and polyhedra circumscribed about them.
    #[must_use]
    pub fn hull_points(&self) -> Vec<[f64; 3]> {
        let local: Vec<[f64; 3]> = match &self.geometry {
            Geometry::Mesh { vertices, .. } => vertices.clone(),
            Geometry::Box { size } => {
                let h = size.map(|s| s / 2.0);
                (0..8)
                    .map(|i| [0, 1, 2].map(|k| if i & (1 << k) == 0 { -h[k] } else { h[k] }))
                    .collect()
            }
            Geometry::Cylinder { radius, length } => {
                let ring = circumscribed_ring(*radius);
                let mut out = Vec::with_capacity(2 * ring.len());
                for z in [-length / 2.0, length / 2.0] {
                    out.extend(ring.iter().map(|&[x, y]| [x, y, z]));
                }
                out
            }
            Geometry::Sphere { radius } => circumscribed_ball(*radius, [0.0; 3]),
            Geometry::Capsule { radius, length } => {
                let mut out = circumscribed_ball(*radius, [0.0, 0.0, -length / 2.0]);
                out.extend(circumscribed_ball(*radius, [0.0, 0.0, length / 2.0]));
                out
            }
        };
        local.into_iter().map(|p| self.origin.apply(p)).collect()
    }
}

/// Sides of the polygon circumscribed about a cylinder's circle.
const RING_SIDES: usize = 32;

/// The corners of a regular polygon whose sides touch the circle of radius
/// `r` about the z axis: its convex hull holds the circle.
fn circumscribed_ring(r: f64) -> Vec<[f64; 2]> {
    let step = std::f64::consts::TAU / RING_SIDES as f64;
    let corner = r / (step / 2.0).cos();
    (0..RING_SIDES)
        .map(|i| {
            let a = step * i as f64;
            [corner * a.cos(), corner * a.sin()]
        })
        .collect()
}

/// The corners of a polyhedron that holds the ball of radius `r` about
/// `c`: stacked circumscribed rings (a sphere's cross-sections), each a
/// polygon about the circle of the ball's widest cross-section within its
/// band, so every point of the ball lies inside.
fn circumscribed_ball(r: f64, c: [f64; 3]) -> Vec<[f64; 3]> {
    // Bands of the ball between z levels; each band's prism (a polygon about
    // the band's widest circle, extruded over the band) holds the band.
    const BANDS: usize = 8;
    let mut out = Vec::new();
    for b in 0..BANDS {
        let (z0, z1) = (
            -r + 2.0 * r * b as f64 / BANDS as f64,
            -r + 2.0 * r * (b + 1) as f64 / BANDS as f64,
        );
        let widest = if z0 <= 0.0 && z1 >= 0.0 {
            r
        } else {
            let z = z0.abs().min(z1.abs());
            (r * r - z * z).max(0.0).sqrt()
        };
        for z in [z0, z1] {
            out.extend(
                circumscribed_ring(widest)
                    .iter()
                    .map(|&[x, y]| [c[0] + x, c[1] + y, c[2] + z]),
            );
        }
    }
    out
}

/// Where to look for `package://` meshes: the folders the caller adds to
/// the URDF's own folder and its parent.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PackagePath(pub Vec<PathBuf>);

impl PackagePath {
    /// A search path from `ROS_PACKAGE_PATH`-style text: folders joined by
    /// the platform's separator (`:` on Unix); empty entries are skipped.
    #[must_use]
    pub fn parse_list(text: &str) -> Self {
        Self(
            std::env::split_paths(text)
                .filter(|p| !p.as_os_str().is_empty())
                .collect(),
        )
    }

    /// The files a mesh `filename` of a URDF in `dir` may be, in order.
    fn candidates(&self, filename: &str, dir: Option<&Path>) -> Vec<PathBuf> {
        if let Some(path) = filename.strip_prefix("file://") {
            return vec![PathBuf::from(path)];
        }
        let Some(rest) = filename.strip_prefix("package://") else {
            let p = Path::new(filename);
            return vec![match dir {
                Some(d) if p.is_relative() => d.join(p),
                _ => p.to_path_buf(),
            }];
        };
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        let mut roots: Vec<PathBuf> = Vec::new();
        if let Some(d) = dir {
            roots.push(d.to_path_buf());
            if let Some(parent) = d.parent() {
                roots.push(parent.to_path_buf());
            }
        }
        roots.extend(self.0.iter().cloned());
        let mut out = Vec::new();
        for root in roots {
            out.push(root.join(package).join(inner));
            if root.file_name().is_some_and(|n| n == package) {
                out.push(root.join(inner));
            }
        }
        out
    }
}

/// The collision geometry of every link the chain from `base` to `tip`
/// carries (see the module docs), read from URDF `text` (named
/// `source_name` in errors) whose meshes resolve from `dir` (the URDF's
/// folder) and `packages`. `base` and `tip` default as in
/// [`super::parse_chain`].
///
/// # Errors
/// What [`super::parse_chain`] refuses; [`Error::MissingMesh`] for a mesh
/// file found nowhere; [`Error::BadMesh`] for one that cannot be read or
/// has a non-finite vertex; [`Error::InvalidValue`] for a non-positive or
/// non-finite size, radius, length or scale.
pub fn read(
    text: &str,
    source_name: &str,
    base: Option<&str>,
    tip: Option<&str>,
    dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<(Chain, Vec<LinkGeometry>)> {
    let chain = super::parse_chain(text, source_name, base, tip)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::MalformedUrdf {
        source_name: source_name.to_owned(),
        message: e.to_string(),
    })?;
    let frames = link_frames(&robot, &chain);
    let mut out = Vec::new();
    for (link, joints, frame) in frames {
        let Some(l) = robot.links.iter().find(|l| l.name == link) else {
            continue;
        };
        let mut elements = Vec::new();
        for (i, c) in l.collision.iter().enumerate() {
            let at = format!("{source_name}: link `{link}`, collision[{i}]");
            let geometry = geometry(&c.geometry, &at, &link, dir, packages)?;
            elements.push(Element {
                geometry,
                origin: super::urdf::transform_of(&c.origin),
            });
        }
        out.push(LinkGeometry {
            link,
            joints,
            frame,
            elements,
        });
    }
    Ok((chain, out))
}

fn positive(at: &str, field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::InvalidValue {
            name: format!("{at}: {field}"),
            message: format!("{v} must be a positive number of metres"),
        })
    }
}

fn geometry(
    g: &urdf_rs::Geometry,
    at: &str,
    link: &str,
    dir: Option<&Path>,
    packages: &PackagePath,
) -> Result<Geometry> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            let s = [size[0], size[1], size[2]];
            for (k, v) in s.iter().enumerate() {
                positive(at, &format!("box size[{k}]"), *v)?;
            }
            Geometry::Box { size: s }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: positive(at, "cylinder radius", *radius)?,
            length: positive(at, "cylinder length", *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: positive(at, "capsule radius", *radius)?,
            length: positive(at, "capsule length", *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere {
            radius: positive(at, "sphere radius", *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or([1.0; 3], |s| [s[0], s[1], s[2]]);
            for (k, v) in scale.iter().enumerate() {
                positive(at, &format!("mesh scale[{k}]"), *v)?;
            }
            let tried = packages.candidates(filename, dir);
            let Some(path) = tried.iter().find(|p| p.is_file()).cloned() else {
                return Err(Error::MissingMesh {
                    link: link.to_owned(),
                    filename: filename.clone(),
                    tried: tried
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            };
            let (vertices, faces) = mesh::vertices(&path)?;
            let vertices = vertices
                .into_iter()
                .map(|v| [0, 1, 2].map(|k| v[k] * scale[k]))
                .collect();
            Geometry::Mesh {
                path,
                scale,
                vertices,
                faces,
            }
        }
    })
}

/// Every link the chain carries, with its `(k, transform)` (see the
/// module docs), path links first (base to tip), then the links hanging
/// from them by fixed joints, breadth first.
fn link_frames(robot: &urdf_rs::Robot, chain: &Chain) -> Vec<(String, usize, Transform)> {
    let parent_joint: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    // The path, tip upwards, then reversed.
    let mut path = Vec::new();
    let mut link = chain.tip();
    while link != chain.base() {
        let Some(j) = parent_joint.get(link) else {
            break;
        };
        path.push(*j);
        link = j.parent.link.as_str();
    }
    path.reverse();
    let mut out = vec![(chain.base().to_owned(), 0, Transform::IDENTITY)];
    let (mut k, mut pending) = (0, Transform::IDENTITY);
    for j in &path {
        let origin = pending.compose(&super::urdf::transform_of(&j.origin));
        if matches!(j.joint_type, urdf_rs::JointType::Fixed) {
            pending = origin;
        } else {
            k += 1;
            pending = Transform::IDENTITY;
        }
        out.push((j.child.link.clone(), k, pending));
    }
    let on_path: Vec<String> = out.iter().map(|(l, ..)| l.clone()).collect();
    let mut queue = 0;
    while queue < out.len() {
        let (parent, k, frame) = out[queue].clone();
        queue += 1;
        for j in &robot.joints {
            if j.parent.link == parent
                && matches!(j.joint_type, urdf_rs::JointType::Fixed)
                && !on_path.contains(&j.child.link)
                && !out.iter().any(|(l, ..)| *l == j.child.link)
            {
                let f = frame.compose(&super::urdf::transform_of(&j.origin));
                out.push((j.child.link.clone(), k, f));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
