use super::*;
use crate::error::{Error, Field};

fn field_of(request: &Request, opened: &Opened) -> Field {
    match request.resolve(opened.setting()) {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("{request:?}: {other:?}"),
    }
}

#[test]
fn resolving_checks_every_value_and_names_its_field() {
    let opened = Opened::open(Some("teo-paint"), None).unwrap();
    let with = |f: fn(&mut Request)| {
        let mut r = Request::default();
        f(&mut r);
        r
    };
    let cases: [(Request, Field); 12] = [
        (with(|r| r.epsilon = Some(-1.0)), Field::Epsilon),
        (with(|r| r.depth = Some(0)), Field::Depth),
        (with(|r| r.points = Some(0)), Field::Points),
        (with(|r| r.corridor_mm = Some(f64::NAN)), Field::Corridor),
        (
            with(|r| r.late_tolerance_s = Some(-0.1)),
            Field::LateTolerance,
        ),
        (with(|r| r.time_limit_s = Some(0.0)), Field::TimeLimit),
        (with(|r| r.options.max_nodes = 0), Field::MaxNodes),
        (with(|r| r.options.candidates = 0), Field::Candidates),
        (with(|r| r.options.width = 1001), Field::Width),
        (with(|r| r.threads = Some(0)), Field::Threads),
        (with(|r| r.timing_limits.rate_hz = Some(0.0)), Field::Rate),
        (
            with(|r| r.timing_limits.acceleration_deg_s2 = Some(-5.0)),
            Field::Acceleration,
        ),
    ];
    for (request, field) in &cases {
        assert_eq!(field_of(request, &opened), *field, "{request:?}");
    }
    let unknown = with(|r| r.engine = Some("nope".into()));
    assert!(matches!(
        unknown.resolve(opened.setting()),
        Err(Error::UnknownEngine { .. })
    ));
    // Without a task, ε and the depth must be given; a scene always.
    let scene = Opened::open(None, Some("teo-paint")).unwrap();
    assert_eq!(field_of(&Request::default(), &scene), Field::Epsilon);
    let e = Opened::open(None, None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                field: Field::Scene,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn overrides_meet_the_task_only_where_given() {
    let opened = Opened::open(Some("teo-clean"), None).unwrap();
    let task = opened.task.as_ref().unwrap().search;
    let resolved = Request::default().resolve(opened.setting()).unwrap();
    assert_eq!(
        (
            resolved.options.epsilon,
            resolved.options.depth,
            resolved.points,
            resolved.snap
        ),
        (task.epsilon, task.depth, task.points, task.snap)
    );
    assert_eq!(resolved.timing, task.timing);
    assert_eq!(resolved.engine, crate::search::DEFAULT_ENGINE);
    let request = Request {
        epsilon: Some(7.0),
        snap: Some(!task.snap),
        corridor_mm: Some(40.0),
        timing: Some(false),
        ..Request::default()
    };
    let resolved = request.resolve(opened.setting()).unwrap();
    assert_eq!(resolved.options.epsilon, 7.0);
    assert_eq!(resolved.options.depth, task.depth);
    assert_eq!(resolved.snap, !task.snap);
    assert_eq!(resolved.corridor_mm, Some(40.0));
    assert!(!resolved.timing);
}

#[test]
fn a_source_says_when_its_file_changed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, "a").unwrap();
    let source = Source::of("scene.toml", Some(&path), b"a");
    assert!(source.path.as_ref().unwrap().is_absolute());
    source.check("scene", b"a").unwrap();
    let e = source.check("scene", b"b").unwrap_err();
    assert!(matches!(e, Error::InputChanged { .. }), "{e}");
    let message = e.to_string();
    assert!(
        message.contains("the scene ")
            && message.contains("scene.toml changed since the solution was written"),
        "{message}"
    );
    // The digest is the published FNV-1a (draft-eastlake-fnv's vector).
    assert_eq!(crate::task::digest(b"a"), "fnv1a64:af63dc4c8601ec8c");
}

/// A solution of no points that records `opened`'s task and scene.
fn recording(opened: &Opened) -> Solution {
    let mut parameters = Parameters::from_format_1(&serde_json::json!({}), "test").unwrap();
    parameters.inputs = Some(Inputs {
        task: opened.task_source.clone(),
        scene: opened.scene_source.clone(),
        library: Source::of("library", None, b""),
        reference: Source::of("reference", None, b""),
        scene_files: opened.scene_files.clone(),
    });
    Solution {
        parameters,
        points: Vec::new(),
        sequence: Vec::new(),
        duration_s: 0.0,
        met: 0,
        max_cost: None,
        mean_cost: None,
        stats: crate::task::Stats {
            nodes: 0,
            primitives_executed: 0,
            fk_samples: 0,
            seconds: 0.0,
            engine: "incremental".into(),
            threads: 1,
            nodes_per_second: 0.0,
        },
        timing: None,
        met_on_time: None,
        late_tolerance_s: None,
    }
}

