//! A serial chain read from a URDF file into a design in the general link form.
//!
//! The chain runs from the root link (the one link no joint has as its child) to the tip link
//! (given, else the end of the longest chain from the root, the first in the file on a tie).
//! Its revolute, continuous and prismatic joints become the design's links, named after the
//! joints, with their origins, axes, limits (±π for a continuous joint) and dynamics
//! (`damping` as viscous friction, `friction` as Coulomb friction, `effort` as the drive's
//! limit). Fixed joints fold into their neighbours: those before the first moving joint into the
//! base transform, those after the last into the tool transform, the others into the next
//! joint's origin. A link's `<inertial>` joins the body it is rigidly part of (mass, centre of
//! mass and inertia combined about the body's frame); so do the links of branches off the chain,
//! with their joints held at zero (each one named in the warnings). Every `<visual>` (box,
//! cylinder, sphere or mesh, with its material's colour) becomes a design visual of the frame
//! its link moves with; the mesh files themselves are named, not read (the app loads them).
//!
//! Refused, with the element named and nothing made: malformed XML, a DTD (no entity is ever
//! expanded), a file over [`crate::codec::MAX_FILE_BYTES`], a joint whose parent or child link is
//! missing, a link with two parents, a loop, several roots, a floating, planar or mimic joint on
//! the chain, an unknown tip, a chain without a moving joint.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node, ParsingOptions};

use crate::codec::MAX_FILE_BYTES;
use crate::general::origin_of;
use crate::human::quoted;
use crate::pose::{pose_from_xyz_rpy, pose_to_rows, Pose};
use crate::robot::{Convention, Geometry, JointType, Link, Origin, Robot, Shape, Visual};

/// The limits of a continuous joint (rad): one turn, centred on zero.
pub const DEFAULT_CONTINUOUS_LIMIT_RAD: f64 = std::f64::consts::PI;
/// XML nodes a URDF may have: far above any robot's, far below what could exhaust memory.
const MAX_NODES: u32 = 2_000_000;

/// What an import made.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    pub robot: Robot,
    /// The chain's links, root first (the tip last).
    pub chain: Vec<String>,
    /// What the design leaves out (branches held still, for one), one sentence each.
    pub warnings: Vec<String>,
}

/// A body's mass properties in some frame: mass (kg), centre of mass (m) and inertia about the
/// centre of mass (kg·m²). Kept about the centre so that one part's numbers pass unchanged.
#[derive(Clone, Copy)]
struct Mass {
    mass: f64,
    com: Vector3<f64>,
    inertia_com: Matrix3<f64>,
}

/// `m·(|d|²·E − d·dᵀ)`: the inertia of mass `m` at `d`, about the origin.
fn point_inertia(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.dot(d) - d * d.transpose()) * m
}

impl Mass {
    const ZERO: Mass = Mass {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia_com: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// An `<inertial>` in a frame where its link's frame is `t_frame_link`.
    fn of(inertial: &Inertial, t_frame_link: &Pose) -> Mass {
        Mass {
            mass: inertial.mass,
            com: Vector3::zeros(),
            inertia_com: inertial.inertia,
        }
        .moved(&(t_frame_link * inertial.t_link_com))
    }

    /// The same body in a frame where this one's frame is `t`.
    fn moved(&self, t: &Pose) -> Mass {
        let r = t.rotation.matrix();
        Mass {
            mass: self.mass,
            com: (t * nalgebra::Point3::from(self.com)).coords,
            inertia_com: r * self.inertia_com * r.transpose(),
        }
    }

    /// Both bodies as one (parallel axes to the common centre of mass).
    fn add(self, o: Mass) -> Mass {
        let mass = self.mass + o.mass;
        if !(mass > 0.0) {
            return Mass {
                inertia_com: self.inertia_com + o.inertia_com,
                ..Mass::ZERO
            };
        }
        if !(o.mass > 0.0) && o.inertia_com == Matrix3::zeros() {
            return self;
        }
        if !(self.mass > 0.0) && self.inertia_com == Matrix3::zeros() {
            return o;
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        Mass {
            mass,
            com,
            inertia_com: self.inertia_com
                + point_inertia(self.mass, &(self.com - com))
                + o.inertia_com
                + point_inertia(o.mass, &(o.com - com)),
        }
    }
}

struct Inertial {
    mass: f64,
    t_link_com: Pose,
    /// About the centre of mass, in the `<inertial><origin>` frame's axes.
    inertia: Matrix3<f64>,
}

struct UrdfLink<'a> {
    name: &'a str,
    inertial: Option<Inertial>,
    color: Option<String>,
    visuals: Vec<UrdfVisual>,
}

/// A `<visual>` in its link's frame.
struct UrdfVisual {
    t_link_visual: Pose,
    /// `t_link_visual` as the file writes it (kept where the link is its body's frame).
    origin: Origin,
    geometry: Geometry,
    color: Option<String>,
}

struct UrdfJoint<'a> {
    name: &'a str,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    t_parent_joint: Pose,
    /// `t_parent_joint` as the file writes it (kept where nothing is folded into it).
    origin: Origin,
    axis: [f64; 3],
    limit: Option<[f64; 2]>,
    effort: Option<f64>,
    damping: f64,
    friction: f64,
    mimic: bool,
}

