//! The parse corpus: every file of `tests/cases/parse/` parses without errors, keeps the
//! tree invariants, and its tree (`dump`) plus any warnings match the snapshot named
//! after the file.

mod common;

use irl_diagnostics::{SourceMap, has_errors, render};

#[test]
fn corpus_files_parse_cleanly_and_match_snapshots() {
    let files = common::case_files("parse", &["irl", "irld"]);
    assert!(files.len() >= 10, "the corpus is missing: {files:?}");
    for path in files {
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("unnamed")
            .to_owned();
        let src = std::fs::read_to_string(&path).expect("corpus files are UTF-8 text");
        let mut map = SourceMap::new();
        let file = map.add(name.clone(), src.clone());
        let is_datalist = path.extension().is_some_and(|e| e == "irld");
        let (tree, diags) = if is_datalist {
            let (d, diags) = irl_syntax::parse_datalist(file, &src);
            common::check_exprs(d.expr_count, |f| common::each_expr_in_datalist(&d, f));
            (irl_syntax::dump_datalist(&d), diags)
        } else {
            let (p, diags) = irl_syntax::parse_program(file, &src);
            common::check_exprs(p.expr_count, |f| common::each_expr_in_program(&p, f));
            (irl_syntax::dump(&p), diags)
        };
        assert!(
            !has_errors(&diags),
            "{name} has errors:\n{}",
            render::human(&map, &diags, false)
        );
        let mut out = tree;
        if !diags.is_empty() {
            out.push_str("--- diagnostics\n");
            out.push_str(&render::human(&map, &diags, false));
        }
        insta::assert_snapshot!(name, out);
    }
}

#[test]
fn seed_program_is_the_verbatim_example() {
    // The corpus copy must stay identical to the shipped example.
    let root = common::repo_root();
    let corpus = std::fs::read_to_string(root.join("tests/cases/parse/seed_p_a_p.irl"));
    let example = std::fs::read_to_string(root.join("examples/p_a_p.irl"));
    assert_eq!(corpus.ok(), example.ok());
}
