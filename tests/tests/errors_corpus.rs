//! The errors corpus: every `tests/cases/errors/*.irl` (with its companions
//! `<stem>.irld` and `<stem>.spec.toml` when present) runs through the full driver.
//!
//! The first line of each program is `{ expect: CODE line N }`, optionally followed by
//! `in spec` or `in datalist` when the primary label is in that companion file. The test
//! checks that a diagnostic with that code has its primary label on line N of that file,
//! and snapshots the human rendering and the JSON lines of every case (snapshot name =
//! file stem), so any change in wording or position shows up in review.

use irl_compiler::driver::{CheckOutcome, Input, check_bytes};
use irl_diagnostics::render;
use std::path::{Path, PathBuf};

/// Which file an expectation's line refers to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Where {
    Program,
    DataList,
    Spec,
}

#[derive(Debug)]
struct Expectation {
    code: String,
    line: usize,
    file: Where,
}

/// Parse `{ expect: E0123 line 4 [in spec|in datalist] }`.
fn expectation(first_line: &str) -> Option<Expectation> {
    let inner = first_line
        .trim()
        .strip_prefix('{')?
        .strip_suffix('}')?
        .trim();
    let rest = inner.strip_prefix("expect:")?;
    let words: Vec<&str> = rest.split_whitespace().collect();
    let (code, line) = match words.as_slice() {
        [code, "line", n, ..] => (code.to_string(), n.parse().ok()?),
        _ => return None,
    };
    let file = match words.get(3..) {
        Some([]) | None => Where::Program,
        Some(["in", "spec"]) => Where::Spec,
        Some(["in", "datalist"]) => Where::DataList,
        Some(_) => return None,
    };
    Some(Expectation { code, line, file })
}

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/errors")
}

fn read(path: &Path) -> Option<Vec<u8>> {
    std::fs::read(path).ok()
}

/// Run one case; the display names are bare file names, so snapshots do not depend on
/// where the repository is checked out.
fn run(program: &Path) -> (CheckOutcome, String) {
    let bytes = read(program).unwrap_or_default();
    let name = file_name(program);
    let dl_path = program.with_extension("irld");
    let spec_path = program.with_extension("spec.toml");
    let dl = read(&dl_path);
    let spec = read(&spec_path);
    let (dl_name, spec_name) = (file_name(&dl_path), file_name(&spec_path));
    let outcome = check_bytes(
        Input::new(&name, &bytes),
        dl.as_deref().map(|b| Input::new(&dl_name, b)),
        spec.as_deref().map(|b| Input::new(&spec_name, b)),
    );
    (outcome, name)
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

#[test]
fn every_error_case_raises_its_code_at_its_line() {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    paths.retain(|p| p.extension().is_some_and(|e| e == "irl"));
    paths.sort();
    assert!(
        paths.len() >= 20,
        "the errors corpus is missing: {}",
        cases_dir().display()
    );
    let mut failures = Vec::new();
    for path in &paths {
        let bytes = read(path).unwrap_or_default();
        let first =
            String::from_utf8_lossy(bytes.split(|&b| b == b'\n').next().unwrap_or_default())
                .into_owned();
        let Some(expect) = expectation(&first) else {
            failures.push(format!(
                "{}: first line is not `{{ expect: CODE line N }}`: {first}",
                path.display()
            ));
            continue;
        };
        let (outcome, _) = run(path);
        let file = match expect.file {
            Where::Program => outcome.files.program,
            Where::DataList => outcome.files.datalist,
            Where::Spec => outcome.files.spec,
        };
        let hit = outcome.diagnostics.iter().any(|d| {
            d.code.as_str() == expect.code
                && d.primary_span().is_some_and(|s| {
                    Some(s.file) == file
                        && outcome
                            .sources
                            .get(s.file)
                            .map(|f| f.line_col(s.start as usize).line)
                            == Some(expect.line)
                })
        });
        if !hit {
            let got: Vec<String> = outcome
                .diagnostics
                .iter()
                .map(|d| {
                    let at = d.primary_span().and_then(|s| {
                        outcome
                            .sources
                            .get(s.file)
                            .map(|f| format!("{}:{}", f.name(), f.line_col(s.start as usize).line))
                    });
                    format!("{} at {}", d.code, at.unwrap_or_default())
                })
                .collect();
            failures.push(format!(
                "{}: expected {:?}, got [{}]",
                path.display(),
                expect,
                got.join(", ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        paths.len(),
        failures.join("\n")
    );
}

#[test]
fn every_error_case_is_snapshotted() {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    paths.retain(|p| p.extension().is_some_and(|e| e == "irl"));
    paths.sort();
    let mut settings = insta::Settings::clone_current();
    settings
        .set_snapshot_path(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/errors"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for path in &paths {
            let (outcome, name) = run(path);
            let human = render::human(&outcome.sources, &outcome.diagnostics, false);
            let json = render::json_lines(&outcome.sources, &outcome.diagnostics);
            let stem = name.trim_end_matches(".irl").to_string();
            insta::assert_snapshot!(stem, format!("{human}\n--- json ---\n{json}"));
        }
    });
}

#[test]
fn expectation_lines_parse() {
    let e = expectation("{ expect: E3004 line 3 in spec }");
    assert!(e.is_some_and(|e| e.code == "E3004" && e.line == 3 && e.file == Where::Spec));
    let e = expectation("{ expect: W0101 line 12 }");
    assert!(e.is_some_and(|e| e.line == 12 && e.file == Where::Program));
    assert!(expectation("{ expect: E0001 }").is_none());
    assert!(expectation("PROGRAM p;").is_none());
}
