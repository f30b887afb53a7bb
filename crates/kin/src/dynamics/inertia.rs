//! Joint-space inertia matrix M(q) by the composite-rigid-body algorithm in each joint's own
//! frame, plus the reflected armature G²·Jm on the diagonal.
//!
//! No world frames: composites are carried from the tip to the root one joint frame at a time,
//! and each column's momentum is carried down the chain the same way. Each step is four
//! elementary ones (turns about z and x, shifts along z and x), each touching only a few
//! entries; twists that are multiples of π/2 turn into swaps (see [`Twist`]).
//!
//! The joint frame of joint k is the frame whose z is its axis and that moves with body k (see
//! [`fill`]).

use nalgebra::{DMatrix, Vector3};

use crate::data::{Data, JointTrig};
use crate::dh::for_each_joint_trig;
use crate::dynamics::rne::rne;
use crate::dynamics::terms::RneTerms;
use crate::model::{LinkConst, Model};
use crate::robot::Convention;
use crate::spatial::{Momentum, SpatialInertia};
use crate::twist::{Twist, TwistKind};

/// Axis indices for [`ToParent::shift`].
const X: usize = 0;
const Z: usize = 2;

/// `(c u − s v, s u + c v)`: the pair `(u, v)` turned by an angle with cosine c and sine s.
#[inline(always)]
fn turn(u: f64, v: f64, c: f64, s: f64) -> (f64, f64) {
    (c * u - s * v, s * u + c * v)
}

/// The symmetric 2×2 block `(aa, bb, ab)` turned by an angle with cos 2φ `c2` and sin 2φ `s2`.
#[inline(always)]
fn turn_block(aa: f64, bb: f64, ab: f64, c2: f64, s2: f64) -> (f64, f64, f64) {
    let mean = 0.5 * (aa + bb);
    let diff = 0.5 * (aa - bb);
    let (dc, ds) = (diff * c2 - ab * s2, diff * s2 + ab * c2);
    (mean + dc, mean - dc, ds)
}

/// The elementary steps from one joint frame to the one before it, for a quantity given in the
/// child frame and wanted in the parent frame.
trait ToParent: Sized {
    /// Whether [`ToParent::to_parent`] skips the shift along x where the DH length a is 0, as
    /// most are. Measured (`scripts/bench/wasm-vs-native.sh`): for the composite this takes
    /// 7–15 % off M in WebAssembly (V8) on 6- and 7-joint arms and changes nothing natively; for the momenta it
    /// slows both.
    const SKIPS_ZERO_LENGTH: bool;

    /// Turned by θ about z, `(sin θ, cos θ)` given.
    fn turn_z(self, sc: (f64, f64)) -> Self;
    /// Turned by the twist α about x.
    fn turn_x(self, twist: &Twist) -> Self;
    /// With the child origin at `dist` (m) along the parent's axis `A` ([`X`] or [`Z`]).
    fn shift<const A: usize>(self, dist: f64) -> Self;

    /// Through `Rx(α) Tx(a) Rz(θ) Tz(d)`, the innermost step first: from joint frame j + 1 to
    /// joint frame j, with α and a from `link` and `(sin θ, cos θ)`, d (m) of joint j + 1 (see
    /// [`fill`]).
    #[inline(always)]
    fn to_parent(self, link: &LinkConst, sc: (f64, f64), d: f64) -> Self {
        let turned = self.shift::<Z>(d).turn_z(sc);
        let shifted = if Self::SKIPS_ZERO_LENGTH && link.a == 0.0 {
            turned
        } else {
            turned.shift::<X>(link.a)
        };
        shifted.turn_x(&link.twist)
    }
}

impl ToParent for Momentum {
    const SKIPS_ZERO_LENGTH: bool = false;

    #[inline(always)]
    fn turn_z(self, (s, c): (f64, f64)) -> Self {
        let ([nx, ny, nz], [fx, fy, fz]) = (self.angular, self.linear);
        let ((nx, ny), (fx, fy)) = (turn(nx, ny, c, s), turn(fx, fy, c, s));
        Momentum {
            angular: [nx, ny, nz],
            linear: [fx, fy, fz],
        }
    }

    #[inline(always)]
    fn turn_x(self, twist: &Twist) -> Self {
        let ([nx, ny, nz], [fx, fy, fz]) = (self.angular, self.linear);
        let ((ny, nz), (fy, fz)) = (twist.to_parent(ny, nz), twist.to_parent(fy, fz));
        Momentum {
            angular: [nx, ny, nz],
            linear: [fx, fy, fz],
        }
    }

    /// n += dist·ê_A × f.
    #[inline(always)]
    fn shift<const A: usize>(mut self, dist: f64) -> Self {
        let (b, c) = ((A + 1) % 3, (A + 2) % 3);
        let f = self.linear;
        self.angular[b] -= dist * f[c];
        self.angular[c] += dist * f[b];
        self
    }
}

impl ToParent for SpatialInertia {
    const SKIPS_ZERO_LENGTH: bool = true;

