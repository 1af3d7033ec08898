//! The front-end phases the driver runs, behind one seam: parsing (irl-syntax) and
//! semantic analysis (`crate::sema`).

use irl_diagnostics::{Diagnostic, FileId};
use irl_syntax::ast;

pub use crate::sema::{CheckedProgram, SemaConfig};

pub fn parse_program(file: FileId, src: &str) -> (ast::Program, Vec<Diagnostic>) {
    irl_syntax::parse_program(file, src)
}

pub fn parse_datalist(file: FileId, src: &str) -> (ast::DataList, Vec<Diagnostic>) {
    irl_syntax::parse_datalist(file, src)
}

pub fn check(
    program: &ast::Program,
    datalist: Option<&ast::DataList>,
    config: &SemaConfig,
) -> (CheckedProgram, Vec<Diagnostic>) {
    crate::sema::check(program, datalist, config)
}
