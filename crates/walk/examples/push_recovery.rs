//! How fast the trunk pitch recovers from a push, with and without pose
//! control (issue 5's push must-show), printed as a table.
//!
//! The gait walks flat ground; at 8 s a horizontal impulse along x hits the
//! torso. The trunk pitch, averaged over a sliding 1 s window (about two
//! steps, so the within-step swing cancels), is compared with its mean over
//! the 3 s before the push: the table gives the largest departure after the
//! push and how long after it the averaged pitch last left a ±0.01 rad band.
//! Pose control uses the gait's own mean pitch as eq. 7's reference
//! (`pose_reference_s` = 3 s); phase resetting is on throughout.
//!
//! Run: `cargo run --release -p nao-walk --example push_recovery [GAIT.json]`
//! (default `docs/evolved-seed-2.json`, from the repository root).

use cpg_core::{ControllerConfig, CpgParams};
use nao_walk::{Push, WalkConfig, walk};

const PUSH_AT_S: f64 = 8.0;
const BAND_RAD: f32 = 0.01;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/evolved-seed-2.json".into());
    let value: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path)?)?;
    let params: CpgParams = serde_json::from_value(value.get("params").cloned().unwrap_or(value))?;
    let model = nao_sim::nao::model()?;
    println!("gait {path}; push at {PUSH_AT_S} s; band ±{BAND_RAD} rad on the 1 s mean pitch");
    println!("impulse N s | pose control | fell | peak departure rad | last outside band, s after");
    for impulse in [0.3_f32, 0.6, -0.3, -0.6] {
        for k1 in [None, Some(0.3_f32), Some(1.0), Some(3.0), Some(10.0)] {
            let control = ControllerConfig {
                pose_control: k1.is_some(),
                pose: cpg_core::feedback::PoseController::new(k1.unwrap_or(10.0), 0.0)?,
                ..ControllerConfig::default()
            };
            let config = WalkConfig {
                seconds: PUSH_AT_S + 6.0,
                control,
                pose_reference_s: 3.0,
                pushes: vec![Push {
                    at_s: PUSH_AT_S,
                    impulse_n_s: [impulse, 0.0, 0.0],
                }],
                ..WalkConfig::default()
            };
            let mut pitch = Vec::new();
            let out = walk(&model, params, &config, &mut |v| {
                pitch.push((v.time_s, v.sensors.trunk_pitch));
            })?;
            let window = (1.0 / f64::from(config.sim.dt)).round() as usize;
            let mean: Vec<(f64, f32)> = pitch
                .windows(window)
                .map(|w| {
                    (
                        w[w.len() - 1].0,
                        w.iter().map(|p| p.1).sum::<f32>() / w.len() as f32,
                    )
                })
                .collect();
            let before: Vec<f32> = mean
                .iter()
                .filter(|(t, _)| (PUSH_AT_S - 3.0..PUSH_AT_S).contains(t))
                .map(|p| p.1)
                .collect();
            let base = before.iter().sum::<f32>() / before.len().max(1) as f32;
            let after = mean.iter().filter(|(t, _)| *t > PUSH_AT_S);
            let peak = after
                .clone()
                .map(|p| (p.1 - base).abs())
                .fold(0.0, f32::max);
            let last_out = after
                .rev()
                .find(|p| (p.1 - base).abs() > BAND_RAD)
                .map_or("never".into(), |p| format!("{:.2}", p.0 - PUSH_AT_S));
            let fell = if out.metrics.fell {
                format!("at {:.2} s", out.metrics.duration_s)
            } else {
                "no".into()
            };
            let pose = k1.map_or("off".into(), |k| format!("K1 = {k}"));
            if out.metrics.fell && out.metrics.duration_s < PUSH_AT_S {
                println!("{impulse:+11.1} | {pose:>12} | {fell:>9} | (fell before the push)");
                continue;
            }
            println!("{impulse:+11.1} | {pose:>12} | {fell:>9} | {peak:18.3} | {last_out}");
        }
    }
    Ok(())
}
