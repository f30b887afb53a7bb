//! Forward kinematics: every link frame and the end-effector (tool) pose.

use crate::dh::for_each_accumulated;
use crate::model::Model;
use crate::Pose;

/// Fills `t_world_frames` (length n+1) with `[base, base·A1, …, base·A1⋯An]` (tool not applied)
/// and returns the tool pose in the world frame. `q` holds one value per joint (rad or m).
///
/// Panics if the slice lengths do not match the model (a programming error, not user input).
pub fn link_frames(model: &Model, q: &[f64], t_world_frames: &mut [Pose]) -> Pose {
    assert_eq!(q.len(), model.dof(), "q has the wrong length");
    assert_eq!(
        t_world_frames.len(),
        model.dof() + 1,
        "frame buffer must hold n+1 frames"
    );
    t_world_frames[0] = *model.t_world_base();
    let t = for_each_accumulated(model, q, |i, t| t_world_frames[i + 1] = *t);
    model.flange_to_tool(&t)
}

/// The tool pose in the world frame, `base · A1(q1) ⋯ An(qn) · tool`.
pub fn end_effector(model: &Model, q: &[f64]) -> Pose {
    let t = for_each_accumulated(model, q, |_, _| {});
    model.flange_to_tool(&t)
}

/// Convenience: all n+1 link frames in a new vector plus the tool pose (allocates).
pub fn all_frames(model: &Model, q: &[f64]) -> (Vec<Pose>, Pose) {
    let mut frames = vec![Pose::identity(); model.dof() + 1];
    let t = link_frames(model, q, &mut frames);
    (frames, t)
}
