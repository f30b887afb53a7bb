//! The `linklab` command end to end: JSON lines in and out, a bad line answered with an error
//! while the rest go on, a bad robot file refused with every message, share round trip, bench.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn linklab(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_linklab"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("linklab runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

/// A fresh folder under the system's temporary one, removed when dropped (also when the test
/// fails).
struct TempDir(std::path::PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("linklab-cli-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl std::ops::Deref for TempDir {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

fn lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is JSON"))
        .collect()
}

#[test]
fn fk_lines_in_order_and_a_bad_line_does_not_stop_the_rest() {
    let out = linklab(
        &["fk", "--robot", "preset:planar3"],
        "{\"q\":[0,0,0]}\nnot json\n{\"q\":[1]}\n{\"q\":[1.5707963267948966,0,0]}\n",
    );
    assert!(out.status.success());
    let l = lines(&out);
    assert_eq!(l.len(), 4);
    assert!(
        (l[0]["T"][0][3].as_f64().unwrap() - 3.0).abs() < 1e-12,
        "planar 3R reach is 3 m: {}",
        l[0]
    );
    assert_eq!(l[0]["frames"].as_array().unwrap().len(), 4);
    // A bad line gets the issues' shape: the field's path and what is wrong with it.
    let issue = |k: usize| {
        (
            l[k]["issues"][0]["path"].clone(),
            l[k]["issues"][0]["message"].clone(),
        )
    };
    assert_eq!(issue(1).0, "");
    assert!(
        issue(1).1.as_str().unwrap().starts_with("not valid JSON"),
        "{}",
        l[1]
    );
    assert_eq!(
        issue(2),
        ("q".into(), "has 1 values; the robot has 3 joints".into())
    );
    assert!((l[3]["T"][1][3].as_f64().unwrap() - 3.0).abs() < 1e-12);
}

#[test]
fn ik_reports_status_and_errors() {
    let t = "[[1,0,0,2.5],[0,1,0,0.5],[0,0,1,0],[0,0,0,1]]";
    let far = "[[1,0,0,9],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
    let input =
        format!("{{\"T\":{t},\"mask\":[1,1,0,0,0,0]}}\n{{\"T\":{far},\"mask\":[1,1,0,0,0,0]}}\n");
    let l = lines(&linklab(&["ik", "--robot", "preset:planar3"], &input));
    assert!(
        matches!(
            l[0]["status"].as_str().unwrap(),
            "converged" | "near_singular"
        ),
        "{}",
        l[0]
    );
    assert!(l[0]["err_pos"].as_f64().unwrap() < 1e-6);
    assert!(l[0]["err_rot"].as_f64().unwrap() < 1e-6);
    assert_eq!(l[1]["status"], "unreachable");
    assert_eq!(
        l[1]["message"],
        "the target is out of reach: the closest pose found"
    );
    assert!(l[1]["err_pos"].as_f64().unwrap() > 5.0);
}

#[test]
fn dynamics_ops_agree_with_each_other() {
    let q = "[0.1,0.2,0.3,0.4,0.5,0.6]";
    let qd = "[0.5,-0.4,0.3,-0.2,0.1,0.2]";
    let rne = lines(&linklab(
        &["rne", "--robot", "preset:puma560"],
        &format!("{{\"q\":{q},\"qd\":{qd},\"qdd\":[0,0,0,0,0,0]}}\n"),
    ));
    let tau: Vec<f64> = rne[0]["tau"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let fd = lines(&linklab(
        &["fdyn", "--robot", "preset:puma560"],
        &format!("{{\"q\":{q},\"qd\":{qd},\"tau\":{tau:?}}}\n"),
    ));
    for v in fd[0]["qdd"].as_array().unwrap() {
        assert!(
            v.as_f64().unwrap().abs() < 1e-8,
            "τ for q̈ = 0 must give q̈ = 0 back: {}",
            fd[0]
        );
    }
    let m = lines(&linklab(
        &["inertia", "--robot", "preset:puma560"],
        &format!("{{\"q\":{q}}}\n"),
    ));
    assert_eq!(m[0]["M"].as_array().unwrap().len(), 6);
    let jt = lines(&linklab(
        &["jtraj", "--robot", "preset:puma560"],
        &format!("{{\"q0\":{q},\"qf\":{qd},\"t\":[0,0.5,1]}}\n"),
    ));
    assert_eq!(jt[0]["q"].as_array().unwrap().len(), 3);
}

#[test]
fn a_bad_robot_file_exits_non_zero_with_every_message() {
    let dir = TempDir::new("test");
    let file = dir.join("bad.json");
    std::fs::write(
        &file,
        r#"{"format":"linklab.robot","version":1,"links":[{"a":"x","mass":-1},{"qlim":[2,1]}]}"#,
    )
    .unwrap();
    let out = linklab(&["fk", "--robot", file.to_str().unwrap()], "");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("links[0].a: expected a number"), "{err}");
    assert!(err.contains("links[0].mass: must not be negative"), "{err}");
    assert!(
        err.contains("links[1].qlim: lower limit 2 is above upper limit 1"),
        "{err}"
    );
    let out = linklab(&["fk", "--robot", "preset:nope"], "");
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown preset"));
}

#[test]
fn share_encode_decode_round_trip() {
    let design = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../kin/presets/stanford.json"
    ))
    .unwrap();
    let enc = linklab(&["share", "encode"], &design);
    assert!(enc.status.success());
    let fragment = String::from_utf8(enc.stdout).unwrap();
    assert!(fragment.starts_with("1."));
    let dec = linklab(
        &["share", "decode"],
        &format!("http://127.0.0.1:8080/#d={fragment}"),
    );
    assert!(dec.status.success());
    let a = linklab_kin::codec::parse_robot(&design).unwrap();
    let b = linklab_kin::codec::parse_robot(&String::from_utf8(dec.stdout).unwrap()).unwrap();
    assert_eq!(a, b);
    let bad = linklab(&["share", "decode"], "1.AAAA");
    assert!(!bad.status.success());
}

