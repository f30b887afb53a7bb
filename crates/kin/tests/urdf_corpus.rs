//! Real arms from public URDF files (tests/fixtures/urdf-corpus: the files as published, their
//! sources in SOURCES.md) against Pinocchio's reading of the same files
//! (`scripts/gen_urdf_corpus_refs.py` wrote the `.ref.json` poses and torques):
//!
//! - the import's FK of the tip link and its RNE torques agree with Pinocchio's to 1e-12;
//! - the IK, seeded at the middle of the limits (the TRAC-IK protocol), solves Pinocchio's
//!   targets, never says "converged" (or "near a singularity") where an independent FK of its
//!   answer is off the target, and never for a target three reaches away.
//!
//! The full protocol (1000 targets an arm, with times) is the ignored
//! `corpus_ik_protocol_table`: `cargo test --release -p linklab-kin --test urdf_corpus --
//! --ignored --nocapture`.

use std::path::PathBuf;
use std::time::Instant;

use linklab_kin::dynamics::{rne, RneTerms};
use linklab_kin::ik::{protocol, IkOptions, IkSolver, IkStatus, IkTarget, LevenbergMarquardt};
use linklab_kin::rng::SplitMix64;
use linklab_kin::{fk, urdf, Data, Model, Pose};
use nalgebra::{Matrix4, Rotation3, Vector3};
use serde_json::Value;

/// Agreement with Pinocchio: FK entries (m, or rotation entries) and torques relative to their
/// largest magnitude (at least 1 N·m).
const PIN_TOL: f64 = 1e-12;
/// A far target's distance from the base, in reaches.
const FAR_REACHES: f64 = 3.0;

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf-corpus")
}

