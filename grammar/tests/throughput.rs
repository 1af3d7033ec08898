//! Release-only: parse a 100,000-line program, check the memory it takes (AST plus
//! parser transients, measured as growth of the peak resident set) stays under 1 KB per
//! source line, and print the throughput. Run with
//! `cargo test --release -p irl-syntax --test throughput -- --nocapture`.

#[cfg(not(debug_assertions))]
#[path = "support/long_program.rs"]
mod long_program;

/// A field of `/proc/self/status` in kB (Linux only; `None` elsewhere).
#[cfg(not(debug_assertions))]
fn status_kb(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// CPU time this thread has run, in ns (Linux `schedstat`; `None` elsewhere). The
/// machine is shared, so CPU time says more about the parser than wall time.
#[cfg(not(debug_assertions))]
fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

#[cfg(not(debug_assertions))]
#[test]
fn hundred_thousand_lines_fit_in_a_kilobyte_per_line() {
    use irl_diagnostics::FileId;
    use std::time::Instant;

    let src = long_program::long_program(100_000);
    let lines = src.lines().count();
    assert!(lines >= 100_000);
    let before = status_kb("VmHWM:");
    let cpu_before = thread_cpu_ns();
    let start = Instant::now();
    let (program, diags) = irl_syntax::parse_program(FileId(0), &src);
    let took = start.elapsed();
    let cpu = cpu_before
        .zip(thread_cpu_ns())
        .map(|(a, b)| b.saturating_sub(a));
    let after = status_kb("VmHWM:");
    assert!(diags.is_empty(), "{diags:?}");
    assert!(program.decls.len() > 1000);
    let per_line = match (before, after) {
        (Some(b), Some(a)) => Some((a.saturating_sub(b) * 1024) as f64 / lines as f64),
        _ => None,
    };
    println!(
        "{lines} lines, {} bytes: parsed in {took:?} wall = {:.0} lines/s; CPU {} = {} lines/s; peak memory growth {} bytes/line",
        src.len(),
        lines as f64 / took.as_secs_f64(),
        cpu.map_or("n/a".to_owned(), |ns| format!("{:.3} s", ns as f64 / 1e9)),
        cpu.map_or("n/a".to_owned(), |ns| format!(
            "{:.0}",
            lines as f64 / (ns as f64 / 1e9)
        )),
        per_line.map_or("n/a".to_owned(), |b| format!("{b:.0}"))
    );
    if let Some(b) = per_line {
        assert!(b < 1024.0, "{b:.0} bytes per line");
    }
    drop(program);
}
