//! Simulation: energy conservation, the Robotics Toolbox's `fdyn` as oracle, controllers,
//! saturation, divergence, payloads.

mod common;

use common::{assert_close, vec_of};
use linklab_kin::robot::Payload;
use linklab_kin::sim::{
    simulate, Controller, ControllerKind, Integrator, Reference, SimRequest, SimRun, SimSpec,
};
use linklab_kin::trajectory::{jtraj, linspace};
use linklab_kin::{codec, presets, share, Model, Robot};
use serde_json::Value;

const FDYN: &str = include_str!("../../../tests/fixtures/rtb-fdyn.json");
/// The Toolbox's nominal Puma pose qn.
const QN: [f64; 6] = [
    0.0,
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::PI,
    0.0,
    std::f64::consts::FRAC_PI_4,
    0.0,
];

fn puma() -> Robot {
    presets::robot("puma560").unwrap()
}

fn frictionless(mut robot: Robot) -> Robot {
    for l in &mut robot.links {
        l.viscous = 0.0;
        l.coulomb = [0.0, 0.0];
    }
    robot
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest |q − q_ref| over the run (rad).
fn worst_tracking(run: &SimRun) -> f64 {
    run.samples
        .iter()
        .map(|s| max_abs_diff(&s.q, &s.q_ref))
        .fold(0.0, f64::max)
}

#[test]
fn uncontrolled_frictionless_puma_conserves_energy_over_2_s() {
    let model = Model::new(frictionless(puma())).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.duration_s = 2.0;
    let run = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    assert!(run.stop.is_none(), "{:?}", run.stop);
    assert_eq!(run.samples.len(), 2001);
    let e0 = run.samples[0].energy_j;
    let drift = run
        .samples
        .iter()
        .map(|s| (s.energy_j - e0).abs())
        .fold(0.0, f64::max);
    // The arm really moves: kinetic energy of several joules is exchanged with potential.
    let travel = max_abs_diff(&run.samples[2000].q, &QN);
    assert!(travel > 0.5, "the arm hardly moved ({travel} rad)");
    println!("# METRIC energy drift over 2 s (RK4, 1 ms): {drift:.2e} J of {e0:.3} J");
    assert!(drift < 1e-6, "energy drifted by {drift} J");
}

#[test]
fn uncontrolled_puma_matches_the_toolbox_fdyn() {
    let data: Value = serde_json::from_str(FDYN).unwrap();
    let model = Model::new(frictionless(puma())).unwrap();
    for case in data["cases"].as_array().unwrap() {
        let q0 = vec_of(&case["q0"]);
        let mut spec = SimSpec::new(&model, &q0);
        spec.qd0 = vec_of(&case["qd0"]);
        spec.duration_s = case["t"].as_f64().unwrap();
        for (integrator, tol) in [(Integrator::Adaptive, 1e-9), (Integrator::Rk4, 1e-9)] {
            spec.integrator = integrator;
            spec.rtol = 1e-11;
            spec.atol = 1e-12;
            let run = simulate(&model, &spec, Reference::hold(&q0)).unwrap();
            let last = run.samples.last().unwrap();
            assert!((last.t - spec.duration_s).abs() < 1e-12);
            let what = format!("{integrator:?} at t = {}", spec.duration_s);
            let (dq, dqd) = (
                max_abs_diff(&last.q, &vec_of(&case["q"])),
                max_abs_diff(&last.qd, &vec_of(&case["qd"])),
            );
            println!("# METRIC fdyn {what}: |Δq| {dq:.2e} rad, |Δq̇| {dqd:.2e} rad/s");
            assert!(
                dq < tol && dqd < 10.0 * tol,
                "{what}: |Δq| {dq:.2e} rad, |Δq̇| {dqd:.2e} rad/s"
            );
        }
    }
}

#[test]
fn computed_torque_with_an_exact_model_tracks_a_jtraj() {
    // Friction, armature and a payload all on: the controller knows them exactly.
    let mut robot = puma();
    robot.payload = Some(Payload::point(2.0, [0.0, 0.0, 0.1]));
    let model = Model::new(robot).unwrap();
    let qf = [0.8, 0.2, -2.5, 0.6, 1.2, -0.4];
    let traj = jtraj(&QN, &qf, &linspace(2.0, 201));
    let mut spec = SimSpec::new(&model, &QN);
    spec.duration_s = 2.5;
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::ComputedTorque);
    let run = simulate(&model, &spec, Reference::follow(traj).unwrap()).unwrap();
    assert!(run.stop.is_none(), "{:?}", run.stop);
    let worst = worst_tracking(&run);
    assert!(worst < 1e-3, "tracking error {worst} rad");
    assert_close("final pose", &run.samples.last().unwrap().q, &qf, 1e-3);
}

