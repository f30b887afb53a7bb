//! Link transforms: standard and modified Denavit–Hartenberg, and the general form (a fixed
//! transform, then the joint's motion about z; see [`crate::model::FixedPart`]).

use nalgebra::{Matrix3, Rotation3, Translation3};

use crate::model::{FixedPart, LinkConst, Model};
use crate::pose::Pose;
use crate::robot::Convention;

/// `A_i` of link `i` for joint value `q` (rad or m): the transform from frame i−1 to frame i.
#[inline(always)]
pub fn link_transform(model: &Model, i: usize, q: f64) -> Pose {
    let link = &model.links()[i];
    let (theta, d) = joint_theta_d(link, q);
    link_transform_trig(
        model.convention(),
        link,
        model.fixed(i),
        crate::trig::sin_cos(theta),
        d,
    )
}

/// `A_i` from `(sin θ, cos θ)` and `d` (m) already computed; `fixed` is the link's fixed part
/// (read for a general design only).
#[inline(always)]
pub fn link_transform_trig(
    convention: Convention,
    link: &LinkConst,
    fixed: &FixedPart,
    (st, ct): (f64, f64),
    d: f64,
) -> Pose {
    let (sa, ca) = (link.twist.sin, link.twist.cos);
    let a = link.a;
    let (r, p) = match convention {
        // Rz(θ) Tz(d) Tx(a) Rx(α)
        Convention::Standard => (
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Translation3::new(a * ct, a * st, d),
        ),
        // Rx(α) Tx(a) Rz(θ) Tz(d)
        Convention::Modified => (
            Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            Translation3::new(a, -sa * d, ca * d),
        ),
        // Trans(p) · R · Rz(θ) Tz(d)
        Convention::General => {
            let f = &fixed.r;
            let (x, y, z) = (f.column(0), f.column(1), f.column(2));
            let p = fixed.p + z * d;
            (
                Matrix3::from_columns(&[x * ct + y * st, y * ct - x * st, z.into_owned()]),
                Translation3::new(p.x, p.y, p.z),
            )
        }
    };
    Pose::from_parts(p, Rotation3::from_matrix_unchecked(r))
}

/// The DH θ (rad) and d (m) of a link at joint value `q`.
#[inline(always)]
pub fn joint_theta_d(link: &LinkConst, q: f64) -> (f64, f64) {
    if link.revolute {
        (q + link.offset, link.d)
    } else {
        (link.theta, q + link.offset)
    }
}

/// Joints per block in [`for_each_joint_trig`]: their sines and cosines are computed together
/// (one SIMD pass), ahead of the dependent chain of frame products that uses them.
const TRIG_BLOCK: usize = 8;

/// Four f64 lanes: one column of a frame, padded so it fills whole SIMD registers.
type Lanes = [f64; 4];

#[inline(always)]
fn comb2(a: &Lanes, ka: f64, b: &Lanes, kb: f64) -> Lanes {
    std::array::from_fn(|l| a[l] * ka + b[l] * kb)
}

#[inline(always)]
fn neg(a: &Lanes) -> Lanes {
    a.map(|x| -x)
}

/// The pair of axes `(u, v)` turned by the link's twist α about the third axis (see
/// [`crate::twist::Twist::turn_axes`]).
#[inline(always)]
fn twist(u: &Lanes, v: &Lanes, link: &LinkConst) -> (Lanes, Lanes) {
    link.twist.turn_axes(u, v, neg, comb2)
}

/// The pose being accumulated along the chain: rotation columns `c` and origin `p` (m), padded
/// to four lanes (the fourth is zero) so the per-joint update is whole-register arithmetic
/// without shuffles and the state stays in registers.
#[derive(Clone, Copy)]
struct ChainFrame {
    c: [Lanes; 3],
    p: Lanes,
}

