//! What the solvers share: the pose error, joint-limit projection, small dense linear algebra
//! on stack matrices, the preallocated workspace and the restart driver.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

use super::{IkOptions, IkResult, IkStatus, IkTarget};
use crate::fk::link_frames;
use crate::jacobian::{fill_from_frames, NEAR_SINGULAR_INVERSE_CONDITION};
use crate::model::Model;
use crate::rng::SplitMix64;
use crate::Pose;

/// The mask as 0/1 row weights.
pub(crate) fn weights(mask: &[bool; 6]) -> [f64; 6] {
    let mut w = [0.0; 6];
    for (wi, &m) in w.iter_mut().zip(mask) {
        *wi = if m { 1.0 } else { 0.0 };
    }
    w
}

/// Angle-axis vector of a rotation matrix, robust near θ = 0 and θ = π.
pub(crate) fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    // v = 2 sinθ · a, tr − 1 = 2 cosθ.
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = v.norm();
    let c = r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - 1.0;
    let theta = s.atan2(c);
    if !theta.is_finite() {
        return Vector3::zeros();
    }
    if theta < 3.0 {
        // θ/(2 sinθ) → 1/2 as θ → 0.
        return if s < 1e-300 { v * 0.5 } else { v * (theta / s) };
    }
    // Near π the skew part vanishes: take the axis from the symmetric part,
    // (R + Rᵀ)/2 = cosθ·I + (1 − cosθ)·a·aᵀ.
    let cos_t = (0.5 * c).clamp(-1.0, 1.0);
    let one_minus = 1.0 - cos_t; // ≥ 1 here
    let sym = (r + r.transpose()) * 0.5;
    let mut k = 0;
    for i in 1..3 {
        if sym[(i, i)] > sym[(k, k)] {
            k = i;
        }
    }
    let mut a = Vector3::zeros();
    for i in 0..3 {
        a[i] = (sym[(i, k)] - if i == k { cos_t } else { 0.0 }) / one_minus;
    }
    let na = a.norm();
    if !(na > 0.0) {
        return Vector3::zeros();
    }
    a /= na;
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta.min(PI)
}

/// The masked error of the current tool pose against the target.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PoseErr {
    /// `[p_t − p ; log(R_t Rᵀ)]`, unmasked rows zeroed.
    pub e: Vector6<f64>,
    /// `½ eᵀe` (∞ when not finite).
    pub big_e: f64,
    /// Norm of the position rows (m).
    pub pos: f64,
    /// Norm of the rotation rows (rad).
    pub rot: f64,
}

/// The 6-vector `[dp; dw]` with each row scaled by its mask weight.
#[inline]
pub(crate) fn masked(dp: &Vector3<f64>, dw: &Vector3<f64>, w: &[f64; 6]) -> Vector6<f64> {
    Vector6::new(
        dp.x * w[0],
        dp.y * w[1],
        dp.z * w[2],
        dw.x * w[3],
        dw.y * w[4],
        dw.z * w[5],
    )
}

impl PoseErr {
    #[inline]
    pub fn new(target: &Pose, t: &Pose, w: &[f64; 6]) -> Self {
        let dp = target.translation.vector - t.translation.vector;
        let r_err = target.rotation.matrix() * t.rotation.matrix().transpose();
        Self::from_e(masked(&dp, &log_so3(&r_err), w))
    }

    #[inline]
    pub fn from_e(e: Vector6<f64>) -> Self {
        let p2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        let r2 = e[3] * e[3] + e[4] * e[4] + e[5] * e[5];
        let mut big_e = 0.5 * (p2 + r2);
        if !big_e.is_finite() {
            big_e = f64::INFINITY;
        }
        PoseErr {
            e,
            big_e,
            pos: p2.sqrt(),
            rot: r2.sqrt(),
        }
    }

    #[inline]
    pub fn within(&self, tol_pos: f64, tol_rot: f64) -> bool {
        self.pos <= tol_pos && self.rot <= tol_rot
    }
}

/// Joint `link` after a step `q + scale·dq`, kept within its limits when `limits` is set.
#[inline]
pub(crate) fn stepped_joint(
    link: &crate::model::LinkConst,
    q: f64,
    dq: f64,
    scale: f64,
    limits: bool,
) -> f64 {
    let qi = q + scale * dq;
    if limits {
        project_joint(qi, link.qlim[0], link.qlim[1], link.revolute)
    } else {
        qi
    }
}

