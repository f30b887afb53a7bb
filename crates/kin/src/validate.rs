//! Semantic validation of a [`Robot`]: every problem at once, each with the path of the field.

use std::fmt;

use nalgebra::Matrix3;

use crate::pose::{has_affine_last_row, has_rotation_block, matrix3_from_rows};
use crate::robot::{
    Convention, Geometry, Goal, Link, LinkField, Payload, Robot, SceneObject, Shape,
    TrajectorySpec, Visual,
};

/// The most links a design may have; far past any real arm, small enough to stay responsive.
pub const MAX_LINKS: usize = 10_000;
/// Largest length (m) or joint travel accepted: anything bigger is a typo, not a robot.
pub const MAX_LENGTH_M: f64 = 1.0e3;
/// Largest angle magnitude accepted for α, θ, offsets and revolute limits (rad).
pub const MAX_ANGLE_RAD: f64 = 1.0e3;
/// Largest mass (kg) accepted per link.
pub const MAX_MASS_KG: f64 = 1.0e6;
/// Latest way-point time accepted (s): a bit over a day.
pub const MAX_TIME_S: f64 = 1.0e5;
/// The most objects a scene may hold.
pub const MAX_OBJECTS: usize = 256;
/// The longest robot program accepted (characters).
pub const MAX_PROGRAM_CHARS: usize = 100_000;

/// One problem found in a design: where (`links[3].alpha`) and what.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Issue {
    pub path: String,
    pub message: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// Every problem found in a design, in document order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ValidationError {
    pub issues: Vec<Issue>,
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, issue) in self.issues.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{issue}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ValidationError {}

impl ValidationError {
    pub fn single(path: impl Into<String>, message: impl Into<String>) -> Self {
        ValidationError {
            issues: vec![Issue {
                path: path.into(),
                message: message.into(),
            }],
        }
    }
}

/// Collects issues while walking a design.
#[derive(Default)]
pub(crate) struct Issues(pub Vec<Issue>);

impl From<Issues> for Result<(), ValidationError> {
    fn from(issues: Issues) -> Self {
        if issues.0.is_empty() {
            Ok(())
        } else {
            Err(ValidationError { issues: issues.0 })
        }
    }
}

impl Issues {
    pub fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Issue {
            path: path.into(),
            message: message.into(),
        });
    }

    /// Checks that `x` is finite and `|x| <= max`; returns whether it passed.
    pub fn number(&mut self, path: impl Fn() -> String, x: f64, max: f64, unit: &str) -> bool {
        if !x.is_finite() {
            self.push(path(), "not a finite number");
            false
        } else if x.abs() > max {
            self.push(
                path(),
                format!("{x} is too large to be meant (limit ±{max} {unit})"),
            );
            false
        } else {
            true
        }
    }

    pub fn non_negative(&mut self, path: impl Fn() -> String, x: f64, max: f64, unit: &str) {
        if self.number(&path, x, max, unit) && x < 0.0 {
            self.push(path(), format!("must not be negative (got {x})"));
        }
    }
}

/// Validates a whole design.
pub fn check(robot: &Robot) -> Result<(), ValidationError> {
    let mut issues = Issues::default();
    if robot.name.chars().count() > 200 {
        issues.push("name", "longer than 200 characters");
    }
    for (i, g) in robot.gravity.iter().enumerate() {
        issues.number(|| format!("gravity[{i}]"), *g, 1.0e3, "m/s²");
    }
    if let Some(base) = &robot.base {
        check_transform(&mut issues, "base", base);
    }
    if let Some(tool) = &robot.tool {
        check_transform(&mut issues, "tool", tool);
    }
    if robot.links.is_empty() {
        issues.push("links", "a robot needs at least one link");
    } else if robot.links.len() > MAX_LINKS {
        issues.push(
            "links",
            format!(
                "{} links is more than the {MAX_LINKS} supported",
                robot.links.len()
            ),
        );
    } else {
        for (i, link) in robot.links.iter().enumerate() {
            check_link(&mut issues, i, link);
            check_link_form(&mut issues, robot.convention, i, link);
        }
    }
    if let Some(spec) = &robot.trajectory {
        check_trajectory(&mut issues, robot, spec);
    }
    if let Some(payload) = &robot.payload {
        check_payload(&mut issues, payload);
    }
    if let Some(view) = &robot.view {
        check_color(&mut issues, "view.background", &view.background);
        check_color(&mut issues, "view.grid", &view.grid);
    }
    check_list(
        &mut issues,
        "objects",
        &robot.objects,
        MAX_OBJECTS,
        check_object,
    );
    check_list(
        &mut issues,
        "visuals",
        &robot.visuals,
        MAX_VISUALS,
        |issues, i, v| check_visual(issues, i, v, robot.links.len()),
    );
    if let Some(program) = &robot.program {
        let chars = program.chars().count();
        if chars > MAX_PROGRAM_CHARS {
            issues.push(
                "program",
                format!("{chars} characters is more than the {MAX_PROGRAM_CHARS} supported"),
            );
        }
    }
    if issues.0.is_empty() {
        Ok(())
    } else {
        Err(ValidationError { issues: issues.0 })
    }
}