/// Where an element is, for a message: `joint "elbow" (line 40)`.
fn place(node: Node, kind: &str, name: &str) -> String {
    let line = node.document().text_pos_at(node.range().start).row;
    format!("{kind} {} (line {line})", quoted(name))
}

/// `n` numbers from attribute `attr` of `node` (`default` when it has none).
fn numbers<const N: usize>(
    node: Node,
    attr: &str,
    default: [f64; N],
    at: &str,
) -> Result<[f64; N], String> {
    let Some(text) = node.attribute(attr) else {
        return Ok(default);
    };
    let values: Vec<f64> = text
        .split_ascii_whitespace()
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .map_err(|_| format!("{at}: {attr}={} is not {N} numbers", quoted(text)))?;
    let out: [f64; N] = values
        .try_into()
        .map_err(|_| format!("{at}: {attr}={} is not {N} numbers", quoted(text)))?;
    match out.iter().find(|x| !x.is_finite()) {
        Some(_) => Err(format!(
            "{at}: {attr}={} holds a non-finite number",
            quoted(text)
        )),
        None => Ok(out),
    }
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// The `<origin xyz rpy>` child of `node` as written (zeros when it has none).
fn origin_numbers(node: Node, at: &str) -> Result<Origin, String> {
    match child(node, "origin") {
        None => Ok(Origin::default()),
        Some(o) => Ok(Origin {
            xyz: numbers::<3>(o, "xyz", [0.0; 3], at)?,
            rpy: numbers::<3>(o, "rpy", [0.0; 3], at)?,
        }),
    }
}

/// The `<origin xyz rpy>` child of `node` as a transform (identity when it has none).
fn origin(node: Node, at: &str) -> Result<Pose, String> {
    let o = origin_numbers(node, at)?;
    Ok(pose_from_xyz_rpy(o.xyz, o.rpy))
}

fn inertial(node: Node, at: &str) -> Result<Option<Inertial>, String> {
    let Some(i) = child(node, "inertial") else {
        return Ok(None);
    };
    let mass = match child(i, "mass") {
        Some(m) => numbers::<1>(m, "value", [0.0], at)?[0],
        None => 0.0,
    };
    let inertia = match child(i, "inertia") {
        None => Matrix3::zeros(),
        Some(t) => {
            let get = |a: &str| numbers::<1>(t, a, [0.0], at).map(|v| v[0]);
            let (xx, xy, xz) = (get("ixx")?, get("ixy")?, get("ixz")?);
            let (yy, yz, zz) = (get("iyy")?, get("iyz")?, get("izz")?);
            Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
        }
    };
    if mass < 0.0 {
        return Err(format!(
            "{at}: <inertial><mass value=\"{mass}\"> is negative; a mass is 0 or more"
        ));
    }
    if let Some(problem) = crate::validate::inertia_problem(&inertia) {
        return Err(format!("{at}: <inertial><inertia>: {problem}"));
    }
    Ok(Some(Inertial {
        mass,
        t_link_com: origin(i, at)?,
        inertia,
    }))
}

/// `#rrggbb` of an `rgba` colour (0…1 each).
fn hex(rgba: [f64; 4]) -> String {
    let byte = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        byte(rgba[0]),
        byte(rgba[1]),
        byte(rgba[2])
    )
}

/// The colour of `<visual>` `visual`'s material, given there or by name at the top level.
fn material_color(
    visual: Node,
    materials: &HashMap<&str, String>,
    at: &str,
) -> Result<Option<String>, String> {
    let Some(material) = child(visual, "material") else {
        return Ok(None);
    };
    if let Some(c) = child(material, "color") {
        return Ok(Some(hex(numbers::<4>(
            c,
            "rgba",
            [0.7, 0.7, 0.7, 1.0],
            at,
        )?)));
    }
    Ok(material
        .attribute("name")
        .and_then(|n| materials.get(n).cloned()))
}

