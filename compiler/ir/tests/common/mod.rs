//! Helpers shared by the integration tests: the corpus folders and rendering.
#![allow(dead_code)]

use irl_diagnostics::{Diagnostic, FileId, SourceMap, render};
use std::path::{Path, PathBuf};

/// `tests/cases/<sub>` of the workspace.
pub fn cases(sub: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/cases")
        .join(sub)
}

/// The `.ir` files of a corpus folder, sorted by name.
pub fn ir_files(sub: &str) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(cases(sub))
        .expect("corpus folder exists")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ir"))
        .map(|p| {
            let name = p
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            let text = std::fs::read_to_string(&p).expect("readable corpus file");
            (name, text)
        })
        .collect();
    v.sort();
    v
}

/// Parse then validate; all diagnostics on failure.
pub fn check(file: FileId, src: &str) -> Result<irl_ir::Module, Vec<Diagnostic>> {
    let m = irl_ir::parse(file, src)?;
    irl_ir::validate(&m)?;
    Ok(m)
}

/// Human rendering of diagnostics against one file.
pub fn rendered(name: &str, src: &str, diags: &[Diagnostic]) -> String {
    let mut map = SourceMap::new();
    map.add(name, src);
    render::human(&map, diags, false)
}
