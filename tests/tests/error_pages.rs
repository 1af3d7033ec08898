//! The error index: every front-end code has a page `docs/errors/CODE.md`, and every
//! page's example, run through the driver, raises that code.
//!
//! Page examples are fenced blocks after `## Example`. The first block is the tested
//! input; its tag says what it is: `irl` (a program), `irl-datalist` (a data list checked
//! with an empty program), `spec` (a system specification checked with an empty program).
//! Further `irl-datalist` / `spec` blocks are companions of an `irl` example. Pages outside
//! the front-end ranges (E0xxx, W0xxx, E30xx) belong to other crates' tests. Because
//! a page must be UTF-8, `\xHH` in an example stands for the byte 0xHH (used by the pages
//! about invalid bytes).

use irl_compiler::driver::{Input, check_bytes};
use irl_diagnostics::Code;
use std::path::{Path, PathBuf};

const EMPTY_PROGRAM: &str = "PROGRAM page_example;\nBEGIN\nENDPROGRAM\n";

fn pages_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/errors")
}

fn pages() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(pages_dir())
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| {
                    let p = e.path();
                    let stem = p.file_stem()?.to_str()?.to_string();
                    if p.extension()? != "md" || !Code::is_well_formed(&stem) {
                        return None;
                    }
                    Some((stem, std::fs::read_to_string(&p).ok()?))
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// The fenced blocks (tag, body) of the `## Example` section.
fn example_blocks(page: &str) -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    let mut in_example = false;
    let mut current: Option<(String, String)> = None;
    for line in page.lines() {
        if current.is_none() && line.starts_with("## ") {
            in_example = line.trim() == "## Example";
            continue;
        }
        if !in_example {
            continue;
        }
        match (&mut current, line.strip_prefix("```")) {
            (None, Some(tag)) => current = Some((tag.trim().to_string(), String::new())),
            (Some(_), Some(_)) => blocks.extend(current.take()),
            (Some((_, body)), None) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    blocks
}

/// Turn `\xHH` escapes into bytes.
fn unescape(text: &str) -> Vec<u8> {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = b
            .get(i + 2..i + 4)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (b.get(i), b.get(i + 1), hex) {
            (Some(b'\\'), Some(b'x'), Some(v)) => {
                out.push(v);
                i += 4;
            }
            (Some(&c), _, _) => {
                out.push(c);
                i += 1;
            }
            (None, _, _) => break,
        }
    }
    out
}

/// Front-end codes: syntax, sema and driver (`E0xxx`, `W0xxx`) and system specification
/// files (`E30xx`). Pages of other ranges belong to other crates' tests.
fn is_front_end(code: &str) -> bool {
    code.starts_with("E0") || code.starts_with("W0") || code.starts_with("E30")
}

/// The codes the example of `page` raises.
fn codes_raised(page: &str) -> Result<Vec<String>, String> {
    let blocks = example_blocks(page);
    let Some((tag, first)) = blocks.first() else {
        return Err("no fenced example after `## Example`".into());
    };
    let companion = |want: &str| {
        blocks
            .iter()
            .skip(1)
            .find(|(t, _)| t == want)
            .map(|(_, b)| unescape(b))
    };
    let (program, datalist, spec) = match tag.as_str() {
        "irl" => (
            unescape(first),
            companion("irl-datalist"),
            companion("spec"),
        ),
        "irl-datalist" => (
            EMPTY_PROGRAM.as_bytes().to_vec(),
            Some(unescape(first)),
            None,
        ),
        "spec" => (
            EMPTY_PROGRAM.as_bytes().to_vec(),
            None,
            Some(unescape(first)),
        ),
        other => {
            return Err(format!(
                "example tag `{other}` is not a front-end input (irl, irl-datalist, spec)"
            ));
        }
    };
    let o = check_bytes(
        Input::new("example.irl", &program),
        datalist.as_deref().map(|b| Input::new("example.irld", b)),
        spec.as_deref().map(|b| Input::new("example.spec.toml", b)),
    );
    Ok(o.diagnostics
        .iter()
        .map(|d| d.code.as_str().to_string())
        .collect())
}

#[test]
fn every_front_end_page_example_raises_its_code() {
    let pages = pages();
    assert!(!pages.is_empty(), "no pages in {}", pages_dir().display());
    let mut failures = Vec::new();
    let mut tested = 0;
    for (code, text) in &pages {
        if !text.starts_with(&format!("# {code}: ")) {
            failures.push(format!(
                "{code}: the page must start with `# {code}: title`"
            ));
        }
        if !is_front_end(code) {
            continue;
        }
        match codes_raised(text) {
            Err(e) => failures.push(format!("{code}: {e}")),
            Ok(raised) => {
                tested += 1;
                if !raised.contains(code) {
                    failures.push(format!(
                        "{code}: the example raises [{}]",
                        raised.join(", ")
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} page(s) fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(tested >= 19, "only {tested} front-end pages were tested");
}

#[test]
fn every_front_end_code_has_a_page() {
    let have: Vec<String> = pages().into_iter().map(|(c, _)| c).collect();
    let defined = irl_syntax::codes::ALL
        .iter()
        .chain(irl_compiler::sema::codes::ALL)
        .chain(irl_compiler::driver::codes::ALL)
        .chain(irl_compiler::spec::codes::ALL);
    let missing: Vec<&str> = defined
        .map(|c| c.as_str())
        .filter(|c| !have.iter().any(|h| h == c))
        .collect();
    assert!(
        missing.is_empty(),
        "codes without a docs/errors page: {missing:?}"
    );
}

#[test]
fn unescape_turns_hex_escapes_into_bytes() {
    assert_eq!(unescape("a\\xE4b"), b"a\xE4b");
    assert_eq!(unescape("\\x00"), b"\0");
    assert_eq!(unescape("\\xZZ"), b"\\xZZ");
}
