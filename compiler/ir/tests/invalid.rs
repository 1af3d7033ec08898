//! The malformed corpus `tests/cases/ir-invalid/*.ir`: each file starts with
//! `; expect: CODE line N` and must be rejected with a diagnostic of that code whose
//! primary label is on line N. The rendered diagnostics are snapshots.

mod common;

use irl_diagnostics::{FileId, SourceFile};

/// `(code, line)` from the first line `; expect: E1003 line 7`.
fn expectation(src: &str) -> Option<(String, usize)> {
    let first = src.lines().next()?;
    let rest = first.strip_prefix("; expect: ")?;
    let mut words = rest.split_whitespace();
    let code = words.next()?.to_string();
    if words.next()? != "line" {
        return None;
    }
    let line = words.next()?.parse().ok()?;
    Some((code, line))
}

#[test]
fn invalid_corpus_is_rejected_at_the_expected_line() {
    let files = common::ir_files("ir-invalid");
    assert!(files.len() >= 25, "at least 25 malformed files");
    for (name, src) in files {
        let (code, line) = expectation(&src).unwrap_or_else(|| panic!("{name}: no expect line"));
        let diags = match common::check(FileId(0), &src) {
            Ok(_) => panic!("{name}.ir was accepted"),
            Err(d) => d,
        };
        let file = SourceFile::new(name.clone(), src.clone());
        let hit = diags.iter().any(|d| {
            d.code.as_str() == code
                && d.primary_span()
                    .is_some_and(|s| file.line_col(s.start as usize).line == line)
        });
        let shown = common::rendered(&format!("{name}.ir"), &src, &diags);
        assert!(
            hit,
            "{name}.ir: expected {code} at line {line}, got:\n{shown}"
        );
        assert!(
            name.starts_with(&code),
            "{name}.ir: the file name starts with its code"
        );
        insta::assert_snapshot!(format!("invalid_{name}"), shown);
    }
}
