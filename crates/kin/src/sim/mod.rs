//! Simulation forward in time: the arm under gravity, friction and its joint controller,
//! integrated from the core's forward dynamics.
//!
//! The state is `y = [q, q̇]`; `q̈ = M(q)⁻¹ (τ + friction(q̇) − C(q, q̇) q̇ − g(q))`, where M
//! includes the reflected motor inertia G²·Jm. Coulomb friction is smoothed near rest,
//! `Tc± · tanh(|q̇| / v_s)` with `v_s` = [`SimSpec::coulomb_smoothing`] (default
//! [`DEFAULT_COULOMB_SMOOTHING`] rad/s or m/s), so the right-hand side stays continuous and the
//! integrators keep their order; far from rest it is the step of the Toolbox's model.
//!
//! [`spec`] holds the settings and results, [`control`] the controllers, [`reference`] the motion
//! they track, [`integrate`] the integrators (RK4 and adaptive Dormand–Prince 5(4)), [`system`]
//! the right-hand side, [`energy`] the arm's mechanical energy, [`request`] the JSON form
//! `linklab simulate` reads, [`job`] the runs: [`SimJob`] a few samples at a time (so a caller
//! can report progress), [`simulate`] at once.

pub mod control;
pub mod energy;
pub(crate) mod integrate;
pub mod job;
pub mod reference;
pub mod request;
pub mod spec;
pub(crate) mod system;

pub use control::{Controller, ControllerKind};
pub use job::{benchmark_case, pack, packed_stride, samples_csv, simulate, SimJob};
pub use reference::Reference;
pub use request::SimRequest;
pub use spec::{
    Integrator, SimRun, SimSample, SimSpec, SimStop, DEFAULT_COULOMB_SMOOTHING, DEFAULT_DT_S,
    DEFAULT_TOLERANCES, MAX_SAMPLES, MAX_SPEED,
};
