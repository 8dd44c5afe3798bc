//! The recorder: builds a walk's messages, step by step, for its outputs (an MCAP file, a live
//! server, or both), so that a recording and a stream are the same messages.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use cpg_core::feedback::{Leg, Verdict};
use cpg_core::{Joint as CpgJoint, Topology};
use foxglove::Encode;
use foxglove::messages::{FrameTransform, FrameTransforms, Timestamp};
use nao_sim::{JointKind, RobotModel, SimOptions};
use nao_walk::StepView;
use rapier3d::math::Pose;

use crate::RecordError;
use crate::json;
use crate::live::LiveServer;
use crate::mcap_file::McapFile;
use crate::scene::{self, WORLD, quat, vec3};
use crate::topics::Topic;

/// What a finished recording holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordingStats {
    /// Messages written to the file, on all topics (0 without a file).
    pub messages: u64,
    /// Size of the file, bytes (0 without a file).
    pub bytes: u64,
    /// Steps recorded (one `/tf` message each in the file).
    pub steps: u64,
    /// Messages handed to the live server for its subscribed clients (0 without a server).
    pub streamed: u64,
}

/// Where a [`Recorder`] writes: an MCAP file, a live server, or both.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    file: Option<PathBuf>,
    live: Option<LiveServer>,
}

impl Outputs {
    /// An MCAP file at `path` (created, or truncated).
    pub fn file(path: impl AsRef<Path>) -> Outputs {
        Outputs {
            file: Some(path.as_ref().to_path_buf()),
            live: None,
        }
    }

    /// The clients of `server`.
    pub fn live(server: &LiveServer) -> Outputs {
        Outputs {
            file: None,
            live: Some(server.clone()),
        }
    }

    /// These outputs and the clients of `server`.
    pub fn and_live(mut self, server: &LiveServer) -> Outputs {
        self.live = Some(server.clone());
        self
    }
}

/// Where a model joint's angle comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// A fixed joint: no angle.
    Fixed,
    /// The simulated joint of this index.
    Simulated(usize),
    /// Locked at this angle.
    Locked(f32),
    /// `multiplier * q(joint) + offset`.
    Mimic {
        joint: usize,
        multiplier: f32,
        offset: f32,
    },
}

/// Writes a walk to an MCAP file, a live server or both; see the [crate] documentation for
/// what goes in it.
pub struct Recorder {
    file: Option<McapFile>,
    live: Option<LiveServer>,
    /// The encoded `/scene`, sent again when a live client subscribes to it.
    scene: Vec<u8>,
    /// Added to every message's time (a live server's clock across several walks).
    offset_ns: u64,
    streamed: u64,
    model: RobotModel,
    locked: HashMap<String, f32>,
    /// Per model joint, resolved at the first recorded step.
    sources: Option<Vec<Source>>,
    sim_joint_names: Vec<String>,
    oscillator_names: Vec<String>,
    every: usize,
    calls: u64,
    steps: u64,
    last_time_s: f64,
    buf: Vec<u8>,
    angles: Vec<f32>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("path", &self.file.as_ref().map(McapFile::path))
            .field("live", &self.live)
            .field("every", &self.every)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

fn timestamp(ns: u64) -> Timestamp {
    let t = json::Time::from_nanos(ns);
    Timestamp::new(t.sec, t.nsec)
}

fn leg_name(leg: Leg) -> &'static str {
    match leg {
        Leg::Left => "left",
        Leg::Right => "right",
    }
}

fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Unmeasured => "unmeasured",
        Verdict::InLimits => "in_limits",
        Verdict::TooSoon => "too_soon",
        Verdict::TooLate => "too_late",
        Verdict::OutOfLimitsLearning => "out_of_limits_learning",
        Verdict::Refractory => "refractory",
    }
}

impl Recorder {
    /// Creates (or truncates) the MCAP file at `path`, writes its schemas, channels, a
    /// metadata record (robot, time step, locked joints) and the `/scene` message at time 0.
    ///
    /// `options` must be those of the simulation that will be recorded: the scene's obstacles
    /// come from its terrain and the locked joints' angles from its model reduction.
    pub fn create(
        path: impl AsRef<Path>,
        model: &RobotModel,
        options: &SimOptions,
    ) -> Result<Recorder, RecordError> {
        Recorder::new(Outputs::file(path), model, options)
    }