#[test]
fn a_payload_error_in_the_model_shows_in_the_tracking() {
    let mut robot = puma();
    robot.payload = Some(Payload::point(5.0, [0.0, 0.0, 0.2]));
    let model = Model::new(robot).unwrap();
    let qf = [0.8, 0.2, -2.5, 0.6, 1.2, -0.4];
    let reference = Reference::follow(jtraj(&QN, &qf, &linspace(1.0, 101))).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::ComputedTorque);
    let exact = worst_tracking(&simulate(&model, &spec, reference.clone()).unwrap());
    spec.model_payload_error = 0.2;
    let wrong = worst_tracking(&simulate(&model, &spec, reference).unwrap());
    assert!(
        wrong > 10.0 * exact && wrong > 1e-4,
        "exact {exact}, 20 % error {wrong}"
    );
}

#[test]
fn pd_with_gravity_compensation_settles_to_the_hold_pose() {
    // Viscous friction kept; Coulomb friction would leave PD (no integral action) a dead band of
    // Tc / Kp, about 0.08 rad at the Puma's base joint.
    let mut robot = puma();
    for l in &mut robot.links {
        l.coulomb = [0.0, 0.0];
    }
    let model = Model::new(robot).unwrap();
    let start = [0.2, 0.6, -2.9, 0.3, 0.5, 0.2];
    let mut spec = SimSpec::new(&model, &start);
    spec.duration_s = 4.0;
    spec.controller = Controller::with_default_gains(&model, &start, ControllerKind::Pd);
    assert!(spec.controller.gravity_compensation);
    let run = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    assert!(run.stop.is_none(), "{:?}", run.stop);
    let last = run.samples.last().unwrap();
    assert_close("settled pose", &last.q, &QN, 1e-3);
    assert!(
        last.qd.iter().all(|v| v.abs() < 1e-3),
        "still moving: {:?}",
        last.qd
    );
    // Without gravity compensation PD leaves a steady-state sag.
    spec.controller.gravity_compensation = false;
    let sag = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    assert!(max_abs_diff(&sag.samples.last().unwrap().q, &QN) > 1e-2);
}

#[test]
fn torque_limits_saturate_the_command_and_say_so() {
    let mut robot = puma();
    robot.links[1].tau_max = Some(20.0);
    let model = Model::new(robot).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.duration_s = 0.5;
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::Pd);
    let run = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    assert!(run.stop.is_none());
    assert!(
        run.samples.iter().any(|s| s.saturated[1]),
        "joint 2 never saturated"
    );
    assert!(run.samples.iter().all(|s| s.tau[1].abs() <= 20.0));
    assert!(run.samples.iter().all(|s| !s.saturated[0]));
    // Holding the pose needs about 37 N·m at joint 2 (gravity): 20 N·m lets it sag.
    assert!((run.samples.last().unwrap().q[1] - QN[1]).abs() > 1e-2);
}

#[test]
fn a_zero_torque_limit_stops_the_simulation_naming_the_joint() {
    let mut robot = puma();
    robot.links[2].tau_max = Some(0.0);
    let model = Model::new(robot).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::Pd);
    let run = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    let stop = run.stop.expect("a stop");
    assert_eq!((stop.t_s, stop.joint), (0.0, Some(2)));
    assert!(stop.to_string().contains("joint 3"), "{stop}");
    assert_eq!(run.samples.len(), 1);
}

#[test]
fn a_step_too_large_for_the_gains_stops_with_the_time_and_joint() {
    let model = Model::new(puma()).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.dt_s = 0.02;
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::Pd);
    spec.controller.kp = vec![1e6; 6];
    spec.controller.kd = vec![1e4; 6];
    let start = [0.1, 0.9, -3.0, 0.1, 0.9, 0.1];
    spec.q0 = start.to_vec();
    let run = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    let stop = run.stop.expect("the simulation diverges");
    assert!(
        stop.t_s > 0.0 && stop.t_s < 1.0 && stop.joint.is_some(),
        "{stop:?}"
    );
    assert!(stop.to_string().contains("diverged"), "{stop}");
    // Every sample kept is finite: nothing to poison a plot.
    for s in &run.samples {
        assert!(s.q.iter().chain(&s.qd).chain(&s.tau).all(|v| v.is_finite()));
        assert!(s.energy_j.is_finite());
    }
}

