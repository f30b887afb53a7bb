//! The `linklab.robot` JSON design file: parse, check, migrate and write.
//!
//! Parsing reads the JSON into a tree first, then walks it field by field so that every problem
//! (wrong type, unknown field, bad value) is reported at once with its path. Unknown fields are
//! **rejected**: a misspelt `"alhpa"` would otherwise silently become α = 0.

use serde_json::{Map, Value};

use crate::robot::{
    default_qlim, Convention, Geometry, Goal, Interp, JointType, Link, LinkField, Origin, Payload,
    Robot, SceneObject, Shape, TrajectorySpec, ViewSettings, Visual, Waypoint, DEFAULT_GRAVITY,
    DEFAULT_RATE_HZ,
};
use crate::validate::{self, Issues, ValidationError};

/// The `format` tag of a design file.
pub const FORMAT: &str = "linklab.robot";
/// The newest design-file version this build reads and the one it writes.
pub const VERSION: u64 = 1;
/// Largest design file accepted (bytes).
pub const MAX_FILE_BYTES: usize = 8 << 20;

/// The fields each part of a design file may have (the others are refused), shared with the
/// JSON Schema ([`crate::schema`]).
pub mod fields {
    pub const ROBOT: &[&str] = &[
        "format",
        "version",
        "name",
        "convention",
        "gravity",
        "base",
        "tool",
        "links",
        "view",
        "trajectory",
        "payload",
        "objects",
        "program",
        "visuals",
    ];
    /// The fields of an object, besides its shape's.
    pub const OBJECT: &[&str] = &["name", "shape", "xyz", "rpy", "color", "mass"];
    /// The fields of a visual with a solid shape, besides its shape's.
    pub const VISUAL: &[&str] = &["frame", "shape", "xyz", "rpy", "color"];
    /// The fields of a visual that is a mesh.
    pub const MESH_VISUAL: &[&str] = &["frame", "mesh", "scale", "xyz", "rpy", "color"];
    pub const VIEW: &[&str] = &["background", "grid"];
    pub const PAYLOAD: &[&str] = &["mass", "com", "inertia"];
    pub const TRAJECTORY: &[&str] = &["rate_hz", "waypoints"];
    pub const WAYPOINT: &[&str] = &["t", "q", "xyz", "rpy", "T", "interp"];
    /// A general link's `origin`.
    pub const ORIGIN: &[&str] = &["xyz", "rpy"];

    /// The size fields of a solid `shape`.
    pub fn shape(shape: &str) -> &'static [&'static str] {
        match shape {
            "box" => &["size"],
            "cylinder" => &["radius", "height"],
            _ => &["radius"],
        }
    }
}

/// Parses and validates a design file. On failure, every problem found, each with its path.
pub fn parse_robot(text: &str) -> Result<Robot, ValidationError> {
    if text.len() > MAX_FILE_BYTES {
        return Err(ValidationError::single(
            "",
            format!(
                "the file is {} bytes; the limit is {MAX_FILE_BYTES}",
                text.len()
            ),
        ));
    }
    let value: Value = serde_json::from_str(text).map_err(|e| {
        ValidationError::single(
            "",
            format!(
                "not valid JSON (line {}, column {}): {e}",
                e.line(),
                e.column()
            ),
        )
    })?;
    robot_from_value(&value)
}

/// Reads a design from an already-parsed JSON tree.
pub fn robot_from_value(value: &Value) -> Result<Robot, ValidationError> {
    let obj = value
        .as_object()
        .ok_or_else(|| ValidationError::single("", "a design file must be a JSON object"))?;
    match obj.get("format") {
        Some(Value::String(f)) if f == FORMAT => {}
        Some(other) => {
            return Err(ValidationError::single(
                "format",
                format!("expected \"{FORMAT}\", found {other}"),
            ))
        }
        None => {
            return Err(ValidationError::single(
                "format",
                format!("missing; a design file has \"format\": \"{FORMAT}\""),
            ))
        }
    }
    let version = match obj.get("version") {
        Some(v) => v.as_u64().ok_or_else(|| {
            ValidationError::single("version", format!("expected a whole number, found {v}"))
        })?,
        None => return Err(ValidationError::single("version", "missing")),
    };
    match version {
        1 => read_v1(obj),
        v if v > VERSION => Err(ValidationError::single(
            "version",
            format!("this design was saved by a newer LinkLab (version {v}); this one reads up to version {VERSION}"),
        )),
        v => Err(ValidationError::single("version", format!("{v} is not a design-file version"))),
    }
}

