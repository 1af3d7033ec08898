//! The valid corpus `tests/cases/ir/*.ir`: every file parses, validates, prints back to
//! exactly its own text, and the printed text parses back to an equal module.

mod common;

use irl_diagnostics::FileId;

#[test]
fn valid_corpus_round_trips() {
    let files = common::ir_files("ir");
    assert!(files.len() >= 5, "the valid corpus has its files");
    for (name, src) in files {
        let m = match common::check(FileId(0), &src) {
            Ok(m) => m,
            Err(d) => panic!(
                "{name}.ir:\n{}",
                common::rendered(&format!("{name}.ir"), &src, &d)
            ),
        };
        let printed = irl_ir::print(&m);
        if printed != src {
            let _ = std::fs::write(
                std::env::temp_dir().join(format!("{name}.printed.ir")),
                &printed,
            );
        }
        assert_eq!(
            printed, src,
            "print(parse({name}.ir)) differs from the file"
        );
        let again = irl_ir::parse(FileId(1), &printed).expect("printed text parses");
        assert_eq!(again, m, "parse(print(m)) == m for {name}.ir");
        insta::assert_snapshot!(format!("print_{name}"), printed);
    }
}
