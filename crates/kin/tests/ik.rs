//! Inverse kinematics: FK(IK(T)) = T on every preset, unreachable targets, determinism, bad
//! input, singularities and the TRAC-IK style benchmark protocol.

use linklab_kin::ik::{
    self, IkOptions, IkResult, IkSolver, IkStatus, IkTarget, LevenbergMarquardt, NewtonRaphson,
};
use linklab_kin::jacobian::{self, NEAR_SINGULAR_INVERSE_CONDITION};
use linklab_kin::rng::SplitMix64;
use linklab_kin::{fk, presets, Model, Pose};
use nalgebra::{Matrix6xX, Rotation3, Translation3, Vector3};

fn model(key: &str) -> Model {
    Model::new(presets::robot(key).expect("preset")).expect("valid preset")
}

/// Debug builds of the crate run unoptimised: keep the sampled loops short there.
fn samples(release: usize, debug: usize) -> usize {
    if cfg!(debug_assertions) {
        debug
    } else {
        release
    }
}

fn within_limits(m: &Model, q: &[f64]) -> bool {
    q.iter().enumerate().all(|(i, &qi)| {
        let [lo, hi] = m.qlim(i);
        qi >= lo && qi <= hi
    })
}

/// Checks a result independently of the solver: reported errors match a fresh FK, and a
/// reached status means within tolerance and within the limits.
fn check_result(m: &Model, target: &IkTarget, r: &IkResult, opts: &IkOptions) {
    assert_eq!(r.q.len(), m.dof());
    assert!(r.q.iter().all(|v| v.is_finite()), "non-finite q {:?}", r.q);
    let (pe, re) = ik::pose_error(target, &fk::end_effector(m, &r.q));
    assert!(
        (pe - r.pos_err_m).abs() <= 1e-12 + 1e-9 * pe,
        "pos err {pe} vs reported {}",
        r.pos_err_m
    );
    assert!(
        (re - r.rot_err_rad).abs() <= 1e-12 + 1e-9 * re,
        "rot err {re} vs reported {}",
        r.rot_err_rad
    );
    if r.status.reached() {
        assert!(
            pe <= opts.tol_pos_m && re <= opts.tol_rot_rad,
            "{:?}: pos {pe:e} rot {re:e}",
            r.status
        );
        if opts.joint_limits {
            assert!(within_limits(m, &r.q), "outside limits: {:?}", r.q);
        }
    }
}

/// Solves `count` random reachable targets (FK of configurations within the limits) from the
/// middle of the limits; returns how many were reached. Every result is checked.
fn reach_random_targets(
    m: &Model,
    solver: &mut dyn IkSolver,
    mask: [bool; 6],
    count: usize,
    seed: u64,
) -> usize {
    let opts = IkOptions {
        seed: seed ^ 0xFEED,
        ..IkOptions::default()
    };
    let mut rng = SplitMix64::new(seed);
    let mut q_true = vec![0.0; m.dof()];
    let q0 = m.q_mid();
    let mut reached = 0;
    for _ in 0..count {
        rng.config_within_limits(m, &mut q_true);
        let target = IkTarget {
            t_world_tool: fk::end_effector(m, &q_true),
            mask,
        };
        let r = solver.solve(&target, &q0, &opts);
        check_result(m, &target, &r, &opts);
        if r.status.reached() {
            reached += 1;
        }
    }
    reached
}

const FULL: [bool; 6] = [true; 6];
const POSITION: [bool; 6] = [true, true, true, false, false, false];
/// The planar arm's task: x, y and the rotation about z.
const PLANAR: [bool; 6] = [true, true, false, false, false, true];

/// (preset, masks to try): every preset with full pose targets (FK targets are reachable even
/// for the 3- and 4-joint arms, whose poses stay in their task space), plus position-only and
/// the planar mask.
const CASES: &[(&str, &[[bool; 6]])] = &[
    ("puma560", &[FULL, POSITION]),
    ("stanford", &[FULL, POSITION]),
    ("ur5", &[FULL, POSITION]),
    ("irb140", &[FULL]),
    ("irb6000", &[FULL]),
    ("panda", &[FULL, POSITION]),
    ("scara", &[FULL, POSITION]),
    ("planar3", &[POSITION, PLANAR, FULL]),
    ("redundant7", &[FULL, POSITION]),
];

