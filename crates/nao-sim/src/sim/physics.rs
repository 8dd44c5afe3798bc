//! The numerical and servo settings of a simulation, apart from the body it simulates.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Time step, solver, servo and contact settings: what a figure must say it was computed at.
/// In JSON, missing fields take the defaults and unknown ones are refused.
///
/// The defaults are those of the convergence study in the crate README: the settings whose
/// falls and distances match a 1 ms simulation over an ensemble of gaits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Physics {
    /// Physics time step, s. It must divide [`Self::control_period_s`]. Default 0.002.
    pub dt: f32,
    /// How often the joint targets change, s: the NAO's motion board takes new targets every
    /// 10 ms (100 Hz) and holds them in between, whatever the physics step. Default 0.01.
    pub control_period_s: f32,
    /// Solver substeps per step (Rapier's `num_solver_iterations`). Default 1.
    pub substeps: usize,
    /// Projected Gauss-Seidel iterations per substep (Rapier's
    /// `num_internal_pgs_iterations`). Default 4.
    pub pgs_iterations: usize,
    /// Rapier's `num_internal_stabilization_iterations`: velocity passes without the
    /// position-correction bias after each substep's solve. Default 0, the convergence study's
    /// choice; without them the velocity a contact gets from correcting its penetration stays
    /// in the bodies, and the steadiest gaits that walk at 2 ms fall at 0.25 ms (with one, and
    /// [`Self::friction_in_bias_pass`], they walk at every step down to 0.25 ms).
    pub stabilization_iterations: usize,
    /// Rapier's `friction_in_bias_pass`: with stabilization passes, friction is solved in the
    /// biased pass too, not only in them. No effect without stabilization passes. Default
    /// true.
    pub friction_in_bias_pass: bool,
    /// Position gain of every joint servo, N m/rad. Default 60.
    pub motor_stiffness: f32,
    /// Velocity gain of every joint servo, N m s/rad, as the joint feels it at any time step.
    /// Default 0.6.
    pub motor_damping: f32,
    /// Whether a servo's torque follows its motor's torque-speed line (stall torque at rest,
    /// none at the URDF's velocity limit), as well as the effort limit. Default true.
    pub speed_limited: bool,
    /// Reflected rotor inertia added to every actuated joint, kg m². Default 0: the rotor
    /// inertia of the NAO's motors could not be sourced (see the crate README).
    pub armature: f32,
    /// Coulomb friction coefficient between the robot and the terrain. Default 1.0.
    pub friction: f32,
    /// Natural frequency of the contact between the robot and the terrain, Hz: Rapier's
    /// contact is a spring-damper on the penetration, scaled to each contact point's effective
    /// mass, as MuJoCo's is (a time constant of 1 ms there is 1/(2π · 1 ms) ≈ 160 Hz here).
    /// Default 160 with [`Self::contact_damping_ratio`] 1 ([`Self::RIGID_CONTACT`], the
    /// cross-check's rigid MuJoCo contact). Rapier's own, [`Self::RAPIER_CONTACT`], is
    /// overdamped: it settles a penetration in about 50 ms, and a lightly loaded foot drags
    /// along the ground, which the search learnt to use.
    pub contact_frequency_hz: f32,
    /// Damping ratio of that spring-damper. Default 1, critical.
    pub contact_damping_ratio: f32,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            dt: 0.002,
            control_period_s: 0.01,
            substeps: 1,
            pgs_iterations: 4,
            stabilization_iterations: 0,
            friction_in_bias_pass: true,
            motor_stiffness: 60.0,
            motor_damping: 0.6,
            speed_limited: true,
            armature: 0.0,
            friction: 1.0,
            contact_frequency_hz: Self::RIGID_CONTACT.0,
            contact_damping_ratio: Self::RIGID_CONTACT.1,
        }
    }
}

impl Physics {
    /// Rapier's own contact against fixed bodies, `(Hz, damping ratio)`: what every gait
    /// evolved before the contact was a setting was evolved with.
    pub const RAPIER_CONTACT: (f32, f32) = (60.0, 10.0);

    /// The contact of the cross-check's rigid MuJoCo, `(Hz, damping ratio)`: a time constant
    /// of 1 ms, critically damped: the default.
    pub const RIGID_CONTACT: (f32, f32) = (160.0, 1.0);

    /// These settings with the contact `(Hz, damping ratio)`, e.g. [`Self::RAPIER_CONTACT`].
    pub fn with_contact(self, (hz, zeta): (f32, f32)) -> Self {
        Physics {
            contact_frequency_hz: hz,
            contact_damping_ratio: zeta,
            ..self
        }
    }

    /// Checks the settings; the first bad one is named.
    pub fn validate(&self) -> Result<()> {
        let bad = |option, detail: String| Err(Error::BadOption { option, detail });
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.05) {
            return bad("dt", format!("{} s is not in (0, 0.05]", self.dt));
        }
        let per_control = self.control_period_s / self.dt;
        if !(self.control_period_s.is_finite()
            && self.control_period_s > 0.0
            && per_control >= 0.999
            && (per_control - per_control.round()).abs() < 1e-3)
        {
            return bad(
                "control_period_s",
                format!(
                    "{} s is not a whole number of {} s physics steps",
                    self.control_period_s, self.dt
                ),
            );
        }
        if self.substeps == 0 || self.pgs_iterations == 0 {
            return bad(
                "substeps",
                "substeps and pgs_iterations must be at least 1".into(),
            );
        }
        for (option, v) in [
            ("motor_stiffness", self.motor_stiffness),
            ("motor_damping", self.motor_damping),
            ("friction", self.friction),
            ("armature", self.armature),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(option, format!("{v} must be finite and non-negative"));
            }
        }
        for (option, v) in [
            ("contact_frequency_hz", self.contact_frequency_hz),
            ("contact_damping_ratio", self.contact_damping_ratio),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(option, format!("{v} must be finite and positive"));
            }
        }
        Ok(())
    }

    /// Physics steps per control period ([`Self::control_period_s`] over [`Self::dt`]).
    pub fn steps_per_control(&self) -> usize {
        (self.control_period_s / self.dt).round() as usize
    }

    /// `dt 2 ms, 1 substep, 4 PGS, 10 ms control`: what a figure must say it holds at
    /// (stabilization passes named when there are any, the contact when it is not the default).
    pub fn describe(&self) -> String {
        let stabilization = match (self.stabilization_iterations, self.friction_in_bias_pass) {
            (0, _) => String::new(),
            (n, true) => format!(" + {n} stabilization"),
            (n, false) => format!(" + {n} stabilization (friction only there)"),
        };
        let contact = match (self.contact_frequency_hz, self.contact_damping_ratio) {
            c if c == Self::RIGID_CONTACT => String::new(),
            (hz, zeta) if (hz, zeta) == Self::RAPIER_CONTACT => {
                format!(", Rapier's own contact ({hz} Hz, damping ratio {zeta})")
            }
            (hz, zeta) => format!(", {hz} Hz contact (damping ratio {zeta})"),
        };
        format!(
            "dt {} ms, {} substep{}, {} PGS{stabilization}{contact}, {} ms control",
            self.dt * 1e3,
            self.substeps,
            if self.substeps == 1 { "" } else { "s" },
            self.pgs_iterations,
            self.control_period_s * 1e3
        )
    }
}
