//! The design as a URDF (Unified Robot Description Format) file, for ROS, Pinocchio, PyBullet
//! and urdf-loaders: a serial chain `world` → `base` (fixed, the design's base transform) →
//! `link1` … `linkN` (one revolute or prismatic joint each) → `tool` (fixed, the tool
//! transform), with each joint's limits and each link's mass, centre of mass and inertia (a
//! payload merged into the last link, as LinkLab merges it).
//!
//! Every DH link is split into a fixed part before its joint's motion, the motion (a turn about
//! or a slide along z) and a fixed part after it: frame i = frame i−1 · pre_i · M(q_i) · post_i.
//! Standard DH: pre = Rz(offset) (prismatic: Rz(θ) Tz(offset)), post = Tz(d) Tx(a) Rx(α)
//! (prismatic: Tx(a) Rx(α)); modified DH: pre = Rx(α) Tx(a) Rz(offset) Tz(d) (prismatic:
//! Rx(α) Tx(a) Rz(θ) Tz(offset)), post = identity. A URDF link's frame is its joint's frame
//! after the motion, so joint i's origin is post_{i−1} · pre_i and link i's inertial origin is
//! post_i applied to its centre of mass, with post_i's axes for its inertia.
//!
//! URDF has no gear ratio or motor inertia: joint `<dynamics>` carries the joint-side viscous
//! damping G²·B and the mean Coulomb friction |G|·(Tc+ − Tc−)/2. Limits: `lower`/`upper` from
//! `qlim`, `effort` from `tau_max` (1e6 where the design sets none), `velocity` 1e6 (a design
//! has no speed limits; URDF requires the attribute).

use std::fmt::Write;

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::human::exact;
use crate::model::Model;
use crate::pose::{pose_from_rows, Pose};
use crate::robot::{Convention, JointType, Link};

/// The `effort` and `velocity` written where the design gives no limit.
const NO_LIMIT: f64 = 1e6;

fn rz(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn rx(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn shift(x: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, 0.0, z), Rotation3::identity())
}

/// `(pre, post)` of link `l` (see the module docs).
fn split(convention: Convention, l: &Link) -> (Pose, Pose) {
    let revolute = l.joint == JointType::Revolute;
    match (convention, revolute) {
        (Convention::Standard, true) => (
            rz(l.offset),
            shift(0.0, l.d) * shift(l.a, 0.0) * rx(l.alpha),
        ),
        (Convention::Standard, false) => (
            rz(l.theta) * shift(0.0, l.offset),
            shift(l.a, 0.0) * rx(l.alpha),
        ),
        (Convention::Modified, true) => (
            rx(l.alpha) * shift(l.a, 0.0) * rz(l.offset) * shift(0.0, l.d),
            Pose::identity(),
        ),
        (Convention::Modified, false) => (
            rx(l.alpha) * shift(l.a, 0.0) * rz(l.theta) * shift(0.0, l.offset),
            Pose::identity(),
        ),
    }
}

/// `<origin xyz="…" rpy="…"/>` of `t` (rpy: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF reads it).
fn origin(t: &Pose) -> String {
    let p = t.translation.vector;
    let (roll, pitch, yaw) = t.rotation.euler_angles();
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        exact(p.x),
        exact(p.y),
        exact(p.z),
        exact(roll),
        exact(pitch),
        exact(yaw)
    )
}

/// `s` for an XML attribute value.
fn attr(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Joint names: the design's link names where they are unique and not empty, else `jointK`.
fn joint_names(links: &[Link]) -> Vec<String> {
    links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let name = l.name.trim();
            let unique = links.iter().filter(|o| o.name.trim() == name).count() == 1;
            if name.is_empty() || !unique || name == "base_joint" || name == "tool_joint" {
                format!("joint{}", i + 1)
            } else {
                name.to_string()
            }
        })
        .collect()
}

