//! The stable diagnostic codes of the syntax crate (E0001–E0099, W0001–W0099).
//!
//! Every code has a page `docs/errors/CODE.md` with an example that raises it; the test
//! `tests/error_pages.rs` checks both directions. Codes are never reused.

use irl_diagnostics::Code;

/// An invalid character (or a run of them) that starts no token.
pub const E0001: Code = Code("E0001");
/// A `{` or `(*` comment that is never closed.
pub const E0002: Code = Code("E0002");
/// A string literal not closed on its line.
pub const E0003: Code = Code("E0003");
/// A malformed character literal (not exactly one character between `'`).
pub const E0004: Code = Code("E0004");
/// An integer literal that does not fit in 64 bits.
pub const E0005: Code = Code("E0005");
/// A real literal that overflows to infinity.
pub const E0006: Code = Code("E0006");
/// An unexpected token: the parser expected something else.
pub const E0010: Code = Code("E0010");
/// The file ended in the middle of a construct.
pub const E0011: Code = Code("E0011");
/// Text after the end of the program or data list.
pub const E0012: Code = Code("E0012");
/// A declaration outside a section that can hold it (a group outside `VAR`/`CONST`, a
/// type definition outside `TYPE`).
pub const E0013: Code = Code("E0013");
/// An identifier other than `INC` between `MOVE` and the motion kind.
pub const E0014: Code = Code("E0014");
/// A `CASE` label of a character with a `-` sign.
pub const E0015: Code = Code("E0015");
/// An expression nested more than 1000 levels deep.
pub const E0016: Code = Code("E0016");
/// More than `MAX_BLOCK_DEPTH` blocks open at once.
pub const E0017: Code = Code("E0017");
/// `: =` written with spaces or tabs between `:` and `=` (read as `:=`).
pub const W0001: Code = Code("W0001");

/// Every code this crate defines, for the documentation test.
pub const ALL: &[Code] = &[
    E0001, E0002, E0003, E0004, E0005, E0006, E0010, E0011, E0012, E0013, E0014, E0015, E0016,
    E0017, W0001,
];
