//! `cpg-link`: the serial protocol between a host and cpg-core's controller firmware.
//!
//! The host (a simulator, or the robot's other computer) sends one [`Request`] per frame, the
//! controller answers each with one [`Reply`]:
//!
//! 1. [`Request::Hello`] with the host's [`VERSION`]; the controller answers with its own
//!    ([`Hello`]) or refuses another.
//! 2. [`Request::Start`]: the genes, the pilot's settings, the driven joints with their stand
//!    angles and the first reading; the controller builds its [`cpg_core::Pilot`].
//! 3. [`Request::Step`] every control period with the raw sensor readings; the controller
//!    answers with the joint targets and everything its controller step did ([`Stepped`]).
//! 4. [`Request::Report`], at any time: its stack's high-water mark and static RAM.
//!
//! A frame ([`frame`]) is COBS-delimited by a zero byte and carries a sequence number, the
//! message's length and a CRC-32: a lost, merged, truncated or corrupted frame is detected, and
//! each reply names the request it answers.
#![no_std]
#![warn(missing_docs)]

#[cfg(test)]
extern crate std;

mod error;
pub mod frame;
mod message;

pub use error::LinkError;
pub use frame::{Accumulator, MAX_FRAME, decode, encode};
pub use message::{Hello, Refusal, Reply, Report, Request, Start, Stepped};

/// The protocol's version: a controller answers only a host of the same one.
pub const VERSION: u16 = 1;
