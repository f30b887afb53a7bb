//! Shared helpers for the reference tests: the Robotics Toolbox cases (tests/fixtures) as
//! LinkLab models, and tolerance checks that say what differed.
#![allow(dead_code)]

use linklab_kin::robot::{Goal, Interp, JointType, Link, Robot, TrajectorySpec, Waypoint};
use linklab_kin::{Convention, Model};
use serde_json::Value;

/// Agreement required with the reference data, relative to each value's scale.
pub const TOL: f64 = 1e-9;

/// A row-major 4×4 matrix from a JSON array of rows.
pub fn to4(v: &Value) -> [[f64; 4]; 4] {
    let m = mat_of(v);
    let mut out = [[0.0; 4]; 4];
    for r in 0..4 {
        out[r].copy_from_slice(&m[r]);
    }
    out
}

pub const RTB_CASES: &str = include_str!("../../../../tests/fixtures/rtb-cases.json");

pub fn cases() -> Value {
    serde_json::from_str(RTB_CASES).expect("fixture parses")
}

pub fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

pub fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

pub fn mat_of(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("array").iter().map(vec_of).collect()
}

fn rows<const N: usize>(v: &Value) -> [[f64; N]; N] {
    let m = mat_of(v);
    let mut out = [[0.0; N]; N];
    for r in 0..N {
        for c in 0..N {
            out[r][c] = m[r][c];
        }
    }
    out
}

/// A reference robot as a LinkLab design (every field from the fixture, nothing from presets).
pub fn robot_from_case(rb: &Value) -> Robot {
    let lo = vec_of(&rb["qlim_effective"][0]);
    let hi = vec_of(&rb["qlim_effective"][1]);
    let links = rb["links"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let joint = if l["type"] == "R" {
                JointType::Revolute
            } else {
                JointType::Prismatic
            };
            let mut link = Link::new(
                format!("L{}", i + 1),
                joint,
                f(&l["a"]),
                f(&l["alpha"]),
                f(&l["d"]),
                f(&l["theta"]),
            );
            link.offset = f(&l["offset"]);
            link.qlim = [lo[i], hi[i]];
            link.home = 0.0_f64.clamp(lo[i], hi[i]);
            link.mass = f(&l["m"]);
            let r = vec_of(&l["r"]);
            link.com = [r[0], r[1], r[2]];
            link.inertia = rows::<3>(&l["I"]);
            link.motor_inertia = f(&l["Jm"]);
            link.gear_ratio = f(&l["G"]);
            link.viscous = f(&l["B"]);
            let tc = vec_of(&l["Tc"]);
            link.coulomb = [tc[0], tc[1]];
            link
        })
        .collect();
    let convention = if rb["convention"] == "modified" {
        Convention::Modified
    } else {
        Convention::Standard
    };
    let mut robot = Robot::new(rb["name"].as_str().unwrap(), convention, links);
    let g = vec_of(&rb["gravity"]);
    robot.gravity = [g[0], g[1], g[2]];
    robot.base = (!rb["base"].is_null()).then(|| rows::<4>(&rb["base"]));
    robot.tool = (!rb["tool"].is_null()).then(|| rows::<4>(&rb["tool"]));
    robot
}

/// Every reference robot with its JSON case block.
pub fn reference_models() -> Vec<(Model, Value)> {
    let all = cases();
    all["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|rb| {
            (
                Model::new(robot_from_case(rb)).expect("reference robot validates"),
                rb.clone(),
            )
        })
        .collect()
}

/// Asserts `got ≈ want` within `tol` relative to the reference's scale (max(1, max|want|)).
pub fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(
        got.len(),
        want.len(),
        "{what}: length {} vs reference {}",
        got.len(),
        want.len()
    );
    let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{k}]: got {g:.17e}, reference {w:.17e} (diff {:.3e}, allowed {:.3e})",
            (g - w).abs(),
            tol * scale
        );
    }
}

pub fn flatten(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

pub fn pose_rows(t: &linklab_kin::Pose) -> Vec<f64> {
    linklab_kin::pose::pose_to_rows(t)
        .iter()
        .flatten()
        .copied()
        .collect()
}

/// The Puma 560 with a 4-way-point trajectory of the kind a user types.
pub fn puma_with_trajectory() -> Robot {
    let mut robot = linklab_kin::presets::robot("puma560").unwrap();
    robot.trajectory = Some(TrajectorySpec {
        rate_hz: 100.0,
        waypoints: vec![
            Waypoint {
                t: 0.0,
                goal: Goal::Joints { q: robot.q_home() },
                interp: Interp::JointQuintic,
            },
            Waypoint {
                t: 1.0,
                goal: Goal::Pose {
                    xyz: [0.45, 0.15, 0.3],
                    rpy: [0.0, 90f64.to_radians(), 0.0],
                },
                interp: Interp::JointQuintic,
            },
            Waypoint {
                t: 2.5,
                goal: Goal::Pose {
                    xyz: [0.45, -0.15, 0.3],
                    rpy: [0.0, 90f64.to_radians(), 0.0],
                },
                interp: Interp::CartesianLine,
            },
            Waypoint {
                t: 4.0,
                goal: Goal::Matrix {
                    t: [
                        [0.0, 0.0, 1.0, 0.4],
                        [0.0, 1.0, 0.0, 0.0],
                        [-1.0, 0.0, 0.0, 0.2],
                        [0.0, 0.0, 0.0, 1.0],
                    ],
                },
                interp: Interp::JointTrapezoidal,
            },
        ],
    });
    robot
}
