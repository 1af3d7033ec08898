//! The one conversion from lalrpop's parse errors to diagnostics.
//!
//! Messages read like rustc's: "expected `;`, found `ENDIF`", with the expected tokens
//! in readable form (long lists are summarised as "a statement", "an expression",
//! "an operator", "a declaration") and a help line (with a fix) where the repair is
//! obvious: a missing `;` is pointed at the end of the previous token, a missing
//! closing keyword is named.
//!
//! Invariant: an error whose unexpected token is a lexical error token yields no
//! diagnostic, because the lexer already reported it (no cascades from bad characters).

use crate::codes;
use crate::lexer::{LexError, Lexer, Mode, Token};
use irl_diagnostics::{Diagnostic, FileId, Span};
use lalrpop_util::ParseError;

/// The grammar's terminal names (without quotes) that start a statement.
const STATEMENT_STARTERS: &[&str] = &[
    "identifier",
    "IF",
    "WHILE",
    "REPEAT",
    "FOR",
    "CASE",
    "GOTO",
    "RETURN",
    "HALT",
    "PAUSE",
    "WAIT",
    "MOVE",
    "MOVE_INC",
    ";",
];

/// Terminals that start an expression.
const EXPRESSION_STARTERS: &[&str] = &[
    "identifier",
    "integer literal",
    "real literal",
    "string literal",
    "character literal",
    "TRUE",
    "FALSE",
    "(",
    "-",
    "+",
    "NOT",
];

/// Binary operators.
const OPERATORS: &[&str] = &[
    "*", "/", "DIV", "MOD", "+", "-", "=", "<>", "<", "<=", ">", ">=", "AND", "XOR", "OR",
];

/// Terminals that start a declaration.
const DECLARATION_STARTERS: &[&str] = &[
    "CONST",
    "VAR",
    "TYPE",
    "PROCEDURE",
    "FUNCTION",
    "identifier",
    "INPUT",
    "OUTPUT",
    "ARRAY",
    "RECORD",
    "LIST",
];

/// Closing keywords and what they close, for the help line.
const CLOSERS: &[(&str, &str)] = &[
    ("ENDIF", "`IF`"),
    ("ENDWHILE", "`WHILE`"),
    ("ENDFOR", "`FOR`"),
    ("ENDCASE", "`CASE`"),
    ("UNTIL", "`REPEAT`"),
    ("ENDRECORD", "`RECORD`"),
    ("ENDPROCEDURE", "procedure"),
    ("ENDFUNCTION", "function"),
    ("ENDPROGRAM", "program"),
    ("ENDDATALIST", "data list"),
];

/// Terminal names never shown to users.
const HIDDEN: &[&str] = &["start of program", "start of data list", "invalid token"];

/// lalrpop's expected names are the terminals quoted as in the grammar (`"\";\""`).
fn unquote(s: &str) -> &str {
    s.strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(s)
}

fn is_category(name: &str) -> bool {
    name.contains(' ') || name == "identifier"
}

fn show(name: &str) -> String {
    if is_category(name) {
        // "identifier" → "an identifier", "integer literal" → "an integer literal" …
        match name.as_bytes().first() {
            Some(b'a' | b'e' | b'i' | b'o' | b'u') => format!("an {name}"),
            _ => format!("a {name}"),
        }
    } else {
        format!("`{name}`")
    }
}

/// Summarise an expected-token set into readable phrases, most specific first.
pub(crate) fn describe_expected(expected: &[String]) -> Vec<String> {
    let mut names: Vec<&str> = expected
        .iter()
        .map(|s| unquote(s))
        .filter(|n| !HIDDEN.contains(n))
        .collect();
    let mut summary: Vec<String> = Vec::new();
    let mut take = |names: &mut Vec<&str>, group: &[&str], need: &[&str], phrase: &str| {
        if need.iter().all(|n| names.contains(n)) {
            names.retain(|n| !group.contains(n));
            summary.push(phrase.to_owned());
        }
    };
    take(
        &mut names,
        DECLARATION_STARTERS,
        &["VAR", "PROCEDURE"],
        "a declaration",
    );
    take(
        &mut names,
        STATEMENT_STARTERS,
        &["IF", "MOVE", "identifier"],
        "a statement",
    );
    take(
        &mut names,
        EXPRESSION_STARTERS,
        &["integer literal", "identifier", "("],
        "an expression",
    );
    take(&mut names, OPERATORS, &["*", "+", "AND"], "an operator");
    let mut out: Vec<String> = names.iter().map(|n| show(n)).collect();
    out.extend(summary);
    out
}

