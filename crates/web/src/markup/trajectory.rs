//! The way-point table's rows.

use linklab_kin::human;
use linklab_kin::robot::{Goal, Interp, JointType, Link, Waypoint};
use linklab_kin::trajectory::plan::{PlannedTrajectory, WaypointReport, WaypointStatus};

use crate::plot::escape;
use crate::state::{xyz_rpy, POSE_CELLS};
use crate::units::{format_number, Quantity, Units};

/// A way-point's status in words; where it was not reached, with the remaining position and
/// rotation errors in `units`.
pub fn status_text(w: &WaypointReport, units: Units) -> String {
    match w.status {
        WaypointStatus::Converged | WaypointStatus::NearSingular => w.status.words().to_string(),
        _ => format!(
            "{} (position error {}, rotation error {})",
            w.status.words(),
            human::quantity(
                w.err_pos_m * units.factor(Quantity::Length),
                units.symbol(Quantity::Length)
            ),
            human::quantity(
                w.err_rot_rad * units.factor(Quantity::Angle),
                units.symbol(Quantity::Angle)
            ),
        ),
    }
}

/// The way-point rows: cells tagged with `data-wp` (the way-point's index), `data-field` (`t`,
/// `target`, `pose0`…`pose5`, `q0`…, `interp`) and `data-path` (the design-file path errors
/// name), times in s and the rest in `units`; each row's status from `plan`.
pub fn rows_html(
    waypoints: &[Waypoint],
    links: &[Link],
    units: Units,
    plan: Option<&PlannedTrajectory>,
) -> String {
    let mut out = String::new();
    for (i, w) in waypoints.iter().enumerate() {
        let n = i + 1;
        let path = |f: &str| format!("trajectory.waypoints[{i}].{f}");
        let cell = |label: String, field: String, path: String, value: String| {
            format!(
                r#"<input class="num" type="text" inputmode="decimal" aria-label="{label}" data-wp="{i}" data-field="{field}" data-path="{path}" value="{value}">"#
            )
        };
        let report = plan.and_then(|p| p.waypoints.get(i));
        let failed = report.is_some_and(|r| !r.status.reached());
        let status = report.map_or_else(|| "not computed".to_string(), |r| status_text(r, units));
        let is_joints = matches!(w.goal, Goal::Joints { .. });
        let chosen = |yes: bool| if yes { " selected" } else { "" };
        out.push_str(&format!(
            r#"<tr data-wp="{i}"{}><th scope="row">{n}</th><td>{}</td><td><select aria-label="Way-point {n} target" data-wp="{i}" data-field="target"><option value="pose"{}>pose</option><option value="joints"{}>joints</option></select></td><td class="values">"#,
            if failed { r#" class="failed""# } else { "" },
            cell(format!("Way-point {n} t (s)"), "t".into(), path("t"), format_number(w.t)),
            chosen(!is_joints),
            chosen(is_joints),
        ));
        match (xyz_rpy(&w.goal), &w.goal) {
            (Some((xyz, rpy)), _) => {
                for (k, name) in POSE_CELLS.iter().enumerate() {
                    let (q, v, field) = if k < 3 {
                        (Quantity::Length, xyz[k], format!("xyz[{k}]"))
                    } else {
                        (Quantity::Angle, rpy[k - 3], format!("rpy[{}]", k - 3))
                    };
                    out.push_str(&cell(
                        format!("Way-point {n} {name} ({})", units.symbol(q)),
                        format!("pose{k}"),
                        path(&field),
                        units.show(q, v),
                    ));
                }
            }
            (None, Goal::Joints { q }) => {
                for (j, v) in q.iter().enumerate() {
                    let quantity = if links.get(j).map(|l| l.joint) == Some(JointType::Prismatic) {
                        Quantity::Length
                    } else {
                        Quantity::Angle
                    };
                    out.push_str(&cell(
                        format!("Way-point {n} q{} ({})", j + 1, units.symbol(quantity)),
                        format!("q{j}"),
                        path(&format!("q[{j}]")),
                        units.show(quantity, *v),
                    ));
                }
            }
            (None, _) => {}
        }
        out.push_str(&format!(
            r#"</td><td><select aria-label="Interpolation" data-wp="{i}" data-field="interp">"#
        ));
        for v in Interp::ALL {
            out.push_str(&format!(
                r#"<option value="{}"{}>{}</option>"#,
                v.key(),
                chosen(v == w.interp),
                v.label()
            ));
        }
        out.push_str(&format!(
            r#"</select></td><td class="status" data-testid="waypoint-status-{n}">{}</td></tr>"#,
            escape(&status)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;
    use crate::markup::testing::MM_DEG;

    /// Way-point 1 by joint values (the Stanford arm's third joint slides 0.5 m), way-point 2 a
    /// tool pose.
    fn waypoints() -> Vec<Waypoint> {
        vec![
            Waypoint {
                t: 0.0,
                goal: Goal::Joints {
                    q: vec![0.0, FRAC_PI_2, 0.5, 0.0, 0.0, 0.0],
                },
                interp: Interp::JointQuintic,
            },
            Waypoint {
                t: 2.5,
                goal: Goal::Pose {
                    xyz: [0.5, 0.0, 0.3],
                    rpy: [0.0, FRAC_PI_2, 0.0],
                },
                interp: Interp::CartesianLine,
            },
        ]
    }

    fn report(status: WaypointStatus, err_pos_m: f64, err_rot_rad: f64) -> WaypointReport {
        WaypointReport {
            status,
            q: vec![0.0; 6],
            err_pos_m,
            err_rot_rad,
        }
    }

    /// The `<tr …>…</tr>` of way-point `i`.
    fn row(html: &str, i: usize) -> &str {
        let start = html.find(&format!(r#"<tr data-wp="{i}""#)).unwrap();
        &html[start..start + html[start..].find("</tr>").unwrap()]
    }

    #[test]
    fn each_waypoint_has_a_row_with_its_cells() {
        let links = linklab_kin::presets::robot("stanford").unwrap().links;
        let html = rows_html(&waypoints(), &links, MM_DEG, None);
        assert_eq!(html.matches("<tr data-wp=").count(), 2);
        let joints = row(&html, 0);
        assert!(joints.contains(r#"aria-label="Way-point 1 t (s)" data-wp="0" data-field="t" data-path="trajectory.waypoints[0].t" value="0">"#));
        assert!(joints.contains(r#"aria-label="Way-point 1 q2 (°)" data-wp="0" data-field="q1" data-path="trajectory.waypoints[0].q[1]" value="90">"#));
        assert!(joints.contains(r#"aria-label="Way-point 1 q3 (mm)" data-wp="0" data-field="q2" data-path="trajectory.waypoints[0].q[2]" value="500">"#));
        assert_eq!(joints.matches("data-field=\"q").count(), 6);
        assert!(joints.contains(
            r#"<option value="pose">pose</option><option value="joints" selected>joints</option>"#
        ));
        assert!(joints.contains(r#"<option value="joint_quintic" selected>joint quintic</option>"#));
        let pose = row(&html, 1);
        assert!(pose.contains(r#"value="2.5">"#));
        assert!(pose.contains(r#"aria-label="Way-point 2 x (mm)" data-wp="1" data-field="pose0" data-path="trajectory.waypoints[1].xyz[0]" value="500">"#));
        assert!(pose.contains(r#"aria-label="Way-point 2 pitch (°)" data-wp="1" data-field="pose4" data-path="trajectory.waypoints[1].rpy[1]" value="90">"#));
        assert_eq!(pose.matches("data-field=\"pose").count(), POSE_CELLS.len());
        assert!(pose.contains(r#"<option value="pose" selected>pose</option>"#));
        assert!(pose.contains(r#"<option value="cartesian_line" selected>Cartesian line</option>"#));
        assert!(!pose.contains(r#"<option value="joint_quintic" selected>"#));
    }

    #[test]
    fn rows_show_each_waypoints_status() {
        let links = linklab_kin::presets::robot("stanford").unwrap().links;
        let html = rows_html(&waypoints(), &links, MM_DEG, None);
        assert!(html.contains(r#"data-testid="waypoint-status-1">not computed</td>"#));
        assert!(html.contains(r#"data-testid="waypoint-status-2">not computed</td>"#));
        assert!(!html.contains("failed"));
        let plan = PlannedTrajectory {
            waypoints: vec![
                report(WaypointStatus::Converged, 0.0, 0.0),
                report(
                    WaypointStatus::Unreachable,
                    0.0125,
                    std::f64::consts::PI / 36.0,
                ),
            ],
            ..PlannedTrajectory::default()
        };
        let html = rows_html(&waypoints(), &links, MM_DEG, Some(&plan));
        assert!(row(&html, 0).starts_with(r#"<tr data-wp="0"><th"#));
        assert!(row(&html, 1).starts_with(r#"<tr data-wp="1" class="failed"><th"#));
        assert!(html.contains(r#"data-testid="waypoint-status-1">converged</td>"#));
        assert!(html.contains(r#"data-testid="waypoint-status-2">unreachable (position error 12.5 mm, rotation error 5°)</td>"#));
    }

    #[test]
    fn status_errors_are_in_the_chosen_units() {
        let missed = report(
            WaypointStatus::NoSolution,
            0.0125,
            std::f64::consts::PI / 36.0,
        );
        let si = Units {
            degrees: false,
            millimetres: false,
        };
        assert_eq!(
            status_text(&missed, si),
            "no solution found (position error 0.0125 m, rotation error 0.0873 rad)"
        );
        let near = report(WaypointStatus::NearSingular, 0.0125, 0.1);
        assert_eq!(status_text(&near, si), "near a singularity");
    }
}
