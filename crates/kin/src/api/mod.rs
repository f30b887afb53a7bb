//! One request/response layer for every front end: the `linklab` command line, the JavaScript
//! module (crates/js) and the app's compute worker only adapt these types, so that one request
//! gets one answer wherever it is sent.
//!
//! The naming rule: a field is snake_case words in JSON (`err_pos`, `gravity_compensation`)
//! and the same words in camelCase in JavaScript (`errPos`, `gravityCompensation`); a matrix
//! keeps its symbol (`T`, `T0`, `Tf`, `M`, `jacob0`). Units are SI and radians everywhere:
//! joint values rad or m, `err_pos` m, `err_rot` rad, torques N·m or N, times s.
//!
//! A request that cannot be answered gets a [`ValidationError`]: `{path, message}` issues, the
//! path naming the request's field as the design file names its fields (`q[2]`, `T[0][3]`,
//! `controller.kp`), or empty for the request as a whole. docs/cli.md lists every operation,
//! its fields, its status keys and its error paths.

pub mod job;
mod op;
mod ops;
mod reply;
mod request;

pub use op::Op;
pub use ops::{urdf_import, Api};
pub use reply::*;
pub use request::*;

use serde_json::Value;

use crate::validate::ValidationError;

/// A [`ValidationError`] as the JSON every front end writes: `{"issues":[{"path","message"}]}`.
pub fn issues_value(e: &ValidationError) -> Value {
    serde_json::json!({ "issues": e.issues })
}

#[cfg(test)]
mod tests;