/// `q` moved into `[lo, hi]`: revolute joints by a multiple of 2π when that lands inside,
/// otherwise (and for prismatic joints) clamped to the nearer limit (circularly for revolute).
#[inline]
pub(crate) fn project_joint(q: f64, lo: f64, hi: f64, revolute: bool) -> f64 {
    if q >= lo && q <= hi {
        return q;
    }
    if !q.is_finite() {
        return 0.5 * (lo + hi);
    }
    if !revolute {
        return q.clamp(lo, hi);
    }
    // r ≡ q (mod 2π) with r ≤ hi < r + 2π (one subtraction in the usual small-overshoot case).
    let r = if q > hi {
        let over = q - hi;
        if over <= TAU {
            q - TAU
        } else {
            q - TAU * (over / TAU).ceil()
        }
    } else {
        let under = lo - q;
        let r = if under <= TAU {
            q + TAU
        } else {
            q + TAU * (under / TAU).ceil()
        };
        if r > hi {
            r - TAU
        } else {
            r
        }
    };
    if r >= lo && r <= hi {
        return r;
    }
    // In the gap: r < lo and r + 2π > hi. The nearer end, circularly.
    if lo - r <= r + TAU - hi {
        lo
    } else {
        hi
    }
}

pub(crate) fn project_into_limits(model: &Model, q: &mut [f64]) {
    for (qi, link) in q.iter_mut().zip(model.links()) {
        *qi = project_joint(*qi, link.qlim[0], link.qlim[1], link.revolute);
    }
}

/// Multiplies the Jacobian's rows by the mask weights, in place.
#[inline]
pub(crate) fn mask_rows(jac: &mut Matrix6xX<f64>, w: &[f64; 6]) {
    for mut col in jac.column_iter_mut() {
        for r in 0..6 {
            col[r] *= w[r];
        }
    }
}

/// `J_w J_wᵀ` (6×6) of the masked rows.
pub(crate) fn masked_gram(jac: &Matrix6xX<f64>, w: &[f64; 6]) -> Matrix6<f64> {
    let mut g = Matrix6::zeros();
    for col in jac.column_iter() {
        for r in 0..6 {
            let cr = col[r] * w[r];
            if cr == 0.0 {
                continue;
            }
            for s in 0..=r {
                g[(r, s)] += cr * col[s] * w[s];
            }
        }
    }
    for r in 0..6 {
        for s in 0..r {
            g[(s, r)] = g[(r, s)];
        }
    }
    g
}

/// Eigenvalues of a symmetric 6×6 matrix, largest first (allocation-free).
pub(crate) fn sorted_eigenvalues(g: &Matrix6<f64>) -> [f64; 6] {
    if !g.iter().all(|v| v.is_finite()) {
        return [0.0; 6];
    }
    let ev = g.symmetric_eigenvalues();
    let mut out = [0.0; 6];
    for (o, v) in out.iter_mut().zip(ev.iter()) {
        *o = *v;
    }
    out.sort_by(|a, b| b.total_cmp(a));
    out
}

/// σ_r/σ₁ from the Gram matrix `J Jᵀ`, r = `rank` (1 when rank is 0).
pub(crate) fn inverse_condition_from_gram(g: &Matrix6<f64>, rank: usize) -> f64 {
    if rank == 0 {
        return 1.0;
    }
    let ev = sorted_eigenvalues(g);
    let l1 = ev[0];
    if !(l1 > 0.0) {
        return 0.0;
    }
    let lr = ev[rank.min(6) - 1].max(0.0);
    (lr / l1).sqrt()
}

