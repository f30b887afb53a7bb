//! The design as a URDF (Unified Robot Description Format) file, for ROS, Pinocchio, PyBullet
//! and urdf-loaders: a serial chain `world` → `base` (fixed, the design's base transform) →
//! `link1` … `linkN` (one revolute or prismatic joint each) → `tool` (fixed, the tool
//! transform), with each joint's limits, each link's mass, centre of mass and inertia (a
//! payload merged into the last link, as LinkLab merges it) and its visuals.
//!
//! The links are written in the general form ([`crate::general::from_dh`] for a DH design),
//! which is URDF's: joint i's origin is the link's origin followed by its joint offset (URDF
//! has none), its axis the link's axis, and link i's frame the link's own frame.
//!
//! URDF has no gear ratio or motor inertia: joint `<dynamics>` carries the joint-side viscous
//! damping G²·B and the mean Coulomb friction |G|·(Tc+ − Tc−)/2. Limits: `lower`/`upper` from
//! `qlim`, `effort` from `tau_max` (1e6 where the design sets none), `velocity` 1e6 (a design
//! has no speed limits; URDF requires the attribute).

use std::fmt::Write;

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::exported::{joint_label, payload_merged, Exported};
use crate::human::exact;
use crate::model::Model;
use crate::pose::Pose;
use crate::robot::{Geometry, JointType, Link, Robot, Shape};

/// The `effort` and `velocity` written where the design gives no limit.
const NO_LIMIT: f64 = 1e6;

/// `<origin xyz="…" rpy="…"/>` of `t` (rpy: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF reads it).
fn origin(t: &Pose) -> String {
    let crate::robot::Origin {
        xyz: [x, y, z],
        rpy: [roll, pitch, yaw],
    } = crate::general::origin_of(t);
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        exact(x),
        exact(y),
        exact(z),
        exact(roll),
        exact(pitch),
        exact(yaw)
    )
}

