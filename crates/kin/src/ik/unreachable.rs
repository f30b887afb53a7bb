//! The judgement that a target is out of reach, with the constants it is tuned by.
//!
//! Three kinds of evidence, from cheapest to costliest:
//! * the reach bound: the masked target position is farther from the base than the sum of the
//!   link translations ([`Model::reach_bound_m`]) — known before any iteration;
//! * agreement: [`UNREACHABLE_AGREEMENT`] attempts in a row ([`UNDERACTUATED_AGREEMENT`] for an
//!   arm that cannot move the tool in every masked direction) stall at the same regular interior
//!   minimum (vanishing gradient `J_wᵀe`, well-conditioned `J_w`, no joint on a limit);
//! * the exhausted budget: most attempts were heading for the best minimum found
//!   ([`Evidence::most_ended_near`]), and that pose is a true minimum ([`confirm_minimum`]).

use super::eval::{eval, eval_trial, masked_jacobian};
use super::linalg::near_singular;
use super::problem::Problem;
use crate::data::Data;
use crate::model::Model;

/// Attempts in a row that must end at the same regular (non-singular) interior minimum before a
/// target is declared unreachable early.
pub(crate) const UNREACHABLE_AGREEMENT: usize = 4;
/// The same for an arm that cannot move the tool in every masked direction (generic rank below
/// the task rows: a 5-joint arm asked for a full pose). Its reachable poses form a thin set with
/// non-zero local minima close by, whose basins can hold most restarts: the SO-101 (public URDF)
/// turned to its mirror branch (base joint π off) on 22 of 5000 reachable targets with 4 in a
/// row, 15 with 8, none with 16.
pub(crate) const UNDERACTUATED_AGREEMENT: usize = 16;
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
/// Single-joint probe steps (rad or m) of [`confirm_minimum`] at a singular configuration.
const PROBE_STEPS: [f64; 2] = [0.1, 0.01];
/// A probe must lower `E` by more than this relative amount to count.
const PROBE_GAIN: f64 = 1e-9;

/// [`Model::reach_bound_m`], computed on the first solve and kept in `data`.
pub(crate) fn cached_reach(model: &Model, data: &mut Data, limits: bool) -> f64 {
    let [with_limits, without] = *data
        .ik
        .reach
        .get_or_insert_with(|| [model.reach_bound_m(true), model.reach_bound_m(false)]);
    if limits {
        with_limits
    } else {
        without
    }
}

/// What the attempts of one solve have said so far about a non-zero minimum.
pub(crate) struct Evidence {
    /// Consecutive attempts ending at the same regular minimum, and its error `E`.
    agree: usize,
    /// How many make the early verdict ([`UNREACHABLE_AGREEMENT`] or
    /// [`UNDERACTUATED_AGREEMENT`]).
    needed: usize,
    agree_e: f64,
    /// Errors of attempts that were heading for a non-zero minimum (∞ for the others).
    recorded: [f64; RECORDED_ATTEMPTS],
    n_recorded: usize,
}

/// How a stalled attempt ended, as evidence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StallKind {
    /// Heading for a non-zero minimum (residual cosine below [`NEAR_MIN_COS`]).
    pub near_min: bool,
    /// At a regular interior minimum (stationary and well-conditioned).
    pub regular_min: bool,
}

impl Evidence {
    /// No evidence yet, for an arm whose masked Jacobian has generic rank `rank` on `rows` task
    /// rows.
    pub(crate) fn new(rank: usize, rows: usize) -> Self {
        Evidence {
            agree: 0,
            needed: if rank < rows {
                UNDERACTUATED_AGREEMENT
            } else {
                UNREACHABLE_AGREEMENT
            },
            agree_e: 0.0,
            recorded: [f64::INFINITY; RECORDED_ATTEMPTS],
            n_recorded: 0,
        }
    }

    /// Records an attempt that ended (not converged) with error `e` and how it stalled; true
    /// when enough attempts in a row (see [`Evidence::new`]) have ended at the same regular
    /// minimum.
    pub(crate) fn record(&mut self, e: f64, kind: StallKind) -> bool {
        if self.n_recorded < RECORDED_ATTEMPTS {
            self.recorded[self.n_recorded] = if kind.near_min { e } else { f64::INFINITY };
            self.n_recorded += 1;
        }
        if !kind.regular_min {
            self.agree = 0;
            return false;
        }
        if self.agree > 0 && (e - self.agree_e).abs() <= AGREEMENT_REL * self.agree_e.max(e) {
            self.agree += 1;
        } else {
            self.agree = 1;
            self.agree_e = e;
        }
        self.agree >= self.needed
    }