/// Whether σ_r/σ₁ < `threshold` for the masked rows of `jac`, r = `rank`: allocation-free and
/// cheaper than eigenvalues in the usual full-rank case (a power iteration for λ₁ of the compact
/// Gram matrix, then a Cholesky of `G − threshold²·λ₁·I`, which exists iff λ_min exceeds it).
pub(crate) fn near_singular(
    jac: &Matrix6xX<f64>,
    w: &[f64; 6],
    rank: usize,
    threshold: f64,
) -> bool {
    if rank == 0 {
        return false;
    }
    let n = jac.ncols();
    let mut rows = [0usize; 6];
    let mut k = 0;
    for (r, _) in w.iter().enumerate().filter(|(_, &wr)| wr != 0.0) {
        rows[k] = r;
        k += 1;
    }
    let m = n.min(k);
    if rank < m {
        // Structurally rank-deficient rows: the eigenvalues tell which directions are missing.
        return inverse_condition_from_gram(&masked_gram(jac, w), rank) < threshold;
    }
    let mut g = Matrix6::zeros();
    if n <= k {
        for i in 0..n {
            for j in 0..=i {
                let v = jac.column(i).dot(&jac.column(j));
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
        }
    } else {
        for a in 0..k {
            for b in 0..=a {
                let v = jac.row(rows[a]).dot(&jac.row(rows[b]));
                g[(a, b)] = v;
                g[(b, a)] = v;
            }
        }
    }
    if !g.iter().all(|v| v.is_finite()) {
        return true;
    }
    // λ₁ by power iteration (the Rayleigh quotient converges fast and never overshoots).
    let mut v = Vector6::zeros();
    for i in 0..m {
        v[i] = 1.0 + 0.1 * i as f64;
    }
    let mut l1 = 0.0;
    for _ in 0..12 {
        let gv = g * v;
        let nv = v.norm_squared();
        if !(nv > 0.0) {
            break;
        }
        l1 = v.dot(&gv) / nv;
        let ngv = gv.norm();
        if !(ngv > 0.0) {
            break;
        }
        v = gv / ngv;
    }
    if !(l1 > 0.0) {
        return true;
    }
    let tau = threshold * threshold * l1;
    for i in 0..m {
        g[(i, i)] -= tau;
    }
    let mut b = Vector6::zeros();
    !cholesky_solve(&mut g, &mut b, m)
}

/// Number of eigenvalues above a relative threshold (σ ratio 1e-5).
fn numerical_rank(g: &Matrix6<f64>) -> usize {
    let ev = sorted_eigenvalues(g);
    if !(ev[0] > 0.0) {
        return 0;
    }
    ev.iter().filter(|&&l| l > 1e-10 * ev[0]).count()
}

/// The arm's generic rank for the masked rows (max over two fixed pseudo-random configurations).
pub(crate) fn generic_rank(model: &Model, w: &[f64; 6]) -> usize {
    let n = model.dof();
    let mut frames = vec![Pose::identity(); n + 1];
    let mut jac = Matrix6xX::zeros(n);
    let mut q = vec![0.0; n];
    generic_rank_with(model, w, &mut frames, &mut jac, &mut q)
}

fn generic_rank_with(
    model: &Model,
    w: &[f64; 6],
    frames: &mut [Pose],
    jac: &mut Matrix6xX<f64>,
    q: &mut [f64],
) -> usize {
    let mut rng = SplitMix64::new(0x1234_5678_9ABC_DEF0);
    let mut rank = 0;
    for _ in 0..2 {
        rng.config_within_limits(model, q);
        let t = link_frames(model, q, frames);
        fill_from_frames(model, frames, &t, jac);
        rank = rank.max(numerical_rank(&masked_gram(jac, w)));
    }
    rank
}

/// Solves `A x = b` in place for the leading `m`×`m` block of a symmetric positive-definite
/// `A` (lower triangle read; overwritten by its Cholesky factor). `false` if not SPD.
#[inline]
pub(crate) fn cholesky_solve(a: &mut Matrix6<f64>, b: &mut Vector6<f64>, m: usize) -> bool {
    match m {
        0 => true,
        1 => cholesky_fixed::<1>(a, b),
        2 => cholesky_fixed::<2>(a, b),
        3 => cholesky_fixed::<3>(a, b),
        4 => cholesky_fixed::<4>(a, b),
        5 => cholesky_fixed::<5>(a, b),
        _ => cholesky_fixed::<6>(a, b),
    }
}

/// [`cholesky_solve`] for a compile-time size, as `L D Lᵀ` (no square roots, one division per
/// column); column-major storage, `a[j*6 + i]` = A(i, j).
#[inline]
fn cholesky_fixed<const M: usize>(a: &mut Matrix6<f64>, b: &mut Vector6<f64>) -> bool {
    let a = a.as_mut_slice();
    let b = b.as_mut_slice();
    let mut d = [0.0f64; M];
    let mut inv_d = [0.0f64; M];
    for j in 0..M {
        // L(j,k)·D(k) for k < j, reused along the column.
        let mut ld = [0.0f64; M];
        let mut dj = a[j * 6 + j];
        for k in 0..j {
            ld[k] = a[k * 6 + j] * d[k];
            dj -= ld[k] * a[k * 6 + j];
        }
        if !(dj > 0.0 && dj.is_finite()) {
            return false;
        }
        d[j] = dj;
        let inv = 1.0 / dj;
        inv_d[j] = inv;
        for i in j + 1..M {
            let mut s = a[j * 6 + i];
            for k in 0..j {
                s -= a[k * 6 + i] * ld[k];
            }
            a[j * 6 + i] = s * inv;
        }
    }
    // L y = b, then x = D⁻¹ y, then Lᵀ x = …
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s -= a[k * 6 + i] * b[k];
        }
        b[i] = s;
    }
    for i in (0..M).rev() {
        let mut s = b[i] * inv_d[i];
        for k in i + 1..M {
            s -= a[i * 6 + k] * b[k];
        }
        b[i] = s;
    }
    true
}

