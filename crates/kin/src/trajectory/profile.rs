//! One-dimensional motion profiles: quintic polynomial and trapezoidal velocity (LSPB).

/// A 1-D profile on `[0, duration]`, held constant outside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile1d {
    /// `x(s) = Σ c_k s^k` with `s = t / duration` (coefficients in normalised time).
    Quintic { c: [f64; 6], duration: f64 },
    /// Constant acceleration `accel` for `blend` s, cruise at `velocity`, decelerate.
    Trapezoid {
        x0: f64,
        xf: f64,
        velocity: f64,
        accel: f64,
        blend: f64,
        duration: f64,
    },
}

/// Quintic from `x0` to `xf` with boundary velocities `v0`, `vf` (units/s) and zero boundary
/// accelerations, over `duration` s.
pub fn quintic(x0: f64, xf: f64, v0: f64, vf: f64, duration: f64) -> Profile1d {
    // In normalised time s ∈ [0, 1] the boundary velocities scale by the duration.
    let (v0, vf) = (v0 * duration, vf * duration);
    let dx = xf - x0;
    let c = [
        x0,
        v0,
        0.0,
        10.0 * dx - 6.0 * v0 - 4.0 * vf,
        -15.0 * dx + 8.0 * v0 + 7.0 * vf,
        6.0 * dx - 3.0 * v0 - 3.0 * vf,
    ];
    Profile1d::Quintic { c, duration }
}

/// Trapezoidal velocity from `x0` to `xf` over `duration` s. `velocity` (units/s) defaults to
/// 1.5 × the average velocity; it must lie in (avg, 2·avg] for a valid trapezoid.
pub fn trapezoidal(x0: f64, xf: f64, duration: f64, velocity: Option<f64>) -> Profile1d {
    let avg = if duration > 0.0 {
        (xf - x0) / duration
    } else {
        0.0
    };
    // Outside (avg, 2·avg] there is no trapezoid: keep the cruise velocity inside that range.
    let velocity = velocity
        .map(|v| v.abs().clamp(1.01 * avg.abs(), 2.0 * avg.abs()) * avg.signum())
        .unwrap_or(1.5 * avg);
    let (blend, accel) = if velocity == 0.0 {
        (0.0, 0.0)
    } else {
        let blend = (x0 - xf + velocity * duration) / velocity;
        (blend, velocity / blend)
    };
    Profile1d::Trapezoid {
        x0,
        xf,
        velocity,
        accel,
        blend,
        duration,
    }
}

impl Profile1d {
    /// Position, velocity (units/s) and acceleration (units/s²) at time `t` (s).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            Profile1d::Quintic { c, duration } => {
                if duration <= 0.0 {
                    return (c[0], 0.0, 0.0);
                }
                let s = (t / duration).clamp(0.0, 1.0);
                let x = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
                let dx =
                    c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
                let ddx = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
                let inside = (0.0..=duration).contains(&t);
                let (v, a) = if inside {
                    (dx / duration, ddx / (duration * duration))
                } else {
                    (0.0, 0.0)
                };
                (x, v, a)
            }
            Profile1d::Trapezoid {
                x0,
                xf,
                velocity,
                accel,
                blend,
                duration,
            } => {
                if velocity == 0.0 || t >= duration {
                    return (if t >= duration { xf } else { x0 }, 0.0, 0.0);
                }
                if t <= 0.0 {
                    (x0, 0.0, 0.0)
                } else if t <= blend {
                    (x0 + 0.5 * accel * t * t, accel * t, accel)
                } else if t <= duration - blend {
                    (
                        (xf + x0 - velocity * duration) / 2.0 + velocity * t,
                        velocity,
                        0.0,
                    )
                } else {
                    let tr = duration - t;
                    (xf - 0.5 * accel * tr * tr, accel * tr, -accel)
                }
            }
        }
    }
}