    /// Whether at least [`NEAR_MIN_SHARE`] of the recorded attempts ended within
    /// [`NEAR_MIN_FACTOR`] of the best error `best_e`.
    pub(crate) fn most_ended_near(&self, best_e: f64) -> bool {
        let n = self.n_recorded;
        n > 0 && {
            let near = self.recorded[..n]
                .iter()
                .filter(|&&e| e <= NEAR_MIN_FACTOR * best_e)
                .count();
            near as f64 >= NEAR_MIN_SHARE * n as f64
        }
    }
}

/// Classifies the stalled end of an attempt at `data.ik.q` (leaves the masked Jacobian there in
/// `data.jacob0`).
pub(crate) fn classify_stall(
    model: &Model,
    data: &mut Data,
    p: &Problem,
    rank: usize,
) -> StallKind {
    match residual_cosine(model, data, p) {
        Some(c) => StallKind {
            near_min: c <= NEAR_MIN_COS,
            regular_min: c <= STATIONARY_COS
                && !near_singular(&data.jacob0, &p.w, rank, STATIONARY_MIN_CONDITION),
        },
        None => StallKind::default(),
    }
}

/// Whether `data.ik.q` is a stationary point of the error that is a true minimum (probed when
/// the Jacobian there is singular).
pub(crate) fn confirm_minimum(model: &Model, data: &mut Data, p: &Problem, rank: usize) -> bool {
    residual_cosine(model, data, p).is_some_and(|c| c <= STATIONARY_COS)
        && is_minimum(model, data, p, rank)
}

/// The cosine between the residual at `data.ik.q` and the directions the joints can move the
/// tool in, `‖J_wᵀe‖ / (‖J_w‖·‖e‖)` (0 at a stationary point); leaves the masked Jacobian there
/// in `data.jacob0`. `None` when a joint sits on a limit (when they are enforced): minima there
/// are no evidence of unreachability, another start may get round the limit.
fn residual_cosine(model: &Model, data: &mut Data, p: &Problem) -> Option<f64> {
    if p.limits
        && data
            .ik
            .q
            .iter()
            .zip(model.links())
            .any(|(&q, l)| q <= l.qlim[0] || q >= l.qlim[1])
    {
        return None;
    }
    let (t, err_now) = eval(model, data, p.target, &p.w);
    masked_jacobian(model, data, &t, &p.w);
    let e = err_now.e;
    let en = e.norm();
    if !(en > 0.0) {
        return None;
    }
    let mut g2 = 0.0;
    let mut j2 = 0.0;
    for col in data.jacob0.column_iter() {
        let gi = col.dot(&e);
        j2 += col.norm_squared();
        g2 += gi * gi;
    }
    let c = g2.sqrt() / (j2.sqrt() * en);
    Some(if c.is_finite() { c } else { 0.0 })
}

/// Whether a stationary `data.ik.q` (Jacobian in `data.jacob0`) is a minimum. Away from
/// singularities the Gauss–Newton model says so; at a singular configuration it cannot tell a
/// minimum (an arm stretched towards a point beyond its reach) from a saddle (stretched next to a
/// point it reaches by bending a little), so single-joint probes decide: any that lowers the
/// error makes it a saddle.
fn is_minimum(model: &Model, data: &mut Data, p: &Problem, rank: usize) -> bool {
    if !near_singular(&data.jacob0, &p.w, rank, STATIONARY_MIN_CONDITION) {
        return true;
    }
    let (_, err) = eval(model, data, p.target, &p.w);
    !probe_lowers_error(model, data, p, err.big_e)
}

