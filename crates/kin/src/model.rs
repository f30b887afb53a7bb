//! The robot description: the design as saved in the JSON file ([`Robot`], [`Link`]) and the
//! validated, precomputed form every algorithm reads ([`Model`]).

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::dynamics::inertia::SpatialInertia;
use crate::validate::{self, ValidationError};
use crate::Pose;

/// Which Denavit–Hartenberg form the whole arm uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// `A_i = Rz(θ) Tz(d) Tx(a) Rx(α)`; joint i moves about/along `z_{i-1}`.
    #[default]
    Standard,
    /// `A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ) Tz(d)`; joint i moves about/along `z_i`.
    Modified,
}

/// The kind of joint at the start of a link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum JointType {
    /// θ = q + offset (radians).
    #[default]
    Revolute,
    /// d = q + offset (metres).
    Prismatic,
}

/// One link of the design file (SI units, radians).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
    /// Display radius (m); `None` sizes it from the arm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
}

impl Link {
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

/// Display settings kept with a design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
}

/// Per-link constants precomputed from a [`Link`].
#[derive(Clone, Copy, Debug)]
pub struct LinkConst {
    pub revolute: bool,
    pub a: f64,
    pub d: f64,
    pub theta: f64,
    pub offset: f64,
    /// cos α and sin α, exact (0, ±1) when α is a multiple of π/2 (see [`Twist`]).
    pub cos_alpha: f64,
    pub sin_alpha: f64,
    pub twist: Twist,
    pub mass: f64,
    /// Centre of mass, link frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the COM, link-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The body about its link frame's origin, for the inertia matrix.
    pub(crate) body: SpatialInertia,
    /// Reflected armature G²·Jm (kg·m²).
    pub armature: f64,
    /// Reflected viscous friction G²·B.
    pub viscous: f64,
    /// Reflected Coulomb friction |G|·Tc±.
    pub coulomb: [f64; 2],
    pub qlim: [f64; 2],
}

/// A link's twist α (rad, about x) as the frame chain uses it: the multiples of π/2 that DH
/// tables are mostly made of turn the rotation about x into a swap of axes and signs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Twist {
    /// α = 0.
    Zero,
    /// α = π.
    Half,
    /// α = +π/2.
    PlusQuarter,
    /// α = −π/2.
    MinusQuarter,
    /// Any other α.
    General,
}

impl Twist {
    /// The kind of `alpha_rad` with its sine and cosine, made exact (0, ±1) for multiples of π/2:
    /// libm's cos(π/2) is 6.1e-17, and that rounding is all a snap changes.
    pub fn of(alpha_rad: f64) -> (Twist, f64, f64) {
        /// |sin α| or |cos α| below this is rounding of a multiple of π/2 (the f64 π/2 gives 6.1e-17).
        const EXACT: f64 = 1e-15;
        let (sa, ca) = alpha_rad.sin_cos();
        if sa.abs() < EXACT {
            if ca > 0.0 {
                (Twist::Zero, 0.0, 1.0)
            } else {
                (Twist::Half, 0.0, -1.0)
            }
        } else if ca.abs() < EXACT {
            if sa > 0.0 {
                (Twist::PlusQuarter, 1.0, 0.0)
            } else {
                (Twist::MinusQuarter, -1.0, 0.0)
            }
        } else {
            (Twist::General, sa, ca)
        }
    }
}

/// A validated robot with everything the algorithms need precomputed. Read-only.
#[derive(Clone, Debug)]
pub struct Model {
    robot: Robot,
    links: Vec<LinkConst>,
    t_world_base: Pose,
    t_flange_tool: Pose,
    /// `t_flange_tool` is exactly identity: FK skips multiplying by it.
    tool_is_identity: bool,
    gravity: Vector3<f64>,
}

impl Model {
    /// Validates `robot` (every problem at once) and precomputes its constants.
    pub fn new(robot: Robot) -> Result<Model, ValidationError> {
        validate::check(&robot)?;
        let links = robot
            .links
            .iter()
            .map(|l| {
                let g = l.gear_ratio;
                let (twist, sin_alpha, cos_alpha) = Twist::of(l.alpha);
                let inertia = matrix3_from_rows(&l.inertia);
                LinkConst {
                    revolute: l.is_revolute(),
                    a: l.a,
                    d: l.d,
                    theta: l.theta,
                    offset: l.offset,
                    cos_alpha,
                    sin_alpha,
                    twist,
                    mass: l.mass,
                    com: Vector3::from(l.com),
                    inertia,
                    body: SpatialInertia::of_link(l.mass, &l.com, &inertia),
                    armature: g * g * l.motor_inertia,
                    viscous: g * g * l.viscous,
                    coulomb: [g.abs() * l.coulomb[0], g.abs() * l.coulomb[1]],
                    qlim: l.qlim,
                }
            })
            .collect();
        let t_world_base = robot
            .base
            .as_ref()
            .map(pose_from_rows)
            .unwrap_or_else(Pose::identity);
        let t_flange_tool = robot
            .tool
            .as_ref()
            .map(pose_from_rows)
            .unwrap_or_else(Pose::identity);
        Ok(Model {
            gravity: Vector3::from(robot.gravity),
            robot,
            links,
            tool_is_identity: t_flange_tool == Pose::identity(),
            t_world_base,
            t_flange_tool,
        })
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    pub fn links(&self) -> &[LinkConst] {
        &self.links
    }
    pub fn dof(&self) -> usize {
        self.links.len()
    }
    pub fn convention(&self) -> Convention {
        self.robot.convention
    }
    /// World → base transform.
    pub fn t_world_base(&self) -> &Pose {
        &self.t_world_base
    }
    /// Last link frame → tool transform.
    pub fn t_flange_tool(&self) -> &Pose {
        &self.t_flange_tool
    }
    /// The tool pose `t_world_flange · t_flange_tool`, skipping the product when the tool is
    /// exactly identity.
    #[inline]
    pub fn flange_to_tool(&self, t_world_flange: &Pose) -> Pose {
        if self.tool_is_identity {
            *t_world_flange
        } else {
            t_world_flange * self.t_flange_tool
        }
    }
    /// Gravitational acceleration, world frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// Joint limits `(lo, hi)` of joint `i`.
    pub fn qlim(&self, i: usize) -> [f64; 2] {
        self.links[i].qlim
    }
    /// Middle of every joint's limits.
    pub fn q_mid(&self) -> Vec<f64> {
        self.links
            .iter()
            .map(|l| 0.5 * (l.qlim[0] + l.qlim[1]))
            .collect()
    }
}

pub(crate) fn matrix3_from_rows(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    )
}

/// A pose from a row-major 4×4 homogeneous matrix (its rotation block is taken as given).
pub fn pose_from_rows(m: &[[f64; 4]; 4]) -> Pose {
    let r = Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    );
    Pose::from_parts(
        Translation3::new(m[0][3], m[1][3], m[2][3]),
        Rotation3::from_matrix_unchecked(r),
    )
}

/// A pose as a row-major 4×4 homogeneous matrix.
pub fn pose_to_rows(t: &Pose) -> [[f64; 4]; 4] {
    let h: Matrix4<f64> = t.to_homogeneous();
    let mut out = [[0.0; 4]; 4];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = h[(r, c)];
        }
    }
    out
}
