//! Where a walk's foot slip comes from: each gait given walks 16 s open loop on flat ground, and
//! every control period each foot's contacts are read (normal force, friction force, the foot's
//! velocity at the points). The samples are binned by the foot's load; per bin: its share of
//! the samples in contact, the forward slip made in it (m: the foot's forward velocity at its
//! centre of pressure, integrated), and how close the friction was to Coulomb's limit,
//! Σ friction / (µ Σ normal force). Slip made at the limit under a light load is a foot
//! dragged along the ground.
//!
//! `cargo run --release -p nao-cpg-experiments --bin foot_slip -- gaits/*.json`
//! (`DT_MS`, `PGS`, `CONTACT_HZ`, `CONTACT_DAMPING`, `FRICTION`, `STABILIZATION` change the
//! physics).

use anyhow::Context;
use cpg_core::ControllerConfig;
use nao_cpg_experiments::gait_params;
use nao_sim::rapier3d::math::Vector;
use nao_walk::{WalkConfig, walk};

/// Upper edges of the load bins, N.
const BINS_N: [f32; 5] = [2.0, 5.0, 15.0, 30.0, f32::INFINITY];

#[derive(Default, Clone, Copy)]
struct Bin {
    samples: usize,
    forward_slip_m: f64,
    saturation_sum: f64,
}

/// The environment variable `name` parsed, if it is set.
fn env<T: std::str::FromStr>(name: &str) -> anyhow::Result<Option<T>> {
    match std::env::var(name) {
        Ok(v) => Ok(Some(
            v.parse()
                .ok()
                .with_context(|| format!("{name}={v} is not a number"))?,
        )),
        Err(_) => Ok(None),
    }
}

fn main() -> anyhow::Result<()> {
    let model = nao_sim::nao::model()?;
    let mut config = WalkConfig {
        control: ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    let physics = &mut config.sim.physics;
    if let Some(dt) = env::<f32>("DT_MS")? {
        physics.dt = dt / 1000.0;
    }
    if let Some(pgs) = env("PGS")? {
        physics.pgs_iterations = pgs;
    }
    if let Some(hz) = env("CONTACT_HZ")? {
        physics.contact_frequency_hz = hz;
    }
    if let Some(zeta) = env("CONTACT_DAMPING")? {
        physics.contact_damping_ratio = zeta;
    }
    if let Some(mu) = env("FRICTION")? {
        physics.friction = mu;
    }
    if let Some(n) = env("STABILIZATION")? {
        physics.stabilization_iterations = n;
    }
    physics.validate()?;
    let mu = physics.friction;
    let period = f64::from(physics.control_period_s);
    println!("physics: {}", physics.describe());
    for gait in std::env::args().skip(1) {
        let params = gait_params(&gait)?;
        let mut bins = [Bin::default(); BINS_N.len()];
        let out = walk(&model, params, &config, &mut |v| {
            for side in 0..2 {
                let contacts = v.sim.foot_contacts(side);
                let load: f32 = contacts.iter().map(|c| c.normal_force).sum();
                if load <= 0.0 {
                    continue;
                }
                let friction: f32 = contacts.iter().map(|c| c.friction_force).sum();
                let velocity = contacts
                    .iter()
                    .fold(Vector::ZERO, |a, c| a + c.velocity * c.normal_force)
                    / load;
                let bin = BINS_N.iter().position(|&edge| load <= edge).unwrap_or(0);
                let b = &mut bins[bin];
                b.samples += 1;
                b.saturation_sum += f64::from(friction / (mu * load));
                b.forward_slip_m += f64::from(velocity.x) * period;
            }
        })?;
        let total: usize = bins.iter().map(|b| b.samples).sum();
        println!(
            "{gait}: {:.3} m in {:.1} s{}, forward slip {:.3} m, {total} foot-samples in contact",
            out.metrics.distance_m,
            out.metrics.duration_s,
            if out.metrics.fell { " (fell)" } else { "" },
            out.metrics.forward_slip_m,
        );
        let mut lower = 0.0;
        for (b, edge) in bins.iter().zip(BINS_N) {
            if b.samples > 0 {
                println!(
                    "  load {lower:3.0}-{edge:<3.0} N: {:5.1}% of the samples, forward slip {:+.3} m, friction/limit {:.2}",
                    100.0 * b.samples as f64 / total as f64,
                    b.forward_slip_m,
                    b.saturation_sum / b.samples as f64,
                );
            }
            lower = edge;
        }
    }
    Ok(())
}
