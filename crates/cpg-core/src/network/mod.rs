//! The CPG network (paper §2.2, Fig. 3): a pacemaker and slave oscillators,
//! one per joint, all with the same internal parameters, and the mapping of
//! their outputs to joint targets.

mod genes;
mod joints;
mod topology;

pub use genes::{CpgParams, GENE_COUNT, Gene};
pub use joints::{JOINT_COUNT, Joint, JointAngles, PAPER_HELD_JOINTS};
pub use topology::{Bias, Gain, Node, PAPER_DRIVEN_JOINTS, PAPER_OSCILLATORS, Topology, Weight};

mod soa;

use soa::{Drive, NetworkState};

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
    /// Each node's master (itself for a root) and `a·w`, the oscillators'
    /// coupling gain times the connection's weight (0 for a root),
    /// flattened from the topology for the inner loop.
    master: [usize; N],
    coupling: [Real; N],
    /// The output mapping, flattened from the topology and the genes.
    map: OutputMap<N>,
    state: NetworkState<N>,
}

/// Each node's joint target `bias + gain · o` as a table, so that a step
/// computes all of them at once instead of matching on the topology.
#[derive(Debug, Clone, PartialEq)]
struct OutputMap<const N: usize> {
    /// The joint's index, or [`JOINT_COUNT`] for a node that drives none.
    joint: [u8; N],
    /// The gain: 1 or the gene's value.
    gain: [Real; N],
    /// The offset: 0 or the gene's value.
    bias: [Real; N],
    /// Whether the offset is BIAS1, which the pose controller may replace.
    bias1: [bool; N],
}

impl<const N: usize> OutputMap<N> {
    fn new(topology: &Topology<N>, params: &CpgParams) -> Self {
        let nodes = topology.nodes();
        Self {
            // JOINT_COUNT (24) and every joint index fit in a byte.
            joint: nodes.map(|n| n.joint.map_or(JOINT_COUNT, Joint::index) as u8),
            gain: nodes.map(|n| match n.gain {
                Gain::Unit => 1.0,
                Gain::Gene(g) => params.get(g),
            }),
            bias: nodes.map(|n| match n.bias {
                Bias::Zero => 0.0,
                Bias::Gene(g) => params.get(g),
            }),
            bias1: nodes.map(|n| n.bias == Bias::Gene(Gene::Bias1)),
        }
    }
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NetworkOutput<const N: usize> {
    /// Every oscillator's output `o` (eq. 4), in topology order.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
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
        let mut coupling = [0.0; N];
        for (i, node) in topology.nodes().iter().enumerate() {
            let weight;
            (master[i], weight) = match node.master {
                Some((m, w)) => (m, w.value()),
                None => (i, 0.0),
            };
            coupling[i] = osc.a * weight;
        }
        Ok(Self {
            osc,
            params,
            tc,
            fixed,
            integrator: Integrator::default(),
            master,
            coupling,
            map: OutputMap::new(&topology, &params),
            topology,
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
            self.map = OutputMap::new(&self.topology, &params);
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
        let outputs: [Real; N] = core::array::from_fn(|i| output(&self.osc, &self.state.get(i)));
        NetworkOutput {
            outputs,
            targets: self.targets(&outputs, bias1),
        }
    }

    /// Advances every oscillator by `dt`, masters and slaves together (the
    /// coupling at each Runge–Kutta stage uses the master's stage state).
    pub fn step(&mut self, dt: TimeStep, inputs: &NetworkInputs<N>) -> NetworkOutput<N> {
        let f1: [Real; N] = core::array::from_fn(|i| inputs.feedback[i].f1);
        let f2: [Real; N] = core::array::from_fn(|i| inputs.feedback[i].f2);
        let drive = Drive::new(&self.osc, self.tc, &self.master, &self.coupling, [&f1, &f2]);
        self.state.step(self.integrator, &drive, dt.seconds());
        self.current(inputs.bias1)
    }

    fn targets(&self, outputs: &[Real; N], bias1: Option<Real>) -> JointAngles {
        let map = &self.map;
        let angles: [Real; N] = match bias1 {
            None => core::array::from_fn(|i| map.bias[i] + map.gain[i] * outputs[i]),
            Some(b) => core::array::from_fn(|i| {
                let bias = if map.bias1[i] { b } else { map.bias[i] };
                bias + map.gain[i] * outputs[i]
            }),
        };
        let mut targets = self.fixed;
        for (&j, angle) in map.joint.iter().zip(angles) {
            if let Some(t) = targets.0.get_mut(usize::from(j)) {
                *t = angle;
            }
        }
        targets
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The output table against the topology read node by node, with the
    /// genes changed after construction and BIAS1 both from the gene and
    /// replaced.
    #[test]
    fn the_output_table_matches_the_topology() {
        let dt = TimeStep::new(0.01).unwrap();
        let mut net = PaperNetwork::paper(CpgParams::TABLE_4);
        for _ in 0..37 {
            net.step(dt, &NetworkInputs::OPEN_LOOP);
        }
        let params = CpgParams::TABLE_4
            .with(Gene::Gain3, 0.3)
            .and_then(|p| p.with(Gene::Bias1, -0.5))
            .unwrap();
        net.set_params(params);
        for bias1 in [None, Some(-0.4)] {
            let out = net.current(bias1);
            let mut expected = JointAngles::table_2();
            for (i, node) in net.topology().nodes().iter().enumerate() {
                let o = output(net.oscillator_params(), &net.state(i));
                assert_eq!(out.outputs[i].to_bits(), o.to_bits(), "output {i}");
                let Some(joint) = node.joint else { continue };
                let gain = match node.gain {
                    Gain::Unit => 1.0,
                    Gain::Gene(g) => params.get(g),
                };
                let bias = match (node.bias, bias1) {
                    (Bias::Zero, _) => 0.0,
                    (Bias::Gene(Gene::Bias1), Some(b)) => b,
                    (Bias::Gene(g), _) => params.get(g),
                };
                expected.set(joint, bias + gain * o);
            }
            assert_eq!(
                out.targets.0.map(Real::to_bits),
                expected.0.map(Real::to_bits),
                "BIAS1 {bias1:?}"
            );
        }
    }
}
