//! The one app state and every change to it, as plain Rust the native tests can drive.
//!
//! A [`Store`] holds the design, its validated [`Model`], the joint values and the edit history.
//! Every edit goes through [`Store::edit`]: it is validated first, so the store always holds a
//! valid design; a rejected edit changes nothing and says what was wrong and where.

mod actions;
mod errors;
mod jog;
mod objects;
mod paste;
mod payload;
mod props;
mod revisions;
mod store;
mod trajectory;

pub use actions::Field;
pub use errors::names_field;
pub use jog::{JogMode, JogSteps, JOG_STOP_INVERSE_CONDITION};
pub use objects::{new_object, ObjectField};
pub use paste::parse_dh_table;
pub use payload::PayloadField;
pub use props::Prop;
pub use revisions::{Changed, Revisions};
pub use store::{Grip, Store, HISTORY_LIMIT};
pub use trajectory::{parse_matrix, xyz_rpy, WaypointCell, POSE_CELLS};

/// What the state tests share.
#[cfg(test)]
pub(crate) mod testing {
    use super::Store;

    /// A store holding the Puma 560 preset, at home.
    pub fn puma() -> Store {
        Store::new(linklab_kin::presets::robot("puma560").unwrap()).unwrap()
    }
}
