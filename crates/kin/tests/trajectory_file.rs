//! A design's trajectory in the design file and the share link: round trips bit for bit, strict
//! reading with every problem at its place, older files without it, and the link's length.

mod common;

use common::puma_with_trajectory;
use linklab_kin::codec::{parse_robot, robot_to_json, robot_to_value};
use linklab_kin::trajectory::waypoints_csv;
use linklab_kin::{presets, share};
use serde_json::json;

#[test]
fn a_trajectory_round_trips_through_the_file_and_the_share_link() {
    let robot = puma_with_trajectory();
    let json = robot_to_json(&robot);
    assert!(
        json.contains("\"cartesian_line\"") && json.contains("\"xyz\"") && json.contains("\"T\"")
    );
    assert_eq!(parse_robot(&json).unwrap(), robot);
    let fragment = share::encode(&robot, None);
    assert!(fragment.starts_with(share::TAG_TRAJECTORY), "{fragment}");
    assert_eq!(share::decode(&fragment).unwrap().robot, robot);
    // A design without one keeps the first encoding, and older files load unchanged.
    let plain = presets::robot("puma560").unwrap();
    assert!(share::encode(&plain, None).starts_with(share::TAG));
    assert_eq!(plain.trajectory, None);
}

#[test]
fn four_way_points_add_at_most_150_characters_to_the_puma_link() {
    let plain = share::encode(&presets::robot("puma560").unwrap(), None).len();
    let with = share::encode(&puma_with_trajectory(), None).len();
    println!(
        "Puma 560 link: {plain} characters, {with} with a 4-way-point trajectory (+{})",
        with - plain
    );
    assert!(with - plain <= 150, "+{} characters", with - plain);
}

#[test]
fn a_bad_trajectory_lists_every_problem_at_its_place() {
    let mut v = robot_to_value(&puma_with_trajectory());
    v["trajectory"] = json!({
        "rate_hz": 0,
        "waypoints": [
            { "t": 0, "q": [0, 0, 0], "interp": "joint_quintic" },
            { "t": 2, "xyz": [0.4, 0, 0.3], "rpy": [0, 0, 0], "interp": "spline" },
            { "t": 1, "q": [0, 0, 0, 0, 0, 0], "xyz": [0, 0, 0] },
            { "t": 3, "xyz": [0.4, 0, "high"], "rpy": [0, 0, 0], "speed": 2 },
            { "q": [0, 0, 0, 0, 0, 0] },
            { "t": 4, "T": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]] }
        ]
    });
    let err = parse_robot(&v.to_string()).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    for want in [
        "trajectory.rate_hz",
        "trajectory.waypoints[0].q",
        "trajectory.waypoints[1].interp",
        "trajectory.waypoints[2]",
        "trajectory.waypoints[3].xyz[2]",
        "trajectory.waypoints[3].speed",
        "trajectory.waypoints[4].t",
        "trajectory.waypoints[5].T",
    ] {
        assert!(paths.contains(&want), "no issue at {want}: {err}");
    }
    assert!(
        err.to_string()
            .contains("\"joint_quintic\", \"joint_trapezoidal\", \"cartesian_line\""),
        "{err}"
    );
    // Times must increase.
    let mut v = robot_to_value(&puma_with_trajectory());
    v["trajectory"]["waypoints"][2]["t"] = json!(0.5);
    let err = parse_robot(&v.to_string()).unwrap_err();
    assert_eq!(err.issues[0].path, "trajectory.waypoints[2].t", "{err}");
    assert!(err.issues[0].message.contains("not later than"), "{err}");
}

#[test]
fn a_damaged_trajectory_in_a_link_says_so() {
    let fragment = share::encode(&puma_with_trajectory(), None);
    let body = fragment.strip_prefix(share::TAG_TRAJECTORY).unwrap();
    // The same payload read as the first encoding: a link record is not a trajectory.
    let err = share::decode(&format!("{}{body}", share::TAG)).unwrap_err();
    assert_eq!(err.issues[0].path.split('.').next(), Some("link"), "{err}");
}

#[test]
fn way_points_survive_csv_export_and_import_exactly() {
    let robot = puma_with_trajectory();
    let spec = robot.trajectory.clone().unwrap();
    let csv = waypoints_csv::to_csv(&spec, &robot.links);
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,q1_rad,"),
        "{header}"
    );
    assert!(header.ends_with("T34_m,interp"), "{header}");
    let back = waypoints_csv::from_csv(&csv, &robot.links, spec.rate_hz).unwrap();
    assert_eq!(back, spec, "bit for bit");
}

#[test]
fn a_bad_csv_names_every_bad_cell_and_returns_nothing() {
    let robot = puma_with_trajectory();
    let text = "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,interp,speed\n\
                0,0.4,0,0.3,0,0,0,joint_quintic,\n\
                abc,0.4,0,0.3,0,0,0,joint_quintic,\n\
                2,0.4,x,0.3,0,0,0,spline,\n\
                3,,,,,,,,\n";
    let err = waypoints_csv::from_csv(text, &robot.links, 100.0).unwrap_err();
    let places: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    for want in [
        "row 1, column 9",
        "row 3, column t_s",
        "row 4, column y_m",
        "row 4, column interp",
        "row 5",
    ] {
        assert!(places.contains(&want), "no problem at {want}: {err}");
    }
    assert!(waypoints_csv::from_csv("", &robot.links, 100.0).is_err());
}
