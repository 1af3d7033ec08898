//! The diagnostic codes of the IR (E1001–E1999). Each has a page `docs/errors/CODE.md`.
//! Codes never change meaning; retired codes are not reused.

use irl_diagnostics::Code;

/// A character the IR text does not know, an unterminated string or character literal.
pub const LEX_ERROR: Code = Code("E1001");
/// The IR text does not follow the grammar of `docs/ir.md`.
pub const SYNTAX_ERROR: Code = Code("E1002");
/// A name (local, parameter, global, constant, routine, record, system variable) that is
/// not declared.
pub const UNKNOWN_NAME: Code = Code("E1003");
/// A name declared twice in one scope.
pub const DUPLICATE_NAME: Code = Code("E1004");
/// A literal that does not fit (integer overflow, bad escape), or a numbered declaration
/// out of order.
pub const BAD_LITERAL: Code = Code("E1005");
/// A handle that refers to nothing (a temporary or constant number not declared).
pub const BAD_HANDLE: Code = Code("E1010");
/// An operand whose type the operator or instruction does not accept.
pub const OPERAND_TYPE: Code = Code("E1011");
/// A result written to a place of another type.
pub const RESULT_TYPE: Code = Code("E1012");
/// A temporary read where it is not defined on every path.
pub const TEMP_UNDEFINED: Code = Code("E1013");
/// A temporary written by more than one instruction.
pub const TEMP_REASSIGNED: Code = Code("E1014");
/// A `goto` to a label that the routine does not have.
pub const GOTO_UNKNOWN_LABEL: Code = Code("E1015");
/// A `goto` that would enter a block.
pub const GOTO_ENTERS_BLOCK: Code = Code("E1016");
/// `break`, `break_if` or `continue` outside a loop.
pub const BREAK_OUTSIDE_LOOP: Code = Code("E1017");
/// A call with the wrong number of arguments.
pub const CALL_ARITY: Code = Code("E1018");
/// A call argument of the wrong type or passing mode.
pub const CALL_ARG: Code = Code("E1019");
/// A by-reference argument that is not an assignable place.
pub const REF_NOT_ASSIGNABLE: Code = Code("E1020");
/// A `return` that does not match the routine (value in a procedure, none in a function,
/// wrong type).
pub const RETURN_MISMATCH: Code = Code("E1021");
/// A function that can reach its end without returning a value.
pub const MISSING_RETURN: Code = Code("E1022");
/// `set_output` on something that is not an output signal.
pub const NOT_OUTPUT: Code = Code("E1023");
/// `read_input` on something that is not an input signal.
pub const NOT_INPUT: Code = Code("E1024");
/// A motion parameter of the wrong type.
pub const MOVE_PARAM: Code = Code("E1025");
/// A move target or via point of the wrong kind.
pub const MOVE_TARGET: Code = Code("E1026");
/// A write to a place that cannot be written (read-only system variable, signal).
pub const NOT_WRITABLE: Code = Code("E1027");
/// A signal used as an ordinary operand.
pub const SIGNAL_OPERAND: Code = Code("E1028");
/// A malformed type (empty array bounds, duplicate record fields, a signal of a type
/// other than bool/int/real).
pub const BAD_TYPE: Code = Code("E1029");
/// A constant or initial value that does not match its type.
pub const CONST_MISMATCH: Code = Code("E1030");
/// An access path that does not fit the type (unknown field, wrong index count).
pub const BAD_ACCESS: Code = Code("E1031");
/// No main routine, or more than one.
pub const MAIN_ROUTINE: Code = Code("E1032");
/// A label declared twice in one routine.
pub const DUPLICATE_LABEL: Code = Code("E1033");
/// A FOR variable that is not an int variable, or that the loop body writes.
pub const FOR_VARIABLE: Code = Code("E1034");
/// Case labels that overlap or are empty, or a selector that is not int or char.
pub const CASE_LABELS: Code = Code("E1035");
/// A system specification that contradicts itself or the module.
pub const SPEC_MISMATCH: Code = Code("E1036");
/// A condition that is not of type bool.
pub const CONDITION_TYPE: Code = Code("E1037");

/// Every code of this crate, for the documentation test.
pub const ALL: &[Code] = &[
    LEX_ERROR,
    SYNTAX_ERROR,
    UNKNOWN_NAME,
    DUPLICATE_NAME,
    BAD_LITERAL,
    BAD_HANDLE,
    OPERAND_TYPE,
    RESULT_TYPE,
    TEMP_UNDEFINED,
    TEMP_REASSIGNED,
    GOTO_UNKNOWN_LABEL,
    GOTO_ENTERS_BLOCK,
    BREAK_OUTSIDE_LOOP,
    CALL_ARITY,
    CALL_ARG,
    REF_NOT_ASSIGNABLE,
    RETURN_MISMATCH,
    MISSING_RETURN,
    NOT_OUTPUT,
    NOT_INPUT,
    MOVE_PARAM,
    MOVE_TARGET,
    NOT_WRITABLE,
    SIGNAL_OPERAND,
    BAD_TYPE,
    CONST_MISMATCH,
    BAD_ACCESS,
    MAIN_ROUTINE,
    DUPLICATE_LABEL,
    FOR_VARIABLE,
    CASE_LABELS,
    SPEC_MISMATCH,
    CONDITION_TYPE,
];