fn read_v1(obj: &Map<String, Value>) -> Result<Robot, ValidationError> {
    let mut r = Reader(Issues::default());
    r.unknown_fields(obj, "", fields::ROBOT);
    let name = r.string(obj, "", "name").unwrap_or_default();
    let convention = match obj.get("convention") {
        None => Convention::Standard,
        Some(Value::String(s)) if s == "standard" => Convention::Standard,
        Some(Value::String(s)) if s == "modified" => Convention::Modified,
        Some(Value::String(s)) if s == "general" => Convention::General,
        Some(v) => {
            r.0.push(
                "convention",
                format!("expected \"standard\", \"modified\" or \"general\", found {v}"),
            );
            Convention::Standard
        }
    };
    let gravity = r.array::<3>(obj, "", "gravity").unwrap_or(DEFAULT_GRAVITY);
    let base = r.matrix4(obj, "base");
    let tool = r.matrix4(obj, "tool");
    let mut links = Vec::new();
    match obj.get("links") {
        Some(Value::Array(items)) if items.len() > validate::MAX_LINKS => {
            r.0.push(
                "links",
                format!(
                    "{} links is more than the {} supported",
                    items.len(),
                    validate::MAX_LINKS
                ),
            );
        }
        Some(Value::Array(items)) => {
            for (i, item) in items.iter().enumerate() {
                if let Some(link) = r.link(item, i) {
                    links.push(link);
                }
            }
        }
        Some(v) => r.0.push(
            "links",
            format!("expected an array of links, found {}", kind(v)),
        ),
        None => r.0.push("links", "missing"),
    }
    let view = match obj.get("view") {
        None | Some(Value::Null) => None,
        Some(Value::Object(v)) => {
            r.unknown_fields(v, "view.", fields::VIEW);
            let d = ViewSettings::default();
            Some(ViewSettings {
                background: r.string(v, "view.", "background").unwrap_or(d.background),
                grid: r.string(v, "view.", "grid").unwrap_or(d.grid),
            })
        }
        Some(v) => {
            r.0.push("view", format!("expected an object, found {}", kind(v)));
            None
        }
    };
    let trajectory = match obj.get("trajectory") {
        None | Some(Value::Null) => None,
        Some(v) => r.trajectory(v),
    };
    let payload = match obj.get("payload") {
        None | Some(Value::Null) => None,
        Some(v) => r.payload(v),
    };
    let objects = r.list(obj, "objects", |r, item, i| Some(r.object(item, i)));
    let program = r.string(obj, "", "program");
    let visuals = r.list(obj, "visuals", Reader::visual);
    let issues = r.0;
    let robot = Robot {
        name,
        convention,
        gravity,
        base,
        tool,
        links,
        view,
        trajectory,
        payload,
        objects,
        program,
        visuals,
    };
    // Value checks run even when some fields had the wrong type, so every problem shows at
    // once; a field that failed to read was defaulted and is reported once, by its type error.
    let mut issues = issues.0;
    if let Err(e) = validate::check(&robot) {
        let typed: Vec<String> = issues.iter().map(|i| i.path.clone()).collect();
        issues.extend(
            e.issues
                .into_iter()
                .filter(|i| !typed.iter().any(|t| i.path.starts_with(t.as_str()))),
        );
    }
    if issues.is_empty() {
        Ok(robot)
    } else {
        Err(ValidationError { issues })
    }
}

/// Walks JSON values, recording type problems with their paths.
struct Reader(Issues);

impl Reader {
    fn unknown_fields(&mut self, obj: &Map<String, Value>, prefix: &str, known: &[&str]) {
        for key in obj.keys() {
            if !known.contains(&key.as_str()) {
                self.0.push(
                    format!("{prefix}{key}"),
                    format!("unknown field (known fields: {})", known.join(", ")),
                );
            }
        }
    }

    fn number(&mut self, v: &Value, path: &str) -> Option<f64> {
        match v.as_f64() {
            Some(x) => Some(x),
            None => {
                self.0
                    .push(path, format!("expected a number, found {}", kind(v)));
                None
            }
        }
    }

    fn opt_number(&mut self, obj: &Map<String, Value>, prefix: &str, key: &str) -> Option<f64> {
        let v = obj.get(key)?;
        self.number(v, &format!("{prefix}{key}"))
    }

