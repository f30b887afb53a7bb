//! The one app state and every change to it, as plain Rust the native tests can drive.
//!
//! A [`Store`] holds the design, its validated [`Model`], the joint values and the edit history.
//! Every edit goes through [`Store::edit`]: it is validated first, so the store always holds a
//! valid design; a rejected edit changes nothing and says what was wrong and where.

mod actions;
mod errors;
mod paste;
mod payload;
mod props;
mod store;
mod trajectory;

pub use actions::Field;
pub use errors::names_field;
pub use paste::parse_dh_table;
pub use payload::PayloadField;
pub use props::Prop;
pub use store::{Store, HISTORY_LIMIT};
pub use trajectory::{parse_matrix, xyz_rpy, WaypointCell, POSE_CELLS};
