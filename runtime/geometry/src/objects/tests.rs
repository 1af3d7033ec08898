use super::*;
use irl_diagnostics::SourceMap;

fn load(text: &str) -> (Option<ObjectsFile>, Vec<Diagnostic>, SourceMap) {
    let mut map = SourceMap::new();
    let (f, d) = ObjectsFile::parse(&mut map, "objects.toml", text, Path::new("."));
    (f, d, map)
}

#[test]
fn box_of_steel() {
    let (f, d, _) = load(
        "[objects.block]\nmaterial = \"steel\"\nshape = { box = [0.1, 0.2, 0.3], translate = [1, 2, 3] }\n",
    );
    assert!(d.is_empty(), "{d:?}");
    let m = f.unwrap().mass_properties("block").unwrap();
    assert!((m.mass - 0.006 * 7850.0).abs() < 1e-9);
    assert!((m.com - nalgebra::Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
}

#[test]
fn errors_point_at_their_key() {
    let text = "[objects.a]\nmaterial = \"stel\"\nshape = { box = [1, 1, 1], colour = 3 }\n";
    let (_, d, map) = load(text);
    let codes: Vec<_> = d.iter().map(|d| d.code.as_str()).collect();
    assert!(codes.contains(&"E3205"), "{codes:?}");
    assert!(codes.contains(&"E3202"), "{codes:?}");
    let unknown = d.iter().find(|d| d.code.as_str() == "E3202").unwrap();
    assert_eq!(map.snippet(unknown.primary_span().unwrap()), "colour");
    let material = d.iter().find(|d| d.code.as_str() == "E3205").unwrap();
    assert_eq!(material.fix.as_ref().unwrap().replacement, "\"steel\"");
}

#[test]
fn cycles_and_unknown_parts() {
    let text = "[objects.a]\nparts = [{ object = \"b\" }]\n[objects.b]\nparts = [{ object = \"a\" }]\n\
[objects.c]\nparts = [{ object = \"nope\" }]\n[objects.d]\nparts = [{ object = \"c\" }]\n";
    let (f, d, _) = load(text);
    let codes: Vec<_> = d.iter().map(|d| d.code.as_str()).collect();
    assert_eq!(codes, vec!["E3206", "E3207"]);
    assert_eq!(f.unwrap().names().count(), 0);
}

#[test]
fn csg_errors_found_at_evaluation_have_the_node_span() {
    let text = "[objects.a]\ndensity = 1\nshape = { union = [{ box = [1, 1, 1] }, { sphere = { radius = -1 } }] }\n";
    let (f, d, map) = load(text);
    assert!(d.is_empty(), "{d:?}");
    let e = f.unwrap().mass_properties("a").unwrap_err();
    assert_eq!(e.code.as_str(), "E3208");
    assert_eq!(map.snippet(e.primary_span().unwrap()), "{ sphere = { radius = -1 } }");
}
