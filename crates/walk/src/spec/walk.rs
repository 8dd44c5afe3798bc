//! What a walk is: its duration, feedback, ground, pushes and physics.

use cpg_core::feedback::{GyroFeedback, PoseController};
use cpg_core::{ControllerConfig, ResetMethod};
use nao_sim::{CourseSpec, ObstacleCourse, Physics, SimOptions};
use serde::{Deserialize, Serialize};

use super::invalid;
use crate::{Push, WalkConfig, WalkError};

/// One walk, all of it but the genes. `{}` is the paper's evaluation: 16 s, open loop, flat
/// ground, the default physics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkSpec {
    /// Duration, s (the paper's 16).
    pub seconds: f64,
    /// The feedback around the CPG.
    pub feedback: Feedback,
    /// The ground walked on.
    pub ground: Ground,
    /// Pushes on the torso.
    pub pushes: Vec<Push>,
    /// The simulation's numerical, servo and contact settings (nao-sim's own type, so a field
    /// added there is one here).
    pub physics: Physics,
    /// Seconds the CPG runs alone before the walk, to start on its limit cycle.
    pub cpg_warmup_s: f64,
    /// Seconds over which the targets blend from the stand pose into the CPG's.
    pub ramp_s: f64,
    /// Stop at a fall (the search's early stop).
    pub stop_on_fall: bool,
}

impl Default for WalkSpec {
    fn default() -> Self {
        let config = WalkConfig::default();
        Self {
            seconds: config.seconds,
            feedback: Feedback::OPEN_LOOP,
            ground: Ground::Flat,
            pushes: Vec::new(),
            physics: Physics::default(),
            cpg_warmup_s: config.cpg_warmup_s,
            ramp_s: config.ramp_s,
            stop_on_fall: config.stop_on_fall,
        }
    }
}

impl WalkSpec {
    /// The walk's configuration: every setting checked, the first bad one named.
    pub fn config(&self) -> Result<WalkConfig, WalkError> {
        let sim = SimOptions {
            physics: self.physics,
            terrain: self.ground.course()?,
            ..crate::cpg_sim_options()
        };
        let config = WalkConfig {
            seconds: self.seconds,
            control: self.feedback.controller()?,
            sim,
            cpg_warmup_s: self.cpg_warmup_s,
            ramp_s: self.ramp_s,
            pitch_filter_s: self.feedback.pitch_filter_s,
            pose_reference_s: self.feedback.pose_reference_s,
            stop_on_fall: self.stop_on_fall,
            pushes: self.pushes.clone(),
        };
        config.validate()?;
        Ok(config)
    }

    /// Checks every setting, the simulation's included; the first bad one is named.
    pub fn validate(&self) -> Result<(), WalkError> {
        Ok(self.config()?.sim.validate()?)
    }

    /// The walk in a line for reports: `gyro 0.06, flat, dt 2 ms, 1 substep, 4 PGS, 10 ms
    /// control` (the duration only if it is not the paper's 16 s).
    pub fn describe(&self) -> String {
        let ground = match &self.ground {
            Ground::Flat => "flat".to_owned(),
            other => other.describe(),
        };
        let seconds = if self.seconds == 16.0 {
            String::new()
        } else {
            format!(", {} s", self.seconds)
        };
        format!(
            "{}, {ground}{seconds}, {}",
            self.feedback.describe(),
            self.physics.describe()
        )
    }
}

/// The feedback around the CPG: phase resetting (§3.1), pose control (eq. 7) and the gyro
/// feedback to the ankles (beyond the paper). All off is the paper's open-loop evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Feedback {
    /// Phase resetting at support-leg changes.
    pub phase_reset: bool,
    /// How a reset reaches its phase.
    pub reset_method: ResetMethod,
    /// Pose control of BIAS1 by the trunk pitch.
    pub pose_control: bool,
    /// Eq. 7's `K1`, rad of BIAS1 per rad of pitch (the paper's 10).
    pub k1: f32,
    /// An integral term's gain, 1/s (0: eq. 7 as published).
    pub ki: f32,
    /// Eq. 7's reference: the gait's own mean pitch over this many seconds after the ramp
    /// (0: the stand pose's pitch, the paper's).
    pub pose_reference_s: f64,
    /// Time constant of the low-pass filter on the pitch eq. 7 sees, s (0: none).
    pub pitch_filter_s: f64,
    /// The gyro feedback's `K_G`, s (0: off).
    pub gyro: f32,
}

