//! Wavefront OBJ: `v x y z [w]` and `f` records (`i`, `i/t`, `i//n`, `i/t/n`, negative
//! indices relative to the last vertex). Polygons are split into triangle fans; texture
//! coordinates, normals, groups and materials are ignored.

use super::MeshFileError;
use crate::mesh::TriMesh;
use nalgebra::Point3;

pub fn read_obj(bytes: &[u8]) -> Result<TriMesh, MeshFileError> {
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut triangles = Vec::new();
    let mut offset = 0usize;
    for (line_index, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = line_index + 1;
        let line_start = offset;
        offset += raw.len() + 1;
        let text = match std::str::from_utf8(raw) {
            Ok(t) => t,
            Err(e) => {
                return Err(MeshFileError::at(
                    line_start + e.valid_up_to(),
                    Some(line_no),
                    "the line is not valid UTF-8",
                ));
            }
        };
        let content = text.split('#').next().unwrap_or("");
        let mut words = content.split_ascii_whitespace().map(|w| {
            (
                w,
                line_start + (w.as_ptr() as usize - text.as_ptr() as usize),
            )
        });
        let Some((keyword, _)) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let mut xyz = [0.0; 3];
                for c in &mut xyz {
                    let Some((w, at)) = words.next() else {
                        return Err(MeshFileError::at(
                            line_start,
                            Some(line_no),
                            "a vertex needs three coordinates",
                        ));
                    };
                    *c = w
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            MeshFileError::at(
                                at,
                                Some(line_no),
                                format!("expected a finite number, found `{w}`"),
                            )
                        })?;
                }
                vertices.push(Point3::new(xyz[0], xyz[1], xyz[2]));
            }
            "f" => {
                let mut corners = Vec::new();
                for (w, at) in words {
                    let index_text = w.split('/').next().unwrap_or("");
                    let bad = |why: String| MeshFileError::at(at, Some(line_no), why);
                    let i: i64 = index_text
                        .parse()
                        .map_err(|_| bad(format!("expected a vertex index, found `{w}`")))?;
                    let n = vertices.len() as i64;
                    let resolved = if i > 0 { i - 1 } else { n + i };
                    if i == 0 || resolved < 0 || resolved >= n {
                        return Err(bad(format!(
                            "vertex index {i} does not name one of the {n} vertices defined so far"
                        )));
                    }
                    corners.push(resolved as u32);
                }
                if corners.len() < 3 {
                    return Err(MeshFileError::at(
                        line_start,
                        Some(line_no),
                        format!(
                            "a face needs at least 3 vertices, this one has {}",
                            corners.len()
                        ),
                    ));
                }
                for k in 1..corners.len() - 1 {
                    triangles.push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            // Everything else (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) carries no solid.
            _ => {}
        }
    }
    TriMesh::new(vertices, triangles).map_err(|e| MeshFileError::at(0, None, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_negative_indices_and_slashes() {
        let src = "# cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3 2\nf 5/1 6/1 7/1 8/1\nf 1//1 2//1 6//1 5//1\nf -6 -5 -1 -2\nf 2 3 7 6\nf 4 1 5 8\n";
        let m = read_obj(src.as_bytes()).unwrap();
        assert_eq!(m.triangles().len(), 12);
        assert!(crate::validate::validate(&m).is_valid());
        assert!((m.signed_volume() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_index_and_number_are_located() {
        let e = read_obj(b"v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert_eq!(e.offset, 22);
        let e = read_obj(b"v 0 nan 0\n").unwrap_err();
        assert_eq!((e.line, e.offset), (Some(1), 4));
        assert!(read_obj(b"v 0 0\n").is_err());
        assert!(read_obj(b"v 0 0 0\nf 1 1\n").is_err());
        assert!(read_obj(&[b'v', b' ', 0xff]).is_err());
    }
}
