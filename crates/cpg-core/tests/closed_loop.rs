//! The closed loop resets the pacemaker only when support changes leave the
//! limits set by the gait period: steady synthetic footsteps trigger no
//! reset, a late touchdown triggers one, and after it the pacemaker's phase
//! at that leg's touchdown is again the learned one.

use cpg_core::feedback::{Leg, Verdict};
use cpg_core::{
    ControllerConfig, CpgController, CpgParams, PaperNetwork, ResetMethod, Sensors, TimeStep,
};

const DT: f32 = 0.01;

/// Foot forces of a robot whose support leg changes every time the
/// pacemaker crosses phase 0.1 (to the left) and 0.6 (to the right).
fn footsteps(phase: Option<f32>, support: &mut Leg) -> Sensors {
    if let Some(p) = phase {
        if (0.1..0.6).contains(&p) {
            *support = Leg::Left;
        } else {
            *support = Leg::Right;
        }
    }
    let (l, r) = if *support == Leg::Left {
        (40.0, 10.0)
    } else {
        (10.0, 40.0)
    };
    Sensors {
        left_foot_n: l,
        right_foot_n: r,
        trunk_pitch_rad: 0.0,
        trunk_pitch_rate_rad_s: 0.0,
    }
}

#[test]
fn steady_steps_trigger_no_reset_and_a_late_one_does() {
    let dt = TimeStep::new(DT).unwrap();
    let mut c = CpgController::new(
        PaperNetwork::paper(CpgParams::TABLE_4),
        ControllerConfig::default(),
    )
    .unwrap();
    let mut support = Leg::Right;
    let mut phase = None;
    let mut in_limits = 0;
    // 30 s of steady walking.
    for _ in 0..3000 {
        let step = c.step(dt, &footsteps(phase, &mut support));
        phase = step.phase;
        if let Some(ch) = step.support_change {
            assert!(
                !matches!(ch.verdict, Verdict::TooSoon | Verdict::TooLate),
                "{ch:?}"
            );
            in_limits += usize::from(ch.verdict == Verdict::InLimits);
        }
    }
    assert_eq!(c.resets(), 0);
    assert!(in_limits >= 50, "{in_limits} steady support changes judged");

    // The right foot is held up: it lands 0.35 periods late.
    let period = c.period();
    let hold = (0.5 * period / DT) as usize + (0.35 * period / DT) as usize;
    let mut late = None;
    for _ in 0..hold + 1 {
        let step = c.step(
            dt,
            &Sensors {
                left_foot_n: 40.0,
                right_foot_n: 10.0,
                trunk_pitch_rad: 0.0,
                trunk_pitch_rate_rad_s: 0.0,
            },
        );
        assert!(step.support_change.is_none());
        phase = step.phase;
    }
    for _ in 0..5 {
        let step = c.step(
            dt,
            &Sensors {
                left_foot_n: 10.0,
                right_foot_n: 40.0,
                trunk_pitch_rad: 0.0,
                trunk_pitch_rate_rad_s: 0.0,
            },
        );
        late = late.or(step.support_change.map(|ch| (ch, step.reset_started)));
        phase = step.phase;
    }
    let (change, started) = late.expect("the late touchdown is seen");
    assert_eq!(change.verdict, Verdict::TooLate);
    assert!(started && c.resets() == 1);
    support = Leg::Right;

    // After the reset, the footsteps follow the pacemaker again and no
    // further reset is needed.
    for _ in 0..1500 {
        let step = c.step(dt, &footsteps(phase, &mut support));
        phase = step.phase;
    }
    assert_eq!(c.resets(), 1);
}

/// Wraps a phase difference into `[-0.5, 0.5)`.
fn wrap(d: f32) -> f32 {
    d - (d + 0.5).floor()
}

#[test]
fn a_jump_reset_lands_at_the_asked_phase_at_once_and_the_steps_follow() {
    let dt = TimeStep::new(DT).unwrap();
    let config = ControllerConfig {
        reset_method: ResetMethod::Jump,
        ..ControllerConfig::default()
    };
    let mut c = CpgController::new(PaperNetwork::paper(CpgParams::TABLE_4), config).unwrap();
    let mut support = Leg::Right;
    let mut phase = None;
    for _ in 0..3000 {
        phase = c.step(dt, &footsteps(phase, &mut support)).phase;
    }
    assert_eq!(c.resets(), 0);
    let period = c.period();

    // Left support from phase 0.1; the right foot lands early, 0.3 periods
    // later (its steady touchdown is at 0.6): sooner than 0.7 half periods.
    while !phase.is_some_and(|p| (0.1..0.15).contains(&p)) {
        phase = c.step(dt, &footsteps(phase, &mut support)).phase;
    }
    let left = Sensors {
        left_foot_n: 40.0,
        right_foot_n: 10.0,
        trunk_pitch_rad: 0.0,
        trunk_pitch_rate_rad_s: 0.0,
    };
    let right = Sensors {
        left_foot_n: 10.0,
        right_foot_n: 40.0,
        trunk_pitch_rad: 0.0,
        trunk_pitch_rate_rad_s: 0.0,
    };
    for _ in 0..(0.3 * period / DT) as usize {
        phase = c.step(dt, &left).phase;
        assert_eq!(c.resets(), 0);
    }
    let before = phase.unwrap();
    let mut jump = None;
    for _ in 0..5 {
        let step = c.step(dt, &right);
        if step.reset_started {
            jump = step.support_change.zip(step.phase);
        }
        phase = step.phase;
    }
    let (change, after) = jump.expect("the early touchdown resets");
    assert_eq!(change.verdict, Verdict::TooSoon);
    assert!(before < 0.5, "touched down at phase {before}");
    // The phase asked for: the next zero phase `lead` from now.
    let asked = 1.0 - change.reset_lead_s.unwrap() / period;
    assert!(
        wrap(asked - 0.6).abs() < 0.03,
        "asked {asked}, learned right touchdown 0.6"
    );
    // Within the same step, to within half a control step of rounding.
    assert!(
        wrap(after - asked).abs() <= 0.5 * DT / period + 1e-3,
        "phase {after} after the jump, asked {asked}"
    );
    assert!(c.tracker().period().is_some(), "the period is kept");

    // The footsteps follow the pacemaker from its new phase: no more resets.
    support = Leg::Right;
    for _ in 0..1500 {
        phase = c.step(dt, &footsteps(phase, &mut support)).phase;
    }
    assert_eq!(c.resets(), 1);
}