/// "X", "X or Y", "one of X, Y, or Z".
fn join(items: &[String]) -> String {
    match items {
        [] => "something else".to_owned(),
        [one] => one.clone(),
        [a, b] => format!("{a} or {b}"),
        [init @ .., last] => format!("one of {}, or {last}", init.join(", ")),
    }
}

/// The text of the unexpected token as written, for "found …".
fn found_text(src: &str, l: usize, r: usize, tok: &Token<'_>) -> String {
    match src.get(l..r) {
        Some(text) if !text.is_empty() => {
            let one_line: String = text.chars().take_while(|c| *c != '\n').take(40).collect();
            if tok.fixed_text().is_some() || matches!(tok, Token::Ident(_)) {
                format!("`{one_line}`")
            } else {
                match tok {
                    Token::Int(_) | Token::Real(_) => format!("the number `{one_line}`"),
                    Token::Str(_) => format!("the string `{one_line}`"),
                    Token::Char(_) => format!("the character `{one_line}`"),
                    _ => format!("`{one_line}`"),
                }
            }
        }
        _ => tok.to_string(),
    }
}

/// True when the token at `offset` comes right after a lexical error token (then the
/// parse error is a consequence of that error and is not reported).
fn follows_error(lexer: &Lexer<'_>, offset: usize) -> bool {
    lexer.error_token_end_before(offset).is_some_and(|end| {
        // only white space between the error token and this one
        lexer
            .source()
            .get(end..offset)
            .is_some_and(|gap| gap.trim().is_empty())
    })
}

/// The diagnostic for one parse error, or `None` when the lexer already reported it.
pub(crate) fn parse_error(
    file: FileId,
    src: &str,
    err: &ParseError<usize, Token<'_>, LexError>,
    lexer: &Lexer<'_>,
) -> Option<Diagnostic> {
    match err {
        ParseError::UnrecognizedToken {
            token: (l, tok, r),
            expected,
        } => {
            // The lexer reported this token, or the token right before it.
            if *tok == Token::Error || follows_error(lexer, *l) {
                return None;
            }
            let found = found_text(src, *l, *r, tok);
            let span = Span::new(file, *l, *r);
            Some(unexpected(
                file,
                src,
                span,
                &found,
                expected,
                tok,
                lexer,
                E::Token,
            ))
        }
        ParseError::UnrecognizedEof { location, expected } => {
            let at = (*location).min(src.len());
            let span = Span::point(file, at);
            Some(unexpected(
                file,
                src,
                span,
                "end of file",
                expected,
                &Token::Error,
                lexer,
                E::Eof,
            ))
        }
        ParseError::ExtraToken { token: (l, _, r) } => Some(
            Diagnostic::error(codes::E0012, "unexpected text after the end")
                .with_primary(Span::new(file, *l, *r), "nothing may follow here"),
        ),
        ParseError::InvalidToken { location } => Some(
            Diagnostic::error(codes::E0010, "invalid token")
                .with_primary(Span::point(file, *location), "not understood here"),
        ),
        // The lexer adapter never fails: its errors are tokens, reported when lexed.
        ParseError::User { .. } => None,
    }
}

/// Whether the parser stopped at a token or at the end of the file.
#[derive(Clone, Copy, PartialEq, Eq)]
enum E {
    Token,
    Eof,
}

#[allow(clippy::too_many_arguments)] // one private helper, every argument is needed
fn unexpected(
    file: FileId,
    src: &str,
    span: Span,
    found: &str,
    expected: &[String],
    tok: &Token<'_>,
    lexer: &Lexer<'_>,
    kind: E,
) -> Diagnostic {
    let wanted = describe_expected(expected);
    let code = if kind == E::Eof {
        codes::E0011
    } else {
        codes::E0010
    };
    let message = format!("expected {}, found {found}", join(&wanted));
    let names: Vec<&str> = expected.iter().map(|s| unquote(s)).collect();
    // `;` also starts the empty statement: only a short list without statements means
    // that a terminating `;` is missing.
    let semicolon = names.contains(&";") && !wanted.iter().any(|w| w == "a statement");
    // A missing `;` belongs right after the previous token, like rustc shows it.
    // rustc's rule: point after the previous token when the unexpected one starts a new
    // line or is a keyword (`HALT ENDIF`); `1 < x < 3` is no missing `;`.
    let keyword = tok
        .fixed_text()
        .is_some_and(|w| w.chars().all(|c| c.is_ascii_alphabetic() || c == '_'));
    let after_previous = if semicolon {
        lexer
            .previous_token_end(span.start as usize)
            .filter(|&end| {
                keyword || kind == E::Eof || line_break_between(src, end, span.start as usize)
            })
    } else {
        None
    };
    if let Some(end) = after_previous {
        let at = Span::point(file, end);
        return Diagnostic::error(code, message)
            .with_primary(at, "expected `;`")
            .with_secondary(span, format!("unexpected {found}"))
            .with_fix("add `;` here", at, ";");
    }
    let mut d = Diagnostic::error(code, message).with_primary(
        span,
        if kind == E::Eof {
            "the file ends here".to_owned()
        } else {
            format!("unexpected {found}")
        },
    );
    if let Some((closer, opened)) = CLOSERS.iter().find(|(c, _)| names.contains(c)) {
        d = d.with_help(format!("add `{closer}` to close the {opened}"));
    } else if matches!(
        tok,
        Token::Eq | Token::Ne | Token::Lt | Token::Le | Token::Gt | Token::Ge
    ) {
        d = d.with_note("comparisons do not chain: write `a < b AND b < c`");
    } else if let Some(word) = tok
        .fixed_text()
        .filter(|_| keyword && wanted.iter().any(|w| w == "an identifier"))
    {
        d = d.with_note(format!(
            "`{word}` is a reserved word and cannot be used as a name"
        ));
    }
    d
}