/// The `<visual>`s of `link`; one whose geometry LinkLab cannot draw is left out with a
/// warning.
fn visuals(
    link: Node,
    materials: &HashMap<&str, String>,
    at: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<UrdfVisual>, String> {
    let mut out = Vec::new();
    for v in link.children().filter(|c| c.has_tag_name("visual")) {
        let at = format!(
            "{at}, <visual> (line {})",
            v.document().text_pos_at(v.range().start).row
        );
        // A visual without geometry draws nothing (its material may still colour the link).
        let Some(g) = child(v, "geometry").and_then(|g| g.children().find(Node::is_element)) else {
            continue;
        };
        let one = |attr: &str| numbers::<1>(g, attr, [0.0], &at).map(|v| v[0]);
        let geometry = match g.tag_name().name() {
            "box" => Geometry::Solid(Shape::Box {
                size: numbers::<3>(g, "size", [0.0; 3], &at)?,
            }),
            "cylinder" => Geometry::Solid(Shape::Cylinder {
                radius: one("radius")?,
                height: one("length")?,
            }),
            "sphere" => Geometry::Solid(Shape::Sphere {
                radius: one("radius")?,
            }),
            "mesh" => Geometry::Mesh {
                mesh: g.attribute("filename").unwrap_or("").to_string(),
                scale: numbers::<3>(g, "scale", [1.0; 3], &at)?,
            },
            other => {
                warnings.push(format!(
                    "{at}: a <{other}> is not a URDF geometry: not drawn"
                ));
                continue;
            }
        };
        let degenerate = match &geometry {
            Geometry::Solid(Shape::Box { size }) => size.iter().any(|s| !(*s > 0.0)),
            Geometry::Solid(Shape::Cylinder { radius, height }) => {
                !(*radius > 0.0 && *height > 0.0)
            }
            Geometry::Solid(Shape::Sphere { radius }) => !(*radius > 0.0),
            Geometry::Mesh { mesh, scale } => mesh.is_empty() || scale.contains(&0.0),
        };
        if degenerate {
            warnings.push(format!(
                "{at}: its <{}> has no size: not drawn",
                g.tag_name().name()
            ));
            continue;
        }
        let origin = origin_numbers(v, &at)?;
        out.push(UrdfVisual {
            t_link_visual: pose_from_xyz_rpy(origin.xyz, origin.rpy),
            origin,
            geometry,
            color: material_color(v, materials, &at)?,
        });
    }
    Ok(out)
}

fn read_joint<'a>(node: Node<'a, 'a>) -> Result<UrdfJoint<'a>, String> {
    let name = node.attribute("name").unwrap_or("");
    let at = place(node, "joint", name);
    let kind = node.attribute("type").unwrap_or("");
    let link_of = |tag: &str| -> Result<&'a str, String> {
        child(node, tag)
            .and_then(|n| n.attribute("link"))
            .ok_or_else(|| format!("{at}: has no <{tag} link=…>"))
    };
    let (parent, child_link) = (link_of("parent")?, link_of("child")?);
    let limit = match child(node, "limit") {
        Some(l) if l.has_attribute("lower") || l.has_attribute("upper") => Some([
            numbers::<1>(l, "lower", [0.0], &at)?[0],
            numbers::<1>(l, "upper", [0.0], &at)?[0],
        ]),
        _ => None,
    };
    let effort = match child(node, "limit") {
        Some(l) if l.has_attribute("effort") => Some(numbers::<1>(l, "effort", [0.0], &at)?[0]),
        _ => None,
    };
    let (damping, friction) = match child(node, "dynamics") {
        Some(d) => (
            numbers::<1>(d, "damping", [0.0], &at)?[0],
            numbers::<1>(d, "friction", [0.0], &at)?[0],
        ),
        None => (0.0, 0.0),
    };
    let joint_origin = origin_numbers(node, &at)?;
    Ok(UrdfJoint {
        name,
        kind,
        parent,
        child: child_link,
        t_parent_joint: pose_from_xyz_rpy(joint_origin.xyz, joint_origin.rpy),
        origin: joint_origin,
        axis: match child(node, "axis") {
            Some(a) => numbers::<3>(a, "xyz", [1.0, 0.0, 0.0], &at)?,
            None => [1.0, 0.0, 0.0],
        },
        limit,
        effort,
        damping,
        friction,
        mimic: child(node, "mimic").is_some(),
    })
}

