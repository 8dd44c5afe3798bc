//! Who drives whom: the network's topology as data (paper Fig. 3, DESIGN §3).

use super::{Gene, Joint};
use crate::{CpgError, Real};

/// How many oscillators the paper's network has: a pacemaker and 12 slaves.
pub const PAPER_OSCILLATORS: usize = 13;

/// The sign of a master→slave connection, `w_ij` of eq. 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Weight {
    /// `w_ij = +1`.
    Excitatory,
    /// `w_ij = -1`.
    Inhibitory,
}

impl Weight {
    /// The weight's value, ±1.
    #[inline]
    pub const fn value(self) -> Real {
        match self {
            Weight::Excitatory => 1.0,
            Weight::Inhibitory => -1.0,
        }
    }
}

/// Where a node's output gain comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Gain {
    /// A fixed gain of 1 (the pacemaker's).
    Unit,
    /// One of GAIN1..GAIN6.
    Gene(Gene),
}

/// Where a node's output offset comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Bias {
    /// No offset.
    Zero,
    /// One of BIAS1..BIAS4.
    Gene(Gene),
}

/// One oscillator of the network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Node {
    /// The oscillator that drives this one, by index, and the connection's
    /// sign; `None` for the pacemaker.
    pub master: Option<(usize, Weight)>,
    /// The joint whose target this oscillator sets, if any.
    pub joint: Option<Joint>,
    /// The output gain: joint angle = bias + gain · o.
    pub gain: Gain,
    /// The output offset.
    pub bias: Bias,
}

/// A validated network topology of `N` oscillators.
///
/// Masters are listed before their slaves, which keeps the connections
/// unidirectional and acyclic; node [`Topology::pacemaker`] has no master.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology<const N: usize> {
    nodes: [Node; N],
    pacemaker: usize,
}

impl<const N: usize> Topology<N> {
    /// Validates a topology: every master exists and comes before its slave,
    /// the pacemaker exists and has no master, and no joint is driven twice.
    pub fn new(nodes: [Node; N], pacemaker: usize) -> Result<Self, CpgError> {
        match nodes.get(pacemaker) {
            Some(n) if n.master.is_none() => {}
            _ => return Err(CpgError::InvalidPacemaker { node: pacemaker }),
        }
        for (i, node) in nodes.iter().enumerate() {
            if let Some((m, _)) = node.master {
                if m >= N {
                    return Err(CpgError::MissingMaster {
                        node: i,
                        master: m,
                        count: N,
                    });
                }
                if m >= i {
                    return Err(CpgError::MasterNotBeforeSlave { node: i, master: m });
                }
            }
            if let Some(joint) = node.joint
                && let Some(first) = nodes[..i].iter().position(|n| n.joint == Some(joint))
            {
                return Err(CpgError::JointDrivenTwice {
                    joint,
                    first,
                    second: i,
                });
            }
        }
        Ok(Self { nodes, pacemaker })
    }

    /// The nodes, masters before slaves.
    pub fn nodes(&self) -> &[Node; N] {
        &self.nodes
    }

    /// The pacemaker's index.
    pub fn pacemaker(&self) -> usize {
        self.pacemaker
    }

    /// The index of the oscillator that drives a joint.
    pub fn node_of(&self, joint: Joint) -> Option<usize> {
        self.nodes.iter().position(|n| n.joint == Some(joint))
    }

    /// Whether an oscillator drives `joint`.
    pub const fn drives(&self, joint: Joint) -> bool {
        let mut i = 0;
        while i < N {
            if let Some(driven) = self.nodes[i].joint
                && driven.index() == joint.index()
            {
                return true;
            }
            i += 1;
        }
        false
    }

    /// The joints its oscillators drive, in [`Joint::ALL`] order (the order of a walk's
    /// targets). `M` must be their number: anything else panics, at compile time in a const.
    pub const fn driven_joints<const M: usize>(&self) -> [Joint; M] {
        let mut out = [Joint::HeadYaw; M];
        let (mut i, mut k) = (0, 0);
        while i < Joint::ALL.len() {
            if self.drives(Joint::ALL[i]) {
                assert!(k < M, "more driven joints than M");
                out[k] = Joint::ALL[i];
                k += 1;
            }
            i += 1;
        }
        assert!(k == M, "fewer driven joints than M");
        out
    }
}

/// The 12 joints the paper's network drives (Fig. 3, Table 2), in [`Joint::ALL`] order: the
/// order of a walk's targets. The others are [`PAPER_HELD_JOINTS`](super::PAPER_HELD_JOINTS).
pub const PAPER_DRIVEN_JOINTS: [Joint; PAPER_OSCILLATORS - 1] = Topology::paper().driven_joints();

