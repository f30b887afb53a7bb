//! The design file's JSON Schema (draft 2020-12), as `linklab schema` prints it: built from the
//! codec's own field lists and the link fields' type ([`LinkField`], matched exhaustively), with
//! each field's type, unit and default. A field the codec reads that the schema leaves out (or
//! the other way round) fails this module's tests; that every preset and fixture validates is
//! checked with an independent validator (tests/e2e/schema.spec.mjs, Ajv).

use serde_json::{json, Map, Value};

use crate::codec::{fields, FORMAT, VERSION};
use crate::robot::{Interp, LinkField, ViewSettings, DEFAULT_GRAVITY, DEFAULT_RATE_HZ};
use crate::validate::{MAX_LINKS, MAX_OBJECTS, MAX_PROGRAM_CHARS};

fn with(mut schema: Value, description: &str) -> Value {
    schema["description"] = Value::from(description);
    schema
}

fn number(description: &str) -> Value {
    with(json!({"type": "number"}), description)
}

/// `n` numbers.
fn numbers(n: usize, description: &str) -> Value {
    with(
        json!({"type": "array", "items": {"type": "number"}, "minItems": n, "maxItems": n}),
        description,
    )
}

/// An `n` × `n` matrix as `n` rows.
fn matrix(n: usize, description: &str) -> Value {
    with(
        json!({"type": "array", "items": numbers(n, "a row"), "minItems": n, "maxItems": n}),
        description,
    )
}

fn string(description: &str) -> Value {
    with(json!({"type": "string"}), description)
}

fn color(description: &str) -> Value {
    with(
        json!({"type": "string", "pattern": "^#[0-9a-fA-F]{6}$"}),
        description,
    )
}

/// `schema`, or `null` (the codec reads null as "not given").
fn or_null(schema: Value) -> Value {
    json!({"anyOf": [schema, {"type": "null"}]})
}

/// An object of exactly the fields `keys`, each described by `field(key)`.
fn object(
    description: &str,
    keys: &[&str],
    required: &[&str],
    mut field: impl FnMut(&str) -> Value,
) -> Value {
    let properties: Map<String, Value> = keys.iter().map(|k| (k.to_string(), field(k))).collect();
    json!({
        "type": "object",
        "description": description,
        "properties": properties,
        "required": required,
        "additionalProperties": false,
    })
}

/// A link field's schema: its type, unit and default.
fn link_field(f: LinkField) -> Value {
    match f {
        LinkField::Name => string("the link's name (default \"L1\", \"L2\", … by its place)"),
        LinkField::Joint => with(
            json!({"enum": ["revolute", "prismatic"], "default": "revolute"}),
            "the joint's kind",
        ),
        LinkField::A => number("DH link length a (m), default 0"),
        LinkField::Alpha => number("DH link twist α (rad), default 0"),
        LinkField::D => number("DH link offset d (m; a prismatic joint's variable), default 0"),
        LinkField::Theta => {
            number("DH joint angle θ (rad; a revolute joint's variable), default 0")
        }
        LinkField::Offset => {
            number("added to the joint variable (rad or m) before the DH transform, default 0")
        }
        LinkField::Qlim => numbers(
            2,
            "joint limits [min, max] (rad or m); default [-π, π] revolute, [-1, 1] prismatic",
        ),
        LinkField::Home => number(
            "the joint's home value (rad or m); default 0 if within the limits, else their middle",
        ),
        LinkField::Mass => number("link mass (kg), default 0"),
        LinkField::Com => numbers(3, "centre of mass in the link frame (m), default [0, 0, 0]"),
        LinkField::Inertia => matrix(
            3,
            "inertia about the centre of mass, link-frame axes (kg·m²), row-major; default 0",
        ),
        LinkField::MotorInertia => number("motor rotor inertia Jm (kg·m²), default 0"),
        LinkField::GearRatio => number("gear ratio G (motor to link), default 1"),
        LinkField::Viscous => number("viscous friction B (N·m·s/rad or N·s/m), default 0"),
        LinkField::Coulomb => numbers(
            2,
            "Coulomb friction [positive, negative direction] (N·m or N), default [0, 0]",
        ),
        LinkField::Color => or_null(color("drawing colour; default: the palette's by place")),
        LinkField::Radius => {
            or_null(number("drawn radius (m); default: from the arm's size"))
        }
        LinkField::TauMax => or_null(number(
            "actuator torque (N·m) or force (N) limit, for plans and simulation; default none",
        )),
        LinkField::Origin => or_null(object(
            "general link form: the joint's origin in the parent frame (URDF <origin>); in place of a, alpha, d, theta",
            fields::ORIGIN,
            &[],
            |k| match k {
                "xyz" => numbers(3, "translation (m), default [0, 0, 0]"),
                _ => numbers(3, "roll, pitch, yaw (rad, R = Rz Ry Rx), default [0, 0, 0]"),
            },
        )),
        LinkField::Axis => or_null(numbers(
            3,
            "general link form: the joint axis in the joint frame (a unit vector), default z",
        )),
    }
}

