//! Spatial algebra for the inertia matrix: a rigid body's inertia about a frame's origin and a
//! spatial momentum, as plain arrays in that frame's axes. Nothing here knows about robots; the
//! DH steps that carry them from frame to frame are in [`crate::dynamics::inertia`].

/// A symmetric 3×3 matrix's unique entries, in the order `[xx, yy, zz, xy, xz, yz]`.
pub type Sym3 = [f64; 6];

/// A rigid body (or composite) about a frame's origin, in that frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment m·c (kg·m).
    pub first: [f64; 3],
    /// Rotational inertia about the origin (kg·m²).
    pub rot: Sym3,
}

impl SpatialInertia {
    pub const ZERO: SpatialInertia = SpatialInertia {
        mass: 0.0,
        first: [0.0; 3],
        rot: [0.0; 6],
    };

    /// A body of `mass` (kg) with centre of mass `com` (m) and inertia `i_com` about it (kg·m²),
    /// taken about the frame's origin (parallel axis).
    pub fn of_body(mass: f64, com: &[f64; 3], i_com: &nalgebra::Matrix3<f64>) -> Self {
        let [x, y, z] = *com;
        SpatialInertia {
            mass,
            first: [mass * x, mass * y, mass * z],
            rot: [
                i_com[(0, 0)] + mass * (y * y + z * z),
                i_com[(1, 1)] + mass * (x * x + z * z),
                i_com[(2, 2)] + mass * (x * x + y * y),
                i_com[(0, 1)] - mass * x * y,
                i_com[(0, 2)] - mass * x * z,
                i_com[(1, 2)] - mass * y * z,
            ],
        }
    }

    /// The composite of two bodies given about the same origin.
    pub fn plus(&self, other: &SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + other.mass,
            first: std::array::from_fn(|k| self.first[k] + other.first[k]),
            rot: std::array::from_fn(|k| self.rot[k] + other.rot[k]),
        }
    }

    /// The momentum of this body moving with the unit motion of a joint on the frame's z axis:
    /// turning about it (`revolute`), or sliding along it.
    pub fn momentum(&self, revolute: bool) -> Momentum {
        let [hx, hy, _] = self.first;
        if revolute {
            Momentum {
                angular: [self.rot[4], self.rot[5], self.rot[2]],
                linear: [-hy, hx, 0.0],
            }
        } else {
            Momentum {
                angular: [hy, -hx, 0.0],
                linear: [0.0, 0.0, self.mass],
            }
        }
    }
}

/// A spatial momentum (or force) in a frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum {
    /// Moment about the frame's origin (kg·m²/s or N·m).
    pub angular: [f64; 3],
    /// Linear part (kg·m/s or N).
    pub linear: [f64; 3],
}

impl Momentum {
    pub const ZERO: Momentum = Momentum {
        angular: [0.0; 3],
        linear: [0.0; 3],
    };

    /// Its component along a joint's motion on the frame's z axis (M's entry for that joint).
    pub fn along_joint(&self, revolute: bool) -> f64 {
        if revolute {
            self.angular[2]
        } else {
            self.linear[2]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn parallel_axis_and_momentum_of_a_point_mass() {
        // 2 kg at (0.5, 0, 0): about z the inertia is m·x² = 0.5 kg·m².
        let body = SpatialInertia::of_body(2.0, &[0.5, 0.0, 0.0], &Matrix3::zeros());
        assert_eq!(body.rot[2], 0.5);
        assert_eq!(body.first, [1.0, 0.0, 0.0]);
        // Turning about z at 1 rad/s: angular momentum 0.5 about z, linear m·v = 2·0.5 along y.
        let h = body.momentum(true);
        assert_eq!(h.along_joint(true), 0.5);
        assert_eq!(h.linear, [0.0, 1.0, 0.0]);
        // Sliding along z: linear momentum m.
        assert_eq!(body.momentum(false).along_joint(false), 2.0);
        let two = body.plus(&body);
        assert_eq!((two.mass, two.rot[2]), (4.0, 1.0));
    }
}
