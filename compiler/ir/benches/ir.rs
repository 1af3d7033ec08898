//! `ir/print_parse_validate`: print, parse and validate a large generated module
//! (built with the builder API: 200 routines of loops, ifs, arithmetic and moves).

use criterion::{Criterion, criterion_group, criterion_main};
use irl_diagnostics::FileId;
use irl_ir::*;
use std::time::Duration;

fn large_module(routines: usize) -> Module {
    let mut mb = ModuleBuilder::new("bench");
    mb.source(0, "bench.irl");
    let sys = mb.system_vars();
    let out = mb.signal("lamp", builtin::BOOL, Direction::Output, 1);
    let targets: Vec<Handle<Constant>> = (0..50)
        .map(|i| {
            let v = ConstValue::Aggregate(vec![
                ConstValue::Aggregate(vec![
                    ConstValue::Real(400.0 + i as f64),
                    ConstValue::Real(10.0 * i as f64),
                    ConstValue::Real(300.0),
                ]),
                ConstValue::Quat([0.0, 0.0, 1.0, 0.0]),
            ]);
            mb.data_item(
                &format!("p{i}"),
                builtin::POSE,
                v,
                irl_diagnostics::Span::point(FileId(0), 0),
            )
        })
        .collect();
    let params = MotionParams {
        speed: sys[0].into(),
        speed_ori: sys[1].into(),
        speed_ptp: sys[2].into(),
        acc: sys[3].into(),
        acc_ptp: sys[4].into(),
        c_ptp: sys[5].into(),
        c_cp: sys[6].into(),
        time: None,
        tool: sys[7].into(),
        base: sys[8].into(),
    };
    let mut procs = Vec::new();
    for r in 0..routines {
        let h = mb.declare(
            &format!("work{r}"),
            RoutineKind::Procedure,
            &[("n", builtin::INT, PassMode::ByValue)],
        );
        procs.push(h);
        let mut rb = mb.body(h);
        let i = rb.local("i", builtin::INT);
        let acc = rb.local("acc", builtin::REAL);
        let n = rb.param(0);
        for k in 0..10usize {
            let line = (r * 40 + k) as u32;
            rb.at(Some(SrcLoc {
                span: irl_diagnostics::Span::new(
                    FileId(0),
                    line as usize * 20,
                    line as usize * 20 + 15,
                ),
                line,
                column: 5,
            }));
            rb.for_(
                i.into(),
                Literal::Int(1).into(),
                n.into(),
                Literal::Int(1).into(),
                |rb| {
                    let x = rb.temp(builtin::REAL);
                    rb.emit(Inst::IntToReal {
                        dst: x.into(),
                        src: i.into(),
                    });
                    let s = rb.intrinsic(Intrinsic::Sin, vec![x.into()]);
                    let y = rb.binary(BinOp::MulR, s.into(), Literal::Real(2.5).into());
                    rb.emit(Inst::Binary {
                        dst: acc.into(),
                        op: BinOp::AddR,
                        lhs: acc.into(),
                        rhs: y.into(),
                    });
                    let c = rb.binary(
                        BinOp::Cmp(CmpOp::Gt, CmpClass::Real),
                        acc.into(),
                        Literal::Real(10.0).into(),
                    );
                    rb.if_else(
                        c.into(),
                        |rb| {
                            rb.emit(Inst::SetOutput {
                                signal: out,
                                value: Literal::Bool(true).into(),
                            })
                        },
                        |rb| {
                            rb.emit(Inst::SetOutput {
                                signal: out,
                                value: Literal::Bool(false).into(),
                            })
                        },
                    );
                },
            );
            let target = targets[(r + k) % targets.len()];
            rb.emit(Inst::Move {
                kind: if k % 2 == 0 {
                    MoveKind::Lin
                } else {
                    MoveKind::Ptp
                },
                incremental: false,
                target: MoveTarget::Single(target.into()),
                via: None,
                params: Box::new(params.clone()),
            });
        }
        rb.finish();
    }
    let mut rb = mb.routine("bench", RoutineKind::Main, &[]);
    for p in &procs {
        rb.emit(Inst::Call {
            dst: None,
            callee: *p,
            args: vec![Arg::Value(Literal::Int(3).into())],
        });
    }
    rb.finish();
    mb.finish()
}

fn bench(c: &mut Criterion) {
    let m = large_module(200);
    let text = print(&m);
    assert!(validate(&m).is_ok(), "the generated module is valid");
    let mut g = c.benchmark_group("ir");
    g.measurement_time(Duration::from_secs(2));
    g.warm_up_time(Duration::from_secs(1));
    g.sample_size(20);
    g.bench_function("print_parse_validate", |b| {
        b.iter(|| {
            let t = print(&m);
            let parsed = parse(FileId(0), &t).map_err(|d| d.len());
            let ok = parsed.as_ref().map(|p| validate(p).is_ok());
            assert_eq!(ok, Ok(true));
            t.len()
        })
    });
    g.bench_function("print", |b| b.iter(|| print(&m).len()));
    g.bench_function("parse", |b| b.iter(|| parse(FileId(0), &text).is_ok()));
    g.bench_function("validate", |b| b.iter(|| validate(&m).is_ok()));
    g.finish();
    eprintln!(
        "module text: {} bytes, {} lines",
        text.len(),
        text.lines().count()
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