/// Upper bound on the distance from the base origin to the tool origin (m): the sum of the
/// link translations plus the tool offset. ∞ when a prismatic joint is unbounded.
fn reach_bound(model: &Model, limits: bool) -> f64 {
    let mut reach = model.t_flange_tool().translation.vector.norm();
    for l in model.links() {
        let d = if l.revolute {
            l.d.abs()
        } else if limits {
            (l.qlim[0] + l.offset)
                .abs()
                .max((l.qlim[1] + l.offset).abs())
        } else {
            return f64::INFINITY;
        };
        reach += (l.a * l.a + d * d).sqrt();
    }
    reach
}

/// Preallocated buffers shared by the solvers.
#[derive(Clone, Debug)]
pub(crate) struct Workspace {
    pub n: usize,
    pub frames: Vec<Pose>,
    pub frames_trial: Vec<Pose>,
    /// Masked world-axes Jacobian at `q`.
    pub jac: Matrix6xX<f64>,
    pub q: Vec<f64>,
    pub q_trial: Vec<f64>,
    pub q_best: Vec<f64>,
    pub dq: Vec<f64>,
    reach_limited: f64,
    reach_free: f64,
    /// Generic rank per mask (bit r = row r), 0xFF = not yet computed.
    rank_cache: [u8; 64],
}

impl Workspace {
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Workspace {
            n,
            frames: vec![Pose::identity(); n + 1],
            frames_trial: vec![Pose::identity(); n + 1],
            jac: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            q_trial: vec![0.0; n],
            q_best: vec![0.0; n],
            dq: vec![0.0; n],
            reach_limited: reach_bound(model, true),
            reach_free: reach_bound(model, false),
            rank_cache: [0xFF; 64],
        }
    }

    pub fn rank(&mut self, model: &Model, w: &[f64; 6]) -> usize {
        let key = w.iter().enumerate().fold(
            0usize,
            |k, (r, &wr)| if wr != 0.0 { k | (1 << r) } else { k },
        );
        if self.rank_cache[key] == 0xFF {
            let r = generic_rank_with(model, w, &mut self.frames, &mut self.jac, &mut self.q_trial);
            self.rank_cache[key] = r as u8;
        }
        self.rank_cache[key] as usize
    }

    /// FK into `frames` at `q`, and the error there.
    #[inline]
    pub fn eval(&mut self, model: &Model, target: &Pose, w: &[f64; 6]) -> (Pose, PoseErr) {
        let t = link_frames(model, &self.q, &mut self.frames);
        (t, PoseErr::new(target, &t, w))
    }

    /// FK into `frames_trial` at `q_trial`, and the error there.
    #[inline]
    pub fn eval_trial(&mut self, model: &Model, target: &Pose, w: &[f64; 6]) -> (Pose, PoseErr) {
        let t = link_frames(model, &self.q_trial, &mut self.frames_trial);
        (t, PoseErr::new(target, &t, w))
    }

    /// Makes the trial point current.
    #[inline]
    pub fn accept_trial(&mut self) {
        std::mem::swap(&mut self.frames, &mut self.frames_trial);
        std::mem::swap(&mut self.q, &mut self.q_trial);
    }

    /// The masked Jacobian at `q` from `frames` (call after [`Workspace::eval`]).
    #[inline]
    pub fn jacobian(&mut self, model: &Model, t: &Pose, w: &[f64; 6]) {
        fill_from_frames(model, &self.frames, t, &mut self.jac);
        if w.iter().any(|&x| x != 1.0) {
            mask_rows(&mut self.jac, w);
        }
    }
}

/// One problem, as the attempts see it.
pub(crate) struct Problem<'a> {
    /// The pose the iterations aim at (the target, or its clipped stand-in when out of reach).
    pub target: &'a Pose,
    pub w: [f64; 6],
    pub tol_pos: f64,
    pub tol_rot: f64,
    pub limits: bool,
    pub max_iter: usize,
    /// Number of masked rows.
    pub rows: usize,
    /// Iterate to the (local) minimum: only a numerically nil improvement counts as a stall.
    /// For the closest pose to an unreachable target.
    pub polish: bool,
}

