//! LinkLab's browser app. The state and its actions (`state`), start-up, planning, readouts,
//! plot and label geometry are plain Rust, tested natively; the Leptos components
//! (`components`, wasm only) render them and hold no maths. Components share [`ctx::Ctx`]
//! (wasm only); `app` assembles them.

pub mod actions;
pub mod gesture;
pub mod grab;
pub mod handle;
pub mod labels;
pub mod markup;
pub mod meshes;
pub mod plan;
pub mod playback;
pub mod plot;
pub mod readout;
pub mod simulation;
pub mod startup;
pub mod state;
pub mod storage;
pub mod tabs;
pub mod units;

#[cfg(target_family = "wasm")]
pub mod app;
#[cfg(target_family = "wasm")]
pub mod browser;
#[cfg(target_family = "wasm")]
pub mod components;
#[cfg(target_family = "wasm")]
pub mod ctx;
#[cfg(target_family = "wasm")]
pub mod mesh_store;
#[cfg(target_family = "wasm")]
pub mod worker;
