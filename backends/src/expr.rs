//! Expressions with precedence: each rebuilt expression remembers the precedence of its
//! outermost operator, and an operand is parenthesised exactly when it binds looser than
//! its position needs.
//!
//! Invariant: the text of an [`Expr`] parses back, in the target, to the tree it was
//! built from, given the table's precedences are the target's (binary operators are
//! left-associative: the right operand needs strictly higher precedence).

use crate::table::Entry;

/// The precedence of atoms (names, literals, calls): never parenthesised.
pub const ATOM: u8 = 100;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expr {
    pub text: String,
    pub prec: u8,
}

impl Expr {
    pub fn atom(text: impl Into<String>) -> Expr {
        Expr {
            text: text.into(),
            prec: ATOM,
        }
    }

    fn at_least(&self, min: u8) -> String {
        if self.prec < min {
            format!("({})", self.text)
        } else {
            self.text.clone()
        }
    }
}

/// Apply a binary operator entry.
pub fn binary(e: &Entry, lhs: &Expr, rhs: &Expr) -> Expr {
    let (lmin, rmin) = match e.operand_prec {
        Some(p) => (p, p),
        None => (e.prec, e.prec.saturating_add(1)),
    };
    let l = lhs.at_least(lmin);
    let r = rhs.at_least(rmin);
    Expr {
        text: e.template.fill(&[("lhs", &l), ("rhs", &r)]),
        prec: e.prec,
    }
}

/// Apply an entry whose operands are named placeholders (unary operators, intrinsics,
/// field access, calls); each operand needs `operand_prec` (default: the entry's prec).
pub fn apply(e: &Entry, args: &[(&str, &Expr)]) -> Expr {
    let min = e.operand_prec.unwrap_or(e.prec);
    let texts: Vec<(&str, String)> = args.iter().map(|(k, v)| (*k, v.at_least(min))).collect();
    let refs: Vec<(&str, &str)> = texts.iter().map(|(k, v)| (*k, v.as_str())).collect();
    Expr {
        text: e.template.fill(&refs),
        prec: e.prec,
    }
}

/// Apply an entry to raw text placeholders (names, argument lists: never parenthesised).
pub fn apply_raw(e: &Entry, args: &[(&str, &str)]) -> Expr {
    Expr {
        text: e.template.fill(args),
        prec: e.prec,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::template::Template;

    fn op(t: &str, prec: u8) -> Entry {
        Entry {
            template: Template::parse(t).unwrap(),
            prec,
            operand_prec: None,
        }
    }

    #[test]
    fn parentheses_follow_precedence_and_left_associativity() {
        let add = op("${lhs} + ${rhs}", 50);
        let sub = op("${lhs} - ${rhs}", 50);
        let mul = op("${lhs} * ${rhs}", 60);
        let a = Expr::atom("a");
        let b = Expr::atom("b");
        let c = Expr::atom("c");
        let ab = binary(&add, &a, &b);
        assert_eq!(binary(&mul, &ab, &c).text, "(a + b) * c");
        assert_eq!(binary(&sub, &ab, &c).text, "a + b - c");
        assert_eq!(binary(&sub, &c, &ab).text, "c - (a + b)");
        let ab_mul = binary(&mul, &a, &b);
        assert_eq!(binary(&add, &ab_mul, &c).text, "a * b + c");
    }

    #[test]
    fn unary_operands_are_parenthesised_when_looser() {
        let neg = op("-${arg}", 80);
        let add = op("${lhs} + ${rhs}", 50);
        let ab = binary(&add, &Expr::atom("a"), &Expr::atom("b"));
        assert_eq!(apply(&neg, &[("arg", &ab)]).text, "-(a + b)");
        assert_eq!(apply(&neg, &[("arg", &Expr::atom("x"))]).text, "-x");
    }
}
