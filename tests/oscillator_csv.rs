//! `nao-cpg oscillator` writes Fig. 2's signals: one row per step with
//! t, u1, v1, u2, v2 and the output, oscillating at 2.28 Hz at k_f = 0.2.

mod common;

use common::{Csv, ok, upward_crossings};

#[test]
fn writes_the_oscillator_at_2_28_hz() {
    let dir = tempfile::tempdir().unwrap();
    ok(
        dir.path(),
        &[
            "oscillator",
            "--kf",
            "0.2",
            "--seconds",
            "10",
            "--csv",
            "fig2.csv",
        ],
    );
    let csv = Csv::read(&dir.path().join("fig2.csv"));
    assert_eq!(csv.header, ["t", "u1", "v1", "u2", "v2", "output"]);
    assert_eq!(csv.rows.len(), 10_001, "t = 0 and 10 000 steps of 1 ms");
    let (t, o) = (csv.column("t"), csv.column("output"));
    // The output is eq. 4 of the state columns.
    for r in &csv.rows {
        let expected = -r[1].max(0.0) + r[3].max(0.0);
        assert!((r[5] - expected).abs() < 1e-6);
    }
    let c = upward_crossings(&t[5000..], &o[5000..]);
    let f = (c.len() - 1) as f64 / (c[c.len() - 1] - c[0]);
    assert!((f - 2.28).abs() / 2.28 < 0.01, "{f} Hz");
}

#[test]
fn writes_to_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    let text = ok(
        dir.path(),
        &[
            "oscillator",
            "--seconds",
            "0.1",
            "--dt",
            "0.01",
            "--csv",
            "-",
        ],
    );
    let csv = Csv::parse(&text);
    assert_eq!(csv.rows.len(), 11);
    assert!((csv.rows[10][0] - 0.1).abs() < 1e-9);
}
