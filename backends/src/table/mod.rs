//! Loading a translation table: TOML → strict serde types ([`format`]) → a checked
//! [`Table`] whose templates are parsed and whose placeholders are known to exist.
//!
//! Invariant: a [`Table`] exists only after every template parsed and named only the
//! placeholders of its entry, every precedence is in 0..=100, the name length limit is
//! at least 8, and every hook is known. Emission therefore never fails because of the
//! table; what it can still report is what the target cannot express (E2020/E2021).

pub mod format;

use crate::codes;
use crate::template::Template;
use format::{NameCase, Operator, TableFile};
use irl_diagnostics::{Diagnostic, FileId, Span};
use std::collections::HashMap;
use toml::Spanned;

/// The hooks a table may switch on (named Rust code for stateful target quirks).
pub const KNOWN_HOOKS: [&str; 1] = ["c_ioci"];

/// A checked template with its precedences (statements have prec 0).
#[derive(Clone, Debug)]
pub struct Entry {
    pub template: Template,
    pub prec: u8,
    pub operand_prec: Option<u8>,
}

/// A loaded, checked table.
#[derive(Debug)]
pub struct Table {
    pub name: String,
    pub description: String,
    pub extension: String,
    pub indent: String,
    pub hooks: Vec<String>,
    pub max_name_length: usize,
    pub case: NameCase,
    pub case_insensitive: bool,
    pub reserved: Vec<String>,
    pub reserved_prefixes: Vec<String>,
    pub true_lit: String,
    pub false_lit: String,
    types: HashMap<&'static str, String>,
    entries: HashMap<&'static str, Entry>,
}

impl Table {
    /// The entry `key` (`"statements.assign"`, `"operators.add_i"`, `"intrinsics.sin"`),
    /// or None when the table leaves an optional entry out.
    pub fn entry(&self, key: &str) -> Option<&Entry> {
        self.entries.get(key)
    }

    /// Expand a required entry. Required keys exist by the load-time check; a missing one
    /// (a bug in the engine asking for an unknown key) expands to the empty string.
    pub fn fill(&self, key: &str, values: &[(&str, &str)]) -> String {
        self.entries
            .get(key)
            .map(|e| e.template.fill(values))
            .unwrap_or_default()
    }

    /// The target's spelling of a builtin type (`"real"`, `"pose"`), if it has one.
    pub fn type_name(&self, key: &str) -> Option<&str> {
        self.types.get(key).map(String::as_str)
    }

    pub fn has_hook(&self, hook: &str) -> bool {
        self.hooks.iter().any(|h| h == hook)
    }
}

/// The built-in `c` table's text.
pub const C_TABLE: &str = include_str!("../../tables/c.toml");

/// Load a built-in table by target name.
pub fn builtin(name: &str) -> Option<&'static str> {
    match name {
        "c" => Some(C_TABLE),
        _ => None,
    }
}

