//! LinkLab's kinematics and dynamics core.
//!
//! A [`Robot`] is the design (the JSON file, SI units, radians). [`Model::new`] validates it and
//! precomputes per-link constants; every algorithm takes a `&Model` plus caller-owned buffers, so
//! the hot paths (FK, Jacobian, RNE, CRBA, IK iterations) never allocate.
//!
//! Conventions follow the Robotics Toolbox for Python: revolute θ = q + offset, prismatic
//! d = q + offset, gravity is the acceleration vector in the world frame, Jacobian rows are
//! `[vx vy vz wx wy wz]`.

// `!(x < limit)` is written on purpose throughout: it is true for NaN, which must fail checks.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod codec;
pub mod dh;
pub mod dynamics;
pub mod fk;
pub mod ik;
pub mod jacobian;
pub mod model;
pub mod presets;
pub mod rng;
pub mod scene;
pub mod share;
pub mod trajectory;
pub mod trig;
pub mod validate;

pub use model::{Convention, JointType, Link, Model, Robot};
pub use validate::{Issue, ValidationError};

/// A rigid transform: rotation matrix + translation (metres).
pub type Pose = nalgebra::IsometryMatrix3<f64>;
