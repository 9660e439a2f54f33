use super::*;
use crate::error::Field;
use proptest::prelude::*;

fn parse_str(text: &str) -> Result<TimeSeries> {
    parse(text, "demo.csv", &ReadOptions::default())
}

#[test]
fn reads_csv_with_header() {
    let s = parse_str("t,x_mm,y_mm\n0,1,2\n0.5,3,4\n").unwrap();
    assert_eq!(s.names(), ["x_mm", "y_mm"]);
    assert_eq!(s.times(), [0.0, 0.5]);
    assert_eq!(s.row(1), [3.0, 4.0]);
    assert_eq!(s.column(0).collect::<Vec<_>>(), [1.0, 3.0]);
}

#[test]
fn reads_yarp_log_with_absolute_time_and_default_names() {
    let s = parse_str("1 1418123.50 10 20\n2 1418123.55 11 21\n\n3 1418123.60 12 22\n").unwrap();
    assert_eq!(s.names(), ["v0", "v1"]);
    assert_eq!(s.times(), [1_418_123.50, 1_418_123.55, 1_418_123.60]);
    assert_eq!(s.row(2), [12.0, 22.0]);
}

#[test]
fn reads_comma_separated_log_and_user_names() {
    let options = ReadOptions {
        names: Some(vec!["a".into(), "b".into()]),
    };
    let s = parse("0,5.0,1,2\n1,5.1,3,4\n", "log", &options).unwrap();
    assert_eq!(s.names(), ["a", "b"]);
    assert_eq!(s.row(0), [1.0, 2.0]);
}

