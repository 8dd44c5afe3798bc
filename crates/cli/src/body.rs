//! The robot model chosen on the command line.

use anyhow::{Context, Result};
use nao_sim::RobotModel;

use crate::args::BodyArgs;

/// The URDF given by `--urdf`, or the built-in NAO.
pub fn model(args: &BodyArgs) -> Result<RobotModel> {
    model_and_urdf(args).map(|(model, _)| model)
}

/// The body of [`model`] and the text of its `--urdf` file (`None`: the built-in NAO), the
/// file read once: the text is what a worker on another machine builds the same body from.
pub fn model_and_urdf(args: &BodyArgs) -> Result<(RobotModel, Option<String>)> {
    match &args.urdf {
        Some(path) => {
            let context = || format!("cannot load the robot model {}", path.display());
            let text = std::fs::read_to_string(path).with_context(context)?;
            let model = RobotModel::from_str(&text).with_context(context)?;
            Ok((model, Some(text)))
        }
        None => Ok((
            nao_sim::nao::model().context("the built-in NAO model is invalid")?,
            None,
        )),
    }
}
