//! The printer: one declaration or instruction per line, blocks indented by two spaces,
//! the IRL location of an instruction at the end of its line (`@line:col[file:start..end]`).

use crate::arena::Handle;
use crate::inst::*;
use crate::module::*;
use crate::types::{Type, builtin};
use std::fmt::Write;

/// The text form of `m`.
pub fn print(m: &Module) -> String {
    let mut p = Printer {
        m,
        out: String::new(),
        routine: None,
    };
    p.module();
    p.out
}

/// A type as the text form writes it.
pub fn type_string(m: &Module, h: Handle<Type>) -> String {
    match m.ty(h) {
        None => format!("?type{}", h.index()),
        Some(t) => {
            if let Some(k) = t.keyword() {
                return k.to_string();
            }
            match t {
                Type::Array { elem, dims } => {
                    let d: Vec<String> =
                        dims.iter().map(|d| format!("{}..{}", d.lo, d.hi)).collect();
                    format!("array[{}] of {}", d.join(", "), type_string(m, *elem))
                }
                Type::List { elem } => format!("list of {}", type_string(m, *elem)),
                Type::Record { name, .. } => name.clone(),
                _ => "?".into(),
            }
        }
    }
}

pub(crate) fn escape_char(c: char, quote: char, out: &mut String) {
    match c {
        '\\' => out.push_str("\\\\"),
        '\n' => out.push_str("\\n"),
        '\t' => out.push_str("\\t"),
        '\r' => out.push_str("\\r"),
        c if c == quote => {
            out.push('\\');
            out.push(c);
        }
        c if c.is_control() => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
        c => out.push(c),
    }
}

pub(crate) fn real_string(x: f64) -> String {
    format!("{x:?}")
}

pub(crate) fn literal_string(l: &Literal) -> String {
    match l {
        Literal::Bool(b) => b.to_string(),
        Literal::Int(i) => i.to_string(),
        Literal::Real(x) => real_string(*x),
        Literal::Char(c) => {
            let mut s = String::from("'");
            escape_char(*c, '\'', &mut s);
            s.push('\'');
            s
        }
        Literal::Str(v) => string_literal(v),
    }
}

pub(crate) fn string_literal(v: &str) -> String {
    let mut s = String::from("\"");
    for c in v.chars() {
        escape_char(c, '"', &mut s);
    }
    s.push('"');
    s
}

pub(crate) fn const_value_string(v: &ConstValue) -> String {
    match v {
        ConstValue::Bool(b) => literal_string(&Literal::Bool(*b)),
        ConstValue::Int(i) => i.to_string(),
        ConstValue::Real(x) => real_string(*x),
        ConstValue::Char(c) => literal_string(&Literal::Char(*c)),
        ConstValue::Str(s) => string_literal(s),
        ConstValue::Quat(q) => format!(
            "quat({}, {}, {}, {})",
            real_string(q[0]),
            real_string(q[1]),
            real_string(q[2]),
            real_string(q[3])
        ),
        ConstValue::Aggregate(items) => {
            let v: Vec<String> = items.iter().map(const_value_string).collect();
            format!("{{{}}}", v.join(", "))
        }
    }
}

fn reals(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| real_string(*x)).collect();
    format!("{{{}}}", s.join(", "))
}

struct Printer<'a> {
    m: &'a Module,
    out: String,
    routine: Option<&'a Routine>,
}

