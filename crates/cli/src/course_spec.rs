//! The obstacle ranges of `--max-height` and `--course-length`, shared by `evolve`, `walk` and
//! `robustness`.

use anyhow::{Result, bail};
use nao_sim::CourseSpec;

/// The longest course `--course-length` accepts, m (the ground is 100 m across).
const LONGEST_M: f64 = 20.0;

/// nao-sim's default course ranges with the tallest obstacle `max_height_m`
/// (heights drawn from the default's 2 mm up to it) and obstacle centres
/// drawn from the default's 0.2 m up to `length_m`.
pub fn ranges(max_height_m: f64, length_m: f64) -> Result<CourseSpec> {
    let spec = CourseSpec::default();
    if !(max_height_m.is_finite() && max_height_m >= spec.height_range.0 && max_height_m <= 0.2) {
        bail!(
            "--max-height must be from {} m to 0.2 m, got {}",
            spec.height_range.0,
            max_height_m
        );
    }
    let start = spec.x_range.0;
    if !(length_m.is_finite() && length_m > start && length_m <= LONGEST_M) {
        bail!(
            "--course-length must be more than {start} m and at most {LONGEST_M} m, got {length_m}"
        );
    }
    Ok(CourseSpec {
        height_range: (spec.height_range.0, max_height_m),
        x_range: (start, length_m),
        ..spec
    })
}

/// The default `--course-length`: nao-sim's, 2 m.
pub fn default_length() -> f64 {
    CourseSpec::default().x_range.1
}

/// The default `--max-height`: nao-sim's, 12 mm.
pub fn default_max_height() -> f64 {
    CourseSpec::default().height_range.1
}

/// The most obstacles a course may have, and courses a run may walk: more would only exhaust
/// memory (a 20 m course holds a few hundred obstacles side by side).
const MOST_OBSTACLES: usize = 1000;
const MOST_COURSES: usize = 100_000;

/// Checks `--obstacles` and `--courses`.
pub fn check_counts(obstacles: usize, courses: usize) -> Result<()> {
    if obstacles > MOST_OBSTACLES {
        bail!("--obstacles must be at most {MOST_OBSTACLES}, got {obstacles}");
    }
    if courses > MOST_COURSES {
        bail!("--courses must be at most {MOST_COURSES}, got {courses}");
    }
    Ok(())
}