#[test]
fn lm_fk_of_ik_is_the_target_on_every_preset() {
    let n = samples(200, 60);
    for (key, masks) in CASES {
        let m = model(key);
        let mut solver = LevenbergMarquardt::new(&m);
        for (k, mask) in masks.iter().enumerate() {
            let reached = reach_random_targets(&m, &mut solver, *mask, n, 11 + k as u64);
            assert!(
                reached * 100 >= n * 98,
                "{key} mask {mask:?}: reached {reached}/{n}"
            );
        }
    }
}

#[test]
fn newton_fk_of_ik_is_the_target_on_every_preset() {
    let n = samples(100, 30);
    for (key, masks) in CASES {
        let m = model(key);
        let mut solver = NewtonRaphson::new(&m);
        for (k, mask) in masks.iter().enumerate() {
            let reached = reach_random_targets(&m, &mut solver, *mask, n, 23 + k as u64);
            assert!(
                reached * 100 >= n * 95,
                "{key} mask {mask:?}: reached {reached}/{n}"
            );
        }
    }
}

#[test]
fn convenience_solve_matches_the_lm_solver() {
    let m = model("ur5");
    let q = [0.3, -1.2, 1.1, -0.4, 0.9, 0.2];
    let target = IkTarget::pose(fk::end_effector(&m, &q));
    let opts = IkOptions::default();
    let a = ik::solve(&m, &target, &m.q_mid(), &opts);
    let b = LevenbergMarquardt::new(&m).solve(&target, &m.q_mid(), &opts);
    assert_eq!(a, b);
    assert_eq!(a.status, IkStatus::Converged);
    check_result(&m, &target, &a, &opts);
}

#[test]
fn solutions_reach_without_joint_limits_too() {
    let m = model("puma560");
    let opts = IkOptions {
        joint_limits: false,
        ..IkOptions::default()
    };
    let mut solver = LevenbergMarquardt::new(&m);
    let mut rng = SplitMix64::new(5);
    let mut q = vec![0.0; 6];
    for _ in 0..samples(50, 20) {
        rng.config_within_limits(&m, &mut q);
        let target = IkTarget::pose(fk::end_effector(&m, &q));
        let r = solver.solve(&target, &m.q_mid(), &opts);
        check_result(&m, &target, &r, &opts);
        assert!(r.status.reached(), "{r:?}");
    }
}

/// A pose `dist` metres from the base along a fixed direction.
fn far_target(m: &Model, dist: f64) -> Pose {
    let dir = Vector3::new(0.6, -0.48, 0.64).normalize();
    let p = m.t_world_base().translation.vector + dir * dist;
    Pose::from_parts(Translation3::from(p), Rotation3::identity())
}

#[test]
fn a_target_ten_metres_away_is_unreachable_with_the_closest_pose() {
    for key in ["ur5", "puma560", "panda", "scara", "planar3"] {
        let m = model(key);
        let target = IkTarget::pose(far_target(&m, 10.0));
        let opts = IkOptions::default();
        let q0 = m.q_mid();
        let (p0, r0) = ik::pose_error(&target, &fk::end_effector(&m, &q0));
        let solvers: [Box<dyn IkSolver>; 2] = [
            Box::new(LevenbergMarquardt::new(&m)),
            Box::new(NewtonRaphson::new(&m)),
        ];
        for mut s in solvers {
            let r = s.solve(&target, &q0, &opts);
            assert_eq!(r.status, IkStatus::Unreachable, "{key}: {r:?}");
            check_result(&m, &target, &r, &opts);
            assert!(within_limits(&m, &r.q));
            // The arm is shorter than 3.5 m, and the pose found is closer than the start (in the
            // solver's measure, position and rotation errors together).
            assert!(
                r.pos_err_m > 10.0 - 3.5 && r.pos_err_m < 10.0,
                "{key}: {}",
                r.pos_err_m
            );
            let e = r.pos_err_m.powi(2) + r.rot_err_rad.powi(2);
            assert!(
                e <= p0 * p0 + r0 * r0 + 1e-9,
                "{key}: {e} vs start {}",
                p0 * p0 + r0 * r0
            );
            // Out of reach is known at once: no hundred restarts.
            assert!(
                r.iterations <= 3 * opts.max_iterations,
                "{key}: {} iterations",
                r.iterations
            );
        }
    }
}

