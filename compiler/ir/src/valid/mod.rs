//! The validator: [`validate`] checks a [`Module`] and returns a [`ValidModule`], the
//! only input back-ends and the VM accept. What it guarantees is listed in `docs/ir.md`
//! ("Invariants"); in short: every handle resolves, every operand has the type its
//! instruction asks for, temporaries are written once and read only where defined on
//! every path, gotos stay in their routine and never enter a block, loop exits are inside
//! loops, calls and returns match their routines, I/O goes to signals of the right
//! direction, and the specification agrees with the module.

mod body;
mod decls;
#[cfg(test)]
mod tests;

use crate::arena::Handle;
use crate::module::{Module, Routine};
use irl_diagnostics::Diagnostic;

/// Facts the validator computed that back-ends use.
#[derive(Clone, Debug, PartialEq)]
pub struct RoutineInfo {
    /// How many instructions read each temporary (index = temporary index). A temporary
    /// read once can be folded back into an expression by a text back-end.
    pub temp_uses: Vec<u32>,
    /// The routines this routine calls, in first-call order.
    pub calls: Vec<Handle<Routine>>,
    /// True when the routine contains a `move`.
    pub moves: bool,
    /// True when the routine contains a `label` (back-ends without goto need it).
    pub labels: bool,
}

/// Per-routine information, indexed like `Module::routines`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleInfo {
    routines: Vec<RoutineInfo>,
}

impl ModuleInfo {
    pub fn routine(&self, h: Handle<Routine>) -> Option<&RoutineInfo> {
        self.routines.get(h.index())
    }
}

/// A module that passed [`validate`]. It can only be built by the validator, and it
/// borrows the module, so the module cannot change after validation.
#[derive(Clone, Copy, Debug)]
pub struct ValidModule<'m> {
    module: &'m Module,
    info: &'m ModuleInfo,
}

/// Owner of the info a [`ValidModule`] borrows.
#[derive(Debug)]
pub struct Validated<'m> {
    module: &'m Module,
    info: ModuleInfo,
}

impl<'m> Validated<'m> {
    /// The validated module with its info.
    pub fn get(&self) -> ValidModule<'_> {
        ValidModule {
            module: self.module,
            info: &self.info,
        }
    }

    pub fn module(&self) -> &'m Module {
        self.module
    }

    pub fn info(&self) -> &ModuleInfo {
        &self.info
    }
}

impl<'m> ValidModule<'m> {
    pub fn module(&self) -> &'m Module {
        self.module
    }

    pub fn info(&self) -> &'m ModuleInfo {
        self.info
    }
}

/// Check `module`. On success the result hands out [`ValidModule`]s; on failure every
/// problem found is returned (errors of one instruction do not hide errors of others).
pub fn validate(module: &Module) -> Result<Validated<'_>, Vec<Diagnostic>> {
    let mut diags = Vec::new();
    decls::check_module(module, &mut diags);
    let mut routines = Vec::new();
    for (h, r) in module.routines.iter() {
        routines.push(body::check_routine(module, h, r, &mut diags));
    }
    if diags.is_empty() {
        Ok(Validated {
            module,
            info: ModuleInfo { routines },
        })
    } else {
        Err(diags)
    }
}
