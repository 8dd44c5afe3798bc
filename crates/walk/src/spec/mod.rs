//! The experiment spec: what a walk is and what a search is, as one versioned, validated
//! document that the CLI, the Python bindings, gait files and checkpoints all read.
//!
//! ```
//! use nao_walk::spec::Experiment;
//!
//! let e = Experiment::from_json(r#"{"version": 1, "walk": {"seconds": 8, "feedback": {"gyro": 0.06}}}"#)?;
//! assert_eq!(e.walk.feedback.loop_name(), "closed loop");
//! assert!(Experiment::from_json(r#"{"version": 1, "walk": {"secnds": 8}}"#).is_err());
//! # Ok::<(), nao_walk::WalkError>(())
//! ```

mod gait;
mod names;
mod presets;
mod search;
mod walk;

use nao_sim::RobotModel;
use serde::{Deserialize, Serialize};

pub use gait::{Figures, GaitFile};
pub use names::{Named, name_of, parse_name};
pub use nao_sim::Physics;
pub use presets::Preset;
pub use search::{Courses, SearchSpec, Shaping};
pub use walk::{Feedback, Ground, RandomCourse, WalkSpec};

use crate::{WalkError, WalkFitness};

/// The spec format's version: a document of another version is refused, not guessed at.
pub const VERSION: u32 = 1;

/// A walk, and the search it is part of if it is one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Always [`VERSION`].
    pub version: u32,
    /// The walk (in a search: each individual's).
    #[serde(default)]
    pub walk: WalkSpec,
    /// The search; `None` for a single walk.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchSpec>,
}

impl Default for Experiment {
    fn default() -> Self {
        Self::walk(WalkSpec::default())
    }
}

impl Experiment {
    /// A single walk.
    pub fn walk(walk: WalkSpec) -> Self {
        Self {
            version: VERSION,
            walk,
            search: None,
        }
    }

    /// A search whose individuals walk `walk`.
    pub fn search(walk: WalkSpec, search: SearchSpec) -> Self {
        Self {
            version: VERSION,
            walk,
            search: Some(search),
        }
    }

    /// Reads and checks a spec from JSON: unknown fields, another version and out-of-range
    /// settings are errors that name the field.
    pub fn from_json(text: &str) -> Result<Self, WalkError> {
        #[derive(Deserialize)]
        struct Versioned {
            version: Option<u32>,
        }
        match serde_json::from_str::<Versioned>(text)
            .map_err(|e| json_error(&e))?
            .version
        {
            Some(VERSION) => {}
            Some(v) => {
                return Err(WalkError::Spec {
                    reason: format!("version {v}; this nao-cpg reads version {VERSION}"),
                });
            }
            None => {
                return Err(WalkError::Spec {
                    reason: format!("no \"version\" (this nao-cpg reads version {VERSION})"),
                });
            }
        }
        let spec: Self = serde_json::from_str(text).map_err(|e| json_error(&e))?;
        spec.validate()?;
        Ok(spec)
    }

    /// Pretty JSON, every setting written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a spec is plain data")
    }

    /// The canonical form: compact JSON with every default written out, fields in their
    /// declared order, numbers in their shortest exact form. Equal specs have equal forms.
    pub fn canonical(&self) -> String {
        serde_json::to_string(self).expect("a spec is plain data")
    }

    /// Checks every setting; the first bad one is named.
    pub fn validate(&self) -> Result<(), WalkError> {
        if self.version != VERSION {
            return Err(WalkError::Spec {
                reason: format!(
                    "version {}; this nao-cpg reads version {VERSION}",
                    self.version
                ),
            });
        }
        self.walk.validate()?;
        if let Some(search) = &self.search {
            search.validate()?;
            search.check_fine_step(&self.walk)?;
        }
        Ok(())
    }

    /// The search's fitness on `model`; an error if this is a single walk.
    pub fn fitness(&self, model: RobotModel) -> Result<WalkFitness, WalkError> {
        let search = self.search.as_ref().ok_or_else(|| WalkError::Spec {
            reason: "the spec has no \"search\"".into(),
        })?;
        search.fitness(&self.walk, model)
    }

    /// The name a GA checkpoint keeps for this search's problem: a hash of the canonical form
    /// of all that fixes an individual's fitness (the walk, the courses, the scoring, the
    /// body `urdf`), and not of the GA's own settings, which the checkpoint holds itself.
    pub fn problem(&self, urdf: &str) -> String {
        #[derive(Serialize)]
        struct Evaluation<'a> {
            version: u32,
            walk: &'a WalkSpec,
            courses: Option<Courses>,
            fitness: Shaping,
        }
        let search = self.search.clone().unwrap_or_default();
        let evaluation = serde_json::to_string(&Evaluation {
            version: self.version,
            walk: &self.walk,
            courses: search.courses,
            fitness: search.fitness,
        })
        .expect("a spec is plain data");
        let hash = fnv1a(fnv1a(FNV_OFFSET, evaluation.as_bytes()), urdf.as_bytes());
        format!("nao-cpg search, spec {hash:016x}")
    }

    /// The spec as a JSON value, its numbers as its file writes them (an `f32` setting as
    /// `0.01`, not widened to `0.009999999776482582`).
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::from_str(&self.canonical()).expect("a spec reads back as JSON")
    }
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a: an identity, not a defence (a checkpoint is the user's own file).
fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// A spec or gait file that does not read: "not JSON" for text that is no JSON at all,
/// else serde's message (which names the field).
pub(crate) fn json_error(e: &serde_json::Error) -> WalkError {
    let reason = if e.is_syntax() || e.is_eof() {
        format!("not JSON ({e})")
    } else {
        e.to_string()
    };
    WalkError::Spec { reason }
}

/// An out-of-range setting.
pub(crate) fn invalid<T>(
    name: &'static str,
    value: f64,
    requirement: &'static str,
) -> Result<T, WalkError> {
    Err(WalkError::InvalidSetting {
        name,
        value,
        requirement,
    })
}
