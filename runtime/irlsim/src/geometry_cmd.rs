//! `irlsim mass …` and `irlsim mesh …` (filled by the geometry work).
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct MassArgs {}

#[derive(clap::Args, Debug)]
pub struct MeshArgs {}

pub fn run_mass(_args: MassArgs) -> ExitCode {
    ExitCode::from(2)
}

pub fn run_mesh(_args: MeshArgs) -> ExitCode {
    ExitCode::from(2)
}