/// How one attempt ended; its final (best) configuration is left in `Workspace::q`.
pub(crate) struct AttemptEnd {
    pub converged: bool,
    /// Tool pose at the final `q` (its frames are current in the workspace when converged).
    pub t: Pose,
    /// Ended early for lack of progress (a local minimum candidate).
    pub stalled: bool,
    pub iterations: usize,
    pub err: PoseErr,
}

impl AttemptEnd {
    /// Within tolerance after `iterations` steps (0: the start already was).
    pub(crate) fn converged(t: Pose, err: PoseErr, iterations: usize) -> Self {
        AttemptEnd {
            t,
            converged: true,
            stalled: false,
            iterations,
            err,
        }
    }
}

/// One solver's iteration rule.
pub(crate) trait Stepper {
    /// Iterates from `ws.q` (already within limits when they are enforced).
    fn attempt(&mut self, model: &Model, ws: &mut Workspace, p: &Problem) -> AttemptEnd;
}

/// Attempts in a row that must end at the same regular (non-singular) interior minimum before a
/// target is declared unreachable early.
const UNREACHABLE_AGREEMENT: usize = 4;
/// Relative spread of their errors `E` allowed.
const AGREEMENT_REL: f64 = 1e-3;
/// Below this cosine between the residual and the directions `J_w` can move the tool in, the
/// gradient `J_wᵀe` counts as vanishing.
const STATIONARY_COS: f64 = 1e-3;
/// A stalled attempt with a residual cosine below this was heading for a non-zero minimum.
const NEAR_MIN_COS: f64 = 0.1;
/// …and counts towards "every restart ends at the same minimum" when its error is within this
/// factor of the best one.
const NEAR_MIN_FACTOR: f64 = 1.1;
/// Share of the attempts that must have ended near the best minimum for an exhausted budget to
/// be reported as unreachable.
const NEAR_MIN_SHARE: f64 = 0.75;
/// How many attempts' errors are remembered for that test (a fixed array: no allocation).
const RECORDED_ATTEMPTS: usize = 128;
/// Below this task-row inverse condition a minimum is confirmed by probing (and does not count
/// for the early exit).
const STATIONARY_MIN_CONDITION: f64 = 1e-2;