/// Reads the serial chain of `text` (a URDF file) ending at link `tip` (else the end of the
/// longest chain from the root) into a design; see the module docs.
pub fn import(text: &str, tip: Option<&str>) -> Result<Imported, String> {
    if text.len() > MAX_FILE_BYTES {
        return Err(format!(
            "the file is {} bytes, more than the {MAX_FILE_BYTES} a URDF may be",
            text.len()
        ));
    }
    let options = ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_NODES,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options)
        .map_err(|e| format!("not a readable URDF (XML): {e}"))?;
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(format!(
            "not a URDF: the top element is <{}>, not <robot>",
            root.tag_name().name()
        ));
    }
    let mut materials = HashMap::new();
    for m in root.children().filter(|c| c.has_tag_name("material")) {
        if let (Some(name), Some(c)) = (m.attribute("name"), child(m, "color")) {
            let at = place(m, "material", name);
            materials.insert(
                name,
                hex(numbers::<4>(c, "rgba", [0.7, 0.7, 0.7, 1.0], &at)?),
            );
        }
    }
    let mut links: Vec<UrdfLink> = Vec::new();
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    let mut warnings = Vec::new();
    for node in root.children().filter(|c| c.has_tag_name("link")) {
        let name = node.attribute("name").unwrap_or("");
        let at = place(node, "link", name);
        if link_index.insert(name, links.len()).is_some() {
            return Err(format!("{at}: a second link of that name"));
        }
        let inertial = inertial(node, &at)?;
        // Kept, with a word: public files break it (PR2's sensor_mount_link) and Pinocchio reads
        // them; MuJoCo refuses them.
        if let Some(problem) = inertial
            .as_ref()
            .and_then(|i| crate::validate::inertia_triangle_problem(&i.inertia))
        {
            warnings.push(format!(
                "{at}: <inertial><inertia> {problem}; kept as written, but no real body has such an inertia"
            ));
        }
        // The link's colour: its first visual's material.
        let color = match node
            .children()
            .find(|c| c.has_tag_name("visual") && child(*c, "material").is_some())
        {
            Some(v) => material_color(v, &materials, &at)?,
            None => None,
        };
        links.push(UrdfLink {
            name,
            inertial,
            color,
            visuals: visuals(node, &materials, &at, &mut warnings)?,
        });
    }
    let joint_nodes: Vec<Node> = root
        .children()
        .filter(|c| c.has_tag_name("joint"))
        .collect();
    let mut joints = Vec::with_capacity(joint_nodes.len());
    // The joint each link hangs from.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for node in &joint_nodes {
        let j = read_joint(*node)?;
        let at = place(*node, "joint", j.name);
        let index = |link: &str, role: &str| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| format!("{at}: its {role} link {} is not defined", quoted(link)))
        };
        let (p, c) = (index(j.parent, "parent")?, index(j.child, "child")?);
        if let Some(other) = parent_joint[c] {
            return Err(format!(
                "{at}: link {} already hangs from joint {}: a link with two parents is not a tree (a loop?)",
                quoted(j.child),
                quoted(joints_name(&joints, other))
            ));
        }
        parent_joint[c] = Some(joints.len());
        children[p].push(joints.len());
        joints.push((j, p, c, *node));
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let root_link = match roots.as_slice() {
        [one] => *one,
        [] => return Err("every link hangs from a joint: the joints form a loop".into()),
        many => {
            let names: Vec<String> = many
                .iter()
                .take(5)
                .map(|&i| quoted(links[i].name))
                .collect();
            return Err(format!(
                "{} links have no parent ({}): a URDF for LinkLab is one tree",
                many.len(),
                names.join(", ")
            ));
        }
    };
    // Depth (joints from the root) of every link reachable from the root, in file order.
    let mut depth = vec![usize::MAX; links.len()];
    let mut order = vec![root_link];
    depth[root_link] = 0;
    let mut k = 0;
    while k < order.len() {
        let l = order[k];
        for &j in &children[l] {
            let c = joints[j].2;
            depth[c] = depth[l] + 1;
            order.push(c);
        }
        k += 1;
    }
    if order.len() < links.len() {
        let lost = (0..links.len())
            .find(|&i| depth[i] == usize::MAX)
            .unwrap_or(0);
        return Err(format!(
            "link {} is not connected to the root {}: the joints form a loop",
            quoted(links[lost].name),
            quoted(links[root_link].name)
        ));
    }
    let tip_link = match tip {
        Some(name) => *link_index
            .get(name)
            .ok_or_else(|| format!("no link named {} to end the chain at (--tip)", quoted(name)))?,
        None => {
            let deepest = depth.iter().copied().max().unwrap_or(0);
            (0..links.len())
                .find(|&i| depth[i] == deepest)
                .unwrap_or(root_link)
        }
    };
    // The chain's joints, root first.
    let mut chain_joints = Vec::new();
    let mut at_link = tip_link;
    while let Some(j) = parent_joint[at_link] {
        chain_joints.push(j);
        at_link = joints[j].1;
    }
    chain_joints.reverse();
    let mut on_chain = vec![false; links.len()];
    on_chain[root_link] = true;
    for &j in &chain_joints {
        on_chain[joints[j].2] = true;
    }

    let mut held_still = Vec::new();
    let tree = Tree {
        links: &links,
        joints: &joints,
        children: &children,
        on_chain: &on_chain,
    };
    let mut design_links: Vec<Link> = Vec::new();
    // The transform from the current body's frame (the root's, then each moving link's) to the
    // link reached through fixed joints, and the links of that body so far, each with its
    // transform from the body's frame.
    let mut t_body_link = Pose::identity();
    let mut parts = tree.rigid_links(root_link, &Pose::identity(), &mut held_still);
    let mut base: Option<Pose> = None;
    let mut visuals = Vec::new();
    for &j in &chain_joints {
        let (joint, _, c, node) = &joints[j];
        let at = place(*node, "joint", joint.name);
        let t_body_joint = t_body_link * joint.t_parent_joint;
        let joint_type = match joint.kind {
            "fixed" => {
                t_body_link = t_body_joint;
                parts.extend(tree.rigid_links(*c, &t_body_link, &mut held_still));
                continue;
            }
            "revolute" | "continuous" => JointType::Revolute,
            "prismatic" => JointType::Prismatic,
            "floating" | "planar" => {
                return Err(format!(
                    "{at}: a {} joint on the chain; LinkLab's joints turn or slide along one axis",
                    joint.kind
                ))
            }
            other => return Err(format!("{at}: unknown joint type {}", quoted(other))),
        };
        if joint.mimic {
            return Err(format!(
                "{at}: mimics another joint; LinkLab's joints are independent (end the chain before it with --tip)"
            ));
        }
        // The body so far is the previous moving link's (or, before the first moving joint, the
        // base's: fixed to the world, its mass moves nothing, and its frame is the base pose).
        // The file's own xyz / rpy where no fixed joint folds into this joint's origin (exact),
        // else the product's, taken apart by a well-conditioned formula.
        let origin = match base {
            None => {
                base = Some(t_body_link);
                tree.add_visuals(&mut visuals, 0, &parts, &t_body_link.inverse());
                joint.origin
            }
            Some(_) => {
                set_body(design_links.last_mut(), &tree.mass(&parts));
                tree.add_visuals(&mut visuals, design_links.len(), &parts, &Pose::identity());
                if t_body_link == Pose::identity() {
                    joint.origin
                } else {
                    origin_of(&t_body_joint)
                }
            }
        };
        let mut link = Link::general(joint.name, joint_type, origin, joint.axis);
        link.qlim = match (joint.kind, joint.limit) {
            ("continuous", _) => [-DEFAULT_CONTINUOUS_LIMIT_RAD, DEFAULT_CONTINUOUS_LIMIT_RAD],
            (_, Some(l)) => l,
            (_, None) => {
                warnings.push(format!(
                    "{at} has no <limit lower upper>: the default limits are used"
                ));
                crate::robot::default_qlim(joint_type)
            }
        };
        link.home = 0.0_f64.clamp(link.qlim[0], link.qlim[1]);
        link.viscous = joint.damping;
        link.coulomb = [joint.friction, -joint.friction];
        link.tau_max = joint.effort.filter(|e| *e > 0.0);
        link.color = links[*c].color.clone();
        design_links.push(link);
        t_body_link = Pose::identity();
        parts = tree.rigid_links(*c, &Pose::identity(), &mut held_still);
    }
    if design_links.is_empty() {
        return Err(format!(
            "the chain from {} to {} has no revolute, continuous or prismatic joint",
            quoted(links[root_link].name),
            quoted(links[tip_link].name)
        ));
    }
    set_body(design_links.last_mut(), &tree.mass(&parts));
    tree.add_visuals(&mut visuals, design_links.len(), &parts, &Pose::identity());
    for name in &held_still {
        warnings.push(format!(
            "joint {} is off the chain: held at zero, its links' mass carried by the chain",
            quoted(name)
        ));
    }
    let name = root.attribute("name").unwrap_or("URDF robot");
    let mut robot = Robot::new(name, Convention::General, design_links);
    robot.base = base
        .filter(|b| *b != Pose::identity())
        .map(|b| pose_to_rows(&b));
    robot.tool = (t_body_link != Pose::identity()).then(|| pose_to_rows(&t_body_link));
    robot.visuals = visuals;
    let mut chain = vec![links[root_link].name.to_string()];
    chain.extend(
        chain_joints
            .iter()
            .map(|&j| links[joints[j].2].name.to_string()),
    );
    Ok(Imported {
        robot,
        chain,
        warnings,
    })
}

