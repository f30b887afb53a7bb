//! The design as saved in the `linklab.robot` JSON file: [`Robot`], its [`Link`]s and view
//! settings, its trajectory's way-points (SI units, radians). Plain data: [`crate::codec`] reads
//! it (strictly, field by field), [`crate::validate`] checks it and [`crate::model::Model`] turns
//! it into what the algorithms read.

use serde::Serialize;

/// How the whole arm's links are described: one of the two Denavit–Hartenberg forms, or the
/// general form of URDF, Pinocchio and the Toolbox's ETS.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// `A_i = Rz(θ) Tz(d) Tx(a) Rx(α)`; joint i moves about/along `z_{i-1}`.
    #[default]
    Standard,
    /// `A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ) Tz(d)`; joint i moves about/along `z_i`.
    Modified,
    /// `A_i = origin_i · motion(axis_i, q_i)`: a fixed transform from frame i−1 to joint i's
    /// frame ([`Link::origin`], xyz and roll-pitch-yaw as in URDF), then a turn about or a slide
    /// along the unit axis [`Link::axis`] of that frame; frame i moves with the joint. No DH
    /// fields.
    General,
}

/// A general link's fixed transform from the previous link's frame to its joint's frame:
/// `Trans(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)`, as URDF's `<origin xyz rpy>`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct Origin {
    /// Position of the joint frame (m).
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (rad): turns about the fixed x, y and z axes, in that order.
    pub rpy: [f64; 3],
}

/// The kind of joint at the start of a link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum JointType {
    /// θ = q + offset (radians).
    #[default]
    Revolute,
    /// d = q + offset (metres).
    Prismatic,
}

/// One link of the design file (SI units, radians).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub name: String,
    pub joint: JointType,
    /// Link length a (m).
    pub a: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link offset d (m); unused (replaced by q + offset) for a prismatic joint.
    pub d: f64,
    /// Joint angle θ (rad); unused (replaced by q + offset) for a revolute joint.
    pub theta: f64,
    /// Joint-variable offset (rad or m).
    pub offset: f64,
    /// Joint limits `[lo, hi]` (rad or m).
    pub qlim: [f64; 2],
    /// Home joint value (rad or m).
    pub home: f64,
    /// Link mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass, link-frame axes (kg·m²), row-major.
    pub inertia: [[f64; 3]; 3],
    /// Motor armature inertia, motor side (kg·m²).
    pub motor_inertia: f64,
    /// Gear ratio G (motor turns per joint turn; sign allowed).
    pub gear_ratio: f64,
    /// Viscous friction B, motor side (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb friction `[Tc+, Tc−]`, motor side (N·m); Tc− is usually negative.
    pub coulomb: [f64; 2],
    /// Display colour `#rrggbb`; `None` picks from the palette.
    pub color: Option<String>,
    /// Display radius (m); `None` sizes it from the arm.
    pub radius: Option<f64>,
    /// Largest torque (N·m) or force (N) the joint's drive gives, either way; `None` is no limit.
    pub tau_max: Option<f64>,
    /// A general link's joint frame in the previous link's frame (`None` for DH links).
    pub origin: Option<Origin>,
    /// A general link's joint axis in its joint frame (a unit vector; `None` for DH links).
    pub axis: Option<[f64; 3]>,
}

/// The design file's link object: every field in file order, the optional ones when set; a
/// general link (one with an origin) writes no DH parameters.
impl Serialize for Link {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut out = serializer.serialize_struct("Link", LinkField::ALL.len())?;
        out.serialize_field("name", &self.name)?;
        out.serialize_field("joint", &self.joint)?;
        if self.origin.is_none() {
            out.serialize_field("a", &self.a)?;
            out.serialize_field("alpha", &self.alpha)?;
            out.serialize_field("d", &self.d)?;
            out.serialize_field("theta", &self.theta)?;
        }
        out.serialize_field("offset", &self.offset)?;
        out.serialize_field("qlim", &self.qlim)?;
        out.serialize_field("home", &self.home)?;
        out.serialize_field("mass", &self.mass)?;
        out.serialize_field("com", &self.com)?;
        out.serialize_field("inertia", &self.inertia)?;
        out.serialize_field("motor_inertia", &self.motor_inertia)?;
        out.serialize_field("gear_ratio", &self.gear_ratio)?;
        out.serialize_field("viscous", &self.viscous)?;
        out.serialize_field("coulomb", &self.coulomb)?;
        if let Some(c) = &self.color {
            out.serialize_field("color", c)?;
        }
        if let Some(r) = &self.radius {
            out.serialize_field("radius", r)?;
        }
        if let Some(t) = &self.tau_max {
            out.serialize_field("tau_max", t)?;
        }
        if let Some(o) = &self.origin {
            out.serialize_field("origin", o)?;
        }
        if let Some(a) = &self.axis {
            out.serialize_field("axis", a)?;
        }
        out.end()
    }
}

