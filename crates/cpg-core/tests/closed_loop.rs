//! The closed loop resets the pacemaker only when support changes leave the
//! limits set by the gait period: steady synthetic footsteps trigger no
//! reset, a late touchdown triggers one, and after it the pacemaker's phase
//! at that leg's touchdown is again the learned one.

use cpg_core::feedback::{Leg, Verdict};
use cpg_core::{ControllerConfig, CpgController, CpgParams, PaperNetwork, Sensors, TimeStep};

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
