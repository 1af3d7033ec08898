//! The stable diagnostic codes of semantic analysis (E0100–E0499, W0100–W0499).
//!
//! A code never changes meaning once released; retired codes are not reused. Every code
//! here has a page `docs/errors/CODE.md` (a test checks it).

use irl_diagnostics::Code;

// Names and scopes
pub const UNDECLARED: Code = Code("E0100");
pub const DUPLICATE: Code = Code("E0101");
pub const NOT_A_TYPE: Code = Code("E0102");
pub const NOT_A_VALUE: Code = Code("E0103");
// Types
pub const MISMATCH: Code = Code("E0104");
pub const ASSIGN_CONST: Code = Code("E0105");
pub const ASSIGN_READ_ONLY: Code = Code("E0106");
pub const WRITE_INPUT: Code = Code("E0107");
pub const SIGNAL_TYPE: Code = Code("E0108");
pub const SIGNAL_PORT: Code = Code("E0109");
pub const PORT_TAKEN: Code = Code("E0110");
pub const NOT_CONSTANT: Code = Code("E0111");
pub const BAD_BOUNDS: Code = Code("E0112");
pub const OPERATOR: Code = Code("E0113");
pub const NO_FIELD: Code = Code("E0114");
pub const NOT_RECORD: Code = Code("E0115");
pub const INDEXING: Code = Code("E0116");
pub const ARITY: Code = Code("E0118");
pub const VAR_ARGUMENT: Code = Code("E0120");
pub const MISSING_RETURN: Code = Code("E0121");
pub const RETURN_VALUE: Code = Code("E0122");
pub const PROCEDURE_IN_EXPR: Code = Code("E0123");
pub const NOT_CALLABLE: Code = Code("E0124");
pub const CASE_SELECTOR: Code = Code("E0125");
pub const CASE_OVERLAP: Code = Code("E0126");
pub const UNDEFINED_LABEL: Code = Code("E0127");
pub const DUPLICATE_LABEL: Code = Code("E0128");
pub const GOTO_INTO_BLOCK: Code = Code("E0129");
pub const JOINT_NOT_PTP: Code = Code("E0130");
pub const MOTION_TARGET: Code = Code("E0131");
pub const UNKNOWN_MOTION_PARAM: Code = Code("E0132");
pub const DUPLICATE_MOTION_PARAM: Code = Code("E0133");
pub const MOTION_PARAM_RANGE: Code = Code("E0134");
pub const OPEN_MODE: Code = Code("E0137");
pub const AGGREGATE: Code = Code("E0141");
pub const CONST_EVAL: Code = Code("E0143");
pub const NOT_ASSIGNABLE: Code = Code("E0146");
pub const FOR_VARIABLE: Code = Code("E0147");
pub const NESTED_ROUTINE: Code = Code("E0148");
// Warnings
pub const UNUSED: Code = Code("W0101");
pub const UNREACHABLE: Code = Code("W0102");
pub const READ_BEFORE_ASSIGN: Code = Code("W0103");
pub const DISCARDED_RESULT: Code = Code("W0104");

/// Every code defined here (for the documentation test).
pub const ALL: &[Code] = &[
    UNDECLARED,
    DUPLICATE,
    NOT_A_TYPE,
    NOT_A_VALUE,
    MISMATCH,
    ASSIGN_CONST,
    ASSIGN_READ_ONLY,
    WRITE_INPUT,
    SIGNAL_TYPE,
    SIGNAL_PORT,
    PORT_TAKEN,
    NOT_CONSTANT,
    BAD_BOUNDS,
    OPERATOR,
    NO_FIELD,
    NOT_RECORD,
    INDEXING,
    ARITY,
    VAR_ARGUMENT,
    MISSING_RETURN,
    RETURN_VALUE,
    PROCEDURE_IN_EXPR,
    NOT_CALLABLE,
    CASE_SELECTOR,
    CASE_OVERLAP,
    UNDEFINED_LABEL,
    DUPLICATE_LABEL,
    GOTO_INTO_BLOCK,
    JOINT_NOT_PTP,
    MOTION_TARGET,
    UNKNOWN_MOTION_PARAM,
    DUPLICATE_MOTION_PARAM,
    MOTION_PARAM_RANGE,
    OPEN_MODE,
    AGGREGATE,
    CONST_EVAL,
    NOT_ASSIGNABLE,
    FOR_VARIABLE,
    NESTED_ROUTINE,
    UNUSED,
    UNREACHABLE,
    READ_BEFORE_ASSIGN,
    DISCARDED_RESULT,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_well_formed_and_in_range() {
        let mut seen = std::collections::HashSet::new();
        for c in ALL {
            assert!(Code::is_well_formed(c.as_str()), "{c}");
            let n: u32 = c.as_str()[1..].parse().unwrap_or(0);
            assert!((100..=499).contains(&n), "{c} outside E0100–E0499");
            assert!(seen.insert(*c), "{c} twice");
        }
    }
}
