//! The CPU side of a frame: a [`Scene`] turned into instances of the unit meshes and line
//! vertices, exactly as the GPU buffers take them (no GPU needed, so native tests reach it).

use linklab_kin::scene::{Rgba, Scene};
use nalgebra::{Matrix3, Vector3};

use crate::color::{brighten, linear, mix};
use crate::gpu::{InstanceRaw, LineVertex};
use crate::grid::{scene_scale, Grid};

/// Colour of the trajectory path (sRGB).
pub const PATH_COLOR: Rgba = [1.0, 0.8, 0.25, 1.0];
/// Colour of the manipulability ellipsoid (sRGB).
pub const ELLIPSOID_COLOR: Rgba = [0.45, 0.9, 1.0, 1.0];
/// Colour of the way-point markers (sRGB).
pub const WAYPOINT_COLOR: Rgba = [1.0, 0.55, 0.2, 1.0];
/// Triad axis colours x, y, z (sRGB).
pub const AXIS_COLORS: [Rgba; 3] = [
    [0.86, 0.2, 0.2, 1.0],
    [0.25, 0.75, 0.3, 1.0],
    [0.25, 0.45, 0.95, 1.0],
];

/// Triad arrow radius as a fraction of its length: normal and highlighted.
const TRIAD_RADIUS: f32 = 0.035;
const TRIAD_RADIUS_HIGHLIGHT: f32 = 0.065;
/// How much a highlighted (selected) link or triad moves towards white.
const HIGHLIGHT: f32 = 0.45;
/// How much of its own colour a ghost triad keeps (the rest is background).
const GHOST_KEEP: f32 = 0.4;
/// Way-point marker half-size as a fraction of the scene scale.
const WAYPOINT_HALF: f32 = 0.012;

/// One frame's instances (all cylinders, then all cubes, then all spheres, then one per mesh
/// part) and line vertices; the Vecs are reused from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct Geometry {
    pub instances: Vec<InstanceRaw>,
    pub lines: Vec<LineVertex>,
    /// The mesh id of each mesh-part instance, in order (the last `mesh_ids.len()` instances).
    pub mesh_ids: Vec<u32>,
}

impl Geometry {
    /// Turns the scene into instances (cylinders, cubes, spheres) and line vertices, reusing the
    /// scratch Vecs; returns the number of cylinder and of cube instances.
    pub(crate) fn fill(&mut self, scene: &Scene) -> (u32, u32) {
        self.instances.clear();
        self.lines.clear();
        self.mesh_ids.clear();
        let scale = scene_scale(scene);
        let highlight = |color: Rgba, link: Option<u32>| {
            if link.is_some() && link == scene.selected {
                brighten(color, HIGHLIGHT)
            } else {
                color
            }
        };
        for c in &scene.cylinders {
            if let Some(inst) =
                cylinder_instance(c.from, c.to, c.radius, highlight(c.color, c.link))
            {
                self.instances.push(inst);
            }
        }
        for t in &scene.triads {
            let radius = t.scale
                * if t.highlighted {
                    TRIAD_RADIUS_HIGHLIGHT
                } else {
                    TRIAD_RADIUS
                };
            for (axis, color) in t.axes.iter().zip(AXIS_COLORS) {
                let color = if t.ghost {
                    mix(scene.background, color, GHOST_KEEP)
                } else if t.highlighted {
                    brighten(color, HIGHLIGHT)
                } else {
                    color
                };
                let tip = [0, 1, 2].map(|k| t.origin[k] + axis[k] * t.scale);
                if let Some(inst) = cylinder_instance(t.origin, tip, radius, color) {
                    self.instances.push(inst);
                }
            }
        }
        let n_cyl = self.instances.len() as u32;
        for b in &scene.cuboids {
            let cols = b.half_axes.map(Vector3::from);
            self.instances
                .push(instance(b.center.into(), cols, highlight(b.color, b.link)));
        }
        let h = scale * WAYPOINT_HALF;
        for p in &scene.waypoints {
            let cols = [Vector3::x() * h, Vector3::y() * h, Vector3::z() * h];
            self.instances
                .push(instance((*p).into(), cols, WAYPOINT_COLOR));
        }
        let n_cube = self.instances.len() as u32 - n_cyl;
        for s in &scene.spheres {
            let cols = [Vector3::x(), Vector3::y(), Vector3::z()].map(|a| a * s.radius);
            self.instances
                .push(instance(s.center.into(), cols, highlight(s.color, s.link)));
        }
        for m in &scene.meshes {
            let [x, y, z, origin] = m.columns.map(Vector3::from);
            self.instances
                .push(instance(origin, [x, y, z], highlight(m.color, m.link)));
            self.mesh_ids.push(m.mesh);
        }
        Grid::of(scene).lines(scene.grid, &mut self.lines);
        let strips = std::iter::once((&scene.path, PATH_COLOR))
            .chain(scene.ellipsoid.iter().map(|l| (l, ELLIPSOID_COLOR)));
        for (strip, color) in strips {
            let color = linear(color);
            for seg in strip.windows(2) {
                for &position in seg {
                    self.lines.push(LineVertex { position, color });
                }
            }
        }
        (n_cyl, n_cube)
    }
}