#[test]
fn the_closest_pose_to_an_unreachable_point_is_stretched_towards_it() {
    // Position only, 10 m out: the best the UR5 can do is reach straight at it, so the error is
    // the distance minus (nearly) the arm's reach.
    let m = model("ur5");
    let target = IkTarget::position_only(far_target(&m, 10.0));
    let r = ik::solve(&m, &target, &m.q_mid(), &IkOptions::default());
    assert_eq!(r.status, IkStatus::Unreachable);
    // UR5 reach is about 0.95 m from the base frame (link lengths sum to ~1.2 m).
    assert!(r.pos_err_m < 10.0 - 0.8, "{}", r.pos_err_m);
}

#[test]
fn a_point_just_beyond_the_workspace_is_unreachable() {
    // 1.15 m from the UR5's base: inside the 1.19 m bound (sum of link offsets) but beyond what
    // the arm can stretch to (< 1.08 m). Every restart ends stretched out, a singular
    // configuration, so the early exit does not apply; once the restarts are spent, probing
    // shows the best pose is a true minimum (not a saddle) that the restarts kept returning to.
    let m = model("ur5");
    let t = Pose::from_parts(Translation3::new(0.9, -0.5, 0.5), Rotation3::identity());
    let d = t.translation.vector.norm();
    let target = IkTarget::position_only(Pose::from_parts(
        Translation3::from(t.translation.vector * (1.15 / d)),
        Rotation3::identity(),
    ));
    let opts = IkOptions::default();
    let r = LevenbergMarquardt::new(&m).solve(&target, &m.q_mid(), &opts);
    assert_eq!(r.status, IkStatus::Unreachable, "{r:?}");
    check_result(&m, &target, &r, &opts);
    assert!(r.pos_err_m > 0.07 && r.pos_err_m < 0.2, "{}", r.pos_err_m);
    // The closest pose is settled: no nearby configuration is closer.
    for i in 0..6 {
        for d in [1e-4, -1e-4] {
            let mut q = r.q.clone();
            q[i] += d;
            let e = ik::pose_error(&target, &fk::end_effector(&m, &q)).0;
            assert!(
                e >= r.pos_err_m - 1e-12,
                "joint {i} {d}: {e} < {}",
                r.pos_err_m
            );
        }
    }
    // The undamped Newton steps wander rather than settle at a non-zero minimum, so Newton may
    // only run out of restarts; it still returns a close pose.
    let r2 = NewtonRaphson::new(&m).solve(&target, &m.q_mid(), &opts);
    assert!(
        matches!(r2.status, IkStatus::Unreachable | IkStatus::Budget),
        "{r2:?}"
    );
    check_result(&m, &target, &r2, &opts);
    assert!(
        r2.pos_err_m >= r.pos_err_m - 1e-6 && r2.pos_err_m < 0.25,
        "{}",
        r2.pos_err_m
    );
}

#[test]
fn an_out_of_plane_pose_for_the_planar_arm_is_unreachable() {
    // Within the 3 m reach bound, but 0.5 m above the arm's plane: every restart ends at the
    // same interior minimum, which is recognised without spending the whole budget.
    let m = model("planar3");
    let t = Pose::from_parts(
        Translation3::new(1.2, 0.7, 0.5),
        Rotation3::from_axis_angle(&Vector3::z_axis(), 0.4),
    );
    let target = IkTarget::pose(t);
    let opts = IkOptions::default();
    let r = ik::solve(&m, &target, &m.q_mid(), &opts);
    assert_eq!(r.status, IkStatus::Unreachable, "{r:?}");
    check_result(&m, &target, &r, &opts);
    assert!(
        (r.pos_err_m - 0.5).abs() < 1e-6,
        "closest in-plane point is 0.5 m away: {}",
        r.pos_err_m
    );
    assert!(r.rot_err_rad < 1e-6, "{}", r.rot_err_rad);
    assert!(
        r.iterations < (1 + opts.max_restarts) * opts.max_iterations / 4,
        "{} iterations",
        r.iterations
    );
}