impl Topology<PAPER_OSCILLATORS> {
    /// The paper's network (Fig. 3) in the reading of DESIGN §3: a pacemaker
    /// (node 0) drives the hips' pitch and roll and the shoulders; each hip
    /// pitch drives its knee and ankle pitch, each hip roll its ankle roll.
    pub const fn paper() -> Self {
        use Bias::{Gene as B, Zero};
        use Gain::{Gene as G, Unit};
        use Weight::{Excitatory as Exc, Inhibitory as Inh};
        const fn node(
            master: Option<(usize, Weight)>,
            joint: Option<Joint>,
            gain: Gain,
            bias: Bias,
        ) -> Node {
            Node {
                master,
                joint,
                gain,
                bias,
            }
        }
        let nodes = [
            node(None, None, Unit, Zero),
            node(
                Some((0, Exc)),
                Some(Joint::LHipPitch),
                G(Gene::Gain1),
                B(Gene::Bias1),
            ),
            node(
                Some((0, Inh)),
                Some(Joint::RHipPitch),
                G(Gene::Gain1),
                B(Gene::Bias1),
            ),
            node(
                Some((1, Inh)),
                Some(Joint::LKneePitch),
                G(Gene::Gain3),
                B(Gene::Bias2),
            ),
            node(
                Some((2, Inh)),
                Some(Joint::RKneePitch),
                G(Gene::Gain3),
                B(Gene::Bias2),
            ),
            node(
                Some((1, Inh)),
                Some(Joint::LAnklePitch),
                G(Gene::Gain2),
                B(Gene::Bias3),
            ),
            node(
                Some((2, Inh)),
                Some(Joint::RAnklePitch),
                G(Gene::Gain2),
                B(Gene::Bias3),
            ),
            node(Some((0, Exc)), Some(Joint::LHipRoll), G(Gene::Gain4), Zero),
            node(Some((0, Exc)), Some(Joint::RHipRoll), G(Gene::Gain4), Zero),
            node(
                Some((7, Inh)),
                Some(Joint::LAnkleRoll),
                G(Gene::Gain5),
                Zero,
            ),
            node(
                Some((8, Inh)),
                Some(Joint::RAnkleRoll),
                G(Gene::Gain5),
                Zero,
            ),
            node(
                Some((0, Inh)),
                Some(Joint::LShoulderPitch),
                G(Gene::Gain6),
                B(Gene::Bias4),
            ),
            node(
                Some((0, Exc)),
                Some(Joint::RShoulderPitch),
                G(Gene::Gain6),
                B(Gene::Bias4),
            ),
        ];
        Self {
            nodes,
            pacemaker: 0,
        }
    }
}

impl Default for Topology<PAPER_OSCILLATORS> {
    fn default() -> Self {
        Self::paper()
    }
}

#[cfg(test)]
mod tests {
    use super::super::{JointAngles, PAPER_HELD_JOINTS};
    use super::*;

    #[test]
    fn the_paper_topology_is_valid() {
        let t = Topology::paper();
        assert_eq!(Topology::new(*t.nodes(), 0), Ok(t));
        assert_eq!(t.node_of(Joint::RAnkleRoll), Some(10));
    }

    #[test]
    fn the_paper_drives_twelve_joints_and_holds_the_other_twelve() {
        for joint in Joint::ALL {
            let held = PAPER_HELD_JOINTS
                .iter()
                .filter(|(j, _)| *j == joint)
                .count();
            let driven = PAPER_DRIVEN_JOINTS.iter().filter(|j| **j == joint).count();
            assert_eq!(held + driven, 1, "{joint}");
            assert_eq!(driven == 1, Topology::paper().drives(joint), "{joint}");
        }
        assert!(PAPER_DRIVEN_JOINTS.is_sorted());
        assert_eq!(JointAngles::table_2()[Joint::LElbowYaw], -1.51);
        assert_eq!(JointAngles::table_2()[Joint::LHipPitch], 0.0);
    }

    #[test]
    fn a_missing_master_is_named() {
        let mut nodes = *Topology::paper().nodes();
        nodes[5].master = Some((13, Weight::Inhibitory));
        assert_eq!(
            Topology::new(nodes, 0),
            Err(CpgError::MissingMaster {
                node: 5,
                master: 13,
                count: 13
            })
        );
        nodes[5].master = Some((5, Weight::Inhibitory));
        assert_eq!(
            Topology::new(nodes, 0),
            Err(CpgError::MasterNotBeforeSlave { node: 5, master: 5 })
        );
    }

    #[test]
    fn pacemaker_and_joint_errors_are_named() {
        let nodes = *Topology::paper().nodes();
        assert_eq!(
            Topology::new(nodes, 3),
            Err(CpgError::InvalidPacemaker { node: 3 })
        );
        assert_eq!(
            Topology::new(nodes, 99),
            Err(CpgError::InvalidPacemaker { node: 99 })
        );
        let mut twice = nodes;
        twice[4].joint = Some(Joint::LKneePitch);
        assert_eq!(
            Topology::new(twice, 0),
            Err(CpgError::JointDrivenTwice {
                joint: Joint::LKneePitch,
                first: 3,
                second: 4
            })
        );
    }
}
