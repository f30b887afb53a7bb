//! Every inverse-kinematics solution of one tool pose within the joint limits, for any arm,
//! numerically: Levenberg–Marquardt ([`super::lm::LevenbergMarquardt`], no restarts of its own)
//! from many starts — the given one, seeded random configurations within the limits, and the
//! branch flips of each solution found (one revolute joint turned by π and the next one
//! mirrored: for a 6R arm, the shoulder, elbow and wrist flips) — each kept only when FK puts
//! the tool on the target within [`TOL`], and solutions that differ by whole turns of revolute
//! joints kept once (the one nearest the start).

use std::f64::consts::{PI, TAU};

use super::lm::LevenbergMarquardt;
use super::types::{IkOptions, IkSolver, IkTarget};
use crate::model::Model;
use crate::pose::Pose;
use crate::rng::SplitMix64;

/// Random starts tried besides the given one and the flips ([`all_solutions`]'s default).
pub const DEFAULT_STARTS: usize = 64;
/// A solution's largest position (m) and rotation (rad) error.
pub const TOL: f64 = 1e-10;
/// Joint values closer than this (rad, or m for prismatic joints) are one solution.
const SAME: f64 = 1e-6;

/// One solution: the joint values (rad or m) and the errors left (m, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    pub q: Vec<f64>,
    pub err_pos_m: f64,
    pub err_rot_rad: f64,
}

/// `a − b` for joint `i`: wrapped into (−π, π] for a revolute joint.
fn joint_gap(model: &Model, i: usize, a: f64, b: f64) -> f64 {
    let d = a - b;
    if model.links()[i].revolute {
        d - TAU * (d / TAU).round()
    } else {
        d
    }
}

/// Whether `a` and `b` are one configuration (modulo whole turns of revolute joints).
fn same(model: &Model, a: &[f64], b: &[f64]) -> bool {
    (0..a.len()).all(|i| joint_gap(model, i, a[i], b[i]).abs() < SAME)
}

/// Squared distance from `q` to `start`, revolute joints wrapped.
fn distance2(model: &Model, q: &[f64], start: &[f64]) -> f64 {
    (0..q.len())
        .map(|i| joint_gap(model, i, q[i], start[i]).powi(2))
        .sum()
}

/// The branch flips of `q`: for each revolute joint `i`, `q` with joint `i` turned by π and
/// joint `i + 1` (when there is one) mirrored.
fn flips(model: &Model, q: &[f64]) -> Vec<Vec<f64>> {
    (0..q.len())
        .filter(|&i| model.links()[i].revolute)
        .map(|i| {
            let mut f = q.to_vec();
            f[i] += PI;
            if let Some(next) = f.get_mut(i + 1) {
                *next = -*next;
            }
            f
        })
        .collect()
}

