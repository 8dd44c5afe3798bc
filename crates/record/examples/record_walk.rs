//! Records a walk of the NAO over a few obstacles to an MCAP file for Foxglove.
//!
//! ```text
//! cargo run --release -p nao-record --example record_walk -- OUT.mcap [SECONDS] [--timing]
//! ```
//!
//! SECONDS defaults to 4. The course is `ObstacleCourse::random(7, 4, ...)`: four obstacles
//! between 0.2 m and 1.0 m ahead. With `--timing` the same walk is also run once without the
//! recorder, and the slow-down (recorded walk time over bare walk time) is printed.

use std::time::Instant;

use nao_record::Recorder;
use nao_sim::{CourseSpec, ObstacleCourse};
use nao_walk::{WalkConfig, walk};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut path = None;
    let mut seconds = 4.0;
    let mut timing = false;
    for arg in args.by_ref() {
        if arg == "--timing" {
            timing = true;
        } else if path.is_none() {
            path = Some(arg);
        } else {
            seconds = arg.parse()?;
        }
    }
    let path = path.ok_or("usage: record_walk OUT.mcap [SECONDS] [--timing]")?;
    let model = nao_sim::nao::model()?;
    let mut config = WalkConfig {
        seconds,
        ..WalkConfig::default()
    };
    let spec = CourseSpec {
        x_range: (0.2, 1.0),
        ..CourseSpec::default()
    };
    config.sim.terrain = ObstacleCourse::random(7, 4, &spec);
    let params = cpg_core::CpgParams::TABLE_4;

    let bare_s = if timing {
        let start = Instant::now();
        walk(&model, params, &config, &mut |_| {})?;
        Some(start.elapsed().as_secs_f64())
    } else {
        None
    };

    let start = Instant::now();
    let mut recorder = Recorder::create(&path, &model, &config.sim)?;
    let mut error = None;
    let mut simulated = 0.0;
    let outcome = walk(&model, params, &config, &mut |step| {
        simulated = step.time_s;
        if let Err(e) = recorder.record(step) {
            error.get_or_insert(e);
        }
    })?;
    if let Some(e) = error {
        return Err(e.into());
    }
    let stats = recorder.finish()?;
    let recorded_s = start.elapsed().as_secs_f64();

    println!(
        "{path}: {} steps, {} messages, {} bytes over {simulated:.3} simulated s ({:.1} KiB per simulated s); walked {:.3} m, fell: {}",
        stats.steps,
        stats.messages,
        stats.bytes,
        stats.bytes as f64 / simulated.max(1e-9) / 1024.0,
        outcome.metrics.distance_m,
        outcome.metrics.fell,
    );
    if let Some(bare_s) = bare_s {
        println!(
            "timing: walk {bare_s:.3} s bare, {recorded_s:.3} s recording: slow-down x{:.2}",
            recorded_s / bare_s
        );
    }
    Ok(())
}
