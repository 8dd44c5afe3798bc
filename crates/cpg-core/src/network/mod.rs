//! The CPG network (paper §2.2, Fig. 3): a pacemaker and slave oscillators,
//! one per joint, all with the same internal parameters, and the mapping of
//! their outputs to joint targets.

mod genes;
mod joints;
mod topology;

pub use genes::{CpgParams, GENE_COUNT, Gene};
pub use joints::{JOINT_COUNT, Joint, JointAngles};
pub use topology::{Bias, Gain, Node, PAPER_OSCILLATORS, Topology, Weight};

mod soa;

use soa::NetworkState;

use crate::oscillator::{
    Feedback, Integrator, OscillatorParams, OscillatorState, TimeConstants, TimeStep, output,
};
use crate::{CpgError, Real};

/// The paper's network: 13 oscillators.
pub type PaperNetwork = Network<PAPER_OSCILLATORS>;

/// A network of `N` Matsuoka oscillators driving joint targets.
///
/// Holds everything on the stack in arrays sized by `N`; stepping never
/// allocates.
#[derive(Debug, Clone, PartialEq)]
pub struct Network<const N: usize> {
    topology: Topology<N>,
    osc: OscillatorParams,
    params: CpgParams,
    tc: TimeConstants,
    fixed: JointAngles,
    integrator: Integrator,
    /// Each node's master (itself for a root) and the connection's weight
    /// (0 for a root), flattened from the topology for the inner loop.
    master: [usize; N],
    weight: [Real; N],
    state: NetworkState<N>,
}

/// Inputs to one network step from the feedback controllers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkInputs<const N: usize> {
    /// `f1`, `f2` of every oscillator (the phase resetter feeds the pacemaker's).
    pub feedback: [Feedback; N],
    /// The value to use for BIAS1 instead of the gene (the pose controller's
    /// `BIAS1_new`, eq. 7); `None` uses the gene.
    pub bias1: Option<Real>,
}

impl<const N: usize> NetworkInputs<N> {
    /// No feedback at all: the open-loop network.
    pub const OPEN_LOOP: Self = Self {
        feedback: [Feedback::NONE; N],
        bias1: None,
    };
}

impl<const N: usize> Default for NetworkInputs<N> {
    fn default() -> Self {
        Self::OPEN_LOOP
    }
}

/// What one network step produced, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkOutput<const N: usize> {
    /// Every oscillator's output `o` (eq. 4), in topology order.
    pub outputs: [Real; N],
    /// The joint targets: `bias + gain · o` for driven joints, the fixed
    /// pose (Table 2) for the others. Radians.
    pub targets: JointAngles,
}

impl<const N: usize> NetworkOutput<N> {
    /// The output of oscillator `i`.
    pub fn output(&self, i: usize) -> Real {
        self.outputs[i]
    }
}

impl PaperNetwork {
    /// The paper's network with Table 1 oscillators and the given genes.
    pub fn paper(params: CpgParams) -> Self {
        Self::new(
            Topology::paper(),
            OscillatorParams::TABLE_1,
            params,
            JointAngles::table_2(),
        )
        .unwrap_or_else(|_| unreachable!("Table 1 and Table 4 are valid"))
    }
}

impl<const N: usize> Network<N> {
    /// A network from a topology, oscillator parameters, genes and the fixed
    /// angles of the joints no oscillator drives.
    pub fn new(
        topology: Topology<N>,
        osc: OscillatorParams,
        params: CpgParams,
        fixed: JointAngles,
    ) -> Result<Self, CpgError> {
        osc.validate()?;
        if let Some((_, angle)) = fixed.iter().find(|(_, a)| !a.is_finite()) {
            return Err(CpgError::InvalidControllerParameter {
                name: "fixed joint angle",
                value: angle,
                requirement: "must be finite",
            });
        }
        let tc = osc.time_constants(params.kf())?;
        let mut master = [0; N];
        let mut weight = [0.0; N];
        for (i, node) in topology.nodes().iter().enumerate() {
            (master[i], weight[i]) = match node.master {
                Some((m, w)) => (m, w.value()),
                None => (i, 0.0),
            };
        }
        Ok(Self {
            topology,
            osc,
            params,
            tc,
            fixed,
            integrator: Integrator::default(),
            master,
            weight,
            state: NetworkState::from_states(&[OscillatorState::START; N]),
        })
    }