#[test]
fn wrong_number_of_names_for_log_is_refused() {
    let options = ReadOptions {
        names: Some(vec!["a".into()]),
    };
    let err = parse("0 5.0 1 2\n", "log", &options).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidParameter {
                field: Field::Names,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn selects_by_name_and_by_index() {
    let s = parse_str("t,a,b,c\n0,1,2,3\n1,4,5,6\n").unwrap();
    let by_name = s.select(&Column::parse_list("c,a")).unwrap();
    assert_eq!(by_name.names(), ["c", "a"]);
    assert_eq!(by_name.row(1), [6.0, 4.0]);
    let by_index = s.select(&Column::parse_list("0,2")).unwrap();
    assert_eq!(by_index.names(), ["a", "c"]);
    assert_eq!(by_index.row(0), [1.0, 3.0]);
}

#[test]
fn log_index_zero_is_the_first_value_not_seq_or_timestamp() {
    let s = parse_str("7 100.0 10 20\n8 100.1 11 21\n").unwrap();
    let picked = s.select(&[Column::Index(0)]).unwrap();
    assert_eq!(picked.column(0).collect::<Vec<_>>(), [10.0, 11.0]);
}

fn err_of(text: &str) -> String {
    parse_str(text).unwrap_err().to_string()
}

#[test]
fn empty_file_is_an_error() {
    assert!(matches!(
        parse_str("\n  \n# c\n"),
        Err(Error::EmptyFile { .. })
    ));
    assert!(err_of("").contains("demo.csv"));
}

#[test]
fn header_only_is_an_error() {
    assert!(matches!(parse_str("t,x\n"), Err(Error::HeaderOnly { .. })));
}

#[test]
fn ragged_row_names_line() {
    let e = parse_str("t,x,y\n0,1,2\n1,2\n").unwrap_err();
    assert!(
        matches!(
            e,
            Error::RaggedRow {
                line: 3,
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = parse_str("1 0.0 1 2\n2 0.1 1\n").unwrap_err();
    assert!(matches!(e, Error::RaggedRow { line: 2, .. }), "{e}");
}

#[test]
fn non_numeric_cell_names_line_and_column() {
    let e = parse_str("t,x\n0,1\n1,abc\n").unwrap_err();
    assert!(
        matches!(&e, Error::NotANumber { line: 3, column, value, .. } if column == "x" && value == "abc"),
        "{e}"
    );
    assert!(e.to_string().contains("line 3"));
}

#[test]
fn nan_and_inf_are_refused() {
    for bad in ["NaN", "inf", "-inf"] {
        let e = parse_str(&format!("t,x\n0,1\n1,{bad}\n")).unwrap_err();
        assert!(matches!(e, Error::NonFinite { line: 3, .. }), "{bad}: {e}");
    }
    let e = parse_str("1 0.0 nan\n").unwrap_err();
    assert!(matches!(e, Error::NonFinite { line: 1, .. }), "{e}");
}

#[test]
fn time_must_increase_strictly() {
    let e = parse_str("t,x\n0,1\n1,1\n1,2\n").unwrap_err();
    assert!(matches!(e, Error::TimeNotIncreasing { line: 4, .. }), "{e}");
    let e = parse_str("t,x\n0,1\n-1,1\n").unwrap_err();
    assert!(matches!(e, Error::TimeNotIncreasing { line: 3, .. }), "{e}");
}

#[test]
fn duplicate_column_names_are_refused() {
    let e = parse_str("t,x,x\n0,1,2\n").unwrap_err();
    assert!(
        matches!(&e, Error::DuplicateColumn { name, .. } if name == "x"),
        "{e}"
    );
}

#[test]
fn unknown_column_selected_lists_available() {
    let s = parse_str("t,x,y\n0,1,2\n").unwrap();
    let e = s.select(&[Column::Name("z".into())]).unwrap_err();
    assert!(matches!(e, Error::UnknownColumn { .. }));
    assert!(e.to_string().contains("0:x, 1:y"), "{e}");
    assert!(s.select(&[Column::Index(2)]).is_err());
}

#[test]
fn first_column_must_be_t() {
    let e = parse_str("time,x\n0,1\n").unwrap_err();
    assert!(e.to_string().contains("`t`"), "{e}");
}

#[test]
fn table_allows_missing_t() {
    let t = parse_table("a,b\n1,2\n3,4\n", "q.csv").unwrap();
    assert_eq!(t.names(), ["a", "b"]);
    assert_eq!(t.row(1), [3.0, 4.0]);
    assert_eq!(t.position("b"), Some(1));
}

#[test]
fn bad_file_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "t,x\n0,1\n0,2\n").unwrap();
    assert!(read(&input, &ReadOptions::default()).is_err());
    let missing = read(&dir.path().join("nope.csv"), &ReadOptions::default()).unwrap_err();
    assert!(missing.to_string().contains("nope.csv"));
}

proptest! {
    #[test]
    fn written_csv_reads_back_exactly(
        rows in prop::collection::vec(prop::collection::vec(-1e300f64..1e300, 3), 1..40),
        steps in prop::collection::vec(1e-9f64..10.0, 40),
        scale in prop::sample::select(vec![1e-12, 1e-3, 1.0, 1e6]),
    ) {
        let mut t = -3.0;
        let times: Vec<f64> = steps[..rows.len()].iter().map(|d| { t += d; t }).collect();
        let values: Vec<f64> = rows.iter().flatten().map(|v| v * scale).collect();
        let names = vec!["x_mm".to_owned(), "y".to_owned(), "painted_pct".to_owned()];
        let s = TimeSeries::new("mem", names, times, values).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        s.write_csv(&path).unwrap();
        let back = read(&path, &ReadOptions::default()).unwrap();
        prop_assert_eq!(back.names(), s.names());
        prop_assert_eq!(back.times(), s.times());
        prop_assert_eq!(back.values(), s.values());
    }
}

#[test]
fn sample_counts_are_capped_before_allocation() {
    assert_eq!(sample_count(47.0, 50.0, Field::Duration).unwrap(), 2351);
    assert_eq!(
        sample_count(MAX_SAMPLES as f64 - 1.0, 1.0, Field::Rate).unwrap(),
        MAX_SAMPLES
    );
    for (span, rate, says) in [
        (
            1e9,
            50.0,
            "1000000000 s at 50 Hz makes 50000000001 samples; at most 1000000",
        ),
        (1e20, 50.0, "1e20 s at 50 Hz makes 5e21 samples"),
        (47.0, 1e300, "47 s at 1e300 Hz makes 4.7"),
        (47.0, f64::INFINITY, "makes inf samples"),
        (47.0, f64::NAN, "makes NaN samples"),
        (1e-300, 50.0, "1e-300 s at 50 Hz is a single sample"),
    ] {
        let e = sample_count(span, rate, Field::Duration).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::Duration,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains(says), "{e} (wanted {says})");
    }
}

#[test]
fn a_utf8_byte_order_mark_is_skipped() {
    let s = parse(
        "\u{feff}t,x_mm\n0,1\n1,2\n",
        "bom.csv",
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(s.names(), ["x_mm"]);
    let t = parse_table("\u{feff}a,b\n1,2\n", "bom.csv").unwrap();
    assert_eq!(t.names(), ["a", "b"]);
}
