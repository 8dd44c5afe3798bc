//! `nao-record`: a walk of the simulated NAO written to an MCAP file that Foxglove's 3D panel
//! shows without any setup — the robot's links moving over the ground and the obstacles — with
//! the walk's signals beside it for the Plot and Raw Messages panels; or streamed, the same
//! messages as they are made, to the Foxglove app over a WebSocket ([`LiveServer`]).
//!
//! [`Recorder::create`] opens the file and writes the scene; [`Recorder::record`] is the
//! observer of [`nao_walk::walk`] and writes one sample per step (every step, or every n-th with
//! [`Recorder::record_every`]); [`Recorder::finish`] closes the file and returns
//! [`RecordingStats`]. [`Recorder::new`] with [`Outputs`] writes to a live server instead, or
//! to both: one message builder, two outputs, so a stream is what the file holds, byte for
//! byte. Live, a message nobody is subscribed to is not even built.
//!
//! # What is in the file
//!
//! Chunked MCAP, zstd-compressed chunks, with a summary (chunk indexes and statistics) so it
//! seeks. Log and publish times are the simulated time in nanoseconds from 0.
//!
//! | topic | schema (encoding) | when |
//! | --- | --- | --- |
//! | `/tf` | `foxglove.FrameTransforms` (protobuf) | every recorded step |
//! | `/scene` | `foxglove.SceneUpdate` (protobuf) | once, at time 0 |
//! | `/joints/angles` | `nao_cpg.JointState` (JSON) | every recorded step |
//! | `/joints/targets` | `nao_cpg.JointState` (JSON) | every recorded step |
//! | `/cpg/outputs` | `nao_cpg.CpgOutputs` (JSON) | every recorded step |
//! | `/fsr` | `nao_cpg.FootForces` (JSON) | every recorded step |
//! | `/imu` | `nao_cpg.Imu` (JSON) | every recorded step |
//! | `/cpg/phase_reset` | `nao_cpg.PhaseResetEvent` (JSON) | each reset start and release, on every step (not decimated) |
//! | `/cpg/pose` | `nao_cpg.PoseCorrection` (JSON) | every recorded step with pose control on |
//!
//! - `/tf`: one transform per link of the [`RobotModel`](nao_sim::RobotModel) — every link, those merged into
//!   their parents by the model reduction too — from its parent link's frame, the root's from
//!   `"world"`. The poses come from [`RobotModel::forward_kinematics`](nao_sim::RobotModel::forward_kinematics) with the simulated joint
//!   angles, locked joints at their lock angles ([`SimOptions::locked_joints`](nao_sim::SimOptions::locked_joints), clamped into
//!   their limits as the simulation does), a `<mimic>` joint from the joint it mimics, and the
//!   root placed at [`nao_sim::Simulation::torso_pose`].
//! - `/scene`: one entity per link with collision shapes (`link/<name>`, in the link's frame,
//!   `frame_locked` so it follows the frame): a box is a cube, a sphere a sphere, a capsule a
//!   cylinder and two end spheres. In `"world"`: the ground (`ground`, a 100 m square slab
//!   whose top is drawn 0.5 mm below z = 0 so it does not flicker against the panel's grid) and
//!   each obstacle (`obstacle/<i>`): rectangular = cube, round = a cylinder lying along y (and
//!   the simulated capsule's two end spheres), triangular = a triangle-list prism of the same
//!   six vertices as the simulated convex hull. Lifetime 0: the entities persist.
//! - The JSON messages carry `timestamp: {sec, nsec}` (Foxglove's time convention) and are
//!   described by JSON schemas in the file. `/joints/*` list the simulated joints, in the
//!   simulation's joint order (`names[]`, `positions[]`, rad). `/cpg/outputs`: the 13
//!   oscillators' outputs in topology order (`names[]`: the joint each drives, `pacemaker` for
//!   node 0), the pacemaker's phase in `[0, 1)` and period, s (`null` while unknown).
//!   `/fsr`: per foot the four FSRs (N, front-left, front-right, rear-left, rear-right), the
//!   total (N) and the centre of pressure in the foot frame (m, `null` when unloaded). `/imu`:
//!   trunk pitch and roll (rad) and the gyrometer (rad/s, torso frame). `/cpg/phase_reset`:
//!   `event` (`"started"` or `"released"`), the time, and for a start the support change that
//!   caused it (leg, verdict, interval, phase, lead time). `/cpg/pose`: eq. 7 term by term
//!   (rad): the filtered trunk pitch's `error` from the reference, the `integral` term, the whole
//!   `correction` and the `bias1` it gives.
//!
//! # Example
//!
//! ```
//! use nao_record::Recorder;
//! use nao_walk::{WalkConfig, walk};
//!
//! let model = nao_sim::nao::model()?;
//! let config = WalkConfig { seconds: 0.3, ..WalkConfig::default() };
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("walk.mcap");
//! let mut recorder = Recorder::create(&path, &model, &config.sim)?;
//! let mut error = None;
//! walk(&model, cpg_core::CpgParams::TABLE_4, &config, &mut |step| {
//!     if let Err(e) = recorder.record(step) {
//!         error.get_or_insert(e);
//!     }
//! })?;
//! assert!(error.is_none());
//! let stats = recorder.finish()?;
//! assert_eq!(stats.steps, 30); // 0.3 s of 10 ms control periods
//! // Per step: /tf, the two joint topics, the CPG, the FSRs, the IMU and (closed loop) the
//! // pose controller; plus the scene.
//! assert!(stats.messages >= 1 + 7 * stats.steps);
//! assert_eq!(stats.bytes, std::fs::metadata(&path)?.len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Live
//!
//! [`LiveServer::start`] serves the topics below on a Foxglove WebSocket server (the Foxglove
//! SDK's, WebSocket subprotocol `foxglove.sdk.v1`; the Foxglove app: *Open connection*,
//! *Foxglove WebSocket*, `ws://ADDR`). `/scene` is sent again whenever a client subscribes to
//! it, since it was sent once at the start. A slow client loses its oldest queued messages; it
//! never holds the walk up. [`LiveServer::json_channel`] adds topics of one's own.
//!
//! Cargo features: none.
//!
//! Limitations: the robot is drawn from its collision primitives (there are no meshes); the
//! scene is written once, so a recording starts with whatever course the simulation was built
//! with; the JSON topics are this project's own schemas, not Foxglove's.
#![warn(missing_docs)]

mod error;
mod json;
mod live;
mod mcap_file;
mod recorder;
mod scene;
mod topics;

pub use error::RecordError;
pub use live::{LiveChannel, LiveServer};
pub use recorder::{Outputs, Recorder, RecordingStats};
pub use topics::TOPICS;