fn read_json(name: &str) -> Value {
    let path = corpus_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// One arm of the corpus: its model (friction off: Pinocchio's RNEA has none) and reference.
struct Arm {
    name: String,
    model: Model,
    reference: Value,
}

fn arms() -> Vec<Arm> {
    let corpus = read_json("corpus.json");
    let arms = corpus["arms"].as_array().expect("corpus.json: arms");
    assert!(
        arms.len() >= 12,
        "the corpus holds {} arms; at least 12",
        arms.len()
    );
    arms.iter()
        .map(|a| {
            let name = a["name"].as_str().expect("name").to_string();
            let file = corpus_dir().join(a["urdf"].as_str().expect("urdf"));
            let text = std::fs::read_to_string(&file).expect("the URDF");
            let imported = urdf::import(&text, a["tip"].as_str())
                .unwrap_or_else(|e| panic!("{name}: the import refused the file: {e}"));
            let mut robot = imported.robot;
            for l in &mut robot.links {
                l.viscous = 0.0;
                l.coulomb = [0.0, 0.0];
            }
            robot.gravity = [0.0, 0.0, -9.81];
            let reference = read_json(&format!("{name}.ref.json"));
            let joints = reference["joints"].as_array().expect("joints").len();
            assert_eq!(robot.links.len(), joints, "{name}: joints on the chain");
            assert_eq!(
                a["joints"].as_u64(),
                Some(joints as u64),
                "{name}: corpus.json's count"
            );
            for (l, j) in robot
                .links
                .iter()
                .zip(reference["joints"].as_array().unwrap())
            {
                assert_eq!(
                    l.name,
                    j.as_str().unwrap(),
                    "{name}: the chain's joints in order"
                );
            }
            let model = Model::new(robot).unwrap_or_else(|e| panic!("{name}: {e}"));
            Arm {
                name,
                model,
                reference,
            }
        })
        .collect()
}

/// A homogeneous transform as a pose (Pinocchio's rotation block as it is).
fn pose_of(h: &Matrix4<f64>) -> Pose {
    let r = Rotation3::from_matrix_unchecked(h.fixed_view::<3, 3>(0, 0).into_owned());
    Pose::from_parts(Vector3::new(h[(0, 3)], h[(1, 3)], h[(2, 3)]).into(), r)
}

/// The Pinocchio poses of an arm's reference: `(q, t_root_tip)`.
fn reference_poses(arm: &Arm) -> Vec<(Vec<f64>, Matrix4<f64>)> {
    arm.reference["fk"]
        .as_array()
        .expect("fk")
        .iter()
        .map(|c| {
            (
                numbers(&c["q"]),
                Matrix4::from_row_slice(&numbers(&c["t_root_tip"])),
            )
        })
        .collect()
}

/// The largest FK difference from Pinocchio's poses (m, or rotation entries) and the largest
/// torque difference relative to each case's largest torque (at least 1 N·m).
fn pinocchio_errors(arm: &Arm) -> (f64, f64) {
    let poses = reference_poses(arm);
    assert!(poses.len() >= 50, "{}: {} poses", arm.name, poses.len());
    let mut fk_err = 0.0f64;
    for (q, want) in &poses {
        let got = fk::end_effector(&arm.model, q).to_homogeneous();
        fk_err = fk_err.max((got - want).abs().max());
    }
    let mut data = Data::new(&arm.model);
    let mut tau = vec![0.0; arm.model.dof()];
    let mut tau_err = 0.0f64;
    let cases = arm.reference["rne"].as_array().expect("rne");
    assert!(!cases.is_empty());
    for c in cases {
        let (q, qd, qdd) = (numbers(&c["q"]), numbers(&c["qd"]), numbers(&c["qdd"]));
        let want = numbers(&c["tau"]);
        let terms = RneTerms::rigid(arm.model.gravity());
        rne(&arm.model, &mut data, &q, &qd, &qdd, terms, &mut tau);
        let scale = want.iter().fold(1.0f64, |s, t| s.max(t.abs()));
        for (g, w) in tau.iter().zip(&want) {
            tau_err = tau_err.max((g - w).abs() / scale);
        }
    }
    (fk_err, tau_err)
}

#[test]
fn every_arm_has_pinocchios_fk_and_torques() {
    for arm in arms() {
        let (fk_err, tau_err) = pinocchio_errors(&arm);
        assert!(
            fk_err <= PIN_TOL,
            "{}: FK differs from Pinocchio's by {fk_err:e}",
            arm.name
        );
        assert!(
            tau_err <= PIN_TOL,
            "{}: RNE differs from Pinocchio's by {tau_err:e} (relative)",
            arm.name
        );
    }
}

#[test]
fn every_arm_is_drawn_at_its_real_size() {
    for arm in arms() {
        // The farthest tool position of Pinocchio's poses from the base.
        let base = arm.model.t_world_base().translation.vector;
        let farthest = reference_poses(&arm)
            .iter()
            .map(|(_, t)| (Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]) - base).norm())
            .fold(0.0f64, f64::max);
        let reach = linklab_kin::scene::arm_reach(&arm.model);
        assert_eq!(
            reach,
            arm.model.reach_bound_m(true).max(0.1),
            "{}",
            arm.name
        );
        assert!(
            reach >= farthest && reach <= 3.0 * farthest.max(0.1),
            "{}: drawn at a reach of {reach} m, its tool goes {farthest} m from the base",
            arm.name
        );
    }
}

/// What the IK did on one arm's targets.
#[derive(Default)]
struct Tally {
    targets: usize,
    solved: usize,
    /// "converged" or "near a singularity" with the answer off the target or outside the limits.
    false_reached: usize,
    far: usize,
    far_reached: usize,
    ns_total: f64,
}

/// Solves each target from the middle of the limits; success judged by an independent FK of the
/// answer (1e-6 m, 1e-6 rad, within the limits), whatever the status says.
fn run_targets(model: &Model, targets: &[Pose], seed: u64, tally: &mut Tally) {
    let mut solver = LevenbergMarquardt::new(model);
    let opts = IkOptions {
        seed: protocol::restart_seed(seed),
        ..IkOptions::default()
    };
    let q_mid = model.q_mid();
    for t in targets {
        let start = Instant::now();
        let r = solver.solve(&IkTarget::pose(*t), &q_mid, &opts);
        tally.ns_total += start.elapsed().as_nanos() as f64;
        let got = fk::end_effector(model, &r.q);
        let pos = (got.translation.vector - t.translation.vector).norm();
        let rot =
            protocol::rotation_angle(&(got.rotation.matrix().transpose() * t.rotation.matrix()));
        let within = r.q.iter().enumerate().all(|(i, &v)| {
            let [lo, hi] = model.qlim(i);
            v >= lo && v <= hi
        });
        let ok = pos <= protocol::PROTOCOL_TOL && rot <= protocol::PROTOCOL_TOL && within;
        tally.targets += 1;
        tally.solved += ok as usize;
        if r.status.reached() && !(pos <= opts.tol_pos_m && rot <= opts.tol_rot_rad && within) {
            tally.false_reached += 1;
        }
    }
}

