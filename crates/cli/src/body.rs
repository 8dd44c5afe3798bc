//! The robot model chosen on the command line.

use anyhow::{Context, Result};
use nao_sim::RobotModel;

use crate::args::BodyArgs;

/// The URDF given by `--urdf`, or the built-in NAO.
pub fn model(args: &BodyArgs) -> Result<RobotModel> {
    match &args.urdf {
        Some(path) => RobotModel::from_file(path)
            .with_context(|| format!("cannot load the robot model {}", path.display())),
        None => nao_sim::nao::model().context("the built-in NAO model is invalid"),
    }
}
