//! Triangle meshes read from STL files (binary or ASCII), flat-shaded as CAD meshes are drawn.

/// The most triangles one mesh may have: far above a robot part's, small enough for a laptop.
pub const MAX_TRIANGLES: usize = 2_000_000;

/// Numbers a vertex: position (3) then unit normal (3), as the renderer takes them.
pub const VERTEX_FLOATS: usize = 6;

/// A mesh ready to draw: three vertices a triangle, each with its face's normal, in the file's
/// own coordinates (usually m or mm; the visual's scale takes it to m), and its bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// [`VERTEX_FLOATS`] numbers a vertex.
    pub vertices: Vec<f32>,
    /// Smallest and largest coordinates of its vertices.
    pub lo: [f32; 3],
    pub hi: [f32; 3],
}

impl TriMesh {
    /// Reads an STL file. A binary file whose 80-byte header happens to start with `solid` (as
    /// some CAD tools write it) is read as binary: its size gives it away.
    pub fn from_stl(bytes: &[u8]) -> Result<TriMesh, String> {
        let mut owned;
        let mut data = bytes;
        if bytes.starts_with(b"solid") && is_binary_size(bytes) {
            owned = bytes.to_vec();
            owned[..5].fill(0);
            data = &owned;
        }
        let mut cursor = std::io::Cursor::new(data);
        let reader = stl_io::create_stl_reader(&mut cursor)
            .map_err(|e| format!("not a readable STL file: {e}"))?;
        let mut vertices = Vec::new();
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for (k, triangle) in reader.enumerate() {
            let t = triangle.map_err(|e| format!("triangle {}: {e}", k + 1))?;
            if k >= MAX_TRIANGLES {
                return Err(format!("more than {MAX_TRIANGLES} triangles"));
            }
            let p = t.vertices.map(|v| nalgebra::Vector3::from(v.0));
            if p.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
                return Err(format!("triangle {} has a non-finite coordinate", k + 1));
            }
            // The winding's normal: the file's normals are often zero or stale.
            let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
            let normal = if n.norm() > 0.0 {
                n.normalize()
            } else {
                nalgebra::Vector3::z()
            };
            for v in p {
                for c in 0..3 {
                    lo[c] = lo[c].min(v[c]);
                    hi[c] = hi[c].max(v[c]);
                }
                vertices.extend_from_slice(v.as_slice());
                vertices.extend_from_slice(normal.as_slice());
            }
        }
        if vertices.is_empty() {
            return Err("the STL file has no triangles".into());
        }
        Ok(TriMesh { vertices, lo, hi })
    }

    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.vertices.len() / (3 * VERTEX_FLOATS)
    }
}

/// Whether `bytes` are exactly a binary STL's size: an 80-byte header, a triangle count and 50
/// bytes a triangle.
fn is_binary_size(bytes: &[u8]) -> bool {
    bytes.get(80..84).is_some_and(|n| {
        let count = u32::from_le_bytes([n[0], n[1], n[2], n[3]]) as usize;
        bytes.len() == 84 + 50 * count
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A binary STL of `triangles` (header `header`).
    fn binary(header: &[u8], triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut out = vec![0u8; 80];
        out[..header.len()].copy_from_slice(header);
        out.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            out.extend([0u8; 12]);
            for v in t {
                for c in v {
                    out.extend(c.to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 1.0]];

    #[test]
    fn binary_and_ascii_give_the_same_mesh_with_winding_normals() {
        let ascii = "solid part\n facet normal 0 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 2 0 0\n   vertex 0 3 1\n  endloop\n endfacet\nendsolid part\n";
        let a = TriMesh::from_stl(ascii.as_bytes()).unwrap();
        let b = TriMesh::from_stl(&binary(b"binary", &[TRIANGLE])).unwrap();
        // A binary file whose header starts with "solid", as SolidWorks writes them.
        let c = TriMesh::from_stl(&binary(b"solid part", &[TRIANGLE])).unwrap();
        assert_eq!(a, b);
        assert_eq!(b, c);
        assert_eq!((a.triangles(), a.lo, a.hi), (1, [0.0; 3], [2.0, 3.0, 1.0]));
        let n = nalgebra::Vector3::new(a.vertices[3], a.vertices[4], a.vertices[5]);
        let expected = nalgebra::Vector3::new(0.0, -2.0, 6.0).normalize();
        assert!((n - expected).norm() < 1e-6, "{n}");
    }

    #[test]
    fn broken_files_are_refused_with_a_reason() {
        let mut cut = binary(b"", &[TRIANGLE, TRIANGLE]);
        cut.truncate(120);
        for (bytes, says) in [
            (b"hello".to_vec(), "not a readable STL"),
            (binary(b"", &[]), "no triangles"),
            (binary(b"", &[[[f32::NAN; 3]; 3]]), "non-finite"),
            (cut, "triangle"),
        ] {
            let err = TriMesh::from_stl(&bytes).unwrap_err();
            assert!(err.contains(says), "{err}");
        }
    }
}
