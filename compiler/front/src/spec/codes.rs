//! Diagnostic codes of system specification files (range E3001–E3099).
//!
//! Codes are stable: a code never changes meaning and is never reused. Every code here has
//! a page `docs/errors/CODE.md` whose example raises it (tested in `irl-tests`).

use irl_diagnostics::Code;

/// The file is not valid TOML.
pub const TOML_SYNTAX: Code = Code("E3001");
/// A key the format does not know.
pub const UNKNOWN_KEY: Code = Code("E3002");
/// A value of the wrong TOML type (a string where a number is expected …).
pub const WRONG_TYPE: Code = Code("E3003");
/// A required key is missing.
pub const MISSING_KEY: Code = Code("E3004");
/// A joint's lower limit is above its upper limit.
pub const LIMITS_REVERSED: Code = Code("E3005");
/// The `[joints]` table does not match the axis counts (missing, extra or misnamed axis).
pub const AXIS_COUNT_MISMATCH: Code = Code("E3006");
/// An axis count outside the supported range.
pub const AXIS_COUNT_RANGE: Code = Code("E3007");
/// Two signals of one direction on the same port.
pub const DUPLICATE_PORT: Code = Code("E3008");
/// A port number below 1 or above the supported maximum.
pub const PORT_RANGE: Code = Code("E3009");
/// A robot name that is neither a library name nor a robot file path.
pub const ROBOT_NAME_SYNTAX: Code = Code("E3010");
/// A numeric value outside its allowed range (negative speed, percent above 100 …).
pub const VALUE_RANGE: Code = Code("E3011");
/// A controller signal name that no target controller accepts.
pub const SIGNAL_NAME_SYNTAX: Code = Code("E3012");
/// The same controller signal name used for two ports of one direction.
pub const DUPLICATE_SIGNAL: Code = Code("E3013");
/// A string value outside its fixed set (an unknown signal kind …).
pub const UNKNOWN_VARIANT: Code = Code("E3014");

/// Every code this module defines, for the documentation tests.
pub const ALL: &[Code] = &[
    TOML_SYNTAX,
    UNKNOWN_KEY,
    WRONG_TYPE,
    MISSING_KEY,
    LIMITS_REVERSED,
    AXIS_COUNT_MISMATCH,
    AXIS_COUNT_RANGE,
    DUPLICATE_PORT,
    PORT_RANGE,
    ROBOT_NAME_SYNTAX,
    VALUE_RANGE,
    SIGNAL_NAME_SYNTAX,
    DUPLICATE_SIGNAL,
    UNKNOWN_VARIANT,
];
