use serde_json::{json, Value};

use super::op::Op;
use super::ops::{urdf_import, Api};
use super::request::UrdfImportRequest;
use crate::{fk, pose::pose_to_rows, presets};

fn api(key: &str) -> Api {
    Api::new(crate::model::Model::new(presets::robot(key).unwrap()).unwrap())
}

/// The one issue of a refused request, as `(path, message)`.
fn refused(api: &mut Api, op: Op, request: Value) -> (String, String) {
    let e = api.call(op, request).expect_err("refused");
    assert_eq!(e.issues.len(), 1, "{e}");
    (e.issues[0].path.clone(), e.issues[0].message.clone())
}

#[test]
fn every_operation_has_a_name_and_the_fields_its_type_reads() {
    let mut a = api("puma560");
    for op in Op::ALL {
        assert_eq!(Op::parse(op.name()), Some(op));
        // serde names the fields it knows when it meets one it does not.
        let (path, message) = refused(&mut a, op, json!({ "zzz": 1 }));
        assert_eq!(path, "zzz", "{op:?}");
        let listed: Vec<String> = message
            .split('`')
            .skip(3)
            .step_by(2)
            .map(str::to_string)
            .collect();
        let mut fields: Vec<&str> = op.fields().to_vec();
        let mut listed: Vec<&str> = listed.iter().map(String::as_str).collect();
        fields.sort_unstable();
        listed.sort_unstable();
        assert_eq!(listed, fields, "{op:?}: {message}");
        assert!(message.starts_with("unknown field `zzz`"), "{message}");
    }
    assert_eq!(Op::parse("fkk"), None);
}

#[test]
fn a_bad_field_is_named_by_its_path() {
    let mut a = api("puma560");
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let cases = [
        (Op::Fk, json!({}), "", "missing field `q`"),
        (
            Op::Fk,
            json!({ "q": [0, 1] }),
            "q",
            "has 2 values; the robot has 6 joints",
        ),
        (
            Op::Fk,
            json!({ "q": [0, 1, null, 0, 0, 0] }),
            "q[2]",
            "not a finite number",
        ),
        (
            Op::Fk,
            json!({ "q": [0, 1, "x", 0, 0, 0] }),
            "q[2]",
            "expected f64, found \"x\"",
        ),
        (
            Op::Rne,
            json!({ "q": q, "qd": q, "qdd": [0] }),
            "qdd",
            "has 1 values; the robot has 6 joints",
        ),
        (
            Op::Ik,
            json!({ "T": [[1, 0, 0, 0]] }),
            "T",
            "invalid length 1, expected an array of length 4",
        ),
        (
            Op::Ik,
            json!({ "T": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] }),
            "T",
            "not a rigid transform (a proper rotation block, last row 0 0 0 1)",
        ),
        (
            Op::Ik,
            json!({ "T": pose_to_rows(&crate::pose::Pose::identity()), "mask": [1, 1, 1, 0, 0, 2] }),
            "mask",
            "[5] must be true/false or 1/0",
        ),
        (
            Op::Jtraj,
            json!({ "q0": q, "qf": q, "t": [1, 0] }),
            "t",
            "must be non-negative and non-decreasing (seconds)",
        ),
        (
            Op::Plan,
            json!({}),
            "",
            "the design has no \"trajectory\" to plan",
        ),
        (
            Op::Simulate,
            json!({ "controller": { "kp": "high" } }),
            "controller.kp",
            "expected a sequence, found \"high\"",
        ),
        (
            Op::Convert,
            json!({ "to": "mdh" }),
            "to",
            "unknown variant `mdh`, expected `dh` or `general`",
        ),
    ];
    for (op, request, path, message) in cases {
        let got = refused(&mut a, op, request.clone());
        assert_eq!(
            got,
            (path.to_string(), message.to_string()),
            "{op:?} {request}"
        );
    }
    assert_eq!(
        refused(&mut a, Op::Fk, json!([0, 1])),
        ("".into(), "a request must be a JSON object".into())
    );
}