fn line_break_between(src: &str, a: usize, b: usize) -> bool {
    src.get(a..b).is_some_and(|gap| gap.contains('\n'))
}

/// The diagnostic for text after `ENDPROGRAM` / `ENDDATALIST`.
pub(crate) fn trailing_text(span: Span, mode: Mode) -> Diagnostic {
    let end = match mode {
        Mode::Program => "`ENDPROGRAM`",
        Mode::DataList => "`ENDDATALIST`",
    };
    Diagnostic::error(codes::E0012, format!("unexpected text after {end}"))
        .with_primary(span, format!("nothing may follow {end}"))
        .with_fix("remove it", span, "")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lexer that has read all of `src`.
    fn lexed(src: &str) -> Lexer<'_> {
        let mut lx = Lexer::new(FileId(0), src, Mode::Program);
        for _ in lx.by_ref() {}
        lx
    }

    fn q(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| format!("\"{n}\"")).collect()
    }

    #[test]
    fn single_expected_token_reads_like_rustc() {
        let err = ParseError::UnrecognizedToken {
            token: (22, Token::EndIf, 27),
            expected: q(&[";"]),
        };
        let src = "PROGRAM p; BEGIN HALT ENDIF";
        let d = parse_error(FileId(0), src, &err, &lexed(src)).unwrap();
        assert_eq!(d.code, codes::E0010);
        assert_eq!(d.message, "expected `;`, found `ENDIF`");
        // the label sits right after `HALT`
        assert_eq!(d.primary_span(), Some(Span::point(FileId(0), 21)));
        assert_eq!(d.fix.as_ref().map(|f| f.replacement.as_str()), Some(";"));
    }

    #[test]
    fn long_lists_are_summarised() {
        let mut names: Vec<&str> = STATEMENT_STARTERS.to_vec();
        names.extend(["ELSE", "ENDIF"]);
        let got = describe_expected(&q(&names));
        assert_eq!(got, vec!["`ELSE`", "`ENDIF`", "a statement"]);
        assert_eq!(join(&got), "one of `ELSE`, `ENDIF`, or a statement");
    }

    #[test]
    fn end_of_file_names_the_missing_closer() {
        let mut names: Vec<&str> = STATEMENT_STARTERS.to_vec();
        names.extend(["ELSE", "ENDIF"]);
        let err = ParseError::UnrecognizedEof {
            location: 99,
            expected: q(&names),
        };
        let d = parse_error(FileId(0), "IF x THEN", &err, &lexed("IF x THEN")).unwrap();
        assert_eq!(d.code, codes::E0011);
        assert_eq!(
            d.message,
            "expected one of `ELSE`, `ENDIF`, or a statement, found end of file"
        );
        assert_eq!(d.help.as_deref(), Some("add `ENDIF` to close the `IF`"));
        // the location is clamped into the file
        assert_eq!(d.primary_span(), Some(Span::point(FileId(0), 9)));
    }

    #[test]
    fn lexical_error_tokens_are_not_reported_twice() {
        let err = ParseError::UnrecognizedToken {
            token: (3, Token::Error, 4),
            expected: q(&[";"]),
        };
        assert!(parse_error(FileId(0), "abc@", &err, &lexed("abc@")).is_none());
    }

    #[test]
    fn reserved_word_as_name_gets_a_note() {
        let err = ParseError::UnrecognizedToken {
            token: (8, Token::Halt, 12),
            expected: q(&["identifier"]),
        };
        let d = parse_error(FileId(0), "PROGRAM HALT;", &err, &lexed("PROGRAM HALT;")).unwrap();
        assert_eq!(d.message, "expected an identifier, found `HALT`");
        assert!(d.notes.iter().any(|n| n.contains("reserved word")));
    }
}
