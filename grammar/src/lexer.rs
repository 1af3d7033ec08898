//! The IRL lexer: logos tokens and the adapter the lalrpop parser reads.
//!
//! Invariants:
//! - [`Lexer`] accepts any `&str` (NUL and control characters included) and never stops:
//!   every lexical problem becomes one [`Token::Error`] plus one diagnostic, so the parser
//!   sees an unexpected token and recovers; runs of invalid characters make one token.
//! - Token spans are byte ranges on character boundaries of the input.
//! - Keywords are exactly the reserved words of the language baseline, case-insensitive.
//!   `INC`, type names, motion parameters and predefined names are identifiers.
//!   `DATALIST` and `ENDDATALIST` are keywords only in data list mode ([`Mode::DataList`]):
//!   there the adapter turns those identifiers into [`Token::DataList`] and
//!   [`Token::EndDataList`], so a program may still use them as names.
//! - No allocation per token: identifiers and strings are slices of the input.
//! - The first token is a synthetic [`Token::StartProgram`] or [`Token::StartDataList`]
//!   (empty span at 0) that selects the grammar's start rule, so one parse table serves
//!   both file kinds.

use crate::codes;
use irl_diagnostics::{Diagnostic, FileId, Span};
use logos::{Logos, Skip};
use std::fmt;

/// A lexical problem found by a logos callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LexError {
    /// A character that starts no token.
    #[default]
    InvalidChar,
    /// `{` without `}`.
    UnterminatedBraceComment,
    /// `(*` without `*)`.
    UnterminatedParenComment,
    /// `"` without a closing `"` on the same line.
    UnterminatedString,
    /// `'` not followed by one character and `'`.
    BadCharLiteral,
    /// An integer literal above `i64::MAX`.
    IntOverflow,
    /// A real literal too large for a 64-bit float.
    RealOverflow,
}

/// The tokens of IRL. Keywords are matched ignoring ASCII case.
#[derive(Logos, Clone, Copy, Debug, PartialEq)]
#[logos(skip r"[ \t\r\n\f]+", error = LexError)]
pub enum Token<'s> {
    // ---- synthetic ----
    /// Selects the program grammar (never produced by logos).
    StartProgram,
    /// Selects the data list grammar (never produced by logos).
    StartDataList,
    /// `DATALIST`, produced by the adapter in data list mode only.
    DataList,
    /// `ENDDATALIST`, produced by the adapter in data list mode only.
    EndDataList,
    /// A lexical error (already reported by the adapter).
    Error,

    // ---- comments (skipped by their callbacks) ----
    /// `{ … }` (never returned: skipped or an error).
    #[token("{", brace_comment)]
    BraceComment,
    /// `(* … *)` (never returned: skipped or an error).
    #[token("(*", paren_comment)]
    ParenComment,

    // ---- keywords ----
    #[token("PROGRAM", ignore(case))]
    Program,
    #[token("ENDPROGRAM", ignore(case))]
    EndProgram,
    #[token("BEGIN", ignore(case))]
    Begin,
    #[token("CONST", ignore(case))]
    Const,
    #[token("TYPE", ignore(case))]
    Type,
    #[token("VAR", ignore(case))]
    Var,
    #[token("PROCEDURE", ignore(case))]
    Procedure,
    #[token("ENDPROCEDURE", ignore(case))]
    EndProcedure,
    #[token("FUNCTION", ignore(case))]
    Function,
    #[token("ENDFUNCTION", ignore(case))]
    EndFunction,
    #[token("RETURN", ignore(case))]
    Return,
    #[token("IF", ignore(case))]
    If,
    #[token("THEN", ignore(case))]
    Then,
    #[token("ELSE", ignore(case))]
    Else,
    #[token("ENDIF", ignore(case))]
    EndIf,
    #[token("WHILE", ignore(case))]
    While,
    #[token("DO", ignore(case))]
    Do,
    #[token("ENDWHILE", ignore(case))]
    EndWhile,
    #[token("REPEAT", ignore(case))]
    Repeat,
    #[token("UNTIL", ignore(case))]
    Until,
    #[token("FOR", ignore(case))]
    For,
    #[token("TO", ignore(case))]
    To,
    #[token("BY", ignore(case))]
    By,
    #[token("ENDFOR", ignore(case))]
    EndFor,
    #[token("CASE", ignore(case))]
    Case,
    #[token("OF", ignore(case))]
    Of,
    #[token("ENDCASE", ignore(case))]
    EndCase,
    #[token("ARRAY", ignore(case))]
    Array,
    #[token("RECORD", ignore(case))]
    Record,
    #[token("ENDRECORD", ignore(case))]
    EndRecord,
    #[token("LIST", ignore(case))]
    List,
    #[token("AND", ignore(case))]
    And,
    #[token("OR", ignore(case))]
    Or,
    #[token("XOR", ignore(case))]
    Xor,
    #[token("NOT", ignore(case))]
    Not,
    #[token("DIV", ignore(case))]
    Div,
    #[token("MOD", ignore(case))]
    Mod,
    #[token("TRUE", ignore(case))]
    True,
    #[token("FALSE", ignore(case))]
    False,
    #[token("MOVE", ignore(case))]
    Move,
    #[token("MOVE_INC", ignore(case))]
    MoveInc,
    #[token("PTP", ignore(case))]
    Ptp,
    #[token("LIN", ignore(case))]
    Lin,
    #[token("CIRCLE", ignore(case))]
    Circle,
    #[token("WITH", ignore(case))]
    With,
    #[token("WAIT", ignore(case))]
    Wait,
    #[token("SEC", ignore(case))]
    Sec,
    #[token("PAUSE", ignore(case))]
    Pause,
    #[token("HALT", ignore(case))]
    Halt,
    #[token("GOTO", ignore(case))]
    Goto,
    #[token("INPUT", ignore(case))]
    Input,
    #[token("OUTPUT", ignore(case))]
    Output,
    #[token("AT", ignore(case))]
    At,

    // ---- names and literals ----
    /// An identifier, as written.
    #[regex(r"[A-Za-z_][A-Za-z0-9_]*", |lex| lex.slice())]
    Ident(&'s str),
    /// An integer literal (`0` … `9223372036854775807`).
    #[regex(r"[0-9]+", int_literal)]
    Int(i64),
    /// A real literal with a fraction and/or an exponent (finite).
    #[regex(r"[0-9]+\.[0-9]+([eE][+-]?[0-9]+)?", real_literal)]
    #[regex(r"[0-9]+[eE][+-]?[0-9]+", real_literal)]
    Real(f64),
    /// A string literal, the text between the quotes still with `""` doubled.
    #[token("\"", string_literal)]
    Str(&'s str),
    /// A character literal `'c'`.
    #[token("'", char_literal)]
    Char(char),

    // ---- operators and punctuation ----
    /// `:=` (also `: =` with spaces or tabs, with a warning).
    #[token(":=")]
    Assign,
    /// `:` then spaces/tabs then `=`: read as `:=` (the adapter warns and returns
    /// [`Token::Assign`]).
    #[regex(r":[ \t]+=")]
    SpacedAssign,
    #[token(":")]
    Colon,
    #[token(";")]
    Semi,
    #[token(",")]
    Comma,
    #[token(".")]
    Dot,
    #[token("..")]
    DotDot,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("+")]
    Plus,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("/")]
    Slash,
    #[token("=")]
    Eq,
    #[token("<>")]
    Ne,
    #[token("<")]
    Lt,
    #[token("<=")]
    Le,
    #[token(">")]
    Gt,
    #[token(">=")]
    Ge,
}