/// Every distinct solution found for the tool pose `t_world_tool` within the joint limits,
/// nearest `q_start` first: from `q_start`, `starts` random configurations (seeded by `seed`)
/// and the flips of each solution found. Empty when the pose is out of reach.
pub fn all_solutions(
    model: &Model,
    t_world_tool: &Pose,
    q_start: &[f64],
    starts: usize,
    seed: u64,
) -> Vec<Solution> {
    let target = IkTarget::pose(*t_world_tool);
    let opts = IkOptions {
        max_iterations: 100,
        max_restarts: 0,
        tol_pos_m: TOL / 10.0,
        tol_rot_rad: TOL / 10.0,
        seed,
        joint_limits: true,
    };
    let mut solver = LevenbergMarquardt::new(model);
    let mut rng = SplitMix64::new(seed);
    let mut queue = vec![q_start.to_vec()];
    let mut random_left = starts;
    let mut found: Vec<Solution> = Vec::new();
    // Flips of flips are tried too, up to a bound that no real arm's solution count reaches.
    let mut flips_left = 64 * model.dof().max(1);
    loop {
        let seed_q = match queue.pop() {
            Some(q) => q,
            None if random_left > 0 => {
                random_left -= 1;
                let mut q = vec![0.0; model.dof()];
                rng.config_within_limits(model, &mut q);
                q
            }
            None => break,
        };
        let r = solver.solve(&target, &seed_q, &opts);
        // Reached means within the limits too (they are enforced); the errors are FK's at `q`.
        let (err_pos_m, err_rot_rad) = (r.pos_err_m, r.rot_err_rad);
        if !(r.status.reached() && err_pos_m <= TOL && err_rot_rad <= TOL) {
            continue;
        }
        if let Some(k) = found.iter().position(|s| same(model, &s.q, &r.q)) {
            // The same configuration a whole turn away: keep the one nearer the start.
            if distance2(model, &r.q, q_start) < distance2(model, &found[k].q, q_start) {
                found[k].q = r.q;
            }
            continue;
        }
        for f in flips(model, &r.q) {
            if flips_left > 0 {
                flips_left -= 1;
                queue.push(f);
            }
        }
        found.push(Solution {
            q: r.q,
            err_pos_m,
            err_rot_rad,
        });
    }
    found.sort_by(|a, b| {
        distance2(model, &a.q, q_start).total_cmp(&distance2(model, &b.q, q_start))
    });
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::pose_error;
    use crate::{fk, presets};

    /// Whether every joint of `q` is within its limits.
    fn within_limits(model: &Model, q: &[f64]) -> bool {
        (0..q.len()).all(|i| {
            let [lo, hi] = model.qlim(i);
            lo - 1e-12 <= q[i] && q[i] <= hi + 1e-12
        })
    }

    #[test]
    fn the_puma_560_has_its_eight_configurations_and_each_reaches_the_pose() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let q = [0.3, 0.6, -1.2, 0.4, 0.7, -0.5];
        let t = fk::end_effector(&model, &q);
        let all = all_solutions(&model, &t, &model.q_mid(), DEFAULT_STARTS, 1);
        assert!(
            all.iter().any(|s| same(&model, &s.q, &q)),
            "the pose's own q is among them"
        );
        for s in &all {
            let (p, r) = pose_error(&IkTarget::pose(t), &fk::end_effector(&model, &s.q));
            assert!(p <= TOL && r <= TOL, "{s:?}");
            assert!(within_limits(&model, &s.q));
        }
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert!(!same(&model, &a.q, &b.q), "listed twice: {a:?} {b:?}");
            }
        }
        // A 6R arm with a spherical wrist has up to 8; the Puma's limits keep some out.
        assert!(
            (2..=8).contains(&all.len()),
            "{} solutions: {all:?}",
            all.len()
        );
        let far = Pose::translation(5.0, 0.0, 0.0);
        assert!(all_solutions(&model, &far, &model.q_mid(), 8, 1).is_empty());
    }

    #[test]
    fn no_solution_a_brute_force_multi_start_finds_is_missed_on_the_ur5_and_a_general_6r_arm() {
        for key in ["ur5", "puma560"] {
            let mut robot = presets::robot(key).unwrap();
            if key == "puma560" {
                // A general 6R arm: the Puma's links with every α and a made uneven.
                for (i, l) in robot.links.iter_mut().enumerate() {
                    l.a += 0.03 * i as f64;
                    l.alpha += 0.1 * (i as f64 - 2.5);
                }
            }
            let model = Model::new(robot).unwrap();
            let mut rng = SplitMix64::new(7);
            let (mut poses, mut counts) = (0, Vec::new());
            while poses < 6 {
                let mut q = vec![0.0; 6];
                rng.config_within_limits(&model, &mut q);
                let t = fk::end_effector(&model, &q);
                let found = all_solutions(&model, &t, &model.q_mid(), DEFAULT_STARTS, 1);
                // The brute force: 400 random starts from another seed and start.
                let brute = all_solutions(&model, &t, &q, 400, 99);
                for b in &brute {
                    assert!(
                        found.iter().any(|f| same(&model, &f.q, &b.q)),
                        "{key}: a solution missed: {:?} (found {})",
                        b.q,
                        found.len()
                    );
                }
                counts.push(found.len());
                poses += 1;
            }
            assert!(counts.iter().all(|&c| c >= 1), "{key}: {counts:?}");
        }
    }
}