    fn string(&mut self, obj: &Map<String, Value>, prefix: &str, key: &str) -> Option<String> {
        match obj.get(key)? {
            Value::String(s) => Some(s.clone()),
            v => {
                self.0.push(
                    format!("{prefix}{key}"),
                    format!("expected a string, found {}", kind(v)),
                );
                None
            }
        }
    }

    fn array<const N: usize>(
        &mut self,
        obj: &Map<String, Value>,
        prefix: &str,
        key: &str,
    ) -> Option<[f64; N]> {
        let v = obj.get(key)?;
        self.fixed::<N>(v, &format!("{prefix}{key}"))
    }

    fn fixed<const N: usize>(&mut self, v: &Value, path: &str) -> Option<[f64; N]> {
        match v.as_array() {
            Some(items) if items.len() == N => {
                let mut out = [0.0; N];
                let mut ok = true;
                for (k, item) in items.iter().enumerate() {
                    match self.number(item, &format!("{path}[{k}]")) {
                        Some(x) => out[k] = x,
                        None => ok = false,
                    }
                }
                ok.then_some(out)
            }
            Some(items) => {
                self.0
                    .push(path, format!("expected {N} numbers, found {}", items.len()));
                None
            }
            None => {
                self.0.push(
                    path,
                    format!("expected an array of {N} numbers, found {}", kind(v)),
                );
                None
            }
        }
    }

    fn rows<const N: usize>(&mut self, v: &Value, path: &str) -> Option<[[f64; N]; N]> {
        match v.as_array() {
            Some(rows) if rows.len() == N => {
                let mut out = [[0.0; N]; N];
                let mut ok = true;
                for (k, row) in rows.iter().enumerate() {
                    match self.fixed::<N>(row, &format!("{path}[{k}]")) {
                        Some(x) => out[k] = x,
                        None => ok = false,
                    }
                }
                ok.then_some(out)
            }
            _ => {
                self.0.push(
                    path,
                    format!(
                        "expected a {N}×{N} matrix (an array of {N} rows), found {}",
                        kind(v)
                    ),
                );
                None
            }
        }
    }

    fn payload(&mut self, v: &Value) -> Option<Payload> {
        let Some(obj) = v.as_object() else {
            self.0
                .push("payload", format!("expected an object, found {}", kind(v)));
            return None;
        };
        self.unknown_fields(obj, "payload.", fields::PAYLOAD);
        let mut payload = Payload::point(
            self.opt_number(obj, "payload.", "mass").unwrap_or(0.0),
            self.array::<3>(obj, "payload.", "com").unwrap_or([0.0; 3]),
        );
        if let Some(m) = obj
            .get("inertia")
            .and_then(|m| self.rows::<3>(m, "payload.inertia"))
        {
            payload.inertia = m;
        }
        Some(payload)
    }

    /// Object `i` of `objects`: `{name, shape: "box"|"cylinder"|"sphere", size | radius,
    /// height, xyz, rpy, color, mass}`. One that cannot be read is reported and stood in for, so
    /// the paths of the objects after it stay right.
    fn object(&mut self, v: &Value, i: usize) -> SceneObject {
        let path = format!("objects[{i}]");
        let stand_in = SceneObject {
            name: format!("object {}", i + 1),
            shape: Shape::Sphere { radius: 0.05 },
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            color: None,
            mass: 0.0,
        };
        let Some(obj) = v.as_object() else {
            self.0
                .push(path, format!("expected an object, found {}", kind(v)));
            return stand_in;
        };
        let prefix = format!("{path}.");
        let Some(shape) = self.solid(obj, &prefix, fields::OBJECT) else {
            return stand_in;
        };
        SceneObject {
            name: self.string(obj, &prefix, "name").unwrap_or(stand_in.name),
            shape,
            xyz: self.array::<3>(obj, &prefix, "xyz").unwrap_or([0.0; 3]),
            rpy: self.array::<3>(obj, &prefix, "rpy").unwrap_or([0.0; 3]),
            color: self.string(obj, &prefix, "color"),
            mass: self.opt_number(obj, &prefix, "mass").unwrap_or(0.0),
        }
    }