#[test]
fn same_seed_same_answer() {
    let m = model("irb140");
    let mut rng = SplitMix64::new(99);
    let mut q = vec![0.0; 6];
    let opts = IkOptions {
        seed: 1234,
        ..IkOptions::default()
    };
    let mut restarted = 0;
    for _ in 0..samples(40, 20) {
        rng.config_within_limits(&m, &mut q);
        let target = IkTarget::pose(fk::end_effector(&m, &q));
        // Fresh solvers, and a reused one after other work: all identical, bit for bit.
        let a = LevenbergMarquardt::new(&m).solve(&target, &m.q_mid(), &opts);
        let mut reused = LevenbergMarquardt::new(&m);
        reused.solve(&IkTarget::pose(fk::end_effector(&m, &m.q_mid())), &q, &opts);
        let b = reused.solve(&target, &m.q_mid(), &opts);
        assert_eq!(a, b);
        let c = NewtonRaphson::new(&m).solve(&target, &m.q_mid(), &opts);
        let d = NewtonRaphson::new(&m).solve(&target, &m.q_mid(), &opts);
        assert_eq!(c, d);
        if a.iterations > opts.max_iterations {
            restarted += 1;
        }
    }
    assert!(
        restarted > 0,
        "the sample should include solves that needed random restarts"
    );
}

#[test]
fn bad_input_never_panics() {
    let m = model("ur5");
    let good = IkTarget::pose(fk::end_effector(&m, &[0.1, -1.0, 1.0, 0.2, 0.3, 0.4]));
    let opts = IkOptions::default();
    let mut lm = LevenbergMarquardt::new(&m);
    let mut nr = NewtonRaphson::new(&m);

    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut t = good.t_world_tool;
        t.translation.vector.x = bad;
        let target = IkTarget::pose(t);
        assert_eq!(
            ik::check_inputs(&m, &target, &m.q_mid()),
            Err(ik::IkInputError::NonFiniteTarget)
        );
        for r in [
            lm.solve(&target, &m.q_mid(), &opts),
            nr.solve(&target, &m.q_mid(), &opts),
        ] {
            assert_eq!(r.status, IkStatus::Unreachable);
            assert_eq!(r.iterations, 0);
            assert_eq!(r.q.len(), 6);
            assert!(r.pos_err_m.is_infinite());
        }
    }

    // A seed of the wrong length or with NaN: Budget, no iterations, q = middle of the limits.
    for q0 in [
        vec![0.0; 5],
        vec![0.0; 7],
        vec![],
        vec![0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0],
    ] {
        assert!(ik::check_inputs(&m, &good, &q0).is_err());
        for r in [lm.solve(&good, &q0, &opts), nr.solve(&good, &q0, &opts)] {
            assert_eq!(r.status, IkStatus::Budget);
            assert_eq!(r.iterations, 0);
            assert_eq!(r.q, m.q_mid());
            check_result(&m, &good, &r, &opts);
        }
    }
    let msg = ik::check_inputs(&m, &good, &[0.0; 5])
        .unwrap_err()
        .to_string();
    assert!(msg.contains('5') && msg.contains('6'), "{msg}");
    assert_eq!(ik::check_inputs(&m, &good, &m.q_mid()), Ok(()));

    // Absurd but finite input: far away, out of the limits, odd options.
    let mut huge = good.t_world_tool;
    huge.translation.vector = Vector3::new(1e300, -1e300, 1e300);
    let r = lm.solve(&IkTarget::pose(huge), &m.q_mid(), &opts);
    assert_eq!(r.status, IkStatus::Unreachable);
    assert!(r.q.iter().all(|v| v.is_finite()));
    let r = lm.solve(&good, &[1e3, -1e3, 50.0, 7.0, -9.0, 0.0], &opts);
    check_result(&m, &good, &r, &opts);
    assert!(r.status.reached());
    for o in [
        IkOptions {
            max_iterations: 0,
            ..opts
        },
        IkOptions {
            max_restarts: 0,
            max_iterations: 1,
            ..opts
        },
        IkOptions {
            tol_pos_m: f64::NAN,
            tol_rot_rad: -1.0,
            max_restarts: 2,
            ..opts
        },
        IkOptions {
            tol_pos_m: f64::INFINITY,
            tol_rot_rad: f64::INFINITY,
            ..opts
        },
    ] {
        for r in [
            lm.solve(&good, &m.q_mid(), &o),
            nr.solve(&good, &m.q_mid(), &o),
        ] {
            assert!(r.q.iter().all(|v| v.is_finite()));
            // Every attempt plus the final polish of the closest pose.
            assert!(r.iterations <= o.max_iterations * (2 + o.max_restarts));
        }
    }
    // No masked rows: nothing to reach, converged at the (projected) seed.
    let r = lm.solve(
        &IkTarget {
            t_world_tool: good.t_world_tool,
            mask: [false; 6],
        },
        &m.q_mid(),
        &opts,
    );
    assert_eq!(r.status, IkStatus::Converged);
    assert_eq!(r.iterations, 0);
}

