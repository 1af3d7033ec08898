//! Running the generated parser: the state its actions use, the grouping of declaration
//! pieces into sections, and repair of errors the grammar cannot recover from.
//!
//! Invariants:
//! - [`parse_file`] never fails and never panics: it always returns a tree (possibly with
//!   `Error` nodes, or empty) and the diagnostics, sorted by position.
//! - Expression ids are handed out by [`State::expr`] only, so they are unique and
//!   `< expr_count`.
//! - A fatal parse error (one that `!` recovery cannot absorb: recovery has then skipped
//!   to the end of the file) is reported once; the parse is re-run with a closing token
//!   inserted at the end of the file (zero-width span), at most [`MAX_REPAIRS`] times,
//!   so a truncated file still yields everything before the cut. Repairs are silent
//!   after the first report at the same place.

use crate::ast::*;
use crate::codes;
use crate::errors;
use crate::lexer::{LexError, Lexer, Mode, Token};
use irl_diagnostics::{Diagnostic, FileId, Span};
use lalrpop_util::{ErrorRecovery, ParseError};

/// The deepest expression nesting the parser builds (see [`State::expr`]).
pub const MAX_EXPR_DEPTH: u16 = 1000;

/// How many tokens the parser may insert to repair fatal errors in one file.
pub const MAX_REPAIRS: usize = 16;

/// What the grammar's start rule produces.
#[derive(Debug)]
pub enum ParsedFile {
    /// A program file.
    Program(Program),
    /// A data list file.
    DataList(DataList),
}

/// The section keywords, as declaration pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SectionKeyword {
    /// `CONST`
    Const,
    /// `VAR`
    Var,
    /// `TYPE`
    Type,
}

/// One piece of a declaration list, before it is grouped into sections.
#[derive(Debug)]
pub enum DeclPiece {
    /// `CONST`, `VAR` or `TYPE`: opens a section.
    Keyword(SectionKeyword, Span),
    /// A declaration group (belongs to a `VAR` or `CONST` section).
    Group(DeclGroup),
    /// `name = Type ;` (belongs to a `TYPE` section).
    TypeDecl(TypeDecl),
    /// A procedure or function: closes the open section.
    Routine(Routine),
    /// A piece that could not be read.
    Error(Span),
}

/// An identifier as the parser carries it (a slice and its offsets: no allocation, and
/// small, which keeps the parser's symbol stack cheap to move).
#[derive(Clone, Copy, Debug)]
pub struct Name<'s> {
    text: &'s str,
    start: u32,
    end: u32,
}

impl<'s> Name<'s> {
    /// The identifier `text` at `l..r`.
    pub fn new(text: &'s str, l: usize, r: usize) -> Name<'s> {
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        Name {
            text,
            start: clamp(l),
            end: clamp(r),
        }
    }
}

/// The parts of a motion after `MOVE [INC]`: kind, via point, target, parameters.
pub type MoveBody = (MotionKind, Option<Expr>, Expr, Vec<MotionParam>);

/// A boxed statement whose span the enclosing grammar rule fills in.
pub fn stmt(kind: StmtKind) -> Box<Stmt> {
    Box::new(Stmt {
        kind,
        span: Span::point(FileId(0), 0),
    })
}

/// Recovered parse errors, as lalrpop hands them to `!` actions.
pub type Recovered<'s> = ErrorRecovery<usize, Token<'s>, LexError>;

/// The mutable state the grammar's actions use.
#[derive(Debug)]
pub struct State<'s> {
    file: FileId,
    next_expr: u32,
    /// Nesting depth of each expression so far, by id (bounded by [`MAX_EXPR_DEPTH`]).
    depths: Vec<u16>,
    /// The too-deep nesting was reported (once per file).
    reported_depth: bool,
    /// Errors recovered by `!`, converted to diagnostics after the parse.
    pub recovered: Vec<Recovered<'s>>,
    /// Where text after the end of the file's construct starts and ends.
    pub trailing: Option<Span>,
    /// Diagnostics raised by actions (misplaced declarations, `MOVE xyz`, …).
    pub diagnostics: Vec<Diagnostic>,
}

