//! The convergence study: each gait file given, walked open loop 7 times (nominal + six small
//! pushes) at each physics setting given as `dt_ms:substeps:pgs`, one line per gait and setting.
//!
//! `cargo run --release -p nao-walk --example convergence -- 1:1:4 5:1:4 -- docs/*.json`

use std::time::Instant;

use cpg_core::{ControllerConfig, CpgParams};
use nao_walk::WalkConfig;
use nao_walk::ensemble::{EnsembleSummary, walk_perturbed};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let split = args.iter().position(|a| a == "--").unwrap_or(args.len());
    let settings: Vec<(f32, usize, usize)> = args[..split]
        .iter()
        .map(|s| {
            let p: Vec<&str> = s.split(':').collect();
            Ok::<_, Box<dyn std::error::Error>>((
                p[0].parse::<f32>()? / 1000.0,
                p.get(1).unwrap_or(&"1").parse()?,
                p.get(2).unwrap_or(&"4").parse()?,
            ))
        })
        .collect::<Result<_, _>>()?;
    let runs: usize = std::env::var("RUNS").ok().map_or(Ok(7), |r| r.parse())?;
    let model = nao_sim::nao::model()?;
    for gait in args.get(split + 1..).unwrap_or(&[]) {
        let params: CpgParams = if gait == "table4" {
            CpgParams::TABLE_4
        } else {
            let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(gait)?)?;
            serde_json::from_value(v["params"].clone())?
        };
        for &(dt, substeps, pgs) in &settings {
            let mut config = WalkConfig {
                control: ControllerConfig::open_loop(),
                ..WalkConfig::default()
            };
            config.sim.physics.dt = dt;
            config.sim.physics.substeps = substeps;
            config.sim.physics.pgs_iterations = pgs;
            let t = Instant::now();
            let out = walk_perturbed(&model, params, &config, runs)?;
            let s = EnsembleSummary::of(&out);
            let sim_s: f64 = out.iter().map(|o| o.metrics.duration_s).sum();
            println!(
                "{gait:32} dt {:4.1} ms x{substeps} pgs {pgs:2}: falls {}/{} median {:.3} m swings {:4.0} clearance {:5.1} mm lat {:.3} | {:5.0}x rt (2 threads)",
                dt * 1000.0,
                s.falls,
                s.runs,
                s.median_distance_m,
                s.median_swings,
                s.median_clearance_m * 1000.0,
                s.median_lateral_deviation_m,
                sim_s / t.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
