//! `nao-cpg walk`: one simulated walk and its metrics.

use anyhow::{Context, Result};
use cpg_core::ControllerConfig;
use nao_sim::{CourseSpec, ObstacleCourse};
use nao_walk::{WalkConfig, walk};
use serde_json::json;

use crate::args::WalkArgs;
use crate::{body, params_file};

pub fn run(args: &WalkArgs) -> Result<()> {
    let params = params_file::load(args.params.as_deref())?;
    let model = body::model(&args.body)?;
    let mut config = WalkConfig {
        seconds: args.seconds,
        stop_on_fall: !args.no_stop_on_fall,
        ..WalkConfig::default()
    };
    if args.open_loop {
        config.control = ControllerConfig::open_loop();
    }
    config.sim.terrain = match (&args.terrain, args.obstacles) {
        (Some(path), _) => ObstacleCourse::from_file(path)
            .with_context(|| format!("cannot load the terrain {}", path.display()))?,
        (None, Some(n)) => ObstacleCourse::random(args.seed, n, &CourseSpec::default()),
        (None, None) => ObstacleCourse::flat(),
    };
    let out = walk(&model, params, &config, &mut |_| {}).context("the walk failed")?;
    let m = &out.metrics;
    if args.json {
        let value = json!({
            "distance_m": m.distance_m,
            "velocity_mps": m.velocity_mps,
            "lateral_deviation_m": m.lateral_deviation_m,
            "max_lateral_deviation_m": m.max_lateral_deviation_m,
            "duration_s": m.duration_s,
            "fell": m.fell,
            "fall_time_s": m.fall_time_s,
            "strongly_oscillates": m.strongly_oscillates,
            "fitness": out.fitness,
            "phase_resets": out.phase_resets,
            "closed_loop": !args.open_loop,
            "obstacles": config.sim.terrain.obstacles.len(),
        });
        println!("{value}");
    } else {
        println!(
            "walked {:.3} m in {:.2} s: {:.3} m/s, lateral deviation {:.3} m",
            m.distance_m, m.duration_s, m.velocity_mps, m.lateral_deviation_m
        );
        match m.fall_time_s {
            Some(t) => println!("fell at {t:.2} s"),
            None => println!("did not fall"),
        }
        println!(
            "strongly oscillates: {}; phase resets: {}; fitness {:.3} ({})",
            m.strongly_oscillates,
            out.phase_resets,
            out.fitness,
            if args.open_loop {
                "open loop"
            } else {
                "closed loop"
            }
        );
    }
    Ok(())
}