type L<'s> = logos::Lexer<'s, Token<'s>>;

fn brace_comment<'s>(lex: &mut L<'s>) -> Result<Skip, LexError> {
    match lex.remainder().find('}') {
        Some(i) => {
            lex.bump(i + 1);
            Ok(Skip)
        }
        None => {
            lex.bump(lex.remainder().len());
            Err(LexError::UnterminatedBraceComment)
        }
    }
}

fn paren_comment<'s>(lex: &mut L<'s>) -> Result<Skip, LexError> {
    match lex.remainder().find("*)") {
        Some(i) => {
            lex.bump(i + 2);
            Ok(Skip)
        }
        None => {
            lex.bump(lex.remainder().len());
            Err(LexError::UnterminatedParenComment)
        }
    }
}

fn int_literal<'s>(lex: &mut L<'s>) -> Result<i64, LexError> {
    lex.slice()
        .parse::<i64>()
        .map_err(|_| LexError::IntOverflow)
}

fn real_literal<'s>(lex: &mut L<'s>) -> Result<f64, LexError> {
    match lex.slice().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(LexError::RealOverflow),
    }
}

/// Scan a string after its opening quote: `""` is a quote, a line end or the end of the
/// input before the closing quote is an error (the token then ends at the line end).
fn string_literal<'s>(lex: &mut L<'s>) -> Result<&'s str, LexError> {
    let rest = lex.remainder();
    let bytes = rest.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' if bytes.get(i + 1) == Some(&b'"') => i += 2,
            b'"' => {
                lex.bump(i + 1);
                return Ok(&rest[..i]);
            }
            b'\n' | b'\r' => break,
            _ => i += 1,
        }
    }
    // `i` stops at a quote, a line end or the end: all ASCII or the end, so a boundary.
    lex.bump(i);
    Err(LexError::UnterminatedString)
}

