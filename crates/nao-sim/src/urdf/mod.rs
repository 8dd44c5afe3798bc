//! Reading URDF: [`RobotModel::from_str`], [`RobotModel::from_file`] and
//! [`RobotModel::from_urdf`] parse with `urdf-rs`, check every element ([`validate`]) and build
//! the [`RobotModel`].

mod parse;
mod validate;

use crate::{Error, Result, model::RobotModel};

impl RobotModel {
    /// Parses and validates URDF text.
    #[allow(clippy::should_implement_trait)] // Fallible with the crate's own error, like `from_file`.
    pub fn from_str(urdf: &str) -> Result<Self> {
        let robot = urdf_rs::read_from_string(urdf).map_err(|e| Error::UrdfSyntax {
            message: e.to_string(),
        })?;
        Self::from_urdf(&robot)
    }

    /// Reads, parses and validates a URDF file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_str(&text)
    }

    /// Validates an already parsed `urdf_rs::Robot`.
    pub fn from_urdf(robot: &urdf_rs::Robot) -> Result<Self> {
        validate::check(robot)?;
        parse::build(robot)
    }
}
