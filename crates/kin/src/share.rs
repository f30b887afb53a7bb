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
//! Jm,G,B,Tc+,Tc−,color,radius[,Iyx,Izx,Izy]` with trailing empty fields dropped. Text fields are
//! percent-escaped; `~` is the empty string.

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use std::f64::consts::PI;

use crate::model::{
    default_qlim, Convention, JointType, Link, Robot, ViewSettings, DEFAULT_GRAVITY,
};
use crate::validate::{self, ValidationError};

/// Tag of the current encoding.
pub const TAG: &str = "1.";
/// Longest fragment accepted (characters): far above any real arm, small enough to be safe.
pub const MAX_FRAGMENT_CHARS: usize = 256 * 1024;
/// Largest decompressed payload accepted (bytes): bounds a deflate bomb.
pub const MAX_PAYLOAD_BYTES: usize = 2 << 20;

/// A shared design and the joint values it was shared at.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    pub robot: Robot,
    /// Joint values (rad or m); `None` means home.
    pub q: Option<Vec<f64>>,
}

/// Encodes a design (and joint values) as a URL-fragment-safe string.
pub fn encode(robot: &Robot, q: Option<&[f64]>) -> String {
    let mut fields: Vec<String> = Vec::with_capacity(7 + robot.links.len());
    fields.push(text(&robot.name));
    fields.push(if robot.convention == Convention::Modified {
        "m".into()
    } else {
        String::new()
    });
    fields.push(if robot.gravity == DEFAULT_GRAVITY {
        String::new()
    } else {
        numbers(&robot.gravity)
    });
    for t in [&robot.base, &robot.tool] {
        fields.push(
            t.as_ref()
                .map(|m| numbers(&m[..3].concat()))
                .unwrap_or_default(),
        );
    }
    fields.push(
        robot
            .view
            .as_ref()
            .map(|v| format!("{},{}", text(&v.background), text(&v.grid)))
            .unwrap_or_default(),
    );
    let home = robot.q_home();
    fields.push(
        q.filter(|q| q.len() == home.len() && !bits_equal(q, &home))
            .map(numbers)
            .unwrap_or_default(),
    );
    for (i, l) in robot.links.iter().enumerate() {
        fields.push(link_record(i, l));
    }
    let payload = fields.join(";");
    let packed = miniz_oxide::deflate::compress_to_vec(payload.as_bytes(), 10);
    format!("{TAG}{}", URL_SAFE_NO_PAD.encode(packed))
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
    let mut f = vec![
        if l.name == format!("L{}", i + 1) {
            String::new()
        } else {
            text(&l.name)
        },
        if l.joint == JointType::Prismatic {
            "p".into()
        } else {
            String::new()
        },
        zero(l.a),
        zero(l.alpha),
        zero(l.d),
        zero(l.theta),
        zero(l.offset),
        limit(l.qlim[0], lo),
        limit(l.qlim[1], hi),
        zero(l.home),
        zero(l.mass),
        zero(l.com[0]),
        zero(l.com[1]),
        zero(l.com[2]),
        zero(m[0][0]),
        zero(m[0][1]),
        zero(m[0][2]),
        zero(m[1][1]),
        zero(m[1][2]),
        zero(m[2][2]),
        zero(l.motor_inertia),
        limit(l.gear_ratio, 1.0),
        zero(l.viscous),
        zero(l.coulomb[0]),
        zero(l.coulomb[1]),
        l.color.as_deref().map(text).unwrap_or_default(),
        l.radius.map(number).unwrap_or_default(),
    ];
    let symmetric = [(1, 0, 0, 1), (2, 0, 0, 2), (2, 1, 1, 2)]
        .iter()
        .all(|&(r, c, rr, cc)| m[r][c].to_bits() == m[rr][cc].to_bits());
    if !symmetric {
        f.extend([number(m[1][0]), number(m[2][0]), number(m[2][1])]);
    }
    while f.last().is_some_and(String::is_empty) {
        f.pop();
    }
    f.join(",")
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

/// Percent-escapes the separators (and `%`, `~`); `~` alone is the empty string.
fn text(s: &str) -> String {
    if s.is_empty() {
        return "~".into();
    }
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '%' | ';' | ',' | '~' => out.push_str(&format!("%{:02X}", c as u32)),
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
    let bad = || Bad(format!("{place}: {tok:?} is not a number"));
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
    if f.len() > 30 {
        return Err(Bad(format!("{place}: too many fields")));
    }
    let get = |k: usize| f.get(k).copied().unwrap_or("");
    let num = |k: usize, default: f64| -> Result<f64, Bad> {
        match get(k) {
            "" => Ok(default),
            t => parse_number(t, &place),
        }
    };
    let joint = match get(1) {
        "" => JointType::Revolute,
        "p" => JointType::Prismatic,
        other => return Err(Bad(format!("{place}: unknown joint type {other:?}"))),
    };
    let name = match get(0) {
        "" => format!("L{}", i + 1),
        t => unescape(t, &place)?,
    };
    let [lo, hi] = default_qlim(joint);
    let mut l = Link::new(
        name,
        joint,
        num(2, 0.0)?,
        num(3, 0.0)?,
        num(4, 0.0)?,
        num(5, 0.0)?,
    );
    l.offset = num(6, 0.0)?;
    l.qlim = [num(7, lo)?, num(8, hi)?];
    l.home = num(9, 0.0)?;
    l.mass = num(10, 0.0)?;
    l.com = [num(11, 0.0)?, num(12, 0.0)?, num(13, 0.0)?];
    let (ixx, ixy, ixz, iyy, iyz, izz) = (
        num(14, 0.0)?,
        num(15, 0.0)?,
        num(16, 0.0)?,
        num(17, 0.0)?,
        num(18, 0.0)?,
        num(19, 0.0)?,
    );
    let (iyx, izx, izy) = if f.len() > 27 {
        (num(27, 0.0)?, num(28, 0.0)?, num(29, 0.0)?)
    } else {
        (ixy, ixz, iyz)
    };
    l.inertia = [[ixx, ixy, ixz], [iyx, iyy, iyz], [izx, izy, izz]];
    l.motor_inertia = num(20, 0.0)?;
    l.gear_ratio = num(21, 1.0)?;
    l.viscous = num(22, 0.0)?;
    l.coulomb = [num(23, 0.0)?, num(24, 0.0)?];
    l.color = match get(25) {
        "" => None,
        t => Some(unescape(t, &place)?),
    };
    l.radius = match get(26) {
        "" => None,
        t => Some(parse_number(t, &place)?),
    };
    Ok(l)
}

fn read_payload(payload: &str) -> Result<Shared, Bad> {
    let fields: Vec<&str> = payload.split(';').collect();
    if fields.len() < 8 {
        return Err(Bad("the link holds no arm (too few fields)".into()));
    }
    if fields.len() - 7 > validate::MAX_LINKS {
        return Err(Bad(format!(
            "the link holds more than {} links",
            validate::MAX_LINKS
        )));
    }
    let name = unescape(fields[0], "name")?;
    let convention = match fields[1] {
        "" => Convention::Standard,
        "m" => Convention::Modified,
        other => return Err(Bad(format!("convention: unknown value {other:?}"))),
    };
    let gravity = if fields[2].is_empty() {
        DEFAULT_GRAVITY
    } else {
        let g = number_list(fields[2], 3, "gravity")?;
        [g[0], g[1], g[2]]
    };
    let base = transform(fields[3], "base")?;
    let tool = transform(fields[4], "tool")?;
    let view = match fields[5] {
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
    let links = fields[7..]
        .iter()
        .enumerate()
        .map(|(i, r)| read_link(i, r))
        .collect::<Result<Vec<_>, _>>()?;
    let q = match fields[6] {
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
    };
    Ok(Shared { robot, q })
}

/// Decodes a fragment made by [`encode`]. A tampered, truncated or oversized fragment gives a
/// clear error and nothing else.
pub fn decode(fragment: &str) -> Result<Shared, ValidationError> {
    let bad = |m: String| ValidationError::single("link", m);
    let fragment = fragment.trim();
    if fragment.len() > MAX_FRAGMENT_CHARS {
        return Err(bad(format!(
            "the link is {} characters long; the limit is {MAX_FRAGMENT_CHARS}",
            fragment.len()
        )));
    }
    let Some(body) = fragment.strip_prefix(TAG) else {
        let tag = fragment.split('.').next().unwrap_or("");
        return Err(bad(
            if fragment.contains('.') && !tag.is_empty() && tag.chars().all(|c| c.is_ascii_digit())
            {
                format!("this link was made by a newer LinkLab (encoding {tag}); this one reads encoding 1")
            } else {
                "this is not a LinkLab design link (it has no format tag)".into()
            },
        ));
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
        read_payload(payload).map_err(|Bad(m)| bad(format!("the link is damaged: {m}")))?;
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
