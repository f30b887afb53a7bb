//! The compact share encoding used in the app's share URLs: a design plus joint values in a
//! positional text form (defaults left empty, exact multiples of π written as `p1/2` or `d160`),
//! deflated and written in base64url behind a format tag (`1.`), so the encoding can evolve and
//! old links keep opening.
//!
//! Lossless: every number is written in its shortest round-trip form (or as a π-multiple token
//! only when that token evaluates to the very same bits), so the decoded design equals the
//! original bit for bit.
//!
//! Payload (before deflate): `name;convention;gravity;base;tool;view;q;link;link;…`, where each
//! link is `name,joint,a,alpha,d,theta,offset,lo,hi,home,mass,cx,cy,cz,Ixx,Ixy,Ixz,Iyy,Iyz,Izz,
//! Jm,G,B,Tc+,Tc−,color,radius,Iyx,Izx,Izy,tau_max` with trailing empty fields dropped (Iyx, Izx,
//! Izy are written only for an unsymmetric inertia). Text fields are percent-escaped; `~` is the
//! empty string. Encoding 2 puts a trajectory part before the links; encoding 3 a trajectory part
//! (`-` when there is none) and a tool-load part `mass,cx,cy,cz,Ixx,Ixy,Ixz,Iyy,Iyz,Izz,Iyx,Izx,Izy`;
//! encoding 4 those two (`-` for none), an objects part (`|`-separated records
//! `name,shape,size…,x,y,z,roll,pitch,yaw,color,mass`, shape `b` box (3 sizes), `c` cylinder
//! (radius, height) or `s` sphere (radius)) and the program text (empty for none).

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use std::f64::consts::PI;

use crate::robot::{
    default_qlim, Convention, Goal, Interp, JointType, Link, Origin, Payload, Robot, SceneObject,
    Shape, TrajectorySpec, ViewSettings, Waypoint, DEFAULT_GRAVITY, DEFAULT_RATE_HZ,
};
use crate::validate::{self, ValidationError};

/// Tag of the encoding of a design without a trajectory (the first one: such links stay as they
/// were).
pub const TAG: &str = "1.";
/// Tag of the encoding with a trajectory part: [`part::TRAJECTORY`] before the links.
pub const TAG_TRAJECTORY: &str = "2.";
/// Tag of the encoding with a trajectory part and a tool-load part ([`part::TOOL_LOAD`]).
pub const TAG_TOOL_LOAD: &str = "3.";
/// Tag of the encoding with the scene's objects and the program too ([`part::OBJECTS`],
/// [`part::PROGRAM`]).
pub const TAG_SCENE: &str = "4.";
/// The trajectory or tool-load part of encodings 3 and 4 when the design has none.
const NO_TRAJECTORY: &str = "-";
/// Longest fragment accepted (characters): far above any real arm, small enough to be safe.
pub const MAX_FRAGMENT_CHARS: usize = 256 * 1024;
/// Largest decompressed payload accepted (bytes): bounds a deflate bomb.
pub const MAX_PAYLOAD_BYTES: usize = 2 << 20;

/// Where each part of the payload sits (`;`-separated); the links follow from [`part::LINKS`].
mod part {
    pub const NAME: usize = 0;
    pub const CONVENTION: usize = 1;
    pub const GRAVITY: usize = 2;
    pub const BASE: usize = 3;
    pub const TOOL: usize = 4;
    pub const VIEW: usize = 5;
    pub const Q: usize = 6;
    /// Encoding 1: the links start here.
    pub const LINKS: usize = 7;
    /// Encodings 2 and 3: the trajectory sits here; in encoding 2 the links start after it.
    pub const TRAJECTORY: usize = 7;
    /// Encodings 3 and 4: the load at the tool sits here; in encoding 3 the links start after it.
    pub const TOOL_LOAD: usize = 8;
    /// Encoding 4: the objects, then the program; the links start after it.
    pub const OBJECTS: usize = 9;
    pub const PROGRAM: usize = 10;
}

