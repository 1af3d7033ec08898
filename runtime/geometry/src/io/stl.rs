//! STL: binary (80-byte header, u32 count, 50 bytes per triangle) and ASCII
//! (`solid … facet normal … outer loop vertex ×3 endloop endfacet … endsolid`).

use super::MeshFileError;
use crate::mesh::TriMesh;
use nalgebra::Point3;

const HEADER: usize = 80;
const RECORD: usize = 50;

/// Read an STL file, binary or ASCII. A file is binary when its size matches the
/// triangle count in its header (some binary files start with `solid` too).
pub fn read_stl(bytes: &[u8]) -> Result<TriMesh, MeshFileError> {
    if let Some(count) = binary_count(bytes)
        && HEADER + 4 + RECORD * count == bytes.len()
    {
        return read_binary(bytes, count);
    }
    let starts_solid = bytes
        .iter()
        .skip_while(|b| b.is_ascii_whitespace())
        .take(5)
        .copied()
        .collect::<Vec<u8>>()
        .eq_ignore_ascii_case(b"solid");
    if starts_solid {
        return read_ascii(bytes);
    }
    match binary_count(bytes) {
        None => Err(MeshFileError::at(
            bytes.len(),
            None,
            format!(
                "file is {} bytes: too short for a binary STL (84-byte header) and does not start with `solid`",
                bytes.len()
            ),
        )),
        Some(count) => Err(MeshFileError::at(
            HEADER,
            None,
            format!(
                "binary STL header says {count} triangles ({} bytes), but the file has {} bytes",
                HEADER as u64 + 4 + RECORD as u64 * count as u64,
                bytes.len()
            ),
        )),
    }
}

fn binary_count(bytes: &[u8]) -> Option<usize> {
    let c = bytes.get(HEADER..HEADER + 4)?;
    Some(u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize)
}

fn read_binary(bytes: &[u8], count: usize) -> Result<TriMesh, MeshFileError> {
    let mut vertices = Vec::with_capacity(count * 3);
    let mut triangles = Vec::with_capacity(count);
    let records = bytes.get(HEADER + 4..).unwrap_or_default();
    for (t, rec) in records.chunks_exact(RECORD).take(count).enumerate() {
        let base = vertices.len() as u32;
        for k in 0..3 {
            let at = 12 + 12 * k;
            let f = |i: usize| {
                let o = at + 4 * i;
                f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64
            };
            let p = Point3::new(f(0), f(1), f(2));
            if !p.iter().all(|v| v.is_finite()) {
                return Err(MeshFileError::at(
                    HEADER + 4 + RECORD * t + at,
                    None,
                    format!("triangle {t} has a non-finite vertex coordinate"),
                ));
            }
            vertices.push(p);
        }
        triangles.push([base, base + 1, base + 2]);
    }
    let mut mesh =
        TriMesh::new(vertices, triangles).map_err(|e| MeshFileError::at(0, None, e.to_string()))?;
    mesh.weld_exact();
    Ok(mesh)
}

/// Whitespace-separated words with their byte offsets and lines.
struct Words<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> Words<'a> {
    fn next(&mut self) -> Option<(&'a [u8], usize, usize)> {
        while let Some(&b) = self.text.get(self.pos) {
            if b == b'\n' {
                self.line += 1;
            }
            if !b.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self
            .text
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        (self.pos > start).then(|| (&self.text[start..self.pos], start, self.line))
    }

    /// The rest of the current line (a solid's name), skipped.
    fn skip_line(&mut self) {
        while let Some(&b) = self.text.get(self.pos) {
            if b == b'\n' {
                break;
            }
            self.pos += 1;
        }
    }

    fn expect(&mut self, word: &str) -> Result<(), MeshFileError> {
        match self.next() {
            Some((w, _, _)) if w.eq_ignore_ascii_case(word.as_bytes()) => Ok(()),
            Some((w, at, line)) => Err(MeshFileError::at(
                at,
                Some(line),
                format!("expected `{word}`, found `{}`", String::from_utf8_lossy(w)),
            )),
            None => Err(MeshFileError::at(
                self.pos,
                Some(self.line),
                format!("expected `{word}`, found the end of the file"),
            )),
        }
    }

    fn number(&mut self) -> Result<f64, MeshFileError> {
        match self.next() {
            Some((w, at, line)) => std::str::from_utf8(w)
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    MeshFileError::at(
                        at,
                        Some(line),
                        format!(
                            "expected a finite number, found `{}`",
                            String::from_utf8_lossy(w)
                        ),
                    )
                }),
            None => Err(MeshFileError::at(
                self.pos,
                Some(self.line),
                "expected a number, found the end of the file",
            )),
        }
    }
}