/// A solid's size fields.
fn size_field(key: &str) -> Value {
    match key {
        "size" => numbers(3, "box edge lengths x, y, z (m)"),
        "radius" => number("radius (m)"),
        _ => number("cylinder height along its z (m)"),
    }
}

/// The fields an object or a visual shares.
fn placed_field(key: &str) -> Value {
    match key {
        "xyz" => numbers(3, "centre (m), default [0, 0, 0]"),
        "rpy" => numbers(3, "roll, pitch, yaw (rad, R = Rz Ry Rx), default [0, 0, 0]"),
        "color" => color("colour; default: the scene's"),
        "name" => string("its name"),
        "mass" => number("mass (kg), added to the tool's load while gripped; default 0"),
        "frame" => with(
            json!({"type": "integer", "minimum": 0, "default": 0}),
            "the frame it moves with: 0 the base, k link k's",
        ),
        "mesh" => {
            string("a triangle mesh (STL) as the URDF names it (package://… or a relative path)")
        }
        "scale" => numbers(3, "the mesh's scale per axis, default [1, 1, 1]"),
        key => size_field(key),
    }
}

/// One schema per solid shape, for items with the fields `base` besides the shape's.
fn solids(description: &str, base: &[&str]) -> Vec<Value> {
    ["box", "cylinder", "sphere"]
        .into_iter()
        .map(|shape| {
            let keys = [base, fields::shape(shape)].concat();
            object(
                &format!("{description}: a {shape} (its sizes default to 0.1 m across)"),
                &keys,
                &["shape"],
                |k| match k {
                    "shape" => json!({"const": shape}),
                    k => placed_field(k),
                },
            )
        })
        .collect()
}

fn waypoint() -> Value {
    let mut w = object(
        "a timed way-point: joint values q, or a tool pose xyz + rpy, or a tool matrix T",
        fields::WAYPOINT,
        &["t"],
        |k| match k {
            "t" => number("time (s)"),
            "q" => with(
                json!({"type": "array", "items": {"type": "number"}}),
                "joint values (rad or m), one per joint",
            ),
            "xyz" => numbers(3, "tool position in the world (m)"),
            "rpy" => numbers(3, "tool roll, pitch, yaw in the world (rad)"),
            "T" => matrix(4, "the tool pose in the world as a 4×4 matrix (m)"),
            _ => with(
                json!({"enum": Interp::ALL.map(Interp::key), "default": Interp::default().key()}),
                "how the motion into this way-point is interpolated",
            ),
        },
    );
    w["oneOf"] = json!([
        {"required": ["q"], "not": {"anyOf": [{"required": ["xyz"]}, {"required": ["rpy"]}, {"required": ["T"]}]}},
        {"required": ["xyz", "rpy"], "not": {"anyOf": [{"required": ["q"]}, {"required": ["T"]}]}},
        {"required": ["T"], "not": {"anyOf": [{"required": ["q"]}, {"required": ["xyz"]}, {"required": ["rpy"]}]}},
    ]);
    w
}

