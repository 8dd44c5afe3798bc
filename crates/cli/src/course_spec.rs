//! The obstacle ranges of `--max-height`, shared by `evolve` and `robustness`.

use anyhow::{Result, bail};
use nao_sim::CourseSpec;

/// nao-sim's default course ranges with the tallest obstacle `max_height_m`
/// (heights drawn from the default's 2 mm up to it).
pub fn with_max_height(max_height_m: f64) -> Result<CourseSpec> {
    let spec = CourseSpec::default();
    if !(max_height_m.is_finite() && max_height_m >= spec.height_range.0 && max_height_m <= 0.2) {
        bail!(
            "--max-height must be from {} m to 0.2 m, got {}",
            spec.height_range.0,
            max_height_m
        );
    }
    Ok(CourseSpec {
        height_range: (spec.height_range.0, max_height_m),
        ..spec
    })
}