fn read_ascii(bytes: &[u8]) -> Result<TriMesh, MeshFileError> {
    let mut w = Words {
        text: bytes,
        pos: 0,
        line: 1,
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut solids = 0usize;
    loop {
        match w.next() {
            None if solids > 0 => break,
            None => {
                return Err(MeshFileError::at(0, Some(1), "no `solid` in the file"));
            }
            Some((word, _, _)) if word.eq_ignore_ascii_case(b"solid") => {
                solids += 1;
                w.skip_line();
            }
            Some((word, at, line)) => {
                return Err(MeshFileError::at(
                    at,
                    Some(line),
                    format!(
                        "expected `solid`, found `{}`",
                        String::from_utf8_lossy(word)
                    ),
                ));
            }
        }
        loop {
            match w.next() {
                Some((word, _, _)) if word.eq_ignore_ascii_case(b"endsolid") => {
                    w.skip_line();
                    break;
                }
                Some((word, _, _)) if word.eq_ignore_ascii_case(b"facet") => {
                    w.expect("normal")?;
                    for _ in 0..3 {
                        w.number()?;
                    }
                    w.expect("outer")?;
                    w.expect("loop")?;
                    let base = vertices.len() as u32;
                    for _ in 0..3 {
                        w.expect("vertex")?;
                        let (x, y, z) = (w.number()?, w.number()?, w.number()?);
                        vertices.push(Point3::new(x, y, z));
                    }
                    w.expect("endloop")?;
                    w.expect("endfacet")?;
                    triangles.push([base, base + 1, base + 2]);
                }
                Some((word, at, line)) => {
                    return Err(MeshFileError::at(
                        at,
                        Some(line),
                        format!(
                            "expected `facet` or `endsolid`, found `{}`",
                            String::from_utf8_lossy(word)
                        ),
                    ));
                }
                None => {
                    return Err(MeshFileError::at(
                        bytes.len(),
                        Some(w.line),
                        "the file ends inside a solid: `endsolid` is missing",
                    ));
                }
            }
        }
    }
    let mut mesh =
        TriMesh::new(vertices, triangles).map_err(|e| MeshFileError::at(0, None, e.to_string()))?;
    mesh.weld_exact();
    Ok(mesh)
}

/// Binary STL of `mesh` (single precision, as the format is; facet normals computed).
pub fn write_stl(mesh: &TriMesh) -> Vec<u8> {
    let n = mesh.triangles().len();
    let mut out = Vec::with_capacity(HEADER + 4 + RECORD * n);
    let mut header = [b' '; HEADER];
    let tag = b"binary STL written by irl-geometry";
    header[..tag.len()].copy_from_slice(tag);
    out.extend_from_slice(&header);
    out.extend_from_slice(&u32::try_from(n).unwrap_or(u32::MAX).to_le_bytes());
    for t in 0..n.min(u32::MAX as usize) {
        let normal = mesh.area_normal(t);
        let normal = normal
            .try_normalize(0.0)
            .unwrap_or_else(nalgebra::Vector3::zeros);
        for v in normal.iter() {
            out.extend_from_slice(&(*v as f32).to_le_bytes());
        }
        for p in mesh.corners(t) {
            for v in p.iter() {
                out.extend_from_slice(&(*v as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::cuboid;
    use nalgebra::Vector3;

    const ASCII_TETRA: &str = "solid t
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid t
";

    #[test]
    fn ascii_tetrahedron_is_welded_and_closed() {
        let m = read_stl(ASCII_TETRA.as_bytes()).unwrap();
        assert_eq!(m.vertices().len(), 4);
        assert!(crate::validate::validate(&m).is_valid());
    }

    #[test]
    fn binary_round_trip() {
        let cube = cuboid(Vector3::new(1.0, 2.0, 3.0)).unwrap();
        let bytes = write_stl(&cube);
        assert_eq!(bytes.len(), 84 + 50 * 12);
        let back = read_stl(&bytes).unwrap();
        assert_eq!(back.vertices().len(), 8);
        assert!((back.signed_volume() - 6.0).abs() < 1e-12);
    }

    #[test]
    fn errors_carry_the_place() {
        let bad = ASCII_TETRA.replace(
            "vertex 0 1 0\n  vertex 1 0 0",
            "vertex 0 x 0\n  vertex 1 0 0",
        );
        let e = read_stl(bad.as_bytes()).unwrap_err();
        assert_eq!(e.line, Some(5));
        assert_eq!(&bad.as_bytes()[e.offset..e.offset + 1], b"x");
        let truncated = &ASCII_TETRA[..ASCII_TETRA.len() - 12];
        assert!(read_stl(truncated.as_bytes()).is_err());
        let mut bin = write_stl(&cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap());
        bin.truncate(200);
        let e = read_stl(&bin).unwrap_err();
        assert_eq!(e.offset, 80);
        assert!(read_stl(b"").is_err());
    }
}
