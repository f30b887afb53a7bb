//! What a planned program does to the scene's objects: which object each `Grip` takes (the one
//! the tool touches), where it is at any time — carried rigidly with the tool from its `Grip` to
//! its `Release`, then left where it was put — and the torques with its load while carried.

use nalgebra::Point3;

use super::compile::{Event, EventKind};
use super::error::ProgramError;
use crate::data::Data;
use crate::dynamics::{rne, RneTerms};
use crate::fk;
use crate::model::Model;
use crate::objects::{distance, inertia, t_world_object, GRIP_TOLERANCE_M};
use crate::pose::Pose;
use crate::robot::{Payload, SceneObject};
use crate::trajectory::plan::PlannedTrajectory;

/// An object carried by the tool from `t_grip_s` to `t_release_s` (`None`: to the end).
#[derive(Clone, Debug, PartialEq)]
pub struct Carry {
    /// Index in the design's objects.
    pub object: usize,
    pub t_grip_s: f64,
    pub t_release_s: Option<f64>,
    /// The object in the tool frame while carried.
    pub t_tool_object: Pose,
}

/// Numbers per carry in [`pack_carries`].
const CARRY_STRIDE: usize = 15;

/// Carries as one flat array, for handing across a thread: per carry `object, t_grip,
/// t_release (−1: none), t_tool_object` (its top three rows, row-major).
pub fn pack_carries(carries: &[Carry]) -> Vec<f64> {
    let mut out = Vec::with_capacity(CARRY_STRIDE * carries.len());
    for c in carries {
        out.extend([c.object as f64, c.t_grip_s, c.t_release_s.unwrap_or(-1.0)]);
        out.extend(crate::pose::pose_to_rows(&c.t_tool_object)[..3].concat());
    }
    out
}

/// The carries from [`pack_carries`]'s output; `None` when it does not fit together.
pub fn unpack_carries(packed: &[f64]) -> Option<Vec<Carry>> {
    if !packed.len().is_multiple_of(CARRY_STRIDE) {
        return None;
    }
    packed
        .chunks_exact(CARRY_STRIDE)
        .map(|c| {
            let mut rows = [[0.0, 0.0, 0.0, 1.0]; 4];
            rows[..3]
                .iter_mut()
                .enumerate()
                .for_each(|(r, row)| row.copy_from_slice(&c[3 + 4 * r..7 + 4 * r]));
            (c[0] >= 0.0 && c[0].fract() == 0.0).then(|| Carry {
                object: c[0] as usize,
                t_grip_s: c[1],
                t_release_s: (c[2] >= 0.0).then_some(c[2]),
                t_tool_object: crate::pose::pose_from_rows(&rows),
            })
        })
        .collect()
}

impl Carry {
    /// The object's mass, centre and inertia as a load in the tool frame.
    pub fn load(&self, o: &SceneObject) -> Payload {
        let r = self.t_tool_object.rotation.matrix();
        let i = r * crate::pose::matrix3_from_rows(&inertia(o)) * r.transpose();
        Payload {
            mass: o.mass,
            com: self.t_tool_object.translation.vector.into(),
            inertia: [0, 1, 2].map(|a| [0, 1, 2].map(|b| i[(a, b)])),
        }
    }
}

/// The tool pose at time `t_s` of `plan`: at the first sample at or after it (the last one past
/// the end).
fn t_world_tool_at(model: &Model, plan: &PlannedTrajectory, t_s: f64) -> Option<Pose> {
    let s = &plan.samples;
    let k =
        s.t.iter()
            .position(|&t| t >= t_s - 1e-9)
            .or(s.t.len().checked_sub(1))?;
    Some(fk::end_effector(model, &s.q[k]))
}