    #[inline(always)]
    fn turn_z(self, (s, c): (f64, f64)) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.rot;
        let [hx, hy, hz] = self.first;
        let (hx, hy) = turn(hx, hy, c, s);
        let (xx, yy, xy) = turn_block(xx, yy, xy, c * c - s * s, 2.0 * s * c);
        let (xz, yz) = turn(xz, yz, c, s);
        SpatialInertia {
            mass: self.mass,
            first: [hx, hy, hz],
            rot: [xx, yy, zz, xy, xz, yz],
        }
    }

    #[inline(always)]
    fn turn_x(self, twist: &Twist) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.rot;
        let [hx, hy, hz] = self.first;
        let (hy, hz) = twist.to_parent(hy, hz);
        let (xy, xz) = twist.to_parent(xy, xz);
        let (yy, zz, yz) = match twist.kind {
            TwistKind::Zero | TwistKind::Half => (yy, zz, yz),
            TwistKind::PlusQuarter | TwistKind::MinusQuarter => (zz, yy, -yz),
            TwistKind::General => {
                let (c, s) = (twist.cos, twist.sin);
                turn_block(yy, zz, yz, c * c - s * s, 2.0 * s * c)
            }
        };
        SpatialInertia {
            mass: self.mass,
            first: [hx, hy, hz],
            rot: [xx, yy, zz, xy, xz, yz],
        }
    }

    /// Parallel axis along axis A: with s = dist·(2h_A + m·dist), the two other diagonal
    /// entries gain s, the entries pairing A with another axis B lose dist·h_B, and h_A gains
    /// m·dist.
    #[inline(always)]
    fn shift<const A: usize>(mut self, dist: f64) -> Self {
        let h = self.first;
        let s = dist * (2.0 * h[A] + self.mass * dist);
        for b in (0..3).filter(|&b| b != A) {
            self.rot[b] += s;
            // [xy, xz, yz] at 3, 4, 5: the pair (a, b) at 2 + a + b.
            self.rot[2 + A + b] -= dist * h[b];
        }
        self.first[A] += self.mass * dist;
        self
    }
}

/// Fills the n×n matrix `m` with M(q) (kg·m², kg·m or kg per entry) for joint values `q`
/// (rad or m).
///
/// ```
/// use linklab_kin::{dynamics, presets, Data, Model};
/// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// let mut m = nalgebra::DMatrix::zeros(6, 6);
/// dynamics::inertia_matrix(&model, &mut data, &[0.0, 0.5, 0.2, 0.0, 0.3, 0.0], &mut m);
/// assert!(m.clone().cholesky().is_some()); // symmetric positive definite
/// assert_eq!(m, m.transpose());
/// ```
// One copy, however many callers: it is large, and a call costs nothing beside it.
#[inline(never)]
pub fn inertia_matrix(model: &Model, s: &mut Data, q: &[f64], m: &mut DMatrix<f64>) {
    assert_eq!(
        m.shape(),
        (model.dof(), model.dof()),
        "inertia buffer must be n×n"
    );
    // Joint frame j + 1 → joint frame j takes the twist and length of link j in standard DH,
    // of link j + 1 in modified DH (see `fill`).
    match model.convention() {
        Convention::Standard => fill(0, model, s, q, m.as_mut_slice()),
        Convention::Modified => fill(1, model, s, q, m.as_mut_slice()),
        Convention::General => by_rne(model, s, q, m.as_mut_slice()),
    }
}

/// M of a general design into column-major `data` (n×n), column by column (see
/// [`column_by_rne`]): n RNE passes. General arms come from URDF files; the DH arms keep the
/// composite-rigid-body loop.
fn by_rne(model: &Model, s: &mut Data, q: &[f64], data: &mut [f64]) {
    for (k, column) in data.chunks_exact_mut(model.dof()).enumerate() {
        column_by_rne(model, s, q, k, column);
    }
}

/// Column `k` of M(q) into `column`: τ(q, 0, e_k) without gravity or friction (the armature
/// included), by RNE.
fn column_by_rne(model: &Model, s: &mut Data, q: &[f64], k: usize, column: &mut [f64]) {
    // Moved out for the pass (no allocation), so that RNE can have `s` to itself.
    let (zeros, mut unit) = (std::mem::take(&mut s.zeros), std::mem::take(&mut s.unit));
    let terms = RneTerms {
        gravity: Vector3::zeros(),
        friction: false,
    };
    unit[k] = 1.0;
    rne(model, s, q, &zeros, &unit, terms, column);
    unit[k] = 0.0;
    (s.zeros, s.unit) = (zeros, unit);
}

/// The diagonal of M(q) (kg·m², kg·m or kg per entry) into `out` (n values), one RNE pass per
/// joint: for what needs only the diagonal (default gains), so that the app's page carries no
/// composite-rigid-body code. Allocates one column.
pub fn inertia_diagonal(model: &Model, s: &mut Data, q: &[f64], out: &mut [f64]) {
    let mut column = vec![0.0; model.dof()];
    for (k, m_kk) in out.iter_mut().enumerate() {
        column_by_rne(model, s, q, k, &mut column);
        *m_kk = column[k];
    }
}

