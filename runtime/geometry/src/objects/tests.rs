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
    assert_eq!(
        map.snippet(e.primary_span().unwrap()),
        "{ sphere = { radius = -1 } }"
    );
}

#[test]
fn assembly_of_the_sample_keeps_each_part() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let text = include_str!("../../tests/data/sample.objects.toml");
    let mut map = SourceMap::new();
    let (f, d) = ObjectsFile::parse(&mut map, "sample.objects.toml", text, &dir);
    assert!(d.is_empty(), "{d:?}");
    let f = f.unwrap();
    let (mut a, root) = f.assembly("handwheel").unwrap();
    let parts = a.children(root).to_vec();
    assert_eq!(parts.len(), 2);
    let flange = f.mass_properties("flange").unwrap();
    assert_eq!(a.own(parts[0]), Some(flange));
    let before = a.total(root).unwrap();
    // Moving the knob changes the wheel's centre of mass by m_knob·Δ/M, nothing else moves.
    let knob = a.total(parts[1]).unwrap();
    let mut moved = a.placement(parts[1]).unwrap();
    moved.translation.vector.x += 0.01;
    a.set_placement(parts[1], moved);
    let after = a.total(root).unwrap();
    assert!((after.com.x - before.com.x - knob.mass * 0.01 / before.mass).abs() < 1e-15);
    assert_eq!(a.own(parts[0]), Some(flange));
    assert!((after.mass - before.mass).abs() < 1e-15);
}
