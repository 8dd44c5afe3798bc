//! The ground and the obstacles laid on it.
//!
//! The ground is the plane z = 0. Obstacles are fixed prisms lying across the walking direction
//! (+x), each described by the shape of its cross-section in the x-z plane, its position along x
//! (and optionally y), its height and width along x, and its length along y. A course is read
//! from JSON:
//!
//! ```json
//! { "obstacles": [
//!     { "shape": "rectangular", "x": 0.30, "height": 0.008, "width": 0.03, "length": 1.0 },
//!     { "shape": "round",       "x": 0.60, "height": 0.010 },
//!     { "shape": "triangular",  "x": 0.90, "height": 0.006, "width": 0.04, "y": 0.05 }
//! ] }
//! ```
//!
//! or generated from a seed by [`ObstacleCourse::random`].

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// The cross-section of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObstacleShape {
    /// A cylinder of diameter `height` lying on the ground (`width` is ignored).
    Round,
    /// A prism of isosceles-triangle section: base `width` on the ground, apex `height` up.
    Triangular,
    /// A box `width` (along x) by `height`.
    Rectangular,
}

fn default_length() -> f64 {
    1.0
}

/// One obstacle. Sizes in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// The cross-section.
    pub shape: ObstacleShape,
    /// Centre along the walking direction, m (the robot starts at x = 0).
    pub x: f64,
    /// Centre across the walking direction, m (default 0).
    #[serde(default)]
    pub y: f64,
    /// Height above the ground, m.
    pub height: f64,
    /// Width along x, m (default: equal to the height; ignored for round obstacles).
    #[serde(default)]
    pub width: Option<f64>,
    /// Length along y, m (default 1).
    #[serde(default = "default_length")]
    pub length: f64,
}

impl Obstacle {
    /// The width along x actually used: the diameter for a round obstacle.
    pub fn effective_width(&self) -> f64 {
        match self.shape {
            ObstacleShape::Round => self.height,
            _ => self.width.unwrap_or(self.height),
        }
    }
}

/// A set of obstacles on flat ground.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleCourse {
    /// The obstacles, in any order.
    pub obstacles: Vec<Obstacle>,
}

/// The ranges a random course is drawn from (uniformly). Defaults: obstacles from 0.2 m to
/// 2.0 m ahead, 2 mm to 12 mm high, 10 mm to 40 mm wide, 1 m long, centred on the walking line,
/// round, triangular and rectangular equally likely.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CourseSpec {
    /// Range of obstacle centres along x, m.
    pub x_range: (f64, f64),
    /// Range of heights, m.
    pub height_range: (f64, f64),
    /// Range of widths along x, m (triangular and rectangular obstacles).
    pub width_range: (f64, f64),
    /// Length along y of every obstacle, m.
    pub length: f64,
}

impl Default for CourseSpec {
    fn default() -> Self {
        CourseSpec {
            x_range: (0.2, 2.0),
            height_range: (0.002, 0.012),
            width_range: (0.01, 0.04),
            length: 1.0,
        }
    }
}

impl ObstacleCourse {
    /// Flat ground, no obstacle.
    pub fn flat() -> Self {
        Self::default()
    }

    /// Parses and validates a JSON course (see the module documentation).
    pub fn from_json(text: &str) -> Result<Self> {
        let course: Self = serde_json::from_str(text).map_err(|e| Error::TerrainSyntax {
            message: e.to_string(),
        })?;
        course.validate()?;
        Ok(course)
    }

    /// Reads, parses and validates a JSON course file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_json(&text)
    }

    /// The course as pretty-printed JSON (readable back by [`Self::from_json`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every size is positive and every position finite.
    pub fn validate(&self) -> Result<()> {
        for (index, o) in self.obstacles.iter().enumerate() {
            let positive = [
                ("height", o.height),
                ("length", o.length),
                ("width", o.width.unwrap_or(o.height)),
            ];
            for (field, value) in positive {
                if !(value.is_finite() && value > 0.0) {
                    return Err(Error::BadObstacle {
                        index,
                        field,
                        value,
                    });
                }
            }
            for (field, value) in [("x", o.x), ("y", o.y)] {
                if !value.is_finite() {
                    return Err(Error::BadObstacle {
                        index,
                        field,
                        value,
                    });
                }
            }
        }
        Ok(())
    }

    /// `n` obstacles drawn from `spec` with a ChaCha8 generator seeded by `seed`, sorted by x:
    /// the same seed always gives the same course.
    pub fn random(seed: u64, n: usize, spec: &CourseSpec) -> Self {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut draw = |(lo, hi): (f64, f64)| {
            if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            }
        };
        let mut obstacles: Vec<Obstacle> = (0..n)
            .map(|_| {
                let shape = match draw((0.0, 3.0)) as u32 {
                    0 => ObstacleShape::Round,
                    1 => ObstacleShape::Triangular,
                    _ => ObstacleShape::Rectangular,
                };
                let x = draw(spec.x_range);
                let height = draw(spec.height_range);
                let width = draw(spec.width_range);
                Obstacle {
                    shape,
                    x,
                    y: 0.0,
                    height,
                    width: (shape != ObstacleShape::Round).then_some(width),
                    length: spec.length,
                }
            })
            .collect();
        obstacles.sort_by(|a, b| a.x.total_cmp(&b.x));
        ObstacleCourse { obstacles }
    }
}
