//! The design as a script for the Robotics Toolbox for Python (roboticstoolbox-python): a
//! `DHRobot` of `RevoluteDH` / `PrismaticDH` links (`…MDH` for modified DH) with the same
//! kinematics (DH parameters, offsets, base and tool), joint limits, gravity and dynamics (mass,
//! centre of mass, inertia, motor inertia, gear ratio, viscous and Coulomb friction), so that its
//! `fkine`, `jacob0` and `rne` are LinkLab's. A payload is merged into the last link, as LinkLab
//! merges it. The Toolbox's conventions are LinkLab's (see `tests/fixtures/rtb-cases.json`,
//! `conventions`), so every number is copied, not converted.
//!
//! A design in the general link form becomes an `ERobot` instead: each link's elementary
//! transform sequence is the fixed transform the model uses (`ET.SE3`, its joint offset folded
//! in), then `ET.Rz()` or `ET.tz()`, with the link frames turned so that z is each joint's axis
//! (see [`crate::model::Model`]) and the dynamics in those frames.

use std::fmt::Write;

use crate::exported::{payload_merged, Exported};
use crate::human::exact as num;
use crate::model::Model;
use crate::robot::{Convention, JointType};

/// `[a, b, …]` of Python floats.
fn list(values: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = values.into_iter().map(num).collect();
    format!("[{}]", items.join(", "))
}

/// A row-major 4×4 transform as `SE3(np.array([...], dtype=float), check=False)` (an array of
/// integers would lose fractions where the Toolbox stores it).
fn se3(rows: &[[f64; 4]; 4]) -> String {
    let rows: Vec<String> = rows.iter().map(|r| list(r.iter().copied())).collect();
    format!(
        "SE3(np.array([{}], dtype=float), check=False)",
        rows.join(", ")
    )
}

