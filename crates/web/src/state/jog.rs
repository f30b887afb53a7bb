//! Jogging: the arm moved a step at a time from the keyboard, one joint at a time or the tool
//! along and about the axes of the base or the tool frame. A step stops at a joint limit, and a
//! tool step that would bring the arm near a singularity (or out of reach) is refused; each
//! says why.

use linklab_kin::ik::{IkOptions, IkTarget};
use linklab_kin::jacobian;
use linklab_kin::{fk, human, Data, Pose};
use nalgebra::{Rotation3, Translation3, Vector3};

use super::store::Store;

/// What a jog moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JogMode {
    /// One joint (the selected link's).
    Joint,
    /// The tool, along and about the base frame's axes (rotations about the tool point).
    Base,
    /// The tool, along and about its own axes.
    Tool,
}

impl JogMode {
    pub const ALL: [JogMode; 3] = [JogMode::Joint, JogMode::Base, JogMode::Tool];

    pub fn key(self) -> &'static str {
        match self {
            JogMode::Joint => "joint",
            JogMode::Base => "base",
            JogMode::Tool => "tool",
        }
    }
}

/// Step sizes: a revolute joint or a tool turn (rad), a prismatic joint or a tool move (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JogSteps {
    pub angle_rad: f64,
    pub length_m: f64,
}

impl Default for JogSteps {
    /// 1° and 5 mm.
    fn default() -> Self {
        JogSteps {
            angle_rad: 1f64.to_radians(),
            length_m: 0.005,
        }
    }
}

/// A tool jog is refused where the Jacobian's inverse condition would fall below this (the
/// viewport's "Close to a singularity" warning starts at 0.05).
pub const JOG_STOP_INVERSE_CONDITION: f64 = 0.02;
/// A tool step that needs a joint to move more than this (rad or m) is refused: the arm would
/// change its solution branch.
const MAX_JOINT_STEP: f64 = 0.3;

impl Store {
    /// Moves joint `j` one step in the direction of `sign` (±1), stopping at its limit.
    pub fn jog_joint(&mut self, j: usize, sign: f64, steps: JogSteps) -> Result<(), String> {
        let Some(link) = self.model().links().get(j).copied() else {
            return Err(format!("the arm has no joint {}", j + 1));
        };
        let step = if link.revolute {
            steps.angle_rad
        } else {
            steps.length_m
        };
        let now = self.q()[j];
        let [lo, hi] = link.qlim;
        let limit = if sign > 0.0 { hi } else { lo };
        if now == limit {
            return Err(format!(
                "Joint {} is at its {} limit: the jog stopped.",
                j + 1,
                if sign > 0.0 { "upper" } else { "lower" }
            ));
        }
        self.set_joint(j, now + sign.signum() * step);
        Ok(())
    }

    /// Moves the tool one step along (`axis` 0–2: x, y, z) or about (3–5) an axis of the base or
    /// the tool frame in the direction of `sign`; refused (nothing moves) out of reach, at a joint
    /// limit, near a singularity or where a joint would jump.
    pub fn jog_tool(
        &mut self,
        mode: JogMode,
        axis: usize,
        sign: f64,
        steps: JogSteps,
    ) -> Result<(), String> {
        let model = self.model();
        let q = self.q().to_vec();
        let t_world_tool = fk::end_effector(model, &q);
        let e = Vector3::from_fn(|k, _| if k == axis % 3 { sign.signum() } else { 0.0 });
        let frame = match mode {
            JogMode::Tool => t_world_tool.rotation,
            _ => model.t_world_base().rotation,
        };
        let direction = frame * e;
        let target = if axis < 3 {
            Pose::from_parts(
                Translation3::from(t_world_tool.translation.vector + direction * steps.length_m),
                t_world_tool.rotation,
            )
        } else {
            let turn = Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(direction),
                steps.angle_rad,
            );
            Pose::from_parts(t_world_tool.translation, turn * t_world_tool.rotation)
        };
        let position_only = model.dof() < 6;
        if position_only && axis >= 3 {
            return Err(format!(
                "This arm has {} joints: it cannot turn the tool about an axis at will (jog its joints instead).",
                model.dof()
            ));
        }
        let goal = if position_only {
            IkTarget::position_only(target)
        } else {
            IkTarget::pose(target)
        };
        let options = IkOptions {
            max_restarts: 0,
            ..IkOptions::default()
        };
        let r = linklab_kin::ik::solve(model, &goal, &q, &options);
        if !r.status.reached() {
            return Err(format!(
                "The tool cannot go there (position error {}): the jog stopped.",
                human::quantity(r.pos_err_m, "m")
            ));
        }
        let (j, jump) =
            r.q.iter()
                .zip(&q)
                .map(|(a, b)| (a - b).abs())
                .enumerate()
                .fold(
                    (0, 0.0),
                    |best, (j, d)| if d > best.1 { (j, d) } else { best },
                );
        if jump > MAX_JOINT_STEP {
            return Err(format!(
                "That step would swing joint {} by {}: the arm is near a singularity or a limit; the jog stopped.",
                j + 1,
                human::number(jump)
            ));
        }
        // Arms with fewer than six joints are always "singular" in the six-row sense: for them
        // the joint-swing check above is the guard.
        let mut data = Data::new(model);
        jacobian::jacob0(model, &mut data, &r.q);
        let c = jacobian::conditioning(&data.jacob0);
        if !position_only && c.inverse_condition < JOG_STOP_INVERSE_CONDITION {
            return Err(format!(
                "Near a singularity (inverse condition {}): the jog stopped.",
                human::number(c.inverse_condition)
            ));
        }
        self.set_joints(&r.q);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::testing::puma;
    use linklab_kin::presets;

