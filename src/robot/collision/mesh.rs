//! A mesh file's distinct vertices: binary or ASCII STL (`stl_io`), or
//! Wavefront OBJ (`tobj`), by the file's extension.

use std::io::Cursor;
use std::path::Path;

use crate::error::{Error, Result};

/// Distinct vertices, and triangles as indices into them.
pub(super) type Mesh = (Vec<[f64; 3]>, Vec<[usize; 3]>);

/// The distinct vertices of the mesh at `path`, sorted by their bits (so
/// the result does not depend on the file's triangle order), as f64, and
/// its triangles as indices into them.
///
/// # Errors
/// [`Error::Io`] if it cannot be read; [`Error::InputTooLarge`] past the
/// input cap ([`crate::input`]: a mesh is an input like any other, and
/// `/dev/zero` named as one must not be read until memory runs out);
/// [`Error::BadMesh`] for an
/// extension other than `.stl` or `.obj`, a file its reader refuses, no
/// vertex, or a non-finite vertex.
pub(super) fn vertices(path: &Path) -> Result<Mesh> {
    let bad = |message: String| Error::BadMesh {
        path: path.to_path_buf(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut reader = Cursor::new(crate::input::read_bytes(path)?);
    let mut points: Vec<[f32; 3]> = Vec::new();
    match ext.as_deref() {
        Some("stl") => {
            let triangles = stl_io::create_stl_reader(&mut reader)
                .map_err(|e| bad(format!("not a binary or ASCII STL file: {e}")))?;
            for (i, t) in triangles.enumerate() {
                let t = t.map_err(|e| bad(format!("triangle {i}: {e}")))?;
                points.extend(t.vertices.iter().map(|v| v.0));
            }
        }
        Some("obj") => {
            let options = tobj::LoadOptions {
                triangulate: true,
                ..tobj::LoadOptions::default()
            };
            // Materials do not matter here: a missing .mtl is no error.
            let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| {
                Err(tobj::LoadError::OpenFileFailed)
            })
            .map_err(|e| bad(format!("not a Wavefront OBJ file: {e}")))?;
            for m in &models {
                let p = &m.mesh.positions;
                for &i in &m.mesh.indices {
                    let i = 3 * i as usize;
                    let v = p.get(i..i + 3).ok_or_else(|| {
                        bad(format!("a face names vertex {} of {}", i / 3, p.len() / 3))
                    })?;
                    points.push([v[0], v[1], v[2]]);
                }
            }
        }
        other => {
            return Err(bad(format!(
                "extension {}: cgda reads .stl (binary or ASCII) and .obj meshes; convert it to one of them",
                other.map_or_else(|| "none".to_owned(), |e| format!(".{e}"))
            )));
        }
    }
    if let Some((i, v)) = points
        .iter()
        .enumerate()
        .find(|(_, v)| v.iter().any(|x| !x.is_finite()))
    {
        return Err(bad(format!(
            "vertex {i} is {v:?}; every coordinate must be a finite number"
        )));
    }
    if points.is_empty() {
        return Err(bad("has no vertex".into()));
    }
    // Every three points are a triangle.
    let bits: Vec<[u32; 3]> = points.iter().map(|v| v.map(f32::to_bits)).collect();
    let mut distinct = bits.clone();
    distinct.sort_unstable();
    distinct.dedup();
    let index = |b: &[u32; 3]| distinct.binary_search(b).unwrap_or(0);
    let faces = bits
        .chunks_exact(3)
        .map(|t| [index(&t[0]), index(&t[1]), index(&t[2])])
        .collect();
    let vertices = distinct
        .iter()
        .map(|b| b.map(|x| f64::from(f32::from_bits(x))))
        .collect();
    Ok((vertices, faces))
}