/// A general design's links have an origin and an axis and no DH parameters; a DH design's
/// links have no origin or axis.
fn check_link_form(issues: &mut Issues, convention: Convention, i: usize, l: &Link) {
    let p = |field: LinkField| field.path(i, &[]);
    if convention != Convention::General {
        for (field, present) in [
            (LinkField::Origin, l.origin.is_some()),
            (LinkField::Axis, l.axis.is_some()),
        ] {
            if present {
                issues.push(
                    p(field),
                    "only a \"general\" design's links have an origin and an axis (this one is DH)",
                );
            }
        }
        return;
    }
    for (field, x) in [
        (LinkField::A, l.a),
        (LinkField::Alpha, l.alpha),
        (LinkField::D, l.d),
        (LinkField::Theta, l.theta),
    ] {
        if x != 0.0 {
            issues.push(
                p(field),
                "a general link has no DH parameters: its joint frame is its origin and axis",
            );
        }
    }
    match &l.origin {
        None => issues.push(
            p(LinkField::Origin),
            "a general link needs an origin {\"xyz\", \"rpy\"}",
        ),
        Some(o) => {
            for k in 0..3 {
                issues.number(
                    || format!("{}.xyz[{k}]", p(LinkField::Origin)),
                    o.xyz[k],
                    MAX_LENGTH_M,
                    "m",
                );
                issues.number(
                    || format!("{}.rpy[{k}]", p(LinkField::Origin)),
                    o.rpy[k],
                    MAX_ANGLE_RAD,
                    "rad",
                );
            }
        }
    }
    match &l.axis {
        None => issues.push(
            p(LinkField::Axis),
            "a general link needs a joint axis [x, y, z]",
        ),
        Some(axis) => {
            let finite =
                (0..3).all(|k| issues.number(|| LinkField::Axis.path(i, &[k]), axis[k], 1e3, ""));
            let norm = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            if finite && !(norm > 1e-9) {
                issues.push(p(LinkField::Axis), "the joint axis must not be zero");
            }
        }
    }
}

