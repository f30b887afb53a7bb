//! Joint limits in the iterations: steps projected into `[lo, hi]`, revolute joints wrapped by 2π.

use std::f64::consts::TAU;

use crate::model::{LinkConst, Model};

/// Joint `link` after a step `q + scale·dq`, kept within its limits when `limits` is set.
#[inline]
pub(crate) fn stepped_joint(link: &LinkConst, q: f64, dq: f64, scale: f64, limits: bool) -> f64 {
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
}
