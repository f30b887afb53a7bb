//! URDF (Unified Robot Description Format), the robot files of ROS, Pinocchio, PyBullet and
//! urdf-loaders: a design written as one ([`export`]) and a serial chain read from one
//! ([`import`]), both exact, in the general link form ([`crate::general`]).

mod export;
mod import;

pub use export::export;
pub use import::{import, Imported, DEFAULT_CONTINUOUS_LIMIT_RAD};
