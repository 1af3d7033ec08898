//! Helpers shared by the semantic-analysis tests: parse with irl_syntax, check, and list
//! the diagnostics as (code, 1-based line of the primary label).
#![allow(dead_code)]

use irl_compiler::sema::{self, CheckedProgram, SemaConfig};
use irl_diagnostics::{Diagnostic, SourceMap};

pub struct Run {
    pub map: SourceMap,
    pub checked: CheckedProgram,
    pub program: irl_syntax::ast::Program,
    pub diags: Vec<Diagnostic>,
}

pub fn run_with(src: &str, datalist: Option<&str>, config: &SemaConfig) -> Run {
    let mut map = SourceMap::new();
    let f = map.add("test.irl", src);
    let (program, mut diags) = irl_syntax::parse_program(f, src);
    let dl = datalist.map(|d| {
        let g = map.add("test.irld", d);
        let (dl, ds) = irl_syntax::parse_datalist(g, d);
        diags.extend(ds);
        dl
    });
    let (checked, ds) = sema::check(&program, dl.as_ref(), config);
    diags.extend(ds);
    Run {
        map,
        checked,
        program,
        diags,
    }
}

pub fn run(src: &str) -> Run {
    run_with(src, None, &SemaConfig::default())
}

/// (code, file name, line) of every diagnostic.
pub fn located(r: &Run) -> Vec<(String, String, usize)> {
    r.diags
        .iter()
        .map(|d| {
            let (file, line) = d
                .primary_span()
                .and_then(|s| {
                    r.map
                        .get(s.file)
                        .map(|f| (f.name().to_string(), f.line_col(s.start as usize).line))
                })
                .unwrap_or_default();
            (d.code.as_str().to_string(), file, line)
        })
        .collect()
}

/// (code, line) of every diagnostic, sorted.
pub fn codes(r: &Run) -> Vec<(String, usize)> {
    let mut v: Vec<(String, usize)> = located(r).into_iter().map(|(c, _, l)| (c, l)).collect();
    v.sort();
    v
}

/// Assert that checking `src` gives exactly `expected` (code, line) diagnostics.
#[track_caller]
pub fn assert_codes(src: &str, expected: &[(&str, usize)]) {
    let r = run(src);
    let got = codes(&r);
    let mut want: Vec<(String, usize)> =
        expected.iter().map(|(c, l)| (c.to_string(), *l)).collect();
    want.sort();
    assert_eq!(
        got,
        want,
        "\n{}",
        irl_diagnostics::render::human(&r.map, &r.diags, false)
    );
}

/// Wrap statements in a program with the given declarations.
pub fn prog(decls: &str, body: &str) -> String {
    format!("PROGRAM t;\n{decls}\nBEGIN\n{body}\nENDPROGRAM\n")
}

pub const PAP_DATALIST: &str = "DATALIST p_a_p;
  ROBTARGET : prepoint := ROBTARGET(((500.0, 0.0, 400.0), ORIZYX(0, 180, 0)), 2, (0, 0), ADD_JOINT(0));
  ROBTARGET : taking_up := ROBTARGET(((500.0, 0.0, 250.0), ORIZYX(0, 180, 0)), 2, (0, 0), ADD_JOINT(0));
  POSE : interm_point := ((300.0, 300.0, 450.0), ORIZYX(90, 180, 0)),
         depot := ((0.0, 500.0, 260.0), ORIZYX(90, 180, 0));
  POSE : home := POSE((0.0, 0.0, 800.0), ORIZYX(0, 90, 0));
ENDDATALIST
";
