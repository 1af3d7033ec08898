//! Parser throughput on a long program: `parse/program_100k_lines` builds a program of
//! about 100,000 lines from a realistic body (declarations, loops, CASE, motions with
//! parameters, aggregates) and parses it; `parse/seed` is the seed program.
//! `lex/program_100k_lines` is the lexer alone.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use irl_diagnostics::FileId;
use irl_syntax::lexer::{Lexer, Mode};
use std::hint::black_box;
use std::time::Duration;

const SEED: &str = include_str!("../../tests/cases/parse/seed_p_a_p.irl");

#[path = "../tests/support/long_program.rs"]
mod long_program;
use long_program::long_program;

fn bench(c: &mut Criterion) {
    let big = long_program(100_000);
    let line_count = big.lines().count() as u64;
    let mut g = c.benchmark_group("parse");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_secs(1))
        .sample_size(10);
    g.throughput(Throughput::Elements(line_count));
    g.bench_function("program_100k_lines", |b| {
        b.iter(|| irl_syntax::parse_program(FileId(0), black_box(&big)))
    });
    g.throughput(Throughput::Elements(SEED.lines().count() as u64));
    g.bench_function("seed", |b| {
        b.iter(|| irl_syntax::parse_program(FileId(0), black_box(SEED)))
    });
    g.finish();

    let mut g = c.benchmark_group("lex");
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_secs(1))
        .sample_size(10);
    g.throughput(Throughput::Elements(line_count));
    g.bench_function("program_100k_lines", |b| {
        b.iter(|| Lexer::new(FileId(0), black_box(&big), Mode::Program).count())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
