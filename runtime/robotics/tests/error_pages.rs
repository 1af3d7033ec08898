//! Every robot-file and URDF code has a page `docs/errors/CODE.md`, and every page in
//! E3101–E3119 has an example that, run through the loader, raises that code. (Pages
//! E3120–E3125 are `irlsim robot` errors; `runtime/irlsim/tests/robot_cli.rs` runs them.)

use irl_robotics::robot_file::{self, load_robot_str};
use irl_robotics::urdf::{self, UrdfOptions, load_urdf_str};
use std::path::PathBuf;

fn pages_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors")
}

/// The first fenced block after `## Example`: (tag, body).
fn example(page: &str) -> Option<(String, String)> {
    let after = page.split("## Example").nth(1)?;
    let start = after.find("```")?;
    let rest = &after[start + 3..];
    let tag_end = rest.find('\n')?;
    let tag = rest[..tag_end].trim().to_string();
    let body_rest = &rest[tag_end + 1..];
    let end = body_rest.find("```")?;
    Some((tag, body_rest[..end].to_string()))
}

#[test]
fn every_code_has_a_page() {
    for code in robot_file::CODES.iter().chain(urdf::CODES) {
        let p = pages_dir().join(format!("{code}.md"));
        let text =
            std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("missing page {}", p.display()));
        assert!(
            text.starts_with(&format!("# {code}: ")),
            "{code}: title line"
        );
        assert!(text.contains("## Fix"), "{code}: fix section");
    }
}

#[test]
fn every_page_example_raises_its_code() {
    let mut checked = 0;
    for entry in std::fs::read_dir(pages_dir()).expect("docs/errors") {
        let path = entry.expect("entry").path();
        let Some(code) = path
            .file_stem()
            .and_then(|s| s.to_str())
            .map(str::to_string)
        else {
            continue;
        };
        let Ok(num) = code.trim_start_matches('E').parse::<u32>() else {
            continue;
        };
        if !code.starts_with('E') || !(3101..=3119).contains(&num) {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("page");
        let (tag, body) = example(&text).unwrap_or_else(|| panic!("{code}: no example"));
        let diags = match tag.as_str() {
            "robot" => load_robot_str("example.toml", &body).1.err(),
            "urdf" => load_urdf_str("example.urdf", &body, &UrdfOptions::default())
                .1
                .err(),
            other => panic!("{code}: unexpected fence tag `{other}`"),
        }
        .unwrap_or_else(|| panic!("{code}: example loads without error"));
        assert!(
            diags.iter().any(|d| d.code.as_str() == code),
            "{code}: got {:?}",
            diags.iter().map(|d| d.code).collect::<Vec<_>>()
        );
        checked += 1;
    }
    assert_eq!(checked, robot_file::CODES.len() + urdf::CODES.len());
}

#[test]
fn rendered_robot_file_diagnostics() {
    let text = "[robot]\nname = \"r\"\nconvention = \"standard\"\n\n[[joint]]\na = 0.5\nlimits = { lower = 1.0, upper = -1.0 }\nmass = -2.0\n";
    let (map, r) = load_robot_str("r.toml", text);
    let d = r.err().unwrap_or_default();
    insta::assert_snapshot!(irl_diagnostics::render::human(&map, &d, false));
}

#[test]
fn rendered_urdf_diagnostic() {
    let text = "<robot name=\"r\">\n  <link name=\"base\"/>\n  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/>\n    <child link=\"arm\"/>\n  </joint>\n</robot>\n";
    let (map, r) = load_urdf_str("r.urdf", text, &UrdfOptions::default());
    let d = r.err().unwrap_or_default();
    insta::assert_snapshot!(irl_diagnostics::render::human(&map, &d, false));
}
