//! The closed loop in one place: sensors → feedback → network → joint targets.

pub use crate::feedback::ResetMethod;
use crate::feedback::{
    GyroFeedback, PhaseResetConfig, PhaseResetter, PoseControl, PoseController, PoseCorrection,
    ResetStep, ResetTrigger, ResetTriggerConfig, SupportChange, SupportDetector, jump, jump_shift,
};
use crate::network::{Gene, Joint, Network, NetworkInputs, NetworkOutput};
use crate::oscillator::{Coupling, LimitCycle, TimeStep};
use crate::phase::{PhaseSample, PhaseTracker};
use crate::{CpgError, Real};

/// Which feedback is on, and how each is tuned.
#[derive(Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControllerConfig {
    /// Phase resetting from support-leg changes (§3.1). Default on.
    pub phase_reset: bool,
    /// How a phase reset moves the network to its new phase. Default
    /// [`ResetMethod::Hold`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub reset_method: ResetMethod,
    /// Pose control of BIAS1 (eq. 7). Default on.
    pub pose_control: bool,
    /// The resetter's tuning.
    pub reset: PhaseResetConfig,
    /// When to reset.
    pub trigger: ResetTriggerConfig,
    /// Support-leg detection from foot forces.
    pub support: SupportDetector,
    /// Eq. 7's gains and reference.
    pub pose: PoseController,
    /// Gyro feedback to the ankles (beyond the paper). Default off
    /// (`K_G` = 0), and off in [`ControllerConfig::open_loop`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub gyro: GyroFeedback,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            phase_reset: true,
            reset_method: ResetMethod::Hold,
            pose_control: true,
            reset: PhaseResetConfig::default(),
            trigger: ResetTriggerConfig::default(),
            support: SupportDetector::default(),
            pose: PoseController::default(),
            gyro: GyroFeedback::default(),
        }
    }
}

// By hand, to leave out the reset method when it is the paper's and the gyro
// feedback when it is off: GA checkpoints name their problem by this text,
// and runs from before either could be chosen keep resuming.
impl core::fmt::Debug for ControllerConfig {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut d = f.debug_struct("ControllerConfig");
        d.field("phase_reset", &self.phase_reset);
        if self.reset_method != ResetMethod::Hold {
            d.field("reset_method", &self.reset_method);
        }
        d.field("pose_control", &self.pose_control)
            .field("reset", &self.reset)
            .field("trigger", &self.trigger)
            .field("support", &self.support)
            .field("pose", &self.pose);
        if self.gyro.is_on() {
            d.field("gyro", &self.gyro);
        }
        d.finish()
    }
}

impl ControllerConfig {
    /// No feedback: the open-loop CPG.
    pub fn open_loop() -> Self {
        Self {
            phase_reset: false,
            pose_control: false,
            ..Self::default()
        }
    }
}

/// The sensor readings the feedback uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sensors {
    /// Total normal force under the left foot, N.
    pub left_foot_n: Real,
    /// Total normal force under the right foot, N.
    pub right_foot_n: Real,
    /// Trunk pitch, rad (positive forward).
    pub trunk_pitch_rad: Real,
    /// Trunk pitch rate, rad/s (positive pitching forward): the
    /// gyrometer's reading about the trunk's lateral axis. Only the gyro
    /// feedback reads it.
    pub trunk_pitch_rate_rad_s: Real,
}

/// What one controller step did, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControllerStep<const N: usize> {
    /// The network's outputs and joint targets.
    pub network: NetworkOutput<N>,
    /// The pacemaker's zero crossings and measured period after the step
    /// (before a [`ResetMethod::Jump`] in it, whose crossings the tracker
    /// counts in pattern time).
    pub pacemaker: PhaseSample,
    /// The pacemaker's phase in `[0, 1)` after the step (and after a
    /// [`ResetMethod::Jump`] in it), reckoned with [`CpgController::period`];
    /// `None` before its first zero crossing and while a reset is held.
    pub phase: Option<Real>,
    /// The resetter's feedback during the step.
    pub reset: ResetStep,
    /// A support-leg change seen in this step, and its verdict.
    pub support_change: Option<SupportChange>,
    /// Whether this step started a phase reset.
    pub reset_started: bool,
    /// Eq. 7's correction, when pose control is on.
    pub pose: Option<PoseCorrection>,
    /// The gyro feedback's ankle pitch correction, rad, when it is on:
    /// already added to both ankle pitch targets in `network`.
    pub gyro: Option<Real>,
}

/// A CPG network with its feedback controllers.
#[derive(Debug, Clone, PartialEq)]
pub struct CpgController<const N: usize> {
    network: Network<N>,
    config: ControllerConfig,
    tracker: PhaseTracker,
    resetter: PhaseResetter,
    trigger: ResetTrigger,
    support: SupportDetector,
    resets: u32,
    pose: PoseControl,
}

