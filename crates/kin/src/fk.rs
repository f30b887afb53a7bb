//! Forward kinematics: every link frame and the end-effector (tool) pose.

use crate::data::Data;
use crate::dh::for_each_accumulated;
use crate::model::Model;
use crate::pose::Pose;

/// Fills `data.t_world_frames` with `[base, base·A1, …, base·A1⋯An]` (tool not applied) and
/// returns the tool pose in the world frame. `q` holds one value per joint (rad or m).
///
/// Panics if `q` or `data` do not match the model (a programming error, not user input).
///
/// ```
/// use linklab_kin::{fk, presets, Data, Model};
/// let model = Model::new(presets::robot("planar3").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// let t_world_tool = fk::link_frames(&model, &mut data, &[0.0, 0.0, 0.0]);
/// // Stretched out along x: the tool sits at the sum of the link lengths.
/// let reach: f64 = model.links().iter().map(|l| l.a).sum();
/// assert!((t_world_tool.translation.x - reach).abs() < 1e-12);
/// assert_eq!(t_world_tool, fk::end_effector(&model, &[0.0, 0.0, 0.0]));
/// ```
pub fn link_frames(model: &Model, data: &mut Data, q: &[f64]) -> Pose {
    frames_into(model, q, &mut data.t_world_frames)
}

/// [`link_frames`] into any buffer of n+1 poses.
pub(crate) fn frames_into(model: &Model, q: &[f64], t_world_frames: &mut [Pose]) -> Pose {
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
    let t = frames_into(model, q, &mut frames);
    (frames, t)
}
