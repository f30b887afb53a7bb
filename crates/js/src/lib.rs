//! LinkLab's core as a JavaScript ES module (`bash scripts/build-js.sh` writes it to
//! `pkg/`). Units are SI and radians; matrices are `Float64Array`s, row-major.
//!
//! ```js
//! import init, { Robot } from './pkg/linklab.js';
//! await init();
//! const robot = Robot.fromJson(designText); // throws an Error whose .issues lists every problem
//! const T = robot.fk([0, 0.5, 0, 0, 0, 0]);  // Float64Array(16), the tool pose
//! const ik = robot.request('ik', { T: [[1, 0, 0, 0.4], [0, 1, 0, 0.1], [0, 0, 1, 0.5], [0, 0, 0, 1]] });
//! robot.free();
//! ```
//!
//! `robot.request(op, request)` answers every operation of `linklab_kin::api` (what `linklab
//! OP` answers, the same fields in camelCase); the methods `fk`, `jacobian`, `ik`, `rne`,
//! `inertia` and `plan` are shortcuts with typed arrays. Every bad argument throws an `Error`
//! whose `issues` are `{path, message}` (never a panic): a wrong number of joint values, a NaN,
//! a pose that is not a rigid transform, a design without a trajectory to plan.

mod keys;

use js_sys::{Array, Error, Float64Array, Object, Reflect};
use linklab_kin::api::{self, Api, AtQ, IkRequest, Op, PlanRequest, RneRequest};
use linklab_kin::ValidationError;
use serde_json::Value;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** One problem with a design or a request: the field (`q[2]`, `links[3].alpha`, empty for
 * the whole) and what is wrong with it. Every Error this module throws has `issues`. */
export interface Issue {
  path: string;
  message: string;
}

/** What `robot.ik` found. `status`: "converged" and "near_singular" reach the target (within
 * 1e-6 m and 1e-6 rad by default); "unreachable" and "budget" do not, and then `q` is the
 * closest configuration found. */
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
 * names, status keys and error shape; `linklab --version` says the same). */
export interface Version {
  version: string;
  outputFormat: number;
}

/** The operations of `robot.request(op, request)`: those of `linklab OP` (docs/cli.md lists
 * each one's fields; here in camelCase). */
export type Op = "fk" | "jacobian" | "ik" | "rne" | "inertia" | "gravload" | "coriolis" | "fdyn"
  | "jtraj" | "ctraj" | "plan" | "program" | "simulate" | "convert" | "urdf_export" | "export_rtb"
  | "ik_all";

/** How a way-point ended (a key, and in words) and the errors left (m, rad). */
export interface WaypointResult {
  status: "converged" | "near_singular" | "unreachable" | "no_solution" | "outside_limits";
  message: string;
  errPos: number;
  errRot: number;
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
  /** One per way-point, as `linklab plan` writes it. */
  waypoints: WaypointResult[];
}
"#;

/// An `Error` whose `message` lists every issue and whose `issues` are `{path, message}`
/// (paths in JavaScript's names).
fn thrown(e: ValidationError) -> JsValue {
    let issues: Vec<_> = (e.issues.into_iter())
        .map(|mut i| {
            i.path = keys::camel_path(&i.path);
            i
        })
        .collect();
    let text: Vec<String> = issues.iter().map(ToString::to_string).collect();
    let error = Error::new(&text.join("\n"));
    set(&error, "issues", js_of(&serde_json::json!(issues)));
    error.into()
}

/// Sets `key` of `object` (a fresh object: cannot fail).
fn set(object: &Object, key: &str, value: impl Into<JsValue>) {
    let _ = Reflect::set(object, &key.into(), &value.into());
}

/// Rows of numbers, one after another.
fn flat<const C: usize>(rows: &[[f64; C]]) -> Vec<f64> {
    rows.concat()
}

/// A JavaScript value as JSON (undefined and functions are refused).
fn json_of(value: &JsValue) -> Result<Value, ValidationError> {
    let text = js_sys::JSON::stringify(value)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| ValidationError::single("", "a request must be a plain object"))?;
    serde_json::from_str(&text).map_err(|e| ValidationError::single("", e.to_string()))
}

/// A JSON tree as a JavaScript value.
fn js_of(value: &Value) -> JsValue {
    js_sys::JSON::parse(&value.to_string()).expect("serde_json writes JSON")
}

/// LinkLab's version and the version of the answers of this module (as `linklab --version`
/// says them): `{ version: "0.1.0", outputFormat: 3 }`.
#[wasm_bindgen(unchecked_return_type = "Version")]
pub fn version() -> JsValue {
    let out = Object::new();
    set(&out, "version", env!("CARGO_PKG_VERSION"));
    set(&out, "outputFormat", linklab_kin::OUTPUT_FORMAT);
    out.into()
}

/// The serial chain of a URDF file's text as a design, as `linklab urdf import` reads it:
/// `{ design (a design file's JSON tree), chain: [link names], warnings: [sentences] }`.
/// `tip` ends the chain (default: the end of the longest chain).
#[wasm_bindgen(js_name = urdfImport)]
pub fn urdf_import(urdf: String, tip: Option<String>) -> Result<JsValue, JsValue> {
    let reply = api::urdf_import(&api::UrdfImportRequest { urdf, tip }).map_err(thrown)?;
    let value = serde_json::to_value(reply).expect("a reply always serialises");
    Ok(js_of(&keys::rename_keys(value, keys::camel)))
}

/// A serial-link arm from a LinkLab design file.
#[wasm_bindgen]
pub struct Robot {
    api: Api,
}