impl<const N: usize> CpgController<N> {
    /// Wraps a network with the given feedback.
    pub fn new(network: Network<N>, config: ControllerConfig) -> Result<Self, CpgError> {
        let cycle = LimitCycle::of(network.oscillator_params())?;
        Self::with_limit_cycle(network, config, cycle)
    }

    /// [`Self::new`] with the limit cycle of the network's oscillators given (as
    /// [`LimitCycle::of`] measures it), not measured again.
    pub fn with_limit_cycle(
        network: Network<N>,
        config: ControllerConfig,
        cycle: LimitCycle,
    ) -> Result<Self, CpgError> {
        let resetter = PhaseResetter::with_limit_cycle(cycle, config.reset)?;
        let trigger = ResetTrigger::new(config.trigger)?;
        let pose = PoseControl::new(config.pose)?;
        GyroFeedback::new(config.gyro.k_g)?;
        let support =
            SupportDetector::new(config.support.min_load_n, config.support.switch_margin_n)?;
        Ok(Self {
            network,
            config,
            tracker: PhaseTracker::new(),
            resetter,
            trigger,
            support,
            resets: 0,
            pose,
        })
    }

    /// The network.
    pub fn network(&self) -> &Network<N> {
        &self.network
    }

    /// The network, to change its parameters or state.
    pub fn network_mut(&mut self) -> &mut Network<N> {
        &mut self.network
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The pacemaker's phase tracker.
    pub fn tracker(&self) -> &PhaseTracker {
        &self.tracker
    }

    /// The phase resetter, e.g. to request a reset by hand.
    pub fn resetter_mut(&mut self) -> &mut PhaseResetter {
        &mut self.resetter
    }

    /// Eq. 7 as it runs, its integral term's state with it.
    pub fn pose(&self) -> &PoseControl {
        &self.pose
    }

    /// How many phase resets were started.
    pub fn resets(&self) -> u32 {
        self.resets
    }

    /// The gait period: as measured, or the pacemaker's nominal period at
    /// this `k_f` before a full cycle was seen and after a reset (whose
    /// cycle is not a normal one).
    pub fn period(&self) -> Real {
        self.tracker.period().unwrap_or_else(|| {
            self.resetter
                .limit_cycle()
                .period(self.network.params().kf())
        })
    }

    /// One control step of `dt` with the latest sensor readings.
    pub fn step(&mut self, dt: TimeStep, sensors: &Sensors) -> ControllerStep<N> {
        let pacemaker = self.network.topology().pacemaker();
        let reset = self.resetter.step(
            dt,
            &self.network.pacemaker_state(),
            self.network.oscillator_params(),
            self.network.time_constants(),
            Coupling::NONE,
        );
        let pose = self.config.pose_control.then(|| {
            let bias1 = self.network.params().get(Gene::Bias1);
            self.pose.step(dt.seconds(), bias1, sensors.trunk_pitch_rad)
        });
        let mut inputs = NetworkInputs::<N>::OPEN_LOOP;
        inputs.feedback[pacemaker] = reset.feedback;
        inputs.bias1 = pose.map(|p| p.bias1);
        let network = self.network.step(dt, &inputs);
        let sample = self.tracker.update(dt, network.output(pacemaker));
        let phase = if self.resetter.is_active() {
            None
        } else {
            self.tracker.phase_with(self.period())
        };

        self.trigger.advance(dt.seconds());
        let mut reset_started = false;
        let mut shift = None;
        let support_change = self
            .support
            .update(sensors.left_foot_n, sensors.right_foot_n)
            .map(|leg| {
                let period = self.period();
                let change = self.trigger.on_support_change(
                    leg,
                    Some(period),
                    phase,
                    self.resetter.min_lead(period),
                );
                if let (true, Some(lead)) = (self.config.phase_reset, change.reset_lead_s) {
                    reset_started = match self.config.reset_method {
                        ResetMethod::Hold => {
                            let ok = self.resetter.request(lead, period).is_ok();
                            if ok {
                                self.tracker.restart();
                            }
                            ok
                        }
                        ResetMethod::Jump => {
                            shift = phase.map(|now| jump_shift(now, lead, period));
                            shift.is_some()
                        }
                    };
                    if reset_started {
                        self.resets += 1;
                    }
                }
                change
            });
        let (mut network, phase) = match shift {
            Some(shift) => {
                let seconds = shift * self.period();
                let out = jump(
                    &mut self.network,
                    &mut self.tracker,
                    dt,
                    seconds,
                    inputs.bias1,
                );
                (out, self.tracker.phase_with(self.period()))
            }
            None => (network, phase),
        };
        let gyro = self.config.gyro.is_on().then(|| {
            let delta = self.config.gyro.correct(sensors.trunk_pitch_rate_rad_s);
            for ankle in [Joint::LAnklePitch, Joint::RAnklePitch] {
                network.targets.set(ankle, network.targets[ankle] + delta);
            }
            delta
        });
        ControllerStep {
            network,
            pacemaker: sample,
            phase,
            reset,
            support_change,
            reset_started,
            pose,
            gyro,
        }
    }
}
