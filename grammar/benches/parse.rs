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

/// One routine of 40 lines; the program repeats it with fresh names.
fn routine(i: usize) -> String {
    format!(
        "PROCEDURE station_{i}(INT : n; VAR REAL : acc);
VAR
    INT : k, m;
    POSE : above, below;
BEGIN
    above := ((400.0 + n * 1.5, 0.0, 300.0), ORIZYX(0.0, 180.0, 0.0));
    below := ((400.0 + n * 1.5, 0.0, 200.0), ORIZYX(0.0, 180.0, 0.0));
    FOR k := 1 TO n BY 2 DO
        IF k MOD 3 = 0 AND NOT done THEN
            acc := acc + k / 2.0;
        ELSE
            acc := acc - 1;
        ENDIF;
        MOVE LIN above WITH SPEED := 250.0, C_CP := 5.0;
        MOVE LIN below;
        magnet := TRUE;
        WAIT 0.2 SEC;
        MOVE LIN above;
    ENDFOR;
    CASE n OF
        1, 2: m := 0;
        3..5: m := n * 2;
    ELSE
        m := -1;
    ENDCASE;
    WHILE m > 0 DO
        m := m - 1;
        WRITELN(\"station {i}: \", m);
    ENDWHILE;
    REPEAT
        m := m + 1;
    UNTIL m >= 3 OR failed;
    MOVE PTP home WITH SPEED_PTP := 50;
    MOVE CIRCLE via_{i}, target_{i} WITH SPEED := 100.0;
    WAIT FOR ready;
    {{ a comment line }}
    IF again = TRUE THEN
        GOTO done_{i};
    ENDIF;
done_{i}:
    acc := acc * 0.5;
ENDPROCEDURE
"
    )
}

/// A program of at least `lines` lines.
fn long_program(lines: usize) -> String {
    let mut src = String::from("PROGRAM big;\nVAR\n    INPUT BOOL : ready AT 1, again AT 2;\n    OUTPUT BOOL : magnet AT 1;\n    BOOL : done, failed;\n    REAL : total;\n");
    let mut i = 0;
    while src.lines().count() < lines {
        for _ in 0..100 {
            src.push_str(&routine(i));
            i += 1;
        }
    }
    src.push_str("BEGIN\n    station_0(3, total);\nENDPROGRAM\n");
    src
}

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