/// The restart loop around a [`Stepper`], input checks and the final status.
///
/// Attempt 0 starts at `q0` (projected into the limits), the others at seeded uniform random
/// configurations. Unreachable is reported
/// * at once when the masked position is farther from the base than the reach bound (then only
///   up to three attempts look for the closest pose, aiming at a stand-in point in the same
///   direction);
/// * early, when [`UNREACHABLE_AGREEMENT`] attempts in a row end at the same regular interior
///   minimum (vanishing `J_wᵀe`, well-conditioned `J_w`, no joint on a limit);
/// * when the restarts are exhausted and the best pose, polished to its minimum, is a minimum
///   (probed when singular — an arm stretched towards a point just out of reach) that at least
///   [`NEAR_MIN_SHARE`] of the attempts were heading for.
///
/// Otherwise an unsolved target is Budget. Neither test can cost a reachable target its
/// solution except the early exit, whose minima are regular ones.
pub(crate) fn drive<S: Stepper>(
    model: &Model,
    ws: &mut Workspace,
    stepper: &mut S,
    target: &IkTarget,
    q0: &[f64],
    opts: &IkOptions,
) -> IkResult {
    let n = model.dof();
    let w = weights(&target.mask);
    let seed_ok = q0.len() == n && q0.iter().all(|v| v.is_finite());
    if !target.is_finite() {
        let mut q = if seed_ok { q0.to_vec() } else { model.q_mid() };
        if opts.joint_limits {
            project_into_limits(model, &mut q);
        }
        return IkResult {
            q,
            status: IkStatus::Unreachable,
            iterations: 0,
            pos_err_m: f64::INFINITY,
            rot_err_rad: f64::INFINITY,
        };
    }
    if !seed_ok {
        ws.q.copy_from_slice(&model.q_mid());
        let (_, err) = ws.eval(model, &target.t_world_tool, &w);
        return IkResult {
            q: ws.q.clone(),
            status: IkStatus::Budget,
            iterations: 0,
            pos_err_m: err.pos,
            rot_err_rad: err.rot,
        };
    }
    let tol_pos = if opts.tol_pos_m.is_nan() {
        0.0
    } else {
        opts.tol_pos_m
    };
    let tol_rot = if opts.tol_rot_rad.is_nan() {
        0.0
    } else {
        opts.tol_rot_rad
    };

    // Out of reach: the masked distance from the base origin exceeds the reach bound.
    let reach = if opts.joint_limits {
        ws.reach_limited
    } else {
        ws.reach_free
    };
    let base = model.t_world_base().translation.vector;
    let dp = target.t_world_tool.translation.vector - base;
    let dist = (0..3).map(|r| w[r] * dp[r] * dp[r]).sum::<f64>().sqrt();
    let out_of_reach = dist > reach * (1.0 + 1e-9) + tol_pos;
    let mut aim = target.t_world_tool;
    if out_of_reach && dist > 2.0 * reach + 1.0 {
        // Aim at a stand-in in the same direction: the closest pose is (nearly) the same and the
        // error stays well scaled (no overflow for absurd targets).
        aim.translation.vector = base + dp * ((2.0 * reach + 1.0) / dist);
    }
    let mut problem = Problem {
        target: &aim,
        w,
        tol_pos,
        tol_rot,
        limits: opts.joint_limits,
        max_iter: opts.max_iterations,
        rows: target.mask.iter().filter(|&&m| m).count(),
        polish: out_of_reach,
    };

    let attempts = if out_of_reach {
        1 + opts.max_restarts.min(2)
    } else {
        1 + opts.max_restarts
    };
    let mut rng = SplitMix64::new(opts.seed);
    let mut best_e = f64::INFINITY;
    let mut iterations = 0usize;
    let mut converged = false;
    let mut agree = 0usize;
    let mut agree_e = 0.0;
    let mut unreachable = out_of_reach;
    let mut last_t = Pose::identity();
    let mut last_err = PoseErr::from_e(Vector6::zeros());
    // Errors of attempts that were heading for a non-zero minimum (∞ for the others).
    let mut recorded = [f64::INFINITY; RECORDED_ATTEMPTS];
    let mut n_recorded = 0usize;
    // Cached after the first solve with this mask; computing it uses the frame buffers.
    let rank = ws.rank(model, &w);
    for a in 0..attempts {
        if a == 0 {
            ws.q.copy_from_slice(q0);
            if opts.joint_limits {
                project_into_limits(model, &mut ws.q);
            }
        } else {
            rng.config_within_limits(model, &mut ws.q);
        }
        let end = stepper.attempt(model, ws, &problem);
        iterations += end.iterations;
        last_t = end.t;
        last_err = end.err;
        if a == 0 || end.err.big_e < best_e {
            best_e = end.err.big_e;
            ws.q_best.copy_from_slice(&ws.q);
        }
        if end.converged {
            converged = true;
            break;
        }
        if out_of_reach {
            continue;
        }
        let mut regular_min = false;
        let mut near_min = false;
        if end.stalled {
            if let Some(c) = residual_cosine(model, ws, &problem) {
                near_min = c <= NEAR_MIN_COS;
                regular_min = c <= STATIONARY_COS
                    && !near_singular(&ws.jac, &w, rank, STATIONARY_MIN_CONDITION);
            }
        }
        if n_recorded < RECORDED_ATTEMPTS {
            recorded[n_recorded] = if near_min {
                end.err.big_e
            } else {
                f64::INFINITY
            };
            n_recorded += 1;
        }
        if regular_min {
            let e = end.err.big_e;
            if agree > 0 && (e - agree_e).abs() <= AGREEMENT_REL * agree_e.max(e) {
                agree += 1;
            } else {
                agree = 1;
                agree_e = e;
            }
            if agree >= UNREACHABLE_AGREEMENT {
                unreachable = true;
                break;
            }
        } else {
            agree = 0;
        }
    }

    if !converged && !out_of_reach {
        // Settle the closest pose at its minimum (the stall test gives up on progress relative
        // to a large residual), then judge an exhausted budget.
        problem.polish = true;
        ws.q.copy_from_slice(&ws.q_best);
        let end = stepper.attempt(model, ws, &problem);
        iterations += end.iterations;
        if end.converged || end.err.big_e < best_e {
            best_e = end.err.big_e;
            ws.q_best.copy_from_slice(&ws.q);
        }
        if end.converged {
            converged = true;
            last_t = end.t;
            last_err = end.err;
        } else if !unreachable && n_recorded > 0 {
            let near = recorded[..n_recorded]
                .iter()
                .filter(|&&e| e <= NEAR_MIN_FACTOR * best_e)
                .count();
            if near as f64 >= NEAR_MIN_SHARE * n_recorded as f64 {
                ws.q.copy_from_slice(&ws.q_best);
                if let Some(c) = residual_cosine(model, ws, &problem) {
                    unreachable = c <= STATIONARY_COS && is_minimum(model, ws, &problem, rank);
                }
            }
        }
    }

    // Final answer, judged against the real target.
    let status = if converged {
        // The converged attempt left `q`, its frames and tool pose current (and the aim was the
        // target itself: a converged target is never out of reach).
        ws.jacobian(model, &last_t, &w);
        if near_singular(&ws.jac, &w, rank, NEAR_SINGULAR_INVERSE_CONDITION) {
            IkStatus::NearSingular
        } else {
            IkStatus::Converged
        }
    } else {
        ws.q.copy_from_slice(&ws.q_best);
        let (_, err) = ws.eval(model, &target.t_world_tool, &w);
        last_err = err;
        if unreachable {
            IkStatus::Unreachable
        } else {
            IkStatus::Budget
        }
    };
    IkResult {
        q: ws.q.clone(),
        status,
        iterations,
        pos_err_m: last_err.pos,
        rot_err_rad: last_err.rot,
    }
}

