//! The program text read into statements: comments dropped, keywords matched, numbers read with
//! their units into SI values, each joint value by its joint's kind.

use std::f64::consts::PI;

use super::error::ProgramError;
use crate::model::Model;

/// A program: its statements in order (blank and comment lines left out).
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    pub statements: Vec<Statement>,
}

/// One statement and where it is (1-based line).
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    pub line: usize,
    pub command: Command,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Move each joint on a rest-to-rest quintic, all arriving together.
    MoveJ(JointTarget),
    /// Move the tool on a straight line (orientation slerped).
    MoveL(LineTarget),
    /// Speed from here on, as a fraction (0–1] of the default speed.
    Speed(f64),
    /// Stay still this long (s).
    Wait(f64),
    /// MoveJ to the design's home configuration.
    Home,
    /// Attach the object the tool touches.
    Grip,
    /// Put the gripped object down where it is.
    Release,
}

/// Where a MoveJ goes.
#[derive(Clone, Debug, PartialEq)]
pub enum JointTarget {
    /// Joint values (rad or m), one per joint.
    Joints(Vec<f64>),
    Named(Name),
}

/// Where a MoveL goes.
#[derive(Clone, Debug, PartialEq)]
pub enum LineTarget {
    /// A tool position (world, m), the orientation kept from where the tool is.
    Position([f64; 3]),
    /// A tool position (world, m) and roll, pitch, yaw (rad, `R = Rz(yaw) Ry(pitch) Rx(roll)`).
    Pose([f64; 6]),
    Named(Name),
}

/// A way-point of the design's trajectory by name (`P1`, …), and the name's column.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub name: String,
    pub column: usize,
}

/// What a number stands for, which decides its units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Length,
    Angle,
    Time,
    Percent,
}

impl Kind {
    /// The unit's factor to SI, when `unit` is one of this kind's.
    fn factor(self, unit: &str) -> Option<f64> {
        match (self, unit) {
            (Kind::Length, "" | "m") => Some(1.0),
            (Kind::Length, "mm") => Some(1e-3),
            (Kind::Length, "cm") => Some(1e-2),
            (Kind::Angle, "" | "rad") => Some(1.0),
            (Kind::Angle, "deg") => Some(PI / 180.0),
            (Kind::Time, "" | "s") => Some(1.0),
            (Kind::Time, "ms") => Some(1e-3),
            (Kind::Percent, "" | "%") => Some(1.0),
            _ => None,
        }
    }

    fn words(self) -> &'static str {
        match self {
            Kind::Length => "a length (m, cm or mm)",
            Kind::Angle => "an angle (rad or deg)",
            Kind::Time => "a time (s or ms)",
            Kind::Percent => "a percentage (50 or 50%)",
        }
    }
}

/// A word of a line and its 1-based column (characters).
#[derive(Clone, Copy, Debug)]
struct Token<'a> {
    text: &'a str,
    column: usize,
}