/// Targets three reaches from the base in seeded directions, with seeded orientations: none may
/// be called reached.
fn run_far_targets(model: &Model, count: usize, seed: u64, tally: &mut Tally) {
    let mut rng = SplitMix64::new(seed);
    let mut solver = LevenbergMarquardt::new(model);
    let reach = model.reach_bound_m(true);
    let base = model.t_world_base().translation.vector;
    for _ in 0..count {
        let dir = loop {
            let v = Vector3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            if v.norm() > 0.1 && v.norm() <= 1.0 {
                break v.normalize();
            }
        };
        let turn = Rotation3::from_euler_angles(
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.0, 3.0),
        );
        let t = Pose::from_parts((base + dir * FAR_REACHES * reach).into(), turn);
        let r = solver.solve(&IkTarget::pose(t), &model.q_mid(), &IkOptions::default());
        tally.far += 1;
        if r.status.reached() {
            tally.far_reached += 1;
        }
        assert_eq!(
            r.status,
            IkStatus::Unreachable,
            "a target {FAR_REACHES} reaches away"
        );
    }
}

#[test]
fn ik_solves_pinocchios_targets_on_every_arm_and_never_says_reached_when_it_is_not() {
    let mut all = Tally::default();
    for (k, arm) in arms().iter().enumerate() {
        let targets: Vec<Pose> = reference_poses(arm)
            .iter()
            .map(|(_, t)| pose_of(t))
            .collect();
        let mut tally = Tally::default();
        run_targets(&arm.model, &targets, 1000 + k as u64, &mut tally);
        run_far_targets(&arm.model, 10, 2000 + k as u64, &mut tally);
        println!(
            "{:<16} {} joints: solved {}/{}, false reached {}, far reached {}/{}",
            arm.name,
            arm.model.dof(),
            tally.solved,
            tally.targets,
            tally.false_reached,
            tally.far_reached,
            tally.far
        );
        assert_eq!(
            tally.false_reached, 0,
            "{}: a reached status off the target",
            arm.name
        );
        assert_eq!(
            tally.far_reached, 0,
            "{}: a far target called reached",
            arm.name
        );
        all.targets += tally.targets;
        all.solved += tally.solved;
    }
    let rate = all.solved as f64 / all.targets as f64;
    assert!(
        rate >= 0.999,
        "solved {} of {} Pinocchio targets ({:.2} %): the bar is 99.9 %",
        all.solved,
        all.targets,
        100.0 * rate
    );
}

