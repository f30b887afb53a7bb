//! LinkLab's browser app. The state and its actions (`state`) are plain Rust, tested natively;
//! the Leptos components (`components`, wasm only) render them and hold no maths.

pub mod plan;
pub mod readout;
pub mod state;
pub mod storage;
pub mod units;

#[cfg(target_family = "wasm")]
pub mod app;
#[cfg(target_family = "wasm")]
pub mod browser;
#[cfg(target_family = "wasm")]
pub mod components;