/// The cosine between the residual at `ws.q` and the directions the joints can move the tool
/// in, `‖J_wᵀe‖ / (‖J_w‖·‖e‖)` (0 at a stationary point); leaves the masked Jacobian at `ws.q` in
/// `ws.jac`. `None` when a joint sits on a limit (when they are enforced): minima there are no
/// evidence of unreachability, another start may get round the limit.
fn residual_cosine(model: &Model, ws: &mut Workspace, p: &Problem) -> Option<f64> {
    if p.limits
        && ws
            .q
            .iter()
            .zip(model.links())
            .any(|(&q, l)| q <= l.qlim[0] || q >= l.qlim[1])
    {
        return None;
    }
    let (t, err_now) = ws.eval(model, p.target, &p.w);
    ws.jacobian(model, &t, &p.w);
    let e = err_now.e;
    let en = e.norm();
    if !(en > 0.0) {
        return None;
    }
    let mut g2 = 0.0;
    let mut j2 = 0.0;
    for col in ws.jac.column_iter() {
        let gi = col.dot(&e);
        j2 += col.norm_squared();
        g2 += gi * gi;
    }
    let c = g2.sqrt() / (j2.sqrt() * en);
    Some(if c.is_finite() { c } else { 0.0 })
}

/// Whether a stationary `ws.q` (Jacobian in `ws.jac`) is a minimum. Away from singularities the
/// Gauss–Newton model says so; at a singular configuration it cannot tell a minimum (an arm
/// stretched towards a point beyond its reach) from a saddle (stretched next to a point it
/// reaches by bending a little), so single-joint probes decide: any that lowers the error makes
/// it a saddle.
fn is_minimum(model: &Model, ws: &mut Workspace, p: &Problem, rank: usize) -> bool {
    if !near_singular(&ws.jac, &p.w, rank, STATIONARY_MIN_CONDITION) {
        return true;
    }
    let (_, err) = ws.eval(model, p.target, &p.w);
    !probe_lowers_error(model, ws, p, err.big_e)
}

