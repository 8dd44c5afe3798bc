//! What a search is: the courses each individual walks, how its walks are scored, and the GA.

use std::path::Path;

use ga::{Bounds, Ga, GaConfig};
use nao_sim::RobotModel;
use serde::{Deserialize, Serialize};

use super::{Experiment, RandomCourse, WalkSpec, invalid};
use crate::{Credit, GAMMA, KeepBy, Robust, WalkError, WalkFitness, gene_bounds};

/// A search over the CPG's genes. `{}` is the paper's: each individual scored by eq. 6 on the
/// walk's own ground, the GA's defaults.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchSpec {
    /// Courses every individual walks instead of the walk's ground (none: the walk's ground).
    pub courses: Option<Courses>,
    /// How a walk's metrics become a score.
    pub fitness: Shaping,
    /// The genetic algorithm's settings.
    pub ga: GaConfig,
}

/// `count` random courses, course `i` of seed `course.seed + i`, the same for every individual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Courses {
    /// How many.
    pub count: usize,
    /// The first course's recipe.
    pub course: RandomCourse,
}

impl Default for Courses {
    fn default() -> Self {
        Self {
            count: 1,
            course: RandomCourse::default(),
        }
    }
}

impl Courses {
    /// The most courses a search may walk.
    pub const MOST: usize = 100_000;
}