    /// The solid named by `shape` (`box` with `size`, `cylinder` with `radius` and `height`,
    /// `sphere` with `radius`) of an object or visual whose other fields are `base`.
    fn solid(&mut self, obj: &Map<String, Value>, prefix: &str, base: &[&str]) -> Option<Shape> {
        let shape_name = self.string(obj, prefix, "shape");
        let known = |shape: &str| [base, fields::shape(shape)].concat();
        let shape = match shape_name.as_deref() {
            Some("box") => Shape::Box {
                size: self.array::<3>(obj, prefix, "size").unwrap_or([0.1; 3]),
            },
            Some("cylinder") => Shape::Cylinder {
                radius: self.opt_number(obj, prefix, "radius").unwrap_or(0.05),
                height: self.opt_number(obj, prefix, "height").unwrap_or(0.1),
            },
            Some("sphere") => Shape::Sphere {
                radius: self.opt_number(obj, prefix, "radius").unwrap_or(0.05),
            },
            other => {
                self.0.push(
                    format!("{prefix}shape"),
                    match other {
                        Some(s) => format!(
                            "expected \"box\", \"cylinder\" or \"sphere\", found {}",
                            crate::human::quoted(s)
                        ),
                        None => "missing (\"box\", \"cylinder\" or \"sphere\")".into(),
                    },
                );
                return None;
            }
        };
        self.unknown_fields(obj, prefix, &known(shape.key()));
        Some(shape)
    }

    /// Visual `i` of `visuals`: `{frame, shape, size | radius, height, xyz, rpy, color}` or
    /// `{frame, mesh, scale, xyz, rpy, color}`; one that cannot be read is reported and left out.
    fn visual(&mut self, v: &Value, i: usize) -> Option<Visual> {
        let path = format!("visuals[{i}]");
        let Some(obj) = v.as_object() else {
            self.0
                .push(path, format!("expected an object, found {}", kind(v)));
            return None;
        };
        let prefix = format!("{path}.");
        let geometry = if obj.contains_key("mesh") {
            self.unknown_fields(obj, &prefix, fields::MESH_VISUAL);
            Geometry::Mesh {
                mesh: self.string(obj, &prefix, "mesh").unwrap_or_default(),
                scale: self.array::<3>(obj, &prefix, "scale").unwrap_or([1.0; 3]),
            }
        } else {
            Geometry::Solid(self.solid(obj, &prefix, fields::VISUAL)?)
        };
        let frame = match obj.get("frame") {
            None => 0,
            Some(f) => f.as_u64().map(|f| f as usize).unwrap_or_else(|| {
                self.0.push(
                    format!("{prefix}frame"),
                    format!("expected a link number (0 for the base), found {f}"),
                );
                0
            }),
        };
        Some(Visual {
            frame,
            geometry,
            xyz: self.array::<3>(obj, &prefix, "xyz").unwrap_or([0.0; 3]),
            rpy: self.array::<3>(obj, &prefix, "rpy").unwrap_or([0.0; 3]),
            color: self.string(obj, &prefix, "color"),
        })
    }

    /// The array at `key` (none when absent or null), each item read by `read(self, item,
    /// index)`; one it gives nothing for is left out.
    fn list<T>(
        &mut self,
        obj: &Map<String, Value>,
        key: &str,
        mut read: impl FnMut(&mut Self, &Value, usize) -> Option<T>,
    ) -> Vec<T> {
        match obj.get(key) {
            None | Some(Value::Null) => Vec::new(),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .filter_map(|(i, item)| read(self, item, i))
                .collect(),
            Some(v) => {
                self.0.push(
                    key,
                    format!("expected an array of {key}, found {}", kind(v)),
                );
                Vec::new()
            }
        }
    }

    fn matrix4(&mut self, obj: &Map<String, Value>, key: &str) -> Option<[[f64; 4]; 4]> {
        match obj.get(key)? {
            Value::Null => None,
            v => self.rows::<4>(v, key),
        }
    }

    fn trajectory(&mut self, v: &Value) -> Option<TrajectorySpec> {
        let Some(obj) = v.as_object() else {
            self.0.push(
                "trajectory",
                format!("expected an object, found {}", kind(v)),
            );
            return None;
        };
        self.unknown_fields(obj, "trajectory.", fields::TRAJECTORY);
        let rate_hz = self
            .opt_number(obj, "trajectory.", "rate_hz")
            .unwrap_or(DEFAULT_RATE_HZ);
        let mut waypoints = Vec::new();
        match obj.get("waypoints") {
            Some(Value::Array(items)) if items.len() > validate::MAX_WAYPOINTS => self.0.push(
                "trajectory.waypoints",
                format!(
                    "{} way-points is more than the {} supported",
                    items.len(),
                    validate::MAX_WAYPOINTS
                ),
            ),
            Some(Value::Array(items)) => {
                waypoints = items
                    .iter()
                    .enumerate()
                    .map(|(i, item)| self.waypoint(item, i))
                    .collect();
            }
            Some(v) => self.0.push(
                "trajectory.waypoints",
                format!("expected an array of way-points, found {}", kind(v)),
            ),
            None => self.0.push("trajectory.waypoints", "missing"),
        }
        Some(TrajectorySpec { rate_hz, waypoints })
    }

