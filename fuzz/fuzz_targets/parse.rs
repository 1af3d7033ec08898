//! Fuzz the IRL front door: any bytes, read as (lossy) UTF-8, go through both parsers.
//! The parsers must return (never panic, never loop) and every diagnostic span must lie
//! inside the input on character boundaries.

#![no_main]

use irl_diagnostics::{Diagnostic, FileId};
use libfuzzer_sys::fuzz_target;

fn check(src: &str, diags: &[Diagnostic]) {
    for d in diags {
        for l in &d.labels {
            let (s, e) = (l.span.start as usize, l.span.end as usize);
            assert!(s <= e && e <= src.len());
            assert!(src.is_char_boundary(s) && src.is_char_boundary(e));
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let (program, diags) = irl_syntax::parse_program(FileId(0), &src);
    check(&src, &diags);
    let _ = irl_syntax::dump(&program);
    let (list, diags) = irl_syntax::parse_datalist(FileId(0), &src);
    check(&src, &diags);
    let _ = irl_syntax::dump_datalist(&list);
});