/// How each individual's walks are scored: eq. 6 and what this project adds to it. The
/// default is the paper's: eq. 6 of the nominal walk, γ = 100, a fall scoring 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Shaping {
    /// What a fall keeps of eq. 6, from 0 (the paper's: a fall scores 0) to
    /// 1: a fallen walk scores `fall_credit · (α·d/T − γ·dev)`, `d` the
    /// distance it made before falling and `T` the walk's whole duration,
    /// never below 0. Why: on obstacle courses every random gait falls at
    /// the first obstacle, and eq. 6 then gives the search nothing to climb;
    /// this credits getting further before the fall.
    pub fall_credit: f64,
    /// The swing-foot clearance a gait must reach to keep its whole score,
    /// m, 0 to 0.1 (0: no requirement, the paper's). With a target `c*`, a
    /// walk's score is multiplied by `min(1, c/c*) · min(1, n/T)`: `c` its
    /// mean swing clearance and `n` its swings (see
    /// [`WalkMetrics::swing_clearance_m`](nao_sim::WalkMetrics::swing_clearance_m)),
    /// `T` the walk's duration in s, so a gait must both lift its feet and
    /// step about once a second.
    ///
    /// Why: on flat ground the search finds gaits that slide their feet
    /// (measured: the seed-2 gait walks 0.27 m/s and lifts a foot clear of
    /// the ground once in 16 s, 5 mm up), and a 5 mm bar trips every one;
    /// obstacles alone reward nothing until a gait already steps over one.
    pub clearance_m: f64,
    /// γ of eq. 6 in this search, per m of lateral deviation, 0 to 1000
    /// ([`GAMMA`], the paper's 100, by default). Why another: on obstacle
    /// courses the obstacles turn the robot, and at γ = 100 a 0.1 m
    /// deviation costs what 0.125 m/s earns. (Measured, though, the obstacle
    /// runs at γ = 10 found gaits of 0.04–0.07 m/s, little faster than at
    /// 100: 0.04.)
    pub gamma: f64,
    /// Added to a course's score when the walk traverses it, 0 to 100: no
    /// fall, and the torso past the far edge of the last obstacle, as
    /// [`crate::robustness`] counts it (0, the paper's: nothing). Why: on
    /// short courses up to 10 mm eq. 6 ranks a slow gait that survives
    /// (0.045 m/s, 10–17% falls, but 26–41% traversed in 16 s) above a
    /// faster one that trips more; the bonus pays for getting across.
    pub traverse_bonus: f64,
    /// How many perturbed walks score each course, 1 to 50: run 0 nominal,
    /// the others each with one small push of
    /// [`crate::ensemble::perturbation`] (1, the paper's: the nominal walk
    /// alone). Why: the search finds the corners where a simulation is wrong
    /// (a shuffle only one trajectory survives), and a gait whose score
    /// survives a push of 2 mm/s is one that walks.
    pub perturbed_runs: usize,
    /// How the perturbed walks' scores of a course combine.
    pub robust: Robust,
    /// Relative uncertainty of the ground's friction, 0 to 0.5 (0: none, the paper's). With
    /// `s` > 0 each course is also walked, unpushed, at friction µ·(1 − s) and µ·(1 + s), and
    /// those scores combine with the perturbed walks'. Why: a gait that slides its feet makes a
    /// distance proportional to µ (measured: 0.67, 0.80, 0.99 m at µ 0.6, 0.8, 1, a fall at
    /// 1.25) and walks 40% shorter in MuJoCo, while stepping gaits change by ±10%; grip is the
    /// contact model's least certain number. (Measured at paper scale with the worst of the
    /// three, S = 0.25: the search then found a slower slide, not steps.)
    pub friction_spread: f64,
    /// How much of the feet's forward slip ([`WalkMetrics::forward_slip_m`]) is taken off the
    /// distance eq. 6 credits, 0 to 1 (0, the paper's: none). With `w` the velocity scored is
    /// `(d − w·max(s, 0))/T`. Why: a gait that slides its feet makes its distance from how far
    /// the contact model lets a loaded foot slip, which is what two engines (and Rapier at two
    /// step sizes) agree on least; a stepping gait hardly slips and keeps its score.
    ///
    /// [`WalkMetrics::forward_slip_m`]: nao_sim::WalkMetrics::forward_slip_m
    pub slip_penalty: f64,
    /// Which distance eq. 6 credits: the torso's (the paper's), or no more than the feet's
    /// swing advance ([`Credit::Steps`]). Why: a search that the slip penalty stops from
    /// sliding finds gaits that chatter instead, carrying their feet forward through
    /// unloadings shorter than a step (measured: 1.59 of 2.47 m), a walk MuJoCo drops (7 of 7
    /// falls with stiff contacts); a stepping gait makes its distance in its swings and keeps
    /// its score. (Measured at paper scale, seeds 0–4: every best steps, at 0.04–0.09 m/s.)
    pub credit: Credit,
    /// Pushed walks, 0 to 50, that what the search keeps must also stand (0, the paper's: the
    /// nominal walk decides). With `N` > 0 the elites and the reported best are ranked by the
    /// worst of eq. 6 over their nominal walk and pushed runs 1 to `N` of
    /// [`crate::ensemble::perturbation`] (a fall scoring 0; see [`Self::keep_by`] for the
    /// other rule), checked only for the few that
    /// could be kept; roulette selection still goes by the nominal score. Why: a strict score
    /// for every individual leaves the search no slope to climb from random genes (measured:
    /// the worst of 3 pushed walks scored nothing for 35 generations), while the nominal score
    /// alone keeps and reports gaits that fall under a push of 2 mm/s.
    #[serde(skip_serializing_if = "is_default")]
    pub keep_pushes: usize,
    /// What each of those pushed walks must do: score (the worst eq. 6 ranks what is kept,
    /// the default) or not fall ([`KeepBy::Falls`]: the nominal score ranks it). Why: eq. 6
    /// charges a pushed stepping gait's new heading as lateral deviation, so by score the
    /// kept are the gaits a push cannot turn, those that never lift a foot (measured at
    /// paper scale, seeds 0 and 4: 0.05 m/s, no swing), while a walk must only stand a push.
    /// [`KeepBy::Steps`] also asks the nominal walk and each pushed walk to step
    /// ([`crate::steps`]): kept by falls, the bests that met the numbers slid in Rapier (1–5
    /// swings in 16 s, up to 97% of their distance forward slip), and a stepping one stood
    /// still, feet down, after each push (0–1 swings, 0.17–0.23 m in 16 s).
    #[serde(skip_serializing_if = "is_default")]
    pub keep_by: KeepBy,
    /// A finer physics step, s, at which the check of [`KeepBy::Falls`] or [`KeepBy::Steps`]
    /// walks the nominal and pushed walks again (0, the default: none). Each must hold there
    /// by the same rule and go at least [`crate::MIN_FINE_SHARE`] of the nominal walk's
    /// distance at the search's step. Why: a best that MuJoCo walked 58% as far lost over half
    /// its distance in a pushed walk at half the step (0.81 of 1.71 m), one it walked 86% as
    /// far at most 11%. (Measured at paper scale on seed 4, though, the search then found a
    /// best both steps agree on and MuJoCo drops: 6 falls of 7.)
    #[serde(skip_serializing_if = "is_default")]
    pub keep_fine_dt: f64,
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

