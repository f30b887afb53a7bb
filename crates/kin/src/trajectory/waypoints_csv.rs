//! Way-points as CSV, one row per way-point under a header that names every column with its
//! unit: `t_s`, a pose `x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad`, joint values `q1_rad…` (`_m` for
//! a prismatic joint), a matrix `T11…T34` (the top three rows; `T14_m`, `T24_m`, `T34_m` in m) and
//! `interp`. Each row fills one of the three groups and leaves the others empty. Numbers are
//! written in their shortest form that reads back as the same value, so export → import is exact.
//! Reading takes the columns by name in any order (a file with only the pose columns is fine) and
//! lists every bad cell with its row and column, or returns nothing.

use crate::robot::{Goal, Interp, JointType, Link, TrajectorySpec, Waypoint};
use crate::validate::{Issue, ValidationError};

const POSE: [&str; 6] = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"];

fn joint_columns(links: &[Link]) -> Vec<String> {
    links
        .iter()
        .enumerate()
        .map(|(j, l)| {
            let unit = if l.joint == JointType::Prismatic {
                "m"
            } else {
                "rad"
            };
            format!("q{}_{unit}", j + 1)
        })
        .collect()
}

fn matrix_columns() -> Vec<String> {
    (1..=3)
        .flat_map(|r| {
            (1..=4).map(move |c| {
                if c == 4 {
                    format!("T{r}{c}_m")
                } else {
                    format!("T{r}{c}")
                }
            })
        })
        .collect()
}

/// The way-points of `spec` for an arm with `links`, as CSV.
pub fn to_csv(spec: &TrajectorySpec, links: &[Link]) -> String {
    let joints = joint_columns(links);
    let mut header: Vec<String> = vec!["t_s".into()];
    header.extend(POSE.iter().map(|s| s.to_string()));
    header.extend(joints.iter().cloned());
    header.extend(matrix_columns());
    header.push("interp".into());
    let mut out = header.join(",");
    out.push('\n');
    let n = links.len();
    for w in &spec.waypoints {
        let mut row = vec![String::new(); header.len()];
        row[0] = format!("{}", w.t);
        match &w.goal {
            Goal::Pose { xyz, rpy } => {
                for (k, v) in xyz.iter().chain(rpy).enumerate() {
                    row[1 + k] = format!("{v}");
                }
            }
            Goal::Joints { q } => {
                for (k, v) in q.iter().enumerate().take(n) {
                    row[7 + k] = format!("{v}");
                }
            }
            Goal::Matrix { t } => {
                for (k, v) in t[..3].iter().flatten().enumerate() {
                    row[7 + n + k] = format!("{v}");
                }
            }
        }
        row[header.len() - 1] = w.interp.key().into();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Collects the problems of a CSV file, each at its row and column.
struct Cells<'a> {
    names: Vec<&'a str>,
    issues: Vec<Issue>,
}

impl Cells<'_> {
    fn bad(&mut self, path: String, message: String) {
        self.issues.push(Issue { path, message });
    }

    /// The finite number in column `c` of a row.
    fn number(&mut self, row: usize, cells: &[&str], c: usize) -> Option<f64> {
        let text = cells.get(c).copied().unwrap_or("");
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Some(v),
            _ => {
                let path = format!("row {row}, column {}", self.names[c]);
                self.bad(
                    path,
                    format!("{} is not a finite number", crate::human::quoted(text)),
                );
                None
            }
        }
    }

    /// Every column of a group (`cols`, named `names_of`), or None with each problem reported.
    fn group(
        &mut self,
        row: usize,
        cells: &[&str],
        cols: &[Option<usize>],
        names_of: &[String],
    ) -> Option<Vec<f64>> {
        let values: Vec<Option<f64>> = cols
            .iter()
            .zip(names_of)
            .map(|(c, name)| match c {
                Some(c) => self.number(row, cells, *c),
                None => {
                    self.bad(format!("row {row}"), format!("no {name} column"));
                    None
                }
            })
            .collect();
        values.into_iter().collect()
    }
}