    #[test]
    fn a_joint_jog_steps_and_stops_at_the_limit() {
        let mut s = puma();
        let steps = JogSteps::default();
        let q1 = s.q()[0];
        s.jog_joint(0, 1.0, steps).unwrap();
        assert!((s.q()[0] - q1 - steps.angle_rad).abs() < 1e-12);
        let hi = s.model().links()[0].qlim[1];
        let big = JogSteps {
            angle_rad: 100.0,
            ..steps
        };
        s.jog_joint(0, 1.0, big).unwrap();
        assert_eq!(s.q()[0], hi, "clamped at the limit");
        let e = s.jog_joint(0, 1.0, steps).unwrap_err();
        assert_eq!(e, "Joint 1 is at its upper limit: the jog stopped.");
        s.jog_joint(0, -1.0, steps).unwrap();
        assert!(s.q()[0] < hi);
        assert!(s.jog_joint(9, 1.0, steps).is_err());
    }

    #[test]
    fn a_tool_jog_moves_along_the_base_or_tool_axis_and_keeps_the_rest() {
        let steps = JogSteps::default();
        for mode in [JogMode::Base, JogMode::Tool] {
            let mut s = puma();
            let before = fk::end_effector(s.model(), s.q());
            s.jog_tool(mode, 2, 1.0, steps).unwrap();
            let after = fk::end_effector(s.model(), s.q());
            let axis = match mode {
                JogMode::Tool => before.rotation * Vector3::z(),
                _ => Vector3::z(),
            };
            let moved = after.translation.vector - before.translation.vector;
            assert!(
                (moved - axis * steps.length_m).norm() < 1e-6,
                "{mode:?}: {moved}"
            );
            assert!((before.rotation.inverse() * after.rotation).angle() < 1e-6);
            // A turn about the tool's x axis keeps the tool point.
            s.jog_tool(mode, 3, -1.0, steps).unwrap();
            let turned = fk::end_effector(s.model(), s.q());
            assert!((turned.translation.vector - after.translation.vector).norm() < 1e-6);
            let angle = (after.rotation.inverse() * turned.rotation).angle();
            assert!((angle - steps.angle_rad).abs() < 1e-6, "{angle}");
        }
    }

    #[test]
    fn a_tool_jog_is_refused_out_of_reach_and_near_a_singularity() {
        let mut s = puma();
        let far = JogSteps {
            length_m: 5.0,
            ..JogSteps::default()
        };
        let q = s.q().to_vec();
        let e = s.jog_tool(JogMode::Base, 0, 1.0, far).unwrap_err();
        assert!(e.starts_with("The tool cannot go there"), "{e}");
        assert_eq!(s.q(), &q[..], "nothing moved");
        // Wrist nearly straight (q5 ≈ 0): the Puma's wrist singularity.
        let mut near = q.clone();
        near[4] = 0.01;
        s.set_joints(&near);
        let e = s
            .jog_tool(JogMode::Tool, 3, 1.0, JogSteps::default())
            .unwrap_err();
        assert!(e.contains("singularity"), "{e}");
        let planar = Store::new(presets::robot("planar3").unwrap());
        let mut planar = planar.unwrap();
        let e = planar
            .jog_tool(JogMode::Base, 4, 1.0, JogSteps::default())
            .unwrap_err();
        assert!(e.contains("cannot turn the tool"), "{e}");
    }
}
