//! The way-point planner: against the reference data's jtraj and ctraj, statuses of unreachable
//! and singular way-points, segments that still compute around a failed one, and branch
//! continuity along Cartesian lines.

mod common;

use common::*;
use linklab_kin::dynamics::{rne, RneTerms};
use linklab_kin::ik::{self, IkTarget};
use linklab_kin::robot::{Goal, Interp, TrajectorySpec, Waypoint};
use linklab_kin::trajectory::plan::{plan, WaypointStatus};
use linklab_kin::{fk, jacobian, presets, Data, Model};

fn joints(t: f64, q: &[f64], interp: Interp) -> Waypoint {
    Waypoint {
        t,
        goal: Goal::Joints { q: q.to_vec() },
        interp,
    }
}

fn pose(t: f64, xyz: [f64; 3], rpy: [f64; 3], interp: Interp) -> Waypoint {
    Waypoint {
        t,
        goal: Goal::Pose { xyz, rpy },
        interp,
    }
}

fn puma() -> Model {
    Model::new(presets::robot("puma560").unwrap()).unwrap()
}

#[test]
fn a_joint_quintic_segment_is_the_reference_jtraj() {
    for (model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        let jt = &rb["jtraj"];
        let call = &jt["time_call"];
        let t = vec_of(&call["t"]);
        let (t_end, n) = (*t.last().unwrap(), t.len());
        let spec = TrajectorySpec {
            rate_hz: (n - 1) as f64 / t_end,
            waypoints: vec![
                joints(0.0, &vec_of(&jt["q0"]), Interp::JointQuintic),
                joints(t_end, &vec_of(&jt["qf"]), Interp::JointQuintic),
            ],
        };
        let p = plan(&model, &spec, &model.q_mid());
        assert_eq!(
            p.samples.t.len(),
            n,
            "{name}: one sample per reference time"
        );
        assert_close(&format!("{name} t"), &p.samples.t, &t, TOL);
        for (field, got) in [
            ("q", &p.samples.q),
            ("qd", &p.samples.qd),
            ("qdd", &p.samples.qdd),
        ] {
            assert_close(
                &format!("{name} {field}"),
                &flatten(got),
                &flatten(&mat_of(&call[field])),
                TOL,
            );
        }
        assert!(
            p.segments[0].computed && p.segments[0].problems.is_empty(),
            "{name}: {:?}",
            p.segments
        );
    }
}

#[test]
fn a_cartesian_segment_follows_the_reference_ctraj() {
    // The reference lines join random configurations: some pass where no solution is within the
    // limits (UR5, Panda), and those segments are refused rather than followed. Where a line is
    // followed, every sample is the reference pose.
    let mut followed = Vec::new();
    for (model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        if model.dof() < 6 {
            continue; // the full pose is not reachable along the line
        }
        let ct = &rb["ctraj"];
        let steps = ct["steps"].as_u64().unwrap() as usize;
        let q0 = vec_of(&ct["q0"]);
        let t1 = to4(&ct["T1"]);
        let spec = TrajectorySpec {
            rate_hz: 1.0,
            waypoints: vec![
                joints(0.0, &q0, Interp::JointQuintic),
                Waypoint {
                    t: (steps - 1) as f64,
                    goal: Goal::Matrix { t: t1 },
                    interp: Interp::CartesianLine,
                },
            ],
        };
        let p = plan(&model, &spec, &q0);
        if !p.segments[0].computed {
            assert!(
                p.samples.t.is_empty(),
                "{name}: a refused segment has no samples"
            );
            continue;
        }
        followed.push(name.to_string());
        assert_eq!(p.samples.q.len(), steps);
        for (k, (q, want)) in p
            .samples
            .q
            .iter()
            .zip(ct["T"].as_array().unwrap())
            .enumerate()
        {
            let got = pose_rows(&fk::end_effector(&model, q));
            assert_close(
                &format!("{name} ctraj sample {k}"),
                &got,
                &flatten(&mat_of(want)),
                1e-6,
            );
        }
        assert!(
            p.waypoints[1].status.reached(),
            "{name}: {:?}",
            p.waypoints[1]
        );
    }
}

#[test]
fn an_unreachable_way_point_is_flagged_and_the_segments_not_touching_it_compute() {
    let model = puma();
    let home = model.robot().q_home();
    let spec = TrajectorySpec {
        rate_hz: 50.0,
        waypoints: vec![
            joints(0.0, &home, Interp::JointQuintic),
            pose(1.0, [3.0, 0.0, 0.5], [0.0; 3], Interp::JointQuintic),
            pose(
                2.0,
                [0.4, 0.2, 0.3],
                [0.0, std::f64::consts::FRAC_PI_2, 0.0],
                Interp::JointQuintic,
            ),
            pose(
                3.0,
                [0.45, -0.1, 0.35],
                [0.0, std::f64::consts::FRAC_PI_2, 0.0],
                Interp::CartesianLine,
            ),
        ],
    };
    let p = plan(&model, &spec, &home);
    let statuses: Vec<_> = p.waypoints.iter().map(|w| w.status).collect();
    assert_eq!(statuses[1], WaypointStatus::Unreachable);
    assert!(
        p.waypoints[1].err_pos_m > 1.0,
        "the remaining error is reported"
    );
    assert!(
        statuses[2].reached() && statuses[3].reached(),
        "{statuses:?}"
    );
    assert!(!p.segments[0].computed && !p.segments[1].computed);
    assert!(
        p.segments[0]
            .problems
            .iter()
            .any(|m| m.contains("way-point 2 cannot be reached")),
        "{:?}",
        p.segments[0]
    );
    assert!(p.segments[2].computed, "{:?}", p.segments[2]);
    // Only the last segment's samples: from t = 2 to 3 s at 50 per second.
    assert_eq!(p.samples.t.len(), 51);
    assert_eq!((p.samples.t[0], *p.samples.t.last().unwrap()), (2.0, 3.0));
    assert_eq!(p.samples.q.last().unwrap(), &p.waypoints[3].q);
}

