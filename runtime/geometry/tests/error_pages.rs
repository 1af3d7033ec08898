//! Every diagnostic code of this crate has a page docs/errors/CODE.md, and every page in
//! the objects range (E3200–E3299) has an example that raises its code when loaded and
//! evaluated. Blocks fenced as ```file NAME on a page are written beside the example
//! (mesh files the example names).

use irl_diagnostics::SourceMap;
use irl_geometry::ObjectsFile;
use irl_geometry::objects::codes::ALL;
use std::path::{Path, PathBuf};

fn pages_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors")
}

/// (info string, body) of every fenced block after `## Example`.
fn blocks(page: &str) -> Vec<(String, String)> {
    let Some(at) = page.find("## Example") else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut lines = page[at..].lines();
    while let Some(line) = lines.next() {
        if let Some(info) = line.strip_prefix("```") {
            let mut body = String::new();
            for l in lines.by_ref() {
                if l.starts_with("```") {
                    break;
                }
                body.push_str(l);
                body.push('\n');
            }
            out.push((info.trim().to_string(), body));
        }
    }
    out
}

fn codes_raised(page: &str) -> Vec<String> {
    let blocks = blocks(page);
    let dir = tempfile::tempdir().expect("temporary directory");
    for (info, body) in &blocks[1..] {
        if let Some(name) = info.strip_prefix("file ") {
            std::fs::write(dir.path().join(name.trim()), body).expect("write example file");
        }
    }
    let (info, example) = &blocks[0];
    assert_eq!(info, "objects", "the tested example is an objects file");
    let mut map = SourceMap::new();
    let (file, mut diags) = ObjectsFile::parse(&mut map, "objects.toml", example, dir.path());
    if let Some(f) = file {
        diags.extend(f.check_all());
        // Every object the example defines is asked for by name, as `irlsim mass
        // --object NAME` would (an object left out for its errors then gives E3216).
        for line in example.lines() {
            let name = line
                .trim()
                .strip_prefix("[objects.")
                .and_then(|r| r.strip_suffix(']'));
            if let Some(name) = name
                && let Err(d) = f.mass_properties(name)
            {
                diags.push(d);
            }
        }
    }
    diags.iter().map(|d| d.code.as_str().to_string()).collect()
}

#[test]
fn every_code_has_a_page() {
    for code in ALL {
        let p = pages_dir().join(format!("{code}.md"));
        let text =
            std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("{} missing", p.display()));
        assert!(
            text.starts_with(&format!("# {code}: ")),
            "{code}: title line"
        );
        assert!(text.contains("## Fix"), "{code}: Fix section");
    }
}

#[test]
fn every_page_example_raises_its_code() {
    let mut checked = 0;
    for entry in std::fs::read_dir(pages_dir()).expect("docs/errors") {
        let path = entry.expect("entry").path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        if !(stem.starts_with("E32") || stem.starts_with("W32")) {
            continue;
        }
        assert!(
            ALL.iter().any(|c| c.as_str() == stem),
            "{stem} has a page but no constant"
        );
        let page = std::fs::read_to_string(&path).expect("page");
        let raised = codes_raised(&page);
        assert!(
            raised.iter().any(|c| c == stem),
            "{stem}: example raised {raised:?}"
        );
        checked += 1;
    }
    assert_eq!(checked, ALL.len());
}