#[wasm_bindgen]
impl Robot {
    /// The design in `text` (the JSON of "Export JSON" or `linklab` design files). Throws an
    /// `Error` whose `issues` lists every problem found, each naming its field.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: &str) -> Result<Robot, JsValue> {
        Api::from_json(text)
            .map(|api| Robot { api })
            .map_err(thrown)
    }

    /// Number of joints.
    #[wasm_bindgen(getter)]
    pub fn dof(&self) -> usize {
        self.api.model().dof()
    }

    /// Answers `request` for operation `op` as `linklab OP` does (docs/cli.md), with the same
    /// fields in camelCase: `robot.request('ik', { T, q0 })` → `{ q, status, message,
    /// iterations, errPos, errRot }`.
    #[wasm_bindgen(unchecked_return_type = "any")]
    pub fn request(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Op")] op: &str,
        #[wasm_bindgen(unchecked_param_type = "object")] request: JsValue,
    ) -> Result<JsValue, JsValue> {
        let op = Op::parse(op).ok_or_else(|| {
            thrown(ValidationError::single(
                "op",
                format!("unknown operation {op:?}"),
            ))
        })?;
        let request = json_of(&request).map_err(thrown)?;
        let reply = (self.api)
            .call(op, keys::rename_keys(request, keys::snake))
            .map_err(thrown)?;
        Ok(js_of(&keys::rename_keys(reply.to_value(), keys::camel)))
    }

    /// The tool pose in the world frame at joint values `q` (rad or m): 16 numbers, row-major.
    pub fn fk(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] q: Vec<f64>,
    ) -> Result<Vec<f64>, JsValue> {
        let reply = self.api.fk(&AtQ { q }).map_err(thrown)?;
        Ok(flat(&reply.t_world_tool))
    }

    /// The world-frame Jacobian at `q` (rows vx vy vz wx wy wz): 6 × n, row-major.
    pub fn jacobian(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] q: Vec<f64>,
    ) -> Result<Vec<f64>, JsValue> {
        let reply = self.api.jacobian(&AtQ { q }).map_err(thrown)?;
        Ok(reply.jacob0.concat())
    }

    /// Joint values for the tool pose `T` (16 numbers, row-major), from `q0` (default: the middle
    /// of each joint's range).
    #[wasm_bindgen(unchecked_return_type = "IkResult")]
    pub fn ik(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] t: &[f64],
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number> | undefined")] q0: Option<
            Vec<f64>,
        >,
    ) -> Result<JsValue, JsValue> {
        if t.len() != 16 {
            return Err(thrown(ValidationError::single(
                "T",
                format!(
                    "has {} values; a pose is 16 (a 4 × 4 matrix, row-major)",
                    t.len()
                ),
            )));
        }
        let mut rows = [[0.0; 4]; 4];
        for (i, x) in t.iter().enumerate() {
            rows[i / 4][i % 4] = *x;
        }
        let request = IkRequest {
            t_world_tool: rows,
            q0,
            mask: None,
        };
        let r = self.api.ik(&request).map_err(thrown)?;
        let out = Object::new();
        set(&out, "q", Float64Array::from(r.q.as_slice()));
        set(&out, "status", r.status);
        set(&out, "message", r.message);
        set(&out, "iterations", r.iterations as f64);
        set(&out, "errPos", r.err_pos);
        set(&out, "errRot", r.err_rot);
        Ok(out.into())
    }

    /// Joint torques (N·m or N) for positions, velocities and accelerations, by recursive
    /// Newton–Euler with the design's gravity, friction and motor inertia.
    pub fn rne(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] q: Vec<f64>,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] qd: Vec<f64>,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] qdd: Vec<f64>,
    ) -> Result<Vec<f64>, JsValue> {
        let request = RneRequest {
            q,
            qd,
            qdd,
            gravity: None,
        };
        Ok(self.api.rne(&request).map_err(thrown)?.tau)
    }

    /// The joint-space inertia matrix at `q` (kg·m², kg): n × n, row-major.
    pub fn inertia(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] q: Vec<f64>,
    ) -> Result<Vec<f64>, JsValue> {
        Ok(self.api.inertia(&AtQ { q }).map_err(thrown)?.m.concat())
    }

    /// The design's trajectory (its `"trajectory"`), planned from the home configuration.
    #[wasm_bindgen(unchecked_return_type = "Plan")]
    pub fn plan(&mut self) -> Result<JsValue, JsValue> {
        let p = self.api.plan(&PlanRequest::default()).map_err(thrown)?;
        let column = |f: fn(&api::PlanSample) -> &Vec<f64>| -> Float64Array {
            let all: Vec<f64> = p
                .samples
                .iter()
                .flat_map(|s| f(s).iter().copied())
                .collect();
            Float64Array::from(all.as_slice())
        };
        let out = Object::new();
        set(&out, "dof", self.dof() as f64);
        let t: Vec<f64> = p.samples.iter().map(|s| s.t).collect();
        set(&out, "t", Float64Array::from(t.as_slice()));
        set(&out, "q", column(|s| &s.q));
        set(&out, "qd", column(|s| &s.qd));
        set(&out, "qdd", column(|s| &s.qdd));
        set(&out, "tau", column(|s| &s.tau));
        let waypoints: Array = (p.waypoints.iter())
            .map(|w| {
                let o = Object::new();
                set(&o, "status", w.status);
                set(&o, "message", w.message);
                set(&o, "errPos", w.err_pos);
                set(&o, "errRot", w.err_rot);
                JsValue::from(o)
            })
            .collect();
        set(&out, "waypoints", waypoints);
        Ok(out.into())
    }
}