/// Sets a design link's mass, centre of mass and inertia to `body`'s (about the link's frame).
fn set_body(link: Option<&mut Link>, body: &Mass) {
    if let Some(link) = link {
        link.mass = body.mass;
        link.com = body.com.into();
        link.inertia = std::array::from_fn(|r| std::array::from_fn(|k| body.inertia_com[(r, k)]));
    }
}

/// The URDF's links and joints as a tree, with the chain marked.
struct Tree<'t, 'a> {
    links: &'t [UrdfLink<'a>],
    joints: &'t [(UrdfJoint<'a>, usize, usize, Node<'a, 'a>)],
    children: &'t [Vec<usize>],
    on_chain: &'t [bool],
}

impl Tree<'_, '_> {
    /// Link `l` at `t_body_l` and every link of the branches hanging off the chain from it,
    /// each with its transform from the body's frame (the branches' joints at zero, their names
    /// added to `held_still`).
    fn rigid_links(
        &self,
        l: usize,
        t_body_l: &Pose,
        held_still: &mut Vec<String>,
    ) -> Vec<(usize, Pose)> {
        let mut out = Vec::new();
        let mut stack = vec![(l, *t_body_l)];
        while let Some((link, t_body_link)) = stack.pop() {
            out.push((link, t_body_link));
            for &j in &self.children[link] {
                let (joint, _, c, _) = &self.joints[j];
                if self.on_chain[*c] {
                    continue;
                }
                if joint.kind != "fixed" {
                    held_still.push(joint.name.to_string());
                }
                stack.push((*c, t_body_link * joint.t_parent_joint));
            }
        }
        out
    }

