//! Objects in the scene: where each one is, how far a point is from it and its inertia as a
//! uniform solid. What a program does with them is [`crate::program::carries`].

use nalgebra::{Point3, Vector3};

use crate::pose::{pose_from_xyz_rpy, Pose};
use crate::robot::{SceneObject, Shape};

/// How far from an object's surface the tool point may be and still grip it (m).
pub const GRIP_TOLERANCE_M: f64 = 0.01;

/// The object's frame in the world (its centre, its axes).
pub fn t_world_object(o: &SceneObject) -> Pose {
    pose_from_xyz_rpy(o.xyz, o.rpy)
}

/// Distance (m) from the world point `p` to the surface of `o` placed at `t_world_object`;
/// 0 inside.
pub fn distance(o: &SceneObject, t_world_object: &Pose, p: &Point3<f64>) -> f64 {
    let local = t_world_object.inverse_transform_point(p).coords;
    match o.shape {
        Shape::Box { size } => {
            let outside = Vector3::from_fn(|k, _| (local[k].abs() - 0.5 * size[k]).max(0.0));
            outside.norm()
        }
        Shape::Cylinder { radius, height } => {
            let radial = (local.xy().norm() - radius).max(0.0);
            let axial = (local.z.abs() - 0.5 * height).max(0.0);
            radial.hypot(axial)
        }
        Shape::Sphere { radius } => (local.norm() - radius).max(0.0),
    }
}

/// Inertia of `o` as a uniform solid about its centre, in its own axes (kg·m², row-major).
pub fn inertia(o: &SceneObject) -> [[f64; 3]; 3] {
    let m = o.mass;
    let diagonal = match o.shape {
        Shape::Box { size: [x, y, z] } => {
            [y * y + z * z, x * x + z * z, x * x + y * y].map(|s| m * s / 12.0)
        }
        Shape::Cylinder {
            radius: r,
            height: h,
        } => {
            let across = m * (3.0 * r * r + h * h) / 12.0;
            [across, across, 0.5 * m * r * r]
        }
        Shape::Sphere { radius: r } => [0.4 * m * r * r; 3],
    };
    let [xx, yy, zz] = diagonal;
    [[xx, 0.0, 0.0], [0.0, yy, 0.0], [0.0, 0.0, zz]]
}