/// Scan a character literal after its opening quote: exactly one character then `'`.
/// The quote character itself is `'''` or, Pascal style, `''''`.
fn char_literal<'s>(lex: &mut L<'s>) -> Result<char, LexError> {
    if lex.remainder().starts_with("'''") {
        lex.bump(3);
        return Ok('\'');
    }
    let mut chars = lex.remainder().chars();
    match (chars.next(), chars.next()) {
        (Some(c), Some('\'')) if c != '\n' && c != '\r' => {
            lex.bump(c.len_utf8() + 1);
            Ok(c)
        }
        _ => {
            // Take a closing quote on the same line into the error token (`'ab'` is one
            // mistake, not three).
            let rest = lex.remainder();
            let line = rest.find(['\n', '\r']).unwrap_or(rest.len());
            if let Some(close) = rest[..line].find('\'') {
                lex.bump(close + 1);
            }
            Err(LexError::BadCharLiteral)
        }
    }
}

impl fmt::Display for Token<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Token::Ident(s) => write!(f, "`{s}`"),
            Token::Int(v) => write!(f, "`{v}`"),
            Token::Real(v) => write!(f, "`{v:?}`"),
            Token::Str(s) => write!(f, "`\"{s}\"`"),
            Token::Char(c) => write!(f, "`'{c}'`"),
            other => match other.fixed_text() {
                Some(t) => write!(f, "`{t}`"),
                None => f.write_str("invalid token"),
            },
        }
    }
}

impl Token<'_> {
    /// The fixed spelling of a keyword or punctuation token (keywords in upper case).
    pub fn fixed_text(&self) -> Option<&'static str> {
        use Token::*;
        Some(match self {
            StartProgram | StartDataList | Error | BraceComment | ParenComment => return None,
            Ident(_) | Int(_) | Real(_) | Str(_) | Char(_) => return None,
            DataList => "DATALIST",
            EndDataList => "ENDDATALIST",
            Program => "PROGRAM",
            EndProgram => "ENDPROGRAM",
            Begin => "BEGIN",
            Const => "CONST",
            Type => "TYPE",
            Var => "VAR",
            Procedure => "PROCEDURE",
            EndProcedure => "ENDPROCEDURE",
            Function => "FUNCTION",
            EndFunction => "ENDFUNCTION",
            Return => "RETURN",
            If => "IF",
            Then => "THEN",
            Else => "ELSE",
            EndIf => "ENDIF",
            While => "WHILE",
            Do => "DO",
            EndWhile => "ENDWHILE",
            Repeat => "REPEAT",
            Until => "UNTIL",
            For => "FOR",
            To => "TO",
            By => "BY",
            EndFor => "ENDFOR",
            Case => "CASE",
            Of => "OF",
            EndCase => "ENDCASE",
            Array => "ARRAY",
            Record => "RECORD",
            EndRecord => "ENDRECORD",
            List => "LIST",
            And => "AND",
            Or => "OR",
            Xor => "XOR",
            Not => "NOT",
            Div => "DIV",
            Mod => "MOD",
            True => "TRUE",
            False => "FALSE",
            Move => "MOVE",
            MoveInc => "MOVE_INC",
            Ptp => "PTP",
            Lin => "LIN",
            Circle => "CIRCLE",
            With => "WITH",
            Wait => "WAIT",
            Sec => "SEC",
            Pause => "PAUSE",
            Halt => "HALT",
            Goto => "GOTO",
            Input => "INPUT",
            Output => "OUTPUT",
            At => "AT",
            Assign | SpacedAssign => ":=",
            Colon => ":",
            Semi => ";",
            Comma => ",",
            Dot => ".",
            DotDot => "..",
            LParen => "(",
            RParen => ")",
            LBracket => "[",
            RBracket => "]",
            Plus => "+",
            Minus => "-",
            Star => "*",
            Slash => "/",
            Eq => "=",
            Ne => "<>",
            Lt => "<",
            Le => "<=",
            Gt => ">",
            Ge => ">=",
        })
    }
}

/// Which file kind is lexed; decides the synthetic first token and the `DATALIST` words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// A program file (`.irl`).
    Program,
    /// A data list file (`.irld`).
    DataList,
}

/// How many errors per file get their missing `;` placed after the previous token.
const RELEX_BUDGET: u32 = 64;

/// How many blocks may be open at once. Deeper blocks are dropped whole (reported once,
/// E0017), so no later phase recurses deeper than this over the tree.
pub const MAX_BLOCK_DEPTH: u32 = 256;

/// A token with its byte range, as lalrpop's external-lexer interface wants it.
pub type Spanned<'s> = (usize, Token<'s>, usize);

