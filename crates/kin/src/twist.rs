//! A DH link twist α (rad, about x), kept with its sine and cosine. DH tables are mostly made of
//! multiples of π/2, for which the rotation about x is a swap of axes and signs: the frame chain,
//! RNE and the inertia matrix take that shortcut through [`Twist::turn_axes`] and
//! [`Twist::to_parent`].

/// Which shortcut a twist allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwistKind {
    /// α = 0.
    Zero,
    /// α = π.
    Half,
    /// α = +π/2.
    PlusQuarter,
    /// α = −π/2.
    MinusQuarter,
    /// Any other α.
    General,
}

/// A link twist: its kind and `sin α`, `cos α`, exact (0, ±1) for multiples of π/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twist {
    pub kind: TwistKind,
    pub sin: f64,
    pub cos: f64,
}

/// |sin α| or |cos α| below this is rounding of a multiple of π/2 (the f64 π/2 gives 6.1e-17).
const EXACT: f64 = 1e-15;

impl Twist {
    /// The twist `alpha_rad`, its sine and cosine made exact for multiples of π/2: libm's
    /// cos(π/2) is 6.1e-17, and that rounding is all a snap changes.
    pub fn new(alpha_rad: f64) -> Twist {
        let (sa, ca) = alpha_rad.sin_cos();
        let (kind, sin, cos) = if sa.abs() < EXACT {
            if ca > 0.0 {
                (TwistKind::Zero, 0.0, 1.0)
            } else {
                (TwistKind::Half, 0.0, -1.0)
            }
        } else if ca.abs() < EXACT {
            if sa > 0.0 {
                (TwistKind::PlusQuarter, 1.0, 0.0)
            } else {
                (TwistKind::MinusQuarter, -1.0, 0.0)
            }
        } else {
            (TwistKind::General, sa, ca)
        };
        Twist { kind, sin, cos }
    }

    /// The y and z axes `(u, v)` of a frame after it turns by α about its x axis:
    /// `(u cα + v sα, v cα − u sα)`. `neg` negates a `T`, `comb(a, ka, b, kb)` is `a ka + b kb`.
    #[inline(always)]
    pub fn turn_axes<T: Copy>(
        &self,
        u: &T,
        v: &T,
        neg: impl Fn(&T) -> T,
        comb: impl Fn(&T, f64, &T, f64) -> T,
    ) -> (T, T) {
        self.turn(false, u, v, neg, comb)
    }

    /// The y and z components `(u, v)` of a vector in the turned (child) frame, expressed in the
    /// parent frame: `(u cα − v sα, u sα + v cα)`, the inverse of [`Twist::turn_axes`].
    #[inline(always)]
    pub fn to_parent(&self, u: f64, v: f64) -> (f64, f64) {
        self.turn(true, &u, &v, |x| -x, |a, ka, b, kb| a * ka + b * kb)
    }

    #[inline(always)]
    fn turn<T: Copy>(
        &self,
        back: bool,
        u: &T,
        v: &T,
        neg: impl Fn(&T) -> T,
        comb: impl Fn(&T, f64, &T, f64) -> T,
    ) -> (T, T) {
        use TwistKind::*;
        match (self.kind, back) {
            (Zero, _) => (*u, *v),
            (Half, _) => (neg(u), neg(v)),
            (PlusQuarter, false) | (MinusQuarter, true) => (*v, neg(u)),
            (MinusQuarter, false) | (PlusQuarter, true) => (neg(v), *u),
            (General, _) => {
                let s = if back { -self.sin } else { self.sin };
                (comb(u, self.cos, v, s), comb(v, self.cos, u, -s))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn multiples_of_a_quarter_turn_snap_to_exact_values() {
        assert_eq!(
            Twist::new(FRAC_PI_2),
            Twist {
                kind: TwistKind::PlusQuarter,
                sin: 1.0,
                cos: 0.0
            }
        );
        assert_eq!(Twist::new(-FRAC_PI_2).kind, TwistKind::MinusQuarter);
        assert_eq!(
            Twist::new(PI),
            Twist {
                kind: TwistKind::Half,
                sin: 0.0,
                cos: -1.0
            }
        );
        assert_eq!(Twist::new(0.0).kind, TwistKind::Zero);
        let g = Twist::new(0.3);
        assert_eq!(
            (g.kind, g.sin, g.cos),
            (TwistKind::General, 0.3f64.sin(), 0.3f64.cos())
        );
    }

    #[test]
    fn shortcuts_equal_the_general_rotation_and_to_parent_inverts_turn_axes() {
        let comb = |a: &f64, ka: f64, b: &f64, kb: f64| a * ka + b * kb;
        for alpha in [0.0, PI, FRAC_PI_2, -FRAC_PI_2, 0.7, -2.1] {
            let t = Twist::new(alpha);
            let general = Twist {
                kind: TwistKind::General,
                ..t
            };
            let (u, v) = (0.37, -1.25);
            let fast = t.turn_axes(&u, &v, |x| -x, comb);
            let slow = general.turn_axes(&u, &v, |x| -x, comb);
            assert!(
                (fast.0 - slow.0).abs() < 1e-15 && (fast.1 - slow.1).abs() < 1e-15,
                "α = {alpha}"
            );
            let (a, b) = t.to_parent(fast.0, fast.1);
            // turn_axes rotates by −α as components; to_parent by +α: a round trip.
            let (ga, gb) = general.to_parent(slow.0, slow.1);
            assert!(
                (a - ga).abs() < 1e-15 && (b - gb).abs() < 1e-15,
                "α = {alpha}"
            );
            assert!(
                (a - u).abs() < 1e-15 && (b - v).abs() < 1e-15,
                "α = {alpha}"
            );
        }
    }
}
