//! Diagnostic codes of the driver: file-level problems (range E0500–E0599, W0500–W0599).
//!
//! Stable codes: never renumbered, never reused. Each has a page `docs/errors/CODE.md`.

use irl_diagnostics::Code;

/// A file is not valid UTF-8.
pub const INVALID_UTF8: Code = Code("E0501");
/// A file contains a NUL byte.
pub const NUL_BYTE: Code = Code("E0502");
/// A file contains control characters: it is binary, not text.
pub const BINARY_CONTENT: Code = Code("E0503");
/// A signal's port has no entry in a specification's I/O map of that direction.
pub const UNMAPPED_PORT: Code = Code("W0501");
/// A signal's IRL type does not match the kind the I/O map gives its port.
pub const SIGNAL_KIND_MISMATCH: Code = Code("E0504");

/// Every code this module defines, for the documentation tests.
pub const ALL: &[Code] = &[
    INVALID_UTF8,
    NUL_BYTE,
    BINARY_CONTENT,
    UNMAPPED_PORT,
    SIGNAL_KIND_MISMATCH,
];
