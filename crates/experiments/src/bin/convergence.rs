//! The convergence study: each gait given, walked open loop 7 times (nominal + six small pushes)
//! at each physics setting given as `dt_ms:substeps:pgs[:contact_hz[:damping_ratio]]`, one line
//! per gait and setting.
//!
//! `cargo run --release -p nao-cpg-experiments --bin convergence -- 1:1:4 5:1:4 -- gaits/*.json table4`
//! (`RUNS=N` for another ensemble size; `FEEDBACK=own` walks each gait with the feedback its
//! file records, e.g. a gait evolved with the gyro, instead of open loop).
//! docs/experiments/fidelity.md holds its tables.

use std::time::Instant;

use anyhow::{Context, bail};
use cpg_core::ControllerConfig;
use nao_cpg_experiments::gait_with_feedback;
use nao_walk::WalkConfig;
use nao_walk::ensemble::{EnsembleSummary, walk_perturbed};
use nao_walk::spec::WalkSpec;

/// One physics setting of the study.
#[derive(Debug, Clone, Copy)]
struct Setting {
    dt_s: f32,
    substeps: usize,
    pgs_iterations: usize,
    contact_hz: f32,
    contact_damping_ratio: f32,
}

/// Field `i` of a setting parsed, `default` when the setting stops before it, `None` when it
/// does not parse.
fn field<T: std::str::FromStr>(parts: &[&str], i: usize, default: T) -> Option<T> {
    parts.get(i).map_or(Some(default), |p| p.parse().ok())
}

impl Setting {
    /// `dt_ms[:substeps[:pgs[:contact_hz[:damping_ratio]]]]`, e.g. `2:1:4`; the fields left out
    /// take the defaults (1 substep, 4 PGS iterations, the default contact).
    fn parse(text: &str) -> anyhow::Result<Self> {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() > 5 {
            bail!("setting {text:?} has more than dt_ms:substeps:pgs:contact_hz:damping_ratio");
        }
        let context =
            || format!("setting {text:?} is not dt_ms:substeps:pgs:contact_hz:damping_ratio");
        let physics = nao_sim::Physics::default();
        Ok(Setting {
            dt_s: parts[0].parse::<f32>().ok().with_context(context)? / 1000.0,
            substeps: field(&parts, 1, 1).with_context(context)?,
            pgs_iterations: field(&parts, 2, 4).with_context(context)?,
            contact_hz: field(&parts, 3, physics.contact_frequency_hz).with_context(context)?,
            contact_damping_ratio: field(&parts, 4, physics.contact_damping_ratio)
                .with_context(context)?,
        })
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(split) = args.iter().position(|a| a == "--") else {
        bail!(
            "usage: convergence SETTING... -- GAIT...   (SETTING: dt_ms:substeps:pgs:contact_hz:damping_ratio)"
        );
    };
    let settings: Vec<Setting> = args[..split]
        .iter()
        .map(|s| Setting::parse(s))
        .collect::<anyhow::Result<_>>()?;
    let runs: usize = match std::env::var("RUNS") {
        Ok(r) => r
            .parse()
            .with_context(|| format!("RUNS={r} is not a count"))?,
        Err(_) => 7,
    };
    let own_feedback = match std::env::var("FEEDBACK").as_deref() {
        Ok("own") => true,
        Ok("open") | Err(_) => false,
        Ok(other) => bail!("FEEDBACK={other} is neither `open` nor `own`"),
    };
    let model = nao_sim::nao::model()?;
    for gait in &args[split + 1..] {
        let (params, own) = gait_with_feedback(gait)?;
        let feedback = own_feedback.then_some(own);
        for s in &settings {
            let mut config = match feedback {
                Some(feedback) => WalkSpec {
                    feedback,
                    ..WalkSpec::default()
                }
                .config()?,
                None => WalkConfig {
                    control: ControllerConfig::open_loop(),
                    ..WalkConfig::default()
                },
            };
            config.sim.physics.dt = s.dt_s;
            config.sim.physics.substeps = s.substeps;
            config.sim.physics.pgs_iterations = s.pgs_iterations;
            config.sim.physics.contact_frequency_hz = s.contact_hz;
            config.sim.physics.contact_damping_ratio = s.contact_damping_ratio;
            let t = Instant::now();
            let out = walk_perturbed(&model, params, &config, runs)?;
            let summary = EnsembleSummary::of(&out);
            let sim_s: f64 = out.iter().map(|o| o.metrics.duration_s).sum();
            println!(
                "{gait:32} {} dt {:4.1} ms x{} pgs {:2} {:3} Hz/{}: falls {}/{} median {:.3} m swings {:4.0} clearance {:5.1} mm lat {:.3} | {:5.0}x rt ({} threads)",
                feedback.map_or_else(|| "open loop".to_owned(), |f| f.describe()),
                s.dt_s * 1000.0,
                s.substeps,
                s.pgs_iterations,
                s.contact_hz,
                s.contact_damping_ratio,
                summary.falls,
                summary.runs,
                summary.median_distance_m,
                summary.median_swings,
                summary.median_clearance_m * 1000.0,
                summary.median_lateral_deviation_m,
                sim_s / t.elapsed().as_secs_f64(),
                rayon::current_num_threads(),
            );
        }
    }
    Ok(())
}