fn check_link(issues: &mut Issues, i: usize, l: &Link) {
    let p = |field: LinkField| field.path(i, &[]);
    let e = |field: LinkField, k: usize| field.path(i, &[k]);
    if l.name.chars().count() > 100 {
        issues.push(p(LinkField::Name), "longer than 100 characters");
    }
    issues.number(|| p(LinkField::A), l.a, MAX_LENGTH_M, "m");
    issues.number(|| p(LinkField::Alpha), l.alpha, MAX_ANGLE_RAD, "rad");
    issues.number(|| p(LinkField::D), l.d, MAX_LENGTH_M, "m");
    issues.number(|| p(LinkField::Theta), l.theta, MAX_ANGLE_RAD, "rad");
    let (max_q, unit) = if l.is_revolute() {
        (MAX_ANGLE_RAD, "rad")
    } else {
        (MAX_LENGTH_M, "m")
    };
    issues.number(|| p(LinkField::Offset), l.offset, max_q, unit);
    let lo_ok = issues.number(|| e(LinkField::Qlim, 0), l.qlim[0], max_q, unit);
    let hi_ok = issues.number(|| e(LinkField::Qlim, 1), l.qlim[1], max_q, unit);
    let home_ok = issues.number(|| p(LinkField::Home), l.home, max_q, unit);
    if lo_ok && hi_ok {
        if l.qlim[0] > l.qlim[1] {
            issues.push(
                p(LinkField::Qlim),
                format!(
                    "lower limit {} is above upper limit {}",
                    l.qlim[0], l.qlim[1]
                ),
            );
        } else if home_ok && !(l.qlim[0]..=l.qlim[1]).contains(&l.home) {
            issues.push(
                p(LinkField::Home),
                format!(
                    "{} is outside the limits [{}, {}]",
                    l.home, l.qlim[0], l.qlim[1]
                ),
            );
        }
    }
    issues.non_negative(|| p(LinkField::Mass), l.mass, MAX_MASS_KG, "kg");
    for (k, c) in l.com.iter().enumerate() {
        issues.number(|| e(LinkField::Com, k), *c, MAX_LENGTH_M, "m");
    }
    check_inertia(issues, &p(LinkField::Inertia), &l.inertia);
    issues.non_negative(
        || p(LinkField::MotorInertia),
        l.motor_inertia,
        1.0e3,
        "kg·m²",
    );
    issues.number(|| p(LinkField::GearRatio), l.gear_ratio, 1.0e6, "");
    issues.non_negative(|| p(LinkField::Viscous), l.viscous, 1.0e6, "N·m·s/rad");
    if issues.number(|| e(LinkField::Coulomb, 0), l.coulomb[0], 1.0e6, "N·m") && l.coulomb[0] < 0.0
    {
        issues.push(
            e(LinkField::Coulomb, 0),
            format!("Tc+ must not be negative (got {})", l.coulomb[0]),
        );
    }
    if issues.number(|| e(LinkField::Coulomb, 1), l.coulomb[1], 1.0e6, "N·m") && l.coulomb[1] > 0.0
    {
        issues.push(
            e(LinkField::Coulomb, 1),
            format!("Tc− must not be positive (got {})", l.coulomb[1]),
        );
    }
    if let Some(color) = &l.color {
        check_color(issues, &p(LinkField::Color), color);
    }
    if let Some(r) = l.radius {
        if issues.number(|| p(LinkField::Radius), r, 10.0, "m") && r <= 0.0 {
            issues.push(p(LinkField::Radius), format!("must be positive (got {r})"));
        }
    }
    if let Some(t) = l.tau_max {
        let unit = if l.is_revolute() { "N·m" } else { "N" };
        issues.non_negative(|| p(LinkField::TauMax), t, 1.0e7, unit);
    }
}

/// Checks the load at the tool (`payload.*`).
fn check_payload(issues: &mut Issues, payload: &Payload) {
    issues.non_negative(|| "payload.mass".into(), payload.mass, MAX_MASS_KG, "kg");
    for (k, c) in payload.com.iter().enumerate() {
        issues.number(|| format!("payload.com[{k}]"), *c, MAX_LENGTH_M, "m");
    }
    check_inertia(issues, "payload.inertia", &payload.inertia);
}

/// At most `max` items at `key`, each checked by `check(issues, index, item)`.
fn check_list<T>(
    issues: &mut Issues,
    key: &str,
    items: &[T],
    max: usize,
    mut check: impl FnMut(&mut Issues, usize, &T),
) {
    if items.len() > max {
        issues.push(
            key,
            format!("{} {key} is more than the {max} supported", items.len()),
        );
    } else {
        for (i, item) in items.iter().enumerate() {
            check(issues, i, item);
        }
    }
}

fn check_object(issues: &mut Issues, i: usize, o: &SceneObject) {
    let path = |field: &str| format!("objects[{i}].{field}");
    if o.name.trim().is_empty() || o.name.chars().count() > 100 {
        issues.push(path("name"), "give a name of 1 to 100 characters");
    }
    check_shape(issues, &path(""), &o.shape);
    check_placement(issues, &path(""), &o.xyz, &o.rpy, o.color.as_deref());
    issues.non_negative(|| path("mass"), o.mass, MAX_MASS_KG, "kg");
}

/// A solid's sizes (m): finite, more than 0 and at most [`MAX_LENGTH_M`]; `prefix` ends in `.`.
fn check_shape(issues: &mut Issues, prefix: &str, shape: &Shape) {
    let mut size = |field: String, v: f64| {
        if issues.number(|| field.clone(), v, MAX_LENGTH_M, "m") && v <= 0.0 {
            issues.push(field, format!("must be more than 0 (got {v})"));
        }
    };
    match *shape {
        Shape::Box { size: edges } => {
            for (k, v) in edges.iter().enumerate() {
                size(format!("{prefix}size[{k}]"), *v);
            }
        }
        Shape::Cylinder { radius, height } => {
            size(format!("{prefix}radius"), radius);
            size(format!("{prefix}height"), height);
        }
        Shape::Sphere { radius } => size(format!("{prefix}radius"), radius),
    }
}