#[test]
fn a_way_point_at_a_wrist_singularity_says_so() {
    let model = puma();
    // q5 = 0 aligns the Puma's wrist axes 4 and 6.
    let q_sing = [0.3, 0.5, -0.6, 0.2, 0.0, 0.1];
    let t = fk::end_effector(&model, &q_sing);
    let spec = TrajectorySpec {
        rate_hz: 100.0,
        waypoints: vec![
            joints(0.0, &model.robot().q_home(), Interp::JointQuintic),
            joints(1.0, &q_sing, Interp::JointQuintic),
            Waypoint {
                t: 2.0,
                goal: Goal::Matrix {
                    t: linklab_kin::pose::pose_to_rows(&t),
                },
                interp: Interp::JointTrapezoidal,
            },
        ],
    };
    let p = plan(&model, &spec, &model.robot().q_home());
    assert_eq!(p.waypoints[1].status, WaypointStatus::NearSingular);
    assert_eq!(p.waypoints[1].status.words(), "near a singularity");
    assert_eq!(
        p.waypoints[2].status,
        WaypointStatus::NearSingular,
        "{:?}",
        p.waypoints[2]
    );
    assert!(p.segments.iter().all(|s| s.computed));
}

#[test]
fn samples_hit_every_way_point_time_and_torques_are_rne() {
    let model = puma();
    let home = model.robot().q_home();
    let spec = TrajectorySpec {
        rate_hz: 30.0,
        waypoints: vec![
            joints(0.0, &home, Interp::JointQuintic),
            joints(
                0.75,
                &[0.2, 0.3, -0.2, 0.1, 0.4, 0.0],
                Interp::JointTrapezoidal,
            ),
            joints(2.0, &[-0.2, 0.6, -0.5, 0.0, 0.8, 0.3], Interp::JointQuintic),
        ],
    };
    let p = plan(&model, &spec, &home);
    let t = &p.samples.t;
    assert!(t.windows(2).all(|w| w[1] > w[0]), "strictly increasing");
    for w in &spec.waypoints {
        assert!(t.contains(&w.t), "way-point time {} is sampled", w.t);
    }
    assert_eq!(
        p.samples.q[t.iter().position(|&x| x == 0.75).unwrap()],
        vec![0.2, 0.3, -0.2, 0.1, 0.4, 0.0]
    );
    let mut data = Data::new(&model);
    for k in [0, t.len() / 2, t.len() - 1] {
        let mut tau = vec![0.0; 6];
        rne(
            &model,
            &mut data,
            &p.samples.q[k],
            &p.samples.qd[k],
            &p.samples.qdd[k],
            RneTerms::full(&model),
            &mut tau,
        );
        assert_eq!(tau, p.tau[k]);
    }
}

#[test]
fn a_cartesian_line_stays_on_one_solution_branch() {
    let model = puma();
    let home = model.robot().q_home();
    let start = [0.1, 0.6, -0.4, 0.3, 0.7, -0.2];
    let t0 = fk::end_effector(&model, &start);
    let p0 = t0.translation.vector;
    let (roll, pitch, yaw) = t0.rotation.euler_angles();
    let spec = TrajectorySpec {
        rate_hz: 1000.0,
        waypoints: vec![
            joints(0.0, &start, Interp::JointQuintic),
            pose(
                1.0,
                [p0.x - 0.1, p0.y + 0.08, p0.z - 0.05],
                [roll + 0.2, pitch - 0.1, yaw + 0.2],
                Interp::CartesianLine,
            ),
        ],
    };
    let p = plan(&model, &spec, &home);
    assert!(
        p.segments[0].computed && p.segments[0].problems.is_empty(),
        "{:?}",
        p.segments[0]
    );
    assert_eq!(p.samples.q.len(), 1001);
    // First-order bound: a joint step is at most the tool's twist step over the smallest singular
    // value of the Jacobian (doubled for the second-order rest); a branch flip breaks it.
    let mut data = Data::new(&model);
    for k in 0..p.samples.q.len() - 1 {
        let (qa, qb) = (&p.samples.q[k], &p.samples.q[k + 1]);
        jacobian::jacob0(&model, &mut data, qa);
        let sigma_min = jacobian::conditioning(&data.jacob0).sigma_min;
        let (dp, dr) = ik::pose_error(
            &IkTarget::pose(fk::end_effector(&model, qb)),
            &fk::end_effector(&model, qa),
        );
        let twist = (dp * dp + dr * dr).sqrt();
        let dq = qa
            .iter()
            .zip(qb)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            dq <= 2.0 * twist / sigma_min + 1e-6,
            "sample {k}: step {dq:.3e} over bound {:.3e}",
            2.0 * twist / sigma_min
        );
    }
}
