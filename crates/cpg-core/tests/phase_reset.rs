//! A phase reset puts the pacemaker's next zero phase where the controller
//! asked, whatever the phase it was triggered at (spread under 5% of the
//! period), the cycle after it is a normal one, and the slaves are back in
//! step within one period.

use cpg_core::feedback::{PhaseResetConfig, PhaseResetter};
use cpg_core::{
    Coupling, CpgParams, Gene, NetworkInputs, PAPER_OSCILLATORS, PaperNetwork, PhaseTracker,
    TimeStep,
};

const DT: f32 = 0.005;
const N: usize = PAPER_OSCILLATORS;

/// The network, the resetter on its pacemaker, and what they did.
struct Rig {
    net: PaperNetwork,
    resetter: PhaseResetter,
    tracker: PhaseTracker,
    t: f64,
    /// (time, every oscillator's output) per step.
    history: Vec<(f64, [f32; N])>,
    /// The pacemaker's upward zero crossings.
    crossings: Vec<f64>,
}

impl Rig {
    fn new(params: CpgParams) -> Self {
        let net = PaperNetwork::paper(params);
        let resetter =
            PhaseResetter::new(net.oscillator_params(), PhaseResetConfig::default()).unwrap();
        Self {
            net,
            resetter,
            tracker: PhaseTracker::new(),
            t: 0.0,
            history: Vec::new(),
            crossings: Vec::new(),
        }
    }

    /// One step with the resetter's feedback on the pacemaker.
    fn advance(&mut self) {
        let dt = TimeStep::new(DT).unwrap();
        let net = &mut self.net;
        let r = self.resetter.step(
            dt,
            &net.pacemaker_state(),
            net.oscillator_params(),
            net.time_constants(),
            Coupling::NONE,
        );
        let mut inputs = NetworkInputs::OPEN_LOOP;
        inputs.feedback[0] = r.feedback;
        let out = net.step(dt, &inputs);
        self.t += f64::from(DT);
        if let Some(ago) = self.tracker.update(dt, out.outputs[0]).crossed_ago {
            self.crossings.push(self.t - f64::from(ago));
        }
        self.history.push((self.t, out.outputs));
    }

    fn run_until(&mut self, t: f64) {
        while self.t < t {
            self.advance();
        }
    }
}

/// Offsets (s) of each slave's upward output crossing after the pacemaker's
/// crossing at `t0`, within the following period.
fn slave_offsets(history: &[(f64, [f32; N])], t0: f64, period: f64) -> [Option<f64>; N] {
    let mut offsets = [None; N];
    for w in history.windows(2) {
        let ((ta, a), (tb, b)) = (&w[0], &w[1]);
        for i in 1..N {
            if offsets[i].is_none() && a[i] < 0.0 && b[i] >= 0.0 {
                let t = ta + (tb - ta) * f64::from(-a[i] / (b[i] - a[i]));
                if t >= t0 && t < t0 + period {
                    offsets[i] = Some(t - t0);
                }
            }
        }
    }
    offsets
}

fn check(params: CpgParams, lead_fraction: f64) {
    let mut rig = Rig::new(params);
    // Settle for 15 s, then measure the steady period and slave offsets.
    rig.run_until(15.0);
    let c = &rig.crossings;
    let period = c[c.len() - 1] - c[c.len() - 2];
    let steady = slave_offsets(&rig.history, c[c.len() - 3], period);

    let trials = 24;
    let mut errors = Vec::new();
    for k in 0..trials {
        // Wait for the trigger phase k/24, then ask for the next zero phase
        // `lead` from now.
        let last = *rig.crossings.last().unwrap();
        rig.run_until((last + k as f64 / trials as f64 * period).max(last + 2.0 * f64::from(DT)));
        let phase_at_request = ((rig.t - rig.crossings.last().unwrap()) / period).fract();
        let lead = lead_fraction * period;
        rig.resetter.request(lead as f32, period as f32).unwrap();
        let asked = rig.t + lead;
        let n_before = rig.crossings.len();
        while rig.crossings.len() < n_before + 2 {
            rig.advance();
        }
        let (first, second) = (rig.crossings[n_before], rig.crossings[n_before + 1]);
        let error = first - asked;
        errors.push(error);
        assert!(
            error.abs() < 0.05 * period,
            "trigger phase {phase_at_request:.3}: zero phase {error:+.4} s from the asked instant (period {period:.3} s)"
        );
        let next = second - first;
        assert!(
            (next - period).abs() < 0.05 * period,
            "trigger phase {phase_at_request:.3}: the cycle after the reset lasted {next:.4} s, not {period:.4} s"
        );
        // The slaves: back to their steady offsets in the cycle that starts
        // one period after the reset.
        rig.run_until(second + 1.2 * period);
        let offsets = slave_offsets(&rig.history, second, period);
        for i in 1..N {
            let (s, o) = (steady[i].unwrap(), offsets[i].unwrap_or(f64::NAN));
            assert!(
                (o - s).abs() < 0.05 * period,
                "trigger phase {phase_at_request:.3}: slave {i} crosses {o:.4} s after the pacemaker, steady {s:.4} s"
            );
        }
        rig.history.clear();
    }
    let lowest = errors.iter().copied().fold(f64::MAX, f64::min);
    let highest = errors.iter().copied().fold(f64::MIN, f64::max);
    println!(
        "kf {}: period {period:.3} s, lead {lead_fraction}·T, {trials} resets, zero-phase error {lowest:+.4}..{highest:+.4} s, spread {:.2}% of the period",
        params.kf(),
        100.0 * (highest - lowest) / period
    );
    assert!(highest - lowest < 0.05 * period);
}

#[test]
fn resets_land_on_the_asked_zero_phase_at_table_4() {
    check(CpgParams::TABLE_4, 0.5);
}

#[test]
fn resets_land_on_the_asked_zero_phase_at_the_fastest_gait() {
    check(CpgParams::TABLE_4.with(Gene::Kf, 0.2).unwrap(), 0.5);
}

#[test]
fn resets_with_the_shortest_accepted_lead_still_land() {
    check(
        CpgParams::TABLE_4,
        f64::from(PhaseResetConfig::default().min_lead_fraction),
    );
}

#[test]
fn a_reset_asked_too_soon_is_refused() {
    let net = PaperNetwork::paper(CpgParams::TABLE_4);
    let mut r = PhaseResetter::new(net.oscillator_params(), PhaseResetConfig::default()).unwrap();
    assert!(r.request(0.01, 1.0).is_err());
    assert!(r.request(f32::NAN, 1.0).is_err());
    assert!(r.request(0.5, 0.0).is_err());
    assert!(!r.is_active());
    assert!(r.request(0.5, 1.0).is_ok() && r.is_active());
}