/// The trajectory part (encoding 2): `rate|way-point|way-point|…`, each way-point
/// `t,interp,kind,values…` with interp `` (joint quintic), `t` (joint trapezoidal) or `c`
/// (Cartesian line), kind `q` (joint values), `p` (x, y, z, roll, pitch, yaw) or `T` (the top
/// three rows of the matrix), and the rate empty for the default.
const WAYPOINT_SEP: char = '|';

/// Where each field of a link record sits (`,`-separated): the scalars of the design file's
/// [`crate::robot::LinkField`]s in file order. New fields go at the end, so old links keep their
/// meaning.
mod slot {
    pub const NAME: usize = 0;
    pub const JOINT: usize = 1;
    pub const A: usize = 2;
    pub const ALPHA: usize = 3;
    pub const D: usize = 4;
    pub const THETA: usize = 5;
    pub const OFFSET: usize = 6;
    pub const QLIM_LO: usize = 7;
    pub const QLIM_HI: usize = 8;
    pub const HOME: usize = 9;
    pub const MASS: usize = 10;
    pub const COM: [usize; 3] = [11, 12, 13];
    /// The upper triangle of the inertia, `[xx, xy, xz, yy, yz, zz]`.
    pub const INERTIA_UPPER: [usize; 6] = [14, 15, 16, 17, 18, 19];
    pub const MOTOR_INERTIA: usize = 20;
    pub const GEAR_RATIO: usize = 21;
    pub const VISCOUS: usize = 22;
    pub const COULOMB: [usize; 2] = [23, 24];
    pub const COLOR: usize = 25;
    pub const RADIUS: usize = 26;
    /// The lower triangle `[yx, zx, zy]`, written only when the inertia is not symmetric.
    pub const INERTIA_LOWER: [usize; 3] = [27, 28, 29];
    pub const TAU_MAX: usize = 30;
    /// A general link's origin (xyz, rpy) and axis: a record reaching here is a general link's.
    pub const ORIGIN_XYZ: [usize; 3] = [31, 32, 33];
    pub const ORIGIN_RPY: [usize; 3] = [34, 35, 36];
    pub const AXIS: [usize; 3] = [37, 38, 39];
    /// Fields in a full record.
    pub const COUNT: usize = 40;
}

/// A shared design and the joint values it was shared at.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    pub robot: Robot,
    /// Joint values (rad or m); `None` means home.
    pub q: Option<Vec<f64>>,
}

/// Encodes a design (and joint values) as a URL-fragment-safe string.
///
/// ```
/// use linklab_kin::{presets, share};
/// let puma = presets::robot("puma560").unwrap();
/// let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
/// let fragment = share::encode(&puma, Some(&q));
/// assert!(fragment.starts_with(share::TAG));
/// let back = share::decode(&fragment).unwrap();
/// assert_eq!(back.robot, puma); // bit for bit
/// assert_eq!(back.q.as_deref(), Some(&q[..]));
/// ```
pub fn encode(robot: &Robot, q: Option<&[f64]>) -> String {
    let mut fields: Vec<String> = vec![String::new(); part::LINKS];
    fields[part::NAME] = text(&robot.name);
    match robot.convention {
        Convention::Standard => {}
        Convention::Modified => fields[part::CONVENTION] = "m".into(),
        Convention::General => fields[part::CONVENTION] = "g".into(),
    }
    if robot.gravity != DEFAULT_GRAVITY {
        fields[part::GRAVITY] = numbers(&robot.gravity);
    }
    for (k, t) in [(part::BASE, &robot.base), (part::TOOL, &robot.tool)] {
        if let Some(m) = t {
            fields[k] = numbers(&m[..3].concat());
        }
    }
    if let Some(v) = &robot.view {
        fields[part::VIEW] = format!("{},{}", text(&v.background), text(&v.grid));
    }
    let home = robot.q_home();
    if let Some(q) = q.filter(|q| q.len() == home.len() && !bits_equal(q, &home)) {
        fields[part::Q] = numbers(q);
    }
    let trajectory = robot.trajectory.as_ref().map(trajectory_record);
    let scene = !robot.objects.is_empty() || robot.program.is_some();
    let tag = match (trajectory, &robot.payload) {
        (trajectory, load) if scene => {
            fields.push(trajectory.unwrap_or_else(|| NO_TRAJECTORY.into()));
            fields.push(load.as_ref().map_or(NO_TRAJECTORY.into(), tool_load_record));
            fields.push(
                robot
                    .objects
                    .iter()
                    .map(object_record)
                    .collect::<Vec<_>>()
                    .join(&WAYPOINT_SEP.to_string()),
            );
            fields.push(robot.program.as_deref().map(text).unwrap_or_default());
            TAG_SCENE
        }
        (trajectory, Some(load)) => {
            fields.push(trajectory.unwrap_or_else(|| NO_TRAJECTORY.into()));
            fields.push(tool_load_record(load));
            TAG_TOOL_LOAD
        }
        (Some(trajectory), None) => {
            fields.push(trajectory);
            TAG_TRAJECTORY
        }
        (None, None) => TAG,
    };
    for (i, l) in robot.links.iter().enumerate() {
        fields.push(link_record(i, l));
    }
    let payload = fields.join(";");
    let packed = miniz_oxide::deflate::compress_to_vec(payload.as_bytes(), 10);
    format!("{tag}{}", URL_SAFE_NO_PAD.encode(packed))
}