/// The object a grip with the tool at `t_world_tool` takes: the nearest to the tool point of
/// `objects` (placed at `placed`, world) within [`GRIP_TOLERANCE_M`]; else why none.
pub fn touched(
    objects: &[SceneObject],
    placed: &[Pose],
    t_world_tool: &Pose,
) -> Result<usize, String> {
    let tip = Point3::from(t_world_tool.translation.vector);
    let nearest = objects
        .iter()
        .zip(placed)
        .enumerate()
        .map(|(i, (o, t))| (i, distance(o, t, &tip)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match nearest {
        Some((i, d)) if d <= GRIP_TOLERANCE_M => Ok(i),
        Some((i, d)) => Err(format!(
            "Grip: the tool touches no object (the nearest, {}, is {} away; it must be within {})",
            objects[i].name,
            crate::human::quantity(d, "m"),
            crate::human::quantity(GRIP_TOLERANCE_M, "m")
        )),
        None => Err("Grip: the scene has no objects".into()),
    }
}

/// What each `Grip` and `Release` of a planned program does to `objects`: which object the tool
/// touches at its grip (the nearest within [`GRIP_TOLERANCE_M`]) and until when it is carried.
/// A grip that touches nothing, a grip while carrying, or a release with nothing gripped names
/// its line.
pub fn carries(
    model: &Model,
    objects: &[SceneObject],
    plan: &PlannedTrajectory,
    events: &[Event],
) -> Result<Vec<Carry>, ProgramError> {
    let mut placed: Vec<Pose> = objects.iter().map(t_world_object).collect();
    let mut out: Vec<Carry> = Vec::new();
    for e in events {
        let error = |message: String| ProgramError {
            line: e.line,
            column: 1,
            message,
        };
        let Some(t_world_tool) = t_world_tool_at(model, plan, e.t_s) else {
            return Err(error(
                "the program has no motion to grip or release in".into(),
            ));
        };
        let holding = out.last().filter(|c| c.t_release_s.is_none());
        match (e.kind, holding) {
            (EventKind::Grip, Some(c)) => {
                return Err(error(format!(
                    "Grip while holding {}: Release it first",
                    objects[c.object].name
                )))
            }
            (EventKind::Release, None) => return Err(error("Release with nothing gripped".into())),
            (EventKind::Release, Some(_)) => {
                let c = out.last_mut().expect("a carry is held");
                c.t_release_s = Some(e.t_s);
                placed[c.object] = t_world_tool * c.t_tool_object;
            }
            (EventKind::Grip, None) => {
                let i = touched(objects, &placed, &t_world_tool).map_err(error)?;
                out.push(Carry {
                    object: i,
                    t_grip_s: e.t_s,
                    t_release_s: None,
                    t_tool_object: t_world_tool.inverse() * placed[i],
                });
            }
        }
    }
    Ok(out)
}

/// Where every object is at time `t_s`, the tool then at `t_world_tool`: carried ones with the
/// tool, released ones where they were put, the rest where the design puts them. `carries` are
/// in time order, as [`carries`] gives them.
pub fn poses_at(
    model: &Model,
    objects: &[SceneObject],
    plan: &PlannedTrajectory,
    carries: &[Carry],
    t_s: f64,
    t_world_tool: &Pose,
) -> Vec<Pose> {
    let mut poses: Vec<Pose> = objects.iter().map(t_world_object).collect();
    for c in carries.iter().filter(|c| c.t_grip_s <= t_s) {
        let Some(pose) = poses.get_mut(c.object) else {
            continue;
        };
        *pose = match c.t_release_s {
            Some(t_release) if t_release <= t_s => match t_world_tool_at(model, plan, t_release) {
                Some(t) => t * c.t_tool_object,
                None => *pose,
            },
            _ => t_world_tool * c.t_tool_object,
        };
    }
    poses
}

/// The plan's torques with each carried object's mass and inertia at the tool while carried.
pub fn add_carried_loads(
    model: &Model,
    objects: &[SceneObject],
    plan: &mut PlannedTrajectory,
    carries: &[Carry],
) {
    for c in carries {
        let Some(o) = objects.get(c.object) else {
            continue;
        };
        let loaded = model.carrying(&c.load(o));
        let mut data = Data::new(&loaded);
        let terms = RneTerms::full(&loaded);
        let t_end = c.t_release_s.unwrap_or(f64::INFINITY);
        let s = &plan.samples;
        for (k, tau) in plan.tau.iter_mut().enumerate() {
            if s.t[k] >= c.t_grip_s && s.t[k] < t_end {
                rne(&loaded, &mut data, &s.q[k], &s.qd[k], &s.qdd[k], terms, tau);
            }
        }
    }
}
