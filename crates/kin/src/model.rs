//! The validated robot every algorithm reads: [`Model`], with per-link constants
//! ([`LinkConst`]) precomputed from the design. Read-only; the scratch an algorithm writes is in
//! [`crate::data::Data`].

use nalgebra::{Matrix3, Vector3};

use crate::pose::{matrix3_from_rows, pose_from_rows, Pose};
use crate::robot::{Convention, Payload, Robot};
use crate::spatial::SpatialInertia;
use crate::twist::Twist;
use crate::validate::{self, ValidationError};

/// Per-link constants precomputed from a [`crate::robot::Link`].
#[derive(Clone, Copy, Debug)]
pub struct LinkConst {
    pub revolute: bool,
    /// Link length a (m).
    pub a: f64,
    /// Link offset d (m; the joint variable for a prismatic joint).
    pub d: f64,
    /// Joint angle θ (rad; the joint variable for a revolute joint).
    pub theta: f64,
    /// Joint-variable offset (rad or m).
    pub offset: f64,
    /// The link twist α with its sine and cosine.
    pub twist: Twist,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass, link frame (m).
    pub com: Vector3<f64>,
    /// Inertia about the COM, link-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The body about its link frame's origin, for the inertia matrix.
    pub body: SpatialInertia,
    /// Reflected armature G²·Jm (kg·m²).
    pub armature: f64,
    /// Reflected viscous friction G²·B (N·m·s/rad or N·s/m).
    pub viscous: f64,
    /// Reflected Coulomb friction |G|·Tc± (N·m or N).
    pub coulomb: [f64; 2],
    /// Joint limits `[lo, hi]` (rad or m).
    pub qlim: [f64; 2],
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
    ///
    /// ```
    /// use linklab_kin::{presets, Model};
    /// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
    /// assert_eq!(model.dof(), 6);
    /// let mut empty = presets::robot("puma560").unwrap();
    /// empty.links.clear();
    /// assert_eq!(Model::new(empty).unwrap_err().issues[0].path, "links");
    /// ```
    pub fn new(robot: Robot) -> Result<Model, ValidationError> {
        validate::check(&robot)?;
        let t_flange_tool = robot
            .tool
            .as_ref()
            .map(pose_from_rows)
            .unwrap_or_else(Pose::identity);
        let mut links: Vec<LinkConst> = robot
            .links
            .iter()
            .map(|l| {
                let g = l.gear_ratio;
                let inertia = matrix3_from_rows(&l.inertia);
                LinkConst {
                    revolute: l.is_revolute(),
                    a: l.a,
                    d: l.d,
                    theta: l.theta,
                    offset: l.offset,
                    twist: Twist::new(l.alpha),
                    mass: l.mass,
                    com: Vector3::from(l.com),
                    inertia,
                    body: SpatialInertia::of_body(l.mass, &l.com, &inertia),
                    armature: g * g * l.motor_inertia,
                    viscous: g * g * l.viscous,
                    coulomb: [g.abs() * l.coulomb[0], g.abs() * l.coulomb[1]],
                    qlim: l.qlim,
                }
            })
            .collect();
        if let (Some(load), Some(last)) = (&robot.payload, links.last_mut()) {
            carry(last, load, &t_flange_tool);
        }
        let t_world_base = robot
            .base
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

    /// The design this model was made from.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    pub fn links(&self) -> &[LinkConst] {
        &self.links
    }
    /// Number of joints.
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
    /// Joint limits `[lo, hi]` of joint `i` (rad or m).
    pub fn qlim(&self, i: usize) -> [f64; 2] {
        self.links[i].qlim
    }
    /// Middle of every joint's limits (rad or m).
    pub fn q_mid(&self) -> Vec<f64> {
        self.links
            .iter()
            .map(|l| 0.5 * (l.qlim[0] + l.qlim[1]))
            .collect()
    }
}

impl Model {
    /// The same arm with `load` (tool frame) held at the tool as well: an object gripped.
    pub fn carrying(&self, load: &Payload) -> Model {
        let mut out = self.clone();
        if let Some(last) = out.links.last_mut() {
            carry(last, load, &self.t_flange_tool);
        }
        out
    }
}

/// Adds a load held at the tool to the last link's mass, centre of mass and inertia (the tool
/// is rigid on the last link frame, so the two are one body).
fn carry(last: &mut LinkConst, load: &Payload, t_flange_tool: &Pose) {
    let m_load = load.mass;
    let mass = last.mass + m_load;
    if !(mass > 0.0) {
        return;
    }
    let r_flange_tool = t_flange_tool.rotation.matrix();
    let com_load = t_flange_tool * nalgebra::Point3::from(load.com);
    let com = (last.com * last.mass + com_load.coords * m_load) / mass;
    // Each body's inertia about its own COM, moved to the common COM (parallel axes).
    let shift = |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.dot(&d) - d * d.transpose());
    let inertia_load = r_flange_tool * matrix3_from_rows(&load.inertia) * r_flange_tool.transpose();
    let inertia = last.inertia
        + shift(last.mass, last.com - com)
        + inertia_load
        + shift(m_load, com_load.coords - com);
    last.mass = mass;
    last.com = com;
    last.inertia = inertia;
    last.body = SpatialInertia::of_body(mass, &[com.x, com.y, com.z], &inertia);
}
