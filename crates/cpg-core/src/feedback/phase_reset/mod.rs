//! Phase resetting (paper §3.1): when a support change comes out of step
//! with the pattern (see [`super::ResetTrigger`]), the pattern is brought
//! to the phase that touchdown asks for, by one of two methods, each in its
//! own file: holding the pacemaker ([`PhaseResetter`], the paper's) or
//! jumping the whole network there ([`jump`]).

mod hold;
mod jump;

pub use hold::{PhaseResetConfig, PhaseResetter, ResetStep};
pub use jump::{jump, jump_shift};

/// How a phase reset brings the pattern to the phase a touchdown asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ResetMethod {
    /// The paper's way (§3.1, Fig. 5): the pacemaker's neurons are held by
    /// feedback and released so that its next zero phase falls when asked,
    /// at least [`PhaseResetConfig::min_lead_fraction`] of a period later;
    /// the slaves follow it within a period. While it is held the pattern
    /// does not advance as it would. See [`PhaseResetter`].
    #[default]
    Hold,
    /// The whole network is advanced, open loop, by the phase difference
    /// (`(φ_asked − φ) mod 1` periods, in control steps) within the step
    /// that saw the touchdown: every oscillator lands on the network's own
    /// cycle at the asked phase at once, and the joint targets jump there.
    /// That control step costs up to a period's worth of extra network steps
    /// (`T / dt`: about 100 at Table 4's genes, T = 1.0 s, and 10 ms), which a firmware's
    /// control period must allow for. See [`jump`].
    Jump,
}
