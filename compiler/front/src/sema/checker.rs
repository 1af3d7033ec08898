//! The checker's state, name lookup, declarations and the order of the pass.
//!
//! The pass runs in this order, each step in source order:
//! 1. the data list (its item types are predefined types and types built from them);
//! 2. program-level declarations: types, constants, variables and signals, routine
//!    signatures (so routines may be called before their declaration);
//! 3. each routine's locals and body, then the main body;
//! 4. the unused-variable warnings.
//!
//! Invariants: `self.exprs` is the side table of the file being checked (the program's,
//! or the data list's while it is checked); `reads`/`writes` have one entry per symbol.

use super::codes;
use super::flow::{BodyFlow, DefState};
use super::suggest;
use super::symbols::{
    Owner, Predefined, PredefinedNames, RoutineId, RoutineInfo, Scope, Symbol, SymbolId, SymbolKind,
};
use super::types::{Field, TypeId, TypeKind, TypeTable};
use super::value::Value;
use super::{CheckedProgram, ExprInfo, NameRef, SemaConfig};
use irl_diagnostics::{Diagnostic, Span};
use irl_syntax::ast::{
    self, Decl, DeclGroup, Expr, ExprKind, GroupType, Ident, RoutineKind, Section, SignalDirection,
    TypeExpr,
};
use std::collections::HashMap;

/// What a name found by [`Checker::lookup`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Found {
    Symbol(SymbolId),
    Predefined(Predefined),
}

/// Which scope a declaration goes into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ScopeSel {
    Program,
    Local,
    DataList,
}

pub(super) struct Checker {
    pub types: TypeTable,
    pub symbols: Vec<Symbol>,
    pub routines: Vec<RoutineInfo>,
    pub globals: Vec<SymbolId>,
    pub program_labels: Vec<SymbolId>,
    pub datalist_items: Vec<SymbolId>,
    pub program_scope: Scope,
    pub datalist_scope: Scope,
    /// The current routine's parameters and locals (None in the main body).
    pub local_scope: Option<Scope>,
    pub routine_scopes: Vec<Scope>,
    pub current_routine: Option<RoutineId>,
    pub predefined: PredefinedNames,
    pub exprs: Vec<ExprInfo>,
    pub names: HashMap<Span, NameRef>,
    pub diags: Vec<Diagnostic>,
    pub config: SemaConfig,
    pub reads: Vec<u32>,
    pub writes: Vec<u32>,
    /// Signals by direction and port, for the one-signal-per-port rule.
    pub ports: HashMap<(SignalDirection, i64), SymbolId>,
    /// Definite-assignment state of the body being checked.
    pub def: DefState,
    /// Labels and blocks of the body being checked.
    pub body_flow: BodyFlow,
}

impl Checker {
    fn new(config: &SemaConfig, expr_count: u32) -> Checker {
        Checker {
            types: TypeTable::new(config.main_axes, config.add_axes),
            symbols: Vec::new(),
            routines: Vec::new(),
            globals: Vec::new(),
            program_labels: Vec::new(),
            datalist_items: Vec::new(),
            program_scope: Scope::default(),
            datalist_scope: Scope::default(),
            local_scope: None,
            routine_scopes: Vec::new(),
            current_routine: None,
            predefined: PredefinedNames::new(),
            exprs: vec![ExprInfo::default(); expr_count as usize],
            names: HashMap::new(),
            diags: Vec::new(),
            config: config.clone(),
            reads: Vec::new(),
            writes: Vec::new(),
            ports: HashMap::new(),
            def: DefState::default(),
            body_flow: BodyFlow::default(),
        }
    }

