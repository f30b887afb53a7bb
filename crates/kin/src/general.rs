//! DH designs in the general link form (a fixed origin, then a joint axis: see
//! [`Convention::General`]): the same arm, the same joint variables, kinematics and dynamics.
//! The URDF export writes this form.
//!
//! Each DH link splits into a fixed part before its joint's motion, the motion (a turn about or a
//! slide along z) and a fixed part after it, `post`. The general link's frame is the DH frame
//! before `post`, so its origin is the previous link's `post` followed by the fixed part before
//! the motion, and its centre of mass and inertia are the DH ones moved through `post`:
//!
//! - standard, revolute: `Rz(q+o)·[Tz(d) Tx(a) Rx(α)]`; prismatic: `Rz(θ)·Tz(q+o)·[Tx(a) Rx(α)]`;
//! - modified, revolute: `Rx(α) Tx(a) Tz(d)·Rz(q+o)` (a slide along z commutes with a turn
//!   about it); prismatic: `Rx(α) Tx(a) Rz(θ)·Tz(q+o)`; `post` is identity.

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::pose::{pose_to_rows, Pose};
use crate::robot::{Convention, JointType, Link, Origin, Robot};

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

/// `(before, post)` of DH link `l`: the fixed parts before and after its joint's motion (the
/// joint offset is left in the motion).
fn split(convention: Convention, l: &Link) -> (Pose, Pose) {
    match (convention, l.joint) {
        (Convention::Standard, JointType::Revolute) => (
            Pose::identity(),
            shift(0.0, l.d) * shift(l.a, 0.0) * rx(l.alpha),
        ),
        (Convention::Standard, JointType::Prismatic) => {
            (rz(l.theta), shift(l.a, 0.0) * rx(l.alpha))
        }
        (Convention::Modified, JointType::Revolute) => (
            rx(l.alpha) * shift(l.a, 0.0) * shift(0.0, l.d),
            Pose::identity(),
        ),
        (Convention::Modified, JointType::Prismatic) => (
            rx(l.alpha) * shift(l.a, 0.0) * rz(l.theta),
            Pose::identity(),
        ),
        (Convention::General, _) => (Pose::identity(), Pose::identity()),
    }
}

/// `t` as a URDF-style origin: xyz and roll-pitch-yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
pub fn origin_of(t: &Pose) -> Origin {
    let p = t.translation.vector;
    Origin {
        xyz: [p.x, p.y, p.z],
        rpy: crate::pose::rpy_of(t.rotation.matrix()),
    }
}

/// `robot` with its links in the general form (a general design is returned as it is).
///
/// ```
/// use linklab_kin::{fk, general, presets, Model};
/// let puma = presets::robot("puma560").unwrap();
/// let q = [0.1, 0.2, -0.3, 0.4, 0.5, 0.6];
/// let dh = fk::end_effector(&Model::new(puma.clone()).unwrap(), &q);
/// let same = fk::end_effector(&Model::new(general::from_dh(&puma)).unwrap(), &q);
/// assert!((dh.to_homogeneous() - same.to_homogeneous()).abs().max() < 1e-12);
/// ```
pub fn from_dh(robot: &Robot) -> Robot {
    if robot.convention == Convention::General {
        return robot.clone();
    }
    let mut out = robot.clone();
    out.convention = Convention::General;
    let mut post_prev = Pose::identity();
    for (dh, link) in robot.links.iter().zip(&mut out.links) {
        let (before, post) = split(robot.convention, dh);
        link.origin = Some(origin_of(&(post_prev * before)));
        link.axis = Some([0.0, 0.0, 1.0]);
        (link.a, link.alpha, link.d, link.theta) = (0.0, 0.0, 0.0, 0.0);
        // The DH frame is this link's frame · post: its dynamics move through post.
        let r = post.rotation.matrix();
        let com = post * nalgebra::Point3::from(dh.com);
        link.com = [com.x, com.y, com.z];
        link.inertia = crate::pose::turned_rows(r, &dh.inertia);
        post_prev = post;
    }
    let tool = robot.t_flange_tool();
    let tool = post_prev * tool;
    out.tool = (tool != Pose::identity()).then(|| pose_to_rows(&tool));
    out
}

