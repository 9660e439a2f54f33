use super::fit::{FitOptions, beyond, fit, fit_points, link_points, segment_distance};
use super::*;
use std::fmt::Write as _;

fn write_binary_stl(path: &Path, triangles: &[[[f32; 3]; 3]]) {
    let mut bytes = vec![0u8; 80];
    bytes[..5].copy_from_slice(b"solid"); // a header that fools naive readers
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend([0u8; 12]);
        for v in t {
            for x in v {
                bytes.extend(x.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    std::fs::write(path, bytes).unwrap();
}

const TETRA: [[[f32; 3]; 3]; 4] = [
    [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]],
    [[0.0, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.2]],
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.2], [0.1, 0.0, 0.0]],
    [[0.1, 0.0, 0.0], [0.0, 0.0, 0.2], [0.0, 0.1, 0.0]],
];

fn urdf(collision: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="base"/>
  <link name="arm">{collision}</link>
  <link name="hand"><collision><origin xyz="0 0 -0.1"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0 0 -0.5"/></joint>
</robot>"#
    )
}

#[test]
fn meshes_of_each_format_give_their_distinct_vertices() {
    let dir = tempfile::tempdir().unwrap();
    let bin = dir.path().join("t.stl");
    write_binary_stl(&bin, &TETRA);
    let ascii = dir.path().join("a.STL");
    let mut text = String::from("solid t\n");
    for t in &TETRA {
        text += "facet normal 0 0 0\nouter loop\n";
        for v in t {
            let _ = writeln!(text, "vertex {} {} {}", v[0], v[1], v[2]);
        }
        text += "endloop\nendfacet\n";
    }
    text += "endsolid t\n";
    std::fs::write(&ascii, text).unwrap();
    let obj = dir.path().join("t.obj");
    std::fs::write(
        &obj,
        "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.2\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
    )
    .unwrap();
    let expected: Vec<[f64; 3]> = {
        let mut v: Vec<[f64; 3]> = [
            [0.0, 0.0, 0.0],
            [0.1, 0.0, 0.0],
            [0.0, 0.1, 0.0],
            [0.0, 0.0, 0.2],
        ]
        .iter()
        .map(|p: &[f32; 3]| p.map(f64::from))
        .collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    };
    for path in [&bin, &ascii, &obj] {
        let (mut got, faces) = mesh::vertices(path).unwrap();
        assert_eq!(faces.len(), 4);
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got, expected, "{}", path.display());
    }
    let dae = dir.path().join("m.dae");
    std::fs::write(&dae, "<COLLADA/>").unwrap();
    let e = mesh::vertices(&dae).unwrap_err().to_string();
    assert!(e.contains(".dae") && e.contains(".stl"), "{e}");
    let broken = dir.path().join("b.stl");
    std::fs::write(&broken, [0u8; 90]).unwrap();
    assert!(matches!(
        mesh::vertices(&broken),
        Err(Error::BadMesh { .. })
    ));
    // A mesh is read through the input cap: a link to /dev/zero named as
    // a mesh is refused at the cap, not read until memory runs out.
    #[cfg(unix)]
    {
        let zero = dir.path().join("zero.stl");
        std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
        assert!(matches!(
            mesh::vertices(&zero),
            Err(Error::InputTooLarge { .. })
        ));
    }
}

#[test]
fn package_paths_resolve_and_a_missing_mesh_names_the_link_and_the_paths() {
    let dir = tempfile::tempdir().unwrap();
    let pkg = dir.path().join("share").join("my_robot").join("meshes");
    std::fs::create_dir_all(&pkg).unwrap();
    write_binary_stl(&pkg.join("arm.stl"), &TETRA);
    let text = urdf(
        r#"<collision><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><mesh filename="package://my_robot/meshes/arm.stl" scale="2 2 2"/></geometry></collision>"#,
    );
    let urdf_dir = dir.path().join("urdf");
    let missing = read(
        &text,
        "r.urdf",
        None,
        Some("hand"),
        Some(&urdf_dir),
        &PackagePath::default(),
    )
    .unwrap_err();
    let msg = missing.to_string();
    assert!(matches!(missing, Error::MissingMesh { .. }), "{msg}");
    assert!(
        msg.contains("link `arm`") && msg.contains("urdf/my_robot/meshes/arm.stl"),
        "{msg}"
    );
    let search = PackagePath::parse_list(&dir.path().join("share").display().to_string());
    let (chain, links) = read(
        &text,
        "r.urdf",
        None,
        Some("hand"),
        Some(&urdf_dir),
        &search,
    )
    .unwrap();
    assert_eq!(chain.dof(), 1);
    let names: Vec<_> = links.iter().map(|l| (l.link.as_str(), l.joints)).collect();
    assert_eq!(names, [("base", 0), ("arm", 1), ("hand", 1)]);
    let arm = &links[1];
    let Geometry::Mesh {
        vertices, scale, ..
    } = &arm.elements[0].geometry
    else {
        panic!("a mesh");
    };
    assert_eq!(*scale, [2.0; 3]);
    assert!(vertices.contains(&[0.0, 0.0, f64::from(0.2f32) * 2.0]));
    // The hand hangs 0.5 below the arm's frame, its sphere 0.1 lower.
    assert_eq!(links[2].frame.translation, [0.0, 0.0, -0.5]);
    let (pts, _) = link_points(&links[2]);
    let lowest = pts.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    assert!(lowest <= -0.63 && lowest > -0.64, "{lowest}");
    // The package's own folder on the search path works too.
    let own = PackagePath(vec![dir.path().join("share").join("my_robot")]);
    assert!(read(&text, "r.urdf", None, Some("hand"), Some(&urdf_dir), &own).is_ok());
}

