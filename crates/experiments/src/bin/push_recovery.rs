//! How the trunk pitch recovers from pushes, with and without pose control
//! (does pose control bring the trunk back after a push?), printed as tables.
//!
//! Each gait walks flat ground and is pushed along x on the torso. The trunk
//! pitch, averaged over a sliding 1 s window (about two steps, so the
//! within-step swing cancels), is compared with its mean over the 3 s before
//! the push. Pose control uses the gait's own mean pitch as eq. 7's reference
//! (`pose_reference_s` = 3 s); phase resetting is on throughout (jump resets
//! for the jump gait, which was evolved with them).
//!
//! - Blows (±0.3, ±0.6 N s at 8 s): the largest departure after the blow and
//!   how long after it the averaged pitch last left ±[`BLOW_BAND_RAD`].
//! - Steady pushes (±1, ±2 N for 5 s from 8, 8.3, 8.6 or 9.1 s): the largest
//!   departure from [`SETTLE_S`] after the push starts until it ends, and in
//!   how many of the runs it stayed within ±[`STEADY_BAND_RAD`]; "none" is
//!   the same measure without a push, the gait's own wander.
//!
//! Run: `cargo run --release -p nao-cpg-experiments --bin push_recovery [GAIT.json ...]`
//! (default: four of the gaits in gaits/, from the repository root).

use cpg_core::feedback::PoseController;
use cpg_core::{ControllerConfig, CpgParams, ResetMethod};
use nao_cpg_experiments::gait_params;
use nao_walk::{Push, WalkConfig, walk};

const BLOW_AT_S: f64 = 8.0;
const BLOW_BAND_RAD: f32 = 0.01;
const STEADY_S: f64 = 5.0;
const SETTLE_S: f64 = 2.0;
const STEADY_BAND_RAD: f32 = 0.02;
const ONSETS_S: [f64; 4] = [8.0, 8.3, 8.6, 9.1];

/// Eq. 7 off, alone (K1 = 0.5) and with the integral term (K_I = 2 /s).
const POSE: [(&str, Option<(f32, f32)>); 3] = [
    ("off", None),
    ("K1 0.5", Some((0.5, 0.0))),
    ("K1 0.5 KI 2", Some((0.5, 2.0))),
];

struct Run {
    fell: bool,
    /// (time s, 1 s mean pitch rad) after the window fills.
    mean_pitch: Vec<(f64, f32)>,
}

fn run(
    model: &nao_sim::RobotModel,
    params: CpgParams,
    jump: bool,
    pose: Option<(f32, f32)>,
    push: Option<Push>,
    seconds: f64,
) -> anyhow::Result<Run> {
    let (k1, ki) = pose.unwrap_or((0.0, 0.0));
    let control = ControllerConfig {
        pose_control: pose.is_some(),
        pose: PoseController::with_integral(k1, 0.0, ki)?,
        reset_method: if jump {
            ResetMethod::Jump
        } else {
            ResetMethod::Hold
        },
        ..ControllerConfig::default()
    };
    let config = WalkConfig {
        seconds,
        control,
        pose_reference_s: 3.0,
        pushes: push.into_iter().collect(),
        ..WalkConfig::default()
    };
    let mut pitch = Vec::new();
    let out = walk(model, params, &config, &mut |v| {
        pitch.push((v.time_s, v.sensors.trunk_pitch));
    })?;
    let window = (1.0 / f64::from(config.sim.physics.dt)).round() as usize;
    let mean_pitch = pitch
        .windows(window)
        .map(|w| {
            (
                w[w.len() - 1].0,
                w.iter().map(|p| p.1).sum::<f32>() / w.len() as f32,
            )
        })
        .collect();
    Ok(Run {
        fell: out.metrics.fell,
        mean_pitch,
    })
}

impl Run {
    fn mean_over(&self, from: f64, to: f64) -> f32 {
        let v: Vec<f32> = self.between(from, to).map(|p| p.1).collect();
        v.iter().sum::<f32>() / v.len().max(1) as f32
    }

