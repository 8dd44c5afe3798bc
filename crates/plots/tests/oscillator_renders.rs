//! `oscillator` writes a PNG and an SVG of the requested size, with curves and axis text.

mod common;

use nao_cpg_plots::{OscillatorTrace, Size, oscillator};

#[test]
fn oscillator_renders_png_and_svg() {
    let time = common::time(300);
    let trace = OscillatorTrace {
        u1: common::sine(&time, 0.5, 0.0),
        v1: common::sine(&time, 0.3, 0.5),
        u2: common::sine(&time, 0.5, 3.1),
        v2: common::sine(&time, 0.3, 3.6),
        output: common::sine(&time, 0.4, 0.2),
        time,
    };
    let dir = tempfile::tempdir().unwrap();
    let size = Size {
        width: 640,
        height: 420,
    };
    oscillator(&trace, dir.path().join("osc.png"), size).unwrap();
    oscillator(&trace, dir.path().join("osc.svg"), size).unwrap();
    common::assert_png(&dir.path().join("osc.png"), size);
    common::assert_svg(
        &dir.path().join("osc.svg"),
        size,
        &["time t [s]", "u1", "v2", "o"],
    );
}