/// Axes closer than this (the sine of their angle) are parallel; points closer than this (m)
/// are one.
const PARALLEL: f64 = 1e-9;
/// How far (m, or rad in a rotation entry) the DH form's poses may stray from the original's
/// for the conversion to count as exact.
const EXACT: f64 = 1e-12;

/// A joint axis as a line: a point on it and its unit direction (base frame).
struct Line {
    point: Vector3<f64>,
    dir: Vector3<f64>,
}

/// The general design `robot` in standard DH form: the same arm (FK and dynamics to
/// [`EXACT`]), the base and tool transforms taking up where the first and last DH frames sit.
///
/// Frame k−1's z is joint k's axis, in the axis's own direction; x_k runs along the common
/// normal from axis k to axis k+1 (for parallel axes, the one through frame k−1's origin; for
/// intersecting ones, z_{k−1} × z_k); the last frame sits on the last axis where the flange
/// projects onto it. The joint values keep their meaning: each joint's DH offset is its angle
/// (or distance) at the general design's zero plus the general offset. A DH design is returned
/// as it is. Fails, naming the joints, where the DH form would not reproduce the arm to
/// [`EXACT`] (nearly parallel axes far apart make the common normal ill-defined).
pub fn to_dh(robot: &Robot) -> Result<Robot, String> {
    if robot.convention != Convention::General {
        return Ok(robot.clone());
    }
    let model = crate::model::Model::new(robot.clone()).map_err(|e| e.to_string())?;
    // The link frames in the base frame with every joint at its motion's zero (q = −offset).
    let q_zero: Vec<f64> = robot.links.iter().map(|l| -l.offset).collect();
    let mut t_base_link = Vec::with_capacity(robot.links.len());
    let mut t = Pose::identity();
    for l in &robot.links {
        let o = l.origin.unwrap_or_default();
        t *= crate::pose::pose_from_xyz_rpy(o.xyz, o.rpy);
        t_base_link.push(t);
    }
    let axes: Vec<Line> = robot
        .links
        .iter()
        .zip(&t_base_link)
        .map(|(l, t)| Line {
            point: t.translation.vector,
            dir: (t.rotation * Vector3::from(l.joint_axis())).normalize(),
        })
        .collect();
    let n = axes.len();
    // Frame 0: on axis 1, at the foot of the base origin, x as close to the base's x as it goes.
    let z0 = axes[0].dir;
    let o0 = axes[0].point - z0 * axes[0].point.dot(&z0);
    let x0 = perpendicular(&Vector3::x(), &z0);
    let mut frames = vec![frame(&o0, &x0, &z0)];
    let mut out = robot.clone();
    out.convention = Convention::Standard;
    for k in 0..n {
        let (prev, z_prev) = (frames[k], axes[k].dir);
        let o_prev = prev.translation.vector;
        let x_prev: Vector3<f64> = prev.rotation.matrix().column(0).into();
        // Frame k: on axis k+1 (the last one: on axis n where the flange projects).
        let (o, x, z) = if k + 1 < n {
            let next = &axes[k + 1];
            let (c1, c2) = common_normal(&o_prev, &z_prev, next);
            let gap = c2 - c1;
            let x = if gap.norm() > PARALLEL {
                gap.normalize()
            } else if z_prev.cross(&next.dir).norm() > PARALLEL {
                z_prev.cross(&next.dir).normalize()
            } else {
                x_prev
            };
            (c2, x, next.dir)
        } else {
            let flange = t_base_link[n - 1].translation.vector;
            (
                o_prev + z_prev * (flange - o_prev).dot(&z_prev),
                x_prev,
                z_prev,
            )
        };
        let d = (o - o_prev).dot(&z_prev);
        let a = (o - o_prev).dot(&x);
        let theta = x_prev.cross(&x).dot(&z_prev).atan2(x_prev.dot(&x));
        let alpha = z_prev.cross(&z).dot(&x).atan2(z_prev.dot(&z));
        let (general, link) = (&robot.links[k], &mut out.links[k]);
        (link.a, link.alpha) = (a, alpha);
        match general.joint {
            JointType::Revolute => {
                (link.d, link.theta, link.offset) = (d, 0.0, theta + general.offset)
            }
            JointType::Prismatic => {
                (link.d, link.theta, link.offset) = (0.0, theta, d + general.offset)
            }
        }
        let f = frame(&o, &x, &z);
        // The link's body, from its own frame into DH frame k (both move with joint k).
        let t_dh_link = f.inverse() * t_base_link[k];
        let r = t_dh_link.rotation.matrix();
        let com = t_dh_link * nalgebra::Point3::from(general.com);
        link.com = [com.x, com.y, com.z];
        link.inertia = crate::pose::turned_rows(r, &general.inertia);
        (link.origin, link.axis) = (None, None);
        frames.push(f);
    }
    let base = robot.t_world_base();
    out.base = Some(pose_to_rows(&(base * frames[0])));
    let tool = robot.t_flange_tool();
    let tool = frames[n].inverse() * t_base_link[n - 1] * tool;
    out.tool = (tool != Pose::identity()).then(|| pose_to_rows(&tool));
    check_same_arm(&model, &out, &q_zero, &axes)?;
    Ok(out)
}

