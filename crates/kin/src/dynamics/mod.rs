//! Rigid-body dynamics: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) − friction(q̇)`.
//!
//! [`rne`] is recursive Newton–Euler inverse dynamics; [`inertia`] is the composite-rigid-body
//! inertia matrix; [`terms`] picks what RNE includes; [`friction`] is the joint friction model;
//! [`bias`] the gravity load and Coriolis vector; [`forward`] forward dynamics. Every function
//! takes the model and its [`crate::data::Data`].

pub mod bias;
pub mod forward;
pub mod friction;
pub mod inertia;
pub mod rne;
pub mod terms;

pub use bias::{coriolis, gravload};
pub use forward::{forward_dynamics, EquationOfMotion, FdynError};
pub use friction::friction;
pub use inertia::{inertia_diagonal, inertia_matrix};
pub use rne::rne;
pub use terms::RneTerms;
