//! What each operation reads: one serde type per request, every field named as docs/cli.md
//! names it (snake_case; matrices by their symbol), unknown fields refused.

use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;

use crate::pose::Pose;
use crate::pose::{has_affine_last_row, has_rotation_block, pose_from_rows};
use crate::validate::ValidationError;

/// A 4 × 4 homogeneous transform, row by row (m).
pub type Rows4 = [[f64; 4]; 4];

/// `fk`, `jacobian`, `inertia`, `gravload`: the joint values (rad or m).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtQ {
    pub q: Vec<f64>,
}

/// `ik`: the tool pose `T` in the world frame, the start `q0` (default: the middle of each
/// joint's range) and which of `[x y z rx ry rz]` count (`mask`, default all).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IkRequest {
    #[serde(rename = "T")]
    pub t_world_tool: Rows4,
    #[serde(default)]
    pub q0: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "mask")]
    pub mask: Option<[bool; 6]>,
}

/// `ik_all` (`linklab ik --all`): every solution of the tool pose `T` within the joint limits,
/// nearest `q0` first (default: the middle of each joint's range), from `starts` random starts
/// besides `q0` and the flips of each solution found (default 64).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IkAllRequest {
    #[serde(rename = "T")]
    pub t_world_tool: Rows4,
    #[serde(default)]
    pub q0: Option<Vec<f64>>,
    #[serde(default)]
    pub starts: Option<usize>,
}

/// `rne`: positions, velocities (per s) and accelerations (per s²); `gravity` (m/s², world
/// frame) replaces the design's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RneRequest {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
}

/// `coriolis`: positions and velocities.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoriolisRequest {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
}

/// `fdyn`: positions, velocities and joint torques (N·m or N).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FdynRequest {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub tau: Vec<f64>,
}

/// `jtraj`: a quintic joint move from `q0` to `qf` sampled at the times `t` (s).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JtrajRequest {
    pub q0: Vec<f64>,
    pub qf: Vec<f64>,
    pub t: Vec<f64>,
}

/// `ctraj`: a straight Cartesian move from pose `T0` to `Tf` at the times `t` (s), solved by
/// IK from `q0` (default: the middle of each joint's range).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CtrajRequest {
    #[serde(rename = "T0")]
    pub t0: Rows4,
    #[serde(rename = "Tf")]
    pub tf: Rows4,
    pub t: Vec<f64>,
    #[serde(default)]
    pub q0: Option<Vec<f64>>,
}

/// `plan`: the design's trajectory, from `q0` (default: the design's home).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q0: Option<Vec<f64>>,
}

/// `program`: the robot program `program` (default: the design's own) run from `q0` (default:
/// the design's home).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramRequest {
    #[serde(default)]
    pub program: Option<String>,
    #[serde(default)]
    pub q0: Option<Vec<f64>>,
}

/// `convert`: the same arm in another form.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvertRequest {
    pub to: ConvertTo,
}

/// A design's form: standard DH, or the general link form (origin, axis).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvertTo {
    Dh,
    General,
}

/// `urdf_export`, `export_rtb`: nothing but the design.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportRequest {}

/// `urdf_import`: a URDF file's text, and the chain's last link (default: the end of the
/// longest chain).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrdfImportRequest {
    pub urdf: String,
    #[serde(default)]
    pub tip: Option<String>,
}

/// `workspace` (the app's compute worker): how many random configurations to sample, the
/// seed of their generator, and at most how many vertices the cloud may have (default: all).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceRequest {
    pub samples: usize,
    #[serde(default = "one")]
    pub seed: u64,
    #[serde(default)]
    pub max_vertices: Option<usize>,
}

fn one() -> u64 {
    1
}