/// The JSON Schema of a `linklab.robot` design file.
pub fn design_schema() -> Value {
    let view = ViewSettings::default();
    let link = object(
        "a link: its joint, DH parameters (or origin and axis), limits, dynamics and display",
        &LinkField::ALL.map(LinkField::key),
        &[],
        |k| {
            let f = LinkField::ALL
                .into_iter()
                .find(|f| f.key() == k)
                .expect("every key is a link field's");
            link_field(f)
        },
    );
    let mut root = object(
        "A LinkLab design: a serial arm, its scene and its plans.",
        fields::ROBOT,
        &["format", "version", "links"],
        |k| {
            match k {
            "format" => json!({"const": FORMAT}),
            "version" => with(
                json!({"type": "integer", "minimum": 1, "maximum": VERSION}),
                "the design-file version",
            ),
            "name" => string("the design's name, default empty"),
            "convention" => with(
                json!({"enum": ["standard", "modified", "general"], "default": "standard"}),
                "standard DH, modified DH (Craig), or the general link form (origin and axis, as URDF)",
            ),
            "gravity" => numbers(
                3,
                &format!("gravitational acceleration in the world (m/s²), default {DEFAULT_GRAVITY:?}"),
            ),
            "base" => or_null(matrix(4, "world → base transform (m), default identity")),
            "tool" => or_null(matrix(4, "last link → tool transform (m), default identity")),
            "links" => with(
                json!({"type": "array", "items": link, "maxItems": MAX_LINKS}),
                "the links from the base out, one per joint",
            ),
            "view" => or_null(object(
                "viewport colours",
                fields::VIEW,
                &[],
                |k| match k {
                    "background" => color(&format!("background, default {}", view.background)),
                    _ => color(&format!("ground grid, default {}", view.grid)),
                },
            )),
            "trajectory" => or_null(object(
                "timed way-points to plan a motion through",
                fields::TRAJECTORY,
                &["waypoints"],
                |k| match k {
                    "rate_hz" => number(&format!("samples per second, default {DEFAULT_RATE_HZ}")),
                    _ => json!({"type": "array", "items": waypoint()}),
                },
            )),
            "payload" => or_null(object(
                "a rigid load at the tool, in the tool frame",
                fields::PAYLOAD,
                &[],
                |k| match k {
                    "mass" => number("mass (kg), default 0"),
                    "com" => numbers(3, "centre of mass in the tool frame (m), default [0, 0, 0]"),
                    _ => matrix(3, "inertia about the centre of mass (kg·m²), default 0"),
                },
            )),
            "objects" => or_null(with(
                json!({"type": "array", "maxItems": MAX_OBJECTS, "items": {"oneOf": solids("an object in the scene", fields::OBJECT)}}),
                "solids in the scene for programs to pick and place",
            )),
            "program" => with(
                json!({"type": "string", "maxLength": MAX_PROGRAM_CHARS}),
                "the robot program (MoveJ, MoveL, Grip, …)",
            ),
            _ => {
                let mut kinds = solids("a visual", fields::VISUAL);
                kinds.push(object(
                    "a visual: a mesh",
                    fields::MESH_VISUAL,
                    &["mesh"],
                    placed_field,
                ));
                or_null(with(
                    json!({"type": "array", "items": {"oneOf": kinds}}),
                    "what the links look like (a URDF's <visual>s)",
                ))
            }
        }
        },
    );
    root["$schema"] = Value::from("https://json-schema.org/draft/2020-12/schema");
    root["title"] = Value::from("linklab.robot");
    root
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The property names of an object schema.
    fn keys(schema: &Value) -> Vec<String> {
        let mut k: Vec<String> = schema["properties"]
            .as_object()
            .expect("an object schema")
            .keys()
            .cloned()
            .collect();
        k.sort();
        k
    }

    fn sorted(list: &[&str]) -> Vec<String> {
        let mut k: Vec<String> = list.iter().map(|s| s.to_string()).collect();
        k.sort();
        k
    }

    #[test]
    fn the_schema_names_exactly_the_fields_the_codec_reads() {
        let s = design_schema();
        assert_eq!(keys(&s), sorted(fields::ROBOT));
        let link = &s["properties"]["links"]["items"];
        assert_eq!(keys(link), sorted(&LinkField::ALL.map(LinkField::key)));
        let inner = |v: &Value| v["anyOf"][0].clone();
        assert_eq!(keys(&inner(&s["properties"]["view"])), sorted(fields::VIEW));
        assert_eq!(
            keys(&inner(&s["properties"]["payload"])),
            sorted(fields::PAYLOAD)
        );
        let trajectory = inner(&s["properties"]["trajectory"]);
        assert_eq!(keys(&trajectory), sorted(fields::TRAJECTORY));
        assert_eq!(
            keys(&trajectory["properties"]["waypoints"]["items"]),
            sorted(fields::WAYPOINT)
        );
        assert_eq!(
            keys(&inner(&link["properties"]["origin"])),
            sorted(fields::ORIGIN)
        );
        let objects = &inner(&s["properties"]["objects"])["items"]["oneOf"];
        let visuals = &inner(&s["properties"]["visuals"])["items"]["oneOf"];
        for (k, shape) in ["box", "cylinder", "sphere"].into_iter().enumerate() {
            let with_shape = |base: &[&str]| sorted(&[base, fields::shape(shape)].concat());
            assert_eq!(keys(&objects[k]), with_shape(fields::OBJECT), "{shape}");
            assert_eq!(keys(&visuals[k]), with_shape(fields::VISUAL), "{shape}");
        }
        assert_eq!(keys(&visuals[3]), sorted(fields::MESH_VISUAL));
        // Every field is described (its unit or meaning), but the constants.
        let described = |v: &Value| {
            v.get("description").is_some() || v["anyOf"][0].get("description").is_some()
        };
        for (k, v) in link["properties"].as_object().unwrap() {
            assert!(described(v), "links[].{k} has no description");
        }
        for (k, v) in s["properties"].as_object().unwrap() {
            assert!(k == "format" || described(v), "{k} has no description");
        }
    }

    #[test]
    fn the_schema_is_a_draft_2020_12_object_that_refuses_unknown_fields() {
        let s = design_schema();
        assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
        assert_eq!(s["additionalProperties"], false);
        assert_eq!(s["required"], json!(["format", "version", "links"]));
        assert_eq!(s["properties"]["format"]["const"], FORMAT);
        assert_eq!(
            s["properties"]["links"]["items"]["additionalProperties"],
            false
        );
    }

    /// Every property name in `schema`, at any depth.
    fn every_key(schema: &Value, out: &mut Vec<String>) {
        match schema {
            Value::Object(map) => {
                if let Some(Value::Object(props)) = map.get("properties") {
                    out.extend(props.keys().cloned());
                }
                map.values().for_each(|v| every_key(v, out));
            }
            Value::Array(items) => items.iter().for_each(|v| every_key(v, out)),
            _ => {}
        }
    }

    #[test]
    fn docs_design_file_md_names_every_field() {
        let page = include_str!("../../../docs/design-file.md");
        let mut keys = Vec::new();
        every_key(&design_schema(), &mut keys);
        keys.sort();
        keys.dedup();
        assert!(keys.len() > 40, "{keys:?}");
        let missing: Vec<&String> = keys
            .iter()
            .filter(|k| !page.contains(&format!("`{k}`")))
            .collect();
        assert!(
            missing.is_empty(),
            "docs/design-file.md does not name {missing:?}"
        );
    }
}