    pub(super) fn run(
        program: &ast::Program,
        datalist: Option<&ast::DataList>,
        config: &SemaConfig,
    ) -> (CheckedProgram, Vec<Diagnostic>) {
        let mut c = Checker::new(config, program.expr_count);
        let mut datalist_exprs = Vec::new();
        if let Some(dl) = datalist {
            let program_exprs = std::mem::replace(
                &mut c.exprs,
                vec![ExprInfo::default(); dl.expr_count as usize],
            );
            c.check_datalist(dl);
            datalist_exprs = std::mem::replace(&mut c.exprs, program_exprs);
        }
        for d in &program.decls {
            c.declare_program_decl(d);
        }
        let mut next_routine = 0u32;
        for d in &program.decls {
            if let Decl::Routine(r) = d {
                c.check_routine_body(r, RoutineId(next_routine));
                next_routine += 1;
            }
        }
        c.current_routine = None;
        c.local_scope = None;
        c.check_body(&program.body, Owner::Program);
        let globals = c.globals.clone();
        c.warn_unused(&globals);
        let mut diags = std::mem::take(&mut c.diags);
        diags.sort_by_key(|d| d.primary_span().map(|s| (s.file, s.start)));
        let checked = CheckedProgram {
            types: c.types,
            symbols: c.symbols,
            routines: c.routines,
            globals: c.globals,
            labels: c.program_labels,
            datalist_items: c.datalist_items,
            exprs: c.exprs,
            datalist_exprs,
            names: c.names,
            config: c.config,
        };
        (checked, diags)
    }

    // ----- diagnostics ---------------------------------------------------------------

