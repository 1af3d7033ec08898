//! Validator tests on modules built through the builder API.

use crate::module::identity_pose;
use crate::*;
use irl_diagnostics::Code;

fn codes_of(m: &Module) -> Vec<Code> {
    match validate(m) {
        Ok(_) => Vec::new(),
        Err(d) => d.into_iter().map(|d| d.code).collect(),
    }
}

fn lit_i(i: i64) -> Operand {
    Literal::Int(i).into()
}

fn lit_r(x: f64) -> Operand {
    Literal::Real(x).into()
}

/// A module with the system variables and one main routine built by `f`.
fn main_with(f: impl FnOnce(&mut RoutineBuilder<'_>)) -> Module {
    let mut mb = ModuleBuilder::new("t");
    mb.system_vars();
    let mut rb = mb.routine("t", RoutineKind::Main, &[]);
    f(&mut rb);
    rb.finish();
    mb.finish()
}

fn params(m: &Module) -> MotionParams {
    let g = |n: &str| -> Operand { m.global_by_name(n).map(Operand::from).unwrap_or(lit_r(0.0)) };
    MotionParams {
        speed: g("R_SPEED"),
        speed_ori: g("R_SPEED_ORI"),
        speed_ptp: g("R_SPEED_PTP"),
        acc: g("R_ACC"),
        acc_ptp: g("R_ACC_PTP"),
        c_ptp: g("R_C_PTP"),
        c_cp: g("R_C_CP"),
        time: None,
        tool: g("R_TOOL"),
        base: g("R_BASE"),
    }
}

#[test]
fn a_well_formed_module_validates_and_reports_temp_uses() {
    let m = main_with(|rb| {
        let t = rb.binary(BinOp::AddI, lit_i(1), lit_i(2));
        let c = rb.binary(BinOp::Cmp(CmpOp::Gt, CmpClass::Int), t.into(), lit_i(0));
        rb.if_else(
            c.into(),
            |rb| rb.emit(Inst::Halt),
            |rb| rb.emit(Inst::Pause),
        );
    });
    let v = validate(&m).expect("valid");
    let main = m.main().expect("main");
    let info = v.get().info().routine(main).expect("info").clone();
    assert_eq!(info.temp_uses, vec![1, 1]);
    assert!(!info.moves);
}

#[test]
fn operand_and_result_types_are_checked() {
    let m = main_with(|rb| {
        rb.binary(BinOp::AddI, lit_i(1), lit_r(2.0));
    });
    assert_eq!(codes_of(&m), vec![codes::OPERAND_TYPE]);
    let m = main_with(|rb| {
        let t = rb.temp(builtin::BOOL);
        rb.emit(Inst::IntToReal {
            dst: t.into(),
            src: lit_i(1),
        });
    });
    assert_eq!(codes_of(&m), vec![codes::RESULT_TYPE]);
}

#[test]
fn temporaries_must_be_defined_on_every_path_and_written_once() {
    let m = main_with(|rb| {
        let t = rb.temp(builtin::INT);
        rb.if_else(
            Literal::Bool(true).into(),
            |rb| {
                rb.emit(Inst::Copy {
                    dst: t.into(),
                    src: lit_i(1),
                })
            },
            |rb| {
                rb.emit(Inst::Copy {
                    dst: t.into(),
                    src: lit_i(2),
                })
            },
        );
        rb.binary(BinOp::AddI, t.into(), lit_i(1));
    });
    // defined on both paths, but written twice
    assert_eq!(codes_of(&m), vec![codes::TEMP_REASSIGNED]);
    let m = main_with(|rb| {
        let t = rb.temp(builtin::INT);
        rb.loop_(|rb| {
            rb.emit(Inst::Copy {
                dst: t.into(),
                src: lit_i(1),
            });
            rb.emit(Inst::Break);
        });
        rb.binary(BinOp::AddI, t.into(), lit_i(1));
    });
    assert_eq!(codes_of(&m), vec![codes::TEMP_UNDEFINED]);
    let m = main_with(|rb| {
        let t = rb.temp(builtin::INT);
        rb.emit(Inst::Copy {
            dst: t.into(),
            src: lit_i(1),
        });
        rb.emit(Inst::Label { name: "l".into() });
        rb.binary(BinOp::AddI, t.into(), lit_i(1));
    });
    assert_eq!(
        codes_of(&m),
        vec![codes::TEMP_UNDEFINED],
        "labels reset definitions"
    );
}

#[test]
fn gotos_may_leave_blocks_but_not_enter_them() {
    let leave = main_with(|rb| {
        rb.emit(Inst::Label { name: "top".into() });
        rb.loop_(|rb| {
            rb.emit(Inst::Goto {
                label: "top".into(),
            })
        });
    });
    assert_eq!(codes_of(&leave), vec![]);
    let enter = main_with(|rb| {
        rb.emit(Inst::Goto { label: "in".into() });
        rb.loop_(|rb| {
            rb.emit(Inst::Label { name: "in".into() });
            rb.emit(Inst::Break);
        });
    });
    assert_eq!(codes_of(&enter), vec![codes::GOTO_ENTERS_BLOCK]);
    let missing = main_with(|rb| rb.emit(Inst::Goto { label: "x".into() }));
    assert_eq!(codes_of(&missing), vec![codes::GOTO_UNKNOWN_LABEL]);
}

#[test]
fn loop_exits_only_inside_loops() {
    let m = main_with(|rb| {
        rb.emit(Inst::Continue);
        rb.wait_until(|rb| {
            rb.emit(Inst::Break);
            Literal::Bool(true).into()
        });
        rb.for_(
            Place::Local(Handle::from_index(0)),
            lit_i(1),
            lit_i(3),
            lit_i(1),
            |rb| rb.emit(Inst::Break),
        );
    });
    let c = codes_of(&m);
    // continue and the break in the wait_until block; the FOR variable handle is bad
    // (and reported once: a bad handle hides the follow-up errors it would cause)
    assert_eq!(
        c,
        vec![
            codes::BREAK_OUTSIDE_LOOP,
            codes::BREAK_OUTSIDE_LOOP,
            codes::BAD_HANDLE
        ]
    );
}

#[test]
fn calls_match_signatures() {
    let mut mb = ModuleBuilder::new("t");
    let p = mb.declare(
        "p",
        RoutineKind::Procedure,
        &[
            ("a", builtin::INT, PassMode::ByValue),
            ("b", builtin::REAL, PassMode::ByRef),
        ],
    );
    let f = mb.declare("f", RoutineKind::Function { ret: builtin::INT }, &[]);
    {
        let mut rb = mb.body(f);
        rb.emit(Inst::Return {
            value: Some(lit_i(1)),
        });
        rb.finish();
    }
    let mut rb = mb.routine("t", RoutineKind::Main, &[]);
    let x = rb.local("x", builtin::REAL);
    let t = rb.temp(builtin::REAL);
    rb.emit(Inst::Copy {
        dst: t.into(),
        src: lit_r(1.0),
    });
    // good call
    rb.emit(Inst::Call {
        dst: None,
        callee: p,
        args: vec![Arg::Value(lit_i(1)), Arg::Ref(x.into())],
    });
    // arity
    rb.emit(Inst::Call {
        dst: None,
        callee: p,
        args: vec![Arg::Value(lit_i(1))],
    });
    // type of a by-value argument
    rb.emit(Inst::Call {
        dst: None,
        callee: p,
        args: vec![Arg::Value(lit_r(1.0)), Arg::Ref(x.into())],
    });
    // temporary passed by reference
    rb.emit(Inst::Call {
        dst: None,
        callee: p,
        args: vec![Arg::Value(lit_i(1)), Arg::Ref(t.into())],
    });
    // result of a function into a real
    rb.emit(Inst::Call {
        dst: Some(x.into()),
        callee: f,
        args: vec![],
    });
    rb.finish();
    let m = mb.finish();
    assert_eq!(
        codes_of(&m),
        vec![
            codes::CALL_ARITY,
            codes::CALL_ARG,
            codes::REF_NOT_ASSIGNABLE,
            codes::RESULT_TYPE
        ]
    );
}

#[test]
fn functions_return_on_every_path() {
    let mut mb = ModuleBuilder::new("t");
    let mut rb = mb.routine("f", RoutineKind::Function { ret: builtin::INT }, &[]);
    rb.if_else(
        Literal::Bool(true).into(),
        |rb| {
            rb.emit(Inst::Return {
                value: Some(lit_i(1)),
            })
        },
        |rb| rb.emit(Inst::Return { value: None }),
    );
    rb.finish();
    let mut rb = mb.routine("g", RoutineKind::Function { ret: builtin::INT }, &[]);
    // an endless loop never falls through
    rb.loop_(|rb| rb.emit(Inst::Pause));
    rb.finish();
    let mut rb = mb.routine("h", RoutineKind::Function { ret: builtin::INT }, &[]);
    rb.loop_(|rb| rb.emit(Inst::Break));
    rb.finish();
    mb.routine("t", RoutineKind::Main, &[]).finish();
    let m = mb.finish();
    assert_eq!(
        codes_of(&m),
        vec![codes::RETURN_MISMATCH, codes::MISSING_RETURN]
    );
}

#[test]
fn io_goes_to_signals_of_the_right_direction() {
    let mut mb = ModuleBuilder::new("t");
    let i = mb.signal("i", builtin::BOOL, Direction::Input, 1);
    let o = mb.signal("o", builtin::BOOL, Direction::Output, 1);
    let mut rb = mb.routine("t", RoutineKind::Main, &[]);
    let t = rb.read_input(i);
    rb.emit(Inst::SetOutput {
        signal: o,
        value: t.into(),
    });
    rb.emit(Inst::SetOutput {
        signal: i,
        value: t.into(),
    });
    let u = rb.temp(builtin::BOOL);
    rb.emit(Inst::ReadInput {
        dst: u.into(),
        signal: o,
    });
    rb.emit(Inst::Copy {
        dst: o.into(),
        src: Literal::Bool(true).into(),
    });
    rb.unary(UnOp::Not, i.into());
    rb.finish();
    let m = mb.finish();
    assert_eq!(
        codes_of(&m),
        vec![
            codes::NOT_OUTPUT,
            codes::NOT_INPUT,
            codes::NOT_WRITABLE,
            codes::SIGNAL_OPERAND
        ]
    );
}

#[test]
fn moves_check_targets_and_parameters() {
    let mut mb = ModuleBuilder::new("t");
    mb.system_vars();
    let pose = mb.constant(Some("p"), builtin::POSE, identity_pose());
    let joint = mb.constant(
        Some("j"),
        builtin::JOINT,
        ConstValue::Aggregate(vec![
            ConstValue::Aggregate(vec![ConstValue::Real(0.0); 6]),
            ConstValue::Aggregate(vec![]),
        ]),
    );
    let base = params(mb.module());
    assert_eq!(mb.default_motion_params(), Some(base.clone()));
    let mut rb = mb.routine("t", RoutineKind::Main, &[]);
    let mv = |kind, target: Operand, via: Option<Operand>, params: MotionParams| Inst::Move {
        kind,
        incremental: false,
        target: MoveTarget::Single(target),
        via,
        params: Box::new(params),
    };
    rb.emit(mv(MoveKind::Ptp, joint.into(), None, base.clone()));
    rb.emit(mv(
        MoveKind::Circle,
        pose.into(),
        Some(pose.into()),
        base.clone(),
    ));
    rb.emit(mv(MoveKind::Lin, joint.into(), None, base.clone()));
    rb.emit(mv(MoveKind::Circle, pose.into(), None, base.clone()));
    let mut bad = base.clone();
    bad.speed = lit_i(100);
    bad.tool = lit_r(0.0);
    rb.emit(mv(MoveKind::Lin, pose.into(), None, bad));
    rb.finish();
    let m = mb.finish();
    assert_eq!(
        codes_of(&m),
        vec![
            codes::MOVE_TARGET,
            codes::MOVE_TARGET,
            codes::MOVE_PARAM,
            codes::MOVE_PARAM
        ]
    );
}

#[test]
fn default_motion_params_need_the_system_variables() {
    let mb = ModuleBuilder::new("t");
    assert_eq!(mb.default_motion_params(), None);
}

#[test]
fn declarations_are_checked() {
    let mut mb = ModuleBuilder::new("t");
    let bad = mb.array(builtin::INT, &[(3, 1)]);
    mb.constant(
        None,
        builtin::POSITION,
        ConstValue::Aggregate(vec![ConstValue::Real(1.0)]),
    );
    mb.variable("v", bad, None);
    mb.variable("v", builtin::INT, Some(ConstValue::Real(1.0)));
    mb.spec_mut().joint_limits.pop();
    let m = mb.finish();
    assert_eq!(
        codes_of(&m),
        vec![
            codes::BAD_TYPE,
            codes::CONST_MISMATCH,
            codes::DUPLICATE_NAME,
            codes::CONST_MISMATCH,
            codes::SPEC_MISMATCH,
            codes::MAIN_ROUTINE
        ]
    );
}

#[test]
fn bad_handles_are_reported_not_followed() {
    let m = main_with(|rb| {
        let t = rb.temp(builtin::INT);
        rb.emit(Inst::Copy {
            dst: t.into(),
            src: Operand::Const(Handle::from_index(99)),
        });
        rb.emit(Inst::Call {
            dst: None,
            callee: Handle::from_index(42),
            args: vec![],
        });
        rb.emit(Inst::SetOutput {
            signal: Handle::from_index(500),
            value: lit_i(1),
        });
    });
    assert_eq!(
        codes_of(&m),
        vec![codes::BAD_HANDLE, codes::BAD_HANDLE, codes::BAD_HANDLE]
    );
    // printing a module with bad handles does not panic either
    let text = print(&m);
    assert!(text.contains("?routine42"));
}

#[test]
fn builder_modules_round_trip_through_text() {
    let mut mb = ModuleBuilder::new("rt");
    mb.source(0, "rt.irl");
    mb.system_vars();
    let rec = mb.record("box", &[("w", builtin::REAL), ("at", builtin::POSITION)]);
    let arr = mb.array(rec, &[(1, 3)]);
    let g = mb.variable("boxes", arr, None);
    let mut rb = mb.routine("rt", RoutineKind::Main, &[]);
    rb.at(Some(SrcLoc {
        span: irl_diagnostics::Span::new(irl_diagnostics::FileId(0), 10, 20),
        line: 2,
        column: 3,
    }));
    let t = rb.temp(builtin::REAL);
    rb.emit(Inst::Get {
        dst: t.into(),
        base: g.into(),
        path: vec![Proj::Index(vec![lit_i(2)]), Proj::Field("w".into())],
    });
    rb.at(None);
    rb.emit(Inst::Write {
        file: None,
        items: vec![t.into()],
        newline: true,
    });
    rb.finish();
    let m = mb.finish();
    assert!(validate(&m).is_ok());
    let text = print(&m);
    let back = parse(irl_diagnostics::FileId(3), &text).expect("parses");
    assert_eq!(back, m);
    assert_eq!(print(&back), text);
    assert!(
        text.contains("%0 = get $boxes[2].w @2:3[0:10..20]"),
        "{text}"
    );
}
