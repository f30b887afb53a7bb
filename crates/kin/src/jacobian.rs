//! Geometric Jacobian in the world (base) and end-effector frames, and the measures built on it:
//! Yoshikawa manipulability, condition number and an inverse-condition singularity measure.

use nalgebra::{Matrix3, Matrix6xX, Vector3};

use crate::data::Data;
use crate::fk::link_frames;
use crate::model::Model;
use crate::pose::Pose;
use crate::robot::Convention;

/// Fills `data.jacob0` (6×n, rows `[vx vy vz wx wy wz]`, world axes) for the tool-frame origin
/// at joint values `q` (rad or m), and `data.t_world_frames` on the way. Returns the tool pose.
///
/// ```
/// use linklab_kin::{jacobian, presets, Data, Model};
/// let model = Model::new(presets::robot("planar3").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// jacobian::jacob0(&model, &mut data, &[0.0, 0.0, 0.0]);
/// // Stretched along x, the first joint moves the tool along y at the arm's length (3 m).
/// assert!((data.jacob0[(1, 0)] - 3.0).abs() < 1e-12);
/// assert_eq!(data.jacob0[(5, 0)], 1.0); // about z
/// ```
pub fn jacob0(model: &Model, data: &mut Data, q: &[f64]) -> Pose {
    let t_world_tool = link_frames(model, data, q);
    fill_from_frames(model, &data.t_world_frames, &t_world_tool, &mut data.jacob0);
    t_world_tool
}

/// Fills `jacob0` from link frames (n+1) already computed for the same `q` (see [`link_frames`]).
pub fn fill_from_frames(
    model: &Model,
    t_world_frames: &[Pose],
    t_world_tool: &Pose,
    jacob0: &mut Matrix6xX<f64>,
) {
    let n = model.dof();
    assert_eq!(jacob0.ncols(), n, "Jacobian buffer must have n columns");
    let p_ee = t_world_tool.translation.vector;
    let axis_frame = match model.convention() {
        Convention::Standard => 0,
        Convention::Modified | Convention::General => 1,
    };
    for (i, link) in model.links().iter().enumerate() {
        let frame = &t_world_frames[i + axis_frame];
        let z: Vector3<f64> = frame.rotation.matrix().column(2).into_owned();
        let mut col = jacob0.column_mut(i);
        if link.revolute {
            let v = z.cross(&(p_ee - frame.translation.vector));
            col.fixed_rows_mut::<3>(0).copy_from(&v);
            col.fixed_rows_mut::<3>(3).copy_from(&z);
        } else {
            col.fixed_rows_mut::<3>(0).copy_from(&z);
            col.fixed_rows_mut::<3>(3).fill(0.0);
        }
    }
}

/// Re-expresses a world-axes Jacobian in the tool frame's axes, in place.
pub fn world_to_tool_axes(t_world_tool: &Pose, jac: &mut Matrix6xX<f64>) {
    let r_t = t_world_tool.rotation.matrix().transpose();
    for mut col in jac.column_iter_mut() {
        let v = r_t * col.fixed_rows::<3>(0);
        let w = r_t * col.fixed_rows::<3>(3);
        col.fixed_rows_mut::<3>(0).copy_from(&v);
        col.fixed_rows_mut::<3>(3).copy_from(&w);
    }
}

/// Which rows of the Jacobian a measure uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axes {
    /// All six rows.
    All,
    /// Translational rows vx vy vz.
    Trans,
    /// Rotational rows wx wy wz.
    Rot,
}

/// Yoshikawa manipulability `sqrt(det(J Jᵀ))` over the chosen rows (0 when the arm has fewer
/// joints than rows).
pub fn manipulability(jac: &Matrix6xX<f64>, axes: Axes) -> f64 {
    let det = match axes {
        Axes::All => (jac * jac.transpose()).determinant(),
        Axes::Trans => {
            let j = jac.fixed_rows::<3>(0);
            (j * j.transpose()).determinant()
        }
        Axes::Rot => {
            let j = jac.fixed_rows::<3>(3);
            (j * j.transpose()).determinant()
        }
    };
    det.max(0.0).sqrt()
}

/// The translational velocity ellipsoid at the tool, `{J_v q̇ : |q̇| ≤ 1}` (J_v the rows vx vy
/// vz): its three semi-axes (world axes; m/s per unit joint speed), longest first — the
/// eigenvectors of `J_v J_vᵀ`, each scaled by the square root of its eigenvalue. Their lengths
/// multiply to [`manipulability`] with [`Axes::Trans`]; near a singularity one shrinks to 0.
///
/// ```
/// use linklab_kin::{jacobian, presets, Data, Model};
/// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// jacobian::jacob0(&model, &mut data, &[0.0, 0.8, -2.5, 0.0, 0.6, 0.0]);
/// let [a, b, c] = jacobian::velocity_ellipsoid(&data.jacob0);
/// let w = jacobian::manipulability(&data.jacob0, jacobian::Axes::Trans);
/// assert!((a.norm() * b.norm() * c.norm() - w).abs() < 1e-9 * w.max(1.0));
/// assert!(a.norm() >= b.norm() && b.norm() >= c.norm());
/// ```
pub fn velocity_ellipsoid(jac: &Matrix6xX<f64>) -> [Vector3<f64>; 3] {
    let j = jac.fixed_rows::<3>(0);
    let a: Matrix3<f64> = j * j.transpose();
    let eig = a.symmetric_eigen();
    let mut axes: [(f64, Vector3<f64>); 3] = std::array::from_fn(|k| {
        (
            eig.eigenvalues[k].max(0.0),
            eig.eigenvectors.column(k).into_owned(),
        )
    });
    axes.sort_by(|x, y| y.0.total_cmp(&x.0));
    axes.map(|(lambda, v)| v * lambda.sqrt())
}

/// Singular-value measures of a Jacobian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioning {
    /// σ_max / σ_min (∞ at a singularity).
    pub condition_number: f64,
    /// σ_min / σ_max in [0, 1]: 1 is isotropic, 0 is singular.
    pub inverse_condition: f64,
    /// Smallest of the min(6, n) singular values.
    pub sigma_min: f64,
}

/// Below this inverse condition the UI and IK call a configuration near-singular.
pub const NEAR_SINGULAR_INVERSE_CONDITION: f64 = 1e-3;

/// Conditioning of the task rows of `jac` (all six rows). Allocates (SVD); not for inner loops.
pub fn conditioning(jac: &Matrix6xX<f64>) -> Conditioning {
    let sv = jac.clone().svd(false, false).singular_values;
    let rank_rows = sv.len();
    let s_max = sv.max();
    // With fewer joints than task rows the missing singular values are zero.
    let s_min = if rank_rows < 6 { 0.0 } else { sv.min() };
    let inverse_condition = if s_max > 0.0 { s_min / s_max } else { 0.0 };
    Conditioning {
        condition_number: if s_min > 0.0 {
            s_max / s_min
        } else {
            f64::INFINITY
        },
        inverse_condition,
        sigma_min: s_min,
    }
}

/// Plain-words description of how close a configuration is to a singularity.
pub fn singularity_words(c: &Conditioning, n_joints: usize) -> &'static str {
    if n_joints < 6 {
        "Fewer than six joints: the arm cannot reach every position and orientation."
    } else if c.inverse_condition < NEAR_SINGULAR_INVERSE_CONDITION {
        "Singular: the arm has lost a direction of motion here; IK near this pose is unreliable."
    } else if c.inverse_condition < 0.05 {
        "Close to a singularity: small tool motions need large joint motions."
    } else {
        "Well-conditioned."
    }
}
