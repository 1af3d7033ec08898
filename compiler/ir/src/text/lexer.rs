//! The lexer of the IR text: a hand-written scanner over bytes that never panics.
//! Newlines are tokens (one instruction per line); `;` starts a comment to the end of
//! the line.

use crate::codes;
use irl_diagnostics::{Diagnostic, FileId, Span};

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// `[A-Za-z_][A-Za-z0-9_]*`
    Ident(String),
    Int(i64),
    Real(f64),
    Str(String),
    Char(char),
    /// `%name` or `%N`
    Percent(String),
    /// `$name`
    Dollar(String),
    /// `#name` or `#N`
    Hash(String),
    /// `@`
    At,
    LBrace,
    RBrace,
    LParen,
    RParen,
    LBracket,
    RBracket,
    Comma,
    Colon,
    Eq,
    Arrow,
    FatArrow,
    DotDot,
    Dot,
    Newline,
    Eof,
}

impl Tok {
    pub fn describe(&self) -> String {
        match self {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Int(i) => format!("integer `{i}`"),
            Tok::Real(x) => format!("real `{x:?}`"),
            Tok::Str(_) => "a string".into(),
            Tok::Char(_) => "a character".into(),
            Tok::Percent(s) => format!("`%{s}`"),
            Tok::Dollar(s) => format!("`${s}`"),
            Tok::Hash(s) => format!("`#{s}`"),
            Tok::At => "`@`".into(),
            Tok::LBrace => "`{`".into(),
            Tok::RBrace => "`}`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::LBracket => "`[`".into(),
            Tok::RBracket => "`]`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Colon => "`:`".into(),
            Tok::Eq => "`=`".into(),
            Tok::Arrow => "`->`".into(),
            Tok::FatArrow => "`=>`".into(),
            Tok::DotDot => "`..`".into(),
            Tok::Dot => "`.`".into(),
            Tok::Newline => "end of line".into(),
            Tok::Eof => "end of file".into(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Token {
    pub tok: Tok,
    pub start: usize,
    pub end: usize,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// Tokens of `src`, ending with `Eof`; lexical errors are reported and skipped.
pub fn lex(file: FileId, src: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let b = src.as_bytes();
    let mut toks = Vec::new();
    let mut diags = Vec::new();
    let mut i = 0;
    let err = |diags: &mut Vec<Diagnostic>, s: usize, e: usize, msg: String, label: &str| {
        diags.push(
            Diagnostic::error(codes::LEX_ERROR, msg).with_primary(Span::new(file, s, e), label),
        );
    };
    while i < b.len() {
        let c = b[i];
        let start = i;
        let single = |t: Tok| Some((t, 1));
        let simple = match c {
            b'\n' => single(Tok::Newline),
            b'{' => single(Tok::LBrace),
            b'}' => single(Tok::RBrace),
            b'(' => single(Tok::LParen),
            b')' => single(Tok::RParen),
            b'[' => single(Tok::LBracket),
            b']' => single(Tok::RBracket),
            b',' => single(Tok::Comma),
            b':' => single(Tok::Colon),
            b'@' => single(Tok::At),
            b'=' if b.get(i + 1) == Some(&b'>') => Some((Tok::FatArrow, 2)),
            b'=' => single(Tok::Eq),
            b'-' if b.get(i + 1) == Some(&b'>') => Some((Tok::Arrow, 2)),
            b'.' if b.get(i + 1) == Some(&b'.') => Some((Tok::DotDot, 2)),
            b'.' => single(Tok::Dot),
            _ => None,
        };
        if let Some((t, n)) = simple {
            toks.push(Token {
                tok: t,
                start,
                end: i + n,
            });
            i += n;
            continue;
        }
        match c {
            b' ' | b'\t' | b'\r' => i += 1,
            b';' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'%' | b'$' | b'#' => {
                i += 1;
                let s = i;
                while i < b.len() && is_ident_char(b[i]) {
                    i += 1;
                }
                if s == i {
                    err(
                        &mut diags,
                        start,
                        i,
                        format!("`{}` must be followed by a name or a number", c as char),
                        "expected a name here",
                    );
                    continue;
                }
                let name = src.get(s..i).unwrap_or("").to_string();
                let tok = match c {
                    b'%' => Tok::Percent(name),
                    b'$' => Tok::Dollar(name),
                    _ => Tok::Hash(name),
                };
                toks.push(Token { tok, start, end: i });
            }
            c if is_ident_start(c) => {
                while i < b.len() && is_ident_char(b[i]) {
                    i += 1;
                }
                let name = src.get(start..i).unwrap_or("").to_string();
                toks.push(Token {
                    tok: Tok::Ident(name),
                    start,
                    end: i,
                });
            }
            c if c.is_ascii_digit()
                || (c == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) =>
            {
                i += 1;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                let mut real = false;
                if b.get(i) == Some(&b'.') && b.get(i + 1).is_some_and(u8::is_ascii_digit) {
                    real = true;
                    i += 1;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                if matches!(b.get(i), Some(b'e') | Some(b'E')) {
                    let mut j = i + 1;
                    if matches!(b.get(j), Some(b'+') | Some(b'-')) {
                        j += 1;
                    }
                    if b.get(j).is_some_and(u8::is_ascii_digit) {
                        real = true;
                        i = j;
                        while i < b.len() && b[i].is_ascii_digit() {
                            i += 1;
                        }
                    }
                }
                let text = src.get(start..i).unwrap_or("");
                let tok = if real {
                    match text.parse::<f64>() {
                        Ok(x) if x.is_finite() => Some(Tok::Real(x)),
                        _ => None,
                    }
                } else {
                    text.parse::<i64>().ok().map(Tok::Int)
                };
                match tok {
                    Some(t) => toks.push(Token {
                        tok: t,
                        start,
                        end: i,
                    }),
                    None => diags.push(
                        Diagnostic::error(
                            codes::BAD_LITERAL,
                            format!("the number `{text}` does not fit its type"),
                        )
                        .with_primary(Span::new(file, start, i), "out of range")
                        .with_help("integers are 64-bit signed, reals finite doubles"),
                    ),
                }
            }
            b'"' | b'\'' => {
                let quote = c;
                i += 1;
                let mut value = String::new();
                let mut closed = false;
                let mut bad_escape = false;
                while i < b.len() {
                    let ch = match src.get(i..).and_then(|s| s.chars().next()) {
                        Some(ch) => ch,
                        None => {
                            i += 1;
                            continue;
                        }
                    };
                    if ch == '\n' {
                        break;
                    }
                    if ch as u32 == quote as u32 {
                        i += 1;
                        closed = true;
                        break;
                    }
                    if ch == '\\' {
                        i += 1;
                        let e = b.get(i).copied();
                        i += 1;
                        match e {
                            Some(b'n') => value.push('\n'),
                            Some(b't') => value.push('\t'),
                            Some(b'r') => value.push('\r'),
                            Some(b'\\') => value.push('\\'),
                            Some(b'"') => value.push('"'),
                            Some(b'\'') => value.push('\''),
                            Some(b'u') if b.get(i) == Some(&b'{') => {
                                let s = i + 1;
                                let mut j = s;
                                while j < b.len() && b[j].is_ascii_hexdigit() {
                                    j += 1;
                                }
                                let ch = src
                                    .get(s..j)
                                    .and_then(|h| u32::from_str_radix(h, 16).ok())
                                    .and_then(char::from_u32);
                                match (ch, b.get(j)) {
                                    (Some(ch), Some(b'}')) => {
                                        value.push(ch);
                                        i = j + 1;
                                    }
                                    _ => {
                                        bad_escape = true;
                                        i = j;
                                    }
                                }
                            }
                            _ => bad_escape = true,
                        }
                        continue;
                    }
                    value.push(ch);
                    i += ch.len_utf8();
                }
                let i_end = i.min(b.len());
                if !closed {
                    err(
                        &mut diags,
                        start,
                        i_end,
                        "unterminated literal".into(),
                        "the closing quote is missing on this line",
                    );
                    continue;
                }
                if bad_escape {
                    diags.push(
                        Diagnostic::error(codes::BAD_LITERAL, "unknown escape sequence")
                            .with_primary(Span::new(file, start, i_end), "in this literal")
                            .with_help("escapes are \\n \\t \\r \\\\ \\\" \\' and \\u{hex}"),
                    );
                    continue;
                }
                let tok = if quote == b'"' {
                    Some(Tok::Str(value))
                } else {
                    let mut cs = value.chars();
                    match (cs.next(), cs.next()) {
                        (Some(ch), None) => Some(Tok::Char(ch)),
                        _ => None,
                    }
                };
                match tok {
                    Some(t) => toks.push(Token {
                        tok: t,
                        start,
                        end: i_end,
                    }),
                    None => diags.push(
                        Diagnostic::error(
                            codes::BAD_LITERAL,
                            "a character literal holds exactly one character",
                        )
                        .with_primary(Span::new(file, start, i_end), "here"),
                    ),
                }
            }
            _ => {
                let ch = src.get(i..).and_then(|s| s.chars().next()).unwrap_or('?');
                let n = ch.len_utf8().max(1);
                err(
                    &mut diags,
                    start,
                    i + n,
                    format!("unexpected character `{}`", ch.escape_debug()),
                    "not part of the IR text",
                );
                i += n;
            }
        }
    }
    toks.push(Token {
        tok: Tok::Eof,
        start: b.len(),
        end: b.len(),
    });
    (toks, diags)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(s: &str) -> Vec<Tok> {
        lex(FileId(0), s).0.into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn ranges_numbers_and_sigils() {
        assert_eq!(
            kinds("1..-2 1.5e3 %x $R_SPEED #3 add.i"),
            vec![
                Tok::Int(1),
                Tok::DotDot,
                Tok::Int(-2),
                Tok::Real(1500.0),
                Tok::Percent("x".into()),
                Tok::Dollar("R_SPEED".into()),
                Tok::Hash("3".into()),
                Tok::Ident("add".into()),
                Tok::Dot,
                Tok::Ident("i".into()),
                Tok::Eof
            ]
        );
    }

    #[test]
    fn strings_chars_and_escapes() {
        assert_eq!(
            kinds(r#""a\"b\u{e7}" '\'' ; comment"#),
            vec![Tok::Str("a\"bç".into()), Tok::Char('\''), Tok::Eof]
        );
        let (_, d) = lex(FileId(0), "\"open\n");
        assert_eq!(d[0].code, codes::LEX_ERROR);
        let (_, d) = lex(FileId(0), "99999999999999999999");
        assert_eq!(d[0].code, codes::BAD_LITERAL);
        let (_, d) = lex(FileId(0), "'\\q'");
        assert_eq!(d[0].code, codes::BAD_LITERAL);
    }
}