#[test]
fn a_singular_solution_is_reported_near_singular() {
    // UR5 with q5 = 0: wrist axes 4 and 6 aligned. Starting next to it, the solver lands on the
    // singular family of solutions.
    let m = model("ur5");
    let q_sing = [0.4, -1.1, 1.3, -0.7, 0.0, 0.5];
    let target = IkTarget::pose(fk::end_effector(&m, &q_sing));
    let q0: Vec<f64> = q_sing.iter().map(|v| v + 1e-3).collect();
    let opts = IkOptions::default();
    for r in [
        LevenbergMarquardt::new(&m).solve(&target, &q0, &opts),
        NewtonRaphson::new(&m).solve(&target, &q0, &opts),
    ] {
        assert_eq!(r.status, IkStatus::NearSingular, "{r:?}");
        check_result(&m, &target, &r, &opts);
        let (frames, t) = fk::all_frames(&m, &r.q);
        let mut j = Matrix6xX::zeros(6);
        jacobian::fill_from_frames(&m, &frames, &t, &mut j);
        assert!(jacobian::conditioning(&j).inverse_condition < NEAR_SINGULAR_INVERSE_CONDITION);
    }
    // Away from it: plain Converged.
    let q_ok = [0.4, -1.1, 1.3, -0.7, 0.9, 0.5];
    let r = ik::solve(
        &m,
        &IkTarget::pose(fk::end_effector(&m, &q_ok)),
        &m.q_mid(),
        &opts,
    );
    assert_eq!(r.status, IkStatus::Converged);
}

#[test]
fn task_condition_matches_the_jacobian_module_on_six_joint_arms() {
    for key in ["ur5", "puma560", "irb140", "stanford"] {
        let m = model(key);
        let rank = ik::generic_rank(&m, &FULL);
        assert_eq!(rank, 6, "{key}");
        let mut rng = SplitMix64::new(3);
        let mut q = vec![0.0; 6];
        for _ in 0..20 {
            rng.config_within_limits(&m, &mut q);
            let (frames, t) = fk::all_frames(&m, &q);
            let mut j = Matrix6xX::zeros(6);
            jacobian::fill_from_frames(&m, &frames, &t, &mut j);
            let a = ik::task_inverse_condition(&j, &FULL, rank);
            let b = jacobian::conditioning(&j).inverse_condition;
            assert!((a - b).abs() <= 1e-7 * b.max(1e-3), "{key}: {a} vs {b}");
        }
    }
    // The generic ranks of the smaller arms: what their joints can move, not six.
    assert_eq!(ik::generic_rank(&model("planar3"), &FULL), 3);
    assert_eq!(ik::generic_rank(&model("planar3"), &POSITION), 2);
    assert_eq!(ik::generic_rank(&model("scara"), &FULL), 4);
    assert_eq!(ik::generic_rank(&model("panda"), &FULL), 6);
}

