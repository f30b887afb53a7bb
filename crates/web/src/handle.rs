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

/// The tool target of a drag from `press` to `at` (css px) in a view whose pointer position and
/// size are `(x, y, w, h)`: in the plane facing the camera, or, with `turn`, `t_world_tool`
/// turned about the viewing direction by the horizontal travel.
pub fn drag_target(
    camera: &Camera,
    t_world_tool: &Pose,
    press: (f64, f64),
    at: (f64, f64),
    (x, y, w, h): (f32, f32, f32, f32),
    turn: bool,
) -> Pose {
    if turn {
        let angle = (at.0 - press.0) * TURN_RAD_PER_PX;
        return dragged_pose(t_world_tool, None, camera.back(), angle);
    }
    let anchor = t_world_tool.translation.vector.map(|c| c as f32).into();
    let position = drag_point(camera, anchor, x, y, w, h);
    dragged_pose(t_world_tool, position, camera.back(), 0.0)
}

/// The joint values that put the tool at `target`, from `q` (rad or m): IK seeded at the arm as
/// it is, with few restarts — a drag moves the target a little each step, so the arm as it is
/// is the best seed, and a step must fit in a frame.
pub fn solve_drag(
    model: &linklab_kin::Model,
    q: &[f64],
    target: &Pose,
) -> linklab_kin::ik::IkResult {
    let opts = linklab_kin::ik::IkOptions {
        max_restarts: DRAG_RESTARTS,
        ..Default::default()
    };
    linklab_kin::ik::solve(model, &linklab_kin::ik::IkTarget::pose(*target), q, &opts)
}

/// IK restarts a drag step may take (each a solve from another seed).
pub const DRAG_RESTARTS: usize = 2;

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