/// The adapter between logos and the parser: adds the start token, reports lexical
/// errors as diagnostics and turns them into [`Token::Error`], merges runs of invalid
/// characters, and reads `: =` as `:=` with a warning.
pub struct Lexer<'s> {
    inner: logos::SpannedIter<'s, Token<'s>>,
    file: FileId,
    mode: Mode,
    started: bool,
    /// A token read ahead while merging invalid characters.
    pending: Option<Spanned<'s>>,
    /// The next real token, read ahead to place insertions before it.
    lookahead: Option<Spanned<'s>>,
    /// Tokens to insert (zero-width) before the first real token at or after their
    /// offset, sorted by offset; used by the parser's repair of fatal errors.
    insertions: Vec<(usize, Token<'s>)>,
    next_insertion: usize,
    /// How many more times [`Lexer::previous_token_end`] may re-lex (it is O(n)).
    relex_budget: std::cell::Cell<u32>,
    /// End offsets of the error tokens returned so far (a parse error right after one
    /// is a consequence of the lexical error and is not reported).
    error_ends: Vec<u32>,
    /// An unterminated comment ran to the end of the input.
    comment_to_end: bool,
    /// Blocks open at the current token (openers minus closers, never below zero).
    block_depth: u32,
    /// Blocks open inside a dropped too-deep block; tokens are dropped while non-zero.
    dropped_depth: u32,
    /// The previous token was `WAIT` (so a `FOR` is `WAIT FOR`, which opens no block).
    after_wait: bool,
    /// `ARRAY`/`LIST` type constructors since the last `;` (`ARRAY … OF ARRAY … OF …`).
    type_chain: u32,
    /// Dropping one too-deep `ARRAY …`/`LIST` constructor, up to and including its `OF`.
    dropping_type: bool,
    /// E0017 was reported.
    depth_reported: bool,
    /// Lexical diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl fmt::Debug for Lexer<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Lexer")
            .field("file", &self.file)
            .field("mode", &self.mode)
            .field("offset", &self.inner.span().end)
            .finish_non_exhaustive()
    }
}

