//! Every code of `irl_syntax::codes` has its page `docs/errors/CODE.md`, and every page
//! of the syntax range (E0001–E0099, W0001–W0099) has an example that raises its code.

mod common;

use irl_syntax::codes;

/// The first fenced block after `## Example`: (tag, text).
fn example(page: &str) -> Option<(String, String)> {
    let after = page.split_once("## Example")?.1;
    let open = after.find("```")?;
    let rest = &after[open + 3..];
    let (tag, body) = rest.split_once('\n')?;
    let end = body.find("```")?;
    Some((tag.trim().to_owned(), body[..end].to_owned()))
}

fn in_syntax_range(code: &str) -> bool {
    let b = code.as_bytes();
    b.len() == 5 && matches!(b[0], b'E' | b'W') && code[1..3] == *"00" && code[1..] != *"0000"
}

#[test]
fn every_code_has_a_page_with_the_right_title() {
    let dir = common::repo_root().join("docs/errors");
    for code in codes::ALL {
        let path = dir.join(format!("{code}.md"));
        let page = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{code}: no page {}: {e}", path.display()));
        assert!(
            page.starts_with(&format!("# {code}: ")),
            "{code}: bad title"
        );
        assert!(page.contains("## Fix"), "{code}: no fix section");
        assert!(in_syntax_range(code.as_str()), "{code} outside E00xx/W00xx");
    }
}

#[test]
fn every_page_in_the_range_has_an_example_raising_its_code() {
    let dir = common::repo_root().join("docs/errors");
    let mut pages = 0;
    for entry in std::fs::read_dir(&dir).expect("docs/errors exists") {
        let path = entry.expect("readable entry").path();
        let Some(code) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        if path.extension().is_none_or(|e| e != "md") || !in_syntax_range(code) {
            continue;
        }
        pages += 1;
        assert!(
            codes::ALL.iter().any(|c| c.as_str() == code),
            "{code}: page without a code constant"
        );
        let page = std::fs::read_to_string(&path).expect("page is UTF-8");
        let (tag, src) = example(&page).unwrap_or_else(|| panic!("{code}: no example"));
        let file = irl_diagnostics::FileId(0);
        let diags = match tag.as_str() {
            "irl" => irl_syntax::parse_program(file, &src).1,
            "irl-datalist" => irl_syntax::parse_datalist(file, &src).1,
            other => panic!("{code}: example tag `{other}` is not a syntax input"),
        };
        assert!(
            diags.iter().any(|d| d.code.as_str() == code),
            "{code}: the example does not raise it: {diags:#?}"
        );
    }
    assert_eq!(pages, codes::ALL.len());
}