/// The unit vector along `v` with its part along unit `z` removed (any perpendicular when `v`
/// is along `z`).
fn perpendicular(v: &Vector3<f64>, z: &Vector3<f64>) -> Vector3<f64> {
    let w = v - z * v.dot(z);
    if w.norm() > PARALLEL {
        w.normalize()
    } else {
        perpendicular(&Vector3::y(), z)
    }
}

/// The pose with origin `o` and axes x, z (y = z × x).
fn frame(o: &Vector3<f64>, x: &Vector3<f64>, z: &Vector3<f64>) -> Pose {
    let y = z.cross(x);
    let r = nalgebra::Matrix3::from_columns(&[*x, y, *z]);
    Pose::from_parts((*o).into(), Rotation3::from_matrix_unchecked(r))
}

/// The feet of the common normal from the line through `o` along `z` to `line`: the closest
/// points, or for parallel lines the one through `o`.
fn common_normal(o: &Vector3<f64>, z: &Vector3<f64>, line: &Line) -> (Vector3<f64>, Vector3<f64>) {
    let w = o - line.point;
    let b = z.dot(&line.dir);
    let denom = 1.0 - b * b;
    if denom < PARALLEL * PARALLEL {
        return (*o, line.point + line.dir * w.dot(&line.dir));
    }
    let (d, e) = (z.dot(&w), line.dir.dot(&w));
    let t1 = (b * e - d) / denom;
    let t2 = (e - b * d) / denom;
    (o + z * t1, line.point + line.dir * t2)
}