    fn between(&self, from: f64, to: f64) -> impl DoubleEndedIterator<Item = &(f64, f32)> + Clone {
        self.mean_pitch
            .iter()
            .filter(move |p| (from..=to).contains(&p.0))
    }

    /// The mean pitch's mean over the 3 s before `at`.
    fn baseline(&self, at: f64) -> f32 {
        self.mean_over(at - 3.0, at)
    }

    /// Largest departure of the mean pitch from `base` over `[from, to]`.
    fn departure(&self, base: f32, from: f64, to: f64) -> f32 {
        self.between(from, to)
            .map(|p| (p.1 - base).abs())
            .fold(0.0, f32::max)
    }
}

fn main() -> anyhow::Result<()> {
    let mut paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        paths = [
            "evolved-seed-2",
            "obstacle-gait",
            "short-course-gait",
            "jump-gait",
        ]
        .map(|g| format!("gaits/{g}.json"))
        .into();
    }
    let model = nao_sim::nao::model()?;
    for path in &paths {
        let params = gait_params(path)?;
        let jump = path.contains("jump");
        println!("\n{path}{}", if jump { " (jump resets)" } else { "" });
        println!(
            "blows at {BLOW_AT_S} s: peak departure rad / last outside ±{BLOW_BAND_RAD} rad, s after"
        );
        println!(
            "{:>12} | {:>14} {:>14} {:>14} {:>14}",
            "pose control", "+0.3 N s", "-0.3 N s", "+0.6 N s", "-0.6 N s"
        );
        for (name, pose) in POSE {
            let mut line = format!("{name:>12} |");
            for impulse in [0.3_f32, -0.3, 0.6, -0.6] {
                let push = Push::blow(BLOW_AT_S, [impulse, 0.0, 0.0]);
                let r = run(&model, params, jump, pose, Some(push), BLOW_AT_S + 6.0)?;
                if r.fell {
                    line += &format!(" {:>14}", "fell");
                    continue;
                }
                let end = BLOW_AT_S + 6.0;
                let base = r.baseline(BLOW_AT_S);
                let peak = r.departure(base, BLOW_AT_S, end);
                let last = r
                    .between(BLOW_AT_S, end)
                    .rev()
                    .find(|p| (p.1 - base).abs() > BLOW_BAND_RAD)
                    .map_or("never".into(), |p| format!("{:.2}", p.0 - BLOW_AT_S));
                line += &format!(" {:>14}", format!("{peak:.3} / {last}"));
            }
            println!("{line}");
        }
        println!(
            "steady pushes for {STEADY_S} s, from {ONSETS_S:?} s: largest departure rad from {SETTLE_S} s in to the end (runs within ±{STEADY_BAND_RAD} rad)"
        );
        println!(
            "{:>12} | {:>14} {:>14} {:>14} {:>14} {:>14}",
            "pose control", "none", "+1 N", "-1 N", "+2 N", "-2 N"
        );
        for (name, pose) in POSE {
            let mut line = format!("{name:>12} |");
            for force in [0.0_f32, 1.0, -1.0, 2.0, -2.0] {
                let (mut worst, mut within, mut falls) = (0.0_f32, 0, 0);
                for at in ONSETS_S {
                    let push =
                        (force != 0.0).then(|| Push::steady(at, [force, 0.0, 0.0], STEADY_S));
                    let r = run(&model, params, jump, pose, push, at + STEADY_S + 1.0)?;
                    if r.fell {
                        falls += 1;
                        continue;
                    }
                    let d = r.departure(r.baseline(at), at + SETTLE_S, at + STEADY_S);
                    worst = worst.max(d);
                    within += usize::from(d <= STEADY_BAND_RAD);
                }
                let fell = if falls > 0 {
                    format!(" {falls}F")
                } else {
                    String::new()
                };
                line += &format!(" {:>14}", format!("{worst:.3} ({within}/4){fell}"));
            }
            println!("{line}");
        }
    }
    Ok(())
}
