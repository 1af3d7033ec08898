//! Readers and the objects loader never panic, whatever the input; CSG volumes obey
//! inclusion–exclusion on random overlaps.

use irl_diagnostics::SourceMap;
use irl_geometry::csg::{CsgNode, CsgOp};
use irl_geometry::io::{read_obj, read_stl};
use irl_geometry::primitives::Primitive;
use irl_geometry::{MassProperties, ObjectsFile};
use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use std::path::Path;

const SAMPLE: &str = include_str!("data/sample.objects.toml");

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mesh_readers_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let _ = read_stl(&bytes);
        let _ = read_obj(&bytes);
        let mut solid = b"solid x\n".to_vec();
        solid.extend_from_slice(&bytes);
        let _ = read_stl(&solid);
    }

    #[test]
    fn objects_loader_never_panics_on_mutated_sample(cut in 0usize..2400, len in 0usize..40, junk in "[\\[\\]{}=,\" a-z0-9.-]{0,12}") {
        let cut = cut.min(SAMPLE.len());
        let end = (cut + len).min(SAMPLE.len());
        if SAMPLE.is_char_boundary(cut) && SAMPLE.is_char_boundary(end) {
            let text = format!("{}{}{}", &SAMPLE[..cut], junk, &SAMPLE[end..]);
            let mut map = SourceMap::new();
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
            let (file, _diags) = ObjectsFile::parse(&mut map, "mutated.toml", &text, &dir);
            if let Some(f) = file {
                // cheap objects only: the CSG ones are evaluated by other tests
                for name in ["golden_box", "tetra", "two_cubes"] {
                    let _ = f.mass_properties(name);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn offset_cubes_obey_inclusion_exclusion(d in prop::array::uniform3(-1.4f64..1.4)) {
        let unit = || CsgNode::primitive(Primitive::Box { size: Vector3::new(1.0, 1.0, 1.0) });
        let moved = || unit().placed(Matrix4::new_translation(&Vector3::from(d)));
        let overlap: f64 = d.iter().map(|x| (1.0 - x.abs()).max(0.0)).product();
        let vol = |op| {
            let m = CsgNode::op(op, vec![unit(), moved()]).evaluate().unwrap();
            MassProperties::of_mesh(&m, 1.0).volume
        };
        prop_assert!((vol(CsgOp::Intersection) - overlap).abs() < 1e-9);
        prop_assert!((vol(CsgOp::Union) - (2.0 - overlap)).abs() < 1e-9);
        prop_assert!((vol(CsgOp::Difference) - (1.0 - overlap)).abs() < 1e-9);
    }
}