    pub fn report(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    // ----- side tables ---------------------------------------------------------------

    pub fn info_mut(&mut self, e: &Expr) -> Option<&mut ExprInfo> {
        self.exprs.get_mut(e.id.index())
    }

    pub fn info(&self, e: &Expr) -> ExprInfo {
        self.exprs.get(e.id.index()).copied().unwrap_or_default()
    }

    pub fn set_type(&mut self, e: &Expr, ty: TypeId) -> TypeId {
        if let Some(i) = self.info_mut(e) {
            i.ty = ty;
        }
        ty
    }

    // ----- symbols -------------------------------------------------------------------

    pub fn symbol(&self, id: SymbolId) -> Option<&Symbol> {
        self.symbols.get(id.index())
    }

    pub fn add_symbol(&mut self, name: &Ident, kind: SymbolKind) -> SymbolId {
        let id = SymbolId(self.symbols.len() as u32);
        self.symbols.push(Symbol {
            name: name.name.clone(),
            span: name.span,
            kind,
        });
        self.reads.push(0);
        self.writes.push(0);
        id
    }

    /// Declare `name` in `scope`: a new symbol, and a duplicate-declaration error when the
    /// scope already has the name (the first declaration stays the one found).
    pub fn declare(&mut self, name: &Ident, kind: SymbolKind, scope: ScopeSel) -> SymbolId {
        let id = self.add_symbol(name, kind);
        if name.key.is_empty() {
            return id;
        }
        let target = match scope {
            ScopeSel::Program => &mut self.program_scope,
            ScopeSel::DataList => &mut self.datalist_scope,
            ScopeSel::Local => match self.local_scope.as_mut() {
                Some(s) => s,
                None => &mut self.program_scope,
            },
        };
        if let Err(first) = target.insert(&name.key, id) {
            self.report_duplicate(name, first);
            // Never found by lookup: no unused warning on top of the duplicate.
            if let Some(r) = self.reads.get_mut(id.index()) {
                *r = 1;
            }
        }
        id
    }

    pub fn report_duplicate(&mut self, name: &Ident, first: SymbolId) {
        let (what, span) = match self.symbol(first) {
            Some(s) => (s.describe(), s.span),
            None => ("name", name.span),
        };
        self.report(
            Diagnostic::error(
                codes::DUPLICATE,
                format!("`{}` is declared twice in the same scope", name.name),
            )
            .with_primary(name.span, "declared again here")
            .with_secondary(span, format!("first declared here as a {what}"))
            .with_help("rename one of them or remove the second declaration"),
        );
    }

    /// Find `key` in the current routine, the program, the data list, then the
    /// predefined names.
    pub fn lookup(&self, key: &str) -> Option<Found> {
        if let Some(s) = self.local_scope.as_ref().and_then(|s| s.get(key)) {
            return Some(Found::Symbol(s));
        }
        if let Some(s) = self.program_scope.get(key) {
            return Some(Found::Symbol(s));
        }
        if let Some(s) = self.datalist_scope.get(key) {
            return Some(Found::Symbol(s));
        }
        self.predefined.get(key).map(Found::Predefined)
    }

    /// A "did you mean" candidate for the unknown `name` among the names `accept`ed.
    pub fn suggestion(&self, name: &str, accept: fn(&Checker, Found) -> bool) -> Option<String> {
        let mut candidates: Vec<&str> = Vec::new();
        let scopes = [
            self.local_scope.as_ref(),
            Some(&self.program_scope),
            Some(&self.datalist_scope),
        ];
        for scope in scopes.into_iter().flatten() {
            for id in scope.ids() {
                if let Some(s) = self.symbol(id)
                    && accept(self, Found::Symbol(id))
                {
                    candidates.push(&s.name);
                }
            }
        }
        for key in self.predefined.keys() {
            if let Some(p) = self.predefined.get(key)
                && accept(self, Found::Predefined(p))
            {
                candidates.push(key);
            }
        }
        // Deterministic choice among equally close names.
        candidates.sort_unstable();
        suggest::best(name, candidates).map(str::to_string)
    }

    pub fn report_undeclared(
        &mut self,
        name: &Ident,
        what: &str,
        accept: fn(&Checker, Found) -> bool,
    ) {
        let mut d = Diagnostic::error(
            codes::UNDECLARED,
            format!("cannot find {what} `{}` in this scope", name.name),
        )
        .with_primary(name.span, "not declared");
        match self.suggestion(&name.name, accept) {
            Some(s) => {
                d = d.with_fix(format!("a similar name exists: `{s}`"), name.span, s);
            }
            None if what == "value" => {
                d = d.with_help("declare it in a VAR section, or add it to the data list");
            }
            None => {}
        }
        self.report(d);
    }

    pub fn is_value(&self, f: Found) -> bool {
        match f {
            Found::Symbol(id) => matches!(
                self.symbol(id).map(|s| &s.kind),
                Some(
                    SymbolKind::Variable { .. }
                        | SymbolKind::Param { .. }
                        | SymbolKind::Signal { .. }
                        | SymbolKind::Constant { .. }
                        | SymbolKind::DataItem { .. }
                )
            ),
            Found::Predefined(Predefined::SystemVar(_)) => true,
            _ => false,
        }
    }

    pub fn is_type_name(&self, f: Found) -> bool {
        match f {
            Found::Symbol(id) => {
                matches!(self.symbol(id).map(|s| &s.kind), Some(SymbolKind::Type(_)))
            }
            Found::Predefined(Predefined::Type(_)) => true,
            _ => false,
        }
    }

    pub fn is_callable(&self, f: Found) -> bool {
        match f {
            Found::Symbol(id) => matches!(
                self.symbol(id).map(|s| &s.kind),
                Some(SymbolKind::Routine(_) | SymbolKind::Type(_))
            ),
            Found::Predefined(Predefined::Builtin(_) | Predefined::Type(_)) => true,
            _ => false,
        }
    }

    // ----- types ---------------------------------------------------------------------

    /// The type a type expression denotes (ERROR after a reported problem).
    pub fn resolve_type(&mut self, t: &TypeExpr) -> TypeId {
        match t {
            TypeExpr::Named(name) => match self.lookup(&name.key) {
                Some(Found::Symbol(id)) => match self.symbol(id).map(|s| (&s.kind, s.span)) {
                    Some((SymbolKind::Type(t), _)) => *t,
                    Some((_, decl)) => {
                        let what = self.symbol(id).map_or("name", |s| s.describe());
                        self.report(
                            Diagnostic::error(
                                codes::NOT_A_TYPE,
                                format!("`{}` is a {what}, not a type", name.name),
                            )
                            .with_primary(name.span, "expected a type")
                            .with_secondary(decl, "declared here"),
                        );
                        TypeId::ERROR
                    }
                    None => TypeId::ERROR,
                },
                Some(Found::Predefined(Predefined::Type(t))) => t,
                _ => {
                    let mut d = Diagnostic::error(
                        codes::NOT_A_TYPE,
                        format!("cannot find type `{}`", name.name),
                    )
                    .with_primary(name.span, "not a type");
                    if let Some(s) = self.suggestion(&name.name, Checker::is_type_name) {
                        d = d.with_fix(format!("a similar type exists: `{s}`"), name.span, s);
                    }
                    self.report(d);
                    TypeId::ERROR
                }
            },
            TypeExpr::Array { bounds, elem, .. } => {
                let mut dims = Vec::with_capacity(bounds.len());
                let mut ok = true;
                for b in bounds {
                    let lo = self.constant_int(&b.lo, "an array bound");
                    let hi = self.constant_int(&b.hi, "an array bound");
                    match (lo, hi) {
                        (Some(lo), Some(hi)) if lo <= hi => dims.push((lo, hi)),
                        (Some(lo), Some(hi)) => {
                            ok = false;
                            self.report(
                                Diagnostic::error(
                                    codes::BAD_BOUNDS,
                                    format!("array bounds {lo}..{hi} are empty"),
                                )
                                .with_primary(b.span, "the lower bound is above the upper bound")
                                .with_help(format!("write {hi}..{lo}")),
                            );
                        }
                        _ => ok = false,
                    }
                }
                let elem = self.resolve_type(elem);
                if ok {
                    self.types.array(dims, elem)
                } else {
                    TypeId::ERROR
                }
            }
            TypeExpr::Record { fields, .. } => {
                let mut out: Vec<Field> = Vec::new();
                let mut seen: HashMap<&str, Span> = HashMap::new();
                for g in fields {
                    let ty = self.resolve_type(&g.ty);
                    for n in &g.names {
                        if let Some(first) = seen.get(n.key.as_str()) {
                            self.report(
                                Diagnostic::error(
                                    codes::DUPLICATE,
                                    format!("field `{}` is declared twice in this record", n.name),
                                )
                                .with_primary(n.span, "declared again here")
                                .with_secondary(*first, "first declared here"),
                            );
                            continue;
                        }
                        seen.insert(&n.key, n.span);
                        out.push(Field {
                            name: n.name.clone(),
                            ty,
                        });
                    }
                }
                self.types.record(None, out)
            }
            TypeExpr::List { elem, .. } => {
                let elem = self.resolve_type(elem);
                self.types.list(elem)
            }
            TypeExpr::Error(_) => TypeId::ERROR,
        }
    }

    /// Check `e` as a constant INT and fold it; reports and returns None otherwise.
    pub fn constant_int(&mut self, e: &Expr, what: &str) -> Option<i64> {
        if !self.expect(e, TypeId::INT, what) {
            return None;
        }
        match self.fold_reporting(e) {
            Some(Value::Int(v)) => Some(v),
            Some(_) => None,
            None => {
                self.report_not_constant(e, what);
                None
            }
        }
    }

    pub fn report_not_constant(&mut self, e: &Expr, what: &str) {
        if self.info(e).ty.is_error() || matches!(e.kind, ExprKind::Error) {
            return;
        }
        self.report(
            Diagnostic::error(
                codes::NOT_CONSTANT,
                format!("{what} must be a constant expression"),
            )
            .with_primary(e.span, "not known at compile time")
            .with_help("use literals, CONST names and operators on them"),
        );
    }

    // ----- declarations --------------------------------------------------------------

    fn check_datalist(&mut self, dl: &ast::DataList) {
        let mut prev: Option<TypeId> = None;
        for g in &dl.groups {
            let ty = match self.group_type(g, prev) {
                Some(t) => t,
                None => continue,
            };
            prev = Some(ty);
            if let Some(dir) = g.direction {
                self.report(
                    Diagnostic::error(codes::SIGNAL_TYPE, "a data list cannot declare signals")
                        .with_primary(dir.span, "signals belong in the program's VAR section"),
                );
            }
            for item in &g.items {
                let value = match &item.init {
                    Some(init) => {
                        if self.expect(init, ty, "a data-list item") {
                            let v = self.fold_reporting(init);
                            if v.is_none() {
                                self.report_not_constant(init, "a data-list value");
                            }
                            v
                        } else {
                            None
                        }
                    }
                    None => {
                        self.report(
                            Diagnostic::error(
                                codes::NOT_CONSTANT,
                                format!("data-list item `{}` has no value", item.name.name),
                            )
                            .with_primary(item.name.span, "needs `:= value`")
                            .with_help("data-list items are taught values: give each one"),
                        );
                        None
                    }
                };
                if let Some(port) = &item.port {
                    self.report(
                        Diagnostic::error(codes::SIGNAL_PORT, "`AT` is only for signals")
                            .with_primary(port.span, "a data-list item has no port"),
                    );
                }
                let id = self.declare(
                    &item.name,
                    SymbolKind::DataItem { ty, value },
                    ScopeSel::DataList,
                );
                self.datalist_items.push(id);
            }
        }
    }

    /// The type of a group (resolving a continuation to `prev`); None for an error group.
    fn group_type(&mut self, g: &DeclGroup, prev: Option<TypeId>) -> Option<TypeId> {
        match &g.ty {
            GroupType::Given(t) => Some(self.resolve_type(t)),
            GroupType::Continued => match prev {
                Some(t) => Some(t),
                None => {
                    self.report(
                        Diagnostic::error(codes::NOT_A_TYPE, "this group has no type")
                            .with_primary(g.span, "nothing to continue")
                            .with_help("write the type first: `INT : a, b;`"),
                    );
                    Some(TypeId::ERROR)
                }
            },
            GroupType::Error => None,
        }
    }

    fn declare_program_decl(&mut self, d: &Decl) {
        match d {
            Decl::Const(s) => self.declare_section(s, true, Owner::Program),
            Decl::Var(s) => self.declare_section(s, false, Owner::Program),
            Decl::Type(t) => self.declare_types(t, ScopeSel::Program),
            Decl::Routine(r) => self.declare_routine(r),
            Decl::Error(_) => {}
            _ => {}
        }
    }

    pub fn declare_types(&mut self, t: &ast::TypeSection, scope: ScopeSel) {
        for td in &t.decls {
            let ty = self.resolve_type(&td.ty);
            self.types.name_record(ty, &td.name.name);
            let id = self.declare(&td.name, SymbolKind::Type(ty), scope);
            if scope == ScopeSel::Program {
                self.globals.push(id);
            }
        }
    }

    /// Declare the items of a CONST or VAR section.
    pub fn declare_section(&mut self, s: &Section, is_const: bool, owner: Owner) {
        let scope = match owner {
            Owner::Program => ScopeSel::Program,
            Owner::Routine(_) => ScopeSel::Local,
        };
        // The direction continues with the type (`again at 2;` stays an INPUT).
        let mut prev: Option<(TypeId, Option<ast::Direction>)> = None;
        for g in &s.groups {
            let ty = match self.group_type(g, prev.map(|p| p.0)) {
                Some(t) => t,
                None => continue,
            };
            let direction = match g.ty {
                GroupType::Continued => prev.and_then(|p| p.1),
                _ => g.direction,
            };
            prev = Some((ty, direction));
            if let Some(dir) = direction {
                self.declare_signals(g, ty, dir, owner, is_const);
                continue;
            }
            for item in &g.items {
                if let Some(port) = &item.port {
                    self.report(
                        Diagnostic::error(codes::SIGNAL_PORT, "`AT` is only for signals")
                            .with_primary(port.span, "a port on a plain variable")
                            .with_help("declare it in an `INPUT` or `OUTPUT` group"),
                    );
                }
                let id = if is_const {
                    let value = self.constant_value(item, ty);
                    self.declare(&item.name, SymbolKind::Constant { owner, ty, value }, scope)
                } else {
                    if let Some(init) = &item.init {
                        self.expect(init, ty, "an initial value");
                    }
                    self.declare(
                        &item.name,
                        SymbolKind::Variable {
                            owner,
                            ty,
                            has_init: item.init.is_some(),
                        },
                        scope,
                    )
                };
                match owner {
                    Owner::Program => self.globals.push(id),
                    Owner::Routine(r) => {
                        if let Some(info) = self.routines.get_mut(r.index()) {
                            info.locals.push(id);
                        }
                    }
                }
            }
        }
    }

    fn constant_value(&mut self, item: &ast::DeclItem, ty: TypeId) -> Option<Value> {
        let Some(init) = &item.init else {
            self.report(
                Diagnostic::error(
                    codes::NOT_CONSTANT,
                    format!("constant `{}` has no value", item.name.name),
                )
                .with_primary(item.name.span, "needs `:= value`"),
            );
            return None;
        };
        if !self.expect(init, ty, "a constant") {
            return None;
        }
        let v = self.fold_reporting(init);
        if v.is_none() {
            self.report_not_constant(init, "a constant's value");
        }
        v
    }

    fn declare_signals(
        &mut self,
        g: &DeclGroup,
        ty: TypeId,
        dir: ast::Direction,
        owner: Owner,
        is_const: bool,
    ) {
        if owner != Owner::Program || is_const {
            self.report(
                Diagnostic::error(
                    codes::SIGNAL_TYPE,
                    "signals are declared in the program's VAR section",
                )
                .with_primary(dir.span, "not allowed here"),
            );
        } else if !matches!(
            ty,
            TypeId::BOOL | TypeId::INT | TypeId::REAL | TypeId::ERROR
        ) && !matches!(g.ty, GroupType::Continued)
        {
            let span = match &g.ty {
                GroupType::Given(t) => t.span(),
                _ => g.span,
            };
            let shown = self.types.display(ty);
            self.report(
                Diagnostic::error(
                    codes::SIGNAL_TYPE,
                    format!("a signal cannot have type {shown}"),
                )
                .with_primary(span, "not BOOL, INT or REAL")
                .with_note("signals are BOOL (digital), INT (a group of bits) or REAL (analog)"),
            );
        }
        for item in &g.items {
            if let (Some(init), SignalDirection::Input) = (&item.init, dir.kind) {
                self.report(
                    Diagnostic::error(
                        codes::WRITE_INPUT,
                        "an INPUT signal cannot be given a value",
                    )
                    .with_primary(init.span, "inputs are read from the controller"),
                );
            } else if let Some(init) = &item.init {
                self.expect(init, ty, "a signal's initial value");
            }
            let port = item.port.as_ref().and_then(|p| self.signal_port(p));
            let id = self.declare(
                &item.name,
                SymbolKind::Signal {
                    direction: dir.kind,
                    ty,
                    port,
                },
                ScopeSel::Program,
            );
            self.globals.push(id);
            if let (Some(port), Some(p)) = (port, &item.port) {
                if let Some(&first) = self.ports.get(&(dir.kind, port)) {
                    let first_span = self.symbol(first).map_or(item.name.span, |s| s.span);
                    let first_name = self.symbol(first).map_or(String::new(), |s| s.name.clone());
                    let dir_name = match dir.kind {
                        SignalDirection::Input => "input",
                        SignalDirection::Output => "output",
                    };
                    self.report(
                        Diagnostic::error(
                            codes::PORT_TAKEN,
                            format!("{dir_name} port {port} is already used by `{first_name}`"),
                        )
                        .with_primary(p.span, "second signal on this port")
                        .with_secondary(first_span, "first signal on the port")
                        .with_help("give each signal of one direction its own port"),
                    );
                } else {
                    self.ports.insert((dir.kind, port), id);
                }
            }
        }
    }

    fn signal_port(&mut self, p: &Expr) -> Option<i64> {
        let v = self.constant_int(p, "a port number")?;
        if v < 1 {
            self.report(
                Diagnostic::error(codes::SIGNAL_PORT, format!("port {v} does not exist"))
                    .with_primary(p.span, "ports are numbered from 1"),
            );
            return None;
        }
        Some(v)
    }

    fn declare_routine(&mut self, r: &ast::Routine) {
        let rid = RoutineId(self.routines.len() as u32);
        let result = match (&r.kind, &r.return_type) {
            (RoutineKind::Function, Some(t)) => self.resolve_type(t),
            (RoutineKind::Function, None) => TypeId::ERROR,
            _ => TypeId::VOID,
        };
        let symbol = self.declare(&r.name, SymbolKind::Routine(rid), ScopeSel::Program);
        self.globals.push(symbol);
        self.routines.push(RoutineInfo {
            symbol,
            kind: r.kind,
            params: Vec::new(),
            result,
            locals: Vec::new(),
            labels: Vec::new(),
        });
        let mut scope = Scope::default();
        let mut params = Vec::new();
        for g in &r.params {
            let ty = self.resolve_type(&g.ty);
            for n in &g.names {
                let id = self.add_symbol(
                    n,
                    SymbolKind::Param {
                        routine: rid,
                        index: params.len(),
                        ty,
                        by_ref: g.by_ref,
                    },
                );
                if let Err(first) = scope.insert(&n.key, id) {
                    self.report_duplicate(n, first);
                }
                params.push(id);
            }
        }
        if let Some(info) = self.routines.get_mut(rid.index()) {
            info.params = params;
        }
        self.routine_scopes.push(scope);
    }

    fn check_routine_body(&mut self, r: &ast::Routine, rid: RoutineId) {
        self.current_routine = Some(rid);
        self.local_scope = Some(
            self.routine_scopes
                .get(rid.index())
                .cloned()
                .unwrap_or_default(),
        );
        for d in &r.decls {
            match d {
                Decl::Const(s) => self.declare_section(s, true, Owner::Routine(rid)),
                Decl::Var(s) => self.declare_section(s, false, Owner::Routine(rid)),
                Decl::Type(t) => self.declare_types(t, ScopeSel::Local),
                Decl::Routine(inner) => self.report(
                    Diagnostic::error(codes::NESTED_ROUTINE, "routines cannot be nested")
                        .with_primary(inner.name.span, "declared inside another routine")
                        .with_help("move it to program level; it can still be called from here"),
                ),
                _ => {}
            }
        }
        self.check_body(&r.body, Owner::Routine(rid));
        if r.kind == RoutineKind::Function
            && super::flow::falls_through(&r.body)
            && !self
                .routines
                .get(rid.index())
                .is_some_and(|i| i.result.is_error())
        {
            self.report(
                Diagnostic::error(
                    codes::MISSING_RETURN,
                    format!(
                        "function `{}` can end without returning a value",
                        r.name.name
                    ),
                )
                .with_primary(r.name.span, "not every path returns")
                .with_secondary(
                    Span::point(r.span.file, r.span.end as usize),
                    "the end of the function is reachable",
                )
                .with_help("add `RETURN value;` before ENDFUNCTION"),
            );
        }
        let locals = self
            .routines
            .get(rid.index())
            .map(|i| i.locals.clone())
            .unwrap_or_default();
        self.warn_unused(&locals);
    }

    /// W0101 for each variable of `ids` that is never read.
    fn warn_unused(&mut self, ids: &[SymbolId]) {
        for &id in ids {
            let Some(s) = self.symbol(id) else { continue };
            if !matches!(s.kind, SymbolKind::Variable { .. }) || s.name.starts_with('_') {
                continue;
            }
            if self.reads.get(id.index()).copied().unwrap_or(0) > 0 {
                continue;
            }
            let written = self.writes.get(id.index()).copied().unwrap_or(0) > 0;
            let (msg, label) = if written {
                (
                    format!("variable `{}` is assigned but never read", s.name),
                    "assigned but never read",
                )
            } else {
                (format!("unused variable `{}`", s.name), "never used")
            };
            let d = Diagnostic::warning(codes::UNUSED, msg)
                .with_primary(s.span, label)
                .with_fix(
                    "remove it, or prefix its name with `_` if it is there on purpose",
                    s.span,
                    format!("_{}", s.name),
                );
            self.report(d);
        }
    }

    /// The record or array kind of a type, cloned out of the table (cheap: small vectors).
    pub fn kind(&self, t: TypeId) -> TypeKind {
        self.types.kind(t).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use irl_diagnostics::SourceMap;

    fn check(src: &str, dl: &str) -> (CheckedProgram, Vec<Diagnostic>) {
        let mut map = SourceMap::new();
        let f = map.add("t.irl", src);
        let g = map.add("t.irld", dl);
        let (p, _) = irl_syntax::parse_program(f, src);
        let (d, _) = irl_syntax::parse_datalist(g, dl);
        Checker::run(&p, Some(&d), &SemaConfig::default())
    }

    #[test]
    fn lookup_order_is_local_program_datalist_predefined() {
        let src = "PROGRAM t;\nVAR INT : pt := 1;\nPROCEDURE q;\nVAR REAL : pt;\nBEGIN\n  pt := 1.5;\n  WRITELN(pt);\nENDPROCEDURE\nBEGIN\n  q;\n  WRITELN(pt, other);\nENDPROGRAM\n";
        let dl = "DATALIST t;\n  POSE : pt := ((1, 2, 3), ORIZYX(0, 0, 0));\n  INT : other := 2;\nENDDATALIST\n";
        let (c, diags) = check(src, dl);
        assert!(diags.is_empty(), "{diags:?}");
        let kinds: Vec<&SymbolKind> = c
            .exprs
            .iter()
            .filter_map(|e| match e.resolution {
                super::super::Resolution::Symbol(id) => c.symbol(id).map(|s| &s.kind),
                _ => None,
            })
            .collect();
        // WRITELN(pt) in q reads the local REAL, WRITELN(pt, other) the global INT and
        // the data-list item.
        assert!(kinds.iter().any(|k| matches!(
            k,
            SymbolKind::Variable {
                owner: Owner::Routine(_),
                ty: TypeId::REAL,
                ..
            }
        )));
        assert!(kinds.iter().any(|k| matches!(
            k,
            SymbolKind::Variable {
                owner: Owner::Program,
                ty: TypeId::INT,
                ..
            }
        )));
        assert!(kinds.iter().any(|k| matches!(
            k,
            SymbolKind::DataItem {
                ty: TypeId::INT,
                ..
            }
        )));
    }

    #[test]
    fn diagnostics_come_sorted_by_position() {
        let src = "PROGRAM t;\nVAR INT : a, b;\nBEGIN\n  a := TRUE;\n  b := 1.5;\n  WRITELN(zz);\nENDPROGRAM\n";
        let (_, diags) = check(src, "DATALIST t;\nENDDATALIST\n");
        let starts: Vec<u32> = diags
            .iter()
            .filter_map(|d| d.primary_span())
            .map(|s| s.start)
            .collect();
        let mut sorted = starts.clone();
        sorted.sort_unstable();
        assert_eq!(starts, sorted);
        assert!(diags.len() >= 3);
    }
}