impl<'s> Lexer<'s> {
    /// A lexer over `src`, reporting into `file`.
    pub fn new(file: FileId, src: &'s str, mode: Mode) -> Lexer<'s> {
        Lexer::with_insertions(file, src, mode, &[])
    }

    /// A lexer that also returns `insertions` (offset, token), each as a zero-width token
    /// before the first real token starting at or after its offset (or at the end).
    pub fn with_insertions(
        file: FileId,
        src: &'s str,
        mode: Mode,
        insertions: &[(usize, Token<'s>)],
    ) -> Lexer<'s> {
        Lexer {
            inner: Token::lexer(src).spanned(),
            file,
            mode,
            started: false,
            pending: None,
            lookahead: None,
            insertions: insertions.to_vec(),
            next_insertion: 0,
            relex_budget: std::cell::Cell::new(RELEX_BUDGET),
            error_ends: Vec::new(),
            comment_to_end: false,
            block_depth: 0,
            dropped_depth: 0,
            after_wait: false,
            type_chain: 0,
            dropping_type: false,
            depth_reported: false,
            diagnostics: Vec::new(),
        }
    }

    /// The end of the last token before `offset` (a token start), found by lexing the
    /// text before it again; `None` at the start of the file, off a character boundary,
    /// or once the per-file budget of re-lexing (for "expected `;` here") is spent.
    /// Keeping every token end instead would cost memory on every correct file.
    pub fn previous_token_end(&self, offset: usize) -> Option<usize> {
        let budget = self.relex_budget.get();
        if budget == 0 {
            return None;
        }
        self.relex_budget.set(budget - 1);
        let before = self.inner.source().get(..offset)?;
        Token::lexer(before).spanned().map(|(_, r)| r.end).last()
    }

    /// The end of the last lexical error token ending at or before `offset`.
    pub fn error_token_end_before(&self, offset: usize) -> Option<usize> {
        let i = self.error_ends.partition_point(|&e| e as usize <= offset);
        i.checked_sub(1)
            .and_then(|i| self.error_ends.get(i))
            .map(|&e| e as usize)
    }

    /// The text being lexed.
    pub fn source(&self) -> &'s str {
        self.inner.source()
    }

    /// True when an unterminated comment swallowed the rest of the input.
    pub fn comment_reached_end(&self) -> bool {
        self.comment_to_end
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    /// The next raw token with errors reported, before invalid-character merging.
    fn next_raw(&mut self) -> Option<(usize, Result<Token<'s>, LexError>, usize)> {
        let (tok, range) = self.inner.next()?;
        Some((range.start, tok, range.end))
    }

    fn report(&mut self, err: LexError, start: usize, end: usize) {
        let span = self.span(start, end);
        let opener = self.span(
            start,
            start
                + if err == LexError::UnterminatedParenComment {
                    2
                } else {
                    1
                },
        );
        if matches!(
            err,
            LexError::UnterminatedBraceComment | LexError::UnterminatedParenComment
        ) {
            self.comment_to_end = true;
        }
        let d = match err {
            LexError::InvalidChar => {
                let text = self.inner.source().get(start..end).unwrap_or("");
                let shown: String = text.chars().flat_map(char::escape_debug).collect();
                let what = if text.chars().count() == 1 {
                    format!("invalid character `{shown}`")
                } else {
                    format!("invalid characters `{shown}`")
                };
                Diagnostic::error(codes::E0001, what.clone())
                    .with_primary(span, "not part of any IRL token")
                    .with_help("remove it; comments are written `{ … }` or `(* … *)`")
            }
            LexError::UnterminatedBraceComment => {
                Diagnostic::error(codes::E0002, "unterminated comment")
                    .with_primary(opener, "this `{` is never closed")
                    .with_note("comments do not nest; a comment ends at the first `}`")
                    .with_help("add `}` where the comment ends")
            }
            LexError::UnterminatedParenComment => {
                Diagnostic::error(codes::E0002, "unterminated comment")
                    .with_primary(opener, "this `(*` is never closed")
                    .with_note("comments do not nest; a comment ends at the first `*)`")
                    .with_help("add `*)` where the comment ends")
            }
            LexError::UnterminatedString => Diagnostic::error(codes::E0003, "unterminated string")
                .with_primary(opener, "this string is never closed on its line")
                .with_help(
                    "add `\"` at the end of the string (write `\"\"` for a quote inside it)",
                ),
            LexError::BadCharLiteral => {
                Diagnostic::error(codes::E0004, "malformed character literal")
                    .with_primary(span, "expected one character between `'` and `'`")
                    .with_help(
                        "write a character as `'c'`, a text of several characters as `\"text\"`",
                    )
            }
            LexError::IntOverflow => Diagnostic::error(codes::E0005, "integer literal too large")
                .with_primary(span, "does not fit in 64 bits")
                .with_note("the largest INT is 9223372036854775807")
                .with_help("write it as a REAL (`1.0E19`) if a real number is meant"),
            LexError::RealOverflow => Diagnostic::error(codes::E0006, "real literal too large")
                .with_primary(span, "overflows a 64-bit float to infinity")
                .with_note("the largest REAL is about 1.8E308"),
        };
        self.diagnostics.push(d);
    }

    /// The next token for the parser, with every lexical problem already reported.
    fn next_token(&mut self) -> Option<Spanned<'s>> {
        if !self.started {
            self.started = true;
            let t = match self.mode {
                Mode::Program => Token::StartProgram,
                Mode::DataList => Token::StartDataList,
            };
            return Some((0, t, 0));
        }
        if self.lookahead.is_none() {
            self.lookahead = self.next_within_depth();
        }
        if let Some(&(at, tok)) = self.insertions.get(self.next_insertion) {
            let before = self.lookahead.as_ref().is_none_or(|(s, _, _)| at <= *s);
            if before {
                self.next_insertion += 1;
                let at = at.min(self.inner.source().len());
                return Some((at, tok, at));
            }
        }
        let t = self.lookahead.take()?;
        if t.1 == Token::Error {
            self.error_ends.push(u32::try_from(t.2).unwrap_or(u32::MAX));
        }
        Some(t)
    }

    /// The next real token, dropping blocks nested deeper than [`MAX_BLOCK_DEPTH`] whole
    /// (from the opener that goes too deep to its matching closer).
    fn next_within_depth(&mut self) -> Option<Spanned<'s>> {
        loop {
            let t = self.next_real()?;
            if self.dropping_type {
                // Drop the constructor up to its `OF`, so the type is read as the same
                // chain without it (`ARRAY [..] OF` × the limit, then the element type).
                self.dropping_type = t.1 != Token::Of && t.1 != Token::Semi;
                if t.1 != Token::Semi {
                    continue;
                }
            }
            match t.1 {
                Token::Semi => self.type_chain = 0,
                Token::Array | Token::List => {
                    self.type_chain += 1;
                    if self.type_chain > MAX_BLOCK_DEPTH {
                        self.report_depth(t.0, t.2, "this type constructor is not read");
                        self.dropping_type = true;
                        continue;
                    }
                }
                _ => {}
            }
            let delta = if self.after_wait && t.1 == Token::For {
                0
            } else {
                block_delta(&t.1)
            };
            self.after_wait = t.1 == Token::Wait;
            if self.dropped_depth > 0 {
                match delta {
                    1 => self.dropped_depth += 1,
                    -1 => self.dropped_depth -= 1,
                    _ => {}
                }
                continue;
            }
            match delta {
                1 if self.block_depth >= MAX_BLOCK_DEPTH => {
                    self.report_depth(t.0, t.2, "this block is not read");
                    self.dropped_depth = 1;
                    continue;
                }
                1 => self.block_depth += 1,
                -1 => self.block_depth = self.block_depth.saturating_sub(1),
                _ => {}
            }
            return Some(t);
        }
    }