fn link_record(i: usize, l: &Link) -> String {
    let zero = |v: f64| {
        if v.to_bits() == 0 {
            String::new()
        } else {
            number(v)
        }
    };
    let [lo, hi] = default_qlim(l.joint);
    let limit = |v: f64, default: f64| {
        if v.to_bits() == default.to_bits() {
            String::new()
        } else {
            number(v)
        }
    };
    let m = &l.inertia;
    let mut f = vec![String::new(); slot::COUNT];
    if l.name != format!("L{}", i + 1) {
        f[slot::NAME] = text(&l.name);
    }
    if l.joint == JointType::Prismatic {
        f[slot::JOINT] = "p".into();
    }
    f[slot::A] = zero(l.a);
    f[slot::ALPHA] = zero(l.alpha);
    f[slot::D] = zero(l.d);
    f[slot::THETA] = zero(l.theta);
    f[slot::OFFSET] = zero(l.offset);
    f[slot::QLIM_LO] = limit(l.qlim[0], lo);
    f[slot::QLIM_HI] = limit(l.qlim[1], hi);
    f[slot::HOME] = zero(l.home);
    f[slot::MASS] = zero(l.mass);
    for (k, c) in slot::COM.into_iter().zip(l.com) {
        f[k] = zero(c);
    }
    let upper = [m[0][0], m[0][1], m[0][2], m[1][1], m[1][2], m[2][2]];
    for (k, v) in slot::INERTIA_UPPER.into_iter().zip(upper) {
        f[k] = zero(v);
    }
    f[slot::MOTOR_INERTIA] = zero(l.motor_inertia);
    f[slot::GEAR_RATIO] = limit(l.gear_ratio, 1.0);
    f[slot::VISCOUS] = zero(l.viscous);
    for (k, c) in slot::COULOMB.into_iter().zip(l.coulomb) {
        f[k] = zero(c);
    }
    f[slot::COLOR] = l.color.as_deref().map(text).unwrap_or_default();
    f[slot::RADIUS] = l.radius.map(number).unwrap_or_default();
    if !is_symmetric(m) {
        for (k, v) in slot::INERTIA_LOWER.into_iter().zip(lower_triangle(m)) {
            f[k] = number(v);
        }
    }
    f[slot::TAU_MAX] = l.tau_max.map(number).unwrap_or_default();
    if l.origin.is_some() || l.axis.is_some() {
        let o = l.origin.unwrap_or_default();
        let axis = l.axis.unwrap_or_default();
        let general = slot::ORIGIN_XYZ
            .iter()
            .zip(o.xyz)
            .chain(slot::ORIGIN_RPY.iter().zip(o.rpy));
        for (&k, v) in general.chain(slot::AXIS.iter().zip(axis)) {
            f[k] = zero(v);
        }
        // Kept to its last slot even where that is zero, so the link reads back as general.
        if f[slot::AXIS[2]].is_empty() {
            f[slot::AXIS[2]] = "0".into();
        }
    }
    while f.last().is_some_and(String::is_empty) {
        f.pop();
    }
    f.join(",")
}