    /// Reads way-point `i`. Whatever cannot be read is reported and stands in as a neutral value
    /// (0, the identity, no joints), so the way-points after it keep their places in the value
    /// checks; the stand-ins' own value problems fall under the type problem already reported.
    fn waypoint(&mut self, v: &Value, i: usize) -> Waypoint {
        let path = format!("trajectory.waypoints[{i}]");
        let prefix = format!("{path}.");
        let stand_in = Waypoint {
            t: 0.0,
            goal: Goal::Joints { q: Vec::new() },
            interp: Interp::default(),
        };
        let Some(obj) = v.as_object() else {
            self.0.push(
                path,
                format!("expected a way-point object, found {}", kind(v)),
            );
            return stand_in;
        };
        self.unknown_fields(obj, &prefix, fields::WAYPOINT);
        let t = match obj.get("t") {
            Some(_) => self.opt_number(obj, &prefix, "t").unwrap_or(0.0),
            None => {
                self.0.push(format!("{prefix}t"), "missing");
                0.0
            }
        };
        let interp = match obj.get("interp") {
            None => Interp::default(),
            Some(Value::String(s)) => Interp::parse(s).unwrap_or_else(|| {
                self.0.push(
                    format!("{prefix}interp"),
                    format!(
                        "{} is not one of {}",
                        crate::human::quoted(s),
                        Interp::ALL.map(|i| format!("\"{}\"", i.key())).join(", ")
                    ),
                );
                Interp::default()
            }),
            Some(v) => {
                self.0.push(
                    format!("{prefix}interp"),
                    format!("expected a string, found {}", kind(v)),
                );
                Interp::default()
            }
        };
        let has = |k: &str| obj.contains_key(k);
        let goal = match (has("q"), has("xyz") || has("rpy"), has("T")) {
            (true, false, false) => match obj.get("q") {
                Some(Value::Array(items)) => Goal::Joints {
                    q: items
                        .iter()
                        .enumerate()
                        .map(|(k, x)| self.number(x, &format!("{prefix}q[{k}]")).unwrap_or(0.0))
                        .collect(),
                },
                Some(v) => {
                    self.0.push(
                        format!("{prefix}q"),
                        format!("expected an array of joint values, found {}", kind(v)),
                    );
                    stand_in.goal
                }
                None => stand_in.goal,
            },
            (false, true, false) => {
                for k in ["xyz", "rpy"] {
                    if !has(k) {
                        self.0
                            .push(format!("{prefix}{k}"), "missing (a pose needs xyz and rpy)");
                    }
                }
                Goal::Pose {
                    xyz: self.array::<3>(obj, &prefix, "xyz").unwrap_or([0.0; 3]),
                    rpy: self.array::<3>(obj, &prefix, "rpy").unwrap_or([0.0; 3]),
                }
            }
            (false, false, true) => Goal::Matrix {
                t: obj
                    .get("T")
                    .and_then(|v| self.rows::<4>(v, &format!("{prefix}T")))
                    .unwrap_or(crate::pose::pose_to_rows(&crate::pose::Pose::identity())),
            },
            _ => {
                self.0.push(
                    path,
                    "a way-point has exactly one of joint values \"q\", a pose \"xyz\" + \"rpy\", or a matrix \"T\"",
                );
                stand_in.goal
            }
        };
        Waypoint { t, goal, interp }
    }

