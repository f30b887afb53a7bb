//! Robot programs with objects end to end: a pick-and-place program on the Puma 560 grips the box
//! the tool touches, carries it, puts it down where the program says, and the torques carry its
//! weight meanwhile; a grip that touches nothing names its line; the objects and the program
//! travel in the design file and the share link; bad objects are refused by path.

use linklab_kin::objects::{self, GRIP_TOLERANCE_M};
use linklab_kin::program::{self, ProgramRun};
use linklab_kin::robot::{SceneObject, Shape};
use linklab_kin::trajectory::plan::plan;
use linklab_kin::{codec, fk, presets, share, Model, Pose, Robot};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_4, PI};

/// The Puma 560's home (rad): the Toolbox's nominal pose, elbow at −π.
const QN: [f64; 6] = [0.0, FRAC_PI_4, -PI, 0.0, FRAC_PI_4, 0.0];
/// The box's edge (m) and mass (kg).
const EDGE: f64 = 0.05;
const MASS: f64 = 2.0;

fn puma_with_box(centre: Vector3<f64>) -> Robot {
    let mut robot = presets::robot("puma560").unwrap();
    robot.objects = vec![
        SceneObject {
            name: "box".into(),
            shape: Shape::Box { size: [EDGE; 3] },
            xyz: centre.into(),
            rpy: [0.0, 0.0, 0.3],
            color: Some("#cc8833".into()),
            mass: MASS,
        },
        SceneObject {
            name: "ball".into(),
            shape: Shape::Sphere { radius: 0.03 },
            xyz: [0.0, 0.6, 0.0],
            rpy: [0.0; 3],
            color: None,
            mass: 0.5,
        },
    ];
    robot
}

/// The tool at the nominal pose, and a box 20 cm below it.
fn scene() -> (Model, Pose, Vector3<f64>) {
    let t0 = fk::end_effector(
        &Model::new(presets::robot("puma560").unwrap()).unwrap(),
        &QN,
    );
    let centre = t0.translation.vector + Vector3::new(0.05, 0.05, -0.2);
    let robot = puma_with_box(centre);
    (Model::new(robot).unwrap(), t0, centre)
}

fn at(p: Vector3<f64>) -> String {
    format!("{} {} {}", p.x, p.y, p.z)
}

fn pick_and_place(centre: Vector3<f64>, place: Vector3<f64>) -> String {
    let up = Vector3::new(0.0, 0.0, 0.5 * EDGE);
    let hover = Vector3::new(0.0, 0.0, 0.1);
    format!(
        "# pick the box and put it down\nMoveL {}\nSpeed 50\nMoveL {}\nGrip\nMoveL {}\nMoveL {}\nMoveL {}\nRelease\nMoveL {}\n",
        at(centre + up + hover),
        at(centre + up),
        at(centre + up + hover),
        at(place + up + hover),
        at(place + up),
        at(place + up + hover),
    )
}

#[test]
fn a_pick_and_place_program_carries_the_box_to_where_it_puts_it() {
    let (model, t0, centre) = scene();
    let place = centre + Vector3::new(-0.1, 0.15, 0.0);
    let ProgramRun {
        compiled,
        plan: p,
        carries,
    } = program::run(&model, &pick_and_place(centre, place), &QN).unwrap();
    assert!(
        compiled.problems(&p).is_empty(),
        "{:?}",
        compiled.problems(&p)
    );
    assert_eq!(carries.len(), 1);
    let c = &carries[0];
    assert_eq!(c.object, 0, "the box, not the ball");
    let grip = compiled.events[0];
    let release = compiled.events[1];
    assert_eq!((grip.line, release.line), (5, 9));
    assert_eq!((c.t_grip_s, c.t_release_s), (grip.t_s, Some(release.t_s)));
    assert_eq!(
        program::unpack_carries(&program::pack_carries(&carries)).as_ref(),
        Some(&carries)
    );

    // The box ends where the program put it (the lines keep the tool's orientation).
    let t_end = *p.samples.t.last().unwrap();
    let tool_end = fk::end_effector(&model, p.samples.q.last().unwrap());
    let poses = program::poses_at(
        &model,
        &model.robot().objects,
        &p,
        &carries,
        t_end,
        &tool_end,
    );
    assert!(
        (poses[0].translation.vector - place).norm() < 1e-6,
        "{:?}",
        poses[0].translation
    );
    let turned =
        poses[0].rotation.inverse() * objects::t_world_object(&model.robot().objects[0]).rotation;
    assert!(
        nalgebra::UnitQuaternion::from_rotation_matrix(&turned).angle() < 1e-6,
        "its orientation kept"
    );
    assert_eq!(
        poses[1],
        objects::t_world_object(&model.robot().objects[1]),
        "the ball stays"
    );
    // Halfway through the carry it is with the tool.
    let k = p
        .samples
        .t
        .iter()
        .position(|&t| t > 0.5 * (grip.t_s + release.t_s))
        .unwrap();
    let tool = fk::end_effector(&model, &p.samples.q[k]);
    let mid = program::poses_at(
        &model,
        &model.robot().objects,
        &p,
        &carries,
        p.samples.t[k],
        &tool,
    );
    assert!(
        (mid[0].translation.vector
            - (tool.translation.vector - Vector3::new(0.0, 0.0, 0.5 * EDGE)))
        .norm()
            < 1e-6
    );
    // Before the grip, at the start.
    let start = program::poses_at(&model, &model.robot().objects, &p, &carries, 0.0, &t0);
    assert!((start[0].translation.vector - centre).norm() < 1e-12);

    // While carried, the torques hold its weight: the same motion without the box differs by
    // the box's gravity load, and not before the grip.
    let bare = plan(&model, &compiled.spec, &QN);
    let during = p
        .samples
        .t
        .iter()
        .position(|&t| t > grip.t_s + 0.01)
        .unwrap();
    let before = p.samples.t.iter().position(|&t| t >= grip.t_s).unwrap() - 1;
    assert_eq!(p.tau[before], bare.tau[before]);
    let loaded = model.carrying(&c.load(&model.robot().objects[0]));
    let mut data = linklab_kin::Data::new(&loaded);
    let mut g = vec![0.0; 6];
    let mut g_bare = vec![0.0; 6];
    linklab_kin::dynamics::gravload(&loaded, &mut data, &p.samples.q[during], &mut g);
    linklab_kin::dynamics::gravload(
        &model,
        &mut linklab_kin::Data::new(&model),
        &p.samples.q[during],
        &mut g_bare,
    );
    for j in 0..6 {
        let extra = p.tau[during][j] - bare.tau[during][j];
        assert!(
            (extra - (g[j] - g_bare[j])).abs() < 0.05 * (g[j] - g_bare[j]).abs().max(0.1),
            "joint {}: {extra} vs {}",
            j + 1,
            g[j] - g_bare[j]
        );
    }
    assert!((g[1] - g_bare[1]).abs() > 0.5, "the shoulder feels 2 kg");
}

