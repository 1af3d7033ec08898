//! Embeds every page of docs/errors into the binary, so `irlc explain CODE` works from any
//! directory. Generates `$OUT_DIR/error_pages.rs`: a sorted table `(code, include_str!(…))`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let pages_dir = manifest.join("../../docs/errors");
    println!("cargo:rerun-if-changed={}", pages_dir.display());
    let mut pages: Vec<(String, PathBuf)> = Vec::new();
    if let Ok(entries) = std::fs::read_dir(&pages_dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
                continue;
            };
            if path.extension().and_then(|e| e.to_str()) == Some("md") && is_code(stem) {
                println!("cargo:rerun-if-changed={}", path.display());
                let abs = std::fs::canonicalize(&path).unwrap_or(path.clone());
                pages.push((stem.to_string(), abs));
            }
        }
    }
    pages.sort();
    let mut out = String::from("/// Every docs/errors page: (code, markdown), sorted by code.\n");
    out.push_str("pub static ERROR_PAGES: &[(&str, &str)] = &[\n");
    for (code, path) in &pages {
        let _ = writeln!(
            out,
            "    ({code:?}, include_str!({:?})),",
            path.display().to_string()
        );
    }
    out.push_str("];\n");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    if let Err(e) = std::fs::write(Path::new(&out_dir).join("error_pages.rs"), out) {
        // A build script that cannot write its output must stop the build.
        panic!("cannot write error_pages.rs: {e}");
    }
}

/// `E0001`, `W0501`: a letter E or W then four digits.
fn is_code(s: &str) -> bool {
    let b = s.as_bytes();
    b.len() == 5
        && matches!(b.first(), Some(b'E' | b'W'))
        && b.iter().skip(1).all(u8::is_ascii_digit)
}
