//! The reference scenario that the host example `reference_run` and the
//! Cortex-M4F firmware (`crates/cpg-core/firmware`) both run and print, so
//! that `scripts/firmware-test` can compare the two outputs digit for digit.
//!
//! The paper's network with Table 4's genes and both feedbacks on (phase
//! resetting, and pose control with eq. 7's integral term) is stepped at
//! 10 ms for 8 s. Synthetic foot forces switch the support leg every half
//! gait period, as measured by the controller, so the resetter learns each
//! leg's touchdown phase; one touchdown then comes late, which must start a
//! phase reset. The trunk rocks in a slow triangle wave, which pose control
//! answers through BIAS1 and the gyro feedback, fed the wave's rate, through
//! the ankle pitch targets. The run is made twice, with each [`ResetMethod`]:
//! holding the pacemaker, and jumping the network to the asked phase.
//!
//! Only `core` and `cpg_core`: this file is compiled into a `no_std`
//! firmware as well. `{}` formats an `f32` as the shortest decimal that
//! reads back to the same bits, with the same code on every target, so
//! equal text means equal bits.

use core::fmt::{self, Write};
use core::mem::size_of;

use cpg_core::feedback::{GyroFeedback, PoseController};
use cpg_core::{
    ControllerConfig, CpgController, CpgParams, PAPER_OSCILLATORS, PaperNetwork, ResetMethod,
    Sensors, TimeStep,
};

/// Control step, s.
const DT_S: f32 = 0.01;
/// Steps run: 8 s, enough to see the gait settle after the reset.
const STEPS: u32 = 800;
/// Print every this many steps.
const PRINT_EVERY: u32 = 10;
/// The support change (counted from 0) that comes late: after each leg was
/// seen in step often enough for the trigger to learn its touchdown phase.
const LATE_CHANGE: u32 = 9;
/// How late it comes, in half periods; beyond the trigger's default
/// tolerance of 1.3.
const LATE_FACTOR: f32 = 1.6;
/// Normal force under the support foot, N (about the NAO's weight).
const SUPPORT_N: f32 = 50.0;
/// The trunk's rocking: amplitude, rad, and period, in steps.
const ROCK_RAD: f32 = 0.02;
const ROCK_STEPS: u32 = 400;
/// Eq. 7's gains: K1, and the integral term's K_I, 1/s.
const K1: f32 = 1.0;
const KI: f32 = 2.0;
/// The gyro feedback's gain K_G, s.
const KG: f32 = 0.05;

/// The trunk pitch at `step`: a triangle wave of [`ROCK_RAD`] (no `sin` in
/// `core`).
fn trunk_pitch(step: u32) -> f32 {
    let x = (step % ROCK_STEPS) as f32 / ROCK_STEPS as f32;
    let tri = if x < 0.5 {
        4.0 * x - 1.0
    } else {
        3.0 - 4.0 * x
    };
    ROCK_RAD * tri
}

/// The trunk pitch rate at `step`, rad/s: the triangle wave's slope.
fn trunk_pitch_rate(step: u32) -> f32 {
    let slope = 4.0 * ROCK_RAD / (ROCK_STEPS as f32 * DT_S);
    if (step % ROCK_STEPS) * 2 < ROCK_STEPS {
        slope
    } else {
        -slope
    }
}

/// Runs the scenario with each reset method and writes its report to
/// `out`: per method a header, every `PRINT_EVERY`-th step as
/// `step pacemaker target... bias1` (the 12 CPG-driven joints in topology
/// order, then eq. 7's BIAS1, rad) and a line per phase reset; then the total reset count, and the
/// sizes of the controller and the network (which differ between targets
/// with the width of `usize`; every other line must not).
pub fn run(out: &mut dyn Write) -> fmt::Result {
    let mut resets = 0;
    for method in [ResetMethod::Hold, ResetMethod::Jump] {
        writeln!(out, "# reset method {method:?}")?;
        resets += run_with(out, method)?;
    }
    writeln!(out, "resets: {resets}")?;
    writeln!(
        out,
        "size_of CpgController<{PAPER_OSCILLATORS}>: {} B",
        size_of::<CpgController<PAPER_OSCILLATORS>>()
    )?;
    writeln!(out, "size_of PaperNetwork: {} B", size_of::<PaperNetwork>())
}

/// One run of the scenario with `method`; returns its phase resets.
fn run_with(out: &mut dyn Write, method: ResetMethod) -> Result<u32, fmt::Error> {
    let network = PaperNetwork::paper(CpgParams::TABLE_4);
    let Ok(pose) = PoseController::with_integral(K1, 0.0, KI) else {
        return Err(fmt::Error);
    };
    let Ok(gyro) = GyroFeedback::new(KG) else {
        return Err(fmt::Error);
    };
    let config = ControllerConfig {
        reset_method: method,
        pose,
        gyro,
        ..ControllerConfig::default()
    };
    let Ok(mut controller) = CpgController::new(network, config) else {
        out.write_str("error: the default controller is invalid\n")?;
        return Err(fmt::Error);
    };
    let Ok(dt) = TimeStep::new(DT_S) else {
        return Err(fmt::Error);
    };
    let topology = *controller.network().topology();
    let pacemaker = topology.pacemaker();

    out.write_str("# step pacemaker")?;
    for joint in topology.nodes().iter().filter_map(|n| n.joint) {
        write!(out, " {joint}")?;
    }
    out.write_str(" BIAS1\n")?;

    let mut left_support = true;
    let mut changes: u32 = 0;
    let mut since_change_s: f32 = 0.0;
    for step in 0..STEPS {
        let support_foot = |left: bool| if left { SUPPORT_N } else { 0.0 };
        let sensors = Sensors {
            left_foot_n: support_foot(left_support),
            right_foot_n: support_foot(!left_support),
            trunk_pitch_rad: trunk_pitch(step),
            trunk_pitch_rate_rad_s: trunk_pitch_rate(step),
        };
        let result = controller.step(dt, &sensors);

        if step % PRINT_EVERY == 0 {
            write!(out, "{step} {}", result.network.output(pacemaker))?;
            for joint in topology.nodes().iter().filter_map(|n| n.joint) {
                write!(out, " {}", result.network.targets[joint])?;
            }
            match result.pose {
                Some(pose) => writeln!(out, " {}", pose.bias1)?,
                None => out.write_str(" -\n")?,
            }
        }
        if result.reset_started {
            let lead = result.support_change.and_then(|c| c.reset_lead_s);
            match lead {
                Some(lead) => writeln!(out, "# reset at step {step}, lead {lead} s")?,
                None => writeln!(out, "# reset at step {step}")?,
            }
        }

        since_change_s += DT_S;
        let half_period_s = 0.5 * controller.period();
        let due_s = if changes == LATE_CHANGE {
            LATE_FACTOR * half_period_s
        } else {
            half_period_s
        };
        if since_change_s >= due_s {
            left_support = !left_support;
            changes += 1;
            since_change_s = 0.0;
        }
    }

    writeln!(out, "support changes: {changes}")?;
    writeln!(out, "resets ({method:?}): {}", controller.resets())?;
    Ok(controller.resets())
}
