//! Algorithms checked against each other on random arms and configurations: Jacobian vs finite
//! differences of FK, CRBA vs an inertia matrix rebuilt from RNE columns, M symmetric positive
//! definite, forward dynamics inverting RNE, energy conservation of frictionless motion.

use linklab_kin::dynamics::{self, inertia_matrix, rne, RneTerms};
use linklab_kin::robot::{JointType, Link, Robot};
use linklab_kin::{fk, jacobian, presets, Convention, Data, Model};
use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;

/// A link twist α (rad): as often an exact multiple of π/2 (the frame chain's shortcuts) as
/// any other angle.
fn arb_alpha() -> impl Strategy<Value = f64> {
    use std::f64::consts::{FRAC_PI_2, PI};
    prop_oneof![
        prop::sample::select(vec![0.0, PI, -PI, FRAC_PI_2, -FRAC_PI_2]),
        -3.2..3.2f64,
    ]
}

/// A random arm: 1–9 links, mixed joint types, either convention, full dynamics.
fn arb_robot() -> impl Strategy<Value = Robot> {
    let link = (
        any::<bool>(),
        -0.5..0.5f64,
        arb_alpha(),
        -0.5..0.5f64,
        -3.2..3.2f64,
        0.1..5.0f64,
        prop::array::uniform3(-0.1..0.1f64),
        prop::array::uniform3(0.01..0.3f64),
        0.0..1e-3f64,
        -50.0..50.0f64,
    )
        .prop_map(|(prismatic, a, alpha, d, theta, mass, com, diag, jm, g)| {
            let joint = if prismatic {
                JointType::Prismatic
            } else {
                JointType::Revolute
            };
            let mut l = Link::new("L", joint, a, alpha, d, theta);
            l.mass = mass;
            l.com = com;
            // A physically consistent inertia: principal moments from a box, rotated by α.
            let (s, c) = alpha.sin_cos();
            let r = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
            let i =
                r * nalgebra::Matrix3::from_diagonal(&Vector3::new(
                    diag[1] + diag[2],
                    diag[0] + diag[2],
                    diag[0] + diag[1],
                )) * r.transpose();
            l.inertia =
                [0, 1, 2].map(|row| [0, 1, 2].map(|col| 0.5 * (i[(row, col)] + i[(col, row)])));
            l.motor_inertia = jm;
            l.gear_ratio = g;
            l.viscous = 1e-3;
            l.coulomb = [0.01, -0.02];
            l
        });
    (prop::collection::vec(link, 1..10), any::<bool>()).prop_map(|(links, modified)| {
        let mut r = Robot::new(
            "random",
            if modified {
                Convention::Modified
            } else {
                Convention::Standard
            },
            links,
        );
        r.gravity = [0.3, -0.2, -9.81];
        r.base = Some([
            [0.0, -1.0, 0.0, 0.1],
            [1.0, 0.0, 0.0, 0.2],
            [0.0, 0.0, 1.0, 0.3],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        r.tool = Some([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.05],
            [0.0, 1.0, 0.0, 0.1],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        r
    })
}

fn arb_case() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    arb_robot().prop_flat_map(|r| {
        let n = r.links.len();
        let model = Model::new(r).expect("generated robots are valid");
        (
            Just(model),
            prop::collection::vec(-0.9..0.9f64, n),
            prop::collection::vec(-2.0..2.0f64, n),
            prop::collection::vec(-3.0..3.0f64, n),
        )
    })
}

/// Twist (v, ω) in world axes that maps T(q) to T(q + h·e_i) to first order.
fn fd_column(model: &Model, q: &[f64], i: usize, h: f64) -> [f64; 6] {
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[i] += h;
    qm[i] -= h;
    let (tp, tm) = (fk::end_effector(model, &qp), fk::end_effector(model, &qm));
    let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
    let dr = (tp.rotation.matrix() - tm.rotation.matrix()) / (2.0 * h);
    let w_hat = dr * fk::end_effector(model, q).rotation.matrix().transpose();
    [v.x, v.y, v.z, w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]]
}

/// `A_i` straight from the textbook matrices, with libm's sin and cos of α (nothing snapped).
fn textbook_dh(convention: Convention, link: &Link, q: f64) -> nalgebra::Matrix4<f64> {
    let (theta, d) = match link.joint {
        JointType::Revolute => (q + link.offset, link.d),
        JointType::Prismatic => (link.theta, q + link.offset),
    };
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = link.alpha.sin_cos();
    let rz = nalgebra::Matrix4::new(
        ct, -st, 0.0, 0.0, st, ct, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    );
    let rx = nalgebra::Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, 0.0, sa, ca, 0.0, 0.0, 0.0, 0.0, 1.0,
    );
    let tz = nalgebra::Matrix4::new_translation(&Vector3::new(0.0, 0.0, d));
    let tx = nalgebra::Matrix4::new_translation(&Vector3::new(link.a, 0.0, 0.0));
    match convention {
        Convention::Standard => rz * tz * tx * rx,
        Convention::Modified => rx * tx * rz * tz,
        Convention::General => {
            unreachable!("arb_robot makes DH designs (general ones: src/general.rs)")
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn link_frames_equal_the_textbook_dh_products((model, q, _qd, _qdd) in arb_case()) {
        let robot = model.robot();
        let rows = |m: &[[f64; 4]; 4]| nalgebra::Matrix4::from_fn(|r, c| m[r][c]);
        let mut t = rows(robot.base.as_ref().expect("arb_robot sets a base"));
        let (frames, t_tool) = fk::all_frames(&model, &q);
        for (i, link) in robot.links.iter().enumerate() {
            t *= textbook_dh(robot.convention, link, q[i]);
            let err = (frames[i + 1].to_homogeneous() - t).abs().max();
            prop_assert!(err < 1e-12, "frame {} is off by {err:e}", i + 1);
        }
        t *= rows(robot.tool.as_ref().expect("arb_robot sets a tool"));
        let err = (t_tool.to_homogeneous() - t).abs().max();
        prop_assert!(err < 1e-12, "tool pose is off by {err:e}");
    }

    #[test]
    fn jacobian_matches_finite_differences((model, q, _qd, _qdd) in arb_case()) {
        let n = model.dof();
        let mut data = Data::new(&model);
        jacobian::jacob0(&model, &mut data, &q);
        let j = &data.jacob0;
        for i in 0..n {
            let fd = fd_column(&model, &q, i, 1e-6);
            for r in 0..6 {
                prop_assert!((j[(r, i)] - fd[r]).abs() < 1e-6, "J[{r},{i}] = {} vs finite difference {}", j[(r, i)], fd[r]);
            }
        }
    }

    #[test]
    fn crba_equals_rne_columns_and_is_spd((model, q, _qd, _qdd) in arb_case()) {
        let n = model.dof();
        let mut data = Data::new(&model);
        let mut m = DMatrix::zeros(n, n);
        inertia_matrix(&model, &mut data, &q, &mut m);
        let zero = vec![0.0; n];
        let mut tau = vec![0.0; n];
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            rne(&model, &mut data, &q, &zero, &e, RneTerms::rigid(Vector3::zeros()), &mut tau);
            for i in 0..n {
                prop_assert!((m[(i, j)] - tau[i]).abs() < 1e-9 * (1.0 + tau[i].abs()), "M[{i},{j}] = {} vs RNE {}", m[(i, j)], tau[i]);
            }
        }
        prop_assert!((m.clone() - m.transpose()).abs().max() < 1e-12);
        prop_assert!(m.cholesky().is_some(), "M not positive definite");
    }

    #[test]
    fn forward_dynamics_inverts_rne((model, q, qd, qdd) in arb_case()) {
        let n = model.dof();
        let mut data = Data::new(&model);
        let mut tau = vec![0.0; n];
        rne(&model, &mut data, &q, &qd, &qdd, RneTerms::full(&model), &mut tau);
        let mut back = vec![0.0; n];
        dynamics::forward_dynamics(&model, &mut data, &q, &qd, &tau, &mut back).unwrap();
        for i in 0..n {
            prop_assert!((back[i] - qdd[i]).abs() < 1e-6 * (1.0 + qdd[i].abs()), "qdd[{i}] {} vs {}", back[i], qdd[i]);
        }
    }
}

/// Kinetic + potential energy (J) of the arm at (q, q̇), by summing over links.
fn energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let n = model.dof();
    let mut m = DMatrix::zeros(n, n);
    inertia_matrix(model, data, q, &mut m);
    let v = nalgebra::DVector::from_column_slice(qd);
    let kinetic = 0.5 * (v.transpose() * &m * &v)[(0, 0)];
    let (frames, _) = fk::all_frames(model, q);
    let g = model.gravity();
    let potential: f64 = model
        .links()
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let c = frames[i + 1]
                .transform_point(&nalgebra::Point3::from(l.com))
                .coords;
            -l.mass * g.dot(&c)
        })
        .sum();
    kinetic + potential
}