    fn link(&mut self, v: &Value, i: usize) -> Option<Link> {
        let prefix = format!("links[{i}].");
        let Some(obj) = v.as_object() else {
            self.0.push(
                format!("links[{i}]"),
                format!("expected a link object, found {}", kind(v)),
            );
            return None;
        };
        self.unknown_fields(obj, &prefix, &LinkField::ALL.map(LinkField::key));
        let joint = match obj.get(LinkField::Joint.key()) {
            None => JointType::Revolute,
            Some(Value::String(s)) if s == "revolute" => JointType::Revolute,
            Some(Value::String(s)) if s == "prismatic" => JointType::Prismatic,
            Some(v) => {
                self.0.push(
                    LinkField::Joint.path(i, &[]),
                    format!("expected \"revolute\" or \"prismatic\", found {v}"),
                );
                JointType::Revolute
            }
        };
        let mut link = Link::new(
            self.string(obj, &prefix, LinkField::Name.key())
                .unwrap_or_else(|| format!("L{}", i + 1)),
            joint,
            0.0,
            0.0,
            0.0,
            0.0,
        );
        let num = |r: &mut Reader, field: LinkField, dst: &mut f64| {
            if let Some(x) = r.opt_number(obj, &prefix, field.key()) {
                *dst = x;
            }
        };
        num(self, LinkField::A, &mut link.a);
        num(self, LinkField::Alpha, &mut link.alpha);
        num(self, LinkField::D, &mut link.d);
        num(self, LinkField::Theta, &mut link.theta);
        num(self, LinkField::Offset, &mut link.offset);
        num(self, LinkField::Mass, &mut link.mass);
        num(self, LinkField::MotorInertia, &mut link.motor_inertia);
        num(self, LinkField::GearRatio, &mut link.gear_ratio);
        num(self, LinkField::Viscous, &mut link.viscous);
        link.qlim = self
            .array::<2>(obj, &prefix, "qlim")
            .unwrap_or(default_qlim(joint));
        link.home = match self.opt_number(obj, &prefix, LinkField::Home.key()) {
            Some(h) => h,
            None if (link.qlim[0]..=link.qlim[1]).contains(&0.0) => 0.0,
            None => 0.5 * (link.qlim[0] + link.qlim[1]),
        };
        if let Some(c) = self.array::<3>(obj, &prefix, LinkField::Com.key()) {
            link.com = c;
        }
        if let Some(c) = self.array::<2>(obj, &prefix, LinkField::Coulomb.key()) {
            link.coulomb = c;
        }
        if let Some(v) = obj.get(LinkField::Inertia.key()) {
            if let Some(m) = self.rows::<3>(v, &LinkField::Inertia.path(i, &[])) {
                link.inertia = m;
            }
        }
        link.color = match obj.get(LinkField::Color.key()) {
            None | Some(Value::Null) => None,
            Some(_) => self.string(obj, &prefix, LinkField::Color.key()),
        };
        link.radius = match obj.get(LinkField::Radius.key()) {
            None | Some(Value::Null) => None,
            Some(_) => self.opt_number(obj, &prefix, LinkField::Radius.key()),
        };
        link.tau_max = match obj.get(LinkField::TauMax.key()) {
            None | Some(Value::Null) => None,
            Some(_) => self.opt_number(obj, &prefix, LinkField::TauMax.key()),
        };
        link.origin = match obj.get(LinkField::Origin.key()) {
            None | Some(Value::Null) => None,
            Some(Value::Object(o)) => {
                let path = format!("{prefix}origin.");
                self.unknown_fields(o, &path, fields::ORIGIN);
                Some(Origin {
                    xyz: self.array::<3>(o, &path, "xyz").unwrap_or([0.0; 3]),
                    rpy: self.array::<3>(o, &path, "rpy").unwrap_or([0.0; 3]),
                })
            }
            Some(v) => {
                self.0.push(
                    LinkField::Origin.path(i, &[]),
                    format!(
                        "expected an object {{\"xyz\": […], \"rpy\": […]}}, found {}",
                        kind(v)
                    ),
                );
                None
            }
        };
        link.axis = match obj.get(LinkField::Axis.key()) {
            None | Some(Value::Null) => None,
            Some(_) => self.array::<3>(obj, &prefix, LinkField::Axis.key()),
        };
        Some(link)
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The design as a JSON tree, every field written (the export format).
pub fn robot_to_value(robot: &Robot) -> Value {
    let mut v = serde_json::to_value(robot).expect("a Robot always serialises");
    let obj = v.as_object_mut().expect("a Robot serialises to an object");
    obj.insert("format".into(), Value::from(FORMAT));
    obj.insert("version".into(), Value::from(VERSION));
    v
}

/// The design as pretty-printed JSON (the export file).
pub fn robot_to_json(robot: &Robot) -> String {
    serde_json::to_string_pretty(&robot_to_value(robot)).expect("a JSON tree always prints")
}