#[test]
fn bench_json_has_every_operation() {
    let out = linklab(&["bench", "--robot", "preset:planar3", "--json"], "");
    assert!(out.status.success());
    let l = lines(&out);
    let ops: Vec<&str> = l.iter().map(|v| v["op"].as_str().unwrap()).collect();
    assert_eq!(
        ops,
        [
            "fk",
            "fk_jacobian",
            "rne",
            "inertia",
            "plan_cartesian",
            "simulate",
            "ik"
        ]
    );
    for v in &l {
        assert!(v["ns_median"].as_f64().unwrap() > 0.0 && v["ns_min"].as_f64().unwrap() > 0.0);
    }
    // The planar arm cannot follow a line that turns the tool out of its plane: it says so.
    assert_eq!(l[4]["samples"], 1000);
    assert_eq!(l[4]["computed"], false);
    assert_eq!(l[5]["samples"], 1001);
    assert!(l[5]["x_realtime"].as_f64().unwrap() > 1.0);
    let ik = &l[6];
    assert!(ik["success_rate"].as_f64().unwrap() >= 0.0 && ik["ns_mean"].as_f64().unwrap() > 0.0);
}

#[test]
fn bench_says_why_the_simulation_could_not_run() {
    // The last joint of this planar arm moves nothing: no mass, no inertia, no motor.
    let mut design: Value =
        serde_json::from_str(include_str!("../../kin/presets/planar3.json")).unwrap();
    let last = &mut design["links"][2];
    last["mass"] = 0.0.into();
    last["inertia"] = serde_json::json!([[0, 0, 0], [0, 0, 0], [0, 0, 0]]);
    last["motor_inertia"] = 0.0.into();
    let dir = TempDir::new("bench");
    let path = dir.join("planar3-massless-tip.json");
    std::fs::write(&path, design.to_string()).unwrap();
    let out = linklab(&["bench", "--robot", path.to_str().unwrap(), "--json"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = lines(&out);
    let sim = l.iter().find(|v| v["op"] == "simulate").unwrap();
    assert_eq!(sim["samples"], 0);
    let stopped = sim["stopped"].as_str().unwrap();
    assert!(
        stopped.starts_with("stopped at t = 0 s: the inertia matrix is singular")
            && stopped.contains("joint 3 (L3) has 0 kg·m² of inertia"),
        "{stopped}"
    );
}

/// The Puma 560 design file with a 3-way-point trajectory: a joint start, then two poses on a
/// Cartesian line, and a fourth point out of reach.
fn puma_with_trajectory(dir: &std::path::Path) -> std::path::PathBuf {
    let mut design: Value =
        serde_json::from_str(include_str!("../../kin/presets/puma560.json")).unwrap();
    design["trajectory"] = serde_json::json!({
        "rate_hz": 50,
        "waypoints": [
            { "t": 0, "q": [0, 0.8, -0.8, 0, 0.8, 0], "interp": "joint_quintic" },
            { "t": 1, "xyz": [0.45, 0.15, 0.3], "rpy": [0, std::f64::consts::FRAC_PI_2, 0], "interp": "joint_quintic" },
            { "t": 2, "xyz": [0.45, -0.15, 0.3], "rpy": [0, std::f64::consts::FRAC_PI_2, 0], "interp": "cartesian_line" },
            { "t": 3, "xyz": [3, 0, 0], "rpy": [0, 0, 0], "interp": "joint_trapezoidal" }
        ]
    });
    let path = dir.join("puma-trajectory.json");
    std::fs::write(&path, design.to_string()).unwrap();
    path
}

#[test]
fn plan_writes_samples_then_way_points_and_the_csv_holds_the_same_numbers() {
    let dir = TempDir::new("plan");
    let file = puma_with_trajectory(&dir);
    let file = file.to_str().unwrap();
    let out = linklab(&["plan", "--robot", file], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = lines(&out);
    let (samples, waypoints): (Vec<&Value>, Vec<&Value>) =
        l.iter().partition(|v| v.get("t").is_some());
    // Two computed segments (0–1 s, 1–2 s) at 50 per second; the last one is not computed.
    assert_eq!(samples.len(), 101);
    assert_eq!(samples[100]["t"], 2.0);
    for s in &samples {
        for key in ["q", "qd", "qdd", "tau"] {
            assert_eq!(s[key].as_array().unwrap().len(), 6, "{key}");
        }
    }
    let status: Vec<&str> = waypoints
        .iter()
        .map(|w| w["status"].as_str().unwrap())
        .collect();
    assert_eq!(
        status,
        ["converged", "converged", "converged", "unreachable"]
    );
    assert!(waypoints[3]["err_pos"].as_f64().unwrap() > 1.0);
    assert_eq!(waypoints[3]["message"], "unreachable");
    assert_eq!(waypoints[1]["message"], "converged");
    assert_eq!(waypoints[1]["waypoint"], 2);

    let csv = linklab(&["plan", "--robot", file, "--csv"], "");
    assert!(csv.status.success());
    let text = String::from_utf8(csv.stdout).unwrap();
    let mut rows = text.lines();
    assert!(rows
        .next()
        .unwrap()
        .starts_with("t_s,q1,q2,q3,q4,q5,q6,qd1,"));
    let row50: Vec<f64> = rows
        .nth(50)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let q50: Vec<f64> = samples[50]["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(
        &row50[1..7],
        &q50[..],
        "the CSV and the JSON lines give the same numbers"
    );
    assert_eq!(text.lines().count(), 102);

    let none = linklab(&["plan", "--robot", "preset:puma560"], "");
    assert!(!none.status.success());
    assert!(String::from_utf8_lossy(&none.stderr).contains("no \"trajectory\""));
}

#[test]
fn simulate_tracks_the_designs_trajectory_and_reports_a_divergence() {
    let dir = TempDir::new("sim");
    let file = puma_with_trajectory(&dir);
    let file = file.to_str().unwrap();
    let request = r#"{"duration":2,"dt":0.002,"controller":{"kind":"computed_torque"}}"#;
    let out = linklab(&["simulate", "--robot", file], request);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = lines(&out);
    assert_eq!(l.len(), 1001);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with(r#"{"t":0.0,"q":["#), "{}", &text[..80]);
    let plan = lines(&linklab(&["plan", "--robot", file], ""));
    // Computed torque follows the planned motion: at 1 s (a way-point) within a milliradian.
    let (sim_1s, plan_1s) = (&l[500], &plan[50]);
    assert_eq!(
        (sim_1s["t"].as_f64(), plan_1s["t"].as_f64()),
        (Some(1.0), Some(1.0))
    );
    for j in 0..6 {
        let d = sim_1s["q"][j].as_f64().unwrap() - plan_1s["q"][j].as_f64().unwrap();
        assert!(d.abs() < 1e-3, "joint {j}: {d}");
        assert_eq!(sim_1s["saturated"][j], false);
    }
    // Gains far too high for the step: it stops, names the time and the joint, exits non-zero.
    let wild = r#"{"dt":0.02,"q0":[0.1,0.9,-3,0.1,0.9,0.1],"controller":{"kind":"pd","kp":[1e6,1e6,1e6,1e6,1e6,1e6],"kd":[1e4,1e4,1e4,1e4,1e4,1e4]}}"#;
    let out = linklab(&["simulate", "--robot", "preset:puma560"], wild);
    assert!(!out.status.success());
    let l = lines(&out);
    let stop = &l.last().unwrap()["stopped"];
    assert!(
        stop["t"].as_f64().unwrap() > 0.0 && stop["joint"].as_u64().is_some(),
        "{stop}"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("stopped at t =") && err.contains("diverged"),
        "{err}"
    );
    // A bad field is named.
    let out = linklab(
        &["simulate", "--robot", "preset:puma560"],
        r#"{"controller":{"kind":"pid"}}"#,
    );
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("pid"));
}

#[test]
fn program_plans_a_robot_program_and_names_the_line_of_an_error() {
    let dir = TempDir::new("program");
    let design = puma_with_trajectory(&dir);
    let design = design.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let good = write(
        "good.prog",
        "# from home\nMoveJ 0 0.8 -0.8 0 0.8 0\nMoveJ P2\nSpeed 50\nMoveL P3\nWait 200ms\nHome\n",
    );
    let out = linklab(&["program", "--robot", design, &good], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = lines(&out);
    let (samples, waypoints): (Vec<&Value>, Vec<&Value>) =
        l.iter().partition(|v| v.get("t").is_some());
    let t: Vec<f64> = samples.iter().map(|s| s["t"].as_f64().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[1] > w[0]), "times increase");
    let program_lines: Vec<Value> = waypoints.iter().map(|w| w["line"].clone()).collect();
    assert_eq!(
        program_lines,
        [
            Value::Null,
            2.into(),
            3.into(),
            5.into(),
            6.into(),
            7.into()
        ]
    );
    assert!(
        waypoints.iter().all(|w| w["status"] == "converged"),
        "{waypoints:?}"
    );
    let last_q = samples.last().unwrap()["q"].clone();
    let home: Vec<Value> =
        serde_json::from_str::<Value>(include_str!("../../kin/presets/puma560.json")).unwrap()
            ["links"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["home"].clone())
            .collect();
    for (q, h) in last_q.as_array().unwrap().iter().zip(&home) {
        assert!(
            (q.as_f64().unwrap() - h.as_f64().unwrap()).abs() < 1e-12,
            "Home is the design's home"
        );
    }
    // From --q0 the first move starts there.
    let from = linklab(
        &[
            "program",
            "--robot",
            design,
            &good,
            "--q0",
            "[0.1,0.8,-0.8,0,0.8,0]",
        ],
        "",
    );
    assert!(from.status.success());
    assert_eq!(lines(&from)[0]["q"][0], 0.1);

    let bad = write("bad.prog", "Home\nMoveJ 0 0 0\n");
    let out = linklab(&["program", "--robot", design, &bad], "");
    assert!(!out.status.success());
    assert!(out.stdout.is_empty(), "no samples");
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        "line 2, column 12: expected joint 4's value: an angle (rad or deg)"
    );

    let far = write("far.prog", "Home\nMoveL 3 0 0.5\n");
    let out = linklab(&["program", "--robot", design, &far], "");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 2: the target cannot be reached"));
    let statuses: Vec<String> = lines(&out)
        .iter()
        .filter_map(|v| v.get("status").map(|s| s.as_str().unwrap().to_string()))
        .collect();
    assert_eq!(statuses.last().map(String::as_str), Some("unreachable"));
}

#[test]
fn export_rtb_writes_a_toolbox_script_of_the_design() {
    let out = linklab(&["export", "rtb", "--robot", "preset:panda"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let script = String::from_utf8(out.stdout).unwrap();
    assert!(script.contains("import roboticstoolbox as rtb"));
    // The Panda is modified DH, seven revolute joints.
    assert_eq!(script.matches("rtb.RevoluteMDH(").count(), 7);
    assert!(script.contains("robot = rtb.DHRobot(\n    links,\n    name=\"Franka Panda\""));
    let missing = linklab(&["export", "rtb"], "");
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("missing --robot"));
    let unknown = linklab(&["export", "matlab", "--robot", "preset:panda"], "");
    assert!(!unknown.status.success());
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("usage: linklab export rtb"));
}

#[test]
fn urdf_export_writes_the_chain_of_the_design() {
    let out = linklab(&["urdf", "export", "--robot", "preset:scara"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let urdf = String::from_utf8(out.stdout).unwrap();
    assert!(urdf.starts_with("<?xml version=\"1.0\"?>"));
    assert!(urdf.trim_end().ends_with("</robot>"));
    // The SCARA: three revolute joints and one prismatic, between base and tool.
    assert_eq!(urdf.matches("type=\"revolute\"").count(), 3);
    assert_eq!(urdf.matches("type=\"prismatic\"").count(), 1);
    assert_eq!(urdf.matches("type=\"fixed\"").count(), 2);
    let bad = linklab(&["urdf", "convert", "x.urdf"], "");
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("usage: linklab urdf export"));
}

#[test]
fn exports_name_what_their_format_leaves_out_on_stderr_and_in_the_file() {
    // The Puma 560 has motor inertia and an asymmetric Coulomb friction: URDF carries neither.
    let out = linklab(&["urdf", "export", "--robot", "preset:puma560"], "");
    assert!(out.status.success());
    let (urdf, stderr) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    );
    let omitted: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("linklab: not carried: "))
        .collect();
    assert!(
        omitted.iter().any(|o| o.contains("motor inertia")),
        "{stderr}"
    );
    assert!(
        omitted.iter().any(|o| o.contains("Coulomb friction")),
        "{stderr}"
    );
    for o in &omitted {
        assert!(
            urdf.contains(&format!("<!-- Not carried by URDF: {o}. -->")),
            "{o}"
        );
    }
    // The UR5 has neither: nothing said.
    let ur5 = linklab(&["urdf", "export", "--robot", "preset:ur5"], "");
    assert!(!String::from_utf8_lossy(&ur5.stderr).contains("not carried"));
    // The Toolbox script carries both, and says nothing of them.
    let rtb = linklab(&["export", "rtb", "--robot", "preset:puma560"], "");
    assert!(rtb.status.success());
    assert!(!String::from_utf8_lossy(&rtb.stderr).contains("not carried"));
}

#[test]
fn urdf_import_reads_back_an_exported_design_with_the_same_fk() {
    let dir = TempDir::new("urdf");
    let urdf = linklab(&["urdf", "export", "--robot", "preset:puma560"], "").stdout;
    let path = dir.join("puma.urdf");
    std::fs::write(&path, urdf).unwrap();
    let out = linklab(&["urdf", "import", path.to_str().unwrap()], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let design = String::from_utf8(out.stdout).unwrap();
    assert!(design.contains("\"convention\": \"general\""));
    let imported = dir.join("puma.json");
    std::fs::write(&imported, &design).unwrap();
    let q = "{\"q\": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}\n";
    let fk = |robot: &str| {
        let out = linklab(&["fk", "--robot", robot], q);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["T"].clone()
    };
    let (a, b) = (fk("preset:puma560"), fk(imported.to_str().unwrap()));
    for r in 0..4 {
        for c in 0..4 {
            let (x, y) = (a[r][c].as_f64().unwrap(), b[r][c].as_f64().unwrap());
            assert!((x - y).abs() < 1e-12, "T[{r}][{c}]: {x} vs {y}");
        }
    }
    // An unknown tip and a broken file are refused, naming them.
    let tip = linklab(
        &["urdf", "import", path.to_str().unwrap(), "--tip", "nose"],
        "",
    );
    assert!(String::from_utf8_lossy(&tip.stderr).contains("no link named \"nose\""));
    std::fs::write(dir.join("bad.urdf"), "<robot name='x'><link name='a'>").unwrap();
    let bad = linklab(
        &["urdf", "import", dir.join("bad.urdf").to_str().unwrap()],
        "",
    );
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a readable URDF"));
}

#[test]
fn convert_to_general_and_back_to_dh_keeps_the_arm() {
    let dir = TempDir::new("convert");
    let general = linklab(&["convert", "general", "--robot", "preset:stanford"], "");
    assert!(
        general.status.success(),
        "{}",
        String::from_utf8_lossy(&general.stderr)
    );
    let g = dir.join("general.json");
    std::fs::write(&g, &general.stdout).unwrap();
    assert!(String::from_utf8_lossy(&general.stdout).contains("\"axis\""));
    let dh = linklab(&["convert", "dh", "--robot", g.to_str().unwrap()], "");
    assert!(
        dh.status.success(),
        "{}",
        String::from_utf8_lossy(&dh.stderr)
    );
    let d = dir.join("dh.json");
    std::fs::write(&d, &dh.stdout).unwrap();
    let q = "{\"q\": [0.1, -0.4, 0.3, 0.4, 0.5, 0.6], \"qd\": [0.1, 0.2, 0.3, 0.1, 0.2, 0.3], \"qdd\": [0, 1, 0, 1, 0, 1]}\n";
    let run = |op: &str, robot: &str| -> Value {
        let request = if op == "fk" {
            "{\"q\": [0.1, -0.4, 0.3, 0.4, 0.5, 0.6]}\n"
        } else {
            q
        };
        serde_json::from_slice(&linklab(&[op, "--robot", robot], request).stdout).unwrap()
    };
    for robot in [g.to_str().unwrap(), d.to_str().unwrap()] {
        let (a, b) = (run("fk", "preset:stanford"), run("fk", robot));
        for r in 0..4 {
            for c in 0..4 {
                let (x, y) = (
                    a["T"][r][c].as_f64().unwrap(),
                    b["T"][r][c].as_f64().unwrap(),
                );
                assert!((x - y).abs() < 1e-12, "{robot}: T[{r}][{c}] {x} vs {y}");
            }
        }
        let (a, b) = (run("rne", "preset:stanford"), run("rne", robot));
        for k in 0..6 {
            let (x, y) = (a["tau"][k].as_f64().unwrap(), b["tau"][k].as_f64().unwrap());
            assert!(
                (x - y).abs() < 1e-10 * x.abs().max(1.0),
                "{robot}: tau[{k}] {x} vs {y}"
            );
        }
    }
    let bad = linklab(&["convert", "matlab", "--robot", "preset:stanford"], "");
    assert!(String::from_utf8_lossy(&bad.stderr).contains("usage: linklab convert dh|general"));
}

/// Every subcommand, as a working invocation (its words after `linklab`).
const EVERY_SUBCOMMAND: &[&[&str]] = &[
    &["fk", "--robot", "preset:puma560"],
    &["jacobian", "--robot", "preset:puma560"],
    &["ik", "--robot", "preset:puma560"],
    &["rne", "--robot", "preset:puma560"],
    &["inertia", "--robot", "preset:puma560"],
    &["gravload", "--robot", "preset:puma560"],
    &["coriolis", "--robot", "preset:puma560"],
    &["fdyn", "--robot", "preset:puma560"],
    &["jtraj", "--robot", "preset:puma560"],
    &["ctraj", "--robot", "preset:puma560"],
    &["plan", "--robot", "preset:puma560", "--csv"],
    &["program", "--robot", "preset:puma560"],
    &["simulate", "--robot", "preset:puma560"],
    &["export", "rtb", "--robot", "preset:puma560"],
    &["urdf", "export", "--robot", "preset:puma560"],
    &["urdf", "import", "x.urdf", "--tip", "tool"],
    &["convert", "general", "--robot", "preset:puma560"],
    &["bench", "--robot", "preset:puma560", "--json"],
    &["share", "encode"],
    &["presets"],
    &["schema"],
    &["--help"],
    &["--version"],
];

#[test]
fn an_unknown_option_or_a_stray_argument_is_a_usage_error_for_every_subcommand() {
    for words in EVERY_SUBCOMMAND {
        for (extra, names) in [
            (&["--cvs"][..], "unknown option --cvs"),
            (&["-q"][..], "unknown option -q"),
            (&["stray1", "stray2"][..], "unexpected argument"),
        ] {
            let mut args: Vec<&str> = words.to_vec();
            args.extend_from_slice(extra);
            let out = linklab(&args, "");
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(stderr.contains(names), "{args:?}: {stderr}");
            assert!(
                stderr.contains("usage: linklab"),
                "{args:?} prints its usage: {stderr}"
            );
            assert!(out.stdout.is_empty(), "{args:?} writes nothing");
        }
    }
    // An option without its value, or a subcommand without its required option.
    for args in [
        &["fk", "--robot"][..],
        &["plan"][..],
        &["urdf", "import"][..],
        &["urdf", "import", "x.urdf", "--tip"][..],
        &["convert", "--robot", "preset:ur5"][..],
        &["export"][..],
        &["share"][..],
        &["nonsense"][..],
        &[][..],
    ] {
        let out = linklab(args, "");
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn version_names_the_package_version() {
    let out = linklab(&["--version"], "");
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8(out.stdout).unwrap().trim(),
        format!(
            "linklab {} (output format {})",
            env!("CARGO_PKG_VERSION"),
            linklab_kin::OUTPUT_FORMAT
        )
    );
}
