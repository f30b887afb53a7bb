//! Robot programs: a small motion language, one statement a line, compiled to a timed
//! way-point trajectory ([`crate::robot::TrajectorySpec`]) that the trajectory planner plans
//! as it plans the trajectory panel's (IK, per-point statuses, torques).
//!
//! ```text
//! # pick and place
//! Speed 50
//! MoveJ 0 45deg 180deg 0 45deg 0     # joint values, one per joint
//! MoveL 0.45 -0.15 0.1               # a straight line there, keeping the tool's orientation
//! MoveL 450mm -150mm 100mm 0 180deg 0  # …or to that roll, pitch, yaw
//! Grip
//! MoveJ P2                           # a way-point of the trajectory panel (P1, P2, …)
//! Wait 0.5
//! Release
//! Home
//! ```
//!
//! Numbers are SI (m, rad, s) unless written with a unit: `mm`, `cm`, `m`; `deg`, `rad`; `ms`,
//! `s`; `Speed` takes a percentage of the default speed (`50` or `50%`). Keywords are
//! case-insensitive. [`parse`] reads a program against a model (which decides each joint's
//! unit and the number of values) and [`compile`] times it; every error names its line and
//! column ([`ProgramError`]).

mod compile;
mod error;
mod grip;
mod parse;
mod run;

pub use compile::{
    compile, Compiled, Event, EventKind, JOINT_SPEED_M_S, JOINT_SPEED_RAD_S, MIN_MOVE_S,
    TOOL_SPEED_M_S, TOOL_SPEED_RAD_S,
};
pub use error::{waypoint_name, ProgramError};
pub use grip::{
    add_carried_loads, carries, pack_carries, poses_at, touched, unpack_carries, Carry,
};
pub use parse::{parse, Command, JointTarget, LineTarget, Name, Program, Statement};
pub use run::{finish, prepare, run, ProgramRun};