impl Link {
    /// A general link's joint axis in its joint frame, z where it is missing (which validation
    /// refuses): the one reading of it for the model, the exporters and the editor.
    pub fn joint_axis(&self) -> [f64; 3] {
        self.axis.unwrap_or([0.0, 0.0, 1.0])
    }

    /// A massless link with default limits for its joint type.
    pub fn new(
        name: impl Into<String>,
        joint: JointType,
        a: f64,
        alpha: f64,
        d: f64,
        theta: f64,
    ) -> Self {
        Link {
            name: name.into(),
            joint,
            a,
            alpha,
            d,
            theta,
            offset: 0.0,
            qlim: default_qlim(joint),
            home: 0.0,
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
            motor_inertia: 0.0,
            gear_ratio: 1.0,
            viscous: 0.0,
            coulomb: [0.0, 0.0],
            color: None,
            radius: None,
            tau_max: None,
            origin: None,
            axis: None,
        }
    }

    /// A massless general link: joint frame `origin` in the previous link's frame, joint axis
    /// `axis` (a unit vector) in the joint frame.
    pub fn general(
        name: impl Into<String>,
        joint: JointType,
        origin: Origin,
        axis: [f64; 3],
    ) -> Self {
        Link {
            origin: Some(origin),
            axis: Some(axis),
            ..Link::new(name, joint, 0.0, 0.0, 0.0, 0.0)
        }
    }

    pub fn is_revolute(&self) -> bool {
        self.joint == JointType::Revolute
    }
}

/// Limits used when a link gives none: ±π rad for revolute, ±1 m for prismatic joints.
pub fn default_qlim(joint: JointType) -> [f64; 2] {
    match joint {
        JointType::Revolute => [-std::f64::consts::PI, std::f64::consts::PI],
        JointType::Prismatic => [-1.0, 1.0],
    }
}

fn pose_or_identity(rows: &Option<[[f64; 4]; 4]>) -> crate::pose::Pose {
    rows.as_ref()
        .map(crate::pose::pose_from_rows)
        .unwrap_or_else(crate::pose::Pose::identity)
}

/// Display settings kept with a design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewSettings {
    /// Viewport background `#rrggbb`.
    pub background: String,
    /// Ground-grid colour `#rrggbb`.
    pub grid: String,
}

impl Default for ViewSettings {
    fn default() -> Self {
        ViewSettings {
            background: "#1b1f27".into(),
            grid: "#3b4252".into(),
        }
    }
}

/// A whole design: the `linklab.robot` file, version 1.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robot {
    pub name: String,
    pub convention: Convention,
    /// Gravitational acceleration in the world frame (m/s²), e.g. `[0, 0, -9.81]`.
    pub gravity: [f64; 3],
    /// World → base transform (row-major 4×4); `None` is identity.
    pub base: Option<[[f64; 4]; 4]>,
    /// Last link frame → tool transform (row-major 4×4); `None` is identity.
    pub tool: Option<[[f64; 4]; 4]>,
    pub links: Vec<Link>,
    /// Viewport colours; `None` uses the defaults.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub view: Option<ViewSettings>,
    /// Timed way-points to plan a motion through; `None` when the design has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectorySpec>,
    /// A load held rigidly at the tool; `None` when the tool carries nothing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<Payload>,
    /// Solids in the scene for programs to pick and place.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<SceneObject>,
    /// The robot program ([`crate::program`]); `None` when the design has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub program: Option<String>,
    /// What the links look like (a URDF's `<visual>`s); empty: drawn as solids between the
    /// joint origins.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub visuals: Vec<Visual>,
}

