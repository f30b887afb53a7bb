//! The compact share encoding used in the app's share URLs: a design plus joint values, as
//! compact JSON with every default left out, deflated and written in base64url behind a format
//! tag (`1.`), so the encoding can evolve and old links keep opening.
//!
//! Lossless: numbers are written in their shortest round-trip form and parsed exactly, so the
//! decoded design equals the original bit for bit.

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use serde_json::{Map, Value};

use crate::codec::{robot_from_value, robot_to_value};
use crate::model::{default_qlim, Robot, DEFAULT_GRAVITY};
use crate::validate::ValidationError;

/// Tag of the current encoding.
pub const TAG: &str = "1.";
/// Longest fragment accepted (characters): far above any real arm, small enough to be safe.
pub const MAX_FRAGMENT_CHARS: usize = 64 * 1024;
/// Largest decompressed payload accepted (bytes): bounds a deflate bomb.
pub const MAX_PAYLOAD_BYTES: usize = 1 << 20;

/// A shared design and the joint values it was shared at.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    pub robot: Robot,
    /// Joint values (rad or m); `None` means home.
    pub q: Option<Vec<f64>>,
}

/// Encodes a design (and joint values) as a URL-fragment-safe string.
pub fn encode(robot: &Robot, q: Option<&[f64]>) -> String {
    let mut v = robot_to_value(robot);
    strip_defaults(&mut v);
    if let Some(q) = q.filter(|q| *q != robot.q_home().as_slice()) {
        v["q"] = Value::from(q.to_vec());
    }
    let json = serde_json::to_vec(&v).expect("a JSON tree always prints");
    let packed = miniz_oxide::deflate::compress_to_vec(&json, 10);
    format!("{TAG}{}", URL_SAFE_NO_PAD.encode(packed))
}

/// Decodes a fragment made by [`encode`]. A tampered, truncated or oversized fragment gives a
/// clear error and nothing else.
pub fn decode(fragment: &str) -> Result<Shared, ValidationError> {
    let bad = |m: String| ValidationError::single("link", m);
    let fragment = fragment.trim();
    if fragment.len() > MAX_FRAGMENT_CHARS {
        return Err(bad(format!("the link is {} characters long; the limit is {MAX_FRAGMENT_CHARS}", fragment.len())));
    }
    let Some(body) = fragment.strip_prefix(TAG) else {
        let tag = fragment.split('.').next().unwrap_or("");
        return Err(bad(if fragment.contains('.') && tag.chars().all(|c| c.is_ascii_digit()) {
            format!("this link was made by a newer LinkLab (encoding {tag}); this one reads encoding 1")
        } else {
            "this is not a LinkLab design link (it has no format tag)".into()
        }));
    };
    let packed = URL_SAFE_NO_PAD
        .decode(body)
        .map_err(|e| bad(format!("the link is damaged (not base64url: {e}); was it cut short when copied?")))?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_PAYLOAD_BYTES)
        .map_err(|_| bad("the link is damaged or truncated (its compressed data does not unpack)".into()))?;
    let mut v: Value = serde_json::from_slice(&json).map_err(|e| bad(format!("the link's contents are damaged ({e})")))?;
    let q = match v.as_object_mut().and_then(|o| o.remove("q")) {
        None => None,
        Some(Value::Array(items)) => Some(
            items
                .iter()
                .map(|x| x.as_f64().filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| ValidationError::single("q", "joint values must be finite numbers"))?,
        ),
        Some(_) => return Err(ValidationError::single("q", "joint values must be an array of numbers")),
    };
    let robot = robot_from_value(&v)?;
    if let Some(q) = &q {
        if q.len() != robot.links.len() {
            return Err(ValidationError::single("q", format!("{} joint values for {} links", q.len(), robot.links.len())));
        }
    }
    Ok(Shared { robot, q })
}

/// Removes every field whose value the codec would default to anyway.
fn strip_defaults(v: &mut Value) {
    let Some(obj) = v.as_object_mut() else { return };
    drop_if(obj, "convention", &Value::from("standard"));
    drop_if(obj, "gravity", &Value::from(DEFAULT_GRAVITY.to_vec()));
    drop_if(obj, "base", &Value::Null);
    drop_if(obj, "tool", &Value::Null);
    drop_if(obj, "name", &Value::from(""));
    if let Some(Value::Array(links)) = obj.get_mut("links") {
        for link in links.iter_mut().filter_map(Value::as_object_mut) {
            let joint = if link.get("joint") == Some(&Value::from("prismatic")) {
                crate::JointType::Prismatic
            } else {
                crate::JointType::Revolute
            };
            drop_if(link, "joint", &Value::from("revolute"));
            for key in ["a", "alpha", "d", "theta", "offset", "mass", "motor_inertia", "viscous"] {
                drop_if(link, key, &Value::from(0.0));
            }
            drop_if(link, "gear_ratio", &Value::from(1.0));
            drop_if(link, "com", &Value::from(vec![0.0; 3]));
            drop_if(link, "coulomb", &Value::from(vec![0.0; 2]));
            drop_if(link, "inertia", &serde_json::json!([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]));
            drop_if(link, "qlim", &Value::from(default_qlim(joint).to_vec()));
            // Home defaults to 0 when 0 is within the limits (see the codec).
            drop_if(link, "home", &Value::from(0.0));
        }
    }
}

fn drop_if(obj: &mut Map<String, Value>, key: &str, default: &Value) {
    if obj.get(key).is_some_and(|v| values_equal(v, default)) {
        obj.remove(key);
    }
}

/// JSON equality that treats 0 and 0.0 (and -0.0 as distinct from 0.0) by numeric bits.
fn values_equal(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64().map(f64::to_bits) == y.as_f64().map(f64::to_bits),
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| values_equal(p, q)),
        _ => a == b,
    }
}
