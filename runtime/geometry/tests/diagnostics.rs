//! Rendered diagnostics of objects files (insta snapshots): what a user sees.

use irl_diagnostics::{SourceMap, render};
use irl_geometry::ObjectsFile;
use std::path::Path;

fn rendered(text: &str, dir: &Path) -> String {
    let mut map = SourceMap::new();
    let (file, mut diags) = ObjectsFile::parse(&mut map, "objects.toml", text, dir);
    if let Some(f) = file {
        diags.extend(f.check_all());
    }
    render::human(&map, &diags, false)
}

#[test]
fn several_errors_in_one_file() {
    let text = r#"[materials]
resin = 1180.0

[objects.plate]
materail = "steel"
shape = { box = [0.1, 0.1] }

[objects.ring]
material = "stainles_steel"
shape = { torus = { major = 0.05, minor = 0.08 } }

[objects.arm]
parts = [{ object = "plat" }, { object = "ring", translate = [0, 0, "up"] }]
"#;
    insta::assert_snapshot!(rendered(text, Path::new(".")));
}

#[test]
fn primitive_error_found_at_evaluation() {
    let text = "[objects.ring]\nmaterial = \"steel\"\nshape = { difference = [\n  { cylinder = { radius = 0.05, height = 0.01 } },\n  { torus = { major = 0.05, minor = 0.08 } },\n] }\n";
    insta::assert_snapshot!(rendered(text, Path::new(".")));
}

#[test]
fn malformed_and_open_mesh_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("open.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n",
    )
    .unwrap();
    let text = "[objects.a]\ndensity = 1\nshape = { mesh = \"bad.obj\" }\n\n[objects.b]\ndensity = 1\nshape = { mesh = \"open.obj\" }\n";
    let out = rendered(text, dir.path());
    // The mesh file's name contains the temporary folder: make it stable.
    let out = out.replace(&dir.path().display().to_string(), "<dir>");
    insta::assert_snapshot!(out);
}
