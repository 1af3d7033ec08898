//! The checker never panics: token soups and mutations of valid programs, parsed with
//! error recovery, go through `sema::check` without a panic.

mod sema_util;

use proptest::prelude::*;

const TOKENS: &[&str] = &[
    "PROGRAM",
    "p",
    ";",
    "VAR",
    "CONST",
    "TYPE",
    "INT",
    "REAL",
    "BOOL",
    "POSE",
    "JOINT",
    "ROBTARGET",
    "ADD_JOINT",
    "ARRAY",
    "[",
    "]",
    "1..3",
    "OF",
    "RECORD",
    "ENDRECORD",
    "LIST",
    ":",
    ":=",
    ",",
    "x",
    "y",
    "f",
    "INPUT",
    "OUTPUT",
    "AT",
    "2",
    "0",
    "-1",
    "2.5",
    "\"s\"",
    "'c'",
    "TRUE",
    "BEGIN",
    "ENDPROGRAM",
    "PROCEDURE",
    "ENDPROCEDURE",
    "FUNCTION",
    "ENDFUNCTION",
    "RETURN",
    "IF",
    "THEN",
    "ELSE",
    "ENDIF",
    "WHILE",
    "DO",
    "ENDWHILE",
    "FOR",
    "TO",
    "BY",
    "ENDFOR",
    "CASE",
    "ENDCASE",
    "GOTO",
    "l",
    "MOVE",
    "INC",
    "PTP",
    "LIN",
    "CIRCLE",
    "WITH",
    "SPEED",
    "TOOL",
    "(",
    ")",
    "+",
    "-",
    "*",
    "/",
    "DIV",
    "MOD",
    "=",
    "<>",
    "AND",
    "NOT",
    ".",
    "POS",
    "X",
    "R_SPEED",
    "R_JOINT_ACT",
    "SIN",
    "ORIZYX",
    "WRITELN",
    "OPEN",
    "HALT",
    "WAIT",
    "SEC",
    "REPEAT",
    "UNTIL",
];

fn check_source(src: &str) {
    let _ = sema_util::run(src);
    let _ = sema_util::run_with(
        "PROGRAM t;\nBEGIN\n MOVE LIN x;\nENDPROGRAM\n",
        Some(src),
        &irl_compiler::sema::SemaConfig {
            main_axes: 3,
            add_axes: 2,
        },
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn token_soup_never_panics(idx in proptest::collection::vec(0..TOKENS.len(), 0..80)) {
        let body: Vec<&str> = idx.iter().map(|&i| TOKENS[i]).collect();
        check_source(&format!("PROGRAM p; {} ENDPROGRAM", body.join(" ")));
        check_source(&body.join(" "));
    }

    #[test]
    fn mutated_programs_never_panic(cut in 0usize..2000, insert in 0..TOKENS.len()) {
        let base = format!(
            "{}\n{}",
            include_str!("../../../examples/p_a_p.irl"),
            sema_util::prog(
                "VAR ARRAY [1..2, 1..3] OF INT : m; POSE : p := ((1, 2, 3), ORIZYX(0, 0, 0));",
                "  m[1, 2] := 3; MOVE LIN (p, p) WITH SPEED := 10; CASE m[1, 1] OF 1..2: HALT; ENDCASE;",
            )
        );
        let at = base.char_indices().map(|(i, _)| i).nth(cut % base.chars().count()).unwrap_or(0);
        let mutated = format!("{} {} {}", &base[..at], TOKENS[insert], &base[at..]);
        check_source(&mutated);
        check_source(sema_util::PAP_DATALIST.get(..at.min(sema_util::PAP_DATALIST.len())).unwrap_or(""));
    }
}