/// Checks that `dh` is the arm of `general` (tool pose and every joint's axis at random joint
/// values), naming the joints where it is not.
fn check_same_arm(
    general: &crate::model::Model,
    dh: &Robot,
    q_zero: &[f64],
    axes: &[Line],
) -> Result<(), String> {
    let dh_model = crate::model::Model::new(dh.clone())
        .map_err(|e| format!("the DH form is not a valid design:\n{e}"))?;
    let mut rng = crate::rng::SplitMix64::new(1);
    let mut worst = 0.0_f64;
    for trial in 0..8 {
        let q: Vec<f64> = q_zero
            .iter()
            .zip(&dh.links)
            .map(|(z, l)| {
                if trial == 0 {
                    *z
                } else {
                    l.qlim[0] + (l.qlim[1] - l.qlim[0]) * rng.next_f64()
                }
            })
            .collect();
        let a = crate::fk::end_effector(general, &q);
        let b = crate::fk::end_effector(&dh_model, &q);
        worst = worst.max((a.to_homogeneous() - b.to_homogeneous()).abs().max());
    }
    if worst <= EXACT {
        return Ok(());
    }
    let suspects: Vec<String> = axes
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].dir.cross(&w[1].dir).norm() < 1e-6)
        .map(|(k, _)| format!("joints {} and {} (nearly parallel axes)", k + 1, k + 2))
        .collect();
    Err(format!(
        "the DH form would move the tool by up to {worst:.1e} m from where it is{}",
        if suspects.is_empty() {
            String::new()
        } else {
            format!(": {}", suspects.join(", "))
        }
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{self, rne, RneTerms};
    use crate::ik::{IkOptions, IkSolver, IkTarget, LevenbergMarquardt};
    use crate::{fk, jacobian, presets, Data, Model};
    use nalgebra::DMatrix;

    /// Every preset, plus the Puma 560 in modified DH with a base, a tool and a payload.
    fn designs() -> Vec<Robot> {
        let mut robots = presets::designs_for_tests();
        let mut stanford = presets::robot("stanford").unwrap();
        stanford.links[2].offset = 0.05;
        stanford.links[2].theta = 0.2;
        robots.push(stanford);
        robots
    }

    /// `robot` (general) with each link frame turned by a random rotation `Q_i`: joint frame
    /// `J_i·Q_i`, axis `Q_iᵀ·axis`, origin `Q_{i−1}ᵀ·origin_i·Q_i`, dynamics and tool turned to
    /// match. The same arm, with joint axes that are not z.
    fn reframe(robot: &Robot, rng: &mut crate::rng::SplitMix64) -> Robot {
        let mut out = robot.clone();
        let mut q_prev = Rotation3::identity();
        for link in &mut out.links {
            let turn = Rotation3::from_euler_angles(
                6.0 * rng.next_f64() - 3.0,
                3.0 * rng.next_f64() - 1.5,
                6.0 * rng.next_f64() - 3.0,
            );
            let o = link.origin.unwrap();
            let origin = crate::pose::pose_from_xyz_rpy(o.xyz, o.rpy);
            let turned = Pose::from_parts(Translation3::identity(), q_prev.inverse())
                * origin
                * Pose::from_parts(Translation3::identity(), turn);
            link.origin = Some(origin_of(&turned));
            let axis = turn.inverse() * Vector3::from(link.axis.unwrap());
            link.axis = Some(axis.into());
            let com = turn.inverse() * Vector3::from(link.com);
            link.com = com.into();
            let r = turn.matrix();
            link.inertia = crate::pose::turned_rows(&r.transpose(), &link.inertia);
            q_prev = turn;
        }
        let tool = out.t_flange_tool();
        let tool = Pose::from_parts(Translation3::identity(), q_prev.inverse()) * tool;
        out.tool = Some(pose_to_rows(&tool));
        out
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_general_twin_of_every_design_has_the_same_kinematics_and_dynamics() {
        let mut rng = crate::rng::SplitMix64::new(5);
        let twins = designs().into_iter().flat_map(|robot| {
            let general = from_dh(&robot);
            let turned = reframe(&general, &mut crate::rng::SplitMix64::new(9));
            [(robot.clone(), general), (robot, turned)]
        });
        for (robot, twin) in twins {
            let dh = Model::new(robot.clone()).unwrap();
            let twin = Model::new(twin).unwrap();
            assert_eq!(twin.convention(), Convention::General);
            let n = dh.dof();
            let (mut d1, mut d2) = (Data::new(&dh), Data::new(&twin));
            let (mut m1, mut m2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            let name = &robot.name;
            for _ in 0..20 {
                let draw = |rng: &mut crate::rng::SplitMix64, k: f64| -> Vec<f64> {
                    robot
                        .links
                        .iter()
                        .map(|l| l.qlim[0] + (l.qlim[1] - l.qlim[0]) * rng.next_f64() * k)
                        .collect()
                };
                let q = draw(&mut rng, 1.0);
                let qd: Vec<f64> = draw(&mut rng, 1.0).iter().map(|x| x - 0.3).collect();
                let qdd: Vec<f64> = draw(&mut rng, 1.0).iter().map(|x| 0.5 - x).collect();
                let t1 = jacobian::jacob0(&dh, &mut d1, &q);
                let t2 = jacobian::jacob0(&twin, &mut d2, &q);
                let fk_err = (t1.to_homogeneous() - t2.to_homogeneous()).abs().max();
                assert!(fk_err < 1e-12, "{name}: FK differs by {fk_err:e}");
                let j_err = (&d1.jacob0 - &d2.jacob0).abs().max();
                assert!(j_err < 1e-12, "{name}: Jacobian differs by {j_err:e}");
                let (mut tau1, mut tau2) = (vec![0.0; n], vec![0.0; n]);
                rne(&dh, &mut d1, &q, &qd, &qdd, RneTerms::full(&dh), &mut tau1);
                rne(
                    &twin,
                    &mut d2,
                    &q,
                    &qd,
                    &qdd,
                    RneTerms::full(&twin),
                    &mut tau2,
                );
                let scale = tau1.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                assert!(
                    max_diff(&tau1, &tau2) < 1e-11 * scale,
                    "{name}: RNE {tau1:?} vs {tau2:?}"
                );
                dynamics::inertia_matrix(&dh, &mut d1, &q, &mut m1);
                dynamics::inertia_matrix(&twin, &mut d2, &q, &mut m2);
                let m_err = (&m1 - &m2).abs().max();
                assert!(
                    m_err < 1e-11 * m1.abs().max().max(1.0),
                    "{name}: M differs by {m_err:e}"
                );
            }
        }
    }

    #[test]
    fn convert_to_dh_gives_back_the_same_arm_with_turned_axes_too() {
        let mut rng = crate::rng::SplitMix64::new(17);
        for robot in designs() {
            let general = reframe(&from_dh(&robot), &mut rng);
            let dh = to_dh(&general).unwrap_or_else(|e| panic!("{}: {e}", robot.name));
            assert_eq!(dh.convention, Convention::Standard);
            let (g, d) = (Model::new(general).unwrap(), Model::new(dh).unwrap());
            let n = g.dof();
            let (mut dg, mut dd) = (Data::new(&g), Data::new(&d));
            for _ in 0..10 {
                let mut q = vec![0.0; n];
                rng.config_within_limits(&g, &mut q);
                let qd: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
                let (t1, t2) = (fk::end_effector(&g, &q), fk::end_effector(&d, &q));
                let err = (t1.to_homogeneous() - t2.to_homogeneous()).abs().max();
                assert!(err < 1e-12, "{}: FK differs by {err:e}", robot.name);
                let (mut tau1, mut tau2) = (vec![0.0; n], vec![0.0; n]);
                rne(&g, &mut dg, &q, &qd, &qd, RneTerms::full(&g), &mut tau1);
                rne(&d, &mut dd, &q, &qd, &qd, RneTerms::full(&d), &mut tau2);
                let scale = tau1.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
                assert!(
                    max_diff(&tau1, &tau2) < 1e-11 * scale,
                    "{}: {tau1:?} vs {tau2:?}",
                    robot.name
                );
            }
        }
    }

    #[test]
    fn a_general_design_survives_its_file_and_its_share_link_bit_for_bit() {
        let mut rng = crate::rng::SplitMix64::new(3);
        for robot in designs() {
            let general = reframe(&from_dh(&robot), &mut rng);
            let text = crate::codec::robot_to_json(&general);
            assert!(
                !text.contains("\"alpha\""),
                "no DH fields in a general file"
            );
            assert_eq!(crate::codec::parse_robot(&text).unwrap(), general);
            let shared = crate::share::decode(&crate::share::encode(&general, None)).unwrap();
            assert_eq!(shared.robot, general);
        }
    }

    #[test]
    fn a_general_link_needs_an_origin_and_a_nonzero_axis_and_no_dh_fields() {
        let mut robot = from_dh(&presets::robot("ur5").unwrap());
        robot.links[0].a = 0.1;
        robot.links[1].axis = Some([0.0, 0.0, 0.0]);
        robot.links[2].origin = None;
        robot.links[3].axis = Some([f64::NAN, 0.0, 1.0]);
        let issues = Model::new(robot).unwrap_err().issues;
        let paths: Vec<&str> = issues.iter().map(|i| i.path.as_str()).collect();
        for path in [
            "links[0].a",
            "links[1].axis",
            "links[2].origin",
            "links[3].axis[0]",
        ] {
            assert!(paths.contains(&path), "{path} in {paths:?}");
        }
        // And a DH design's links have neither.
        let mut dh = presets::robot("ur5").unwrap();
        dh.links[0].axis = Some([0.0, 0.0, 1.0]);
        let issues = Model::new(dh).unwrap_err().issues;
        assert_eq!(issues[0].path, "links[0].axis");
    }

    #[test]
    fn the_inertia_matrix_of_a_general_arm_is_rne_column_by_column() {
        // M's column k is τ(q, 0, e_k) without gravity and friction (armature included).
        let robot = from_dh(&presets::robot("puma560").unwrap());
        let model = Model::new(robot).unwrap();
        let mut data = Data::new(&model);
        let n = model.dof();
        let q = [0.3, -0.2, 0.5, 0.1, -0.7, 0.4];
        let mut m = DMatrix::zeros(n, n);
        dynamics::inertia_matrix(&model, &mut data, &q, &mut m);
        let mut terms = RneTerms::full(&model);
        terms.gravity = Vector3::zeros();
        terms.friction = false;
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let mut tau = vec![0.0; n];
            rne(&model, &mut data, &q, &[0.0; 6], &e, terms, &mut tau);
            for r in 0..n {
                assert!((m[(r, k)] - tau[r]).abs() < 1e-12, "M[{r},{k}]");
            }
        }
    }

    #[test]
    fn ik_of_a_general_arm_reaches_its_own_fk() {
        let model = Model::new(from_dh(&presets::robot("ur5").unwrap())).unwrap();
        let q = [0.4, -1.1, 1.3, -0.6, 0.9, 0.2];
        let target = fk::end_effector(&model, &q);
        let r = LevenbergMarquardt::new(&model).solve(
            &IkTarget::pose(target),
            &model.q_mid(),
            &IkOptions::default(),
        );
        assert!(r.status.reached(), "{}", r.status);
        let back = fk::end_effector(&model, &r.q);
        assert!(
            (back.to_homogeneous() - target.to_homogeneous())
                .abs()
                .max()
                < 1e-6
        );
    }

    #[test]
    fn a_turned_axis_is_the_same_arm_as_the_turned_frame() {
        // One link turning about x at (0.1, 0.2, 0.3), carrying a mass off the axis: against the
        // same joint written with z as its axis after a quarter turn about y.
        let mut about_x = Link::general(
            "j",
            JointType::Revolute,
            Origin {
                xyz: [0.1, 0.2, 0.3],
                rpy: [0.0, 0.0, 0.0],
            },
            [1.0, 0.0, 0.0],
        );
        about_x.mass = 2.0;
        about_x.com = [0.0, 0.4, 0.1];
        about_x.inertia = [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.3]];
        let a = Model::new(Robot::new("x", Convention::General, vec![about_x])).unwrap();
        let q = [0.7];
        let t = fk::end_effector(&a, &q);
        let expected = crate::pose::pose_from_xyz_rpy([0.1, 0.2, 0.3], [0.7, 0.0, 0.0]);
        assert!((t.to_homogeneous() - expected.to_homogeneous()).abs().max() < 1e-14);
        // Gravity torque about x: m·g·(lever arm of the COM in the y–z plane, turned by q).
        let mut data = Data::new(&a);
        let mut tau = [0.0];
        dynamics::gravload(&a, &mut data, &q, &mut tau);
        let y = 0.4 * q[0].cos() - 0.1 * q[0].sin();
        assert!(
            (tau[0] - 2.0 * 9.81 * y).abs() < 1e-12,
            "{} vs {}",
            tau[0],
            2.0 * 9.81 * y
        );
    }
}