    /// The mass of a body made of `parts` (links with their transforms from the body's frame).
    fn mass(&self, parts: &[(usize, Pose)]) -> Mass {
        parts.iter().fold(Mass::ZERO, |total, (link, t_body_link)| {
            match &self.links[*link].inertial {
                Some(i) => total.add(Mass::of(i, t_body_link)),
                None => total,
            }
        })
    }

    /// Appends the visuals of a body made of `parts` as visuals of design frame `frame`, whose
    /// pose in the body's frame is `t_frame_body`. A visual keeps the file's own xyz / rpy
    /// where its link is the frame itself.
    fn add_visuals(
        &self,
        out: &mut Vec<Visual>,
        frame: usize,
        parts: &[(usize, Pose)],
        t_frame_body: &Pose,
    ) {
        for (link, t_body_link) in parts {
            let t_frame_link = t_frame_body * t_body_link;
            for v in &self.links[*link].visuals {
                let origin = if t_frame_link == Pose::identity() {
                    v.origin
                } else {
                    origin_of(&(t_frame_link * v.t_link_visual))
                };
                out.push(Visual {
                    frame,
                    geometry: v.geometry.clone(),
                    xyz: origin.xyz,
                    rpy: origin.rpy,
                    color: v.color.clone(),
                });
            }
        }
    }
}