/// A placement `xyz` (m), `rpy` (rad) and colour of an object or visual.
fn check_placement(
    issues: &mut Issues,
    prefix: &str,
    xyz: &[f64; 3],
    rpy: &[f64; 3],
    color: Option<&str>,
) {
    for k in 0..3 {
        issues.number(|| format!("{prefix}xyz[{k}]"), xyz[k], MAX_LENGTH_M, "m");
        issues.number(|| format!("{prefix}rpy[{k}]"), rpy[k], MAX_ANGLE_RAD, "rad");
    }
    if let Some(color) = color {
        check_color(issues, &format!("{prefix}color"), color);
    }
}

/// The most visuals a design may hold.
pub const MAX_VISUALS: usize = 4096;
/// The longest mesh file name (characters).
const MAX_MESH_NAME_CHARS: usize = 1000;

fn check_visual(issues: &mut Issues, i: usize, v: &Visual, n_links: usize) {
    let prefix = format!("visuals[{i}].");
    if v.frame > n_links {
        issues.push(
            format!("{prefix}frame"),
            format!(
                "{} is not a frame of this arm: 0 is the base, 1 to {n_links} its links",
                v.frame
            ),
        );
    }
    match &v.geometry {
        Geometry::Solid(shape) => check_shape(issues, &prefix, shape),
        Geometry::Mesh { mesh, scale } => {
            let chars = mesh.chars().count();
            if mesh.trim().is_empty() || chars > MAX_MESH_NAME_CHARS {
                issues.push(
                    format!("{prefix}mesh"),
                    format!("give the mesh file's name (1 to {MAX_MESH_NAME_CHARS} characters)"),
                );
            }
            for (k, s) in scale.iter().enumerate() {
                let field = format!("{prefix}scale[{k}]");
                if issues.number(|| field.clone(), *s, 1.0e3, "times") && *s == 0.0 {
                    issues.push(field, "must not be 0 (it would flatten the mesh)");
                }
            }
        }
    }
    check_placement(issues, &prefix, &v.xyz, &v.rpy, v.color.as_deref());
}

/// The most way-points a trajectory may have.
pub const MAX_WAYPOINTS: usize = 10_000;
/// Sample rates accepted (samples per second).
pub const RATE_HZ_RANGE: (f64, f64) = (1.0, 10_000.0);
/// The most samples a trajectory may plan to (duration × rate).
pub const MAX_SAMPLES: f64 = 1.0e6;

fn check_trajectory(issues: &mut Issues, robot: &Robot, spec: &TrajectorySpec) {
    let (lo, hi) = RATE_HZ_RANGE;
    if !spec.rate_hz.is_finite() || spec.rate_hz < lo || spec.rate_hz > hi {
        issues.push(
            "trajectory.rate_hz",
            format!(
                "{} is not a sample rate from {lo} to {hi} per second",
                spec.rate_hz
            ),
        );
    }
    if spec.waypoints.len() > MAX_WAYPOINTS {
        issues.push(
            "trajectory.waypoints",
            format!(
                "{} way-points is more than the {MAX_WAYPOINTS} supported",
                spec.waypoints.len()
            ),
        );
        return;
    }
    let n = robot.links.len();
    let mut t_prev: Option<f64> = None;
    for (i, w) in spec.waypoints.iter().enumerate() {
        let p = |field: &str| format!("trajectory.waypoints[{i}].{field}");
        if issues.number(|| p("t"), w.t, MAX_TIME_S, "s") {
            if w.t < 0.0 {
                issues.push(p("t"), format!("must not be negative (got {})", w.t));
            }
            if let Some(tp) = t_prev.filter(|&tp| !(w.t > tp)) {
                issues.push(
                    p("t"),
                    format!("{} s is not later than the way-point before ({tp} s)", w.t),
                );
            }
            t_prev = Some(w.t);
        }
        match &w.goal {
            Goal::Joints { q } => {
                if q.len() != n {
                    issues.push(
                        p("q"),
                        format!("has {} joint values; the arm has {n} joints", q.len()),
                    );
                } else {
                    for (k, (v, l)) in q.iter().zip(&robot.links).enumerate() {
                        let (max, unit) = if l.is_revolute() {
                            (MAX_ANGLE_RAD, "rad")
                        } else {
                            (MAX_LENGTH_M, "m")
                        };
                        issues.number(
                            || format!("trajectory.waypoints[{i}].q[{k}]"),
                            *v,
                            max,
                            unit,
                        );
                    }
                }
            }
            Goal::Pose { xyz, rpy } => {
                for (k, v) in xyz.iter().enumerate() {
                    issues.number(
                        || format!("trajectory.waypoints[{i}].xyz[{k}]"),
                        *v,
                        MAX_LENGTH_M,
                        "m",
                    );
                }
                for (k, v) in rpy.iter().enumerate() {
                    issues.number(
                        || format!("trajectory.waypoints[{i}].rpy[{k}]"),
                        *v,
                        MAX_ANGLE_RAD,
                        "rad",
                    );
                }
            }
            Goal::Matrix { t } => check_transform(issues, &p("T"), t),
        }
    }
    if let (Some(first), Some(last)) = (spec.waypoints.first(), spec.waypoints.last()) {
        let samples = (last.t - first.t) * spec.rate_hz;
        if samples > MAX_SAMPLES {
            issues.push(
                "trajectory",
                format!("{samples:.0} samples is more than the {MAX_SAMPLES:.0} supported: shorten it or lower rate_hz"),
            );
        }
    }
}