    /// A recorder writing to `outputs`: the file as [`Recorder::create`] does, the live
    /// server's clients the same messages as they are made. The `/scene` goes out at once.
    pub fn new(
        outputs: Outputs,
        model: &RobotModel,
        options: &SimOptions,
    ) -> Result<Recorder, RecordError> {
        Recorder::starting_at(outputs, model, options, 0)
    }

    /// [`Recorder::new`] with every time `offset_ns` later: for a live server that streams
    /// one walk after another on a clock that must not go back.
    pub fn starting_at(
        outputs: Outputs,
        model: &RobotModel,
        options: &SimOptions,
        offset_ns: u64,
    ) -> Result<Recorder, RecordError> {
        if outputs.file.is_none() && outputs.live.is_none() {
            return Err(RecordError::NoOutput);
        }
        let file = match &outputs.file {
            Some(path) => Some(McapFile::create(path, model, options)?),
            None => None,
        };
        let locked: HashMap<String, f32> = options.locked_joints.iter().cloned().collect();
        let oscillator_names = Topology::paper()
            .nodes()
            .iter()
            .map(|n| n.joint.map_or("pacemaker", CpgJoint::name).to_owned())
            .collect();
        let mut recorder = Recorder {
            file,
            live: outputs.live,
            scene: Vec::new(),
            offset_ns,
            streamed: 0,
            model: model.clone(),
            locked,
            sources: None,
            sim_joint_names: Vec::new(),
            oscillator_names,
            every: 1,
            calls: 0,
            steps: 0,
            last_time_s: f64::NEG_INFINITY,
            buf: Vec::with_capacity(4096),
            angles: vec![0.0; model.joints.len()],
        };
        scene::scene(model, options)
            .encode(&mut recorder.scene)
            .map_err(|e| encode_error(Topic::Scene, e))?;
        if let Some(live) = &recorder.live {
            // A client already subscribed gets it now; one that subscribes later, on request.
            live.take_scene_request();
        }
        recorder.buf = std::mem::take(&mut recorder.scene);
        let sent = recorder.put(Topic::Scene, offset_ns);
        recorder.scene = std::mem::take(&mut recorder.buf);
        sent?;
        Ok(recorder)
    }

    /// Records every `n`-th step only (`n` = 1, the default, records all; 0 is taken as 1).
    /// Phase-reset events are recorded whatever step they happen on.
    pub fn record_every(mut self, n: usize) -> Self {
        self.every = n.max(1);
        self
    }

    /// Whether an output takes `topic` now: a file takes every topic, a live server those a
    /// client subscribes to (the message is not even built for none).
    fn wants(&self, topic: Topic) -> bool {
        self.file.is_some() || self.live.as_ref().is_some_and(|l| l.wants(topic))
    }

    /// Writes `self.buf` as one message on `topic` at `ns` to every output.
    fn put(&mut self, topic: Topic, ns: u64) -> Result<(), RecordError> {
        if let Some(file) = &mut self.file {
            file.put(topic, ns, &self.buf)?;
        }
        if let Some(live) = &self.live
            && live.wants(topic)
        {
            live.put(topic, ns, &self.buf);
            self.streamed += 1;
        }
        Ok(())
    }