fn joints_name<'a>(joints: &'a [(UrdfJoint, usize, usize, Node)], j: usize) -> &'a str {
    joints[j].0.name
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{rne, RneTerms};
    use crate::{fk, presets, Data, Model};

    /// Every preset, the Puma 560 in modified DH with a base, a tool, an offset and a payload,
    /// and general designs with turned axes.
    fn designs() -> Vec<Robot> {
        let mut robots = presets::designs_for_tests();
        let puma = robots.last_mut().expect("the Puma variant");
        puma.payload = Some(crate::robot::Payload {
            mass: 2.5,
            com: [0.01, -0.02, 0.08],
            inertia: [[0.01, 0.001, 0.0], [0.001, 0.02, 0.0], [0.0, 0.0, 0.015]],
        });
        let mut turned = crate::general::from_dh(&presets::robot("ur5").unwrap());
        turned.links[1].origin.as_mut().unwrap().rpy = [0.3, -1.2, 2.0];
        turned.links[2].axis = Some([0.0, 0.6, 0.8]);
        turned.links[4].axis = Some([-1.0, 0.0, 0.0]);
        robots.push(turned);
        robots
    }

    #[test]
    fn export_then_import_gives_the_same_fk_and_torques() {
        let mut rng = crate::rng::SplitMix64::new(21);
        for mut robot in designs() {
            // URDF has no motor inertia or gear ratio; friction is checked on its own below.
            for l in &mut robot.links {
                l.motor_inertia = 0.0;
            }
            let name = robot.name.clone();
            let model = Model::new(robot).unwrap();
            let text = crate::urdf::export(&model).text;
            let imported = import(&text, None).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(imported.chain.first().map(String::as_str), Some("world"));
            assert_eq!(imported.chain.last().map(String::as_str), Some("tool"));
            // The Toolbox's Puma 560 data breaks the triangle inequality: said, nothing else.
            let others: Vec<&String> = imported
                .warnings
                .iter()
                .filter(|w| !w.contains("breaks the triangle inequality"))
                .collect();
            assert_eq!(others, Vec::<&String>::new());
            let back = Model::new(imported.robot).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(back.dof(), model.dof());
            let n = model.dof();
            let (mut d1, mut d2) = (Data::new(&model), Data::new(&back));
            let mut terms = RneTerms::full(&model);
            terms.friction = false;
            for _ in 0..10 {
                let mut q = vec![0.0; model.dof()];
                rng.config_within_limits(&model, &mut q);
                let qd: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
                let qdd: Vec<f64> = (0..n).map(|_| 2.0 * rng.next_f64() - 1.0).collect();
                let (t1, t2) = (fk::end_effector(&model, &q), fk::end_effector(&back, &q));
                let err = (t1.to_homogeneous() - t2.to_homogeneous()).abs().max();
                assert!(err < 1e-12, "{name}: FK differs by {err:e}");
                let (mut tau1, mut tau2) = (vec![0.0; n], vec![0.0; n]);
                rne(&model, &mut d1, &q, &qd, &qdd, terms, &mut tau1);
                rne(&back, &mut d2, &q, &qd, &qdd, terms, &mut tau2);
                let scale = tau1.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                for (a, b) in tau1.iter().zip(&tau2) {
                    assert!(
                        (a - b).abs() < 1e-12 * scale,
                        "{name}: RNE {tau1:?} vs {tau2:?}"
                    );
                }
            }
            // Friction arrives on the joint side: viscous G²·B, Coulomb the mean |G|·Tc.
            for (l, m) in back.robot().links.iter().zip(&model.robot().links) {
                let g = m.gear_ratio;
                assert_eq!(l.viscous, g * g * m.viscous, "{name}");
                assert_eq!(
                    l.coulomb[0],
                    g.abs() * 0.5 * (m.coulomb[0] - m.coulomb[1]),
                    "{name}"
                );
            }
        }
    }

    const ARM: &str = r#"<?xml version="1.0"?>
<robot name="two">
  <material name="orange"><color rgba="1 0.5 0 1"/></material>
  <link name="world"/>
  <joint name="fix" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 0.5"/></joint>
  <link name="base"><inertial><mass value="9"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/></joint>
  <link name="upper">
    <visual><material name="orange"/></visual>
    <inertial><origin xyz="0.5 0 0"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="camera_mount" type="revolute"><parent link="upper"/><child link="camera"/><origin xyz="0.2 0 0"/><limit lower="-1" upper="1"/></joint>
  <link name="camera"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="30"/><dynamics damping="0.1" friction="0.2"/></joint>
  <link name="fore"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="flange" type="fixed"><parent link="fore"/><child link="hand"/><origin xyz="1 0 0"/></joint>
  <link name="hand"><inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