/// The corpus table: per arm, FK and torque error against Pinocchio, the protocol's solved share
/// on 1000 targets (the reference's, then FK of seeded configurations within the limits), false
/// "converged", far targets reached and the mean solve time.
#[test]
#[ignore = "the full protocol: run in release with --ignored --nocapture"]
fn corpus_ik_protocol_table() {
    println!("| arm | joints | FK err | torque err | solved | false converged | far converged | mean IK µs |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut all = Tally::default();
    for (k, arm) in arms().iter().enumerate() {
        let mut targets: Vec<Pose> = reference_poses(arm)
            .iter()
            .map(|(_, t)| pose_of(t))
            .collect();
        let mut rng = SplitMix64::new(3000 + k as u64);
        let mut q = vec![0.0; arm.model.dof()];
        while targets.len() < 1000 {
            rng.config_within_limits(&arm.model, &mut q);
            targets.push(fk::end_effector(&arm.model, &q));
        }
        let mut tally = Tally::default();
        run_targets(&arm.model, &targets, 1000 + k as u64, &mut tally);
        run_far_targets(&arm.model, 100, 2000 + k as u64, &mut tally);
        let (fk_err, tau_err) = pinocchio_errors(arm);
        println!(
            "| {} | {} | {fk_err:.1e} | {tau_err:.1e} | {:.1} % | {} | {} of {} | {:.1} |",
            arm.name,
            arm.model.dof(),
            100.0 * tally.solved as f64 / tally.targets as f64,
            tally.false_reached,
            tally.far_reached,
            tally.far,
            tally.ns_total / tally.targets as f64 / 1e3
        );
        all.targets += tally.targets;
        all.solved += tally.solved;
        all.false_reached += tally.false_reached;
        all.far_reached += tally.far_reached;
    }
    println!(
        "all: solved {:.2} % of {}, false converged {}, far converged {}",
        100.0 * all.solved as f64 / all.targets as f64,
        all.targets,
        all.false_reached,
        all.far_reached
    );
    assert_eq!(all.false_reached + all.far_reached, 0);
}

/// Every `<visual>` of a URDF placed in the root link's frame at joint values `q_by_joint`
/// (joints not named there at zero) by walking the file's own tree: no folding of fixed joints,
/// an independent reading of where the import puts each visual. Each visual as its geometry's
/// tag and size numbers, and its pose; and each joint's child link's pose, by the joint's name.
fn walked_visuals(
    text: &str,
    q_by_joint: &std::collections::HashMap<String, f64>,
) -> (Vec<(String, Pose)>, std::collections::HashMap<String, Pose>) {
    use linklab_kin::pose::pose_from_xyz_rpy;
    let doc = roxmltree::Document::parse(text).expect("the URDF parses");
    let root = doc.root_element();
    let nums = |n: Option<roxmltree::Node>, attr: &str, default: &str| -> Vec<f64> {
        n.and_then(|n| n.attribute(attr))
            .unwrap_or(default)
            .split_ascii_whitespace()
            .map(|x| x.parse().expect("a number"))
            .collect()
    };
    let origin = |n: roxmltree::Node| {
        let o = tag(n, "origin");
        let (x, r) = (nums(o, "xyz", "0 0 0"), nums(o, "rpy", "0 0 0"));
        pose_from_xyz_rpy([x[0], x[1], x[2]], [r[0], r[1], r[2]])
    };
    let joints: Vec<roxmltree::Node> = root
        .children()
        .filter(|c| c.has_tag_name("joint"))
        .collect();
    let link_of =
        |j: &roxmltree::Node, t: &str| tag(*j, t).unwrap().attribute("link").unwrap().to_string();
    let children: std::collections::HashSet<String> =
        joints.iter().map(|j| link_of(j, "child")).collect();
    let root_link = root
        .children()
        .filter(|c| c.has_tag_name("link"))
        .map(|l| l.attribute("name").unwrap().to_string())
        .find(|n| !children.contains(n))
        .expect("a root link");
    let mut world = std::collections::HashMap::from([(root_link.clone(), Pose::identity())]);
    let mut joint_child = std::collections::HashMap::new();
    let mut stack = vec![root_link];
    while let Some(parent) = stack.pop() {
        for j in joints.iter().filter(|j| link_of(j, "parent") == parent) {
            let q = q_by_joint
                .get(j.attribute("name").unwrap())
                .copied()
                .unwrap_or(0.0);
            let a = nums(tag(*j, "axis"), "xyz", "1 0 0");
            let axis = nalgebra::Unit::new_normalize(Vector3::new(a[0], a[1], a[2]));
            let motion = match j.attribute("type").unwrap() {
                "revolute" | "continuous" => Pose::from_parts(
                    nalgebra::Translation3::identity(),
                    Rotation3::from_axis_angle(&axis, q),
                ),
                "prismatic" => Pose::from_parts((axis.into_inner() * q).into(), Default::default()),
                _ => Pose::identity(),
            };
            let child = link_of(j, "child");
            let t_root_child = world[&parent] * origin(*j) * motion;
            world.insert(child.clone(), t_root_child);
            joint_child.insert(j.attribute("name").unwrap().to_string(), t_root_child);
            stack.push(child);
        }
    }
    let mut out = Vec::new();
    for link in root.children().filter(|c| c.has_tag_name("link")) {
        for v in link.children().filter(|c| c.has_tag_name("visual")) {
            let Some(g) = tag(v, "geometry").and_then(|g| g.children().find(|c| c.is_element()))
            else {
                continue;
            };
            let n = |attr: &str| {
                nums(Some(g), attr, "")
                    .iter()
                    .map(f64::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            let key = match g.tag_name().name() {
                "box" => n("size"),
                "cylinder" => format!("{} {}", n("radius"), n("length")),
                "sphere" => n("radius"),
                _ => g.attribute("filename").unwrap_or("").to_string(),
            };
            let world_link = world[link.attribute("name").unwrap()];
            out.push((
                format!("{} {key}", g.tag_name().name()),
                world_link * origin(v),
            ));
        }
    }
    (out, joint_child)
}

fn tag<'a, 'i>(n: roxmltree::Node<'a, 'i>, t: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(t))
}

/// The key [`walked_visuals`] gives a design visual's geometry.
fn visual_key(v: &linklab_kin::robot::Visual) -> String {
    use linklab_kin::robot::{Geometry, Shape};
    let n = |x: &[f64]| x.iter().map(f64::to_string).collect::<Vec<_>>();
    match &v.geometry {
        Geometry::Solid(Shape::Box { size }) => format!("box {}", n(size).join(" ")),
        Geometry::Solid(Shape::Cylinder { radius, height }) => {
            format!("cylinder {radius} {height}")
        }
        Geometry::Solid(Shape::Sphere { radius }) => format!("sphere {radius}"),
        Geometry::Mesh { mesh, .. } => format!("mesh {mesh}"),
    }
}

#[test]
fn every_link_frame_and_visual_of_every_arm_is_where_the_file_puts_it() {
    let corpus = read_json("corpus.json");
    let mut rng = SplitMix64::new(41);
    let mut total = 0;
    for a in corpus["arms"].as_array().unwrap() {
        let name = a["name"].as_str().unwrap();
        let text = std::fs::read_to_string(corpus_dir().join(a["urdf"].as_str().unwrap())).unwrap();
        let robot = urdf::import(&text, a["tip"].as_str()).unwrap().robot;
        let model = Model::new(robot.clone()).unwrap();
        for _ in 0..5 {
            let q: Vec<f64> = robot
                .links
                .iter()
                .map(|l| l.qlim[0] + rng.next_f64() * (l.qlim[1] - l.qlim[0]))
                .collect();
            let by_joint = robot
                .links
                .iter()
                .map(|l| l.name.clone())
                .zip(q.iter().copied())
                .collect();
            let (mut walked, joint_child) = walked_visuals(&text, &by_joint);
            // Visuals with a geometry the format does not have are not drawn; none in the corpus.
            assert_eq!(
                walked.len(),
                robot.visuals.len(),
                "{name}: every visual imported"
            );
            let (frames, _) = fk::all_frames(&model, &q);
            // Each link's own frame is the URDF's frame of its joint's child link.
            for (k, link) in robot.links.iter().enumerate() {
                let t = model.t_world_link(k + 1, &frames[k + 1]);
                let file = joint_child[&link.name];
                let d = (t.translation.vector - file.translation.vector).norm()
                    + (t.rotation.matrix() - file.rotation.matrix()).abs().max();
                assert!(d < 1e-12, "{name}: link {} frame {d} off the file's", k + 1);
            }
            for v in &robot.visuals {
                let t_world_visual = model.t_world_link(v.frame, &frames[v.frame])
                    * linklab_kin::pose::pose_from_xyz_rpy(v.xyz, v.rpy);
                let key = visual_key(v);
                let err = |t: &Pose| {
                    (t.translation.vector - t_world_visual.translation.vector).norm()
                        + (t.rotation.matrix() - t_world_visual.rotation.matrix())
                            .abs()
                            .max()
                };
                let best = walked
                    .iter()
                    .enumerate()
                    .filter(|(_, (k, _))| *k == key)
                    .min_by(|x, y| err(&x.1 .1).total_cmp(&err(&y.1 .1)))
                    .unwrap_or_else(|| panic!("{name}: no {key} in the file"));
                assert!(
                    err(&best.1 .1) < 1e-12,
                    "{name}: {key} is {} off where the file puts it",
                    err(&best.1 .1)
                );
                walked.remove(best.0);
                total += 1;
            }
        }
    }
    assert!(total > 5 * 250, "{total} visuals placed");
}
