//! An articulated NAO H25 V5 in the Rapier physics engine.
//!
//! - [`nao`]: the project's own NAO URDF ([`nao::urdf_string`], [`nao::model`]), written from
//!   the published NAO V5 figures, its stand pose and sensor positions.
//! - [`RobotModel`]: any URDF (file, text or `urdf_rs::Robot`), validated into typed errors
//!   ([`Error`]) naming the element at fault.
//! - [`Simulation`]: the model as a Rapier multibody on a free base; fixed links, and joints
//!   listed in [`SimOptions::locked_joints`], merged into their parents; position servos with
//!   torque capped at each joint's effort limit; joint limits; `<mimic>` joints (the NAO's
//!   coupled HipYawPitch) coupled; sleeping disabled. [`Sensors`]: 4 FSRs per foot, per-foot
//!   force and centre of pressure, trunk pitch, roll and rate, joint angles.
//! - [`Physics`]: time step, solver, servo and contact settings, held by [`SimOptions`] and
//!   read from JSON (serde; unknown fields refused).
//! - [`terrain`]: flat ground and obstacles of round, triangular and rectangular section, from
//!   JSON or from a seed.
//! - [`metrics`]: forward progress, velocity, lateral deviation, falls, strong oscillation.
//! - [`walk::walk`]: a controller in the loop, the walk measured, stopped at a fall.
//! - [`gait::OpenLoopGait`]: a fixed sinusoidal gait, a stand-in controller for the tests.
//!
//! The same model, options and targets give a bit-identical trajectory (Rapier runs
//! single-threaded here; no feature enables its parallel solver).
//!
//! Cargo features: none.
//!
//! Limitations: only revolute, continuous and fixed joints; primitive collision shapes only (a
//! URDF cylinder is simulated as a capsule); the robot's links do not collide with each other;
//! FSR forces come from the contact solver's impulses, so they are as noisy as those.
//!
//! ```
//! use nao_sim::{SimOptions, Simulation, nao};
//!
//! let model = nao::model()?;
//! assert!((model.total_mass() - 5.305).abs() < 0.001);
//! let mut sim = Simulation::new(&model, SimOptions::default())?;
//! let start = sim.torso_pose().translation.z;
//! while sim.time() < 1.0 {
//!     sim.step();
//! }
//! // One second later the NAO still stands, the feet carrying its weight.
//! assert!((sim.torso_pose().translation.z - start).abs() < 0.01);
//! let s = sim.sensors();
//! let weight = s.foot_total[0] + s.foot_total[1];
//! assert!((weight - 5.305 * 9.81).abs() < 0.05 * 5.305 * 9.81);
//! # Ok::<(), nao_sim::Error>(())
//! ```
#![warn(missing_docs)]

mod error;
pub mod gait;
pub mod metrics;
mod model;
pub mod nao;
mod reduce;
mod sim;
pub mod terrain;
mod urdf;
pub mod walk;

pub use error::{Error, Result};
pub use metrics::{FallDetector, WalkMetrics, WalkRecorder};
pub use model::{Collision, Joint, JointKind, Limits, Link, Mimic, RobotModel, Shape};
/// The physics engine, for its math types ([`rapier3d::math::Vector`], [`rapier3d::math::Pose`]) in this API.
pub use rapier3d;
pub use sim::{FootContact, JointId, Physics, Sensors, SimOptions, Simulation};
pub use terrain::{CourseSpec, Obstacle, ObstacleCourse, ObstacleShape};
pub use urdf_rs;