#[test]
fn newton_uses_the_differential_motion_fallback_at_a_singularity() {
    // UR5 at q = 0 is singular (shoulder–elbow stretched, wrist aligned): the pseudo-inverse
    // step would be wild, so the first steps use Paul's differential-motion form.
    let m = model("ur5");
    let q_goal = [0.2, -0.6, 0.9, -0.5, 0.7, 0.1];
    let target = IkTarget::pose(fk::end_effector(&m, &q_goal));
    let opts = IkOptions {
        max_restarts: 0,
        max_iterations: 100,
        ..IkOptions::default()
    };
    let mut nr = NewtonRaphson::new(&m);
    let r = nr.solve(&target, &[0.0; 6], &opts);
    assert!(nr.fallback_steps() > 0);
    assert!(r.status.reached(), "{r:?}");
    check_result(&m, &target, &r, &opts);
}

#[test]
fn log_so3_is_accurate_near_zero_and_pi() {
    let axes = [
        Vector3::new(1.0, 2.0, -0.5).normalize(),
        Vector3::x(),
        Vector3::new(-0.3, 0.1, 0.9).normalize(),
    ];
    for a in axes {
        for theta in [
            0.0,
            1e-12,
            1e-7,
            0.3,
            1.5,
            2.9,
            3.0,
            3.1,
            std::f64::consts::PI - 1e-7,
            std::f64::consts::PI - 1e-12,
        ] {
            let r = Rotation3::from_scaled_axis(a * theta);
            let v = ik::log_so3(r.matrix());
            assert!(
                (v - a * theta).norm() <= 1e-9 * (1.0 + theta),
                "θ = {theta}: {v:?} vs {:?}",
                a * theta
            );
        }
        // At exactly π the sign of the axis is arbitrary.
        let r = Rotation3::from_scaled_axis(a * std::f64::consts::PI);
        let v = ik::log_so3(r.matrix());
        assert!((v.norm() - std::f64::consts::PI).abs() < 1e-9);
        assert!(v.normalize().dot(&a).abs() > 1.0 - 1e-9);
    }
}

#[test]
fn status_words() {
    assert_eq!(IkStatus::Converged.as_str(), "converged");
    assert_eq!(IkStatus::NearSingular.as_str(), "near_singular");
    assert_eq!(IkStatus::Unreachable.as_str(), "unreachable");
    assert_eq!(IkStatus::Budget.as_str(), "budget");
    assert_eq!(IkStatus::NearSingular.to_string(), "near_singular");
    assert!(IkStatus::NearSingular.reached() && !IkStatus::Budget.reached());
    let t = IkTarget::position_only(Pose::identity());
    assert_eq!(t.mask, POSITION);
    assert_eq!(IkTarget::pose(Pose::identity()).mask, FULL);
}

#[cfg(not(target_family = "wasm"))]
#[test]
fn protocol_small_run_ur5_and_panda() {
    let n = samples(500, 500);
    for key in ["ur5", "panda"] {
        let m = model(key);
        let s = ik::trac_ik_protocol(&m, n, 42);
        assert_eq!(s.samples, n);
        assert!(s.success_rate >= 0.99, "{key}: {s:?}");
        assert!(s.ns_min > 0.0 && s.ns_min <= s.ns_median && s.successes <= n);
    }
}

/// The benchmark: `cargo test --release -p linklab-kin --test ik -- --ignored --nocapture`.
#[cfg(not(target_family = "wasm"))]
#[test]
#[ignore]
fn trac_ik_benchmark() {
    let n: usize = std::env::var("IK_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let seed: u64 = std::env::var("IK_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2024);
    println!(
        "TRAC-IK protocol: {n} samples, seed {seed}, LM defaults {:?}",
        IkOptions::default()
    );
    for key in [
        "puma560",
        "ur5",
        "irb140",
        "panda",
        "stanford",
        "irb6000",
        "redundant7",
    ] {
        let m = model(key);
        let s = ik::trac_ik_protocol(&m, n, seed);
        println!(
            "{key:10} success {:7.3} %  mean {:6.2} µs  median {:6.2} µs  min {:5.2} µs",
            100.0 * s.success_rate,
            s.ns_mean / 1e3,
            s.ns_median / 1e3,
            s.ns_min / 1e3
        );
        if ["puma560", "ur5", "irb140", "panda"].contains(&key) {
            assert!(s.success_rate >= 0.999, "{key}: {s:?}");
        }
    }
}