/// `[yx, zx, zy]` of a 3×3 matrix.
fn lower_triangle(m: &[[f64; 3]; 3]) -> [f64; 3] {
    [m[1][0], m[2][0], m[2][1]]
}

/// Whether the lower triangle has the upper's very bits.
fn is_symmetric(m: &[[f64; 3]; 3]) -> bool {
    lower_triangle(m)
        .iter()
        .zip([m[0][1], m[0][2], m[1][2]])
        .all(|(a, b)| a.to_bits() == b.to_bits())
}

fn tool_load_record(load: &Payload) -> String {
    let m = &load.inertia;
    let mut values = vec![load.mass];
    values.extend(load.com);
    values.extend([m[0][0], m[0][1], m[0][2], m[1][1], m[1][2], m[2][2]]);
    if !is_symmetric(m) {
        values.extend(lower_triangle(m));
    }
    numbers(&values)
}

fn read_tool_load(field: &str) -> Result<Payload, Bad> {
    let n = field.split(',').count();
    let v = number_list(field, if n == 13 { 13 } else { 10 }, "payload")?;
    let lower = if n == 13 {
        [v[10], v[11], v[12]]
    } else {
        [v[5], v[6], v[8]]
    };
    Ok(Payload {
        mass: v[0],
        com: [v[1], v[2], v[3]],
        inertia: [
            [v[4], v[5], v[6]],
            [lower[0], v[7], v[8]],
            [lower[1], lower[2], v[9]],
        ],
    })
}

fn object_record(o: &SceneObject) -> String {
    let (shape, size) = match o.shape {
        Shape::Box { size } => ("b", size.to_vec()),
        Shape::Cylinder { radius, height } => ("c", vec![radius, height]),
        Shape::Sphere { radius } => ("s", vec![radius]),
    };
    let pose = numbers(&[&size[..], &o.xyz, &o.rpy].concat());
    let color = o.color.as_deref().map(text).unwrap_or_default();
    format!(
        "{},{shape},{pose},{color},{}",
        text(&o.name),
        number(o.mass)
    )
}

fn read_object(i: usize, record: &str) -> Result<SceneObject, Bad> {
    let place = format!("objects[{i}]");
    let f: Vec<&str> = record.split(',').collect();
    let sizes = match f.get(1) {
        Some(&"b") => 3,
        Some(&"c") => 2,
        Some(&"s") => 1,
        other => {
            return Err(Bad(format!(
                "{place}: unknown shape {}",
                crate::human::quoted(other.copied().unwrap_or_default())
            )))
        }
    };
    if f.len() != 2 + sizes + 8 {
        return Err(Bad(format!(
            "{place}: expected {} fields, found {}",
            2 + sizes + 8,
            f.len()
        )));
    }
    let v = number_list(&f[2..2 + sizes + 6].join(","), sizes + 6, &place)?;
    let shape = match sizes {
        3 => Shape::Box {
            size: [v[0], v[1], v[2]],
        },
        2 => Shape::Cylinder {
            radius: v[0],
            height: v[1],
        },
        _ => Shape::Sphere { radius: v[0] },
    };
    Ok(SceneObject {
        name: unescape(f[0], &place)?,
        shape,
        xyz: [v[sizes], v[sizes + 1], v[sizes + 2]],
        rpy: [v[sizes + 3], v[sizes + 4], v[sizes + 5]],
        color: match f[2 + sizes + 6] {
            "" => None,
            c => Some(unescape(c, &place)?),
        },
        mass: parse_number(f[2 + sizes + 7], &place)?,
    })
}

fn trajectory_record(spec: &TrajectorySpec) -> String {
    let mut parts = vec![if spec.rate_hz.to_bits() == DEFAULT_RATE_HZ.to_bits() {
        String::new()
    } else {
        number(spec.rate_hz)
    }];
    for w in &spec.waypoints {
        let interp = match w.interp {
            Interp::JointQuintic => "",
            Interp::JointTrapezoidal => "t",
            Interp::CartesianLine => "c",
        };
        let (kind, values) = match &w.goal {
            Goal::Joints { q } => ("q", numbers(q)),
            Goal::Pose { xyz, rpy } => ("p", numbers(&[xyz.as_slice(), rpy.as_slice()].concat())),
            Goal::Matrix { t } => ("T", numbers(&t[..3].concat())),
        };
        parts.push(format!("{},{interp},{kind},{values}", number(w.t)));
    }
    parts.join(&WAYPOINT_SEP.to_string())
}