/// [`inertia_matrix`] for a DH model into column-major `data` (n×n).
///
/// Joint frame j (z along joint j, moving with body j) is link frame j + 1 in modified DH. In
/// standard DH it is frame j turned by θ_j and moved by d_j, so that from joint frame j + 1 to
/// joint frame j is `Rx(α_j) Tx(a_j) Rz(θ_{j+1}) Tz(d_{j+1})`: the same steps as modified DH's
/// `Rx(α_{j+1}) Tx(a_{j+1}) Rz(θ_{j+1}) Tz(d_{j+1})`, with the twist and length of link
/// j + `twist_at` (0 in standard DH, 1 in modified). The bodies are given in their joint
/// frames (see [`LinkConst::body`]).
#[inline(always)]
fn fill(twist_at: usize, model: &Model, s: &mut Data, q: &[f64], data: &mut [f64]) {
    let n = model.dof();
    let links = model.links();
    let (trig, momentum) = (&mut s.trig, &mut s.crba_momentum);
    for_each_joint_trig(links, q, |i, _, sc, d| trig[i] = (sc, d));
    let (trig, momentum) = (&trig[..n], &mut momentum[..n]);
    // From the tip down: at joint j, the composite of bodies j..n−1 in joint frame j gives
    // column j's momentum; the momenta of columns j+1.. are carried into joint frame j, where
    // their components along joint j are M's row j.
    let mut composite = SpatialInertia::ZERO;
    let mut step = |j: usize, last: bool| {
        level(
            twist_at,
            links,
            trig,
            momentum,
            data,
            &mut composite,
            j,
            last,
        )
    };
    for j in (1..n).rev() {
        step(j, false);
    }
    if n > 0 {
        step(0, true);
    }
}

/// One step of [`fill`], at joint `j` (see there). At the `last` joint (0) nothing is kept for
/// a later step, so only what M's row 0 needs is computed (the rest is dead code the compiler
/// drops in that copy).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn level(
    twist_at: usize,
    links: &[LinkConst],
    trig: &[JointTrig],
    momentum: &mut [Momentum],
    data: &mut [f64],
    composite: &mut SpatialInertia,
    j: usize,
    last: bool,
) {
    let n = links.len();
    let link = &links[j];
    if j + 1 < n {
        // The link whose twist and length take joint frame j + 1 to joint frame j.
        let twisting = &links[j + twist_at];
        let (sc, d) = trig[j + 1];
        *composite = composite.to_parent(twisting, sc, d);
        for (k, f) in momentum.iter_mut().enumerate().skip(j + 1) {
            let carried = f.to_parent(twisting, sc, d);
            if !last {
                *f = carried;
            }
            let mjk = carried.along_joint(link.revolute);
            data[k * n + j] = mjk;
            data[j * n + k] = mjk;
        }
    }
    *composite = link.body.plus(composite);
    let f = composite.momentum(link.revolute);
    if !last {
        momentum[j] = f;
    }
    data[j * n + j] = f.along_joint(link.revolute) + link.armature;
}

#[cfg(test)]
mod tests {
    /// CRBA against RNE columns on an arm carrying a load off its tool axis (the body that
    /// `Model::carrying` puts back in the last joint frame), in both DH conventions.
    #[test]
    fn m_of_a_loaded_arm_is_its_rne_columns() {
        use crate::robot::Payload;
        use crate::{presets, Data, Model};
        let load = Payload {
            mass: 1.5,
            com: [0.03, -0.02, 0.07],
            inertia: [[2e-3, 1e-4, 0.0], [1e-4, 3e-3, -2e-4], [0.0, -2e-4, 1e-3]],
        };
        for key in ["puma560", "ur5", "panda"] {
            let model = Model::new(presets::robot(key).unwrap())
                .unwrap()
                .carrying(&load);
            let n = model.dof();
            let mut data = Data::new(&model);
            let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.4 * i as f64).collect();
            let mut m = nalgebra::DMatrix::zeros(n, n);
            super::inertia_matrix(&model, &mut data, &q, &mut m);
            let mut columns = nalgebra::DMatrix::zeros(n, n);
            super::by_rne(&model, &mut data, &q, columns.as_mut_slice());
            let scale = columns.amax();
            assert!(
                (&m - &columns).amax() < 1e-12 * scale,
                "{key} ({:?}): {m} vs {columns}",
                model.convention()
            );
        }
    }

    #[test]
    fn the_diagonal_by_rne_is_the_diagonal_of_m() {
        use crate::{presets, Data, Model};
        for key in ["puma560", "panda", "stanford"] {
            let model = Model::new(presets::robot(key).unwrap()).unwrap();
            let mut data = Data::new(&model);
            let q = model.q_mid();
            let n = model.dof();
            let mut m = nalgebra::DMatrix::zeros(n, n);
            super::inertia_matrix(&model, &mut data, &q, &mut m);
            let mut diag = vec![0.0; n];
            super::inertia_diagonal(&model, &mut data, &q, &mut diag);
            for (k, d) in diag.iter().enumerate() {
                assert!(
                    (d - m[(k, k)]).abs() < 1e-12 * m[(k, k)].abs().max(1.0),
                    "{key} M[{k},{k}]"
                );
            }
        }
    }
}