    /// Report E0017 once per file.
    fn report_depth(&mut self, start: usize, end: usize, label: &str) {
        if self.depth_reported {
            return;
        }
        self.depth_reported = true;
        let span = self.span(start, end);
        self.diagnostics.push(
            Diagnostic::error(codes::E0017, "blocks or types nested too deeply")
                .with_primary(span, label)
                .with_note(format!(
                    "at most {MAX_BLOCK_DEPTH} blocks, and {MAX_BLOCK_DEPTH} nested ARRAY/LIST types, may be open at once"
                ))
                .with_help("move the inner part into a procedure, or name inner types with TYPE"),
        );
    }

    /// The next token of the source, lexical errors reported and invalid runs merged.
    fn next_real(&mut self) -> Option<Spanned<'s>> {
        if let Some(p) = self.pending.take() {
            return Some(p);
        }
        let (start, tok, end) = self.next_raw()?;
        match tok {
            Err(LexError::InvalidChar) => {
                // Merge a run of adjacent invalid characters into one token and one report.
                let mut last = end;
                let mut after = None;
                while let Some((s, t, e)) = self.next_raw() {
                    if s == last && t == Err(LexError::InvalidChar) {
                        last = e;
                    } else {
                        after = Some((s, t, e));
                        break;
                    }
                }
                self.report(LexError::InvalidChar, start, last);
                if let Some((s, t, e)) = after {
                    self.pending = Some(self.finish_raw(s, t, e));
                }
                Some((start, Token::Error, last))
            }
            other => Some(self.finish_raw(start, other, end)),
        }
    }

    /// Turn a raw token read ahead into a parser token (reporting its error, if any).
    fn finish_raw(
        &mut self,
        start: usize,
        tok: Result<Token<'s>, LexError>,
        end: usize,
    ) -> Spanned<'s> {
        match tok {
            Ok(Token::SpacedAssign) => {
                let span = self.span(start, end);
                self.diagnostics.push(
                    Diagnostic::warning(codes::W0001, "`:` and `=` written apart")
                        .with_primary(span, "read as `:=`")
                        .with_fix("write the assignment as `:=`", span, ":="),
                );
                (start, Token::Assign, end)
            }
            Ok(Token::Ident(s)) if self.mode == Mode::DataList => {
                if s.eq_ignore_ascii_case("DATALIST") {
                    (start, Token::DataList, end)
                } else if s.eq_ignore_ascii_case("ENDDATALIST") {
                    (start, Token::EndDataList, end)
                } else {
                    (start, Token::Ident(s), end)
                }
            }
            Ok(t) => (start, t, end),
            Err(e) => {
                self.report(e, start, end);
                (start, Token::Error, end)
            }
        }
    }
}

/// +1 for a token that opens a block, -1 for one that closes it. Brackets are not
/// counted here: expressions have their own depth limit in the parser (E0016), which
/// keeps the statement around a too-deep expression.
fn block_delta(t: &Token<'_>) -> i8 {
    match t {
        Token::If
        | Token::While
        | Token::Repeat
        | Token::For
        | Token::Case
        | Token::Record
        | Token::Procedure
        | Token::Function => 1,
        Token::EndIf
        | Token::EndWhile
        | Token::Until
        | Token::EndFor
        | Token::EndCase
        | Token::EndRecord
        | Token::EndProcedure
        | Token::EndFunction => -1,
        _ => 0,
    }
}

impl<'s> Iterator for Lexer<'s> {
    type Item = Result<Spanned<'s>, LexError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.next_token().map(Ok)
    }
}

/// Turn the text of a string literal (between its quotes) into its value: `""` → `"`.
pub fn unescape_string(raw: &str) -> String {
    raw.replace("\"\"", "\"")
}

#[cfg(test)]
mod tests {
    use super::*;
    use irl_diagnostics::Severity;

    /// The tokens of `src` (without the start token) and the lexer's diagnostics.
    fn lex(src: &str) -> (Vec<Token<'_>>, Vec<Diagnostic>) {
        let mut lx = Lexer::new(FileId(0), src, Mode::Program);
        let mut toks = Vec::new();
        for item in lx.by_ref() {
            match item {
                Ok((_, t, _)) => toks.push(t),
                Err(e) => panic!("the adapter never fails, got {e:?}"),
            }
        }
        assert_eq!(toks.first(), Some(&Token::StartProgram));
        toks.remove(0);
        (toks, lx.diagnostics)
    }

    fn spans(src: &str) -> Vec<(usize, usize)> {
        Lexer::new(FileId(0), src, Mode::Program)
            .skip(1)
            .filter_map(Result::ok)
            .map(|(s, _, e)| (s, e))
            .collect()
    }

