//! One IK evaluation: FK at the attempt's configuration into [`Data`], the error there, and the
//! masked Jacobian.

use super::linalg::mask_rows;
use super::pose_error::PoseErr;
use crate::data::Data;
use crate::fk::frames_into;
use crate::jacobian::fill_from_frames;
use crate::model::Model;
use crate::pose::Pose;

/// FK into `data.t_world_frames` at `data.ik.q`, and the error against `target` there.
#[inline]
pub(crate) fn eval(model: &Model, data: &mut Data, target: &Pose, w: &[f64; 6]) -> (Pose, PoseErr) {
    let t = frames_into(model, &data.ik.q, &mut data.t_world_frames);
    (t, PoseErr::new(target, &t, w))
}

/// FK into `data.ik.frames_trial` at `data.ik.q_trial`, and the error there.
#[inline]
pub(crate) fn eval_trial(
    model: &Model,
    data: &mut Data,
    target: &Pose,
    w: &[f64; 6],
) -> (Pose, PoseErr) {
    let t = frames_into(model, &data.ik.q_trial, &mut data.ik.frames_trial);
    (t, PoseErr::new(target, &t, w))
}

/// Makes the trial point (configuration and frames) current.
#[inline]
pub(crate) fn accept_trial(data: &mut Data) {
    std::mem::swap(&mut data.t_world_frames, &mut data.ik.frames_trial);
    std::mem::swap(&mut data.ik.q, &mut data.ik.q_trial);
}

/// The masked Jacobian at `data.ik.q` into `data.jacob0`, from the frames [`eval`] left (`t`
/// the tool pose it returned).
#[inline]
pub(crate) fn masked_jacobian(model: &Model, data: &mut Data, t: &Pose, w: &[f64; 6]) {
    fill_from_frames(model, &data.t_world_frames, t, &mut data.jacob0);
    if w.iter().any(|&x| x != 1.0) {
        mask_rows(&mut data.jacob0, w);
    }
}
