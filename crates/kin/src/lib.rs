//! LinkLab's kinematics and dynamics core.
//!
//! A [`Robot`] is the design (the JSON file, SI units, radians). [`Model::new`] validates it and
//! precomputes per-link constants; [`Data::new`] allocates, once, everything the algorithms
//! write. Every algorithm is one module with one entry point `fn(&Model, &mut Data, …)`, so the
//! hot paths (FK, Jacobian, RNE, CRBA, IK iterations) never allocate.
//!
//! ```
//! use linklab_kin::{fk, jacobian, presets, Data, Model};
//! let model = Model::new(presets::robot("ur5").unwrap()).unwrap();
//! let mut data = Data::new(&model);
//! let q_rad = model.robot().q_home();
//! let t_world_tool = jacobian::jacob0(&model, &mut data, &q_rad);
//! assert_eq!(t_world_tool, fk::end_effector(&model, &q_rad));
//! assert_eq!(data.jacob0.ncols(), 6);
//! ```
//!
//! Conventions follow the Robotics Toolbox for Python: revolute θ = q + offset, prismatic
//! d = q + offset, gravity is the acceleration vector in the world frame, Jacobian rows are
//! `[vx vy vz wx wy wz]`.
//!
//! Module layers, each using only those above it: `pose`, `spatial`, `twist`, `trig`, `human` (no robot);
//! `robot` (the design types) ← `validate` ← `model` ← `data` ← `rng`, `dh` ← `fk` ← `jacobian`,
//! `dynamics` ← `ik` ← `trajectory`, `general` (designs in the general link form, after `robot`), `scene`, `workspace` (after `jacobian`), `sim` (after `dynamics`, `trajectory`); `codec`, `share` and `presets` read and write
//! designs.

// `!(x < limit)` is written on purpose throughout: it is true for NaN, which must fail checks.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod api;
pub mod codec;
pub mod data;
pub mod dh;
pub mod dynamics;
pub mod exported;
pub mod fk;
pub mod general;
pub mod human;
pub mod ik;
pub mod jacobian;
pub mod model;
pub mod objects;
pub mod pose;
pub mod presets;
pub mod program;
pub mod rng;
pub mod robot;
pub mod scene;
pub mod schema;
pub mod share;
pub mod sim;
pub mod spatial;
pub mod toolbox;
pub mod trajectory;
pub mod trig;
pub mod twist;
pub mod urdf;
pub mod validate;
pub mod workspace;

/// The version of the JSON the command line, the JavaScript module and the compute worker
/// answer with (their field names, status keys and error shape), for scripts to tell which they
/// read: 2 since 2026-12-22, when statuses became keys with a `message` beside them and `linklab
/// ik`'s `pos_err`/`rot_err` became `err_pos`/`err_rot`; 3 since later that day, when every
/// request became one type of the `api` module (an unknown field refused) and every error `{path,
/// message}` issues (docs/cli.md says what changed). The design file has its own version
/// ([`codec::VERSION`]).
pub const OUTPUT_FORMAT: u32 = 3;

pub use data::Data;
pub use model::Model;
pub use pose::Pose;
pub use robot::{Convention, JointType, Link, Robot};
pub use validate::{Issue, ValidationError};