    #[test]
    fn keywords_are_case_insensitive_and_exactly_the_reserved_words() {
        let (t, d) = lex("PROGRAM program PrOgRaM EndIf move_inc");
        assert_eq!(
            t,
            vec![
                Token::Program,
                Token::Program,
                Token::Program,
                Token::EndIf,
                Token::MoveInc
            ]
        );
        assert!(d.is_empty());
        // not reserved: identifiers
        let (t, _) = lex("INC SPEED FILE INT POSITION base DATALIST");
        assert!(t.iter().all(|t| matches!(t, Token::Ident(_))), "{t:?}");
        // every keyword of the baseline lexes as a keyword
        let words = "PROGRAM ENDPROGRAM BEGIN CONST TYPE VAR PROCEDURE ENDPROCEDURE FUNCTION \
            ENDFUNCTION RETURN IF THEN ELSE ENDIF WHILE DO ENDWHILE REPEAT UNTIL FOR TO BY \
            ENDFOR CASE OF ENDCASE ARRAY RECORD ENDRECORD LIST AND OR XOR NOT DIV MOD TRUE \
            FALSE MOVE MOVE_INC PTP LIN CIRCLE WITH WAIT SEC PAUSE HALT GOTO INPUT OUTPUT AT";
        let (t, _) = lex(words);
        assert_eq!(t.len(), words.split_whitespace().count());
        for (tok, word) in t.iter().zip(words.split_whitespace()) {
            assert_eq!(tok.fixed_text(), Some(word));
        }
    }

    #[test]
    fn identifiers_keep_their_spelling() {
        let (t, _) = lex("taking_up _x A1 endiff");
        assert_eq!(
            t,
            vec![
                Token::Ident("taking_up"),
                Token::Ident("_x"),
                Token::Ident("A1"),
                Token::Ident("endiff")
            ]
        );
    }

    #[test]
    fn numbers_and_ranges() {
        let (t, d) = lex("0 42 1.5 2E3 1.0e-3 7e+2 1..3");
        assert_eq!(
            t,
            vec![
                Token::Int(0),
                Token::Int(42),
                Token::Real(1.5),
                Token::Real(2000.0),
                Token::Real(0.001),
                Token::Real(700.0),
                Token::Int(1),
                Token::DotDot,
                Token::Int(3)
            ]
        );
        assert!(d.is_empty());
        // `1.` is INT then `.`; `1E` is INT then an identifier
        let (t, _) = lex("1.x 1Ex");
        assert_eq!(
            t,
            vec![
                Token::Int(1),
                Token::Dot,
                Token::Ident("x"),
                Token::Int(1),
                Token::Ident("Ex")
            ]
        );
    }