/// A solid drawn with a body of the arm, as a URDF `<visual>` gives it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Visual {
    /// The frame it moves with: 0 the base, `k` link `k`'s (1-based, as in the link table).
    pub frame: usize,
    #[serde(flatten)]
    pub geometry: Geometry,
    /// Placement in that frame: origin (m) and roll, pitch, yaw (rad, `R = Rz Ry Rx`).
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    /// `#rrggbb`; `None` draws it in its link's colour.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
}

/// A visual's geometry: a solid of its own (`shape`, about its centre) or a mesh file.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Geometry {
    Solid(Shape),
    /// A triangle mesh (STL) named as the URDF names it (`package://…` or a path relative to
    /// the URDF file), scaled per axis. The file itself is not part of the design.
    Mesh {
        mesh: String,
        scale: [f64; 3],
    },
}

/// A solid in the scene: a box, a cylinder or a sphere at a pose in the world.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneObject {
    pub name: String,
    #[serde(flatten)]
    pub shape: Shape,
    /// Centre (world, m).
    pub xyz: [f64; 3],
    /// Orientation: roll, pitch, yaw (rad, `R = Rz(yaw) Ry(pitch) Rx(roll)`).
    pub rpy: [f64; 3],
    /// `#rrggbb`; `None` draws the default object colour.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
    /// Mass (kg): added to the tool's load while the object is gripped.
    pub mass: f64,
}

/// An object's shape and size, about its centre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    /// Edge lengths along the object's x, y, z (m).
    Box {
        size: [f64; 3],
    },
    /// Radius (m) and height along the object's z (m).
    Cylinder {
        radius: f64,
        height: f64,
    },
    Sphere {
        radius: f64,
    },
}

impl Shape {
    /// The name in the design file.
    pub fn key(self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Sphere { .. } => "sphere",
        }
    }
}

/// A rigid load at the tool: its mass, where its centre of mass is and its inertia, in the tool
/// frame. [`crate::model::Model::new`] adds it to the last link's dynamics.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the tool frame (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass, tool-frame axes (kg·m²), row-major.
    pub inertia: [[f64; 3]; 3],
}

impl Payload {
    /// A point mass of `mass_kg` at the tool-frame point `com_m`.
    pub fn point(mass_kg: f64, com_m: [f64; 3]) -> Payload {
        Payload {
            mass: mass_kg,
            com: com_m,
            inertia: [[0.0; 3]; 3],
        }
    }

    /// The same load with its mass and inertia scaled by `factor` (a model's payload error).
    pub fn scaled(&self, factor: f64) -> Payload {
        Payload {
            mass: self.mass * factor,
            com: self.com,
            inertia: self.inertia.map(|row| row.map(|v| v * factor)),
        }
    }
}

/// Gravity used when a design gives none (m/s²).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

impl Robot {
    pub fn new(name: impl Into<String>, convention: Convention, links: Vec<Link>) -> Self {
        Robot {
            name: name.into(),
            convention,
            gravity: DEFAULT_GRAVITY,
            base: None,
            tool: None,
            links,
            view: None,
            trajectory: None,
            payload: None,
            objects: Vec::new(),
            program: None,
            visuals: Vec::new(),
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Home joint values (rad or m per joint).
    pub fn q_home(&self) -> Vec<f64> {
        self.links.iter().map(|l| l.home).collect()
    }

    /// The base transform (world → base) as a pose; identity when the design has none.
    pub fn t_world_base(&self) -> crate::pose::Pose {
        pose_or_identity(&self.base)
    }

    /// Whether some of its visuals are meshes (drawn only where their files are loaded).
    pub fn has_mesh_visuals(&self) -> bool {
        self.visuals
            .iter()
            .any(|v| matches!(v.geometry, Geometry::Mesh { .. }))
    }

    /// The tool transform (last link frame → tool) as a pose; identity when the design has none.
    pub fn t_flange_tool(&self) -> crate::pose::Pose {
        pose_or_identity(&self.tool)
    }
}

/// A field of a link in the design file: the one list of their names, which the codec, the
/// validation messages, the share encoding's slots and the app's tables follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkField {
    Name,
    Joint,
    A,
    Alpha,
    D,
    Theta,
    Offset,
    Qlim,
    Home,
    Mass,
    Com,
    Inertia,
    MotorInertia,
    GearRatio,
    Viscous,
    Coulomb,
    Color,
    Radius,
    TauMax,
    Origin,
    Axis,
}

impl LinkField {
    /// Every field, in file order.
    pub const ALL: [LinkField; 21] = [
        LinkField::Name,
        LinkField::Joint,
        LinkField::A,
        LinkField::Alpha,
        LinkField::D,
        LinkField::Theta,
        LinkField::Offset,
        LinkField::Qlim,
        LinkField::Home,
        LinkField::Mass,
        LinkField::Com,
        LinkField::Inertia,
        LinkField::MotorInertia,
        LinkField::GearRatio,
        LinkField::Viscous,
        LinkField::Coulomb,
        LinkField::Color,
        LinkField::Radius,
        LinkField::TauMax,
        LinkField::Origin,
        LinkField::Axis,
    ];

