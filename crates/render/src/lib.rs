//! LinkLab's renderer: draws a [`linklab_kin::scene::Scene`] seen through an orbit
//! [`Camera`] into any `wgpu::TextureView` — a canvas surface in the browser ([`web`], wasm
//! only) or an offscreen texture in native tests.
//!
//! - [`Renderer`]: instanced unit cylinders, cubes and spheres and loaded triangle meshes
//!   ([`Renderer::load_meshes`]) (Lambert + ambient), frame triads as
//!   thin cylinders, a ground grid and the trajectory path as lines, way-point cubes, depth
//!   buffer and 4× MSAA where the format allows ([`supported_sample_count`]) and the adapter is
//!   not a software renderer ([`preferred_sample_count`]).
//! - [`camera`]: the z-up orbit camera, standard views, fit-to-bounds, pointer gestures.
//! - [`layout`]: one, two or four views on one canvas, each with its own camera.
//! - [`pick`]: which link is under a pixel (CPU ray casts, no GPU read-back).
//!
//! Scene colours are sRGB (`#rrggbb` / 255); lighting runs in linear RGB and the output is
//! encoded for the target, whether its format is sRGB or not.

// `!(x > 0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod camera;
mod color;
mod geometry;
mod gpu;
mod grid;
pub mod layout;
mod mesh;
pub mod pick;
mod renderer;
mod shader;
#[cfg(target_family = "wasm")]
pub mod web;

pub use camera::{scene_balls, Camera, Ray, StandardView};
pub use color::linear;
pub use geometry::{AXIS_COLORS, PATH_COLOR, WAYPOINT_COLOR};
pub use grid::Grid;
pub use layout::{Layout, Pane, MAX_VIEWS};
pub use pick::{nearest_hit, pick, Hit};
pub use renderer::{
    preferred_sample_count, supported_sample_count, Renderer, DEPTH_FORMAT, MESH_VERTEX_FLOATS,
};
