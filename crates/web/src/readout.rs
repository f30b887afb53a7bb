//! What the matrix viewer shows for the current joint values, computed from the store.

use linklab_kin::jacobian::{self, Axes};
use linklab_kin::pose::{matrix_rows, pose_to_rows};
use linklab_kin::{dh, Data, Pose};

use crate::state::Store;
use crate::units::format_number;

/// The kinematic readout of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// Selected link's transform relative to the previous frame, `A_i`.
    pub t_prev_sel: [[f64; 4]; 4],
    /// Selected link's frame in the world, `base · A_1 ⋯ A_i`.
    pub t_world_sel: [[f64; 4]; 4],
    /// End-effector (tool) pose in the world.
    pub t_world_tool: [[f64; 4]; 4],
    /// Tool position (m).
    pub position_m: [f64; 3],
    /// Tool roll, pitch, yaw (rad): `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub rpy_rad: [f64; 3],
    /// 6×n world-frame Jacobian, row-major, rows `[vx vy vz wx wy wz]`.
    pub jacob0: Vec<Vec<f64>>,
    /// Yoshikawa manipulability (all six rows).
    pub manipulability: f64,
    pub condition_number: f64,
    /// Semi-axes of the translational velocity ellipsoid at the tool (world; m/s per unit joint
    /// speed), longest first.
    pub ellipsoid: [[f64; 3]; 3],
    /// Plain-words singularity warning.
    pub singularity: &'static str,
    /// Whether the configuration is near-singular (for styling the warning).
    pub near_singular: bool,
}

/// Computes the readout and the link frames (n+1) for the store's current configuration.
pub fn compute(store: &Store) -> (Readout, Vec<Pose>, Pose) {
    let model = store.model();
    let n = model.dof();
    let mut data = Data::new(model);
    let t_tool = jacobian::jacob0(model, &mut data, store.q());
    let j0 = &data.jacob0;
    let sel = store.selected().min(n - 1);
    // Each link's own frame (for an imported arm, the URDF's link frame).
    let frames = &data.t_world_frames;
    let t_world_sel = model.t_world_link(sel + 1, &frames[sel + 1]);
    let a_sel = match model.convention() {
        linklab_kin::Convention::General => {
            model.t_world_link(sel, &frames[sel]).inverse() * t_world_sel
        }
        _ => dh::link_transform(model, sel, store.q()[sel]),
    };
    let cond = jacobian::conditioning(j0);
    let (roll, pitch, yaw) = t_tool.rotation.euler_angles();
    let p = t_tool.translation.vector;
    let readout = Readout {
        t_prev_sel: pose_to_rows(&a_sel),
        t_world_sel: pose_to_rows(&t_world_sel),
        t_world_tool: pose_to_rows(&t_tool),
        position_m: [p.x, p.y, p.z],
        rpy_rad: [roll, pitch, yaw],
        jacob0: matrix_rows(j0),
        manipulability: jacobian::manipulability(j0, Axes::All),
        condition_number: cond.condition_number,
        ellipsoid: jacobian::velocity_ellipsoid(j0).map(|a| [a.x, a.y, a.z]),
        singularity: jacobian::singularity_words(&cond, n),
        near_singular: n >= 6 && cond.inverse_condition < 0.05,
    };
    (readout, data.t_world_frames, t_tool)
}

/// A condition number for people: "∞ (singular)" past 1e12, else three significant digits
/// (scientific past 1e4).
pub fn condition_text(condition_number: f64) -> String {
    if !condition_number.is_finite() || condition_number > 1e12 {
        "∞ (singular)".to_string()
    } else {
        linklab_kin::human::number(condition_number)
    }
}

/// The velocity ellipsoid's semi-axis lengths, longest first, for people: "0.912, 0.41, 0.000153".
pub fn ellipsoid_text(axes: &[[f64; 3]; 3]) -> String {
    axes.iter()
        .map(|a| linklab_kin::human::number((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A matrix as tab-separated text rows (for "Copy").
pub fn matrix_text<R: AsRef<[f64]>>(rows: &[R]) -> String {
    rows.iter()
        .map(|r| {
            r.as_ref()
                .iter()
                .map(|v| format_number(*v))
                .collect::<Vec<_>>()
                .join("\t")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::{fk, presets};

    #[test]
    fn readout_matches_fk_and_updates_with_the_joints() {
        let mut store = Store::new(presets::robot("puma560").unwrap()).unwrap();
        let (r0, frames, _) = compute(&store);
        assert_eq!(frames.len(), 7);
        assert_eq!(r0.jacob0.len(), 6);
        assert_eq!(r0.jacob0[0].len(), 6);
        let t = fk::end_effector(store.model(), store.q());
        assert_eq!(
            r0.position_m,
            [t.translation.x, t.translation.y, t.translation.z]
        );
        store.set_joint(0, 0.5);
        let (r1, _, _) = compute(&store);
        assert_ne!(r0.position_m, r1.position_m);
        // Rotating joint 1 (a vertical axis) keeps the height.
        assert!((r0.position_m[2] - r1.position_m[2]).abs() < 1e-12);
    }

    #[test]
    fn condition_numbers_read_plainly_and_singular_ones_say_so() {
        assert_eq!(condition_text(12.5), "12.5");
        assert_eq!(condition_text(123456.0), "1.23e5");
        assert_eq!(condition_text(1234.5678), "1235");
        assert_eq!(condition_text(f64::INFINITY), "∞ (singular)");
        assert_eq!(condition_text(1e13), "∞ (singular)");
    }

    #[test]
    fn matrix_text_is_tab_separated() {
        assert_eq!(matrix_text(&[[1.0, 0.5], [0.0, -2.0]]), "1\t0.5\n0\t-2");
    }
}
