//! The servos: what a joint feels does not depend on the physics step, a motor cannot drive a
//! joint faster than its no-load speed, and the gyrometer reads the step it follows.
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{JointId, Physics, SimOptions, Simulation};

/// LShoulderPitch's angle every 10 ms for 0.4 s after its target jumps by 0.3 rad, standing.
fn arm_step(options: SimOptions) -> Vec<f32> {
    let mut sim = common::nao_sim(options);
    let arm = sim.joint_index("LShoulderPitch").unwrap();
    let start = sim.joint_angles()[arm.0];
    sim.set_target(arm, start - 0.3).unwrap();
    (0..40)
        .map(|_| {
            sim.step_control();
            sim.joint_angles()[arm.0]
        })
        .collect()
}

fn at(dt: f32, motor_damping: f32) -> SimOptions {
    SimOptions {
        physics: Physics {
            dt,
            motor_damping,
            ..Physics::default()
        },
        ..common::walk_options()
    }
}

fn max_gap(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn a_joint_feels_the_configured_damping_at_any_time_step() {
    let kd = Physics::default().motor_damping;
    let reference = arm_step(at(0.0005, kd));
    // What the backward-Euler spring alone would add at 10 ms: kp·dt = 0.6 N m s/rad.
    let doubled = max_gap(&reference, &arm_step(at(0.0005, 2.0 * kd)));
    let gaps = [0.001, 0.002, 0.005].map(|dt| {
        let gap = max_gap(&reference, &arm_step(at(dt, kd)));
        println!("dt {dt}: {gap:.4} rad from 0.5 ms (twice the damping: {doubled:.4} rad)");
        gap
    });
    // Without the correction the spring's own kp·dt of damping puts 1 ms already 0.02 rad off.
    assert!(
        gaps[0] < 0.2 * doubled && gaps[1] < 0.5 * doubled,
        "{gaps:?}"
    );
    assert!(
        gaps[0] < gaps[1] && gaps[1] < gaps[2],
        "no convergence: {gaps:?}"
    );
}

/// The fastest LShoulderPitch turns after its target jumps by 2 rad, rad/s.
fn top_speed(speed_limited: bool) -> (f32, f32) {
    let mut sim = common::nao_sim(SimOptions {
        physics: Physics {
            dt: 0.001,
            control_period_s: 0.001,
            speed_limited,
            ..Physics::default()
        },
        ..common::walk_options()
    });
    let arm = sim.joint_index("LShoulderPitch").unwrap();
    let mut q = sim.joint_angles()[arm.0];
    sim.set_target(arm, q - 2.0).unwrap();
    let mut top = 0.0f32;
    for _ in 0..500 {
        sim.step();
        let next = sim.joint_angles()[arm.0];
        top = top.max((next - q).abs() / 0.001);
        q = next;
    }
    (top, limit_of(&sim, arm))
}

fn limit_of(_sim: &Simulation, _arm: JointId) -> f32 {
    let model = nao_sim::nao::model().unwrap();
    model.joint("LShoulderPitch").unwrap().limits.velocity
}

#[test]
fn a_motor_does_not_drive_its_joint_past_the_no_load_speed() {
    let (limited, no_load) = top_speed(true);
    let (free, _) = top_speed(false);
    println!(
        "top speed {limited:.2} rad/s with the torque-speed line, {free:.2} without; no-load {no_load}"
    );
    assert!(limited <= no_load * 1.02, "{limited} rad/s past {no_load}");
    assert!(
        limited > 0.5 * no_load,
        "the joint should get near its no-load speed"
    );
    assert!(
        free > 1.5 * no_load,
        "without the line the effort alone lets it go {free}"
    );
}

#[test]
fn the_gyrometer_reads_the_step_it_follows() {
    let mut sim = common::nao_sim(common::walk_options());
    let gait = OpenLoopGait::default();
    let ids = sim.joint_ids(&OpenLoopGait::JOINTS).unwrap();
    let dt = f64::from(sim.options().physics.dt);
    let (mut pitch, mut rate) = (Vec::new(), Vec::new());
    for k in 0..3000 {
        for (&id, &q) in ids.iter().zip(&gait.targets(k as f32 * dt as f32)) {
            sim.set_target_clamped(id, q);
        }
        sim.step();
        let s = sim.sensors();
        pitch.push(f64::from(s.trunk_pitch));
        rate.push(f64::from(s.gyro[1]));
    }
    // Finite-difference pitch rates of step s and of step s - 1, against the reading after s.
    let current: Vec<f64> = (2..pitch.len())
        .map(|s| (pitch[s] - pitch[s - 1]) / dt)
        .collect();
    let previous: Vec<f64> = (2..pitch.len())
        .map(|s| (pitch[s - 1] - pitch[s - 2]) / dt)
        .collect();
    let read = &rate[2..];
    let (c, p) = (correlation(read, &current), correlation(read, &previous));
    println!("gyro vs this step's pitch change {c:.4}, vs the previous step's {p:.4}");
    assert!(c > 0.99 && c > p, "the gyro is stale: {c} vs {p}");
    // The check itself tells a one-step-stale gyro apart.
    let stale = &rate[1..rate.len() - 1];
    assert!(correlation(stale, &current) < correlation(stale, &previous));
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}