impl<'s> State<'s> {
    /// A fresh state for one parse of `file`.
    pub fn new(file: FileId) -> State<'s> {
        State {
            file,
            next_expr: 0,
            depths: Vec::new(),
            reported_depth: false,
            recovered: Vec::new(),
            trailing: None,
            diagnostics: Vec::new(),
        }
    }

    /// The span `l..r` in this file.
    pub fn span(&self, l: usize, r: usize) -> Span {
        Span::new(self.file, l, r)
    }

    /// An identifier spelled `s` at `l..r`.
    pub fn ident(&self, s: &str, l: usize, r: usize) -> Ident {
        Ident::new(s, self.span(l, r))
    }

    /// The AST identifier of a parsed name.
    pub fn name(&self, n: Name<'_>) -> Ident {
        Ident::new(n.text, self.span(n.start as usize, n.end as usize))
    }

    /// A new (boxed) expression with the next id. An expression nested deeper than
    /// [`MAX_EXPR_DEPTH`] becomes an error node (reported once), so later phases that
    /// recurse over the tree (and dropping it) never exhaust the stack.
    pub fn expr(&mut self, kind: ExprKind, l: usize, r: usize) -> Box<Expr> {
        let depth_of = |e: &Expr| self.depths.get(e.id.index()).copied().unwrap_or(0);
        let inner = match &kind {
            ExprKind::Field { base, .. } => depth_of(base),
            ExprKind::Index { base, indices } => {
                indices.iter().map(depth_of).fold(depth_of(base), u16::max)
            }
            ExprKind::Call { args, .. } | ExprKind::Aggregate(args) => {
                args.iter().map(depth_of).max().unwrap_or(0)
            }
            ExprKind::Unary { operand, .. } | ExprKind::Paren(operand) => depth_of(operand),
            ExprKind::Binary { lhs, rhs, .. } => depth_of(lhs).max(depth_of(rhs)),
            _ => 0,
        };
        let (kind, depth) = if inner >= MAX_EXPR_DEPTH {
            if !self.reported_depth {
                self.reported_depth = true;
                self.diagnostics.push(
                    Diagnostic::error(codes::E0016, "expression nested too deeply")
                        .with_primary(
                            self.span(l, r),
                            format!("more than {MAX_EXPR_DEPTH} levels"),
                        )
                        .with_help("split the expression with intermediate variables"),
                );
            }
            (ExprKind::Error, 1)
        } else {
            (kind, inner + 1)
        };
        let id = ExprId(self.next_expr);
        self.next_expr = self.next_expr.saturating_add(1);
        self.depths.push(depth);
        Box::new(Expr {
            id,
            kind,
            span: self.span(l, r),
        })
    }

    /// `a op b` at `l..r`.
    pub fn binary(
        &mut self,
        op: BinaryOp,
        a: Box<Expr>,
        b: Box<Expr>,
        l: usize,
        r: usize,
    ) -> Box<Expr> {
        self.expr(ExprKind::Binary { op, lhs: a, rhs: b }, l, r)
    }

    /// Keep a recovered error for reporting.
    pub fn recover(&mut self, e: Recovered<'s>) {
        self.recovered.push(e);
    }

    /// Record text after the end of the program or data list.
    pub fn trailing(&mut self, l: usize, r: usize) {
        if self.trailing.is_none() {
            self.trailing = Some(self.span(l, r));
        }
    }

    /// `- lit` as a `CASE` label; a negated character is reported.
    pub fn negated_case_const(&mut self, lit: CaseLit, l: usize, r: usize) -> CaseConst {
        let span = self.span(l, r);
        if let CaseLit::Char(c) = lit {
            self.diagnostics.push(
                Diagnostic::error(codes::E0015, "a character label cannot be negated")
                    .with_primary(span, format!("`-` before the character `'{c}'`"))
                    .with_fix("remove the `-`", span, format!("'{}'", c.escape_debug())),
            );
        }
        CaseConst {
            negated: true,
            lit,
            span,
        }
    }

    /// A motion statement from its parts.
    pub fn motion(&mut self, incremental: bool, (kind, via, target, params): MoveBody) -> MoveStmt {
        MoveStmt {
            incremental,
            kind,
            via,
            target,
            params,
        }
    }

    /// `MOVE word kind …`: `word` must be `INC`.
    pub fn motion_with_word(&mut self, word: Ident, body: MoveBody) -> MoveStmt {
        let inc = word.is("INC");
        if !inc {
            self.diagnostics.push(
                Diagnostic::error(
                    codes::E0014,
                    format!(
                        "expected `INC`, `PTP`, `LIN` or `CIRCLE`, found `{}`",
                        word.name
                    ),
                )
                .with_primary(word.span, "not a motion keyword")
                .with_note("a motion is `MOVE [INC] PTP|LIN|CIRCLE target [parameters] ;`"),
            );
        }
        self.motion(inc, body)
    }

    /// Group declaration pieces into sections (see the module documentation of
    /// [`crate::ast`]); a group or type definition outside its section is reported once
    /// and kept in an implicit section of the right kind, so later phases still see it.
    pub fn sections(&mut self, pieces: Vec<DeclPiece>) -> Vec<Decl> {
        let mut decls = Vec::new();
        let mut current: Option<SectionKeyword> = None;
        let mut open: Option<Decl> = None;
        for piece in pieces {
            match piece {
                DeclPiece::Keyword(k, span) => {
                    decls.extend(open.take());
                    current = Some(k);
                    open = Some(match k {
                        SectionKeyword::Const => Decl::Const(Section {
                            groups: Vec::new(),
                            span,
                        }),
                        SectionKeyword::Var => Decl::Var(Section {
                            groups: Vec::new(),
                            span,
                        }),
                        SectionKeyword::Type => Decl::Type(TypeSection {
                            decls: Vec::new(),
                            span,
                        }),
                    });
                }
                DeclPiece::Group(g) => {
                    if !matches!(current, Some(SectionKeyword::Var | SectionKeyword::Const)) {
                        self.diagnostics.push(misplaced_group(&g, current));
                        decls.extend(open.take());
                        current = Some(SectionKeyword::Var);
                    }
                    match &mut open {
                        Some(Decl::Var(s) | Decl::Const(s)) => {
                            s.span = s.span.to(g.span);
                            s.groups.push(g);
                        }
                        _ => {
                            decls.extend(open.take());
                            let section = Section {
                                span: g.span,
                                groups: vec![g],
                            };
                            open = Some(match current {
                                Some(SectionKeyword::Const) => Decl::Const(section),
                                _ => Decl::Var(section),
                            });
                        }
                    }
                }
                DeclPiece::TypeDecl(t) => {
                    if current != Some(SectionKeyword::Type) {
                        self.diagnostics.push(misplaced_type(&t));
                        decls.extend(open.take());
                        current = Some(SectionKeyword::Type);
                    }
                    match &mut open {
                        Some(Decl::Type(s)) => {
                            s.span = s.span.to(t.span);
                            s.decls.push(t);
                        }
                        _ => {
                            decls.extend(open.take());
                            open = Some(Decl::Type(TypeSection {
                                span: t.span,
                                decls: vec![t],
                            }));
                        }
                    }
                }
                DeclPiece::Routine(r) => {
                    decls.extend(open.take());
                    current = None;
                    decls.push(Decl::Routine(r));
                }
                DeclPiece::Error(span) => {
                    decls.extend(open.take());
                    decls.push(Decl::Error(span));
                }
            }
        }
        decls.extend(open.take());
        decls
    }
}

