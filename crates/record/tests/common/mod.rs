//! A short recorded walk over obstacles, shared by the tests.
#![allow(dead_code)]

use std::path::Path;

use nao_record::{Recorder, RecordingStats};
use nao_sim::{CourseSpec, ObstacleCourse, RobotModel};
use nao_walk::{WalkConfig, walk};

/// The walk's settings: `seconds` long over three obstacles.
pub fn config(seconds: f64) -> WalkConfig {
    let mut config = WalkConfig {
        seconds,
        ..WalkConfig::default()
    };
    let spec = CourseSpec {
        x_range: (0.2, 1.0),
        ..CourseSpec::default()
    };
    config.sim.terrain = ObstacleCourse::random(3, 3, &spec);
    config
}

/// Records a walk to `path`, calling `also` on every step too; returns the stats and the
/// number of steps the walk had.
pub fn record(
    path: &Path,
    model: &RobotModel,
    config: &WalkConfig,
    every: usize,
    also: &mut dyn FnMut(&nao_walk::StepView<'_>),
) -> (RecordingStats, u64) {
    let mut recorder = Recorder::create(path, model, &config.sim)
        .expect("create")
        .record_every(every);
    let mut steps = 0;
    walk(model, cpg_core::CpgParams::TABLE_4, config, &mut |step| {
        steps += 1;
        recorder.record(step).expect("record");
        also(step);
    })
    .expect("walk");
    (recorder.finish().expect("finish"), steps)
}
