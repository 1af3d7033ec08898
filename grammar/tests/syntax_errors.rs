//! Syntax-error programs of `tests/cases/errors/` (those named `e00NN_…` / `w00NN_…`,
//! the syntax range): each raises the code its first line expects, at the expected line,
//! and its human rendering matches the snapshot named after the file.

mod common;

use irl_diagnostics::{SourceMap, render};

/// `{ expect: E0003 line 4 }` → ("E0003", 4).
fn expectation(src: &str) -> Option<(String, usize)> {
    let first = src.lines().next()?;
    let inner = first.trim().strip_prefix('{')?.strip_suffix('}')?.trim();
    let rest = inner.strip_prefix("expect:")?.trim();
    let mut words = rest.split_whitespace();
    let code = words.next()?.to_owned();
    if words.next()? != "line" {
        return None;
    }
    let line = words.next()?.parse().ok()?;
    Some((code, line))
}

#[test]
fn every_syntax_error_case_raises_its_code_at_its_line() {
    let files: Vec<_> = common::case_files("errors", &["irl"])
        .into_iter()
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("e00") || n.starts_with("w00"))
        })
        .collect();
    assert!(files.len() >= 13, "syntax error cases missing: {files:?}");
    for path in files {
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("unnamed")
            .to_owned();
        let src = std::fs::read_to_string(&path).expect("case files are UTF-8");
        let (code, line) =
            expectation(&src).unwrap_or_else(|| panic!("{name}: first line is no expectation"));
        let mut map = SourceMap::new();
        let file = map.add(format!("{name}.irl"), src.clone());
        let (_, diags) = irl_syntax::parse_program(file, &src);
        let rendered = render::human(&map, &diags, false);
        let hit = diags.iter().any(|d| {
            d.code.as_str() == code
                && d.primary_span()
                    .is_some_and(|s| map.file(file).line_col(s.start as usize).line == line)
        });
        assert!(hit, "{name}: no {code} at line {line}:\n{rendered}");
        insta::assert_snapshot!(name, rendered);
    }
}

#[test]
fn several_independent_errors_are_each_reported_once() {
    let src = std::fs::read_to_string(
        common::repo_root().join("tests/cases/errors/e0010_several_errors.irl"),
    )
    .expect("case file");
    let mut map = SourceMap::new();
    let file = map.add("several.irl", src.clone());
    let (program, diags) = irl_syntax::parse_program(file, &src);
    let lines: Vec<usize> = diags
        .iter()
        .filter_map(|d| d.primary_span())
        .map(|s| map.file(file).line_col(s.start as usize).line)
        .collect();
    // One error per broken statement: lines 6, 8, 12 (the missing `;` is reported at the
    // end of line 12), 14 and 15; nothing else.
    assert_eq!(
        lines,
        vec![6, 8, 12, 14, 15],
        "{}",
        render::human(&map, &diags, false)
    );
    // The good statements around the errors are still in the tree.
    let dump = irl_syntax::dump(&program);
    assert!(dump.contains("halt"), "{dump}");
    assert!(dump.contains("while"), "{dump}");
}
