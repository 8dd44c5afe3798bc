//! A pilot started with the paper's limit cycle measured beforehand is the pilot that measures
//! it: the host keeps one measurement for all its walks, the firmware measures at start.

use cpg_core::{
    ControllerConfig, CpgParams, Joint, LimitCycle, OscillatorParams, Pilot, PilotConfig, Sensors,
    TimeStep,
};

#[test]
fn a_pilot_given_the_limit_cycle_steps_bit_for_bit_as_one_that_measures_it() {
    let joints: Vec<(Joint, f32)> = Joint::ALL.iter().map(|&j| (j, -0.1)).collect();
    let config = PilotConfig {
        control: ControllerConfig::default(),
        dt: TimeStep::new(0.01).unwrap(),
        warmup_steps: 300,
        ramp_steps: 100,
        pose_reference_steps: 50,
        pitch_filter_s: 0.5,
    };
    let first = Sensors {
        left_foot_n: 20.0,
        right_foot_n: 21.5,
        trunk_pitch_rad: 0.03,
        trunk_pitch_rate_rad_s: 0.0,
    };
    let cycle = Pilot::limit_cycle().unwrap();
    assert_eq!(cycle, LimitCycle::of(&OscillatorParams::TABLE_1).unwrap());
    let mut measuring = Pilot::new(CpgParams::TABLE_4, &config, &joints, &first).unwrap();
    let mut given =
        Pilot::with_limit_cycle(CpgParams::TABLE_4, &config, &joints, &first, cycle).unwrap();
    let (mut a, mut b) = ([0.0; cpg_core::JOINT_COUNT], [0.0; cpg_core::JOINT_COUNT]);
    for i in 0..1500 {
        // Support changes every 0.6 s, about the gait's rhythm, but one 0.9 s late: the phase
        // reset after it steers to the limit cycle.
        let block = if i < 900 {
            i / 60
        } else if i < 990 {
            14
        } else {
            15 + (i - 990) / 60
        };
        let left = if block % 2 == 0 { 40.0 } else { 2.0 };
        let sensors = Sensors {
            left_foot_n: left,
            right_foot_n: 42.0 - left,
            trunk_pitch_rad: 0.05,
            trunk_pitch_rate_rad_s: 0.1,
        };
        let sa = measuring.step(&sensors, &mut a);
        let sb = given.step(&sensors, &mut b);
        assert_eq!(sa, sb, "step {i}");
        assert_eq!(
            a.map(f32::to_bits),
            b.map(f32::to_bits),
            "targets at step {i}"
        );
    }
    assert!(
        measuring.controller().resets() > 0,
        "no phase reset: the cycle was never used"
    );
}