#[test]
fn frictionless_motion_conserves_energy() {
    for key in ["puma560", "stanford", "panda"] {
        let mut robot = presets::robot(key).unwrap();
        for l in &mut robot.links {
            l.viscous = 0.0;
            l.coulomb = [0.0, 0.0];
        }
        let model = Model::new(robot).unwrap();
        let n = model.dof();
        let mut data = Data::new(&model);
        let mut q: Vec<f64> = model.q_mid();
        let mut qd = vec![0.5; n];
        let e0 = energy(&model, &mut data, &q, &qd);
        // RK4, 1 ms steps, 0.5 s, zero applied torque.
        let dt = 1e-3;
        let zero = vec![0.0; n];
        let mut accel = |q: &[f64], qd: &[f64]| {
            let mut a = vec![0.0; n];
            dynamics::forward_dynamics(&model, &mut data, q, qd, &zero, &mut a).unwrap();
            a
        };
        for _ in 0..500 {
            let k1v = accel(&q, &qd);
            let q2: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * qd[i]).collect();
            let qd2: Vec<f64> = (0..n).map(|i| qd[i] + 0.5 * dt * k1v[i]).collect();
            let k2v = accel(&q2, &qd2);
            let q3: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * qd2[i]).collect();
            let qd3: Vec<f64> = (0..n).map(|i| qd[i] + 0.5 * dt * k2v[i]).collect();
            let k3v = accel(&q3, &qd3);
            let q4: Vec<f64> = (0..n).map(|i| q[i] + dt * qd3[i]).collect();
            let qd4: Vec<f64> = (0..n).map(|i| qd[i] + dt * k3v[i]).collect();
            let k4v = accel(&q4, &qd4);
            for i in 0..n {
                q[i] += dt / 6.0 * (qd[i] + 2.0 * qd2[i] + 2.0 * qd3[i] + qd4[i]);
                qd[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        let mut data2 = Data::new(&model);
        let e1 = energy(&model, &mut data2, &q, &qd);
        let drift = (e1 - e0).abs() / e0.abs().max(1.0);
        assert!(
            drift < 1e-6,
            "{key}: energy drifted by {drift:e} (from {e0} J to {e1} J)"
        );
    }
}

#[test]
fn six_hundred_links_give_rigid_frames_and_finite_torques() {
    // 600 links: FK and RNE stay finite and every frame is rigid.
    let links = (0..600).map(|i| {
        let mut l = Link::new(
            format!("L{i}"),
            JointType::Revolute,
            0.01,
            if i % 2 == 0 { 1.2 } else { -0.7 },
            0.005,
            0.0,
        );
        l.mass = 0.1;
        l.inertia = [[1e-4, 0.0, 0.0], [0.0, 1e-4, 0.0], [0.0, 0.0, 1e-4]];
        l
    });
    let model = Model::new(Robot::new("snake", Convention::Standard, links.collect())).unwrap();
    let q = vec![0.01; 600];
    let (frames, t) = fk::all_frames(&model, &q);
    assert_eq!(frames.len(), 601);
    let r = t.rotation.matrix();
    assert!(
        (r.transpose() * r - nalgebra::Matrix3::identity())
            .abs()
            .max()
            < 1e-9
    );
    let mut data = Data::new(&model);
    let mut tau = vec![0.0; 600];
    rne(
        &model,
        &mut data,
        &q,
        &q,
        &q,
        RneTerms::full(&model),
        &mut tau,
    );
    assert!(tau.iter().all(|t| t.is_finite()));
}
