//! Bad input (extension, size, empty, non-finite or mis-sized data, unwritable path) gives the
//! matching `PlotError` variant and writes no file.

use nao_cpg_plots::*;

fn trace(n: usize) -> OscillatorTrace {
    let v = vec![0.5; n];
    OscillatorTrace {
        time: (0..n).map(|k| k as f64).collect(),
        u1: v.clone(),
        v1: v.clone(),
        u2: v.clone(),
        v2: v.clone(),
        output: v,
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let dir = tempfile::tempdir().unwrap();
    let size = Size::default();
    let png = dir.path().join("out.png");

    let err = oscillator(&trace(10), dir.path().join("out.jpg"), size).unwrap_err();
    assert!(matches!(err, PlotError::UnknownExtension { .. }), "{err}");
    let err = oscillator(&trace(10), dir.path().join("out"), size).unwrap_err();
    assert!(matches!(err, PlotError::UnknownExtension { .. }), "{err}");

    let err = oscillator(
        &trace(10),
        &png,
        Size {
            width: 0,
            height: 600,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::EmptySize {
                width: 0,
                height: 600
            }
        ),
        "{err}"
    );

    let err = oscillator(&trace(0), &png, size).unwrap_err();
    assert!(
        matches!(&err, PlotError::EmptyData { series, .. } if series == "time"),
        "{err}"
    );

    let mut nan = trace(10);
    nan.v2[7] = f64::NAN;
    let err = oscillator(&nan, &png, size).unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, index: 7, .. } if series == "v2"),
        "{err}"
    );

    let mut short = trace(10);
    short.output.pop();
    let err = oscillator(&short, &png, size).unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::LengthMismatch {
                expected: 10,
                found: 9,
                ..
            }
        ),
        "{err}"
    );

    let err = joint_targets(
        &JointTargets {
            time: vec![0.0, 1.0],
            ..Default::default()
        },
        &png,
        size,
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::EmptyData { .. }), "{err}");

    let negative = FitnessHistory {
        best: vec![1.0],
        mean: vec![0.5],
        std: Some(vec![-0.1]),
    };
    let err = fitness_history(&negative, &png, size).unwrap_err();
    assert!(
        matches!(err, PlotError::OutOfRange { index: 0, .. }),
        "{err}"
    );

    let flat = Obstacle {
        x: 1.0,
        y: 0.0,
        width: 0.0,
        length: 1.0,
        label: "box".into(),
    };
    let torso = TorsoPath {
        x: vec![0.0, 1.0],
        y: vec![0.0, 0.0],
        obstacles: vec![flat],
    };
    let err = torso_path(&torso, &png, size).unwrap_err();
    assert!(
        matches!(&err, PlotError::OutOfRange { series, .. } if series == "obstacles[0].width"),
        "{err}"
    );

    let mut infinite = PhaseReset {
        time: vec![0.0, 1.0],
        pacemaker: vec![0.0, 1.0],
        left_force: vec![0.0, 1.0],
        right_force: vec![1.0, 0.0],
        ..Default::default()
    };
    infinite.releases = vec![f64::INFINITY];
    let err = phase_reset(&infinite, &png, size).unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFinite { series, .. } if series == "releases"),
        "{err}"
    );

    assert!(!png.exists(), "an input error wrote a file");

    for ext in ["png", "svg"] {
        let unwritable = dir.path().join("no such dir").join(format!("out.{ext}"));
        let err = oscillator(&trace(10), &unwritable, size).unwrap_err();
        assert!(
            matches!(&err, PlotError::Io { path, .. } if path == &unwritable),
            "{err}"
        );
    }
}
