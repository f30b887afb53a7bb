//! The three unit meshes every solid is an instance of.

use crate::gpu::MeshVertex;

/// Sides of the unit cylinder.
pub const CYLINDER_SEGMENTS: u16 = 24;

/// Unit cylinder: radius 1 about +z, from z = 0 to z = 1, with flat caps; counter-clockwise
/// triangles seen from outside.
pub(crate) fn unit_cylinder() -> (Vec<MeshVertex>, Vec<u16>) {
    let n = CYLINDER_SEGMENTS;
    let mut v = Vec::with_capacity(4 * n as usize + 2);
    let mut idx = Vec::with_capacity(12 * n as usize);
    let ring = |i: u16| {
        let a = std::f32::consts::TAU * i as f32 / n as f32;
        (a.cos(), a.sin())
    };
    // Side: bottom ring 0..n, top ring n..2n.
    for z in [0.0, 1.0] {
        for i in 0..n {
            let (c, s) = ring(i);
            v.push(MeshVertex {
                position: [c, s, z],
                normal: [c, s, 0.0],
            });
        }
    }
    for i in 0..n {
        let j = (i + 1) % n;
        idx.extend_from_slice(&[i, j, n + j, i, n + j, n + i]);
    }
    // Caps: a centre and a ring each.
    for (z, nz) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
        let centre = v.len() as u16;
        v.push(MeshVertex {
            position: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for i in 0..n {
            let (c, s) = ring(i);
            v.push(MeshVertex {
                position: [c, s, z],
                normal: [0.0, 0.0, nz],
            });
        }
        for i in 0..n {
            let (a, b) = (centre + 1 + i, centre + 1 + (i + 1) % n);
            if nz > 0.0 {
                idx.extend_from_slice(&[centre, a, b]);
            } else {
                idx.extend_from_slice(&[centre, b, a]);
            }
        }
    }
    (v, idx)
}

/// Unit cube: the box [−1, 1]³ (half-extent 1, so a cuboid's half-axes are its model columns);
/// counter-clockwise triangles seen from outside.
pub(crate) fn unit_cube() -> (Vec<MeshVertex>, Vec<u16>) {
    // (normal, u, v) with u × v = normal.
    const FACES: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    let mut v = Vec::with_capacity(24);
    let mut idx = Vec::with_capacity(36);
    for (n, u, w) in FACES {
        let base = v.len() as u16;
        for (su, sw) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = [0, 1, 2].map(|k| n[k] + su * u[k] + sw * w[k]);
            v.push(MeshVertex {
                position: p,
                normal: n,
            });
        }
        idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    (v, idx)
}

/// Rings from pole to pole and sides of the unit sphere.
pub const SPHERE_STACKS: u16 = 12;
pub const SPHERE_SLICES: u16 = 24;

/// Unit sphere: radius 1 about the origin, latitude rings (poles included, each pole a ring of
/// coincident vertices); counter-clockwise triangles seen from outside.
pub(crate) fn unit_sphere() -> (Vec<MeshVertex>, Vec<u16>) {
    let (stacks, slices) = (SPHERE_STACKS, SPHERE_SLICES);
    let mut v = Vec::with_capacity(((stacks + 1) * (slices + 1)) as usize);
    let mut idx = Vec::with_capacity(6 * (stacks * slices) as usize);
    for i in 0..=stacks {
        let polar = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let azimuth = std::f32::consts::TAU * j as f32 / slices as f32;
            let p = [
                polar.sin() * azimuth.cos(),
                polar.sin() * azimuth.sin(),
                polar.cos(),
            ];
            v.push(MeshVertex {
                position: p,
                normal: p,
            });
        }
    }
    let at = |i: u16, j: u16| i * (slices + 1) + j;
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // Skip the triangles that collapse at the poles.
            if i > 0 {
                idx.extend_from_slice(&[a, b, d]);
            }
            if i + 1 < stacks {
                idx.extend_from_slice(&[b, c, d]);
            }
        }
    }
    (v, idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle winds counter-clockwise seen from outside: its geometric normal points
    /// the same way as the vertex normals (and away from the axis/centre).
    fn check_outward(v: &[MeshVertex], idx: &[u16], centre_of: impl Fn([f32; 3]) -> [f32; 3]) {
        for t in idx.chunks_exact(3) {
            let t: [u16; 3] = [t[0], t[1], t[2]];
            let p = t.map(|i| nalgebra::Vector3::from(v[i as usize].position));
            let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
            let mid = (p[0] + p[1] + p[2]) / 3.0;
            let out = mid - nalgebra::Vector3::from(centre_of(mid.into()));
            assert!(n.dot(&out) > 0.0, "inward triangle {t:?}");
            let vn = nalgebra::Vector3::from(v[t[0] as usize].normal);
            assert!(n.dot(&vn) > 0.0);
        }
    }

    #[test]
    fn cylinder_is_closed_and_outward() {
        let (v, idx) = unit_cylinder();
        assert_eq!(idx.len(), 12 * CYLINDER_SEGMENTS as usize);
        check_outward(&v, &idx, |p| {
            if p[2] > 0.999 || p[2] < 0.001 {
                [p[0], p[1], 0.5]
            } else {
                [0.0, 0.0, p[2]]
            }
        });
    }

    #[test]
    fn sphere_is_outward_and_round() {
        let (v, idx) = unit_sphere();
        assert_eq!(
            idx.len(),
            6 * ((SPHERE_STACKS - 1) * SPHERE_SLICES) as usize
        );
        assert!(v
            .iter()
            .all(|p| (nalgebra::Vector3::from(p.position).norm() - 1.0).abs() < 1e-6));
        check_outward(&v, &idx, |_| [0.0; 3]);
    }

    #[test]
    fn cube_is_outward() {
        let (v, idx) = unit_cube();
        assert_eq!((v.len(), idx.len()), (24, 36));
        check_outward(&v, &idx, |_| [0.0; 3]);
    }
}