/// The URDF of `model`'s design (see the module docs).
pub fn export(model: &Model) -> String {
    let robot = model.robot();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<?xml version=\"1.0\"?>\n<!-- LinkLab design, written by `linklab urdf export`. SI units: m, kg, s, rad. -->\n<robot name=\"{}\">\n  <link name=\"world\"/>\n  <joint name=\"base_joint\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"base\"/>\n    {}\n  </joint>\n  <link name=\"base\"/>",
        attr(&robot.name),
        origin(&robot.base.as_ref().map(pose_from_rows).unwrap_or_else(Pose::identity)),
    );
    let names = joint_names(&robot.links);
    let mut post_before = Pose::identity();
    let mut parent = String::from("base");
    for (i, (l, c)) in robot.links.iter().zip(model.links()).enumerate() {
        let (pre, post) = split(robot.convention, l);
        let child = format!("link{}", i + 1);
        let kind = match l.joint {
            JointType::Revolute => "revolute",
            JointType::Prismatic => "prismatic",
        };
        let g = l.gear_ratio;
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {}\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>\n    <dynamics damping=\"{}\" friction=\"{}\"/>\n  </joint>",
            attr(&names[i]),
            origin(&(post_before * pre)),
            exact(l.qlim[0]),
            exact(l.qlim[1]),
            exact(l.tau_max.unwrap_or(NO_LIMIT)),
            exact(NO_LIMIT),
            exact(g * g * l.viscous),
            exact(g.abs() * 0.5 * (l.coulomb[0] - l.coulomb[1])),
        );
        // Link i's dynamics, given in DH frame i = this link's frame · post.
        let com = post * nalgebra::Point3::from(c.com);
        let inertial = Pose::from_parts(com.coords.into(), post.rotation);
        let m = c.inertia;
        let _ = writeln!(
            out,
            "  <link name=\"{child}\">\n    <inertial>\n      {}\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n  </link>",
            origin(&inertial),
            exact(c.mass),
            exact(m[(0, 0)]),
            exact(m[(0, 1)]),
            exact(m[(0, 2)]),
            exact(m[(1, 1)]),
            exact(m[(1, 2)]),
            exact(m[(2, 2)]),
        );
        post_before = post;
        parent = child;
    }
    let tool = robot
        .tool
        .as_ref()
        .map(pose_from_rows)
        .unwrap_or_else(Pose::identity);
    let _ = writeln!(
        out,
        "  <joint name=\"tool_joint\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    <child link=\"tool\"/>\n    {}\n  </joint>\n  <link name=\"tool\"/>\n</robot>",
        origin(&(post_before * tool)),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, presets};

    /// FK through the exported chain's own transforms: base · Π (origin_i · M(q_i)) · tool
    /// origin, from the numbers as written (parsed back from the text).
    fn fk_of_text(text: &str, joints: &[JointType], q: &[f64]) -> Pose {
        let origins: Vec<Pose> = text
            .lines()
            .filter_map(|l| l.trim().strip_prefix("<origin xyz=\""))
            .map(|rest| {
                let nums: Vec<f64> = rest
                    .split(['"', ' '])
                    .filter_map(|t| t.parse().ok())
                    .collect();
                crate::pose::pose_from_xyz_rpy(
                    [nums[0], nums[1], nums[2]],
                    [nums[3], nums[4], nums[5]],
                )
            })
            .collect();
        // Origins in order: base, then per joint its origin and its link's inertial, then tool.
        let mut t = origins[0];
        for (i, j) in joints.iter().enumerate() {
            let motion = match j {
                JointType::Revolute => rz(q[i]),
                JointType::Prismatic => shift(0.0, q[i]),
            };
            t = t * origins[1 + 2 * i] * motion;
        }
        t * origins[1 + 2 * joints.len()]
    }

    #[test]
    fn the_chain_as_written_has_the_designs_fk_for_every_preset_and_both_conventions() {
        let mut robots: Vec<_> = presets::PRESETS
            .iter()
            .map(|p| presets::robot(p.key).unwrap())
            .collect();
        let mut puma = presets::robot("puma560").unwrap();
        puma.convention = Convention::Modified;
        puma.base = Some([
            [0.0, -1.0, 0.0, 0.1],
            [1.0, 0.0, 0.0, 0.2],
            [0.0, 0.0, 1.0, 0.3],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        puma.tool = Some([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.05],
            [0.0, 1.0, 0.0, 0.1],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        robots.push(puma);
        let mut rng = crate::rng::SplitMix64::new(11);
        for robot in robots {
            let model = Model::new(robot).unwrap();
            let text = export(&model);
            let joints: Vec<JointType> = model.robot().links.iter().map(|l| l.joint).collect();
            for _ in 0..20 {
                let q: Vec<f64> = model
                    .robot()
                    .links
                    .iter()
                    .map(|l| l.qlim[0] + (l.qlim[1] - l.qlim[0]) * rng.next_f64())
                    .collect();
                let want = fk::end_effector(&model, &q);
                let got = fk_of_text(&text, &joints, &q);
                let err = (want.to_homogeneous() - got.to_homogeneous()).abs().max();
                assert!(err < 1e-12, "{}: FK differs by {err:e}", model.robot().name);
            }
        }
    }

    #[test]
    fn inertials_are_the_links_in_the_link_frames() {
        // Standard DH: link 2 of the Puma has a = 0.4318, so its centre of mass moves by post.
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let text = export(&model);
        let l = &model.robot().links[1];
        let (_, post) = split(Convention::Standard, l);
        let com = post * nalgebra::Point3::from(model.links()[1].com);
        assert!(text.contains(&format!(
            "<origin xyz=\"{} {} {}\"",
            exact(com.x),
            exact(com.y),
            exact(com.z)
        )));
        assert!(text.contains(&format!("<mass value=\"{}\"/>", exact(l.mass))));
        assert_eq!(text.matches("type=\"revolute\"").count(), 6);
    }

    #[test]
    fn names_are_escaped_and_joint_names_unique() {
        let mut robot = presets::robot("puma560").unwrap();
        robot.name = "a \"b\" <c> & d".into();
        robot.links[1].name = robot.links[0].name.clone();
        let text = export(&Model::new(robot).unwrap());
        assert!(text.contains("<robot name=\"a &quot;b&quot; &lt;c&gt; &amp; d\">"));
        assert!(text.contains("<joint name=\"joint1\"") && text.contains("<joint name=\"joint2\""));
        assert!(text.contains("<joint name=\"L3\""));
    }
}