/// Reads way-points for an arm with `links` from CSV made by [`to_csv`] (or by hand, with the
/// same column names). The sample rate is `rate_hz`. Every problem is reported with its place
/// (`row 3, column yaw_rad`), and then nothing is returned.
pub fn from_csv(
    text: &str,
    links: &[Link],
    rate_hz: f64,
) -> Result<TrajectorySpec, ValidationError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(ValidationError::single(
            "row 1",
            "the file is empty: a header row is needed",
        ));
    };
    let mut r = Cells {
        names: header.split(',').map(str::trim).collect(),
        issues: Vec::new(),
    };
    let joints = joint_columns(links);
    let matrix = matrix_columns();
    let pose: Vec<String> = POSE.iter().map(|s| s.to_string()).collect();
    let known = |c: &str| {
        c == "t_s" || c == "interp" || pose.iter().chain(&joints).chain(&matrix).any(|k| k == c)
    };
    for k in 0..r.names.len() {
        let c = r.names[k];
        if !known(c) {
            r.bad(
                format!("row 1, column {}", k + 1),
                format!(
                    "unknown column {} (columns: t_s, {}, q1…, T11…T34_m, interp)",
                    crate::human::quoted(c),
                    POSE.join(", ")
                ),
            );
        }
    }
    let col = |name: &str| r.names.iter().position(|c| *c == name);
    let Some(t_col) = col("t_s") else {
        r.bad(
            "row 1".into(),
            "no t_s column: every way-point needs its time".into(),
        );
        return Err(ValidationError { issues: r.issues });
    };
    let columns = |names: &[String]| names.iter().map(|c| col(c)).collect::<Vec<_>>();
    let (pose_cols, joint_cols, matrix_cols) = (columns(&pose), columns(&joints), columns(&matrix));
    let interp_col = col("interp");
    let mut waypoints = Vec::new();
    for (line_no, line) in lines {
        let row = line_no + 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let cell = |c: Option<usize>| c.and_then(|c| cells.get(c)).copied().unwrap_or("");
        let filled = |cols: &[Option<usize>]| cols.iter().any(|c| !cell(*c).is_empty());
        let t = r.number(row, &cells, t_col);
        let goal = match [
            filled(&pose_cols),
            filled(&joint_cols),
            filled(&matrix_cols),
        ] {
            [true, false, false] => r.group(row, &cells, &pose_cols, &pose).map(|v| Goal::Pose {
                xyz: [v[0], v[1], v[2]],
                rpy: [v[3], v[4], v[5]],
            }),
            [false, true, false] => r
                .group(row, &cells, &joint_cols, &joints)
                .map(|q| Goal::Joints { q }),
            [false, false, true] => r.group(row, &cells, &matrix_cols, &matrix).map(|v| {
                let mut t = [[0.0, 0.0, 0.0, 1.0]; 4];
                for k in 0..3 {
                    t[k].copy_from_slice(&v[4 * k..4 * k + 4]);
                }
                Goal::Matrix { t }
            }),
            _ => {
                r.bad(
                    format!("row {row}"),
                    "fill exactly one of the pose columns, the joint columns or the matrix columns"
                        .into(),
                );
                None
            }
        };
        let interp = match cell(interp_col) {
            "" => Some(Interp::default()),
            s => Interp::parse(s).or_else(|| {
                r.bad(
                    format!("row {row}, column interp"),
                    format!(
                        "{} is not one of {}",
                        crate::human::quoted(s),
                        Interp::ALL.map(Interp::key).join(", ")
                    ),
                );
                None
            }),
        };
        if let (Some(t), Some(goal), Some(interp)) = (t, goal, interp) {
            waypoints.push(Waypoint { t, goal, interp });
        }
    }
    if r.issues.is_empty() {
        Ok(TrajectorySpec { rate_hz, waypoints })
    } else {
        Err(ValidationError { issues: r.issues })
    }
}
