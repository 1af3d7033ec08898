//! Writing to stdout and stderr without panicking: `print!` panics when the reader has
//! gone (`irlsim … | head`), and a closed pipe is no reason to crash. Output that cannot
//! be written is dropped.

use std::io::Write;

/// Write `text` to stdout.
pub fn stdout(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes());
    let _ = out.flush();
}

/// Write `text` to stderr.
pub fn stderr(text: &str) {
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
}
