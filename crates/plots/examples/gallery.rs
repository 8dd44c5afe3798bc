//! Renders every figure from synthetic data into a folder (default: the current one), as PNG
//! and SVG: `cargo run -p nao-cpg-plots --example gallery -- /tmp/plots`.

use std::f64::consts::TAU;
use std::path::PathBuf;

use nao_cpg_plots::*;

/// One Matsuoka oscillator (extensor 1, flexor 2), explicit Euler.
fn matsuoka(duration: f64, dt: f64) -> OscillatorTrace {
    let (tau, tau_adapt, beta, w, ue) = (0.28, 0.6, 2.5, 2.5, 1.0);
    let mut trace = OscillatorTrace::default();
    let (mut u1, mut v1, mut u2, mut v2) = (0.1, 0.0, 0.0, 0.0);
    let steps = (duration / dt) as usize;
    for k in 0..=steps {
        let (y1, y2) = (f64::max(u1, 0.0), f64::max(u2, 0.0));
        trace.time.push(k as f64 * dt);
        trace.u1.push(u1);
        trace.v1.push(v1);
        trace.u2.push(u2);
        trace.v2.push(v2);
        trace.output.push(y1 - y2);
        let du1 = (-u1 - beta * v1 - w * y2 + ue) / tau;
        let dv1 = (-v1 + y1) / tau_adapt;
        let du2 = (-u2 - beta * v2 - w * y1 + ue) / tau;
        let dv2 = (-v2 + y2) / tau_adapt;
        u1 += dt * du1;
        v1 += dt * dv1;
        u2 += dt * du2;
        v2 += dt * dv2;
    }
    trace
}

fn wave(time: &[f64], amplitude: f64, phase: f64, bias: f64) -> Vec<f64> {
    time.iter()
        .map(|t| bias + amplitude * (TAU * t + phase).sin())
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&dir)?;
    let size = Size::default();

    let trace = matsuoka(5.0, 0.002);
    let time: Vec<f64> = (0..=400).map(|k| f64::from(k) * 0.01).collect();
    let named = |name: &str, a, p, b| (name.to_owned(), wave(&time, a, p, b));
    let joints = JointTargets {
        time: time.clone(),
        legs_sagittal: vec![
            named("LHipPitch", 0.3, 0.0, -0.4),
            named("RHipPitch", 0.3, TAU / 2.0, -0.4),
            named("LKneePitch", 0.4, 0.5, 0.8),
            named("RKneePitch", 0.4, 0.5 + TAU / 2.0, 0.8),
        ],
        legs_coronal: vec![
            named("LHipRoll", 0.08, 0.0, 0.0),
            named("RHipRoll", 0.08, 0.0, 0.0),
        ],
        arms: vec![
            named("LShoulderPitch", 0.3, TAU / 2.0, 1.4),
            named("RShoulderPitch", 0.3, 0.0, 1.4),
        ],
    };
    let fitness = FitnessHistory {
        best: (0..40).map(|g| 1.0 - (-f64::from(g) / 8.0).exp()).collect(),
        mean: (0..40)
            .map(|g| 0.7 * (1.0 - (-f64::from(g) / 12.0).exp()))
            .collect(),
        std: Some(
            (0..40)
                .map(|g| 0.15 * (-f64::from(g) / 30.0).exp())
                .collect(),
        ),
    };
    let force = |phase: f64| -> Vec<f64> {
        time.iter()
            .map(|t| 25.0 * (1.0 + (TAU * t + phase).sin()).min(1.2))
            .collect()
    };
    let reset = PhaseReset {
        time: time.clone(),
        pacemaker: wave(&time, 1.0, 0.0, 0.0),
        left_force: force(0.0),
        right_force: force(TAU / 2.0),
        hold_starts: vec![1.0, 3.0],
        releases: vec![1.15, 3.12],
    };
    let torso = TorsoPath {
        x: time.iter().map(|t| 0.4 * t).collect(),
        y: time
            .iter()
            .map(|t| 0.02 * (TAU * t).sin() + 0.01 * t)
            .collect(),
        obstacles: vec![
            Obstacle {
                x: 0.5,
                y: 0.0,
                width: 0.04,
                length: 0.6,
                label: "round".into(),
            },
            Obstacle {
                x: 1.0,
                y: 0.0,
                width: 0.08,
                length: 0.6,
                label: "triangular".into(),
            },
            Obstacle {
                x: 1.4,
                y: 0.05,
                width: 0.1,
                length: 0.5,
                label: "rectangular".into(),
            },
        ],
    };
    for ext in ["png", "svg"] {
        oscillator(&trace, dir.join(format!("oscillator.{ext}")), size)?;
        joint_targets(
            &joints,
            dir.join(format!("joint_targets.{ext}")),
            Size {
                width: 900,
                height: 900,
            },
        )?;
        fitness_history(&fitness, dir.join(format!("fitness_history.{ext}")), size)?;
        phase_reset(
            &reset,
            dir.join(format!("phase_reset.{ext}")),
            Size {
                width: 900,
                height: 700,
            },
        )?;
        torso_path(&torso, dir.join(format!("torso_path.{ext}")), size)?;
    }
    println!("wrote figures to {}", dir.display());
    Ok(())
}