/// The instance of the unit cylinder spanning `from` → `to` (None when degenerate).
fn cylinder_instance(
    from: [f32; 3],
    to: [f32; 3],
    radius: f32,
    color: Rgba,
) -> Option<InstanceRaw> {
    let (a, b) = (Vector3::from(from), Vector3::from(to));
    let axis = b - a;
    let len = axis.norm();
    if !(len > 1e-9) || !(radius > 0.0) {
        return None;
    }
    let w = axis / len;
    // A helper along the axis component of smallest magnitude is never parallel to w.
    let helper = if w.x.abs() <= w.y.abs() && w.x.abs() <= w.z.abs() {
        Vector3::x()
    } else if w.y.abs() <= w.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let u = w.cross(&helper).normalize();
    let v = w.cross(&u);
    Some(instance(a, [u * radius, v * radius, axis], color))
}

/// Model matrix with columns `cols` and translation `origin`; normal matrix its inverse
/// transpose.
fn instance(origin: Vector3<f32>, cols: [Vector3<f32>; 3], color: Rgba) -> InstanceRaw {
    let m = Matrix3::from_columns(&cols);
    let n = m
        .try_inverse()
        .map(|i| i.transpose())
        .unwrap_or_else(Matrix3::identity);
    let c4 = |v: Vector3<f32>, w: f32| [v.x, v.y, v.z, w];
    InstanceRaw {
        model: [
            c4(cols[0], 0.0),
            c4(cols[1], 0.0),
            c4(cols[2], 0.0),
            c4(origin, 1.0),
        ],
        normal: [0, 1, 2].map(|k| c4(n.column(k).into_owned(), 0.0)),
        color: linear(color),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::scene::{Cuboid, Cylinder, Triad};

    #[test]
    fn cylinder_instance_maps_unit_cylinder_ends_and_normals() {
        let inst = cylinder_instance([0.1, 0.2, 0.3], [0.5, -0.1, 0.9], 0.05, [1.0; 4]).unwrap();
        let m = nalgebra::Matrix4::from_fn(|r, c| inst.model[c][r]);
        let top = m * nalgebra::Vector4::new(0.0, 0.0, 1.0, 1.0);
        assert!((top.xyz() - Vector3::new(0.5, -0.1, 0.9)).norm() < 1e-6);
        let rim = m * nalgebra::Vector4::new(1.0, 0.0, 0.0, 1.0);
        assert!(((rim.xyz() - Vector3::new(0.1, 0.2, 0.3)).norm() - 0.05).abs() < 1e-6);
        // The side normal (1, 0, 0) maps perpendicular to the axis, the cap normal along it.
        let n = Matrix3::from_fn(|r, c| inst.normal[c][r]);
        let axis = Vector3::new(0.4, -0.3, 0.6).normalize();
        assert!((n * Vector3::x()).normalize().dot(&axis).abs() < 1e-5);
        assert!(((n * Vector3::z()).normalize().dot(&axis) - 1.0).abs() < 1e-5);
        assert!(cylinder_instance([0.0; 3], [0.0; 3], 0.1, [1.0; 4]).is_none());
    }

    #[test]
    fn a_scene_becomes_cylinders_then_cubes_and_the_selected_link_is_brighter() {
        let cylinder = |link| Cylinder {
            from: [0.0; 3],
            to: [0.0, 0.0, 0.5],
            radius: 0.05,
            color: [0.2, 0.4, 0.6, 1.0],
            link,
        };
        let scene = Scene {
            cylinders: vec![cylinder(Some(0)), cylinder(Some(1)), cylinder(None)],
            cuboids: vec![Cuboid {
                center: [0.0; 3],
                half_axes: [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
                color: [1.0; 4],
                link: None,
            }],
            triads: vec![Triad {
                origin: [0.0; 3],
                axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                scale: 0.2,
                highlighted: false,
                ghost: false,
            }],
            waypoints: vec![[0.3, 0.0, 0.0]],
            path: vec![[0.0; 3], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]],
            scale: 1.0,
            selected: Some(1),
            ..Scene::default()
        };
        let mut g = Geometry::default();
        let (n_cyl, _) = g.fill(&scene);
        // Three link cylinders and three triad arrows, then the cuboid and the way-point cube.
        assert_eq!(n_cyl, 6);
        assert_eq!(g.instances.len(), 8);
        assert!(
            g.instances[1].color[0] > g.instances[0].color[0],
            "selected link brighter"
        );
        assert_eq!(g.instances[0].color, g.instances[2].color);
        // The grid's lines, then two vertices per path segment.
        let grid_vertices = g.lines.len() - 4;
        assert_eq!(grid_vertices % 4, 0);
        assert_eq!(g.lines[grid_vertices].color, linear(PATH_COLOR));
        // Refilling reuses the buffers and gives the same frame.
        let bytes = |g: &Geometry| bytemuck::cast_slice::<_, u8>(&g.instances).to_vec();
        let first = (bytes(&g), g.lines.len());
        g.fill(&scene);
        assert_eq!((bytes(&g), g.lines.len()), first);
    }
}