</robot>"#;

    #[test]
    fn a_planar_arm_with_a_branch_and_fixed_joints() {
        let imported = import(ARM, None).unwrap();
        assert_eq!(imported.chain, ["world", "base", "upper", "fore", "hand"]);
        assert_eq!(imported.warnings.len(), 1, "{:?}", imported.warnings);
        assert!(imported.warnings[0].contains("camera_mount"));
        let robot = &imported.robot;
        let names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["shoulder", "elbow"]);
        assert_eq!(
            robot.links[0].qlim,
            [-std::f64::consts::PI, std::f64::consts::PI]
        );
        assert_eq!(robot.links[1].qlim, [-2.0, 2.0]);
        assert_eq!(robot.links[1].tau_max, Some(30.0));
        assert_eq!(
            (robot.links[1].viscous, robot.links[1].coulomb),
            (0.1, [0.2, -0.2])
        );
        assert_eq!(robot.links[0].color.as_deref(), Some("#ff8000"));
        // The upper arm carries the camera (1 kg at 0.2 m) and its own 2 kg at 0.5 m.
        assert_eq!(robot.links[0].mass, 3.0);
        assert!((robot.links[0].com[0] - 0.4).abs() < 1e-15);
        // The forearm carries the hand (0.5 kg at 1 m): the tool is there.
        assert_eq!(robot.links[1].mass, 1.5);
        let model = Model::new(robot.clone()).unwrap();
        let q = [0.5, -0.8];
        let t = fk::end_effector(&model, &q);
        let (x, y) = (
            q[0].cos() + (q[0] + q[1]).cos(),
            q[0].sin() + (q[0] + q[1]).sin(),
        );
        assert!((t.translation.vector - Vector3::new(x, y, 0.5)).norm() < 1e-14);
        // Gravity along −y: the holding torques are the weights' moments about each joint.
        let mut m = model.robot().clone();
        m.gravity = [0.0, -9.81, 0.0];
        let model = Model::new(m).unwrap();
        let mut data = Data::new(&model);
        let mut tau = [0.0; 2];
        crate::dynamics::gravload(&model, &mut data, &q, &mut tau);
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        let elbow = 9.81 * (1.0 * 0.5 * c12 + 0.5 * 1.0 * c12);
        let shoulder = 9.81 * (2.0 * 0.5 * c1 + 1.0 * 0.2 * c1 + 1.5 * c1) + elbow;
        assert!((tau[1] - elbow).abs() < 1e-12, "{} vs {elbow}", tau[1]);
        assert!(
            (tau[0] - shoulder).abs() < 1e-12,
            "{} vs {shoulder}",
            tau[0]
        );
        // --tip picks the branch instead.
        let to_camera = import(ARM, Some("camera")).unwrap();
        let names: Vec<&str> = to_camera
            .robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .collect();
        assert_eq!(names, ["shoulder", "camera_mount"]);
    }

    #[test]
    fn what_is_not_a_serial_chain_is_refused_with_the_element_named() {
        let cases: &[(&str, &str)] = &[
            ("<robot", "not a readable URDF"),
            (
                "<?xml version=\"1.0\"?><!DOCTYPE r [<!ENTITY e \"x\">]><robot name=\"r\"/>",
                "not a readable URDF",
            ),
            ("<model/>", "not <robot>"),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="c"/></joint></robot>"#,
                "joint \"j\" (line 1): its child link \"c\" is not defined",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j1" type="revolute"><parent link="a"/><child link="c"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/></joint></robot>"#,
                "joint \"j2\" (line 3): link \"c\" already hangs from joint \"j1\"",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="a"/></joint></robot>"#,
                "loop",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#,
                "2 links have no parent",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#,
                "joint \"free\" (line 1): a floating joint",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="f" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
                "no revolute, continuous or prismatic joint",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="m" type="revolute"><parent link="a"/><child link="b"/><mimic joint="x"/></joint></robot>"#,
                "joint \"m\" (line 1): mimics another joint",
            ),
            (
                r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 2"/></joint></robot>"#,
                "xyz=\"1 2\" is not 3 numbers",
            ),
            (
                r#"<robot name="r"><link name="a"/>
<link name="b"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>"#,
                "link \"b\" (line 2): <inertial><mass value=\"-2\"> is negative",
            ),
            (
                r#"<robot name="r"><link name="a"/>
<link name="b"><inertial><mass value="2"/><inertia ixx="1" iyy="-1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>"#,
                "link \"b\" (line 2): <inertial><inertia>: not positive semi-definite",
            ),
        ];
        for (text, want) in cases {
            let e = import(text, None).unwrap_err();
            assert!(e.contains(want), "{text}\n→ {e}\n(wanted {want})");
        }
        // An inertia no real body has (a moment above the other two together) is kept, named.
        let odd = r#"<robot name="r"><link name="a"/>
<link name="b"><inertial><mass value="2"/><inertia ixx="1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>"#;
        let imported = import(odd, None).unwrap();
        assert!(imported.warnings[0].starts_with(
            "link \"b\" (line 2): <inertial><inertia> breaks the triangle inequality"
        ));
        assert_eq!(imported.robot.links[0].inertia[0][0], 1.0);
        assert!(import(ARM, Some("nowhere"))
            .unwrap_err()
            .contains("no link named \"nowhere\""));
        let huge = " ".repeat(MAX_FILE_BYTES + 1);
        assert!(import(&huge, None).unwrap_err().contains("more than"));
    }
}
