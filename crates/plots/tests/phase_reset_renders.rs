//! `phase_reset` draws the pacemaker, both foot forces and a legend naming the reset markers.

mod common;

use nao_cpg_plots::{PhaseReset, Size, phase_reset};

#[test]
fn phase_reset_renders_png_and_svg() {
    let time = common::time(400);
    let force = |phase| {
        common::sine(&time, 20.0, phase)
            .iter()
            .map(|f| f.max(0.0))
            .collect()
    };
    let reset = PhaseReset {
        pacemaker: common::sine(&time, 1.0, 0.0),
        left_force: force(0.0),
        right_force: force(std::f64::consts::PI),
        hold_starts: vec![1.0, 3.0],
        releases: vec![1.2, 3.1],
        time: time.clone(),
    };
    let dir = tempfile::tempdir().unwrap();
    let size = Size {
        width: 900,
        height: 700,
    };
    phase_reset(&reset, dir.path().join("reset.png"), size).unwrap();
    phase_reset(&reset, dir.path().join("reset.svg"), size).unwrap();
    common::assert_png(&dir.path().join("reset.png"), size);
    let labels = [
        "time t [s]",
        "force [N]",
        "pacemaker o",
        "left foot",
        "right foot",
        "reset instant",
        "release",
    ];
    common::assert_svg(&dir.path().join("reset.svg"), size, &labels);
}