/// Parse and check a table. `file` is the table's id in the caller's `SourceMap`, so every
/// diagnostic is labelled inside the TOML text.
pub fn load(file: FileId, text: &str) -> Result<Table, Vec<Diagnostic>> {
    let raw: TableFile = toml::from_str(text).map_err(|e| vec![toml_error(file, text, &e)])?;
    let mut ck = Checker {
        file,
        text,
        diags: Vec::new(),
        entries: HashMap::new(),
    };
    let t = &raw.target;
    if t.extension.get_ref().is_empty()
        || !t
            .extension
            .get_ref()
            .chars()
            .all(|c| c.is_ascii_alphanumeric())
    {
        ck.bad_value(
            &t.extension,
            "the extension must be letters and digits, without a dot",
        );
    }
    ck.template("target.comment", &t.comment, &["text"]);
    let mut hooks = Vec::new();
    for h in &t.hooks {
        if KNOWN_HOOKS.contains(&h.get_ref().as_str()) {
            hooks.push(h.get_ref().clone());
        } else {
            let d = Diagnostic::error(
                codes::UNKNOWN_HOOK,
                format!("unknown hook `{}`", h.get_ref()),
            )
            .with_primary(ck.span(h.span()), "no hook has this name")
            .with_help(format!("known hooks: {}", KNOWN_HOOKS.join(", ")));
            ck.diags.push(d);
        }
    }
    let n = &raw.names;
    let max_len = *n.max_length.get_ref();
    if !(8..=4096).contains(&max_len) {
        ck.bad_value(
            &n.max_length,
            "the maximum name length must be between 8 and 4096",
        );
    }
    ck.template(
        "names.anonymous_constant",
        &n.anonymous_constant,
        &["index"],
    );

    let o = &raw.operators;
    let un = ["arg"];
    let bin = ["lhs", "rhs"];
    for (key, op, holes) in [
        ("operators.neg_i", &o.neg_i, &un[..]),
        ("operators.neg_r", &o.neg_r, &un),
        ("operators.not", &o.not, &un),
        ("operators.itor", &o.itor, &un),
        ("operators.deref", &o.deref, &un),
        ("operators.add_i", &o.add_i, &bin),
        ("operators.sub_i", &o.sub_i, &bin),
        ("operators.mul_i", &o.mul_i, &bin),
        ("operators.div_i", &o.div_i, &bin),
        ("operators.mod_i", &o.mod_i, &bin),
        ("operators.add_r", &o.add_r, &bin),
        ("operators.sub_r", &o.sub_r, &bin),
        ("operators.mul_r", &o.mul_r, &bin),
        ("operators.div_r", &o.div_r, &bin),
        ("operators.eq", &o.eq, &bin),
        ("operators.ne", &o.ne, &bin),
        ("operators.lt", &o.lt, &bin),
        ("operators.le", &o.le, &bin),
        ("operators.gt", &o.gt, &bin),
        ("operators.ge", &o.ge, &bin),
        ("operators.and", &o.and, &bin),
        ("operators.or", &o.or, &bin),
        ("operators.xor", &o.xor, &bin),
        ("operators.field", &o.field, &["base", "field"]),
        ("operators.index", &o.index, &["base", "index"]),
        ("operators.call", &o.call, &["name", "args"]),
    ] {
        ck.operator(key, op, holes);
    }
    let i = &raw.intrinsics;
    let one = ["0"];
    let two = ["0", "1"];
    for (key, op, holes) in [
        ("intrinsics.sin", &i.sin, &one[..]),
        ("intrinsics.cos", &i.cos, &one),
        ("intrinsics.tan", &i.tan, &one),
        ("intrinsics.asin", &i.asin, &one),
        ("intrinsics.acos", &i.acos, &one),
        ("intrinsics.atan2", &i.atan2, &two),
        ("intrinsics.sqrt", &i.sqrt, &one),
        ("intrinsics.abs_i", &i.abs_i, &one),
        ("intrinsics.abs_r", &i.abs_r, &one),
        ("intrinsics.exp", &i.exp, &one),
        ("intrinsics.ln", &i.ln, &one),
        ("intrinsics.round", &i.round, &one),
        ("intrinsics.trunc", &i.trunc, &one),
        ("intrinsics.chr", &i.chr, &one),
        ("intrinsics.ord", &i.ord, &one),
    ] {
        if let Some(op) = op {
            ck.operator(key, op, holes);
        }
    }
    let s = &raw.statements;
    let none: [&str; 0] = [];
    let fors = ["var", "from", "to", "step"];
    for (key, tpl, holes) in [
        ("statements.assign", &s.assign, &["dst", "value"][..]),
        ("statements.call", &s.call, &["name", "args"]),
        ("statements.if_begin", &s.if_begin, &["cond"]),
        ("statements.else_begin", &s.else_begin, &none),
        ("statements.else_if_begin", &s.else_if_begin, &["cond"]),
        ("statements.block_end", &s.block_end, &none),
        ("statements.loop_begin", &s.loop_begin, &none),
        ("statements.break_if", &s.break_if, &["cond"]),
        ("statements.break", &s.break_, &none),
        ("statements.continue", &s.continue_, &none),
        ("statements.for_up", &s.for_up, &fors),
        ("statements.for_down", &s.for_down, &fors),
        ("statements.for_any", &s.for_any, &fors),
        (
            "statements.case_single",
            &s.case_single,
            &["selector", "value"],
        ),
        (
            "statements.case_range",
            &s.case_range,
            &["selector", "lo", "hi"],
        ),
        ("statements.case_join", &s.case_join, &none),
        ("statements.label", &s.label, &["name"]),
        ("statements.goto", &s.goto, &["name"]),
        ("statements.return", &s.return_, &none),
        ("statements.return_value", &s.return_value, &["value"]),
        ("statements.halt", &s.halt, &none),
        ("statements.pause", &s.pause, &none),
        ("statements.wait_time", &s.wait_time, &["seconds"]),
        ("statements.wait_until_begin", &s.wait_until_begin, &none),
        ("statements.wait_until_end", &s.wait_until_end, &["cond"]),
    ] {
        ck.template(key, tpl, holes);
    }
    let io = &raw.io;
    let read = ["port", "name"];
    let set = ["port", "name", "value"];
    for (key, tpl, holes) in [
        ("io.read_input_bool", &io.read_input_bool, &read[..]),
        ("io.read_input_int", &io.read_input_int, &read),
        ("io.read_input_real", &io.read_input_real, &read),
        ("io.set_output_bool", &io.set_output_bool, &set),
        ("io.set_output_int", &io.set_output_int, &set),
        ("io.set_output_real", &io.set_output_real, &set),
        ("io.write_string", &io.write_string, &["value"]),
        ("io.write_int", &io.write_int, &["value"]),
        ("io.write_real", &io.write_real, &["value"]),
        ("io.write_bool", &io.write_bool, &["value"]),
        ("io.write_char", &io.write_char, &["value"]),
        ("io.write_newline", &io.write_newline, &none),
    ] {
        ck.template(key, tpl, holes);
    }
    let ty = &raw.types;
    let mut types = HashMap::new();
    types.insert("bool", ty.bool.get_ref().clone());
    types.insert("int", ty.int.get_ref().clone());
    types.insert("real", ty.real.get_ref().clone());
    for (k, v) in [
        ("char", &ty.char),
        ("string", &ty.string),
        ("position", &ty.position),
        ("orientation", &ty.orientation),
        ("pose", &ty.pose),
        ("main_joint", &ty.main_joint),
        ("add_joint", &ty.add_joint),
        ("joint", &ty.joint),
        ("robtarget", &ty.robtarget),
        ("bounds", &ty.bounds),
    ] {
        if let Some(v) = v {
            types.insert(k, v.get_ref().clone());
        }
    }
    if !ck.diags.is_empty() {
        return Err(ck.diags);
    }
    Ok(Table {
        name: t.name.get_ref().clone(),
        description: t.description.clone(),
        extension: t.extension.get_ref().clone(),
        indent: t.indent.get_ref().clone(),
        hooks,
        // In range by the check above.
        max_name_length: usize::try_from(max_len).unwrap_or(31),
        case: n.case,
        case_insensitive: n.case_insensitive,
        reserved: n.reserved.clone(),
        reserved_prefixes: n.reserved_prefixes.clone(),
        true_lit: raw.literals.true_.get_ref().clone(),
        false_lit: raw.literals.false_.get_ref().clone(),
        types,
        entries: ck.entries,
    })
}