/// The `<visual>` elements of design frame `frame` (0 the base), one line each.
fn visuals_xml(robot: &Robot, frame: usize) -> String {
    let mut out = String::new();
    for v in robot.visuals.iter().filter(|v| v.frame == frame) {
        let n = |x: &[f64]| x.iter().map(|c| exact(*c)).collect::<Vec<_>>().join(" ");
        let geometry = match &v.geometry {
            Geometry::Solid(Shape::Box { size }) => format!(r#"<box size="{}"/>"#, n(size)),
            Geometry::Solid(Shape::Cylinder { radius, height }) => format!(
                r#"<cylinder radius="{}" length="{}"/>"#,
                exact(*radius),
                exact(*height)
            ),
            Geometry::Solid(Shape::Sphere { radius }) => {
                format!(r#"<sphere radius="{}"/>"#, exact(*radius))
            }
            Geometry::Mesh { mesh, scale } => {
                format!(r#"<mesh filename="{}" scale="{}"/>"#, attr(mesh), n(scale))
            }
        };
        let material = v
            .color
            .as_deref()
            .and_then(crate::scene::parse_color)
            .map(|c| {
                format!(
                    r#"<material name=""><color rgba="{} {} {} 1"/></material>"#,
                    c[0], c[1], c[2]
                )
            })
            .unwrap_or_default();
        let _ = write!(
            out,
            "\n    <visual><origin xyz=\"{}\" rpy=\"{}\"/><geometry>{geometry}</geometry>{material}</visual>",
            n(&v.xyz),
            n(&v.rpy)
        );
    }
    out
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

/// The joint-side Coulomb friction URDF's `<dynamics friction>` carries for `l`: the mean of
/// its two reflected values, |G|·(Tc+ − Tc−)/2 (N·m or N).
fn urdf_friction(l: &Link) -> f64 {
    l.gear_ratio.abs() * 0.5 * (l.coulomb[0] - l.coulomb[1])
}

/// What URDF cannot carry of `robot`, one sentence each: motor inertia (URDF has no armature),
/// an asymmetric Coulomb friction (URDF has one value, written as the mean), and a payload
/// (merged into the last link).
pub fn omissions(robot: &Robot) -> Vec<String> {
    let mut out = Vec::new();
    for (i, l) in robot.links.iter().enumerate() {
        if l.motor_inertia != 0.0 {
            out.push(format!(
                "{}: the motor inertia {} kg·m² (gear ratio {}) is left out: URDF has no armature",
                joint_label(i, l),
                exact(l.motor_inertia),
                exact(l.gear_ratio)
            ));
        }
        if l.coulomb[0] != -l.coulomb[1] {
            out.push(format!(
                "{}: the Coulomb friction +{} / {} is written as its mean {}: URDF has one friction value",
                joint_label(i, l),
                exact(l.coulomb[0]),
                exact(l.coulomb[1]),
                exact(urdf_friction(l))
            ));
        }
    }
    out.extend(payload_merged(robot));
    out
}

/// The URDF of `model`'s design (see the module docs), with what it leaves out
/// ([`omissions`]) named in `omitted` and in a comment at the top of the file.
pub fn export(model: &Model) -> Exported {
    let robot = model.robot();
    let omitted = omissions(robot);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<?xml version=\"1.0\"?>\n<!-- LinkLab design, written by `linklab urdf export`. SI units: m, kg, s, rad. -->"
    );
    for sentence in &omitted {
        // `--` may not appear in an XML comment.
        let _ = writeln!(
            out,
            "<!-- Not carried by URDF: {}. -->",
            sentence.replace("--", "- -")
        );
    }
    let _ = writeln!(
        out,
        "<robot name=\"{}\">\n  <link name=\"world\"/>\n  <joint name=\"base_joint\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"base\"/>\n    {}\n  </joint>\n  <link name=\"base\">{}\n  </link>",
        attr(&robot.name),
        origin(&robot.t_world_base()),
        visuals_xml(robot, 0),
    );
    let names = joint_names(&robot.links);
    // The same arm in the general form, and its model (for a payload merged into the last link).
    let general = crate::general::from_dh(robot);
    let twin = Model::new(general.clone()).expect("the general form of a valid design is valid");
    let mut parent = String::from("base");
    for (i, (l, c)) in general.links.iter().zip(twin.links()).enumerate() {
        let child = format!("link{}", i + 1);
        let axis = Vector3::from(l.joint_axis());
        let (kind, at_offset) = match l.joint {
            JointType::Revolute => (
                "revolute",
                Pose::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), l.offset),
                ),
            ),
            JointType::Prismatic => (
                "prismatic",
                Pose::from_parts((axis.normalize() * l.offset).into(), Rotation3::identity()),
            ),
        };
        let o = l.origin.unwrap_or_default();
        let joint_origin = crate::pose::pose_from_xyz_rpy(o.xyz, o.rpy) * at_offset;
        let g = l.gear_ratio;
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {}\n    <axis xyz=\"{} {} {}\"/>\n    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>\n    <dynamics damping=\"{}\" friction=\"{}\"/>\n  </joint>",
            attr(&names[i]),
            origin(&joint_origin),
            exact(axis.x),
            exact(axis.y),
            exact(axis.z),
            exact(l.qlim[0]),
            exact(l.qlim[1]),
            exact(l.tau_max.unwrap_or(NO_LIMIT)),
            exact(NO_LIMIT),
            exact(g * g * l.viscous),
            exact(urdf_friction(l)),
        );
        // The model keeps the link's dynamics in its frame turned so that z is the joint axis.
        let r = Rotation3::from_matrix_unchecked(crate::model::z_onto(&axis.normalize()));
        let com = r * c.com;
        let inertial = Pose::from_parts(com.into(), r);
        let m = c.inertia;
        let _ = writeln!(
            out,
            "  <link name=\"{child}\">\n    <inertial>\n      {}\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>{}\n  </link>",
            origin(&inertial),
            exact(c.mass),
            exact(m[(0, 0)]),
            exact(m[(0, 1)]),
            exact(m[(0, 2)]),
            exact(m[(1, 1)]),
            exact(m[(1, 2)]),
            exact(m[(2, 2)]),
            visuals_xml(robot, i + 1),
        );
        parent = child;
    }
    let tool = general.t_flange_tool();
    let _ = writeln!(
        out,
        "  <joint name=\"tool_joint\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    <child link=\"tool\"/>\n    {}\n  </joint>\n  <link name=\"tool\"/>\n</robot>",
        origin(&tool),
    );
    Exported { text: out, omitted }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, presets};

    /// FK through the exported chain's own transforms: base · Π (origin_i · M(axis_i, q_i)) ·
    /// tool origin, from the numbers as written (parsed back from the text).
    fn fk_of_text(text: &str, joints: &[JointType], q: &[f64]) -> Pose {
        let numbers = |prefix: &str| -> Vec<Vec<f64>> {
            text.lines()
                .filter_map(|l| l.trim().strip_prefix(prefix))
                .map(|rest| {
                    rest.split(['"', ' '])
                        .filter_map(|t| t.parse().ok())
                        .collect()
                })
                .collect()
        };
        let origins: Vec<Pose> = numbers("<origin xyz=\"")
            .iter()
            .map(|n| crate::pose::pose_from_xyz_rpy([n[0], n[1], n[2]], [n[3], n[4], n[5]]))
            .collect();
        let axes = numbers("<axis xyz=\"");
        // Origins in order: base, then per joint its origin and its link's inertial, then tool.
        let mut t = origins[0];
        for (i, j) in joints.iter().enumerate() {
            let axis = Vector3::new(axes[i][0], axes[i][1], axes[i][2]);
            let motion = match j {
                JointType::Revolute => Pose::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), q[i]),
                ),
                JointType::Prismatic => {
                    Pose::from_parts((axis * q[i]).into(), Rotation3::identity())
                }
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
        let mut puma = presets::puma_variant_for_tests();
        puma.links[2].offset = 0.2;
        robots.push(crate::general::from_dh(&puma));
        robots.push(puma);
        let mut rng = crate::rng::SplitMix64::new(11);
        for robot in robots {
            let model = Model::new(robot).unwrap();
            let text = export(&model).text;
            let joints: Vec<JointType> = model.robot().links.iter().map(|l| l.joint).collect();
            for _ in 0..20 {
                let mut q = vec![0.0; model.dof()];
                rng.config_within_limits(&model, &mut q);
                let want = fk::end_effector(&model, &q);
                let got = fk_of_text(&text, &joints, &q);
                let err = (want.to_homogeneous() - got.to_homogeneous()).abs().max();
                assert!(err < 1e-12, "{}: FK differs by {err:e}", model.robot().name);
            }
        }
    }

    #[test]
    fn inertials_are_the_links_in_the_link_frames() {
        // Standard DH: link 2 of the Puma has a = 0.4318, so its centre of mass moves by post
        // (as in the general form).
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let text = export(&model).text;
        let l = &model.robot().links[1];
        let com = crate::general::from_dh(model.robot()).links[1].com;
        let com = Vector3::from(com);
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
        let text = export(&Model::new(robot).unwrap()).text;
        assert!(text.contains("<robot name=\"a &quot;b&quot; &lt;c&gt; &amp; d\">"));
        assert!(text.contains("<joint name=\"joint1\"") && text.contains("<joint name=\"joint2\""));
        assert!(text.contains("<joint name=\"L3\""));
    }

    #[test]
    fn what_urdf_cannot_carry_is_named_in_the_result_and_in_the_file() {
        let mut robot = presets::robot("puma560").unwrap();
        robot.payload = Some(crate::robot::Payload::point(1.5, [0.0, 0.0, 0.1]));
        let exported = export(&Model::new(robot.clone()).unwrap());
        let motor = robot
            .links
            .iter()
            .filter(|l| l.motor_inertia != 0.0)
            .count();
        let asymmetric = robot
            .links
            .iter()
            .filter(|l| l.coulomb[0] != -l.coulomb[1])
            .count();
        assert!(motor > 0 && asymmetric > 0, "the Puma 560 has both");
        assert_eq!(exported.omitted.len(), motor + asymmetric + 1);
        assert!(
            exported.omitted[0].starts_with("joint 1 \"")
                && exported.omitted[0].contains("motor inertia")
        );
        assert!(exported
            .omitted
            .iter()
            .any(|o| o.contains("Coulomb friction") && o.contains("mean")));
        assert!(exported
            .omitted
            .last()
            .unwrap()
            .contains("payload (1.5 kg)"));
        for o in &exported.omitted {
            assert!(
                exported
                    .text
                    .contains(&format!("<!-- Not carried by URDF: {o}. -->")),
                "{o}"
            );
        }
        // The file still reads back.
        crate::urdf::import(&exported.text, None).unwrap();

        // Nothing to leave out: no sentence and no comment.
        for l in &mut robot.links {
            l.motor_inertia = 0.0;
            l.coulomb = [0.2, -0.2];
        }
        robot.payload = None;
        let exact = export(&Model::new(robot).unwrap());
        assert!(exact.omitted.is_empty());
        assert!(!exact.text.contains("Not carried"));
    }
}
