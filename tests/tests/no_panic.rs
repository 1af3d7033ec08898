//! The front-end never panics and always terminates quickly, whatever the input: random
//! bytes, token-level mutations of every example program (deletions, insertions, swaps,
//! truncations) with their data lists, and mutations of the example specifications. Each
//! case runs the whole driver (decode, parse, sema, spec, I/O map) and must finish in
//! under 2 s (debug build).

use irl_compiler::driver::{Input, check_bytes};
use proptest::prelude::*;
use std::path::Path;
use std::time::{Duration, Instant};

const LIMIT: Duration = Duration::from_secs(2);

/// (program, data list, spec) of every example.
fn examples() -> Vec<(String, String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "irl"))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
        .iter()
        .map(|p| {
            let read = |q: &Path| std::fs::read_to_string(q).unwrap_or_default();
            (
                read(p),
                read(&p.with_extension("irld")),
                read(&p.with_extension("spec.toml")),
            )
        })
        .collect()
}

/// Split text into tokens: runs of word characters, runs of spaces, single other chars.
fn tokens(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let class = |c: char| {
        if c.is_alphanumeric() || c == '_' || c == '.' {
            0
        } else if c.is_whitespace() {
            1
        } else {
            2
        }
    };
    for c in text.chars() {
        match out.last_mut() {
            Some(last) if class(c) != 2 && last.chars().last().map(class) == Some(class(c)) => {
                last.push(c)
            }
            _ => out.push(c.to_string()),
        }
    }
    out
}

/// Words that make mutations interesting: keywords, operators, brackets, odd literals.
const VOCABULARY: &[&str] = &[
    "BEGIN",
    "END",
    "ENDIF",
    "IF",
    "THEN",
    "ELSE",
    "WHILE",
    "DO",
    "FOR",
    "TO",
    "CASE",
    "OF",
    "ENDCASE",
    "PROCEDURE",
    "FUNCTION",
    "ENDFUNCTION",
    "RETURN",
    "GOTO",
    "MOVE",
    "LIN",
    "PTP",
    "CIRCLE",
    "WITH",
    "RECORD",
    "ARRAY",
    "[",
    "]",
    "(",
    ")",
    ",",
    ";",
    ":",
    ":=",
    "..",
    "=",
    "*",
    "/",
    "{",
    "}",
    "(*",
    "\"",
    "'",
    "99999999999999999999999",
    "1e999",
    "ROBTARGET",
    "ADD_JOINT",
    "VAR",
    "INPUT",
    "AT",
    "0",
    "-",
    "NOT",
    "x",
    "R_SPEED",
    "\u{e4}",
    "\0",
    "[[inputs]]",
    "port",
    "= \"",
    "main = -1",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Insert(usize, usize),
    Swap(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        (any::<usize>(), 0..VOCABULARY.len()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut toks = tokens(text);
    for m in mutations {
        let n = toks.len().max(1);
        match *m {
            Mutation::Delete(i) if !toks.is_empty() => {
                toks.remove(i % n);
            }
            Mutation::Insert(i, w) => {
                let word = VOCABULARY.get(w).copied().unwrap_or(";");
                toks.insert(i % (toks.len() + 1), format!(" {word} "));
            }
            Mutation::Swap(a, b) if !toks.is_empty() => toks.swap(a % n, b % n),
            Mutation::Truncate(i) => toks.truncate(i % (toks.len() + 1)),
            _ => {}
        }
    }
    toks.concat()
}

fn run_timed(
    program: &[u8],
    datalist: Option<&[u8]>,
    spec: Option<&[u8]>,
) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let outcome = check_bytes(
        Input::new("fuzz.irl", program),
        datalist.map(|b| Input::new("fuzz.irld", b)),
        spec.map(|b| Input::new("fuzz.spec.toml", b)),
    );
    let elapsed = start.elapsed();
    // Rendering must not panic either.
    let _ = irl_diagnostics::render::human(&outcome.sources, &outcome.diagnostics, true);
    let _ = irl_diagnostics::render::json_lines(&outcome.sources, &outcome.diagnostics);
    prop_assert!(elapsed < LIMIT, "took {elapsed:?}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_as_every_input(bytes in proptest::collection::vec(any::<u8>(), 0..600), role in 0..3usize) {
        match role {
            0 => run_timed(&bytes, None, None)?,
            1 => run_timed(b"PROGRAM p; BEGIN ENDPROGRAM", Some(&bytes), None)?,
            _ => run_timed(b"PROGRAM p; BEGIN ENDPROGRAM", None, Some(&bytes))?,
        }
    }

    #[test]
    fn random_printable_text_as_a_program(text in "[ -~\n]{0,400}") {
        run_timed(text.as_bytes(), None, None)?;
    }

    #[test]
    fn mutated_examples(which in any::<usize>(), mutations in proptest::collection::vec(mutation(), 1..6), target in 0..3usize) {
        let all = examples();
        prop_assume!(!all.is_empty());
        let (program, datalist, spec) = all.get(which % all.len()).cloned().unwrap_or_default();
        let (p, d, s) = match target {
            0 => (mutate(&program, &mutations), datalist, spec),
            1 => (program, mutate(&datalist, &mutations), spec),
            _ => (program, datalist, mutate(&spec, &mutations)),
        };
        run_timed(p.as_bytes(), Some(d.as_bytes()), Some(s.as_bytes()))?;
    }
}

#[test]
fn mutation_helpers_work() {
    let t = tokens("MOVE LIN p;");
    assert_eq!(t.concat(), "MOVE LIN p;");
    assert_eq!(mutate("a b", &[Mutation::Truncate(1)]), "a");
    assert!(examples().len() >= 6);
}