#[test]
fn a_grip_that_touches_nothing_and_a_release_with_nothing_name_their_lines() {
    let (model, _, centre) = scene();
    let far = centre + Vector3::new(0.0, 0.0, 0.5 * EDGE + GRIP_TOLERANCE_M + 0.02);
    let e = program::run(&model, &format!("MoveL {}\n\nGrip\n", at(far)), &QN).unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.message.starts_with("Grip: the tool touches no object (the nearest, box, is 0.03 m away; it must be within 0.01 m)"), "{e}");
    let e = program::run(&model, "Home\nRelease\n", &QN).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 2, column 1: Release with nothing gripped"
    );
    let touch = centre + Vector3::new(0.0, 0.0, 0.5 * EDGE + 0.5 * GRIP_TOLERANCE_M);
    let e = program::run(&model, &format!("MoveL {}\nGrip\nGrip\n", at(touch)), &QN).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 3, column 1: Grip while holding box: Release it first"
    );
}

#[test]
fn objects_and_the_program_travel_in_the_design_file_and_the_share_link() {
    let (model, _, centre) = scene();
    let mut robot = model.robot().clone();
    robot.objects.push(SceneObject {
        name: "can; a, b | c".into(),
        shape: Shape::Cylinder {
            radius: 0.04,
            height: 0.12,
        },
        xyz: [0.3, -0.2, 0.06],
        rpy: [0.1, 0.2, 0.3],
        color: None,
        mass: 0.33,
    });
    robot.program = Some(pick_and_place(centre, centre) + "# 100% sure; a, b | c ~ done\n");
    let back = codec::parse_robot(&codec::robot_to_json(&robot)).unwrap();
    assert_eq!(back, robot);
    let fragment = share::encode(&robot, Some(&QN));
    assert!(fragment.starts_with(share::TAG_SCENE));
    let shared = share::decode(&fragment).unwrap();
    assert_eq!(shared.robot, robot, "bit for bit");
    // A program alone takes the new encoding too; a design without either keeps the old ones.
    let mut only_program = presets::robot("puma560").unwrap();
    only_program.program = Some(String::new());
    assert_eq!(
        share::decode(&share::encode(&only_program, None))
            .unwrap()
            .robot,
        only_program
    );
    assert!(share::encode(&presets::robot("puma560").unwrap(), None).starts_with(share::TAG));
}

#[test]
fn bad_objects_are_refused_by_path() {
    let mut design: serde_json::Value =
        serde_json::from_str(include_str!("../presets/puma560.json")).unwrap();
    design["objects"] = serde_json::json!([
        { "name": "b", "shape": "box", "size": [0.1, -0.1, 0.1], "xyz": [0, 0, 0], "rpy": [0, 0, 0], "mass": 1 },
        { "name": "c", "shape": "cone", "xyz": [0, 0, 0] },
        { "name": "s", "shape": "sphere", "radius": 0.1, "xyz": [0, 1e9, 0], "rpy": [0, 0, 0], "mass": -1, "colour": "red" },
        { "name": "", "shape": "cylinder", "radius": 0.1, "height": 0.2, "xyz": [0, 0, 0], "rpy": [0, 0, 0], "mass": 0, "color": "red" }
    ]);
    design["program"] = serde_json::json!(42);
    let err = codec::parse_robot(&design.to_string()).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "objects[1].shape",
            "objects[2].colour",
            "program",
            "objects[0].size[1]",
            "objects[2].xyz[1]",
            "objects[2].mass",
            "objects[3].name",
            "objects[3].color"
        ],
        "{err}"
    );
}