impl Default for Shaping {
    fn default() -> Self {
        Self {
            fall_credit: 0.0,
            clearance_m: 0.0,
            gamma: GAMMA,
            traverse_bonus: 0.0,
            perturbed_runs: 1,
            robust: Robust::Mean,
            friction_spread: 0.0,
            slip_penalty: 0.0,
            credit: Credit::Torso,
            keep_pushes: 0,
            keep_by: KeepBy::Score,
            keep_fine_dt: 0.0,
        }
    }
}

impl Shaping {
    fn validate(&self) -> Result<(), WalkError> {
        let in_range = |name, v: f64, lo, hi, requirement| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                invalid(name, v, requirement)
            }
        };
        in_range(
            "fall_credit",
            self.fall_credit,
            0.0,
            1.0,
            "must be from 0 to 1",
        )?;
        in_range(
            "clearance_m",
            self.clearance_m,
            0.0,
            0.1,
            "must be from 0 to 0.1 m",
        )?;
        in_range("gamma", self.gamma, 0.0, 1000.0, "must be from 0 to 1000")?;
        in_range(
            "traverse_bonus",
            self.traverse_bonus,
            0.0,
            100.0,
            "must be from 0 to 100",
        )?;
        in_range(
            "friction_spread",
            self.friction_spread,
            0.0,
            0.5,
            "must be from 0 to 0.5",
        )?;
        in_range(
            "slip_penalty",
            self.slip_penalty,
            0.0,
            1.0,
            "must be from 0 to 1",
        )?;
        if !(1..=50).contains(&self.perturbed_runs) {
            return invalid(
                "perturbed_runs",
                self.perturbed_runs as f64,
                "must be from 1 to 50",
            );
        }
        if self.keep_pushes > 50 {
            return invalid(
                "keep_pushes",
                self.keep_pushes as f64,
                "must be from 0 to 50",
            );
        }
        if self.keep_by != KeepBy::Score && self.keep_pushes == 0 {
            return Err(WalkError::Spec {
                reason: format!(
                    "keep_by `{}` needs pushed walks to check: keep_pushes is 0",
                    super::names::name_of(&self.keep_by)
                ),
            });
        }
        if !(self.keep_fine_dt.is_finite() && self.keep_fine_dt >= 0.0) {
            return invalid(
                "keep_fine_dt",
                self.keep_fine_dt,
                "must be a physics step in s, or 0 for none",
            );
        }
        if self.keep_fine_dt > 0.0 && self.keep_by == KeepBy::Score {
            return Err(WalkError::Spec {
                reason: "keep_fine_dt needs a keep rule that judges walks: keep_by `falls` or \
                         `steps`, not `score`"
                    .into(),
            });
        }
        Ok(())
    }
}

