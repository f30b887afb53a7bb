//! The Leptos components. They read the store through [`crate::ctx::Ctx`] and change it only
//! through `Store` actions; they hold no maths.

pub mod jog;
pub mod joints;
pub mod library;
pub mod link_table;
pub mod matrices;
pub mod messages;
pub mod motion;
pub mod objects;
pub mod plan_view;
pub mod player;
pub mod program;
pub mod properties;
pub mod simulation;
pub mod time_plot;
pub mod trajectory;
pub mod viewport;
pub mod workarea;
pub mod workspace;