#[test]
fn primitives_are_held_by_their_hull_points_and_their_capsules() {
    // Points on each primitive's surface, densely, must lie inside its fit.
    let cases = [
        (
            Geometry::Box {
                size: [0.1, 0.2, 0.3],
            },
            0.0,
        ),
        (
            Geometry::Cylinder {
                radius: 0.05,
                length: 0.3,
            },
            0.0,
        ),
        (Geometry::Sphere { radius: 0.07 }, 0.0),
        (
            Geometry::Capsule {
                radius: 0.04,
                length: 0.2,
            },
            0.0,
        ),
    ];
    for (geometry, _) in cases {
        let element = Element {
            geometry: geometry.clone(),
            origin: Transform {
                rotation: Some([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
                translation: [0.1, 0.0, -0.2],
            },
        };
        let link = LinkGeometry {
            link: "l".into(),
            joints: 1,
            frame: Transform::IDENTITY,
            elements: vec![element.clone()],
        };
        let fits = fit(&[link], &FitOptions::default());
        let caps = &fits[0].capsules;
        assert!(!caps.is_empty());
        let mut surface = Vec::new();
        for i in 0..40i32 {
            for j in 0..40i32 {
                let (a, b) = (f64::from(i) / 39.0, f64::from(j) / 39.0);
                let (th, ph) = (std::f64::consts::TAU * a, std::f64::consts::PI * b);
                let p = match geometry {
                    Geometry::Box { size } => {
                        // Points on the faces, corners included.
                        let face = ((i + j) % 6) as usize;
                        let mut p = [
                            (a - 0.5) * size[0],
                            (b - 0.5) * size[1],
                            (a * b - 0.5) * size[2],
                        ];
                        p[face / 2] =
                            if face.is_multiple_of(2) { 0.5 } else { -0.5 } * size[face / 2];
                        p
                    }
                    Geometry::Cylinder { radius, length } => {
                        [radius * th.cos(), radius * th.sin(), (b - 0.5) * length]
                    }
                    Geometry::Sphere { radius } => [
                        radius * ph.sin() * th.cos(),
                        radius * ph.sin() * th.sin(),
                        radius * ph.cos(),
                    ],
                    Geometry::Capsule { radius, length } => {
                        let z = if ph < std::f64::consts::FRAC_PI_2 {
                            length / 2.0
                        } else {
                            -length / 2.0
                        };
                        [
                            radius * ph.sin() * th.cos(),
                            radius * ph.sin() * th.sin(),
                            z + radius * ph.cos(),
                        ]
                    }
                    Geometry::Mesh { .. } => unreachable!(),
                };
                surface.push(element.origin.apply(p));
            }
        }
        let worst = beyond(caps, &surface);
        assert!(
            worst <= 0.0,
            "{geometry:?}: a surface point {worst} m outside"
        );
    }
}

#[test]
fn a_fit_holds_every_point_and_splits_only_a_two_part_shape() {
    let mut rng = crate::rng::Rng::new(7);
    // A rod: one capsule, close to the rod's own radius.
    let rod: Vec<[f64; 3]> = (0..2000)
        .map(|_| {
            let (t, a) = (rng.range(-0.2, 0.2), rng.range(0.0, std::f64::consts::TAU));
            [0.02 * a.cos(), 0.02 * a.sin(), t]
        })
        .collect();
    let none: Vec<Vec<usize>> = Vec::new();
    let caps = fit_points(&rod, &none, &FitOptions::default());
    assert_eq!(caps.len(), 1, "{caps:?}");
    assert!(caps[0].2 < 0.0205, "{caps:?}");
    // Two rods far apart, side by side: two capsules.
    let two: Vec<[f64; 3]> = rod
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i % 2 == 0 {
                *p
            } else {
                [p[0] + 0.3, p[1], p[2]]
            }
        })
        .collect();
    let caps = fit_points(&two, &none, &FitOptions::default());
    assert_eq!(caps.len(), 2, "{caps:?}");
    // A triangle between the two rods: the fit must hold it whole, so one
    // capsule grows to take both of its ends.
    let bridge = vec![vec![0, 1, 2]];
    let caps = fit_points(&two, &bridge, &FitOptions::default());
    assert!(
        caps.iter().any(|(a, b, r)| [0, 1, 2]
            .iter()
            .all(|&i| segment_distance(*a, *b, two[i]) <= *r)),
        "{caps:?}"
    );
    for pts in [&rod, &two] {
        let caps = fit_points(pts, &none, &FitOptions::default());
        for &p in pts {
            assert!(
                caps.iter()
                    .any(|(a, b, r)| segment_distance(*a, *b, p) <= *r),
                "{p:?} outside"
            );
        }
    }
}
