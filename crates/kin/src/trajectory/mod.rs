//! Trajectories: joint-space quintic and trapezoidal (LSPB) profiles, multi-segment paths through
//! timed via points, and Cartesian straight lines solved by IK. Every one returns time, q, q̇, q̈
//! sampled at the caller's times (s). [`plan`] plans a design's timed way-points (poses or joint
//! values) with IK, per-segment interpolation, torques and a report per way-point.

pub mod cartesian;
pub mod joint;
pub mod plan;
pub mod profile;
pub mod via;
pub mod waypoints_csv;

pub use cartesian::{cartesian_path, ctraj_poses, CartesianError};
pub use joint::{jtraj, linspace, lspb, JointTrajectory};
pub use profile::{quintic, trapezoidal, Profile1d};
pub use via::{via_points, ViaError};
