//! One oscillator on its own, as in the paper's Fig. 2.

use super::{
    Coupling, Feedback, Integrator, OscillatorParams, OscillatorState, TimeConstants, TimeStep,
    derivative, firing, output,
};
use crate::{CpgError, Real};

/// A single Matsuoka oscillator with its own parameters, `k_f` and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    params: OscillatorParams,
    kf: Real,
    tc: TimeConstants,
    state: OscillatorState,
    integrator: Integrator,
}

/// What one step of an oscillator produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillatorOutput {
    /// Extensor firing rate `y1 = max(0, u1)`.
    pub y1: Real,
    /// Flexor firing rate `y2 = max(0, u2)`.
    pub y2: Real,
    /// The output of eq. 4, `o = -m1 y1 + m2 y2`.
    pub output: Real,
}

impl Oscillator {
    /// An oscillator with the given parameters and `k_f`, starting from
    /// [`OscillatorState::START`].
    pub fn new(params: OscillatorParams, kf: Real) -> Result<Self, CpgError> {
        params.validate()?;
        let tc = params.time_constants(kf)?;
        Ok(Self {
            params,
            kf,
            tc,
            state: OscillatorState::START,
            integrator: Integrator::default(),
        })
    }

    /// Table 1's oscillator with its `k_f` of 0.2193.
    pub fn table_1() -> Self {
        Self {
            params: OscillatorParams::TABLE_1,
            kf: OscillatorParams::TABLE_1_KF,
            tc: TimeConstants::new(
                OscillatorParams::TABLE_1.tau0 * OscillatorParams::TABLE_1_KF,
                OscillatorParams::TABLE_1.tau0_adapt * OscillatorParams::TABLE_1_KF,
            ),
            state: OscillatorState::START,
            integrator: Integrator::default(),
        }
    }

    /// Replaces the integrator (Runge–Kutta 4 by default).
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// Sets the state; fails if any variable is not finite.
    pub fn set_state(&mut self, state: OscillatorState) -> Result<(), CpgError> {
        if !state.is_finite() {
            return Err(CpgError::InvalidOscillatorParameter {
                name: "state",
                value: Real::NAN,
                requirement: "every state variable must be finite",
            });
        }
        self.state = state;
        Ok(())
    }

    /// The current state.
    pub fn state(&self) -> &OscillatorState {
        &self.state
    }

    /// The parameters.
    pub fn params(&self) -> &OscillatorParams {
        &self.params
    }

    /// The frequency gain `k_f`.
    pub fn kf(&self) -> Real {
        self.kf
    }

    /// The time constants of eq. 5.
    pub fn time_constants(&self) -> TimeConstants {
        self.tc
    }

    /// The current output `o` (eq. 4).
    pub fn output(&self) -> Real {
        output(&self.params, &self.state)
    }

    /// Advances by `dt` with the given coupling and feedback held constant.
    pub fn step(
        &mut self,
        dt: TimeStep,
        coupling: Coupling,
        feedback: Feedback,
    ) -> OscillatorOutput {
        let (p, tc) = (&self.params, self.tc);
        self.integrator.step(&mut self.state, dt, |x, rate| {
            *rate = derivative(p, tc, x, coupling, feedback);
        });
        OscillatorOutput {
            y1: firing(self.state.u1),
            y2: firing(self.state.u2),
            output: self.output(),
        }
    }
}
