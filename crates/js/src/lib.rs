//! LinkLab's core as a JavaScript ES module (`bash scripts/build-js.sh` writes it to
//! `pkg/`). Units are SI and radians; matrices are `Float64Array`s, row-major.
//!
//! ```js
//! import init, { Robot } from './pkg/linklab.js';
//! await init();
//! const robot = Robot.fromJson(designText); // throws an Error whose .messages lists every problem
//! const T = robot.fk([0, 0.5, 0, 0, 0, 0]);  // Float64Array(16), the tool pose
//! robot.free();
//! ```
//!
//! Every bad argument throws an `Error` that names it (never a panic): a wrong number of joint
//! values, a NaN, a pose that is not a rigid transform, a design without a trajectory to plan.

mod session;

use js_sys::{Array, Error, Float64Array, Object, Reflect};
use linklab_kin::trajectory::plan::PlannedTrajectory;
use wasm_bindgen::prelude::*;

use session::Session;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** What `robot.ik` found. `status` is the CLI's: "converged" and "near_singular" reach the
 * target (within 1e-6 m and 1e-6 rad by default); "unreachable" and "budget" do not, and then
 * `q` is the closest configuration found. */
export interface IkResult {
  q: Float64Array;
  status: "converged" | "near_singular" | "unreachable" | "budget";
  /** The status in a sentence, for people. */
  message: string;
  iterations: number;
  /** Position error left at `q` (m). */
  errPos: number;
  /** Rotation error left at `q` (rad). */
  errRot: number;
}

/** `version()`: LinkLab's version, and the version of this module's answers (their field
 * names and status keys; `linklab --version` says the same). */
export interface Version {
  version: string;
  outputFormat: number;
}

/** The design's trajectory planned (`robot.plan()`): k samples of n joints, each sample's row
 * of n numbers one after another. */
export interface Plan {
  dof: number;
  /** Sample times (s), length k. */
  t: Float64Array;
  /** Joint positions (rad or m), k × n. */
  q: Float64Array;
  /** Joint velocities, k × n. */
  qd: Float64Array;
  /** Joint accelerations, k × n. */
  qdd: Float64Array;
  /** Joint torques (N·m or N) by RNE with the design's gravity and friction, k × n. */
  tau: Float64Array;
  /** One per way-point, as `linklab plan` writes it: how it ended (a key, and in words) and
   * the errors left (m, rad). */
  waypoints: {
    status: "converged" | "near_singular" | "unreachable" | "no_solution" | "outside_limits";
    message: string;
    errPos: number;
    errRot: number;
  }[];
}
"#;

/// An `Error` with `message` and a `messages` array (one entry per problem).
fn error(messages: &[String]) -> JsValue {
    let e = Error::new(&messages.join("\n"));
    let list: Array = messages.iter().map(|m| JsValue::from_str(m)).collect();
    // Setting a property of a fresh Error cannot fail.
    let _ = Reflect::set(&e, &"messages".into(), &list);
    e.into()
}

fn fail(message: String) -> JsValue {
    error(&[message])
}

/// Sets `key` of `object` (a fresh plain object: cannot fail).
fn set(object: &Object, key: &str, value: impl Into<JsValue>) {
    let _ = Reflect::set(object, &key.into(), &value.into());
}

/// Rows of n numbers, one after another, as one array.
fn flat(rows: &[Vec<f64>]) -> Float64Array {
    Float64Array::from(rows.concat().as_slice())
}

fn plan_object(n: usize, p: &PlannedTrajectory) -> Object {
    let out = Object::new();
    set(&out, "dof", n as f64);
    set(&out, "t", Float64Array::from(p.samples.t.as_slice()));
    set(&out, "q", flat(&p.samples.q));
    set(&out, "qd", flat(&p.samples.qd));
    set(&out, "qdd", flat(&p.samples.qdd));
    set(&out, "tau", flat(&p.tau));
    let waypoints: Array = p
        .waypoints
        .iter()
        .map(|w| {
            let o = Object::new();
            set(&o, "status", w.status.key());
            set(&o, "message", w.status.words());
            set(&o, "errPos", w.err_pos_m);
            set(&o, "errRot", w.err_rot_rad);
            JsValue::from(o)
        })
        .collect();
    set(&out, "waypoints", waypoints);
    out
}

/// A serial-link arm from a LinkLab design file.
#[wasm_bindgen]
pub struct Robot {
    session: Session,
}

/// LinkLab's version and the version of the JSON-like answers of this module (as `linklab
/// --version` says them): `{ version: "0.1.0", outputFormat: 2 }`.
#[wasm_bindgen(unchecked_return_type = "Version")]
pub fn version() -> JsValue {
    let out = Object::new();
    set(&out, "version", env!("CARGO_PKG_VERSION"));
    set(&out, "outputFormat", linklab_kin::OUTPUT_FORMAT);
    out.into()
}

#[wasm_bindgen]
impl Robot {
    /// The design in `text` (the JSON of "Export JSON" or `linklab` design files). Throws an
    /// `Error` whose `messages` lists every problem found, each naming its field.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: &str) -> Result<Robot, JsValue> {
        Session::from_json(text)
            .map(|session| Robot { session })
            .map_err(|m| error(&m))
    }

    /// Number of joints.
    #[wasm_bindgen(getter)]
    pub fn dof(&self) -> usize {
        self.session.dof()
    }

    /// The tool pose in the world frame at joint values `q` (rad or m): 16 numbers, row-major.
    pub fn fk(&mut self, q: &[f64]) -> Result<Vec<f64>, JsValue> {
        self.session.fk(q).map_err(fail)
    }

    /// The world-frame Jacobian at `q` (rows vx vy vz wx wy wz): 6 × n, row-major.
    pub fn jacobian(&mut self, q: &[f64]) -> Result<Vec<f64>, JsValue> {
        self.session.jacobian(q).map_err(fail)
    }

    /// Joint values for the tool pose `T` (16 numbers, row-major), from `q0` (default: the middle
    /// of each joint's range).
    #[wasm_bindgen(unchecked_return_type = "IkResult")]
    pub fn ik(&mut self, t: &[f64], q0: Option<Vec<f64>>) -> Result<JsValue, JsValue> {
        let r = self.session.ik(t, q0.as_deref()).map_err(fail)?;
        let out = Object::new();
        set(&out, "q", Float64Array::from(r.q.as_slice()));
        set(&out, "status", r.status.as_str());
        set(&out, "message", r.status.message());
        set(&out, "iterations", r.iterations as f64);
        set(&out, "errPos", r.pos_err_m);
        set(&out, "errRot", r.rot_err_rad);
        Ok(out.into())
    }

    /// Joint torques (N·m or N) for positions, velocities and accelerations, by recursive
    /// Newton–Euler with the design's gravity, friction and motor inertia.
    pub fn rne(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>, JsValue> {
        self.session.rne(q, qd, qdd).map_err(fail)
    }

    /// The joint-space inertia matrix at `q`: n × n, row-major.
    pub fn inertia(&mut self, q: &[f64]) -> Result<Vec<f64>, JsValue> {
        self.session.inertia(q).map_err(fail)
    }

    /// The design's trajectory (its `"trajectory"`), planned from the home configuration.
    #[wasm_bindgen(unchecked_return_type = "Plan")]
    pub fn plan(&self) -> Result<JsValue, JsValue> {
        let p = self.session.plan().map_err(fail)?;
        Ok(plan_object(self.session.dof(), &p).into())
    }
}