#[test]
fn reopen_opens_the_recorded_task_file_and_refuses_it_changed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("paint.toml");
    let (_, text) = crate::task::EMBEDDED[1];
    std::fs::write(&path, text).unwrap();
    let spec = path.display().to_string();
    let opened = Opened::open(Some(&spec), None).unwrap();
    let solution = recording(&opened);
    let again = reopen(&solution, None, None).unwrap();
    assert_eq!(again.task, opened.task);
    assert_eq!(again.scene_spec, opened.scene_spec);
    // Overrides are used as they are.
    let clean = reopen(&solution, None, Some("teo-clean")).unwrap();
    assert!(clean.task.is_none() && clean.scene_spec == "teo-clean");
    std::fs::write(&path, text.replace("epsilon = 0.1", "epsilon = 0.2")).unwrap();
    let e = reopen(&solution, None, None).unwrap_err();
    assert!(
        matches!(&e, Error::InputChanged { what, .. } if what == "task"),
        "{e}"
    );
    // A solution that records no library file cannot re-open one.
    let e = reopen_library(&solution, None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                field: Field::Actions,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn reopen_refuses_a_changed_urdf_or_mesh_of_the_scene_naming_it() {
    use crate::format::VersionedFile as _;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let limit = r#"<limit lower="-3" upper="3" effort="1" velocity="1"/>"#;
    let urdf = format!(
        r#"<robot name="arm"><link name="base"/>
<link name="upper"><collision><geometry><mesh filename="arm.obj"/></geometry></collision></link>
<link name="tip"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>{limit}</joint>
<joint name="j2" type="revolute"><parent link="upper"/><child link="tip"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>{limit}</joint>
</robot>
"#
    );
    let mesh = "v 0 0 0\nv 0.3 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\n";
    std::fs::write(d.join("arm.urdf"), &urdf).unwrap();
    std::fs::write(d.join("arm.obj"), mesh).unwrap();
    std::fs::write(
        d.join("arm.toml"),
        "format = 1\n[robot]\nmodel = \"arm.urdf\"\ntip = \"tip\"\n[[features]]\nkind = \"position\"\n",
    )
    .unwrap();
    let spec = d.join("arm.toml").display().to_string();
    let opened = Opened::open(None, Some(&spec)).unwrap();
    // The URDF and the mesh it names, not the scene file (its own source).
    let names: Vec<_> = opened
        .scene_files
        .iter()
        .map(|s| s.path.as_ref().unwrap().file_name().unwrap().to_owned())
        .collect();
    assert_eq!(names, ["arm.urdf", "arm.obj"]);
    let solution = recording(&opened);
    let text = solution.to_json();
    assert!(text.contains("scene_files"), "{text}");
    reopen(&solution, None, None).unwrap();
    let refused = |file: &str, what: &str| {
        let e = reopen(&solution, None, None).unwrap_err();
        match &e {
            Error::InputChanged { what: w, name, .. } => {
                assert_eq!(w, what, "{e}");
                assert!(name.ends_with(file), "{e}");
            }
            _ => panic!("{e}"),
        }
        assert!(e.to_string().contains(&format!("the {what} ")), "{e}");
    };
    // One more vertex: the body fitted to it may differ.
    std::fs::write(d.join("arm.obj"), format!("{mesh}v 0.3 0.05 0\n")).unwrap();
    refused("arm.obj", "scene's mesh");
    std::fs::write(d.join("arm.obj"), mesh).unwrap();
    reopen(&solution, None, None).unwrap();
    std::fs::write(d.join("arm.urdf"), urdf.replace("0.3 0 0", "0.4 0 0")).unwrap();
    refused("arm.urdf", "scene's URDF");
    // A file gone is named too.
    std::fs::write(d.join("arm.urdf"), &urdf).unwrap();
    std::fs::remove_file(d.join("arm.obj")).unwrap();
    let e = reopen(&solution, None, None).unwrap_err();
    assert!(
        matches!(&e, Error::Io { path, .. } if path.ends_with("arm.obj")),
        "{e}"
    );
    // An embedded scene's robot reads no file.
    assert!(
        Opened::open(None, Some("teo-paint"))
            .unwrap()
            .scene_files
            .is_empty()
    );
}