/// Reads request `T` from a JSON tree; an error names the field (`q[2]`, `T[0]`), or is about
/// the whole request (empty path).
pub fn parse<T: serde::de::DeserializeOwned>(request: Value) -> Result<T, ValidationError> {
    if !request.is_object() {
        return Err(ValidationError::single(
            "",
            "a request must be a JSON object",
        ));
    }
    // Kept to quote a value of the wrong type: serde's own message quotes it with `Debug`,
    // which the web builds compile to nothing (scripts/trunk.sh).
    let original = request.clone();
    serde_path_to_error::deserialize(request).map_err(|e| {
        let path = match e.path().to_string() {
            p if p == "." => String::new(),
            p => p,
        };
        let message = e.inner().to_string();
        let message = match message
            .strip_prefix("invalid type: ")
            .and_then(|m| m.split_once(", expected "))
        {
            // A NaN or ±∞ from JavaScript arrives as null.
            Some(("null", "f64")) => "not a finite number".to_string(),
            Some((_, expected)) => match value_at(&original, e.path()) {
                Some(found) => format!("expected {expected}, found {found}"),
                None => format!("expected {expected}"),
            },
            None => message,
        };
        ValidationError::single(path, message)
    })
}

/// The value at `path` in `value`.
fn value_at<'v>(value: &'v Value, path: &serde_path_to_error::Path) -> Option<&'v Value> {
    use serde_path_to_error::Segment;
    path.iter().try_fold(value, |v, segment| match segment {
        Segment::Seq { index } => v.get(index),
        Segment::Map { key } => v.get(key),
        _ => None,
    })
}

/// `[x y z rx ry rz]` as six booleans, each `true`/`false` or `1`/`0`.
fn mask<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[bool; 6]>, D::Error> {
    use serde::de::Error;
    let Some(items) = Option::<Vec<Value>>::deserialize(d)? else {
        return Ok(None);
    };
    if items.len() != 6 {
        return Err(D::Error::custom(format!(
            "has {} flags; a mask is 6, for [x y z rx ry rz]",
            items.len()
        )));
    }
    let mut out = [true; 6];
    for (i, v) in items.iter().enumerate() {
        out[i] = match v {
            Value::Bool(b) => *b,
            Value::Number(x) if matches!(x.as_f64(), Some(0.0 | 1.0)) => x.as_f64() == Some(1.0),
            _ => return Err(D::Error::custom(format!("[{i}] must be true/false or 1/0"))),
        };
    }
    Ok(Some(out))
}

/// Checks that `values`, the field `path`, holds one finite number per joint of `n`.
pub fn joints(path: &str, values: &[f64], n: usize) -> Result<(), ValidationError> {
    if values.len() != n {
        return Err(ValidationError::single(
            path,
            format!("has {} values; the robot has {n} joints", values.len()),
        ));
    }
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(ValidationError::single(
            format!("{path}[{i}]"),
            "not a finite number",
        )),
        None => Ok(()),
    }
}

/// The rigid transform in `rows`, the field `path`.
pub fn pose(path: &str, rows: &Rows4) -> Result<Pose, ValidationError> {
    for (r, row) in rows.iter().enumerate() {
        if let Some(c) = row.iter().position(|x| !x.is_finite()) {
            return Err(ValidationError::single(
                format!("{path}[{r}][{c}]"),
                "not a finite number",
            ));
        }
    }
    if !has_rotation_block(rows) || !has_affine_last_row(rows) {
        return Err(ValidationError::single(
            path,
            "not a rigid transform (a proper rotation block, last row 0 0 0 1)",
        ));
    }
    Ok(pose_from_rows(rows))
}

/// Sample times (s): 1 to 1,000,000 of them, non-negative and non-decreasing.
pub fn times(path: &str, t: &[f64]) -> Result<(), ValidationError> {
    if t.is_empty() || t.len() > 1_000_000 {
        return Err(ValidationError::single(
            path,
            "must hold 1 to 1,000,000 sample times",
        ));
    }
    if let Some(i) = t.iter().position(|x| !x.is_finite()) {
        return Err(ValidationError::single(
            format!("{path}[{i}]"),
            "not a finite number",
        ));
    }
    if t[0] < 0.0 || t.windows(2).any(|w| w[1] < w[0]) {
        return Err(ValidationError::single(
            path,
            "must be non-negative and non-decreasing (seconds)",
        ));
    }
    Ok(())
}