struct Checker<'a> {
    file: FileId,
    text: &'a str,
    diags: Vec<Diagnostic>,
    entries: HashMap<&'static str, Entry>,
}

impl Checker<'_> {
    fn span(&self, r: std::ops::Range<usize>) -> Span {
        Span::new(
            self.file,
            r.start.min(self.text.len()),
            r.end.min(self.text.len()),
        )
    }

    fn bad_value<T>(&mut self, v: &Spanned<T>, msg: &str) {
        let d = Diagnostic::error(codes::BAD_VALUE, msg.to_string())
            .with_primary(self.span(v.span()), "this value");
        self.diags.push(d);
    }

    fn prec(&mut self, v: &Spanned<i64>) -> u8 {
        match u8::try_from(*v.get_ref()) {
            Ok(p) if p <= 100 => p,
            _ => {
                self.bad_value(v, "a precedence must be between 0 and 100");
                0
            }
        }
    }

    fn operator(&mut self, key: &'static str, op: &Operator, holes: &[&str]) {
        let prec = self.prec(&op.prec);
        let operand_prec = op.operand_prec.as_ref().map(|p| self.prec(p));
        if let Some(template) = self.parse(key, &op.template, holes) {
            self.entries.insert(
                key,
                Entry {
                    template,
                    prec,
                    operand_prec,
                },
            );
        }
    }

    fn template(&mut self, key: &'static str, tpl: &Spanned<String>, holes: &[&str]) {
        if let Some(template) = self.parse(key, tpl, holes) {
            self.entries.insert(
                key,
                Entry {
                    template,
                    prec: 0,
                    operand_prec: None,
                },
            );
        }
    }

    /// Where byte `offset` of the string value lies in the file: exact when the value is
    /// written as a plain basic or literal string without escapes, else the whole value.
    fn inner_span(&self, tpl: &Spanned<String>, r: std::ops::Range<usize>) -> Span {
        let whole = tpl.span();
        let raw = self.text.get(whole.clone()).unwrap_or("");
        let plain = raw.len() == tpl.get_ref().len() + 2
            && (raw.starts_with('"') || raw.starts_with('\''))
            && raw.get(1..raw.len() - 1) == Some(tpl.get_ref().as_str());
        if plain {
            self.span(whole.start + 1 + r.start..whole.start + 1 + r.end)
        } else {
            self.span(whole)
        }
    }

    fn parse(&mut self, key: &str, tpl: &Spanned<String>, holes: &[&str]) -> Option<Template> {
        let t = match Template::parse(tpl.get_ref()) {
            Ok(t) => t,
            Err(e) => {
                let d = Diagnostic::error(codes::BAD_VALUE, format!("`{key}`: unterminated `${{`"))
                    .with_primary(self.inner_span(tpl, e.range), "no closing `}`")
                    .with_help("write `${name}`, or `$$` for a literal `$`");
                self.diags.push(d);
                return None;
            }
        };
        let mut ok = true;
        for (name, r) in t.holes() {
            if !holes.contains(&name) {
                ok = false;
                let allowed = if holes.is_empty() {
                    "this entry has no placeholders".to_string()
                } else {
                    format!(
                        "placeholders of `{key}`: {}",
                        holes
                            .iter()
                            .map(|h| format!("${{{h}}}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                };
                let d = Diagnostic::error(
                    codes::UNKNOWN_PLACEHOLDER,
                    format!("unknown placeholder `${{{name}}}` in `{key}`"),
                )
                .with_primary(self.inner_span(tpl, r), "not a placeholder of this entry")
                .with_help(allowed);
                self.diags.push(d);
            }
        }
        ok.then_some(t)
    }
}

/// Turn a TOML/serde error into a diagnostic with the right code, labelled at its span.
fn toml_error(file: FileId, text: &str, e: &toml::de::Error) -> Diagnostic {
    let msg = e.message().trim().to_string();
    let span = e
        .span()
        .map(|r| Span::new(file, r.start.min(text.len()), r.end.min(text.len())))
        .unwrap_or_else(|| Span::point(file, 0));
    let (code, label, help) = if msg.starts_with("unknown field") {
        (
            codes::UNKNOWN_KEY,
            "unknown key",
            "remove the key or correct its spelling (docs/tables.md lists every key)",
        )
    } else if msg.starts_with("missing field") {
        (
            codes::MISSING_ENTRY,
            "in this table",
            "add the entry: every statement, operator and I/O template is required",
        )
    } else if msg.starts_with("invalid type")
        || msg.starts_with("invalid value")
        || msg.starts_with("unknown variant")
        || msg.starts_with("invalid length")
    {
        (
            codes::BAD_VALUE,
            "this value",
            "docs/tables.md gives the type of each key",
        )
    } else {
        (
            codes::TOML_SYNTAX,
            "here",
            "the table must be valid TOML 1.0",
        )
    };
    Diagnostic::error(code, format!("translation table: {msg}"))
        .with_primary(span, label)
        .with_help(help)
}
