//! `irlsim robot …` (filled by the robotics work).
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct RobotArgs {}

pub fn run(_args: RobotArgs) -> ExitCode {
    ExitCode::from(2)
}
