//! `torso_path` draws the path and every obstacle with its label, on equal axis scales.

mod common;

use nao_cpg_plots::{Obstacle, Size, TorsoPath, torso_path};

#[test]
fn torso_path_renders_png_and_svg() {
    let x: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
    let path = TorsoPath {
        y: x.iter().map(|x| 0.02 * (6.0 * x).sin()).collect(),
        x,
        obstacles: vec![
            Obstacle {
                x: 0.6,
                y: 0.0,
                width: 0.05,
                length: 0.8,
                label: "round".into(),
            },
            Obstacle {
                x: 1.3,
                y: 0.1,
                width: 0.3,
                length: 0.5,
                label: "rectangular".into(),
            },
        ],
    };
    let dir = tempfile::tempdir().unwrap();
    let size = Size {
        width: 800,
        height: 500,
    };
    torso_path(&path, dir.path().join("torso.png"), size).unwrap();
    torso_path(&path, dir.path().join("torso.svg"), size).unwrap();
    common::assert_png(&dir.path().join("torso.png"), size);
    let labels = [
        "x forward [m]",
        "y left [m]",
        "round",
        "rectangular",
        "torso",
    ];
    common::assert_svg(&dir.path().join("torso.svg"), size, &labels);

    // Equal scales: the 0.3 m x 0.5 m obstacle is drawn 3:5 in pixels (to rounding).
    let svg = std::fs::read_to_string(dir.path().join("torso.svg")).unwrap();
    let attr = |tag: &str, name: &str| -> f64 {
        let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[at..].split('"').next().unwrap().parse().unwrap()
    };
    // Filled obstacle-coloured rectangles: the two obstacles and the legend's swatch; the
    // widest is the 0.3 m one.
    let widest = svg
        .split("<rect")
        .filter(|t| t.contains("fill=\"#966E46\""))
        .max_by(|a, b| attr(a, "width").total_cmp(&attr(b, "width")))
        .expect("obstacles drawn");
    let ratio = attr(widest, "width") / attr(widest, "height");
    assert!(
        (ratio / 0.6 - 1.0).abs() < 0.03,
        "drawn with aspect {ratio}, not 0.6"
    );
}
