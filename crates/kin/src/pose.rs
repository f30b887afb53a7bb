//! Rigid transforms and the row-major arrays the design file, the command line and the app
//! exchange them as.

use nalgebra::{Dim, Matrix, Matrix3, Matrix4, RawStorage, Rotation3, Translation3};

/// A rigid transform: rotation matrix + translation (metres).
pub type Pose = nalgebra::IsometryMatrix3<f64>;

/// Largest deviation of `RᵀR` from identity accepted for a rotation block.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// A 3×3 matrix from row-major rows.
pub fn matrix3_from_rows(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| m[r][c])
}

/// A pose from a row-major 4×4 homogeneous matrix (its rotation block is taken as given).
///
/// ```
/// use linklab_kin::pose::{pose_from_rows, pose_to_rows};
/// let m = [[0.0, -1.0, 0.0, 0.1], [1.0, 0.0, 0.0, 0.2], [0.0, 0.0, 1.0, 0.3], [0.0, 0.0, 0.0, 1.0]];
/// assert_eq!(pose_to_rows(&pose_from_rows(&m)), m);
/// ```
pub fn pose_from_rows(m: &[[f64; 4]; 4]) -> Pose {
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    Pose::from_parts(
        Translation3::new(m[0][3], m[1][3], m[2][3]),
        Rotation3::from_matrix_unchecked(r),
    )
}

/// A pose as a row-major 4×4 homogeneous matrix.
pub fn pose_to_rows(t: &Pose) -> [[f64; 4]; 4] {
    let h: Matrix4<f64> = t.to_homogeneous();
    std::array::from_fn(|r| std::array::from_fn(|c| h[(r, c)]))
}

/// A pose from a position (m) and roll, pitch, yaw (rad): `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Roll, pitch, yaw (rad) of a rotation matrix, `R = Rz(yaw) Ry(pitch) Rx(roll)`, that rebuild
/// `R` to rounding even at pitch ±90° (where an `asin` of −r20 loses half the digits): yaw from
/// the first column, then pitch and roll from `Rz(yaw)ᵀ·R = Ry(pitch)·Rx(roll)`, whose
/// entries (cos p, −sin p; cos r, −sin r) are each read where they are large.
pub fn rpy_of(r: &Matrix3<f64>) -> [f64; 3] {
    let yaw = if r[(1, 0)] == 0.0 && r[(0, 0)] == 0.0 {
        0.0
    } else {
        r[(1, 0)].atan2(r[(0, 0)])
    };
    let (sy, cy) = yaw.sin_cos();
    // Row 0 and rows 1–2 of Rz(−yaw)·R: [cos p, ·, ·], [·, cos r, −sin r], [−sin p, ·, ·].
    let m00 = cy * r[(0, 0)] + sy * r[(1, 0)];
    let m11 = -sy * r[(0, 1)] + cy * r[(1, 1)];
    let m12 = -sy * r[(0, 2)] + cy * r[(1, 2)];
    let pitch = (-r[(2, 0)]).atan2(m00);
    let roll = (-m12).atan2(m11);
    [roll, pitch, yaw]
}

/// The 3×3 tensor `m` (rows) seen through the rotation `r`: `r·m·rᵀ`, as rows (an inertia
/// moved into turned axes).
pub fn turned_rows(r: &Matrix3<f64>, m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let t = r * matrix3_from_rows(m) * r.transpose();
    std::array::from_fn(|i| std::array::from_fn(|j| t[(i, j)]))
}

/// Any matrix as a list of rows (for JSON and the app's tables).
pub fn matrix_rows<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    m: &Matrix<f64, R, C, S>,
) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Whether the last row of a row-major 4×4 matrix is exactly `[0, 0, 0, 1]`.
pub fn has_affine_last_row(m: &[[f64; 4]; 4]) -> bool {
    m[3] == [0.0, 0.0, 0.0, 1.0]
}

/// Whether the top-left 3×3 block of a row-major 4×4 matrix is a proper rotation: orthonormal
/// within [`ROTATION_TOLERANCE`] and with determinant +1 (no reflection).
pub fn has_rotation_block(m: &[[f64; 4]; 4]) -> bool {
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    let err = (r.transpose() * r - Matrix3::identity()).abs().max();
    err <= ROTATION_TOLERANCE && r.determinant() > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_checks_reject_reflections_skew_blocks_and_projective_rows() {
        let mut m = [
            [1.0, 0.0, 0.0, 0.5],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        assert!(has_rotation_block(&m) && has_affine_last_row(&m));
        m[2][2] = -1.0; // a reflection: orthonormal, det −1
        assert!(!has_rotation_block(&m));
        m[2][2] = 1.0;
        m[0][1] = 0.1; // not orthonormal
        assert!(!has_rotation_block(&m));
        m[0][1] = 0.0;
        m[3][0] = 1e-9;
        assert!(!has_affine_last_row(&m));
    }

    #[test]
    fn matrix_rows_reads_row_by_row() {
        let m = nalgebra::Matrix2x3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        assert_eq!(
            matrix_rows(&m),
            vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]
        );
    }

    #[test]
    fn rpy_of_rebuilds_the_rotation_to_rounding_even_at_pitch_90_degrees() {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut rng = crate::rng::SplitMix64::new(11);
        let mut cases = vec![
            [0.0, 1.570796325, 0.0],
            [0.3, half_pi, -1.2],
            [2.0, -half_pi, 0.5],
        ];
        for _ in 0..2000 {
            let mut u = || 2.0 * rng.next_f64() - 1.0;
            let pitch = if cases.len() % 2 == 0 {
                half_pi * u()
            } else {
                // Within 1e-6 rad of ±90°.
                half_pi.copysign(u()) + 1e-6 * u()
            };
            cases.push([3.1 * u(), pitch, 3.1 * u()]);
        }
        for rpy in cases {
            let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
            let back = rpy_of(r.matrix());
            let again = Rotation3::from_euler_angles(back[0], back[1], back[2]);
            let err = (again.matrix() - r.matrix()).abs().max();
            assert!(err < 2e-15, "{rpy:?} -> {back:?}: {err:e}");
        }
    }
}
