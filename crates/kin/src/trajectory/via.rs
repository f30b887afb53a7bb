//! Multi-segment joint trajectories through timed via points: one quintic per segment, with
//! continuous velocity (and zero acceleration) at every via point.

use super::joint::JointTrajectory;
use super::profile::{quintic, Profile1d};

/// Why a via-point trajectory cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ViaError {
    TooFewPoints,
    /// Way-point `index` has a different number of joints than the first.
    WrongLength {
        index: usize,
    },
    /// Way-point times must increase strictly; `index` does not.
    TimesNotIncreasing {
        index: usize,
    },
    /// A time or joint value is NaN or infinite.
    NotFinite {
        index: usize,
    },
}

impl std::fmt::Display for ViaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ViaError::TooFewPoints => write!(f, "a trajectory needs at least two way-points"),
            ViaError::WrongLength { index } => write!(
                f,
                "way-point {} has a different number of joints",
                index + 1
            ),
            ViaError::TimesNotIncreasing { index } => write!(
                f,
                "way-point {} is not later than the one before",
                index + 1
            ),
            ViaError::NotFinite { index } => write!(
                f,
                "way-point {} has a value that is not a finite number",
                index + 1
            ),
        }
    }
}

impl std::error::Error for ViaError {}

/// Trajectory through `points` (configurations) reached at `times` (s, strictly increasing),
/// starting and ending at rest, sampled at `t` (s). Interior via velocities are the mean of the
/// adjacent segment slopes, or zero where the joint reverses.
pub fn via_points(
    points: &[Vec<f64>],
    times: &[f64],
    t: &[f64],
) -> Result<JointTrajectory, ViaError> {
    if points.len() < 2 || times.len() != points.len() {
        return Err(ViaError::TooFewPoints);
    }
    let n = points[0].len();
    for (k, (p, &tk)) in points.iter().zip(times).enumerate() {
        if p.len() != n {
            return Err(ViaError::WrongLength { index: k });
        }
        if !tk.is_finite() || p.iter().any(|x| !x.is_finite()) {
            return Err(ViaError::NotFinite { index: k });
        }
        if k > 0 && tk <= times[k - 1] {
            return Err(ViaError::TimesNotIncreasing { index: k });
        }
    }
    let slope = |k: usize, j: usize| (points[k + 1][j] - points[k][j]) / (times[k + 1] - times[k]);
    let velocity = |k: usize, j: usize| -> f64 {
        if k == 0 || k == points.len() - 1 {
            return 0.0;
        }
        let (before, after) = (slope(k - 1, j), slope(k, j));
        if before * after <= 0.0 {
            0.0
        } else {
            0.5 * (before + after)
        }
    };
    // segments[k][j]: joint j between way-points k and k+1.
    let segments: Vec<Vec<Profile1d>> = (0..points.len() - 1)
        .map(|k| {
            (0..n)
                .map(|j| {
                    quintic(
                        points[k][j],
                        points[k + 1][j],
                        velocity(k, j),
                        velocity(k + 1, j),
                        times[k + 1] - times[k],
                    )
                })
                .collect()
        })
        .collect();
    let mut out = JointTrajectory::with_capacity(t);
    for &tk in t {
        // The segment containing tk (clamped to the first/last).
        let seg = times[1..times.len() - 1]
            .iter()
            .take_while(|&&tv| tv <= tk)
            .count();
        let local = tk - times[seg];
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let (x, v, a) = segments[seg][j].eval(local);
            q[j] = x;
            qd[j] = v;
            qdd[j] = a;
        }
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    Ok(out)
}