    fn put_json(
        &mut self,
        topic: Topic,
        ns: u64,
        value: &impl serde::Serialize,
    ) -> Result<(), RecordError> {
        if !self.wants(topic) {
            return Ok(());
        }
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, value).map_err(|e| encode_error(topic, e))?;
        self.put(topic, ns)
    }

    /// Works out, once, where each model joint's angle comes from in this simulation.
    fn resolve(&mut self, view: &StepView<'_>) -> Result<Vec<Source>, RecordError> {
        let sim = view.sim;
        self.sim_joint_names = sim.joint_names().map(str::to_owned).collect();
        for name in &self.sim_joint_names {
            if self.model.joint_index(name).is_none() {
                return Err(RecordError::ModelMismatch {
                    detail: format!("the simulation has a joint `{name}` the model has not"),
                });
            }
        }
        self.model
            .joints
            .iter()
            .map(|j| {
                if j.kind == JointKind::Fixed {
                    return Ok(Source::Fixed);
                }
                if let Some(id) = sim.joint_index(&j.name) {
                    return Ok(Source::Simulated(id.0));
                }
                if let Some(&q) = self.locked.get(&j.name) {
                    return Ok(Source::Locked(q.clamp(j.limits.lower, j.limits.upper)));
                }
                match &j.mimic {
                    Some(m) => match self.model.joint_index(&m.joint) {
                        Some(joint) => Ok(Source::Mimic {
                            joint,
                            multiplier: m.multiplier,
                            offset: m.offset,
                        }),
                        None => Err(RecordError::ModelMismatch {
                            detail: format!("joint `{}` mimics an unknown joint", j.name),
                        }),
                    },
                    None => Err(RecordError::ModelMismatch {
                        detail: format!(
                            "joint `{}` is neither simulated, locked nor a mimic",
                            j.name
                        ),
                    }),
                }
            })
            .collect()
    }

    /// Records one step (use it as, or inside, the observer of [`nao_walk::walk`]).
    ///
    /// Fails if the step is older than the previous one, if the step's simulation does not
    /// match the model the recorder was created with, or if writing fails.
    pub fn record(&mut self, view: &StepView<'_>) -> Result<(), RecordError> {
        if view.time_s < self.last_time_s {
            return Err(RecordError::TimeWentBack {
                time_s: view.time_s,
                previous_s: self.last_time_s,
            });
        }
        let sources = match self.sources.take() {
            Some(s) => s,
            None => self.resolve(view)?,
        };
        let result = self.record_with(view, &sources);
        self.sources = Some(sources);
        result
    }

    fn record_with(&mut self, view: &StepView<'_>, sources: &[Source]) -> Result<(), RecordError> {
        let sensors = view.sensors;
        if sensors.joint_angles.len() != self.sim_joint_names.len()
            || view.targets.len() != self.sim_joint_names.len()
        {
            return Err(RecordError::ModelMismatch {
                detail: format!(
                    "{} joint angles and {} targets for {} simulated joints",
                    sensors.joint_angles.len(),
                    view.targets.len(),
                    self.sim_joint_names.len()
                ),
            });
        }
        let ns = self.offset_ns + (view.time_s.max(0.0) * 1e9).round() as u64;
        let time = json::Time::from_nanos(ns);
        if let Some(live) = &self.live
            && live.take_scene_request()
        {
            live.put(Topic::Scene, ns, &self.scene);
            self.streamed += 1;
        }
        let sampled = self.calls.is_multiple_of(self.every as u64);
        self.calls += 1;
        self.last_time_s = view.time_s;

        if sampled {
            if self.wants(Topic::Tf) {
                self.write_tf(view, sources, ns)?;
            }
            let names = std::mem::take(&mut self.sim_joint_names);
            let r = self
                .put_json(
                    Topic::Angles,
                    ns,
                    &json::JointState {
                        timestamp: time,
                        names: &names,
                        positions: &sensors.joint_angles,
                    },
                )
                .and_then(|()| {
                    self.put_json(
                        Topic::Targets,
                        ns,
                        &json::JointState {
                            timestamp: time,
                            names: &names,
                            positions: view.targets,
                        },
                    )
                });
            self.sim_joint_names = names;
            r?;

            let names = std::mem::take(&mut self.oscillator_names);
            let r = self.put_json(
                Topic::Cpg,
                ns,
                &json::CpgOutputs {
                    timestamp: time,
                    names: &names,
                    outputs: &view.control.network.outputs,
                    pacemaker_phase: view.control.phase,
                    period_s: view.control.pacemaker.period,
                },
            );
            self.oscillator_names = names;
            r?;

            let foot = |side: usize| json::Foot {
                fsr: sensors.fsr[side],
                total: sensors.foot_total[side],
                cop_x: sensors.centre_of_pressure[side].map(|c| c[0]),
                cop_y: sensors.centre_of_pressure[side].map(|c| c[1]),
            };
            self.put_json(
                Topic::Fsr,
                ns,
                &json::FootForces {
                    timestamp: time,
                    left: foot(0),
                    right: foot(1),
                },
            )?;
            self.put_json(
                Topic::Imu,
                ns,
                &json::Imu {
                    timestamp: time,
                    trunk_pitch: sensors.trunk_pitch,
                    trunk_roll: sensors.trunk_roll,
                    gyro: json::Gyro {
                        x: sensors.gyro[0],
                        y: sensors.gyro[1],
                        z: sensors.gyro[2],
                    },
                },
            )?;
            if let Some(pose) = view.control.pose {
                self.put_json(
                    Topic::Pose,
                    ns,
                    &json::PoseCorrection {
                        timestamp: time,
                        error: pose.error,
                        integral: pose.integral,
                        correction: pose.correction,
                        bias1: pose.bias1,
                    },
                )?;
            }
            self.steps += 1;
        }

        let control = view.control;
        let events = [
            (control.reset_started, "started"),
            (control.reset.released, "released"),
        ];
        for (happened, event) in events {
            if !happened {
                continue;
            }
            let change = control.support_change.filter(|_| event == "started");
            self.put_json(
                Topic::Reset,
                ns,
                &json::PhaseResetEvent {
                    timestamp: time,
                    time_s: view.time_s,
                    event,
                    leg: change.map(|c| leg_name(c.leg)),
                    verdict: change.map(|c| verdict_name(c.verdict)),
                    interval_s: change.and_then(|c| c.interval_s),
                    phase: change.and_then(|c| c.phase),
                    reset_lead_s: change.and_then(|c| c.reset_lead_s),
                },
            )?;
        }
        Ok(())
    }

    /// `/tf`: every link's frame in its parent's, the root's in the world.
    fn write_tf(
        &mut self,
        view: &StepView<'_>,
        sources: &[Source],
        ns: u64,
    ) -> Result<(), RecordError> {
        let sim_angles = &view.sensors.joint_angles;
        for (a, source) in self.angles.iter_mut().zip(sources) {
            *a = match *source {
                Source::Fixed | Source::Mimic { .. } => 0.0,
                Source::Simulated(k) => sim_angles[k],
                Source::Locked(q) => q,
            };
        }
        // Mimic joints from the joints they mimic (a chain of mimics settles in as many passes).
        for _ in 0..4 {
            for (i, source) in sources.iter().enumerate() {
                if let Source::Mimic {
                    joint,
                    multiplier,
                    offset,
                } = *source
                {
                    self.angles[i] = multiplier * self.angles[joint] + offset;
                }
            }
        }
        // Each link is the child of exactly one joint: index the angles by child link.
        let mut by_child = vec![0.0f32; self.model.links.len()];
        for (j, joint) in self.model.joints.iter().enumerate() {
            by_child[joint.child] = self.angles[j];
        }
        let poses = self.model.forward_kinematics(|j| by_child[j.child]);
        let stamp = Some(timestamp(ns));
        let root = self.model.root;
        let world_root: Pose = view.sim.torso_pose() * poses[root];
        let transforms = self
            .model
            .links
            .iter()
            .enumerate()
            .map(|(i, link)| {
                let (parent, rel) = if i == root {
                    (WORLD, world_root)
                } else {
                    let parent = self
                        .model
                        .parent_joint(i)
                        .map_or(root, |j| self.model.joints[j].parent);
                    (
                        self.model.links[parent].name.as_str(),
                        poses[parent].inverse() * poses[i],
                    )
                };
                FrameTransform {
                    timestamp: stamp,
                    parent_frame_id: parent.to_owned(),
                    child_frame_id: link.name.clone(),
                    translation: Some(vec3(rel.translation)),
                    rotation: Some(quat(&rel)),
                }
            })
            .collect();
        let msg = FrameTransforms { transforms };
        self.buf.clear();
        msg.encode(&mut self.buf)
            .map_err(|e| encode_error(Topic::Tf, e))?;
        self.put(Topic::Tf, ns)
    }

    /// Writes the file's summary and closes it; what the live server was sent is gone already
    /// (the server keeps serving: it may stream other walks).
    pub fn finish(self) -> Result<RecordingStats, RecordError> {
        let (messages, bytes) = match self.file {
            Some(file) => {
                let messages = file.messages;
                (messages, file.finish()?)
            }
            None => (0, 0),
        };
        Ok(RecordingStats {
            messages,
            bytes,
            steps: self.steps,
            streamed: self.streamed,
        })
    }
}

fn encode_error(topic: Topic, e: impl std::fmt::Display) -> RecordError {
    RecordError::Encode {
        schema: topic.schema_name().to_owned(),
        detail: e.to_string(),
    }
}
