//! The panels' HTML templates, as plain functions of the design and the display units (the
//! components set them as `inner_html` and delegate their events). Text a user typed is escaped
//! with [`crate::plot::escape`]; numbers are in the display units.

pub mod library;
pub mod link_table;
pub mod matrices;
pub mod objects;
pub mod properties;
pub mod time_plot;
pub mod trajectory;
pub mod viewport;