impl Feedback {
    /// `phase reset (hold), pose control K1 = 10, KI = 0.5, pose reference 2 s, gyro 0.06`,
    /// or `open loop`.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if self.phase_reset {
            parts.push(format!(
                "phase reset ({})",
                super::name_of(&self.reset_method)
            ));
        }
        if self.pose_control {
            parts.push(format!("pose control K1 = {}", self.k1));
            if self.ki != 0.0 {
                parts.push(format!("KI = {}", self.ki));
            }
            if self.pose_reference_s != 0.0 {
                parts.push(format!("pose reference {} s", self.pose_reference_s));
            }
        }
        if self.gyro != 0.0 {
            parts.push(format!("gyro {}", self.gyro));
        }
        if parts.is_empty() {
            "open loop".to_owned()
        } else {
            parts.join(", ")
        }
    }

    /// No feedback: the paper's evaluation during the search.
    pub const OPEN_LOOP: Feedback = Feedback {
        phase_reset: false,
        reset_method: ResetMethod::Hold,
        pose_control: false,
        k1: 10.0,
        ki: 0.0,
        pose_reference_s: 0.0,
        pitch_filter_s: 0.5,
        gyro: 0.0,
    };

    /// The paper's feedback: phase resetting by holding, and eq. 7 with `K1` = 10 against the
    /// stand pose's pitch.
    pub const PAPER: Feedback = Feedback {
        phase_reset: true,
        pose_control: true,
        ..Self::OPEN_LOOP
    };

    /// Whether any feedback acts.
    pub fn is_closed_loop(&self) -> bool {
        self.phase_reset || self.pose_control || self.gyro != 0.0
    }

    /// `"closed loop"` or `"open loop"`, as reports say.
    pub fn loop_name(&self) -> &'static str {
        if self.is_closed_loop() {
            "closed loop"
        } else {
            "open loop"
        }
    }

    /// The controller's configuration, its gains checked.
    pub fn controller(&self) -> Result<ControllerConfig, WalkError> {
        let defaults = ControllerConfig::default();
        Ok(ControllerConfig {
            phase_reset: self.phase_reset,
            reset_method: self.reset_method,
            pose_control: self.pose_control,
            pose: PoseController::with_integral(self.k1, defaults.pose.theta_ref, self.ki)?,
            gyro: GyroFeedback::new(self.gyro)?,
            ..defaults
        })
    }
}

impl Default for Feedback {
    fn default() -> Self {
        Self::OPEN_LOOP
    }
}

/// The ground under the walk.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Ground {
    /// Flat ground, the paper's.
    #[default]
    Flat,
    /// Given obstacles.
    Course(ObstacleCourse),
    /// A seeded random course.
    Random(RandomCourse),
}

impl Ground {
    /// The obstacles.
    pub fn course(&self) -> Result<ObstacleCourse, WalkError> {
        match self {
            Ground::Flat => Ok(ObstacleCourse::flat()),
            Ground::Course(course) => {
                if course.obstacles.len() > RandomCourse::MOST_OBSTACLES {
                    return invalid(
                        "ground obstacles",
                        course.obstacles.len() as f64,
                        "must be at most 1000",
                    );
                }
                Ok(course.clone())
            }
            Ground::Random(random) => random.course(0),
        }
    }

    /// A short name for reports: `flat`, `a course of 3 obstacles`, `random course (seed 1)`.
    pub fn describe(&self) -> String {
        match self {
            Ground::Flat => "flat ground".into(),
            Ground::Course(c) => format!("a course of {} obstacles", c.obstacles.len()),
            Ground::Random(r) => format!(
                "the random course of seed {}, {} obstacles",
                r.seed, r.obstacles
            ),
        }
    }
}

/// A course of random obstacles, drawn from a seed: nao-sim's default ranges with the tallest
/// obstacle and the course's end given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomCourse {
    /// The seed (course `i` of a search's courses has seed `seed + i`).
    pub seed: u64,
    /// How many obstacles.
    pub obstacles: usize,
    /// The tallest obstacle, m (heights drawn from 2 mm up to it).
    pub max_height_m: f64,
    /// Where the obstacles end, m (centres drawn from 0.2 m up to it).
    pub length_m: f64,
}

impl Default for RandomCourse {
    fn default() -> Self {
        let spec = CourseSpec::default();
        Self {
            seed: 0,
            obstacles: 8,
            max_height_m: spec.height_range.1,
            length_m: spec.x_range.1,
        }
    }
}

impl RandomCourse {
    /// The most obstacles a course may have: more would only exhaust memory.
    pub const MOST_OBSTACLES: usize = 1000;
    /// The longest course, m (the ground is 100 m across).
    pub const LONGEST_M: f64 = 20.0;

    /// The ranges the obstacles are drawn from, checked.
    pub fn ranges(&self) -> Result<CourseSpec, WalkError> {
        let spec = CourseSpec::default();
        if self.obstacles > Self::MOST_OBSTACLES {
            return invalid("obstacles", self.obstacles as f64, "must be at most 1000");
        }
        let h = self.max_height_m;
        if !(h.is_finite() && h >= spec.height_range.0 && h <= 0.2) {
            return invalid("max_height_m", h, "must be from 0.002 m to 0.2 m");
        }
        let l = self.length_m;
        if !(l.is_finite() && l > spec.x_range.0 && l <= Self::LONGEST_M) {
            return invalid("length_m", l, "must be more than 0.2 m and at most 20 m");
        }
        Ok(CourseSpec {
            height_range: (spec.height_range.0, h),
            x_range: (spec.x_range.0, l),
            ..spec
        })
    }

    /// The `i`-th course of this recipe: the course of seed `seed + i`.
    pub fn course(&self, i: u64) -> Result<ObstacleCourse, WalkError> {
        let ranges = self.ranges()?;
        Ok(ObstacleCourse::random(
            self.seed.wrapping_add(i),
            self.obstacles,
            &ranges,
        ))
    }
}