/// The line's words before any `#`, each with its column.
fn tokens(line: &str) -> Vec<Token<'_>> {
    let code = line.split('#').next().unwrap_or("");
    let mut out = Vec::new();
    let mut start = None;
    let mut column = 0;
    for (byte, c) in code.char_indices() {
        column += 1;
        match (c.is_whitespace(), start) {
            (false, None) => start = Some((byte, column)),
            (true, Some((b, col))) => {
                out.push(Token {
                    text: &code[b..byte],
                    column: col,
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some((b, col)) = start {
        out.push(Token {
            text: &code[b..],
            column: col,
        });
    }
    out
}

/// The number at the start of `text` (sign, digits, fraction, exponent) and the unit after it.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let bytes = text.as_bytes();
    let mut i = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    let digits = |i: &mut usize| {
        let from = *i;
        while bytes.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - from
    };
    let mut mantissa = digits(&mut i);
    if bytes.get(i) == Some(&b'.') {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return None;
    }
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(bytes.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if digits(&mut j) > 0 {
            i = j;
        }
    }
    Some((text[..i].parse().ok()?, &text[i..]))
}

/// Reads one line's words.
struct LineReader<'a> {
    line: usize,
    tokens: Vec<Token<'a>>,
    /// Column just past the line's last word (where a missing value would go).
    end_column: usize,
}

impl<'a> LineReader<'a> {
    fn error(&self, column: usize, message: impl Into<String>) -> ProgramError {
        ProgramError {
            line: self.line,
            column,
            message: message.into(),
        }
    }

    /// The value of word `k` as a `kind` (SI), for `what`.
    fn value(&self, k: usize, kind: Kind, what: &str) -> Result<f64, ProgramError> {
        let Some(tok) = self.tokens.get(k) else {
            return Err(self.error(
                self.end_column,
                format!("expected {what}: {}", kind.words()),
            ));
        };
        let (number, unit) = split_number(tok.text).ok_or_else(|| {
            self.error(
                tok.column,
                format!("expected {what}, {}, found `{}`", kind.words(), tok.text),
            )
        })?;
        let factor = kind.factor(unit).ok_or_else(|| {
            self.error(
                tok.column,
                format!("`{unit}` is not a unit of {what}: give {}", kind.words()),
            )
        })?;
        let v = number * factor;
        if !v.is_finite() {
            return Err(self.error(tok.column, format!("{what} `{}` is too large", tok.text)));
        }
        Ok(v)
    }

    /// Fails unless the line has exactly `n` words after the keyword.
    fn expect_count(&self, n: usize, what: &str) -> Result<(), ProgramError> {
        let found = self.tokens.len() - 1;
        let values = if found == 1 { "value" } else { "values" };
        match self.tokens.get(n + 1) {
            Some(extra) => Err(self.error(
                extra.column,
                format!(
                    "expected {what}, found {found} {values} (`{}` is one too many)",
                    extra.text
                ),
            )),
            None if found < n => Err(self.error(
                self.end_column,
                format!("expected {what}, found {found} {values}"),
            )),
            None => Ok(()),
        }
    }

    /// A way-point name, when the only argument is one (it starts with a letter).
    fn name(&self) -> Result<Option<Name>, ProgramError> {
        let Some(tok) = self.tokens.get(1) else {
            return Ok(None);
        };
        if !tok
            .text
            .starts_with(|c: char| c.is_alphabetic() || c == '_')
        {
            return Ok(None);
        }
        self.expect_count(1, "one way-point name")?;
        Ok(Some(Name {
            name: tok.text.to_string(),
            column: tok.column,
        }))
    }

    fn move_j(&self, model: &Model) -> Result<JointTarget, ProgramError> {
        if let Some(name) = self.name()? {
            return Ok(JointTarget::Named(name));
        }
        let n = model.dof();
        let q = model
            .links()
            .iter()
            .enumerate()
            .map(|(j, l)| {
                let kind = if l.revolute {
                    Kind::Angle
                } else {
                    Kind::Length
                };
                self.value(1 + j, kind, &format!("joint {}'s value", j + 1))
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.expect_count(n, &format!("{n} joint values"))?;
        Ok(JointTarget::Joints(q))
    }

    fn move_l(&self) -> Result<LineTarget, ProgramError> {
        if let Some(name) = self.name()? {
            return Ok(LineTarget::Named(name));
        }
        let found = self.tokens.len() - 1;
        if found > 3 && found != 6 {
            return Err(self.error(
                self.tokens.get(7).map_or(self.end_column, |t| t.column),
                format!("expected x y z, or x y z roll pitch yaw, found {found} values"),
            ));
        }
        let mut v = [0.0; 6];
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            v[k] = self.value(1 + k, Kind::Length, axis)?;
        }
        if found == 3 {
            return Ok(LineTarget::Position([v[0], v[1], v[2]]));
        }
        for (k, angle) in ["roll", "pitch", "yaw"].iter().enumerate() {
            v[3 + k] = self.value(4 + k, Kind::Angle, angle)?;
        }
        Ok(LineTarget::Pose(v))
    }

    fn statement(&self, model: &Model) -> Result<Command, ProgramError> {
        let keyword = self.tokens[0];
        let none = |command: Command| {
            self.expect_count(0, &format!("nothing after {}", keyword.text))?;
            Ok(command)
        };
        match keyword.text.to_ascii_lowercase().as_str() {
            "movej" => self.move_j(model).map(Command::MoveJ),
            "movel" => self.move_l().map(Command::MoveL),
            "speed" => {
                let p = self.value(1, Kind::Percent, "the speed")?;
                self.expect_count(1, "one speed")?;
                if !(p > 0.0 && p <= 100.0) {
                    return Err(self.error(
                        self.tokens[1].column,
                        format!("the speed must be more than 0 and at most 100 (percent of the default speed), found {p}"),
                    ));
                }
                Ok(Command::Speed(p / 100.0))
            }
            "wait" => {
                let s = self.value(1, Kind::Time, "the time to wait")?;
                self.expect_count(1, "one time")?;
                if s < 0.0 {
                    return Err(self.error(
                        self.tokens[1].column,
                        format!("the time to wait must not be negative, found {s} s"),
                    ));
                }
                Ok(Command::Wait(s))
            }
            "home" => none(Command::Home),
            "grip" => none(Command::Grip),
            "release" => none(Command::Release),
            _ => Err(self.error(
                keyword.column,
                format!(
                    "expected a statement (MoveJ, MoveL, Speed, Wait, Home, Grip or Release) or a # comment, found `{}`",
                    keyword.text
                ),
            )),
        }
    }
}

/// Reads `text` for `model`: every statement, or the first error (line, column, what was
/// expected).
pub fn parse(text: &str, model: &Model) -> Result<Program, ProgramError> {
    let mut statements = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let tokens = tokens(line);
        if tokens.is_empty() {
            continue;
        }
        let code = line.split('#').next().unwrap_or("");
        let reader = LineReader {
            line: k + 1,
            end_column: code.trim_end().chars().count() + 1,
            tokens,
        };
        statements.push(Statement {
            line: k + 1,
            command: reader.statement(model)?,
        });
    }
    Ok(Program { statements })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    fn puma() -> Model {
        Model::new(presets::robot("puma560").unwrap()).unwrap()
    }

    fn error(text: &str) -> String {
        parse(text, &puma()).unwrap_err().to_string()
    }

    #[test]
    fn every_statement_reads_with_its_units() {
        let text = "# a comment\n\n  MoveJ 0 45deg 2.5 0 0.5rad -10deg  # trailing\nmovel 450mm -15cm 0.1\nMoveL 0.4 0 0.2 0 180deg 90deg\nMoveJ P2\nMoveL P1\nSpeed 50%\nspeed 25\nWait 500ms\nWait 2\nHome\nGrip\nRelease\n";
        let p = parse(text, &puma()).unwrap();
        let lines: Vec<usize> = p.statements.iter().map(|s| s.line).collect();
        assert_eq!(lines, [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]);
        let d = PI / 180.0;
        let commands: Vec<Command> = p.statements.into_iter().map(|s| s.command).collect();
        assert_eq!(
            commands[0],
            Command::MoveJ(JointTarget::Joints(vec![
                0.0,
                45.0 * d,
                2.5,
                0.0,
                0.5,
                -10.0 * d
            ]))
        );
        let Command::MoveL(LineTarget::Position(xyz)) = &commands[1] else {
            panic!("{:?}", commands[1])
        };
        assert!((xyz[0] - 0.45).abs() < 1e-15 && (xyz[1] + 0.15).abs() < 1e-15 && xyz[2] == 0.1);
        assert_eq!(
            commands[2],
            Command::MoveL(LineTarget::Pose([0.4, 0.0, 0.2, 0.0, PI, 90.0 * d]))
        );
        assert_eq!(
            commands[3],
            Command::MoveJ(JointTarget::Named(Name {
                name: "P2".into(),
                column: 7
            }))
        );
        assert!(
            matches!(&commands[4], Command::MoveL(LineTarget::Named(n)) if n.name == "P1" && n.column == 7)
        );
        assert_eq!(
            commands[5..],
            [
                Command::Speed(0.5),
                Command::Speed(0.25),
                Command::Wait(0.5),
                Command::Wait(2.0),
                Command::Home,
                Command::Grip,
                Command::Release
            ]
        );
    }

    #[test]
    fn a_prismatic_joint_takes_a_length() {
        let scara = Model::new(presets::robot("scara").unwrap()).unwrap();
        let kinds: Vec<bool> = scara.links().iter().map(|l| l.revolute).collect();
        let values: Vec<&str> = kinds
            .iter()
            .map(|&r| if r { "10deg" } else { "50mm" })
            .collect();
        let p = parse(&format!("MoveJ {}", values.join(" ")), &scara).unwrap();
        let Command::MoveJ(JointTarget::Joints(q)) = &p.statements[0].command else {
            panic!()
        };
        for (v, r) in q.iter().zip(&kinds) {
            let expected = if *r { 10.0 * PI / 180.0 } else { 0.05 };
            assert!((v - expected).abs() < 1e-15);
        }
        let j = kinds.iter().position(|r| !r).unwrap();
        let mut bad = values.clone();
        bad[j] = "10deg";
        let e = parse(&format!("MoveJ {}", bad.join(" ")), &scara).unwrap_err();
        assert!(
            e.message.contains(&format!(
                "not a unit of joint {}'s value: give a length",
                j + 1
            )),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_line_the_column_and_what_was_expected() {
        assert_eq!(
            error("Home\n  Mvoej 0 0 0 0 0 0"),
            "line 2, column 3: expected a statement (MoveJ, MoveL, Speed, Wait, Home, Grip or Release) or a # comment, found `Mvoej`"
        );
        assert_eq!(
            error("MoveJ 0 0 0 0 0"),
            "line 1, column 16: expected joint 6's value: an angle (rad or deg)"
        );
        assert_eq!(
            error("MoveJ 0 0 0 0 0 0 0"),
            "line 1, column 19: expected 6 joint values, found 7 values (`0` is one too many)"
        );
        assert_eq!(
            error("MoveJ 0 0 abc 0 0 0"),
            "line 1, column 11: expected joint 3's value, an angle (rad or deg), found `abc`"
        );
        assert_eq!(
            error("MoveJ 0 0 10mm 0 0 0"),
            "line 1, column 11: `mm` is not a unit of joint 3's value: give an angle (rad or deg)"
        );
        assert_eq!(
            error("MoveL 1 2"),
            "line 1, column 10: expected z: a length (m, cm or mm)"
        );
        assert_eq!(
            error("MoveL 1 2 3 4"),
            "line 1, column 14: expected x y z, or x y z roll pitch yaw, found 4 values"
        );
        assert_eq!(
            error("MoveL 1 2 3 0 0 5mm"),
            "line 1, column 17: `mm` is not a unit of yaw: give an angle (rad or deg)"
        );
        assert_eq!(
            error("Speed 150"),
            "line 1, column 7: the speed must be more than 0 and at most 100 (percent of the default speed), found 150"
        );
        assert_eq!(
            error("Speed 0%"),
            "line 1, column 7: the speed must be more than 0 and at most 100 (percent of the default speed), found 0"
        );
        assert_eq!(
            error("Wait -1"),
            "line 1, column 6: the time to wait must not be negative, found -1 s"
        );
        assert_eq!(
            error("Wait 2deg"),
            "line 1, column 6: `deg` is not a unit of the time to wait: give a time (s or ms)"
        );
        assert_eq!(
            error("Wait"),
            "line 1, column 5: expected the time to wait: a time (s or ms)"
        );
        assert_eq!(
            error("Grip now # comment"),
            "line 1, column 6: expected nothing after Grip, found 1 value (`now` is one too many)"
        );
        assert_eq!(
            error("MoveJ P1 P2"),
            "line 1, column 10: expected one way-point name, found 2 values (`P2` is one too many)"
        );
        assert_eq!(
            error("MoveJ 1e999 0 0 0 0 0"),
            "line 1, column 7: joint 1's value `1e999` is too large"
        );
    }

    #[test]
    fn numbers_split_from_their_units() {
        assert_eq!(split_number("250mm"), Some((250.0, "mm")));
        assert_eq!(split_number("-1.5e-3"), Some((-1.5e-3, "")));
        assert_eq!(split_number(".5deg"), Some((0.5, "deg")));
        assert_eq!(split_number("2e"), Some((2.0, "e")));
        assert_eq!(split_number("+3s"), Some((3.0, "s")));
        assert_eq!(split_number("deg"), None);
        assert_eq!(split_number("-"), None);
        assert_eq!(split_number("."), None);
    }
}
