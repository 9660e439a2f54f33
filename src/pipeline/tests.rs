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