impl SearchSpec {
    /// Checks the search's own settings (the walk checks its own).
    pub fn validate(&self) -> Result<(), WalkError> {
        self.fitness.validate()?;
        if let Some(c) = &self.courses {
            if !(1..=Courses::MOST).contains(&c.count) {
                return invalid("courses count", c.count as f64, "must be from 1 to 100000");
            }
            c.course.ranges()?;
        }
        if self.ga.select_by == ga::SelectBy::Kept && self.fitness.keep_pushes == 0 {
            return Err(WalkError::Spec {
                reason: "ga select_by `kept` needs keep checks to weigh by: keep_pushes is 0"
                    .into(),
            });
        }
        self.ga.validate().map_err(|e| WalkError::Spec {
            reason: format!("ga: {e}"),
        })
    }

    /// Checks that the keep check's finer step ([`Shaping::keep_fine_dt`]) is finer than the
    /// walk's and a step the walk can take.
    pub fn check_fine_step(&self, walk: &WalkSpec) -> Result<(), WalkError> {
        let fine_dt = self.fitness.keep_fine_dt;
        if fine_dt > 0.0 {
            if fine_dt as f32 >= walk.physics.dt {
                return Err(WalkError::Spec {
                    reason: format!(
                        "keep_fine_dt {fine_dt} s is not finer than the walk's step of {} s",
                        walk.physics.dt
                    ),
                });
            }
            let mut fine = walk.clone();
            fine.physics.dt = fine_dt as f32;
            fine.validate().map_err(|e| WalkError::Spec {
                reason: format!("keep_fine_dt {fine_dt} s: {e}"),
            })?;
        }
        Ok(())
    }

    /// What each individual's fitness is when it walks `walk` on `model`.
    pub fn fitness(&self, walk: &WalkSpec, model: RobotModel) -> Result<WalkFitness, WalkError> {
        self.validate()?;
        let config = walk.config()?;
        self.check_fine_step(walk)?;
        let courses = match &self.courses {
            None => Vec::new(),
            Some(c) => (0..c.count as u64)
                .map(|i| c.course.course(i))
                .collect::<Result<_, _>>()?,
        };
        Ok(WalkFitness {
            model,
            config,
            courses,
            shaping: self.fitness,
            memo: Default::default(),
        })
    }
}

impl Experiment {
    /// The file a search's folder keeps its spec in, beside the GA's checkpoint, so that a
    /// resumed run evaluates as the run it continues.
    pub const SEARCH_FILE: &'static str = "evolve.json";

    /// The GA of this search over Table 3's genes, its checkpoints named by
    /// [`Self::problem`] of the body `urdf` (the URDF's text); an error if this is a single walk.
    pub fn ga(&self, urdf: &str) -> Result<Ga, WalkError> {
        let search = self.search.as_ref().ok_or_else(no_search)?;
        let ga_error = |e: ga::GaError| WalkError::Spec {
            reason: format!("ga: {e}"),
        };
        let bounds = Bounds::new(gene_bounds()).map_err(ga_error)?;
        Ga::new(search.ga, bounds, self.problem(urdf)).map_err(ga_error)
    }

    /// The search whose spec the folder `dir` keeps in [`Self::SEARCH_FILE`].
    pub fn read_search(dir: &Path) -> Result<Self, WalkError> {
        let path = dir.join(Self::SEARCH_FILE);
        let resume_error = |what: String| WalkError::Spec {
            reason: format!("cannot resume from {}: {what}", dir.display()),
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| resume_error(format!("no {} ({e})", path.display())))?;
        let spec = Self::from_json(&text).map_err(|e| {
            resume_error(format!(
                "{} is not a spec this nao-cpg reads: {e}",
                path.display()
            ))
        })?;
        if spec.search.is_none() {
            return Err(resume_error(format!(
                "{} describes no search",
                path.display()
            )));
        }
        Ok(spec)
    }
}

/// The error of a search asked of a single walk's spec.
fn no_search() -> WalkError {
    WalkError::Spec {
        reason: "the spec has no \"search\"".into(),
    }
}
