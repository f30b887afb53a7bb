//! Trajectories checked on their own terms: boundary conditions, continuity, the LSPB shape,
//! via points hit at their times with continuous velocity, and Cartesian lines solved by IK.

use linklab_kin::ik::{IkOptions, IkSolver, IkTarget, LevenbergMarquardt};
use linklab_kin::trajectory::{self, ViaError};
use linklab_kin::{fk, presets, Model};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn lspb_starts_and_ends_at_rest_and_cruises_at_one_and_a_half_the_average() {
    let (q0, qf) = ([0.0, 1.0, -2.0], [1.0, 1.0, 0.5]);
    let t = trajectory::linspace(2.0, 401);
    let tr = trajectory::lspb(&q0, &qf, &t);
    for j in 0..3 {
        assert_eq!(tr.q[0][j], q0[j]);
        assert!(close(tr.q[400][j], qf[j], 1e-12));
        assert_eq!(tr.qd[0][j], 0.0);
        let avg = (qf[j] - q0[j]) / 2.0;
        let peak = tr.qd.iter().map(|v| v[j].abs()).fold(0.0, f64::max);
        assert!(
            close(peak, 1.5 * avg.abs(), 1e-9),
            "joint {j}: peak {peak} vs {}",
            1.5 * avg.abs()
        );
    }
    // Position is continuous and velocity integrates to position.
    for k in 1..t.len() {
        let dt = t[k] - t[k - 1];
        for j in 0..3 {
            let mean_v = 0.5 * (tr.qd[k][j] + tr.qd[k - 1][j]);
            assert!(
                (tr.q[k][j] - tr.q[k - 1][j] - mean_v * dt).abs() < 1e-4,
                "k {k} joint {j}"
            );
        }
    }
}

#[test]
fn via_points_are_hit_on_time_with_continuous_velocity() {
    let points = vec![
        vec![0.0, 0.0],
        vec![1.0, -0.5],
        vec![2.0, 0.5],
        vec![1.5, 0.5],
    ];
    let times = [0.0, 1.0, 2.5, 4.0];
    let t = trajectory::linspace(4.0, 801);
    let tr = trajectory::via_points(&points, &times, &t).unwrap();
    for (p, &tv) in points.iter().zip(&times) {
        let k = t.iter().position(|&x| (x - tv).abs() < 1e-9).unwrap();
        for (&got, &want) in tr.q[k].iter().zip(p) {
            assert!(
                close(got, want, 1e-12),
                "way-point at {tv}: {got} vs {want}"
            );
        }
    }
    assert_eq!(tr.qd[0], vec![0.0, 0.0]);
    assert_eq!(tr.qd[800], vec![0.0, 0.0]);
    // Joint 0 keeps moving forward through the first via (same-sign slopes): non-zero velocity.
    let k1 = 200;
    assert!(tr.qd[k1][0] > 0.5, "via velocity {}", tr.qd[k1][0]);
    // Velocity is continuous across the via points: no jump between neighbouring samples.
    for (k, pair) in tr.qd.windows(2).enumerate() {
        for (now, before) in pair[1].iter().zip(&pair[0]) {
            assert!(
                (now - before).abs() < 0.05,
                "velocity jump at t = {}",
                t[k + 1]
            );
        }
    }
    // Two way-points reduce to the plain quintic.
    let two = trajectory::via_points(&points[..2], &times[..2], &t[..201]).unwrap();
    let quintic = trajectory::jtraj(&points[0], &points[1], &t[..201]);
    for k in 0..201 {
        for j in 0..2 {
            assert!(close(two.q[k][j], quintic.q[k][j], 1e-12));
        }
    }
}

#[test]
fn via_points_reject_bad_input_clearly() {
    let p = vec![vec![0.0], vec![1.0]];
    assert_eq!(
        trajectory::via_points(&p[..1], &[0.0], &[0.0]),
        Err(ViaError::TooFewPoints)
    );
    assert_eq!(
        trajectory::via_points(&p, &[1.0, 1.0], &[0.0]),
        Err(ViaError::TimesNotIncreasing { index: 1 })
    );
    assert_eq!(
        trajectory::via_points(&[vec![0.0], vec![f64::NAN]], &[0.0, 1.0], &[0.0]),
        Err(ViaError::NotFinite { index: 1 })
    );
    assert_eq!(
        trajectory::via_points(&[vec![0.0], vec![1.0, 2.0]], &[0.0, 1.0], &[0.0]),
        Err(ViaError::WrongLength { index: 1 })
    );
    assert!(ViaError::TimesNotIncreasing { index: 1 }
        .to_string()
        .contains("way-point 2"));
}

#[test]
fn cartesian_line_is_followed_by_ik_sample_by_sample() {
    let model = Model::new(presets::robot("ur5").unwrap()).unwrap();
    let q_a = [0.2, -1.0, 1.2, -0.5, 1.0, 0.3];
    let q_b = [0.5, -1.2, 1.0, -0.4, 1.1, 0.1];
    let (t0, t1) = (
        fk::end_effector(&model, &q_a),
        fk::end_effector(&model, &q_b),
    );
    let t = trajectory::linspace(1.0, 25);
    let mut ik = LevenbergMarquardt::new(&model);
    let opts = IkOptions::default();
    let path = trajectory::cartesian_path(&t0, &t1, &t, &q_a, |pose, seed| {
        let r = ik.solve(&IkTarget::pose(*pose), seed, &opts);
        if r.status.reached() {
            Ok(r.q)
        } else {
            Err(r.status.to_string())
        }
    })
    .unwrap();
    let (poses, _) = trajectory::ctraj_poses(&t0, &t1, &t);
    for (q, want) in path.q.iter().zip(&poses) {
        let got = fk::end_effector(&model, q);
        assert!((got.translation.vector - want.translation.vector).norm() < 1e-6);
    }
    // Seeded by the previous sample, neighbouring solutions stay close (no branch flips).
    for w in path.q.windows(2) {
        let jump = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(jump < 0.2, "joint jump {jump} rad between samples");
    }
    assert_eq!(path.qd.len(), t.len());
    // A line that leaves the workspace fails with the sample where it did.
    let far = linklab_kin::Pose::translation(3.0, 0.0, 0.5) * t0.rotation;
    let err = trajectory::cartesian_path(&t0, &far, &t, &q_a, |pose, seed| {
        let r = ik.solve(&IkTarget::pose(*pose), seed, &opts);
        if r.status.reached() {
            Ok(r.q)
        } else {
            Err(r.status.to_string())
        }
    })
    .unwrap_err();
    assert!(
        err.sample > 0 && err.to_string().contains("cannot be followed"),
        "{err}"
    );
}

#[test]
fn torques_along_a_trajectory_match_rne() {
    let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
    let t = trajectory::linspace(1.0, 11);
    let tr = trajectory::jtraj(&[0.0; 6], &[0.5, 0.3, -0.2, 0.1, 0.4, -0.3], &t);
    let tau = tr.torques(&model);
    let mut data = linklab_kin::Data::new(&model);
    let mut one = vec![0.0; 6];
    linklab_kin::dynamics::rne(
        &model,
        &mut data,
        &tr.q[5],
        &tr.qd[5],
        &tr.qdd[5],
        linklab_kin::dynamics::RneTerms::full(&model),
        &mut one,
    );
    assert_eq!(tau[5], one);
}
