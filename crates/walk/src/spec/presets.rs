//! Named gaits: the project's best, and the paper's Table 4.

use cpg_core::CpgParams;
use serde::{Deserialize, Serialize};

use super::{Feedback, GaitFile, Named, WalkSpec};

/// A gait known by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The project's best gait (gaits/seed-3-gait.json): the default search's best for seed
    /// 3, open loop, the fastest gait that walks in Rapier and in stiff and rigid MuJoCo.
    #[default]
    Best,
    /// The paper's Table 4 genes with the paper's feedback (phase resetting, eq. 7 with
    /// `K1` = 10). On this simulated NAO it falls at 3.1 s: Table 4 was tuned for Webots'
    /// NAO, and the search finds other genes here.
    Table4,
}

const BEST: &str = include_str!("../../../../gaits/seed-3-gait.json");

impl Preset {
    /// The gait file.
    pub fn gait(self) -> GaitFile {
        match self {
            Preset::Best => GaitFile::from_json(BEST).expect("the built-in gait file is valid"),
            Preset::Table4 => GaitFile {
                replay: Some(WalkSpec {
                    feedback: Feedback::PAPER,
                    ..WalkSpec::default()
                }),
                provenance: Some(serde_json::json!({
                    "source": "Cristiano, Puig & García (ROBOT 2013), Table 4"
                })),
                ..GaitFile::bare(CpgParams::TABLE_4)
            },
        }
    }

    /// One line on what it is and what it does here.
    pub fn about(self) -> &'static str {
        match self {
            Preset::Best => {
                "the project's best gait (gaits/seed-3-gait.json), open loop: walks in Rapier and in stiff and rigid MuJoCo"
            }
            Preset::Table4 => {
                "the paper's Table 4 with its feedback (K1 = 10): on this simulated NAO it falls at 3.1 s"
            }
        }
    }
}

impl Named for Preset {
    const WHAT: &'static str = "preset";
    fn all() -> &'static [Self] {
        &[Preset::Best, Preset::Table4]
    }
}
