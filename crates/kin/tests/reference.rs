//! Every algorithm against the Robotics Toolbox for Python reference cases
//! (tests/fixtures/rtb-cases.json), to 1e-9 relative to each value's scale.
//! Runs natively and in headless Chromium (wasm-bindgen-test).

mod common;

use common::*;
use linklab_kin::dynamics::{self, rne, RneTerms};
use linklab_kin::jacobian::Axes;
use linklab_kin::pose::matrix_rows;
use linklab_kin::{fk, jacobian, trajectory, Data};
use nalgebra::{DMatrix, Vector3};

#[cfg(target_family = "wasm")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

macro_rules! reference_test {
    ($name:ident, $body:block) => {
        #[cfg_attr(not(target_family = "wasm"), test)]
        #[cfg_attr(target_family = "wasm", wasm_bindgen_test::wasm_bindgen_test)]
        fn $name() $body
    };
}

reference_test!(forward_kinematics_and_link_frames, {
    for (model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        for (k, case) in rb["fk_cases"].as_array().unwrap().iter().enumerate() {
            let q = vec_of(&case["q"]);
            let (frames, t) = fk::all_frames(&model, &q);
            assert_close(
                &format!("{name} case {k} T"),
                &pose_rows(&t),
                &flatten(&mat_of(&case["T"])),
                TOL,
            );
            assert_close(
                &format!("{name} case {k} T (end_effector)"),
                &pose_rows(&fk::end_effector(&model, &q)),
                &flatten(&mat_of(&case["T"])),
                TOL,
            );
            let want_frames = case["link_frames"].as_array().unwrap();
            assert_eq!(frames.len(), want_frames.len(), "{name}: frame count");
            for (i, (got, want)) in frames.iter().zip(want_frames).enumerate() {
                assert_close(
                    &format!("{name} case {k} frame {i}"),
                    &pose_rows(got),
                    &flatten(&mat_of(want)),
                    TOL,
                );
            }
        }
    }
});

reference_test!(jacobians_and_manipulability, {
    for (model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        let mut data = Data::new(&model);
        for (k, case) in rb["fk_cases"].as_array().unwrap().iter().enumerate() {
            let q = vec_of(&case["q"]);
            let t = jacobian::jacob0(&model, &mut data, &q);
            let j0 = &data.jacob0;
            let want0 = mat_of(&case["jacob0"]);
            let got0 = matrix_rows(j0).concat();
            assert_close(
                &format!("{name} case {k} jacob0"),
                &got0,
                &flatten(&want0),
                TOL,
            );
            let mut je = j0.clone();
            jacobian::world_to_tool_axes(&t, &mut je);
            let gote = matrix_rows(&je).concat();
            assert_close(
                &format!("{name} case {k} jacobe"),
                &gote,
                &flatten(&mat_of(&case["jacobe"])),
                TOL,
            );
            for (axes, key) in [
                (Axes::All, "yoshikawa_all"),
                (Axes::Trans, "yoshikawa_trans"),
                (Axes::Rot, "yoshikawa_rot"),
            ] {
                let m = jacobian::manipulability(j0, axes);
                assert_close(
                    &format!("{name} case {k} manipulability {key}"),
                    &[m],
                    &[f(&case["manipulability"][key])],
                    TOL,
                );
            }
        }
    }
});

reference_test!(dynamics_rne_inertia_gravity_coriolis_friction, {
    for (model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        let n = model.dof();
        let mut data = Data::new(&model);
        let mut tau = vec![0.0; n];
        let mut m = DMatrix::zeros(n, n);
        for (k, case) in rb["dyn_cases"].as_array().unwrap().iter().enumerate() {
            let (q, qd, qdd) = (
                vec_of(&case["q"]),
                vec_of(&case["qd"]),
                vec_of(&case["qdd"]),
            );
            let label = |what: &str| format!("{name} dyn case {k} {what}");
            let zero_g = RneTerms {
                gravity: Vector3::zeros(),
                friction: true,
            };
            for (terms, key) in [
                (RneTerms::full(&model), "tau"),
                (RneTerms::rigid(model.gravity()), "tau_nofriction"),
                (zero_g, "tau_zero_gravity"),
            ] {
                rne(&model, &mut data, &q, &qd, &qdd, terms, &mut tau);
                assert_close(&label(key), &tau, &vec_of(&case[key]), TOL);
            }
            dynamics::friction(&model, &qd, &mut tau);
            assert_close(&label("friction"), &tau, &vec_of(&case["friction"]), TOL);
            dynamics::gravload(&model, &mut data, &q, &mut tau);
            assert_close(&label("gravload"), &tau, &vec_of(&case["gravload"]), TOL);
            dynamics::coriolis(&model, &mut data, &q, &qd, &mut tau);
            assert_close(
                &label("coriolis_vec"),
                &tau,
                &vec_of(&case["coriolis_vec"]),
                TOL,
            );
            dynamics::inertia_matrix(&model, &mut data, &q, &mut m);
            let got = matrix_rows(&m).concat();
            assert_close(&label("M"), &got, &flatten(&mat_of(&case["M"])), TOL);
        }
    }
});

reference_test!(jtraj_quintic_with_time_vector, {
    for (_model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        let jt = &rb["jtraj"];
        let call = &jt["time_call"];
        let t = vec_of(&call["t"]);
        let traj = trajectory::jtraj(&vec_of(&jt["q0"]), &vec_of(&jt["qf"]), &t);
        for (field, got) in [("q", &traj.q), ("qd", &traj.qd), ("qdd", &traj.qdd)] {
            assert_close(
                &format!("{name} jtraj {field}"),
                &flatten(got),
                &flatten(&mat_of(&call[field])),
                TOL,
            );
        }
    }
});

reference_test!(ctraj_straight_line_poses, {
    for (_model, rb) in reference_models() {
        let name = rb["name"].as_str().unwrap();
        let ct = &rb["ctraj"];
        let t0 = linklab_kin::pose::pose_from_rows(&to4(&ct["T0"]));
        let t1 = linklab_kin::pose::pose_from_rows(&to4(&ct["T1"]));
        let steps = ct["steps"].as_u64().unwrap() as usize;
        let t: Vec<f64> = (0..steps).map(|k| k as f64).collect();
        let (poses, s) = trajectory::ctraj_poses(&t0, &t1, &t);
        assert_close(&format!("{name} ctraj s"), &s, &vec_of(&ct["s"]), TOL);
        for (k, (got, want)) in poses.iter().zip(ct["T"].as_array().unwrap()).enumerate() {
            assert_close(
                &format!("{name} ctraj T[{k}]"),
                &pose_rows(got),
                &flatten(&mat_of(want)),
                TOL,
            );
        }
    }
});