#[test]
fn bad_settings_are_refused_field_by_field() {
    let model = Model::new(puma()).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.dt_s = f64::NAN;
    spec.controller = Controller::with_default_gains(&model, &QN, ControllerKind::Pd);
    spec.controller.kp[3] = -1.0;
    spec.controller.kd.pop();
    spec.q0[1] = f64::INFINITY;
    let err = simulate(&model, &spec, Reference::hold(&QN)).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    assert_eq!(
        paths,
        ["q0[1]", "dt", "controller.kp[3]", "controller.kd"],
        "{err}"
    );
}

#[test]
fn adaptive_and_rk4_agree_under_friction() {
    let model = Model::new(puma()).unwrap();
    let mut spec = SimSpec::new(&model, &QN);
    spec.qd0 = vec![1.0, -0.5, 0.5, 2.0, -1.0, 1.0];
    let rk4 = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    spec.integrator = Integrator::Adaptive;
    spec.rtol = 1e-9;
    spec.atol = 1e-10;
    let adaptive = simulate(&model, &spec, Reference::hold(&QN)).unwrap();
    assert!(adaptive.steps_accepted > 0);
    assert_eq!(rk4.samples.len(), adaptive.samples.len());
    for (a, b) in rk4.samples.iter().zip(&adaptive.samples) {
        assert!(max_abs_diff(&a.q, &b.q) < 1e-6, "at {}", a.t);
    }
    // Friction takes energy out.
    assert!(rk4.samples.last().unwrap().energy_j < rk4.samples[0].energy_j);
}

#[test]
fn a_payload_adds_to_the_torques_and_travels_with_the_design() {
    let bare = Model::new(puma()).unwrap();
    let mut robot = puma();
    robot.payload = Some(Payload {
        mass: 3.0,
        com: [0.01, 0.0, 0.05],
        inertia: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.001], [0.0, 0.001, 0.03]],
    });
    robot.links[0].tau_max = Some(97.6);
    let loaded = Model::new(robot.clone()).unwrap();
    let (mut g0, mut g1) = ([0.0; 6], [0.0; 6]);
    let q = [0.0, 0.3, -2.0, 0.0, 0.4, 0.0];
    linklab_kin::dynamics::gravload(&bare, &mut linklab_kin::Data::new(&bare), &q, &mut g0);
    linklab_kin::dynamics::gravload(&loaded, &mut linklab_kin::Data::new(&loaded), &q, &mut g1);
    assert!((g1[1] - g0[1]).abs() > 1.0, "{g0:?} vs {g1:?}");
    // The design file and the share link both keep it, bit for bit.
    let back = codec::parse_robot(&codec::robot_to_json(&robot)).unwrap();
    assert_eq!(back, robot);
    let fragment = share::encode(&robot, None);
    assert!(fragment.starts_with(share::TAG_TOOL_LOAD));
    assert_eq!(share::decode(&fragment).unwrap().robot, robot);
    // Bad values are refused with their paths.
    let mut bad = robot.clone();
    bad.payload.as_mut().unwrap().mass = -1.0;
    bad.links[2].tau_max = Some(f64::NAN);
    let err = Model::new(bad).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    assert_eq!(paths, ["links[2].tau_max", "payload.mass"], "{err}");
}

#[test]
fn a_request_resolves_to_the_designs_trajectory_and_defaults() {
    let robot = common::puma_with_trajectory();
    let request =
        SimRequest::parse(r#"{"controller":{"kind":"computed_torque"},"dt":0.002}"#).unwrap();
    let (model, spec, _reference) = request.resolve(&robot).unwrap();
    assert_eq!(spec.controller.kind, ControllerKind::ComputedTorque);
    assert_eq!(spec.controller.kp.len(), model.dof());
    assert_eq!(spec.dt_s, 0.002);
    let err = SimRequest::parse(r#"{"controler":{}}"#).unwrap_err();
    assert!(err.to_string().contains("controler"), "{err}");
}

#[test]
fn an_arm_with_a_joint_that_moves_no_inertia_stops_at_once_naming_it() {
    // The Toolbox's UR5 has no inertia about its last joint's axis and no motor inertia.
    let model = Model::new(presets::robot("ur5").unwrap()).unwrap();
    let q0 = model.robot().q_home();
    let run = simulate(&model, &SimSpec::new(&model, &q0), Reference::hold(&q0)).unwrap();
    let stop = run.stop.expect("a stop");
    assert_eq!((stop.t_s, stop.joint), (0.0, Some(5)));
    assert!(stop.to_string().contains("joint 6"), "{stop}");
}
