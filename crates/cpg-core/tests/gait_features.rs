//! The network's joint signals have the four human-gait features of §2.2,
//! measured as phase lags at the gait frequency: arms in anti-phase, legs in
//! anti-phase, each arm in phase with the opposite leg, and the coronal
//! motion locked to the sagittal motion.

mod common;

use common::{angle_distance, lag_degrees, mean_period, upward_crossings};
use cpg_core::{CpgParams, Gene, Joint, NetworkInputs, PaperNetwork, TimeStep};

const DT: f32 = 0.002;

struct Record {
    pacemaker: Vec<f32>,
    joints: Vec<Vec<f32>>,
    period: f64,
}

impl Record {
    fn joint(&self, j: Joint) -> &[f32] {
        &self.joints[j.index()]
    }

    fn lag(&self, a: Joint, b: Joint) -> f64 {
        lag_degrees(self.joint(a), self.joint(b), f64::from(DT), self.period)
    }
}

/// 20 s of the open-loop network, the first 10 s dropped as transient.
fn record(params: CpgParams) -> Record {
    let mut net = PaperNetwork::paper(params);
    let dt = TimeStep::new(DT).unwrap();
    let n = (20.0 / DT) as usize;
    let mut rec = Record {
        pacemaker: Vec::new(),
        joints: vec![Vec::new(); Joint::ALL.len()],
        period: 0.0,
    };
    for i in 0..n {
        let out = net.step(dt, &NetworkInputs::OPEN_LOOP);
        if i >= n / 2 {
            rec.pacemaker.push(out.output(0));
            for (j, angle) in out.targets.iter() {
                rec.joints[j.index()].push(angle);
            }
        }
    }
    rec.period = mean_period(&upward_crossings(&rec.pacemaker, f64::from(DT)));
    rec
}

/// Table 4, and two other points of the search space.
fn parameter_sets() -> Vec<CpgParams> {
    let t4 = CpgParams::TABLE_4;
    vec![
        t4,
        t4.with(Gene::Kf, 0.2)
            .unwrap()
            .with(Gene::Gain1, 0.8)
            .unwrap(),
        t4.with(Gene::Kf, 0.35)
            .unwrap()
            .with(Gene::Gain4, 0.05)
            .unwrap(),
    ]
}

const TOLERANCE_DEG: f64 = 10.0;

#[test]
fn arms_move_in_anti_phase() {
    for p in parameter_sets() {
        let lag = record(p).lag(Joint::LShoulderPitch, Joint::RShoulderPitch);
        assert!(
            angle_distance(lag, 180.0) < TOLERANCE_DEG,
            "{p:?}: lag {lag:.1}°"
        );
    }
}

#[test]
fn legs_move_in_anti_phase() {
    for p in parameter_sets() {
        let r = record(p);
        for (a, b) in [
            (Joint::LHipPitch, Joint::RHipPitch),
            (Joint::LKneePitch, Joint::RKneePitch),
            (Joint::LAnklePitch, Joint::RAnklePitch),
        ] {
            let lag = r.lag(a, b);
            assert!(
                angle_distance(lag, 180.0) < TOLERANCE_DEG,
                "{a}/{b}: lag {lag:.1}°"
            );
        }
    }
}

#[test]
fn each_arm_moves_in_phase_with_the_opposite_leg() {
    for p in parameter_sets() {
        let r = record(p);
        for (arm, leg) in [
            (Joint::RShoulderPitch, Joint::LHipPitch),
            (Joint::LShoulderPitch, Joint::RHipPitch),
        ] {
            let lag = r.lag(arm, leg);
            assert!(
                angle_distance(lag, 0.0) < TOLERANCE_DEG,
                "{arm}/{leg}: lag {lag:.1}°"
            );
        }
    }
}

#[test]
fn coronal_motion_is_locked_to_sagittal_motion() {
    for p in parameter_sets() {
        let r = record(p);
        // Locked: every joint runs at the pacemaker's frequency, and the lag
        // between hip roll and hip pitch is the same in the first and the
        // second half of the record.
        let half = r.pacemaker.len() / 2;
        let lag_in = |range: std::ops::Range<usize>, a: Joint, b: Joint| {
            lag_degrees(
                &r.joint(a)[range.clone()],
                &r.joint(b)[range],
                f64::from(DT),
                r.period,
            )
        };
        for roll in [
            Joint::LHipRoll,
            Joint::RHipRoll,
            Joint::LAnkleRoll,
            Joint::RAnkleRoll,
        ] {
            let crossings = upward_crossings(
                &r.joint(roll)
                    .iter()
                    .map(|&v| v - mean(r.joint(roll)))
                    .collect::<Vec<_>>(),
                f64::from(DT),
            );
            let period = mean_period(&crossings);
            assert!(
                (period - r.period).abs() / r.period < 0.01,
                "{roll}: period {period} vs {}",
                r.period
            );
            let early = lag_in(0..half, Joint::LHipPitch, roll);
            let late = lag_in(half..2 * half, Joint::LHipPitch, roll);
            assert!(
                angle_distance(early, late) < 1.0,
                "{roll}: lag drifts {early:.1}° → {late:.1}°"
            );
        }
        // Both hips roll together (the lateral sway) and each ankle roll
        // opposes its hip roll, keeping the soles level.
        let sway = r.lag(Joint::LHipRoll, Joint::RHipRoll);
        assert!(
            angle_distance(sway, 0.0) < TOLERANCE_DEG,
            "hip rolls: {sway:.1}°"
        );
        let ankle = r.lag(Joint::LHipRoll, Joint::LAnkleRoll);
        assert!(
            angle_distance(ankle, 180.0) < 45.0,
            "hip/ankle roll: {ankle:.1}°"
        );
        println!(
            "{p:?}: period {:.3} s, LHipPitch→LHipRoll {:.1}°, hip→ankle roll {ankle:.1}°",
            r.period,
            r.lag(Joint::LHipPitch, Joint::LHipRoll)
        );
    }
}

fn mean(x: &[f32]) -> f32 {
    x.iter().sum::<f32>() / x.len() as f32
}