/// Tries `q_i ± δ` for every joint and δ in [`PROBE_STEPS`], staying within the limits; true as
/// soon as one lowers `E` below `e0`.
fn probe_lowers_error(model: &Model, data: &mut Data, p: &Problem, e0: f64) -> bool {
    data.ik.q_trial.copy_from_slice(&data.ik.q);
    for delta in PROBE_STEPS {
        for (i, link) in model.links().iter().enumerate() {
            let qi = data.ik.q[i];
            for d in [delta, -delta] {
                let v = qi + d;
                if p.limits && (v < link.qlim[0] || v > link.qlim[1]) {
                    continue;
                }
                data.ik.q_trial[i] = v;
                let (_, e) = eval_trial(model, data, p.target, &p.w);
                data.ik.q_trial[i] = qi;
                if e.big_e < e0 * (1.0 - PROBE_GAIN) {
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
    use crate::pose::Pose;
    use crate::presets;

    fn regular() -> StallKind {
        StallKind {
            near_min: true,
            regular_min: true,
        }
    }

    #[test]
    fn the_reach_bound_is_the_sum_of_the_link_translations() {
        let planar = Model::new(presets::robot("planar3").unwrap()).unwrap();
        assert!((planar.reach_bound_m(true) - 3.0).abs() < 1e-12);
        let stanford = Model::new(presets::robot("stanford").unwrap()).unwrap();
        // A prismatic joint: bounded by its limits, unbounded without them.
        assert!(stanford.reach_bound_m(true).is_finite());
        assert_eq!(stanford.reach_bound_m(false), f64::INFINITY);
    }

    #[test]
    fn the_reach_bound_counts_a_general_links_fixed_origin_and_holds_every_pose() {
        let mut rng = crate::rng::SplitMix64::new(7);
        for robot in presets::designs_for_tests() {
            let dh = Model::new(robot.clone()).unwrap();
            let general = Model::new(crate::general::from_dh(&robot)).unwrap();
            let bound = general.reach_bound_m(true);
            // The DH lengths move into the origins, not out of the bound (which was about 0).
            assert!(
                bound >= 0.5 * dh.reach_bound_m(true),
                "{}: {bound}",
                robot.name
            );
            let mut q = vec![0.0; general.dof()];
            for _ in 0..200 {
                rng.config_within_limits(&general, &mut q);
                let t = crate::fk::end_effector(&general, &q);
                let dist =
                    (t.translation.vector - general.t_world_base().translation.vector).norm();
                assert!(
                    dist <= bound * (1.0 + 1e-12),
                    "{}: {dist} > {bound}",
                    robot.name
                );
            }
        }
    }

    #[test]
    fn agreement_needs_consecutive_regular_minima_with_the_same_error() {
        let mut ev = Evidence::new(6, 6);
        for _ in 0..UNREACHABLE_AGREEMENT - 1 {
            assert!(!ev.record(2.0, regular()));
        }
        assert!(ev.record(2.0 * (1.0 + 0.5 * AGREEMENT_REL), regular()));
        // A different minimum restarts the count, an irregular one clears it.
        let mut ev = Evidence::new(6, 6);
        for e in [2.0, 2.0, 3.0, 3.0, 3.0] {
            assert!(!ev.record(e, regular()));
        }
        assert!(!ev.record(3.0, StallKind::default()));
        for _ in 0..UNREACHABLE_AGREEMENT - 1 {
            assert!(!ev.record(3.0, regular()));
        }
        assert!(ev.record(3.0, regular()));
    }

    #[test]
    fn an_arm_that_cannot_move_the_tool_every_way_needs_more_agreement() {
        let mut ev = Evidence::new(5, 6);
        for _ in 0..UNDERACTUATED_AGREEMENT - 1 {
            assert!(!ev.record(2.0, regular()));
        }
        assert!(ev.record(2.0, regular()));
    }

    #[test]
    fn an_exhausted_budget_counts_the_share_of_attempts_near_the_best_minimum() {
        let near = StallKind {
            near_min: true,
            regular_min: false,
        };
        let mut ev = Evidence::new(6, 6);
        assert!(!ev.most_ended_near(1.0), "no attempt, no evidence");
        for _ in 0..3 {
            ev.record(1.05, near);
        }
        ev.record(9.0, StallKind::default());
        assert!(ev.most_ended_near(1.0)); // 3 of 4 within 10 %
        ev.record(1.5, near);
        assert!(!ev.most_ended_near(1.0)); // 3 of 5
    }

    #[test]
    fn a_point_beyond_the_stretched_arm_is_a_confirmed_minimum_and_a_reachable_one_is_not() {
        let model = Model::new(presets::robot("planar3").unwrap()).unwrap();
        let mut data = Data::new(&model);
        let w = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let rank = super::super::rank::cached_rank(&model, &mut data, &w);
        let mut beyond = Pose::identity();
        beyond.translation.vector.x = 4.0;
        let p = Problem {
            target: &beyond,
            w,
            tol_pos: 1e-6,
            tol_rot: 1e-6,
            limits: true,
            max_iter: 30,
            rows: 2,
            polish: false,
        };
        // Stretched along x towards (4, 0): singular, and every probe bends away from the point.
        data.ik.q.copy_from_slice(&[0.0, 0.0, 0.0]);
        assert!(confirm_minimum(&model, &mut data, &p, rank));
        // Folded at the elbow, not pointing at it: not stationary.
        data.ik.q.copy_from_slice(&[0.3, 1.0, -0.5]);
        assert!(!confirm_minimum(&model, &mut data, &p, rank));
        // Stretched towards a point it reaches by folding: a saddle. Bending the last joint (1 m
        // link) by δ retracts the tool by about δ²/2 m and moves it sideways δ m, which lowers the
        // error when the point is more than 1 m inside the reach.
        let mut inside = beyond;
        inside.translation.vector.x = 1.5;
        let p_inside = Problem {
            target: &inside,
            ..p
        };
        data.ik.q.copy_from_slice(&[0.0, 0.0, 0.0]);
        assert!(!confirm_minimum(&model, &mut data, &p_inside, rank));
    }
}