fn read_trajectory(field: &str) -> Result<TrajectorySpec, Bad> {
    let mut parts = field.split(WAYPOINT_SEP);
    let rate_hz = match parts.next().unwrap_or("") {
        "" => DEFAULT_RATE_HZ,
        t => parse_number(t, "trajectory")?,
    };
    let waypoints = parts
        .enumerate()
        .map(|(i, record)| {
            let place = format!("trajectory.waypoints[{i}]");
            let f: Vec<&str> = record.split(',').collect();
            if f.len() < 3 {
                return Err(Bad(format!("{place}: too few fields")));
            }
            let interp = match f[1] {
                "" => Interp::JointQuintic,
                "t" => Interp::JointTrapezoidal,
                "c" => Interp::CartesianLine,
                other => {
                    return Err(Bad(format!(
                        "{place}: unknown interpolation {}",
                        crate::human::quoted(other)
                    )))
                }
            };
            let values = f[3..]
                .iter()
                .map(|t| parse_number(t, &place))
                .collect::<Result<Vec<f64>, Bad>>()?;
            let expect = |n: usize| {
                if values.len() == n {
                    Ok(())
                } else {
                    Err(Bad(format!(
                        "{place}: expected {n} numbers, found {}",
                        values.len()
                    )))
                }
            };
            let goal = match f[2] {
                "q" => Goal::Joints { q: values.clone() },
                "p" => {
                    expect(6)?;
                    Goal::Pose {
                        xyz: [values[0], values[1], values[2]],
                        rpy: [values[3], values[4], values[5]],
                    }
                }
                "T" => {
                    expect(12)?;
                    let mut t = [[0.0, 0.0, 0.0, 1.0]; 4];
                    for r in 0..3 {
                        t[r].copy_from_slice(&values[4 * r..4 * r + 4]);
                    }
                    Goal::Matrix { t }
                }
                other => {
                    return Err(Bad(format!(
                        "{place}: unknown way-point kind {}",
                        crate::human::quoted(other)
                    )))
                }
            };
            Ok(Waypoint {
                t: parse_number(f[0], &place)?,
                goal,
                interp,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(TrajectorySpec { rate_hz, waypoints })
}

fn bits_equal(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn numbers(v: &[f64]) -> String {
    v.iter().map(|&x| number(x)).collect::<Vec<_>>().join(",")
}

/// The shortest exact token for `v`: a π-multiple token when it evaluates to the same bits,
/// otherwise the shorter of plain and exponent notation, without a leading zero.
fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() {
        for n in 1..=12i32 {
            let k = (v * n as f64 / PI).round();
            if k.abs() <= 48.0 && k != 0.0 && pi_fraction(k as i32, n).to_bits() == v.to_bits() {
                return if n == 1 {
                    format!("p{k}")
                } else {
                    format!("p{k}/{n}")
                };
            }
        }
        let k = (v / DEG).round();
        if k.abs() <= 36_000.0 && (k * DEG).to_bits() == v.to_bits() {
            return format!("d{k}");
        }
    }
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    let s = if exp.len() < plain.len() { exp } else { plain };
    if let Some(rest) = s.strip_prefix("0.") {
        format!(".{rest}")
    } else if let Some(rest) = s.strip_prefix("-0.") {
        format!("-.{rest}")
    } else {
        s
    }
}

const DEG: f64 = PI / 180.0;

fn pi_fraction(k: i32, n: i32) -> f64 {
    k as f64 * PI / n as f64
}

/// Percent-escapes the separators (and `%`, `~`, `|`); `~` alone is the empty string.
fn text(s: &str) -> String {
    if s.is_empty() {
        return "~".into();
    }
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '%' | ';' | ',' | '~' | '|' => out.push_str(&format!("%{:02X}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// Why a payload field could not be read: its place, for the message.
struct Bad(String);

fn unescape(s: &str, place: &str) -> Result<String, Bad> {
    if s == "~" {
        return Ok(String::new());
    }
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .ok_or_else(|| Bad(format!("{place}: a broken escape")))?;
            out.push(
                u8::from_str_radix(hex, 16)
                    .map_err(|_| Bad(format!("{place}: a broken escape")))?,
            );
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| Bad(format!("{place}: not UTF-8 text")))
}

fn parse_number(tok: &str, place: &str) -> Result<f64, Bad> {
    let bad = || {
        Bad(format!(
            "{place}: {} is not a number",
            crate::human::quoted(tok)
        ))
    };
    let v = if let Some(rest) = tok.strip_prefix('p') {
        let (k, n) = rest.split_once('/').unwrap_or((rest, "1"));
        let (k, n): (i32, i32) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
        if !(1..=12).contains(&n) || k.abs() > 48 {
            return Err(bad());
        }
        pi_fraction(k, n)
    } else if let Some(rest) = tok.strip_prefix('d') {
        let k: i32 = rest.parse().map_err(|_| bad())?;
        if k.abs() > 36_000 {
            return Err(bad());
        }
        k as f64 * DEG
    } else if tok
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'-' | b'+' | b'e' | b'E'))
    {
        tok.parse::<f64>().map_err(|_| bad())?
    } else {
        return Err(bad());
    };
    Ok(v)
}

fn number_list(field: &str, n: usize, place: &str) -> Result<Vec<f64>, Bad> {
    let toks: Vec<&str> = field.split(',').collect();
    if toks.len() != n {
        return Err(Bad(format!(
            "{place}: expected {n} numbers, found {}",
            toks.len()
        )));
    }
    toks.iter()
        .enumerate()
        .map(|(k, t)| parse_number(t, &format!("{place}[{k}]")))
        .collect()
}

fn transform(field: &str, place: &str) -> Result<Option<[[f64; 4]; 4]>, Bad> {
    if field.is_empty() {
        return Ok(None);
    }
    let v = number_list(field, 12, place)?;
    let mut m = [[0.0, 0.0, 0.0, 1.0]; 4];
    for r in 0..3 {
        m[r].copy_from_slice(&v[4 * r..4 * r + 4]);
    }
    m[3] = [0.0, 0.0, 0.0, 1.0];
    Ok(Some(m))
}

fn read_link(i: usize, record: &str) -> Result<Link, Bad> {
    let place = format!("links[{i}]");
    let f: Vec<&str> = record.split(',').collect();
    if f.len() > slot::COUNT {
        return Err(Bad(format!("{place}: too many fields")));
    }
    let get = |k: usize| f.get(k).copied().unwrap_or("");
    let num = |k: usize, default: f64| -> Result<f64, Bad> {
        match get(k) {
            "" => Ok(default),
            t => parse_number(t, &place),
        }
    };
    let joint = match get(slot::JOINT) {
        "" => JointType::Revolute,
        "p" => JointType::Prismatic,
        other => {
            return Err(Bad(format!(
                "{place}: unknown joint type {}",
                crate::human::quoted(other)
            )))
        }
    };
    let name = match get(slot::NAME) {
        "" => format!("L{}", i + 1),
        t => unescape(t, &place)?,
    };
    let [lo, hi] = default_qlim(joint);
    let mut l = Link::new(
        name,
        joint,
        num(slot::A, 0.0)?,
        num(slot::ALPHA, 0.0)?,
        num(slot::D, 0.0)?,
        num(slot::THETA, 0.0)?,
    );
    l.offset = num(slot::OFFSET, 0.0)?;
    l.qlim = [num(slot::QLIM_LO, lo)?, num(slot::QLIM_HI, hi)?];
    l.home = num(slot::HOME, 0.0)?;
    l.mass = num(slot::MASS, 0.0)?;
    for (c, k) in l.com.iter_mut().zip(slot::COM) {
        *c = num(k, 0.0)?;
    }
    let mut upper = [0.0; 6];
    for (v, k) in upper.iter_mut().zip(slot::INERTIA_UPPER) {
        *v = num(k, 0.0)?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = upper;
    // The lower triangle, where written (an unsymmetric inertia), else the upper's mirror.
    let [yx, zx, zy] = slot::INERTIA_LOWER;
    let [iyx, izx, izy] = [num(yx, ixy)?, num(zx, ixz)?, num(zy, iyz)?];
    l.inertia = [[ixx, ixy, ixz], [iyx, iyy, iyz], [izx, izy, izz]];
    l.motor_inertia = num(slot::MOTOR_INERTIA, 0.0)?;
    l.gear_ratio = num(slot::GEAR_RATIO, 1.0)?;
    l.viscous = num(slot::VISCOUS, 0.0)?;
    for (c, k) in l.coulomb.iter_mut().zip(slot::COULOMB) {
        *c = num(k, 0.0)?;
    }
    l.color = match get(slot::COLOR) {
        "" => None,
        t => Some(unescape(t, &place)?),
    };
    l.radius = match get(slot::RADIUS) {
        "" => None,
        t => Some(parse_number(t, &place)?),
    };
    l.tau_max = match get(slot::TAU_MAX) {
        "" => None,
        t => Some(parse_number(t, &place)?),
    };
    if f.len() > slot::ORIGIN_XYZ[0] {
        let three = |ks: [usize; 3]| -> Result<[f64; 3], Bad> {
            Ok([num(ks[0], 0.0)?, num(ks[1], 0.0)?, num(ks[2], 0.0)?])
        };
        l.origin = Some(Origin {
            xyz: three(slot::ORIGIN_XYZ)?,
            rpy: three(slot::ORIGIN_RPY)?,
        });
        l.axis = Some(three(slot::AXIS)?);
    }
    Ok(l)
}

/// Which parts sit between the joint values and the links.
#[derive(Clone, Copy, PartialEq)]
enum Layout {
    /// Encoding 1: none.
    Links,
    /// Encoding 2: the trajectory.
    Trajectory,
    /// Encoding 3: the trajectory (or `-`) and the load at the tool.
    ToolLoad,
    /// Encoding 4: the trajectory and the tool load (each or `-`), the objects and the program.
    Scene,
}

fn read_payload(payload: &str, layout: Layout) -> Result<Shared, Bad> {
    let fields: Vec<&str> = payload.split(';').collect();
    let first_link = match layout {
        Layout::Links => part::LINKS,
        Layout::Trajectory => part::TRAJECTORY + 1,
        Layout::ToolLoad => part::TOOL_LOAD + 1,
        Layout::Scene => part::PROGRAM + 1,
    };
    if fields.len() <= first_link {
        return Err(Bad("the link holds no arm (too few fields)".into()));
    }
    if fields.len() - first_link > validate::MAX_LINKS {
        return Err(Bad(format!(
            "the link holds more than {} links",
            validate::MAX_LINKS
        )));
    }
    let name = unescape(fields[part::NAME], "name")?;
    let convention = match fields[part::CONVENTION] {
        "" => Convention::Standard,
        "m" => Convention::Modified,
        "g" => Convention::General,
        other => {
            return Err(Bad(format!(
                "convention: unknown value {}",
                crate::human::quoted(other)
            )))
        }
    };
    let gravity = if fields[part::GRAVITY].is_empty() {
        DEFAULT_GRAVITY
    } else {
        let g = number_list(fields[part::GRAVITY], 3, "gravity")?;
        [g[0], g[1], g[2]]
    };
    let base = transform(fields[part::BASE], "base")?;
    let tool = transform(fields[part::TOOL], "tool")?;
    let view = match fields[part::VIEW] {
        "" => None,
        v => {
            let (bg, grid) = v
                .split_once(',')
                .ok_or_else(|| Bad("view: expected two colours".into()))?;
            Some(ViewSettings {
                background: unescape(bg, "view")?,
                grid: unescape(grid, "view")?,
            })
        }
    };
    let trajectory = match (layout, fields[part::TRAJECTORY]) {
        (Layout::Links, _) => None,
        (Layout::ToolLoad | Layout::Scene, NO_TRAJECTORY) => None,
        (_, field) => Some(read_trajectory(field)?),
    };
    let payload = match layout {
        Layout::Scene if fields[part::TOOL_LOAD] == NO_TRAJECTORY => None,
        Layout::ToolLoad | Layout::Scene => Some(read_tool_load(fields[part::TOOL_LOAD])?),
        Layout::Links | Layout::Trajectory => None,
    };
    let (objects, program) = match layout {
        Layout::Scene => (
            match fields[part::OBJECTS] {
                "" => Vec::new(),
                f => f
                    .split(WAYPOINT_SEP)
                    .enumerate()
                    .map(|(i, r)| read_object(i, r))
                    .collect::<Result<Vec<_>, _>>()?,
            },
            match fields[part::PROGRAM] {
                "" => None,
                p => Some(unescape(p, "program")?),
            },
        ),
        _ => (Vec::new(), None),
    };
    let links = fields[first_link..]
        .iter()
        .enumerate()
        .map(|(i, r)| read_link(i, r))
        .collect::<Result<Vec<_>, _>>()?;
    let q = match fields[part::Q] {
        "" => None,
        f => Some(number_list(f, links.len(), "q")?),
    };
    let robot = Robot {
        name,
        convention,
        gravity,
        base,
        tool,
        links,
        view,
        trajectory,
        payload,
        objects,
        program,
        // Not carried: a link holds the arm, not how its links look (the app says so).
        visuals: Vec::new(),
    };
    Ok(Shared { robot, q })
}

/// Decodes a fragment made by [`encode`]. A tampered, truncated or oversized fragment gives a
/// clear error and nothing else.
///
/// ```
/// use linklab_kin::share;
/// let err = share::decode("1.not-a-design").unwrap_err();
/// assert_eq!(err.issues[0].path, "link");
/// assert!(err.to_string().contains("damaged"));
/// assert!(share::decode("7.abc").unwrap_err().to_string().contains("newer LinkLab"));
/// ```
pub fn decode(fragment: &str) -> Result<Shared, ValidationError> {
    let bad = |m: String| ValidationError::single("link", m);
    let fragment = fragment.trim();
    if fragment.len() > MAX_FRAGMENT_CHARS {
        return Err(bad(format!(
            "the link is {} characters long; the limit is {MAX_FRAGMENT_CHARS}",
            fragment.len()
        )));
    }
    let tagged = [
        (TAG, Layout::Links),
        (TAG_TRAJECTORY, Layout::Trajectory),
        (TAG_TOOL_LOAD, Layout::ToolLoad),
        (TAG_SCENE, Layout::Scene),
    ]
    .into_iter()
    .find_map(|(tag, layout)| Some((fragment.strip_prefix(tag)?, layout)));
    let (body, layout) = match tagged {
        Some(found) => found,
        None => {
            let tag = fragment.split('.').next().unwrap_or("");
            return Err(bad(
                if fragment.contains('.')
                    && !tag.is_empty()
                    && tag.chars().all(|c| c.is_ascii_digit())
                {
                    format!("this link was made by a newer LinkLab (encoding {tag}); this one reads encodings 1 to 4")
                } else {
                    "this is not a LinkLab design link (it has no format tag)".into()
                },
            ));
        }
    };
    let packed = URL_SAFE_NO_PAD.decode(body).map_err(|e| {
        bad(format!(
            "the link is damaged (not base64url: {e}); was it cut short when copied?"
        ))
    })?;
    let bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_PAYLOAD_BYTES)
        .map_err(|_| {
            bad("the link is damaged or truncated (its compressed data does not unpack)".into())
        })?;
    let payload = std::str::from_utf8(&bytes)
        .map_err(|_| bad("the link is damaged (its contents are not text)".into()))?;
    let shared =
        read_payload(payload, layout).map_err(|Bad(m)| bad(format!("the link is damaged: {m}")))?;
    validate::check(&shared.robot)?;
    if let Some(q) = &shared.q {
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(ValidationError::single(
                format!("q[{i}]"),
                "not a finite number",
            ));
        }
    }
    Ok(shared)
}
