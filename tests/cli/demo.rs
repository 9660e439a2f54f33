//! `cgda demo`: the main job.

use super::*;

#[test]
fn quick_demo_writes_the_report_and_meets_both_tasks() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["demo", "--quick", "-o", "out"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("| task"), "table printed");
    let out = dir.path().join("out");
    let svgs = [
        "generalize_clean.svg",
        "generalize_paint.svg",
        "guided.svg",
        "sweep.svg",
        "comparison.svg",
        "primitives.svg",
        "clean.svg",
        "paint.svg",
        "timing_clean.svg",
        "timing_paint.svg",
        "wall.svg",
    ];
    for name in svgs
        .iter()
        .chain(&["results.csv", "report.md", "report.html"])
    {
        let len = std::fs::metadata(out.join(name)).map_or(0, |m| m.len());
        assert!(len > 0, "{name} missing or empty");
    }
    for name in svgs {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{name} is not XML: {e}"));
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(
        html.matches("<svg").count(),
        svgs.len(),
        "every figure inline"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "task,tau_s,xi_rad,primitives,depth,points_met,points,max_cost,mean_cost,cost_unit,nodes,seconds,\
         timed_s,late_points,peak_velocity_ratio,peak_acceleration_ratio,remeasure_differences,\
         worst_corridor_mm,points_met_on_time,time_in_search"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let all_met = |task: &str| rows.iter().any(|r| r[0] == task && r[5] == r[6]);
    assert!(all_met("clean"), "a clean run meets every point:\n{csv}");
    // With obstacles, contact painting and TEO's real body the quick
    // grid's best paint run meets 14 of 16 points on the embedded seeds (a
    // regression value; 15 with the radii model's capsules).
    assert!(
        rows.iter().any(|r| r[0] == "paint" && r[5] == "14"),
        "a paint run meets 14 points:\n{csv}"
    );
    // The worst corridor error: a distance for clean (position features),
    // none for paint; the best clean run's per point in the report.
    for r in &rows {
        match r[0] {
            "clean" => assert!(r[17].parse::<f64>().unwrap() >= 0.0, "{r:?}"),
            _ => assert!(r[17].is_empty(), "{r:?}"),
        }
    }
    // Both modes: each task's own setting also runs with time in the
    // search, whose met points are all on time, and the report says so.
    for task in ["clean", "paint"] {
        let timed: Vec<_> = rows
            .iter()
            .filter(|r| r[0] == task && r[19] == "true")
            .collect();
        assert_eq!(
            timed.len(),
            1,
            "{task}: one run with time in the search:\n{csv}"
        );
        assert_eq!(
            timed[0][5], timed[0][18],
            "{task}: met is met on time:\n{csv}"
        );
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("points met on time with time in the search"));
    assert!(md.contains("## Between points") && md.contains("corridor (mm)"));
    assert!(html.contains("<h2>Between points</h2>"));
    // Every run's timed trajectory keeps to the limits, measured by finite
    // differences of its rows.
    for r in &rows {
        for column in [14, 15] {
            let ratio: f64 = r[column].parse().unwrap();
            assert!(ratio > 0.0 && ratio <= 1.0 + 1e-9, "{r:?}");
        }
    }
}
