//! The tool handle in the 3D view: whether a press grabs it, and where a drag puts the tool —
//! the pointer's ray met with the plane through the grabbed point that faces the camera, and,
//! with the modifier, a turn about the viewing direction. Plain Rust over the camera.

use linklab_kin::Pose;
use linklab_render::camera::Camera;
use nalgebra::{Rotation3, Unit, Vector3};

/// How close (css px) a press must be to the tool's image to grab the handle.
pub const GRAB_PX: f32 = 16.0;
/// Turn (rad) per css px of horizontal drag with the modifier held.
pub const TURN_RAD_PER_PX: f64 = 0.01;

/// Whether a press at (`x`, `y`) in a `w` × `h` view grabs the handle at `tool` (world, m).
pub fn grabs(camera: &Camera, tool: [f32; 3], x: f32, y: f32, w: f32, h: f32) -> bool {
    camera
        .project(tool, w, h)
        .is_some_and(|(tx, ty)| (tx - x).powi(2) + (ty - y).powi(2) <= GRAB_PX * GRAB_PX)
}

/// The point under (`x`, `y`) on the plane through `anchor` (world, m) facing the camera; None
/// when the ray runs along the plane.
pub fn drag_point(
    camera: &Camera,
    anchor: [f32; 3],
    x: f32,
    y: f32,
    w: f32,
    h: f32,
) -> Option<[f64; 3]> {
    let ray = camera.ray(x, y, w, h);
    let normal = camera.back();
    let denom = ray.dir.dot(&normal);
    if denom.abs() < 1e-6 {
        return None;
    }
    let s = (Vector3::from(anchor) - ray.origin).dot(&normal) / denom;
    let p = ray.origin + ray.dir * s;
    Some([p.x as f64, p.y as f64, p.z as f64])
}

/// The dragged tool target: `start` moved to `position` (or kept), turned by `turn_rad` about the
/// viewing direction `back` (from the scene towards the camera).
pub fn dragged_pose(
    start: &Pose,
    position: Option<[f64; 3]>,
    back: Vector3<f32>,
    turn_rad: f64,
) -> Pose {
    let mut t = *start;
    if let Some(p) = position {
        t.translation.vector = Vector3::from(p);
    }
    if turn_rad != 0.0 {
        let axis = Unit::new_normalize(back.map(f64::from));
        t.rotation = Rotation3::from_axis_angle(&axis, turn_rad) * t.rotation;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_render::camera::StandardView;

    #[test]
    fn a_press_on_the_tool_grabs_it_and_a_drag_stays_on_the_view_plane() {
        let camera = Camera::standard(StandardView::Iso);
        let (w, h) = (800.0, 600.0);
        let tool = [0.1, 0.2, 0.3];
        let (tx, ty) = camera.project(tool, w, h).unwrap();
        assert!(grabs(&camera, tool, tx + 5.0, ty - 5.0, w, h));
        assert!(!grabs(&camera, tool, tx + 40.0, ty, w, h));
        // No drag: the point is the tool itself.
        let p = drag_point(&camera, tool, tx, ty, w, h).unwrap();
        assert!(
            (0..3).all(|k| (p[k] - tool[k] as f64).abs() < 1e-4),
            "{p:?}"
        );
        // A drag moves it within the plane facing the camera, and it shows under the pointer.
        let q = drag_point(&camera, tool, tx + 60.0, ty - 30.0, w, h).unwrap();
        let back = camera.back();
        let along = (0..3)
            .map(|k| (q[k] - tool[k] as f64) * back[k] as f64)
            .sum::<f64>();
        assert!(along.abs() < 1e-4, "off the plane by {along}");
        let (qx, qy) = camera.project(q.map(|v| v as f32), w, h).unwrap();
        assert!((qx - (tx + 60.0)).abs() < 0.05 && (qy - (ty - 30.0)).abs() < 0.05);
    }

    #[test]
    fn the_modifier_turns_the_target_about_the_viewing_direction() {
        let start = Pose::identity();
        let back = Vector3::new(0.0, 0.0, 1.0);
        let t = dragged_pose(
            &start,
            Some([0.5, 0.0, 0.2]),
            back,
            std::f64::consts::FRAC_PI_2,
        );
        assert_eq!(t.translation.vector, Vector3::new(0.5, 0.0, 0.2));
        let x = t.rotation * Vector3::x();
        assert!((x - Vector3::y()).norm() < 1e-12, "{x}");
        assert_eq!(dragged_pose(&start, None, back, 0.0), start);
    }
}