impl ChainFrame {
    #[inline(always)]
    fn from_pose(t: &Pose) -> Self {
        let m = t.rotation.matrix();
        let v = &t.translation.vector;
        let col = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)], 0.0];
        ChainFrame {
            c: [col(0), col(1), col(2)],
            p: [v.x, v.y, v.z, 0.0],
        }
    }

    #[inline(always)]
    fn pose(&self) -> Pose {
        let [x, y, z] = &self.c;
        let r = Matrix3::new(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
        Pose::from_parts(
            Translation3::new(self.p[0], self.p[1], self.p[2]),
            Rotation3::from_matrix_unchecked(r),
        )
    }

    /// `self ← self · A_i` for joint `i` with `(sin θ, cos θ)` and `d` (m) given, using the DH
    /// structure (24 multiplies for the rotation, no intermediate matrix).
    #[inline(always)]
    fn accumulate(
        &mut self,
        convention: Convention,
        link: &LinkConst,
        (st, ct): (f64, f64),
        d: f64,
    ) {
        let [c0, c1, c2] = &self.c;
        let (dp, c) = match convention {
            Convention::Standard => {
                // R·Rz(θ)·Rx(α); p += R·(a cθ, a sθ, d)
                let x = comb2(c0, ct, c1, st);
                let v = comb2(c1, ct, c0, -st);
                let (y, z) = twist(&v, c2, link);
                (comb2(&x, link.a, c2, d), [x, y, z])
            }
            // (A general link never comes here: see `accumulate_general`.)
            Convention::Modified | Convention::General => {
                // R·Rx(α)·Rz(θ); p += R·(a, −sα d, cα d)
                let (w, z) = twist(c1, c2, link);
                (
                    comb2(c0, link.a, &z, d),
                    [comb2(c0, ct, &w, st), comb2(&w, ct, c0, -st), z],
                )
            }
        };
        self.p = std::array::from_fn(|l| self.p[l] + dp[l]);
        self.c = c;
    }

    /// `self ← self · A_i` for a general link with fixed part `fixed`:
    /// R·F·Rz(θ); p += R·(f_p + F·(0, 0, d)).
    #[inline(always)]
    fn accumulate_general(&mut self, fixed: &FixedPart, (st, ct): (f64, f64), d: f64) {
        let [c0, c1, c2] = &self.c;
        let (f, fp) = (&fixed.r, &fixed.p);
        let col = |j: usize| -> Lanes {
            std::array::from_fn(|l| c0[l] * f[(0, j)] + c1[l] * f[(1, j)] + c2[l] * f[(2, j)])
        };
        let (u, v, z) = (col(0), col(1), col(2));
        self.p = std::array::from_fn(|l| {
            self.p[l] + c0[l] * fp.x + c1[l] * fp.y + c2[l] * fp.z + z[l] * d
        });
        self.c = [comb2(&u, ct, &v, st), comb2(&v, ct, &u, -st), z];
    }
}

/// Calls `f(i, link, (sin θ, cos θ), d)` for every joint in order, `d` in m. The trigonometry is
/// done [`TRIG_BLOCK`] joints at a time with [`crate::trig::sin_cos_block`] (SIMD), ahead of the
/// calls for that block.
///
/// Panics if `q` does not hold one value per link.
#[inline(always)]
pub fn for_each_joint_trig(
    links: &[LinkConst],
    q: &[f64],
    mut f: impl FnMut(usize, &LinkConst, (f64, f64), f64),
) {
    assert_eq!(q.len(), links.len(), "q has the wrong length");
    for (block, (links, q)) in links
        .chunks(TRIG_BLOCK)
        .zip(q.chunks(TRIG_BLOCK))
        .enumerate()
    {
        let mut theta = [0.0; TRIG_BLOCK];
        let mut dist = [0.0; TRIG_BLOCK];
        for (((link, &qk), th), d) in links.iter().zip(q).zip(&mut theta).zip(&mut dist) {
            (*th, *d) = joint_theta_d(link, qk);
        }
        let (s, c) = crate::trig::sin_cos_block(&theta);
        for (k, link) in links.iter().enumerate() {
            f(block * TRIG_BLOCK + k, link, (s[k], c[k]), dist[k]);
        }
    }
}

/// Walks the chain from the world → base pose: after joint `i`'s transform is applied, calls
/// `visit(i, &t)` with the world pose of link frame `i + 1`. Returns the last link (flange) pose,
/// tool not applied. The hot loop of FK, Jacobians and IK; allocation-free.
///
/// Panics if `q` does not hold one value per joint.
#[inline(always)]
pub fn for_each_accumulated(model: &Model, q: &[f64], mut visit: impl FnMut(usize, &Pose)) -> Pose {
    // General links in their own loop: the DH step below stays exactly as it was.
    let conv = model.convention();
    let mut t = ChainFrame::from_pose(model.t_world_base());
    if conv == Convention::General {
        for_each_joint_trig(model.links(), q, |i, _, sc, d| {
            t.accumulate_general(model.fixed(i), sc, d);
            visit(i, &t.pose());
        });
        return t.pose();
    }
    for_each_joint_trig(model.links(), q, |i, link, sc, d| {
        t.accumulate(conv, link, sc, d);
        visit(i, &t.pose());
    });
    t.pose()
}
