//! `fitness_history` draws best and mean fitness, and the ± 1 std band only when it is given.

mod common;

use nao_cpg_plots::{FitnessHistory, Size, fitness_history};

#[test]
fn fitness_history_renders_png_and_svg() {
    let best: Vec<f64> = (0..30).map(|g| 1.0 - (-(g as f64) / 6.0).exp()).collect();
    let mean: Vec<f64> = best.iter().map(|b| 0.6 * b).collect();
    let history = FitnessHistory {
        std: Some(vec![0.1; best.len()]),
        best,
        mean,
    };
    let dir = tempfile::tempdir().unwrap();
    let size = Size {
        width: 800,
        height: 600,
    };
    fitness_history(&history, dir.path().join("fit.png"), size).unwrap();
    fitness_history(&history, dir.path().join("fit.svg"), size).unwrap();
    common::assert_png(&dir.path().join("fit.png"), size);
    let labels = ["generation", "fitness", "best", "mean", "mean ± 1 std"];
    common::assert_svg(&dir.path().join("fit.svg"), size, &labels);

    let no_band = FitnessHistory {
        std: None,
        ..history
    };
    fitness_history(&no_band, dir.path().join("plain.svg"), size).unwrap();
    let texts = common::svg_texts(&std::fs::read_to_string(dir.path().join("plain.svg")).unwrap());
    assert!(texts.iter().any(|t| t == "best") && !texts.iter().any(|t| t.contains("std")));
}
