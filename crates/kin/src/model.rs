//! The validated robot every algorithm reads: [`Model`], with per-link constants
//! ([`LinkConst`]) precomputed from the design. Read-only; the scratch an algorithm writes is in
//! [`crate::data::Data`].

use nalgebra::{Matrix3, Vector3};

use crate::pose::{matrix3_from_rows, Pose};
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
    /// The body about its joint frame's origin, in that frame's axes, for the inertia matrix
    /// (see [`body_at_joint`]).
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

/// A general link's fixed part, `A_i = Trans(p) · r · Rz(θ) Tz(d)`: the rotation and the
/// translation (m) from frame i−1 to joint i's frame, that frame turned so that z is the joint
/// axis (see [`general_links`]). Kept apart from [`LinkConst`], which the DH hot loops read.
#[derive(Clone, Copy, Debug)]
pub struct FixedPart {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl FixedPart {
    /// No transform (what a DH link's general part would be).
    pub const IDENTITY: FixedPart = FixedPart {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// A validated robot with everything the algorithms need precomputed. Read-only.
#[derive(Clone, Debug)]
pub struct Model {
    robot: Robot,
    links: Vec<LinkConst>,
    /// One per link for a general design; empty for DH.
    fixed: Vec<FixedPart>,
    /// `R_k` of [`general_links`] for frames 1…n of a general design (frame k as the algorithms
    /// use it is link k's own frame turned by `R_k`); empty for DH, whose frames are their own.
    frame_turns: Vec<Matrix3<f64>>,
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
        let t_flange_tool = robot.t_flange_tool();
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
                    body: SpatialInertia::ZERO,
                    armature: g * g * l.motor_inertia,
                    viscous: g * g * l.viscous,
                    coulomb: [g.abs() * l.coulomb[0], g.abs() * l.coulomb[1]],
                    qlim: l.qlim,
                }
            })
            .collect();
        let (fixed, frame_turns, t_flange_tool) = if robot.convention == Convention::General {
            general_links(&robot, &mut links, &t_flange_tool)
        } else {
            (Vec::new(), Vec::new(), t_flange_tool)
        };
        if let (Some(load), Some(last)) = (&robot.payload, links.last_mut()) {
            carry(last, load, &t_flange_tool);
        }
        for link in &mut links {
            link.body = body_at_joint(robot.convention, link);
        }
        let t_world_base = robot.t_world_base();
        Ok(Model {
            gravity: Vector3::from(robot.gravity),
            robot,
            links,
            fixed,
            frame_turns,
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
    /// Link `i`'s fixed part in a general design (identity for a DH link).
    #[inline(always)]
    pub fn fixed(&self, i: usize) -> &FixedPart {
        self.fixed.get(i).unwrap_or(&FixedPart::IDENTITY)
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }
    pub fn convention(&self) -> Convention {
        self.robot.convention
    }
    /// Link `k`'s own frame (0 the base) in the world from frame `k` as [`crate::fk`] gives it,
    /// `t_world_frame`. The same pose for DH; for a general design the frame its origin and axis
    /// make (a URDF's link frame), where the algorithms' frame has z turned onto the joint axis.
    pub fn t_world_link(&self, k: usize, t_world_frame: &Pose) -> Pose {
        match k.checked_sub(1).and_then(|i| self.frame_turns.get(i)) {
            Some(r_turn) => Pose::from_parts(
                t_world_frame.translation,
                t_world_frame.rotation
                    * nalgebra::Rotation3::from_matrix_unchecked(r_turn.transpose()),
            ),
            None => *t_world_frame,
        }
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
    /// Upper bound (m) on the distance from the base origin to the tool origin over every
    /// configuration: the sum of each link's translations (a general link's fixed origin, a DH
    /// link's `a` and `d`, a prismatic joint's travel at the extreme of its limits when `limits`
    /// is set) and the tool offset; ∞ for a prismatic joint without limits. The IK's
    /// out-of-reach test and the scene's length scale both read it, for every link form.
    pub fn reach_bound_m(&self, limits: bool) -> f64 {
        let mut reach = self.t_flange_tool.translation.vector.norm();
        for (i, l) in self.links.iter().enumerate() {
            let d = if l.revolute {
                l.d.abs()
            } else if limits {
                (l.qlim[0] + l.offset)
                    .abs()
                    .max((l.qlim[1] + l.offset).abs())
            } else {
                return f64::INFINITY;
            };
            reach += self.fixed(i).p.norm() + (l.a * l.a + d * d).sqrt();
        }
        reach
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
            last.body = body_at_joint(self.convention(), last);
        }
        out
    }
}

/// The rotation that turns z onto the unit vector `axis` (the shortest such turn; half a turn
/// about x for −z).
pub(crate) fn z_onto(axis: &Vector3<f64>) -> Matrix3<f64> {
    nalgebra::Rotation3::rotation_between(&Vector3::z(), axis).map_or_else(
        || Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
        |r| *r.matrix(),
    )
}

/// The fixed parts of a general design's links (see [`FixedPart`]), its links' dynamics turned
/// to match, and the tool transform to use.
///
/// The algorithms move every joint about (or along) z, as in modified DH. So each link frame is
/// kept turned by `R_i`, which takes z onto the link's joint axis: the frame the algorithms use
/// is `L_i · R_i`, where `L_i` is the link's own frame (its joint frame moved by the joint). Then
/// `A_i = R_{i−1}ᵀ · origin_i · R_i · Rz(q)` (or `· Tz(q)` for a prismatic joint), the centre
/// of mass and inertia are turned by `R_iᵀ`, and the tool transform starts with `R_nᵀ`.
fn general_links(
    robot: &Robot,
    links: &mut [LinkConst],
    t_flange_tool: &Pose,
) -> (Vec<FixedPart>, Vec<Matrix3<f64>>, Pose) {
    let mut r_prev = Matrix3::identity();
    let mut fixed = Vec::with_capacity(links.len());
    let mut turns = Vec::with_capacity(links.len());
    for (link, design) in links.iter_mut().zip(&robot.links) {
        let origin = design.origin.unwrap_or_default();
        let axis = Vector3::from(design.joint_axis()).normalize();
        let r_align = z_onto(&axis);
        let t_prev_joint = crate::pose::pose_from_xyz_rpy(origin.xyz, origin.rpy);
        fixed.push(FixedPart {
            r: r_prev.transpose() * t_prev_joint.rotation.matrix() * r_align,
            p: r_prev.transpose() * t_prev_joint.translation.vector,
        });
        link.com = r_align.transpose() * link.com;
        link.inertia = r_align.transpose() * link.inertia * r_align;
        r_prev = r_align;
        turns.push(r_align);
    }
    let r_last = Pose::from_parts(
        nalgebra::Translation3::identity(),
        nalgebra::Rotation3::from_matrix_unchecked(r_prev.transpose()),
    );
    (fixed, turns, r_last * t_flange_tool)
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
}

/// Link `link`'s body about its joint's frame (the frame whose z is the joint axis and that
/// moves with the body), in that frame's axes. In modified DH and the general form that is the
/// link frame itself. In standard DH, link i's frame sits at the far end of the body, and the
/// joint frame is frame i−1 turned by θ and moved by d (`Rz(θ) Tz(d)`), from which the link
/// frame is `Tx(a) Rx(α)` away: there the centre of mass is `(a, 0, 0) + Rx(α)·com` and the
/// inertia `Rx(α)·I·Rx(α)ᵀ`.
fn body_at_joint(convention: Convention, link: &LinkConst) -> SpatialInertia {
    let (com, inertia) = match convention {
        Convention::Standard => {
            let (s, c) = (link.twist.sin, link.twist.cos);
            let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
            (
                Vector3::new(link.a, 0.0, 0.0) + r * link.com,
                r * link.inertia * r.transpose(),
            )
        }
        Convention::Modified | Convention::General => (link.com, link.inertia),
    };
    SpatialInertia::of_body(link.mass, &[com.x, com.y, com.z], &inertia)
}
