//! Objects dragged in the 3D view: which object a press takes hold of (the nearest the
//! pointer's ray meets, in front of any link), and where a drag puts it — moved with the
//! pointer in the plane through the grabbed point that faces the camera. Plain Rust over the
//! camera and the design's objects.

use linklab_kin::robot::{SceneObject, Shape};
use linklab_kin::Pose;
use linklab_render::camera::{Camera, Ray};
use linklab_render::pick::{ray_cylinder, ray_obb, ray_sphere};
use nalgebra::Vector3;

use crate::handle::drag_point;

/// The nearest object that `ray` meets, of `objects` drawn at `poses` (world): its index and
/// the distance along the ray (m). `skip` (a gripped object) is never taken.
pub fn object_under(
    objects: &[SceneObject],
    poses: &[Pose],
    ray: &Ray,
    skip: Option<usize>,
) -> Option<(usize, f32)> {
    objects
        .iter()
        .zip(poses)
        .enumerate()
        .filter(|(i, _)| Some(*i) != skip)
        .filter_map(|(i, (o, pose))| {
            let center = pose.translation.vector.map(|c| c as f32);
            let axis = |k: usize| pose.rotation.matrix().column(k).map(|c| c as f32);
            let t = match o.shape {
                Shape::Box { size } => {
                    let half = [0, 1, 2].map(|k| axis(k) * (0.5 * size[k] as f32));
                    ray_obb(ray, center, &half)
                }
                Shape::Cylinder { radius, height } => {
                    let half = axis(2) * (0.5 * height as f32);
                    ray_cylinder(ray, center - half, center + half, radius as f32)
                }
                Shape::Sphere { radius } => ray_sphere(ray, center, radius as f32),
            };
            Some((i, t?))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Where the centre of an object goes when the point `anchor` (world, m) grabbed on it while
/// its centre was at `center` is dragged to (`x`, `y`) of a `w` × `h` view; None when the ray
/// runs along the drag plane.
pub fn dragged_center(
    camera: &Camera,
    anchor: [f32; 3],
    center: [f64; 3],
    (x, y, w, h): (f32, f32, f32, f32),
) -> Option<[f64; 3]> {
    let p = drag_point(camera, anchor, x, y, w, h)?;
    let shift = Vector3::from(p) - Vector3::from(anchor).map(f64::from);
    Some((Vector3::from(center) + shift).into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_render::camera::StandardView;
    use nalgebra::{Rotation3, Translation3};

    fn object(shape: Shape) -> SceneObject {
        SceneObject {
            name: "o".into(),
            shape,
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            color: None,
            mass: 1.0,
        }
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, y, z), Rotation3::identity())
    }

    fn down_at(x: f32, y: f32) -> Ray {
        Ray {
            origin: Vector3::new(x, y, 5.0),
            dir: Vector3::new(0.0, 0.0, -1.0),
        }
    }

    #[test]
    fn the_nearest_object_under_the_ray_is_taken_and_a_gripped_one_never() {
        let objects = [
            object(Shape::Box {
                size: [0.2, 0.2, 0.2],
            }),
            object(Shape::Sphere { radius: 0.1 }),
            object(Shape::Cylinder {
                radius: 0.05,
                height: 0.4,
            }),
        ];
        // The sphere sits on top of the box; the cylinder stands elsewhere.
        let poses = [at(0.0, 0.0, 0.1), at(0.0, 0.0, 0.3), at(1.0, 0.0, 0.2)];
        let (i, t) = object_under(&objects, &poses, &down_at(0.0, 0.0), None).unwrap();
        assert_eq!(i, 1);
        assert!((t - 4.6).abs() < 1e-5, "sphere top at z = 0.4: t = {t}");
        let (i, t) = object_under(&objects, &poses, &down_at(0.0, 0.0), Some(1)).unwrap();
        assert_eq!(i, 0);
        assert!((t - 4.8).abs() < 1e-5, "box top at z = 0.2: t = {t}");
        let (i, t) = object_under(&objects, &poses, &down_at(1.0, 0.02), None).unwrap();
        assert_eq!(i, 2);
        assert!((t - 4.6).abs() < 1e-5, "cylinder cap at z = 0.4: t = {t}");
        assert_eq!(
            object_under(&objects, &poses, &down_at(0.5, 0.5), None),
            None
        );
    }

    #[test]
    fn a_drag_moves_the_centre_with_the_grabbed_point_in_the_view_plane() {
        let camera = Camera::standard(StandardView::Top);
        let (w, h) = (400.0, 300.0);
        let anchor = [0.1f32, 0.0, 0.2];
        let center = [0.1, 0.0, 0.1];
        // Where the anchor shows, moved 40 px right: along +x in the top view, at the same z.
        let (ax, ay) = camera.project(anchor, w, h).unwrap();
        let moved = dragged_center(&camera, anchor, center, (ax + 40.0, ay, w, h)).unwrap();
        assert!(moved[0] > center[0] + 1e-3, "moved along +x: {moved:?}");
        assert!((moved[1] - center[1]).abs() < 1e-5 && (moved[2] - center[2]).abs() < 1e-5);
        // No pointer motion, no move.
        let still = dragged_center(&camera, anchor, center, (ax, ay, w, h)).unwrap();
        assert!(still.iter().zip(center).all(|(a, b)| (a - b).abs() < 1e-5));
    }
}