/// `s` as a Python string literal (double quotes; backslashes, quotes and control characters
/// escaped).
fn py_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(out, "\\x{:02x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

const IDENTITY: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// A link's dynamics arguments, `m=…, r=…, I=[…],{break}Jm=…, G=…, B=…, Tc=…`: the model's
/// mass, centre of mass and inertia (a payload merged), the design's drive.
fn dynamics(l: &crate::robot::Link, c: &crate::model::LinkConst, line_break: &str) -> String {
    let inertia: Vec<String> = (0..3)
        .map(|r| list((0..3).map(|k| c.inertia[(r, k)])))
        .collect();
    format!(
        "m={}, r={}, I=[{}],{line_break}Jm={}, G={}, B={}, Tc={}",
        num(c.mass),
        list(c.com.iter().copied()),
        inertia.join(", "),
        num(l.motor_inertia),
        num(l.gear_ratio),
        num(l.viscous),
        list(l.coulomb),
    )
}

/// The script's end: `head(links, name, base, tool, gravity)` and a `__main__` that prints it.
fn footer(out: &mut String, head: &str, robot: &crate::robot::Robot, tool: &[[f64; 4]; 4]) {
    let _ = writeln!(
        out,
        "{head}(\n    links,\n    name={},\n    base={},\n    tool={},\n    gravity={},\n)\n\n\
         if __name__ == \"__main__\":\n    print(robot)",
        py_str(&robot.name),
        se3(robot.base.as_ref().unwrap_or(&IDENTITY)),
        se3(tool),
        list(robot.gravity),
    );
}

/// The Python script defining `robot` for `model`'s design (see the module docs), with what it
/// leaves out (a payload, merged into the last link) named in `omitted` and in comments after
/// the script's header.
pub fn script(model: &Model) -> Exported {
    let text = if model.robot().convention == Convention::General {
        ets_script(model)
    } else {
        dh_script(model)
    };
    let omitted: Vec<String> = payload_merged(model.robot()).into_iter().collect();
    let header_end = text
        .split_inclusive('\n')
        .take_while(|l| l.starts_with('#'))
        .map(str::len)
        .sum::<usize>();
    let notes: String = omitted
        .iter()
        .map(|o| format!("# Not carried by the Toolbox script: {o}.\n"))
        .collect();
    Exported {
        text: format!("{}{notes}{}", &text[..header_end], &text[header_end..]),
        omitted,
    }
}

/// The script of a DH design: a `DHRobot` (see the module docs).
fn dh_script(model: &Model) -> String {
    let robot = model.robot();
    let modified = robot.convention == Convention::Modified;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# LinkLab design {} for the Robotics Toolbox for Python (roboticstoolbox-python),\n\
         # written by `linklab export rtb`. SI units: m, kg, s, rad. The DH parameters, joint\n\
         # limits, gravity and dynamics are the design's (a payload is merged into the last link).\n\
         import numpy as np\n\
         import roboticstoolbox as rtb\n\
         from spatialmath import SE3\n\n\
         links = [",
        py_str(&robot.name)
    );
    for (l, c) in robot.links.iter().zip(model.links()) {
        let kind = match (l.joint, modified) {
            (JointType::Revolute, false) => "RevoluteDH",
            (JointType::Revolute, true) => "RevoluteMDH",
            (JointType::Prismatic, false) => "PrismaticDH",
            (JointType::Prismatic, true) => "PrismaticMDH",
        };
        // The joint variable's fixed partner: d for a revolute joint, θ for a prismatic one.
        let fixed = match l.joint {
            JointType::Revolute => format!("d={}", num(l.d)),
            JointType::Prismatic => format!("theta={}", num(l.theta)),
        };
        let _ = writeln!(
            out,
            "    rtb.{kind}(\n        name={}, {fixed}, a={}, alpha={}, offset={}, qlim={},\n        {},\n    ),",
            py_str(&l.name),
            num(l.a),
            num(l.alpha),
            num(l.offset),
            list(l.qlim),
            dynamics(l, c, "\n        "),
        );
    }
    let tool = robot.tool.unwrap_or(IDENTITY);
    footer(&mut out, "]\n\nrobot = rtb.DHRobot", robot, &tool);
    out
}

/// The script of a general design: an `ERobot` (see the module docs).
fn ets_script(model: &Model) -> String {
    let robot = model.robot();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# LinkLab design {} for the Robotics Toolbox for Python (roboticstoolbox-python),\n\
         # written by `linklab export rtb`. SI units: m, kg, s, rad. Each link: the fixed\n\
         # transform to its joint, then the joint about (or along) z; joint limits, gravity and\n\
         # dynamics are the design's (a payload is merged into the last link).\n\
         import numpy as np\n\
         import roboticstoolbox as rtb\n\
         from roboticstoolbox import ET\n\
         from spatialmath import SE3\n\n\
         links = []",
        py_str(&robot.name)
    );
    for (i, (l, c)) in robot.links.iter().zip(model.links()).enumerate() {
        // The fixed part with the joint offset: Trans(p) · R · Rz(offset) (or · Tz(offset)).
        let (st, ct) = l.offset.sin_cos();
        let (r, mut p) = (model.fixed(i).r, model.fixed(i).p);
        let (rot, motion) = match l.joint {
            JointType::Revolute => {
                let rz = nalgebra::Matrix3::new(ct, -st, 0.0, st, ct, 0.0, 0.0, 0.0, 1.0);
                (r * rz, "ET.Rz()")
            }
            JointType::Prismatic => {
                p += r.column(2) * l.offset;
                (r, "ET.tz()")
            }
        };
        let fixed: [[f64; 4]; 4] = std::array::from_fn(|i| {
            if i == 3 {
                [0.0, 0.0, 0.0, 1.0]
            } else {
                [rot[(i, 0)], rot[(i, 1)], rot[(i, 2)], p[i]]
            }
        });
        let _ = writeln!(
            out,
            "links.append(rtb.Link(\n    ET.SE3({}) * {motion},\n    name={}, parent=links[-1] if links else None, qlim={},\n    {},\n))",
            se3(&fixed),
            py_str(&l.name),
            list(l.qlim),
            dynamics(l, c, "\n    "),
        );
    }
    let tool = crate::pose::pose_to_rows(model.t_flange_tool());
    footer(&mut out, "\nrobot = rtb.ERobot", robot, &tool);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn numbers_round_trip_and_never_use_an_exponent() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-20,
            6.02e23,
            std::f64::consts::PI,
            0.1 + 0.2,
        ] {
            let text = num(v);
            assert!(!text.contains('e'), "{text}");
            assert_eq!(text.parse::<f64>().unwrap(), v);
        }
        assert_eq!(num(-0.0), "0");
    }

    #[test]
    fn names_are_python_string_literals() {
        assert_eq!(py_str(r#"a "b" \c"#), r#""a \"b\" \\c""#);
        assert_eq!(py_str("x\ny"), r#""x\x0ay""#);
    }

    #[test]
    fn every_link_and_parameter_is_written() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let text = script(&model).text;
        assert_eq!(text.matches("rtb.RevoluteDH(").count(), 6);
        let l2 = &model.robot().links[1];
        assert!(text.contains(&format!("a={}", num(l2.a))));
        assert!(text.contains(&format!("m={}", num(l2.mass))));
        assert!(text.contains(&format!("G={}", num(l2.gear_ratio))));
        assert!(text.contains(&format!("gravity={}", list(model.robot().gravity))));
        assert!(text.ends_with("print(robot)\n"));
        let mut modified = presets::robot("puma560").unwrap();
        modified.convention = Convention::Modified;
        modified.links[2].joint = JointType::Prismatic;
        let text = script(&Model::new(modified).unwrap()).text;
        assert_eq!(text.matches("rtb.RevoluteMDH(").count(), 5);
        assert_eq!(text.matches("rtb.PrismaticMDH(").count(), 1);
    }

    #[test]
    fn a_general_design_is_an_erobot_of_its_fixed_transforms() {
        let model = Model::new(crate::general::from_dh(
            &presets::robot("stanford").unwrap(),
        ))
        .unwrap();
        let text = script(&model).text;
        assert_eq!(text.matches("links.append(rtb.Link(").count(), 6);
        assert_eq!(text.matches("* ET.Rz()").count(), 5);
        assert_eq!(text.matches("* ET.tz()").count(), 1);
        assert!(text.contains("robot = rtb.ERobot("));
        assert!(!text.contains("DH("));
    }

    #[test]
    fn a_payload_is_merged_into_the_last_link() {
        let mut robot = presets::robot("puma560").unwrap();
        let bare = Model::new(robot.clone()).unwrap();
        robot.payload = Some(crate::robot::Payload::point(2.0, [0.0, 0.0, 0.1]));
        let loaded = Model::new(robot).unwrap();
        let last = |m: &Model| m.links().last().unwrap().mass;
        assert!((last(&loaded) - last(&bare) - 2.0).abs() < 1e-12);
        let exported = script(&loaded);
        assert!(exported.text.contains(&format!("m={}", num(last(&loaded)))));
        // …and the script says so, after its header, where Python reads it as a comment.
        assert_eq!(exported.omitted.len(), 1);
        assert!(exported.omitted[0].contains("payload (2 kg)"));
        let note = format!(
            "# Not carried by the Toolbox script: {}.\n",
            exported.omitted[0]
        );
        let at = exported.text.find(&note).expect("the note");
        assert!(exported.text[..at].lines().all(|l| l.starts_with('#')));
        assert!(script(&bare).omitted.is_empty());
    }
}