/// Tries `q_i ± δ` for every joint and δ ∈ {0.1, 0.01} (rad or m), staying within the limits;
/// true as soon as one lowers `E` below `e0`.
fn probe_lowers_error(model: &Model, ws: &mut Workspace, p: &Problem, e0: f64) -> bool {
    ws.q_trial.copy_from_slice(&ws.q);
    for delta in [0.1, 0.01] {
        for (i, link) in model.links().iter().enumerate() {
            let qi = ws.q[i];
            for d in [delta, -delta] {
                let v = qi + d;
                if p.limits && (v < link.qlim[0] || v > link.qlim[1]) {
                    continue;
                }
                ws.q_trial[i] = v;
                let (_, e) = ws.eval_trial(model, p.target, &p.w);
                ws.q_trial[i] = qi;
                if e.big_e < e0 * (1.0 - 1e-9) {
                    return true;
                }
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_wraps_revolute_joints_and_clamps_the_rest() {
        let (lo, hi) = (-2.0, 2.5);
        // Inside: unchanged.
        assert_eq!(project_joint(0.3, lo, hi, true), 0.3);
        assert_eq!(project_joint(hi, lo, hi, true), hi);
        // Wrapped by one or many turns when that lands inside.
        assert!((project_joint(0.3 + TAU, lo, hi, true) - 0.3).abs() < 1e-12);
        assert!((project_joint(0.3 - 5.0 * TAU, lo, hi, true) - 0.3).abs() < 1e-9);
        assert!((project_joint(-1.9 + 3.0 * TAU, lo, hi, true) + 1.9).abs() < 1e-9);
        // In the gap (2.5, −2 + 2π ≈ 4.28): the nearer end, circularly.
        assert_eq!(project_joint(2.7, lo, hi, true), hi);
        assert_eq!(project_joint(4.2, lo, hi, true), lo);
        assert_eq!(project_joint(4.2 - TAU, lo, hi, true), lo);
        assert_eq!(project_joint(2.7 + 7.0 * TAU, lo, hi, true), hi);
        // Prismatic: clamped. Non-finite: the middle.
        assert_eq!(project_joint(3.0, 0.0, 0.2, false), 0.2);
        assert_eq!(project_joint(-3.0, 0.0, 0.2, false), 0.0);
        assert_eq!(project_joint(f64::NAN, lo, hi, true), 0.25);
        assert_eq!(project_joint(f64::INFINITY, 0.0, 0.2, false), 0.1);
        // Zero-width limits.
        assert_eq!(project_joint(1.0, 0.5, 0.5, true), 0.5);
        // Exhaustive-ish: the result is inside and, when a wrap exists, ≡ q (mod 2π).
        for k in 0..2000 {
            let q = -40.0 + 0.04 * k as f64;
            let r = project_joint(q, lo, hi, true);
            assert!((lo..=hi).contains(&r), "{q} -> {r}");
            let turns = (q - r) / TAU;
            let wrapped = (turns - turns.round()).abs() < 1e-9;
            assert!(wrapped || r == lo || r == hi, "{q} -> {r}");
        }
    }

    #[test]
    fn ldlt_solves_spd_systems_of_every_size_and_rejects_others() {
        let mut rng = SplitMix64::new(9);
        for m in 1..=6 {
            let mut j = Matrix6::zeros();
            for v in j.iter_mut() {
                *v = rng.uniform(-1.0, 1.0);
            }
            let mut a = j * j.transpose() + Matrix6::identity() * 0.1;
            for r in m..6 {
                for c in 0..6 {
                    a[(r, c)] = 0.0;
                    a[(c, r)] = 0.0;
                }
            }
            let x = Vector6::from_fn(|i, _| if i < m { rng.uniform(-2.0, 2.0) } else { 0.0 });
            let mut b = a * x;
            let mut f = a;
            assert!(cholesky_solve(&mut f, &mut b, m));
            assert!((b - x).norm() < 1e-10, "m = {m}");
        }
        let mut neg = Matrix6::identity();
        neg[(2, 2)] = -1.0;
        assert!(!cholesky_solve(&mut neg, &mut Vector6::zeros(), 6));
        let mut nan = Matrix6::identity() * f64::NAN;
        assert!(!cholesky_solve(&mut nan, &mut Vector6::zeros(), 3));
    }

    #[test]
    fn near_singular_agrees_with_eigenvalues() {
        let mut rng = SplitMix64::new(4);
        let w = [1.0; 6];
        for n in [3usize, 6, 7] {
            for _ in 0..200 {
                let mut jac = Matrix6xX::zeros(n);
                for v in jac.iter_mut() {
                    *v = rng.uniform(-1.0, 1.0);
                }
                // Squash one direction by a random factor around the threshold.
                let s = 10f64.powf(rng.uniform(-5.0, -1.0));
                for c in 0..n {
                    jac[(0, c)] *= s;
                }
                let rank = n.min(6);
                let ic = if n < 6 {
                    // Compact n×n Gram: σ_n/σ₁ of the n columns.
                    let g = jac.transpose() * &jac;
                    let mut full = Matrix6::zeros();
                    full.view_mut((0, 0), (n, n)).copy_from(&g);
                    inverse_condition_from_gram(&full, rank)
                } else {
                    inverse_condition_from_gram(&masked_gram(&jac, &w), rank)
                };
                let fast = near_singular(&jac, &w, rank, 1e-2);
                if (ic - 1e-2).abs() > 1e-4 {
                    assert_eq!(fast, ic < 1e-2, "n = {n}, ic = {ic}");
                }
            }
        }
    }
}