fn check_inertia(issues: &mut Issues, path: &str, m: &[[f64; 3]; 3]) {
    let mut finite = true;
    for (r, row) in m.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            finite &= issues.number(|| format!("{path}[{r}][{c}]"), *v, 1.0e6, "kg·m²");
        }
    }
    if finite {
        if let Some(problem) = inertia_problem(&matrix3_from_rows(m)) {
            issues.push(path, problem);
        }
    }
}

/// Relative slack (of the largest entry) on the symmetry, definiteness and triangle tests of
/// an inertia tensor: rounding in files written to a few digits.
const INERTIA_SLACK: f64 = 1e-9;

/// What makes `m` (a rigid body's inertia about its centre of mass, kg·m²) unusable, in words:
/// not symmetric, or not positive semi-definite (a negative principal moment). `None` for a
/// usable one (zero included: a point mass).
///
/// Design files are not held to the triangle inequality ([`inertia_triangle_problem`]): the
/// Robotics Toolbox's own Puma 560 (Armstrong et al.) breaks it on link 3 (0.086 > 0.066 +
/// 0.0125 kg·m²), and LinkLab reproduces the Toolbox.
pub(crate) fn inertia_problem(m: &Matrix3<f64>) -> Option<String> {
    let scale = m.abs().max().max(1e-300);
    let asym = (m - m.transpose()).abs().max();
    if asym > INERTIA_SLACK * scale {
        return Some("not symmetric".into());
    }
    let [lo, _, _] = principal_moments(m);
    (lo < -INERTIA_SLACK * scale)
        .then(|| format!("not positive semi-definite (smallest principal moment {lo:.3e} kg·m²)"))
}

/// Whether a principal moment of the symmetric `m` is larger than the other two together,
/// which no real distribution of mass gives, in words. The URDF import names such links in its
/// warnings and keeps them, as Pinocchio does (MuJoCo refuses them): public files have them.
pub(crate) fn inertia_triangle_problem(m: &Matrix3<f64>) -> Option<String> {
    let scale = m.abs().max().max(1e-300);
    let [lo, mid, hi] = principal_moments(m);
    (hi > lo + mid + INERTIA_SLACK * scale).then(|| {
        format!(
            "breaks the triangle inequality: principal moment {hi:.6e} kg·m² is larger than the other two together ({lo:.6e} + {mid:.6e})"
        )
    })
}

/// The principal moments of the symmetric `m`, smallest first.
fn principal_moments(m: &Matrix3<f64>) -> [f64; 3] {
    let e = m.symmetric_eigenvalues();
    let mut out = [e[0], e[1], e[2]];
    out.sort_by(f64::total_cmp);
    out
}

fn check_transform(issues: &mut Issues, path: &str, m: &[[f64; 4]; 4]) {
    let mut finite = true;
    for (r, row) in m.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            finite &= issues.number(|| format!("{path}[{r}][{c}]"), *v, MAX_LENGTH_M, "");
        }
    }
    if !finite {
        return;
    }
    if !has_affine_last_row(m) {
        issues.push(
            format!("{path}[3]"),
            "the last row of a transform must be [0, 0, 0, 1]",
        );
    }
    if !has_rotation_block(m) {
        issues.push(
            path,
            "the rotation block is not a proper rotation (orthonormal, det +1)",
        );
    }
}

fn check_color(issues: &mut Issues, path: &str, color: &str) {
    let ok = color.len() == 7
        && color.starts_with('#')
        && color[1..].chars().all(|c| c.is_ascii_hexdigit());
    if !ok {
        issues.push(
            path,
            format!(
                "{} is not a colour of the form #rrggbb",
                crate::human::quoted(color)
            ),
        );
    }
}