    #[test]
    fn integer_overflow_is_a_diagnostic() {
        let (t, d) = lex("9223372036854775807 9223372036854775808");
        assert_eq!(t, vec![Token::Int(i64::MAX), Token::Error]);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, codes::E0005);
        assert_eq!(d[0].primary_span(), Some(Span::new(FileId(0), 20, 39)));
    }

    #[test]
    fn real_overflow_is_a_diagnostic() {
        let (t, d) = lex("1.0E308 1.0E309 9e99999");
        assert_eq!(t, vec![Token::Real(1.0e308), Token::Error, Token::Error]);
        assert_eq!(d.len(), 2);
        assert!(d.iter().all(|d| d.code == codes::E0006));
    }

    #[test]
    fn strings_and_chars() {
        let (t, d) = lex(r#""" "a ""b"" c" 'x' ''' ''''"#);
        assert_eq!(
            t,
            vec![
                Token::Str(""),
                Token::Str(r#"a ""b"" c"#),
                Token::Char('x'),
                Token::Char('\''),
                Token::Char('\'')
            ]
        );
        assert!(d.is_empty());
        assert_eq!(unescape_string(r#"a ""b"" c"#), r#"a "b" c"#);
        let (t, _) = lex("'é'");
        assert_eq!(t, vec![Token::Char('é')]);
    }

    #[test]
    fn unterminated_string_stops_at_line_end() {
        let (t, d) = lex("\"abc\nx");
        assert_eq!(t, vec![Token::Error, Token::Ident("x")]);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, codes::E0003);
        assert_eq!(d[0].primary_span(), Some(Span::new(FileId(0), 0, 1)));
    }

    #[test]
    fn malformed_char_literal() {
        let (t, d) = lex("'ab' x");
        assert_eq!(t[0], Token::Error);
        assert_eq!(d[0].code, codes::E0004);
        let (_, d) = lex("'");
        assert_eq!(d[0].code, codes::E0004);
    }

    #[test]
    fn operators_and_punctuation() {
        let (t, d) = lex(":= : ; , . .. ( ) [ ] + - * / = <> < <= > >=");
        assert_eq!(
            t,
            vec![
                Token::Assign,
                Token::Colon,
                Token::Semi,
                Token::Comma,
                Token::Dot,
                Token::DotDot,
                Token::LParen,
                Token::RParen,
                Token::LBracket,
                Token::RBracket,
                Token::Plus,
                Token::Minus,
                Token::Star,
                Token::Slash,
                Token::Eq,
                Token::Ne,
                Token::Lt,
                Token::Le,
                Token::Gt,
                Token::Ge
            ]
        );
        assert!(d.is_empty());
    }

    #[test]
    fn spaced_assignment_is_read_as_assign_with_a_warning_and_fix() {
        let src = "R_ACC: = 300.0; x :\t = 1; top:\n y";
        let (t, d) = lex(src);
        assert_eq!(
            t,
            vec![
                Token::Ident("R_ACC"),
                Token::Assign,
                Token::Real(300.0),
                Token::Semi,
                Token::Ident("x"),
                Token::Assign,
                Token::Int(1),
                Token::Semi,
                Token::Ident("top"),
                Token::Colon,
                Token::Ident("y")
            ]
        );
        assert_eq!(d.len(), 2);
        assert!(
            d.iter()
                .all(|d| d.code == codes::W0001 && d.severity == Severity::Warning)
        );
        let fix = d[0].fix.as_ref().map(|f| (f.span, f.replacement.as_str()));
        assert_eq!(fix, Some((Span::new(FileId(0), 5, 8), ":=")));
        // a newline between `:` and `=` is not accepted as `:=`
        let (t, _) = lex("a :\n= b");
        assert_eq!(t[1], Token::Colon);
        assert_eq!(t[2], Token::Eq);
    }

    #[test]
    fn comments_are_skipped_and_do_not_nest() {
        let (t, d) = lex("a { x } b (* y *) c (* (* z *) d { { } e");
        assert_eq!(
            t,
            vec![
                Token::Ident("a"),
                Token::Ident("b"),
                Token::Ident("c"),
                Token::Ident("d"),
                Token::Ident("e")
            ]
        );
        assert!(d.is_empty());
        // `(*)` opens a comment; `*)` alone is `*` then `)`
        let (t, _) = lex("(*)*) *)");
        assert_eq!(t, vec![Token::Star, Token::RParen]);
    }

    #[test]
    fn unterminated_comments_are_labelled_at_the_opener() {
        let (t, d) = lex("a { never closed");
        assert_eq!(t, vec![Token::Ident("a"), Token::Error]);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, codes::E0002);
        assert_eq!(d[0].primary_span(), Some(Span::new(FileId(0), 2, 3)));
        let (_, d) = lex("b\n (* open");
        assert_eq!(d[0].code, codes::E0002);
        assert_eq!(d[0].primary_span(), Some(Span::new(FileId(0), 3, 5)));
    }

    #[test]
    fn invalid_characters_become_one_error_token_per_run() {
        let (t, d) = lex("a @#$ b ? c\u{0}\u{7}é");
        assert_eq!(
            t,
            vec![
                Token::Ident("a"),
                Token::Error,
                Token::Ident("b"),
                Token::Error,
                Token::Ident("c"),
                Token::Error
            ]
        );
        assert_eq!(d.len(), 3);
        assert!(d.iter().all(|d| d.code == codes::E0001));
        assert!(d[0].message.contains("@#$"), "{}", d[0].message);
        // spans lie on character boundaries
        let src = "é€x";
        for (s, e) in spans(src) {
            assert!(src.is_char_boundary(s) && src.is_char_boundary(e));
        }
    }

    #[test]
    fn datalist_words_are_keywords_only_in_datalist_mode() {
        let (t, _) = lex("DATALIST x ENDDATALIST");
        assert_eq!(t[0], Token::Ident("DATALIST"));
        let toks: Vec<Token<'_>> = Lexer::new(FileId(0), "datalist x EndDataList", Mode::DataList)
            .filter_map(Result::ok)
            .map(|(_, t, _)| t)
            .collect();
        assert_eq!(
            toks,
            vec![
                Token::StartDataList,
                Token::DataList,
                Token::Ident("x"),
                Token::EndDataList
            ]
        );
    }

    #[test]
    fn insertions_come_before_the_token_at_their_offset() {
        let toks: Vec<(usize, Token<'_>, usize)> = Lexer::with_insertions(
            FileId(0),
            "a b",
            Mode::Program,
            &[(2, Token::Semi), (9, Token::EndIf)],
        )
        .filter_map(Result::ok)
        .collect();
        assert_eq!(
            toks,
            vec![
                (0, Token::StartProgram, 0),
                (0, Token::Ident("a"), 1),
                (2, Token::Semi, 2),
                (2, Token::Ident("b"), 3),
                (3, Token::EndIf, 3)
            ]
        );
    }

    #[test]
    fn display_names_tokens_for_messages() {
        assert_eq!(Token::EndIf.to_string(), "`ENDIF`");
        assert_eq!(Token::Ident("x").to_string(), "`x`");
        assert_eq!(Token::Error.to_string(), "invalid token");
    }
}
