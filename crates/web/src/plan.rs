//! Planning a move in the app: solve IK for a target pose and build the joint trajectory (and
//! its end-effector path) from the current configuration to the solution. Plain Rust.

use linklab_kin::ik::{self, IkOptions, IkResult, IkStatus, IkTarget};
use linklab_kin::trajectory::{self, JointTrajectory};
use linklab_kin::{fk, human, Model, Pose};

/// Plain words for an IK outcome.
pub fn describe(r: &IkResult, length_unit: &str, length_factor: f64) -> String {
    let err = format!(
        "position error {}, rotation error {}",
        human::quantity(r.pos_err_m * length_factor, length_unit),
        human::quantity(r.rot_err_rad.to_degrees(), "°")
    );
    match r.status {
        IkStatus::Converged => format!("Reached the target in {} iterations ({err}).", r.iterations),
        IkStatus::NearSingular => format!(
            "Reached the target, but the arm is near a singularity there: small tool motions need large joint motions ({err})."
        ),
        IkStatus::Unreachable => format!("The target is out of reach. The closest pose found is shown; {err}."),
        IkStatus::Budget => format!("No solution found within {} iterations; the closest pose found has {err}.", r.iterations),
    }
}

/// The longest move the app plans (s).
pub const MAX_MOVE_S: f64 = 600.0;

/// A move duration typed by the user: seconds in `(0, MAX_MOVE_S]`.
pub fn parse_duration(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 && d <= MAX_MOVE_S => Ok(d),
        _ => Err(format!(
            "move duration: enter seconds between 0 and {MAX_MOVE_S}"
        )),
    }
}

/// Solves IK from `q0` (position only when `position_only`).
pub fn solve(model: &Model, target: Pose, position_only: bool, q0: &[f64]) -> IkResult {
    let t = if position_only {
        IkTarget::position_only(target)
    } else {
        IkTarget::pose(target)
    };
    ik::solve(model, &t, q0, &IkOptions::default())
}

/// A quintic joint move from `q0` to `qf` over `duration_s`, sampled at `samples` instants,
/// and the end-effector path along it (world, m).
pub fn joint_move(
    model: &Model,
    q0: &[f64],
    qf: &[f64],
    duration_s: f64,
    samples: usize,
) -> (JointTrajectory, Vec<[f64; 3]>) {
    let t = trajectory::linspace(duration_s, samples.max(2));
    let traj = trajectory::jtraj(q0, qf, &t);
    let path = traj
        .q
        .iter()
        .map(|q| {
            let p = fk::end_effector(model, q).translation.vector;
            [p.x, p.y, p.z]
        })
        .collect();
    (traj, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::pose::pose_from_xyz_rpy;

    #[test]
    fn durations_are_positive_finite_seconds_up_to_the_limit() {
        assert_eq!(parse_duration(" 2.5 "), Ok(2.5));
        assert_eq!(parse_duration("600"), Ok(600.0));
        for bad in ["0", "-1", "600.1", "NaN", "inf", "two", ""] {
            assert!(
                parse_duration(bad).unwrap_err().contains("move duration"),
                "{bad:?}"
            );
        }
    }
    use linklab_kin::presets;

    #[test]
    fn solves_a_reachable_pose_and_plans_a_move_to_it() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let q_goal = [0.3, 0.5, -0.8, 0.2, 0.6, -0.4];
        let target = fk::end_effector(&model, &q_goal);
        let q0 = model.robot().q_home();
        let r = solve(&model, target, false, &q0);
        assert!(r.status.reached(), "{:?}", r.status);
        let reached = fk::end_effector(&model, &r.q);
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-6);
        let (traj, path) = joint_move(&model, &q0, &r.q, 2.0, 50);
        assert_eq!(path.len(), 50);
        assert!(traj
            .q
            .last()
            .unwrap()
            .iter()
            .zip(&r.q)
            .all(|(a, b)| (a - b).abs() < 1e-12));
        let end = path.last().unwrap();
        assert!((end[0] - target.translation.x).abs() < 1e-6);
        assert!(describe(&r, "m", 1.0).starts_with("Reached"));
    }

    #[test]
    fn an_unreachable_target_says_so() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let r = solve(
            &model,
            pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]),
            false,
            &model.robot().q_home(),
        );
        assert_eq!(r.status, IkStatus::Unreachable);
        assert!(describe(&r, "m", 1.0).contains("out of reach"));
    }

    #[test]
    fn rpy_matches_the_readout_convention() {
        let t = pose_from_xyz_rpy([0.1, 0.2, 0.3], [0.1, -0.2, 0.3]);
        let (r, p, y) = t.rotation.euler_angles();
        assert!((r - 0.1).abs() < 1e-12 && (p + 0.2).abs() < 1e-12 && (y - 0.3).abs() < 1e-12);
    }
}
