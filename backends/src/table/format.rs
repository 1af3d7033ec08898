//! The serde types of a translation table: strict (`deny_unknown_fields` everywhere) and
//! spanned where a value can be wrong, so a diagnostic points into the TOML file.
//! `docs/tables.md` describes each section.

use serde::Deserialize;
use toml::Spanned;

/// A whole table file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableFile {
    pub target: TargetSection,
    pub names: NamesSection,
    pub literals: LiteralsSection,
    pub types: TypesSection,
    pub operators: OperatorsSection,
    #[serde(default)]
    pub intrinsics: IntrinsicsSection,
    pub statements: StatementsSection,
    pub io: IoSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSection {
    pub name: Spanned<String>,
    pub description: String,
    /// Extension of the emitted file, without the dot.
    pub extension: Spanned<String>,
    /// One indentation level.
    pub indent: Spanned<String>,
    /// Comment template, placeholder `text`.
    pub comment: Spanned<String>,
    /// Named Rust hooks the table switches on (`c_ioci`).
    #[serde(default)]
    pub hooks: Vec<Spanned<String>>,
}

/// How identifiers are cased in the output.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum NameCase {
    Keep,
    Lower,
    Upper,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamesSection {
    pub max_length: Spanned<i64>,
    pub case: NameCase,
    /// Words no emitted name may be (compared after casing, case-insensitively when
    /// `case_insensitive`).
    #[serde(default)]
    pub reserved: Vec<String>,
    /// Prefixes no emitted name may start with (the runtime's own names).
    #[serde(default)]
    pub reserved_prefixes: Vec<String>,
    #[serde(default)]
    pub case_insensitive: bool,
    /// Name of an anonymous constant, placeholder `index`.
    pub anonymous_constant: Spanned<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiteralsSection {
    #[serde(rename = "true")]
    pub true_: Spanned<String>,
    #[serde(rename = "false")]
    pub false_: Spanned<String>,
}

/// The target's spelling of each IR type it supports. A missing entry makes values of
/// that type unsupported (E2021 at the use).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TypesSection {
    pub bool: Spanned<String>,
    pub int: Spanned<String>,
    pub real: Spanned<String>,
    pub char: Option<Spanned<String>>,
    pub string: Option<Spanned<String>>,
    pub position: Option<Spanned<String>>,
    pub orientation: Option<Spanned<String>>,
    pub pose: Option<Spanned<String>>,
    pub main_joint: Option<Spanned<String>>,
    pub add_joint: Option<Spanned<String>>,
    pub joint: Option<Spanned<String>>,
    pub robtarget: Option<Spanned<String>>,
    pub bounds: Option<Spanned<String>>,
}

/// An operator: its template and the precedence of the expression it makes (higher binds
/// tighter). Binary operators are left-associative: the left operand is parenthesised
/// below `prec`, the right one at or below it. `operand_prec` overrides the precedence an
/// operand needs (0 for function-call forms, whose operands never need parentheses).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operator {
    pub template: Spanned<String>,
    pub prec: Spanned<i64>,
    pub operand_prec: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatorsSection {
    pub neg_i: Operator,
    pub neg_r: Operator,
    pub not: Operator,
    pub add_i: Operator,
    pub sub_i: Operator,
    pub mul_i: Operator,
    pub div_i: Operator,
    pub mod_i: Operator,
    pub add_r: Operator,
    pub sub_r: Operator,
    pub mul_r: Operator,
    pub div_r: Operator,
    pub eq: Operator,
    pub ne: Operator,
    pub lt: Operator,
    pub le: Operator,
    pub gt: Operator,
    pub ge: Operator,
    pub and: Operator,
    pub or: Operator,
    pub xor: Operator,
    pub itor: Operator,
    /// Field access, placeholders `base` and `field`.
    pub field: Operator,
    /// Array element, placeholders `base` and `index` (already zero-based).
    pub index: Operator,
    /// Call in an expression, placeholders `name` and `args`.
    pub call: Operator,
    /// Dereference of a by-reference parameter, placeholder `arg`.
    pub deref: Operator,
}

/// Scalar intrinsics, placeholders `0`, `1` (angles in degrees, as in the IR). A missing
/// entry makes the intrinsic unsupported on the target (E2020 at the use).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntrinsicsSection {
    pub sin: Option<Operator>,
    pub cos: Option<Operator>,
    pub tan: Option<Operator>,
    pub asin: Option<Operator>,
    pub acos: Option<Operator>,
    pub atan2: Option<Operator>,
    pub sqrt: Option<Operator>,
    pub abs_i: Option<Operator>,
    pub abs_r: Option<Operator>,
    pub exp: Option<Operator>,
    pub ln: Option<Operator>,
    pub round: Option<Operator>,
    pub trunc: Option<Operator>,
    pub chr: Option<Operator>,
    pub ord: Option<Operator>,
}

/// Statement templates (placeholders in `docs/tables.md`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatementsSection {
    pub assign: Spanned<String>,
    pub call: Spanned<String>,
    pub if_begin: Spanned<String>,
    pub else_begin: Spanned<String>,
    pub else_if_begin: Spanned<String>,
    pub block_end: Spanned<String>,
    pub loop_begin: Spanned<String>,
    pub break_if: Spanned<String>,
    #[serde(rename = "break")]
    pub break_: Spanned<String>,
    #[serde(rename = "continue")]
    pub continue_: Spanned<String>,
    pub for_up: Spanned<String>,
    pub for_down: Spanned<String>,
    /// A counted loop whose step's sign is known only at run time.
    pub for_any: Spanned<String>,
    pub case_single: Spanned<String>,
    pub case_range: Spanned<String>,
    pub case_join: Spanned<String>,
    pub label: Spanned<String>,
    pub goto: Spanned<String>,
    #[serde(rename = "return")]
    pub return_: Spanned<String>,
    pub return_value: Spanned<String>,
    pub halt: Spanned<String>,
    pub pause: Spanned<String>,
    pub wait_time: Spanned<String>,
    pub wait_until_begin: Spanned<String>,
    pub wait_until_end: Spanned<String>,
}

/// I/O templates: reads are expressions, the rest statements.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IoSection {
    pub read_input_bool: Spanned<String>,
    pub read_input_int: Spanned<String>,
    pub read_input_real: Spanned<String>,
    pub set_output_bool: Spanned<String>,
    pub set_output_int: Spanned<String>,
    pub set_output_real: Spanned<String>,
    pub write_string: Spanned<String>,
    pub write_int: Spanned<String>,
    pub write_real: Spanned<String>,
    pub write_bool: Spanned<String>,
    pub write_char: Spanned<String>,
    pub write_newline: Spanned<String>,
}