impl<'a> Printer<'a> {
    fn line(&mut self, indent: usize, text: &str) {
        for _ in 0..indent {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn ty(&self, h: Handle<Type>) -> String {
        type_string(self.m, h)
    }

    fn module(&mut self) {
        let m = self.m;
        self.line(0, &format!("module {}", m.name));
        for s in &m.sources {
            self.line(0, &format!("source {} {}", s.file, string_literal(&s.name)));
        }
        self.out.push('\n');
        self.spec();
        let mut first = true;
        for (h, t) in m.types.iter().skip(builtin::COUNT) {
            if first {
                self.out.push('\n');
                first = false;
            }
            match t {
                Type::Record { name, fields } => {
                    let f: Vec<String> = fields
                        .iter()
                        .map(|f| format!("{}: {}", f.name, self.ty(f.ty)))
                        .collect();
                    self.line(0, &format!("record {} {{ {} }}", name, f.join(", ")));
                }
                _ => self.line(0, &format!("type {}", self.ty(h))),
            }
        }
        if !m.constants.is_empty() {
            self.out.push('\n');
        }
        for (h, c) in m.constants.iter() {
            let kw = if c.data_item { "data" } else { "const" };
            let text = format!(
                "{kw} {}: {} = {}",
                self.const_name(h),
                self.ty(c.ty),
                const_value_string(&c.value)
            );
            self.line(0, &text);
        }
        if !m.globals.is_empty() {
            self.out.push('\n');
        }
        for (_, g) in m.globals.iter() {
            let ty = self.ty(g.ty);
            let text = match &g.kind {
                GlobalKind::Variable { init } => {
                    let mut s = format!("var ${}: {ty}", g.name);
                    if let Some(v) = init {
                        s.push_str(&format!(" = {}", const_value_string(v)));
                    }
                    s
                }
                GlobalKind::Signal(sig) => {
                    let dir = match sig.direction {
                        Direction::Input => "input",
                        Direction::Output => "output",
                    };
                    let mut s = format!("{dir} ${}: {ty} port {}", g.name, sig.port);
                    if let Some(n) = &sig.controller_name {
                        s.push(' ');
                        s.push_str(&string_literal(n));
                    }
                    s
                }
                GlobalKind::System { var, init } => {
                    let mut s = format!("sysvar ${}: {ty}", var.name());
                    if let Some(v) = init {
                        s.push_str(&format!(" = {}", const_value_string(v)));
                    }
                    s
                }
            };
            self.line(0, &text);
        }
        for (_, r) in m.routines.iter() {
            self.out.push('\n');
            self.routine(r);
        }
    }

    fn spec(&mut self) {
        let s = &self.m.spec;
        self.line(0, "spec {");
        let robot = match &s.robot {
            RobotRef::Library(n) => format!("robot library {}", string_literal(n)),
            RobotRef::File(n) => format!("robot file {}", string_literal(n)),
        };
        self.line(1, &robot);
        self.line(1, &format!("axes {} {}", s.main_axes, s.add_axes));
        for (i, l) in s.joint_limits.iter().enumerate() {
            let text = format!(
                "limit {} {} {}",
                i + 1,
                real_string(l.lower),
                real_string(l.upper)
            );
            self.line(1, &text);
        }
        let d = &s.defaults;
        self.line(1, &format!("speed {}", real_string(d.speed)));
        self.line(1, &format!("speed_ori {}", real_string(d.speed_ori)));
        self.line(1, &format!("speed_ptp {}", reals(&d.speed_ptp)));
        self.line(1, &format!("acc {}", real_string(d.acc)));
        self.line(1, &format!("acc_ptp {}", reals(&d.acc_ptp)));
        self.line(1, &format!("c_ptp {}", real_string(d.c_ptp)));
        self.line(1, &format!("c_cp {}", real_string(d.c_cp)));
        self.line(1, &format!("tool {}", const_value_string(&d.tool)));
        self.line(1, &format!("base {}", const_value_string(&d.base)));
        for io in &s.io {
            let dir = match io.direction {
                Direction::Input => "input",
                Direction::Output => "output",
            };
            let text = format!("io {dir} {} {}", io.port, string_literal(&io.name));
            self.line(1, &text);
        }
        self.line(0, "}");
    }

    fn const_name(&self, h: Handle<Constant>) -> String {
        match self.m.constants.get(h).and_then(|c| c.name.as_ref()) {
            Some(n) => format!("#{n}"),
            None => format!("#{}", h.index()),
        }
    }

    fn routine(&mut self, r: &'a Routine) {
        self.routine = Some(r);
        let params: Vec<String> = r
            .params
            .iter()
            .map(|(_, p)| {
                let by = if p.mode == PassMode::ByRef {
                    "ref "
                } else {
                    ""
                };
                format!("{by}%{}: {}", p.name, self.ty(p.ty))
            })
            .collect();
        let (kw, ret) = match r.kind {
            RoutineKind::Main => ("main", String::new()),
            RoutineKind::Procedure => ("proc", String::new()),
            RoutineKind::Function { ret } => ("func", format!(" -> {}", self.ty(ret))),
        };
        self.line(
            0,
            &format!("{kw} {}({}){ret} {{", r.name, params.join(", ")),
        );
        for (_, l) in r.locals.iter() {
            let text = format!("local %{}: {}", l.name, self.ty(l.ty));
            self.line(1, &text);
        }
        for (h, t) in r.temps.iter() {
            let text = format!("temp %{}: {}", h.index(), self.ty(t.ty));
            self.line(1, &text);
        }
        self.block(&r.body, 1);
        self.line(0, "}");
        self.routine = None;
    }

    fn place(&self, p: &Place) -> String {
        let r = self.routine;
        match p {
            Place::Temp(h) => format!("%{}", h.index()),
            Place::Local(h) => match r.and_then(|r| r.locals.get(*h)) {
                Some(l) => format!("%{}", l.name),
                None => format!("%?local{}", h.index()),
            },
            Place::Param(h) => match r.and_then(|r| r.params.get(*h)) {
                Some(l) => format!("%{}", l.name),
                None => format!("%?param{}", h.index()),
            },
            Place::Global(h) => match self.m.globals.get(*h) {
                Some(g) => format!("${}", g.name),
                None => format!("$?global{}", h.index()),
            },
        }
    }

    fn global(&self, h: Handle<Global>) -> String {
        self.place(&Place::Global(h))
    }

    fn operand(&self, o: &Operand) -> String {
        match o {
            Operand::Place(p) => self.place(p),
            Operand::Const(h) => self.const_name(*h),
            Operand::Lit(l) => literal_string(l),
        }
    }

    fn operands(&self, os: &[Operand]) -> String {
        let v: Vec<String> = os.iter().map(|o| self.operand(o)).collect();
        v.join(", ")
    }

    fn path(&self, path: &[Proj]) -> String {
        let mut s = String::new();
        for p in path {
            match p {
                Proj::Field(f) => {
                    s.push('.');
                    s.push_str(f);
                }
                Proj::Index(ix) => {
                    s.push('[');
                    s.push_str(&self.operands(ix));
                    s.push(']');
                }
            }
        }
        s
    }

    fn loc(loc: Option<SrcLoc>) -> String {
        match loc {
            None => String::new(),
            Some(l) => format!(
                " @{}:{}[{}:{}..{}]",
                l.line, l.column, l.span.file.0, l.span.start, l.span.end
            ),
        }
    }

    fn block(&mut self, b: &'a Block, indent: usize) {
        for (inst, _, loc) in b.iter() {
            self.inst(inst, loc, indent);
        }
    }

    fn inst(&mut self, inst: &'a Inst, loc: Option<SrcLoc>, ind: usize) {
        let at = Self::loc(loc);
        let simple = |s: String| format!("{s}{at}");
        let text = match inst {
            Inst::Copy { dst, src } => format!("{} = copy {}", self.place(dst), self.operand(src)),
            Inst::Unary { dst, op, arg } => {
                format!("{} = {} {}", self.place(dst), op.name(), self.operand(arg))
            }
            Inst::Binary { dst, op, lhs, rhs } => format!(
                "{} = {} {}, {}",
                self.place(dst),
                op.name(),
                self.operand(lhs),
                self.operand(rhs)
            ),
            Inst::IntToReal { dst, src } => {
                format!("{} = itor {}", self.place(dst), self.operand(src))
            }
            Inst::Intrinsic { dst, func, args } => {
                format!(
                    "{} = {} {}",
                    self.place(dst),
                    func.name(),
                    self.operands(args)
                )
            }
            Inst::Get { dst, base, path } => format!(
                "{} = get {}{}",
                self.place(dst),
                self.operand(base),
                self.path(path)
            ),
            Inst::Set { base, path, value } => format!(
                "set {}{} = {}",
                self.place(base),
                self.path(path),
                self.operand(value)
            ),
            Inst::Make { dst, ty, elems } => format!(
                "{} = make {} {{{}}}",
                self.place(dst),
                self.ty(*ty),
                self.operands(elems)
            ),
            Inst::ListLen { dst, list } => {
                format!("{} = list.len {}", self.place(dst), self.operand(list))
            }
            Inst::List { op, list, args } => {
                let name = match op {
                    ListOp::Append => "list.append",
                    ListOp::Insert => "list.insert",
                    ListOp::Remove => "list.remove",
                    ListOp::Clear => "list.clear",
                };
                let mut s = format!("{name} {}", self.place(list));
                if !args.is_empty() {
                    s.push_str(", ");
                    s.push_str(&self.operands(args));
                }
                s
            }
            Inst::Call { dst, callee, args } => {
                let name = self
                    .m
                    .routines
                    .get(*callee)
                    .map(|r| r.name.clone())
                    .unwrap_or_else(|| format!("?routine{}", callee.index()));
                let a: Vec<String> = args
                    .iter()
                    .map(|a| match a {
                        Arg::Value(o) => self.operand(o),
                        Arg::Ref(p) => format!("ref {}", self.place(p)),
                    })
                    .collect();
                let call = format!("call {name}({})", a.join(", "));
                match dst {
                    Some(d) => format!("{} = {call}", self.place(d)),
                    None => call,
                }
            }
            Inst::If { cond, then_, else_ } => {
                self.line(ind, &format!("if {} {{{at}", self.operand(cond)));
                self.block(then_, ind + 1);
                if else_.is_empty() {
                    self.line(ind, "}");
                } else {
                    self.line(ind, "} else {");
                    self.block(else_, ind + 1);
                    self.line(ind, "}");
                }
                return;
            }
            Inst::Loop { body } => {
                self.line(ind, &format!("loop {{{at}"));
                self.block(body, ind + 1);
                self.line(ind, "}");
                return;
            }
            Inst::BreakIf { cond } => format!("break_if {}", self.operand(cond)),
            Inst::Break => "break".into(),
            Inst::Continue => "continue".into(),
            Inst::For {
                var,
                from,
                to,
                step,
                body,
            } => {
                let text = format!(
                    "for {} = {} to {} by {} {{{at}",
                    self.place(var),
                    self.operand(from),
                    self.operand(to),
                    self.operand(step)
                );
                self.line(ind, &text);
                self.block(body, ind + 1);
                self.line(ind, "}");
                return;
            }
            Inst::Case {
                selector,
                arms,
                default,
            } => {
                self.line(ind, &format!("case {} {{{at}", self.operand(selector)));
                for arm in arms {
                    let labels: Vec<String> = arm
                        .labels
                        .iter()
                        .map(|&(lo, hi)| {
                            if lo == hi {
                                lo.to_string()
                            } else {
                                format!("{lo}..{hi}")
                            }
                        })
                        .collect();
                    self.line(ind + 1, &format!("{} => {{", labels.join(", ")));
                    self.block(&arm.body, ind + 2);
                    self.line(ind + 1, "}");
                }
                if let Some(d) = default {
                    self.line(ind + 1, "else => {");
                    self.block(d, ind + 2);
                    self.line(ind + 1, "}");
                }
                self.line(ind, "}");
                return;
            }
            Inst::Label { name } => format!("label {name}"),
            Inst::Goto { label } => format!("goto {label}"),
            Inst::Return { value } => match value {
                Some(v) => format!("return {}", self.operand(v)),
                None => "return".into(),
            },
            Inst::Move {
                kind,
                incremental,
                target,
                via,
                params,
            } => {
                let k = match kind {
                    MoveKind::Ptp => "ptp",
                    MoveKind::Lin => "lin",
                    MoveKind::Circle => "circle",
                };
                let mut s = format!("move {k}");
                if *incremental {
                    s.push_str(" inc");
                }
                match target {
                    MoveTarget::Single(o) => {
                        s.push(' ');
                        s.push_str(&self.operand(o));
                    }
                    MoveTarget::Path(os) => {
                        s.push_str(&format!(" path({})", self.operands(os)));
                    }
                }
                if let Some(v) = via {
                    s.push_str(&format!(" via {}", self.operand(v)));
                }
                let p = params;
                s.push_str(&format!(
                    " with speed={}, speed_ori={}, speed_ptp={}, acc={}, acc_ptp={}, c_ptp={}, c_cp={}",
                    self.operand(&p.speed),
                    self.operand(&p.speed_ori),
                    self.operand(&p.speed_ptp),
                    self.operand(&p.acc),
                    self.operand(&p.acc_ptp),
                    self.operand(&p.c_ptp),
                    self.operand(&p.c_cp)
                ));
                if let Some(t) = &p.time {
                    s.push_str(&format!(", time={}", self.operand(t)));
                }
                s.push_str(&format!(
                    ", tool={}, base={}",
                    self.operand(&p.tool),
                    self.operand(&p.base)
                ));
                s
            }
            Inst::SetOutput { signal, value } => {
                format!(
                    "set_output {}, {}",
                    self.global(*signal),
                    self.operand(value)
                )
            }
            Inst::ReadInput { dst, signal } => {
                format!("{} = read_input {}", self.place(dst), self.global(*signal))
            }
            Inst::WaitTime { seconds } => format!("wait_time {}", self.operand(seconds)),
            Inst::WaitUntil { cond_block, cond } => {
                self.line(ind, &format!("wait_until {{{at}"));
                self.block(cond_block, ind + 1);
                self.line(ind, &format!("}} until {}", self.operand(cond)));
                return;
            }
            Inst::Halt => "halt".into(),
            Inst::Pause => "pause".into(),
            Inst::Write {
                file,
                items,
                newline,
            } => {
                let kw = if *newline { "writeln" } else { "write" };
                let mut ops = Vec::new();
                if let Some(f) = file {
                    ops.push(self.operand(f));
                }
                ops.extend(items.iter().map(|o| self.operand(o)));
                let kw = if file.is_some() {
                    format!("{kw}.file")
                } else {
                    kw.to_string()
                };
                if ops.is_empty() {
                    kw
                } else {
                    format!("{kw} {}", ops.join(", "))
                }
            }
            Inst::Read { file, dst } => match file {
                Some(f) => format!("read.file {}, {}", self.operand(f), self.place(dst)),
                None => format!("read {}", self.place(dst)),
            },
            Inst::Open { file, name, mode } => {
                let m = match mode {
                    FileMode::Read => "r",
                    FileMode::Write => "w",
                    FileMode::Append => "a",
                };
                format!("open {}, {}, {m}", self.place(file), self.operand(name))
            }
            Inst::Close { file } => format!("close {}", self.operand(file)),
            Inst::Eof { dst, file } => {
                format!("{} = eof {}", self.place(dst), self.operand(file))
            }
        };
        self.line(ind, &simple(text));
    }
}