    /// Replaces the integrator (Runge–Kutta 4 by default).
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// Changes the genes; the state is kept, so a gait can be retuned online.
    pub fn set_params(&mut self, params: CpgParams) {
        // Valid `CpgParams` have kf within [0.2, 0.5], so this cannot fail.
        if let Ok(tc) = self.osc.time_constants(params.kf()) {
            self.tc = tc;
            self.params = params;
        }
    }

    /// The genes.
    pub fn params(&self) -> &CpgParams {
        &self.params
    }

    /// The oscillators' shared internal parameters.
    pub fn oscillator_params(&self) -> &OscillatorParams {
        &self.osc
    }

    /// The time constants after eq. 5 for the current `k_f`.
    pub fn time_constants(&self) -> TimeConstants {
        self.tc
    }

    /// The topology.
    pub fn topology(&self) -> &Topology<N> {
        &self.topology
    }

    /// Every oscillator's state.
    pub fn states(&self) -> [OscillatorState; N] {
        self.state.to_states()
    }

    /// One oscillator's state.
    pub fn state(&self, i: usize) -> OscillatorState {
        self.state.get(i)
    }

    /// The pacemaker's state.
    pub fn pacemaker_state(&self) -> OscillatorState {
        self.state.get(self.topology.pacemaker())
    }

    /// Sets every oscillator's state; fails if a variable is not finite.
    pub fn set_states(&mut self, states: [OscillatorState; N]) -> Result<(), CpgError> {
        if states.iter().any(|s| !s.is_finite()) {
            return Err(CpgError::InvalidOscillatorParameter {
                name: "state",
                value: Real::NAN,
                requirement: "every state variable must be finite",
            });
        }
        self.state = NetworkState::from_states(&states);
        Ok(())
    }

    /// The current outputs and joint targets, without stepping.
    pub fn current(&self, bias1: Option<Real>) -> NetworkOutput<N> {
        let mut outputs = [0.0; N];
        for (i, o) in outputs.iter_mut().enumerate() {
            *o = output(&self.osc, &self.state.get(i));
        }
        NetworkOutput {
            outputs,
            targets: self.targets(&outputs, bias1),
        }
    }

    /// Advances every oscillator by `dt`, masters and slaves together (the
    /// coupling at each Runge–Kutta stage uses the master's stage state).
    pub fn step(&mut self, dt: TimeStep, inputs: &NetworkInputs<N>) -> NetworkOutput<N> {
        let (osc, tc) = (&self.osc, self.tc);
        let (master, weight) = (&self.master, &self.weight);
        let f1: [Real; N] = core::array::from_fn(|i| inputs.feedback[i].f1);
        let f2: [Real; N] = core::array::from_fn(|i| inputs.feedback[i].f2);
        self.integrator.step(&mut self.state, dt, |x, rate| {
            // Gather the masters' potentials first (eq. 3), so that the
            // derivative below is element-wise and vectorises.
            let mut s1 = [0.0; N];
            let mut s2 = [0.0; N];
            for i in 0..N {
                s1[i] = weight[i] * x.u1[master[i]];
                s2[i] = weight[i] * x.u2[master[i]];
            }
            x.rates(osc, tc, [&s1, &s2], [&f1, &f2], rate);
        });
        self.current(inputs.bias1)
    }

    fn targets(&self, outputs: &[Real; N], bias1: Option<Real>) -> JointAngles {
        let mut targets = self.fixed;
        for (node, &o) in self.topology.nodes().iter().zip(outputs) {
            let Some(joint) = node.joint else { continue };
            let gain = match node.gain {
                Gain::Unit => 1.0,
                Gain::Gene(g) => self.params.get(g),
            };
            let bias = match (node.bias, bias1) {
                (Bias::Zero, _) => 0.0,
                (Bias::Gene(Gene::Bias1), Some(b)) => b,
                (Bias::Gene(g), _) => self.params.get(g),
            };
            targets.set(joint, bias + gain * o);
        }
        targets
    }
}