#[test]
fn answers_are_the_algorithms_answers() {
    let mut a = api("ur5");
    let q = vec![0.1, -0.7, 1.1, 0.3, -0.4, 0.9];
    let model = a.model().clone();
    let reply = a.call(Op::Fk, json!({ "q": q })).unwrap().to_value();
    let t = pose_to_rows(&fk::end_effector(&model, &q));
    assert_eq!(reply["T"], json!(t));
    assert_eq!(reply["frames"].as_array().unwrap().len(), 7);
    // FK(IK(T)) = T, with the status as a key beside its words.
    let ik = a.call(Op::Ik, json!({ "T": t })).unwrap().to_value();
    assert_eq!(ik["status"], "converged");
    assert_eq!(ik["message"], crate::ik::IkStatus::Converged.message());
    assert!(ik["err_pos"].as_f64().unwrap() < 1e-6);
    let q_ik: Vec<f64> = serde_json::from_value(ik["q"].clone()).unwrap();
    let back = pose_to_rows(&fk::end_effector(&model, &q_ik));
    for (r, row) in back.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            assert!((x - t[r][c]).abs() < 1e-6);
        }
    }
    // M from the inertia matrix against RNE: τ(q, 0, e_k) without gravity or friction.
    let m = a.call(Op::Inertia, json!({ "q": q })).unwrap().to_value();
    let mut e1 = vec![0.0; 6];
    e1[1] = 1.0;
    let tau = a
        .call(
            Op::Rne,
            json!({ "q": q, "qd": vec![0.0; 6], "qdd": e1, "gravity": [0, 0, 0] }),
        )
        .unwrap()
        .to_value();
    for r in 0..6 {
        let (m_r1, tau_r) = (
            m["M"][r][1].as_f64().unwrap(),
            tau["tau"][r].as_f64().unwrap(),
        );
        // The design's friction is viscous and Coulomb: zero at rest.
        assert!((m_r1 - tau_r).abs() < 1e-9, "row {r}: {m_r1} vs {tau_r}");
    }
}

#[test]
fn plans_programs_and_conversions_answer_with_keys_and_lines() {
    let mut robot = presets::robot("puma560").unwrap();
    robot.program = Some("MoveJ 0.2 0.3 0.4 0.1 0.5 0.1\nWait 0.5\n".into());
    let mut a = Api::new(crate::model::Model::new(robot).unwrap());
    let run = a.call(Op::Program, json!({})).unwrap().to_value();
    let waypoints = run["waypoints"].as_array().unwrap();
    assert_eq!(waypoints.len(), 3, "{run}");
    assert_eq!(waypoints[0]["line"], Value::Null);
    assert_eq!(waypoints[1]["line"], 1);
    assert!(
        waypoints.iter().all(|w| w["status"] == "converged"),
        "{run}"
    );
    assert!(!run["samples"].as_array().unwrap().is_empty());
    let (path, message) = refused(&mut a, Op::Program, json!({ "program": "fly home" }));
    assert_eq!(path, "program");
    assert!(message.starts_with("line 1, column 1:"), "{message}");
    let general = a
        .call(Op::Convert, json!({ "to": "general" }))
        .unwrap()
        .to_value();
    assert_eq!(general["design"]["convention"], "general");
    let urdf = a.call(Op::UrdfExport, json!({})).unwrap().to_value();
    let back = urdf_import(&UrdfImportRequest {
        urdf: urdf["text"].as_str().unwrap().into(),
        tip: None,
    })
    .unwrap();
    assert_eq!(back.chain.first().map(String::as_str), Some("world"));
    let (path, _) = {
        let e = urdf_import(&UrdfImportRequest {
            urdf: "<robot".into(),
            tip: None,
        })
        .unwrap_err();
        (e.issues[0].path.clone(), e)
    };
    assert_eq!(path, "urdf");
}