fn misplaced_group(g: &DeclGroup, current: Option<SectionKeyword>) -> Diagnostic {
    let place = match current {
        Some(SectionKeyword::Type) => "in a `TYPE` section",
        _ => "outside a `VAR` or `CONST` section",
    };
    let at = Span::point(g.span.file, g.span.start as usize);
    Diagnostic::error(codes::E0013, format!("declaration group {place}"))
        .with_primary(g.span, "this declares variables")
        .with_fix("start a variable section with `VAR`", at, "VAR ")
}

fn misplaced_type(t: &TypeDecl) -> Diagnostic {
    let at = Span::point(t.span.file, t.span.start as usize);
    Diagnostic::error(codes::E0013, "type definition outside a `TYPE` section")
        .with_primary(t.span, "`name = Type ;` defines a type")
        .with_fix("start a type section with `TYPE`", at, "TYPE ")
}

/// The closing or placeholder tokens a repair may insert, most useful first.
const REPAIR_TOKENS: &[(&str, Token<'static>)] = &[
    ("\";\"", Token::Semi),
    ("\")\"", Token::RParen),
    ("\"]\"", Token::RBracket),
    ("\"ENDRECORD\"", Token::EndRecord),
    ("\"ENDIF\"", Token::EndIf),
    ("\"ENDWHILE\"", Token::EndWhile),
    ("\"ENDFOR\"", Token::EndFor),
    ("\"ENDCASE\"", Token::EndCase),
    ("\"UNTIL\"", Token::Until),
    ("\"ENDPROCEDURE\"", Token::EndProcedure),
    ("\"ENDFUNCTION\"", Token::EndFunction),
    ("\"BEGIN\"", Token::Begin),
    ("\"ENDPROGRAM\"", Token::EndProgram),
    ("\"ENDDATALIST\"", Token::EndDataList),
    ("\"invalid token\"", Token::Error),
    ("\"THEN\"", Token::Then),
    ("\"DO\"", Token::Do),
    ("\"OF\"", Token::Of),
    ("\"TO\"", Token::To),
    ("\"SEC\"", Token::Sec),
    ("\":\"", Token::Colon),
    ("\":=\"", Token::Assign),
    ("\"..\"", Token::DotDot),
    ("\"=\"", Token::Eq),
    ("\"PTP\"", Token::Ptp),
    ("\"identifier\"", Token::Ident("")),
];

/// Where a fatal error happened (the end of the file for an unexpected end).
fn error_position(err: &ParseError<usize, Token<'_>, LexError>, eof: usize) -> usize {
    match err {
        ParseError::UnrecognizedToken {
            token: (l, _, _), ..
        }
        | ParseError::ExtraToken { token: (l, _, _) } => *l,
        ParseError::InvalidToken { location } => *location,
        ParseError::UnrecognizedEof { .. } | ParseError::User { .. } => eof,
    }
}

/// Which token to insert to get past a fatal error, if any token helps.
fn repair(err: &ParseError<usize, Token<'_>, LexError>) -> Option<Token<'static>> {
    let expected = match err {
        ParseError::UnrecognizedEof { expected, .. }
        | ParseError::UnrecognizedToken { expected, .. } => expected,
        _ => return None,
    };
    // Where a statement may start, `;` is an empty statement and repairs nothing.
    let statement_place = expected.iter().any(|e| e == "\"IF\"");
    REPAIR_TOKENS
        .iter()
        .filter(|(name, _)| !(statement_place && *name == "\";\""))
        .find(|(name, _)| expected.iter().any(|e| e == name))
        .map(|&(_, t)| t)
}

/// Parse one file of the given kind: never fails, never panics.
pub fn parse_file(file: FileId, src: &str, mode: Mode) -> (Option<ParsedFile>, Vec<Diagnostic>) {
    let parser = crate::irl::FileParser::new();
    let mut insertions: Vec<(usize, Token<'static>)> = Vec::new();
    let mut repair_diags: Vec<Diagnostic> = Vec::new();
    let mut reported_at: Vec<usize> = Vec::new();
    loop {
        let mut lexer = Lexer::with_insertions(file, src, mode, &insertions);
        let mut st = State::new(file);
        let result = parser.parse(&mut st, &mut lexer);
        // The diagnostics of the pass that ends the loop (earlier passes only differ by
        // the fatal error they hit, which `repair_diags` keeps).
        let finish = |lexer: &mut Lexer<'_>, st: &mut State<'_>, repair_diags: Vec<Diagnostic>| {
            let mut diags = std::mem::take(&mut lexer.diagnostics);
            for e in &st.recovered {
                diags.extend(errors::parse_error(file, src, &e.error, lexer));
            }
            diags.append(&mut st.diagnostics);
            if let Some(span) = st.trailing {
                diags.push(errors::trailing_text(span, mode));
            }
            diags.extend(repair_diags);
            sort(&mut diags);
            diags
        };
        match result {
            Ok(parsed) => {
                let mut parsed = *parsed;
                match &mut parsed {
                    ParsedFile::Program(p) => p.expr_count = st.next_expr,
                    ParsedFile::DataList(d) => d.expr_count = st.next_expr,
                }
                let diags = finish(&mut lexer, &mut st, repair_diags);
                return (Some(parsed), diags);
            }
            Err(err) => {
                let at = error_position(&err, src.len());
                let fix = if insertions.len() < MAX_REPAIRS {
                    repair(&err)
                } else {
                    None
                };
                // An unterminated comment runs to the end of the file: the end of file
                // the parser then meets is no second error.
                let swallowed = at == src.len() && lexer.comment_reached_end();
                if !reported_at.contains(&at) && !swallowed {
                    reported_at.push(at);
                    repair_diags.extend(errors::parse_error(file, src, &err, &lexer));
                }
                match fix {
                    // A fatal error means `!` recovery already skipped to the end of the
                    // file, so the missing closer goes there, after the earlier ones.
                    Some(tok) => insertions.push((src.len(), tok)),
                    None => {
                        let diags = finish(&mut lexer, &mut st, repair_diags);
                        return (None, diags);
                    }
                }
            }
        }
    }
}

fn sort(diags: &mut Vec<Diagnostic>) {
    diags.sort_by_key(|d| d.primary_span().map_or(0, |s| s.start));
    diags.dedup();
}