    /// The field's name in the design file.
    pub fn key(self) -> &'static str {
        match self {
            LinkField::Name => "name",
            LinkField::Joint => "joint",
            LinkField::A => "a",
            LinkField::Alpha => "alpha",
            LinkField::D => "d",
            LinkField::Theta => "theta",
            LinkField::Offset => "offset",
            LinkField::Qlim => "qlim",
            LinkField::Home => "home",
            LinkField::Mass => "mass",
            LinkField::Com => "com",
            LinkField::Inertia => "inertia",
            LinkField::MotorInertia => "motor_inertia",
            LinkField::GearRatio => "gear_ratio",
            LinkField::Viscous => "viscous",
            LinkField::Coulomb => "coulomb",
            LinkField::Color => "color",
            LinkField::Radius => "radius",
            LinkField::TauMax => "tau_max",
            LinkField::Origin => "origin",
            LinkField::Axis => "axis",
        }
    }

    /// The path of this field of link `link` (0-based), or of an element of it:
    /// `LinkField::Qlim.path(2, &[0])` is `links[2].qlim[0]`.
    pub fn path(self, link: usize, index: &[usize]) -> String {
        let mut p = format!("links[{link}].{}", self.key());
        for k in index {
            p.push_str(&format!("[{k}]"));
        }
        p
    }
}

/// How the segment that ends at a way-point moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Interp {
    /// Each joint on a rest-to-rest quintic (the Toolbox's `jtraj`).
    #[default]
    JointQuintic,
    /// Each joint on a trapezoidal velocity profile (LSPB).
    JointTrapezoidal,
    /// The tool on a straight line with slerped orientation (the Toolbox's `ctraj`), solved by IK
    /// sample by sample.
    CartesianLine,
}

impl Interp {
    pub const ALL: [Interp; 3] = [
        Interp::JointQuintic,
        Interp::JointTrapezoidal,
        Interp::CartesianLine,
    ];

    /// The name in the design file and in CSV files.
    pub fn key(self) -> &'static str {
        match self {
            Interp::JointQuintic => "joint_quintic",
            Interp::JointTrapezoidal => "joint_trapezoidal",
            Interp::CartesianLine => "cartesian_line",
        }
    }

    /// The words the app shows.
    pub fn label(self) -> &'static str {
        match self {
            Interp::JointQuintic => "joint quintic",
            Interp::JointTrapezoidal => "joint trapezoidal",
            Interp::CartesianLine => "Cartesian line",
        }
    }

    /// Reads a [`Interp::key`] or a [`Interp::label`].
    pub fn parse(s: &str) -> Option<Interp> {
        Interp::ALL
            .into_iter()
            .find(|i| i.key() == s || i.label() == s)
    }
}

/// What a way-point asks of the arm.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Goal {
    /// Joint values (rad or m), one per link.
    Joints { q: Vec<f64> },
    /// A tool pose in the world: position (m) and roll, pitch, yaw (rad,
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`).
    Pose { xyz: [f64; 3], rpy: [f64; 3] },
    /// A tool pose as a row-major homogeneous matrix.
    Matrix {
        #[serde(rename = "T")]
        t: [[f64; 4]; 4],
    },
}

/// One timed way-point of a trajectory.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Waypoint {
    /// When the arm is there (s).
    pub t: f64,
    #[serde(flatten)]
    pub goal: Goal,
    /// How the segment that ends here moves (unused on the first way-point).
    pub interp: Interp,
}

/// Samples per second a trajectory is planned at unless it says otherwise.
pub const DEFAULT_RATE_HZ: f64 = 100.0;

/// The way-points a design's trajectory passes through, and its sample rate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrajectorySpec {
    /// Samples per second.
    pub rate_hz: f64,
    pub waypoints: Vec<Waypoint>,
}
