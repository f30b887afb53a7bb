//! The matrix viewer's readout.

use crate::readout::{condition_text, ellipsoid_text, Readout};
use crate::units::{format_number, Quantity, Units};

/// The matrices shown, by title, in the order of their data-copy index.
pub const TITLES: [&str; 4] = [
    "Selected link, relative to previous frame",
    "Selected link, relative to base",
    "End-effector pose",
    "Jacobian (world frame)",
];

/// Matrix `k` of [`TITLES`], as rows (SI: m and rad).
pub fn matrix(r: &Readout, k: usize) -> Vec<&[f64]> {
    match k {
        0 => r.t_prev_sel.iter().map(|row| &row[..]).collect(),
        1 => r.t_world_sel.iter().map(|row| &row[..]).collect(),
        2 => r.t_world_tool.iter().map(|row| &row[..]).collect(),
        _ => r.jacob0.iter().map(Vec::as_slice).collect(),
    }
}

/// The readout's markup: the tool pose in `units`, the singularity words, and each matrix of
/// [`TITLES`] (SI) with its "Copy" button tagged `data-copy` (all of its text is numbers and
/// fixed words).
pub fn readout_html(r: &Readout, units: Units) -> String {
    let p = r.position_m.map(|v| units.show(Quantity::Length, v));
    let rpy = r.rpy_rad.map(|v| units.show(Quantity::Angle, v));
    let mut out = format!(
        r#"<p class="pose" data-testid="ee-position">Tool position: x <span data-testid="ee-x">{}</span>, y <span data-testid="ee-y">{}</span>, z <span data-testid="ee-z">{}</span> {}</p><p class="pose">Roll, pitch, yaw: {} {}</p><p class="singularity{}" data-testid="singularity">{} Manipulability {}, condition number {}</p><p class="pose" data-testid="ellipsoid">Velocity ellipsoid semi-axes: {} m/s per unit joint speed</p>"#,
        p[0],
        p[1],
        p[2],
        units.symbol(Quantity::Length),
        rpy.join(", "),
        units.symbol(Quantity::Angle),
        if r.near_singular { " warning" } else { "" },
        r.singularity,
        format_number(r.manipulability),
        condition_text(r.condition_number),
        ellipsoid_text(&r.ellipsoid),
    );
    for (k, title) in TITLES.iter().enumerate() {
        out.push_str(&format!(
            r#"<figure class="matrix"><figcaption>{title}<button class="copy" aria-label="Copy {title}" data-copy="{k}">Copy</button></figcaption><table aria-label="{title}"><tbody>"#
        ));
        for row in matrix(r, k) {
            out.push_str("<tr>");
            for v in row {
                out.push_str(&format!("<td>{}</td>", format_number(*v)));
            }
            out.push_str("</tr>");
        }
        out.push_str("</tbody></table></figure>");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::testing::puma;

    /// The text of the element tagged `data-testid="{id}"`.
    fn text_of<'a>(html: &'a str, id: &str) -> &'a str {
        let at = html.find(&format!(r#"data-testid="{id}">"#)).unwrap();
        let start = at + html[at..].find('>').unwrap() + 1;
        &html[start..start + html[start..].find('<').unwrap()]
    }

    #[test]
    fn the_tool_position_is_shown_in_the_chosen_units() {
        let (r, _, _) = crate::readout::compute(&puma());
        let m = readout_html(&r, Units::default());
        let mm = readout_html(
            &r,
            Units {
                degrees: true,
                millimetres: true,
            },
        );
        for (k, id) in ["ee-x", "ee-y", "ee-z"].into_iter().enumerate() {
            assert_eq!(text_of(&m, id), format_number(r.position_m[k]), "{id}");
            assert_eq!(
                text_of(&mm, id),
                format_number(r.position_m[k] * 1000.0),
                "{id}"
            );
        }
        assert!(m.contains("</span> m</p>"));
        assert!(mm.contains("</span> mm</p>"));
        let rpy_deg = r
            .rpy_rad
            .map(|v| format_number(v * (180.0 / std::f64::consts::PI)))
            .join(", ");
        assert!(m.contains(&format!("Roll, pitch, yaw: {rpy_deg} °</p>")));
    }

    #[test]
    fn every_matrix_has_its_rows_and_a_copy_button() {
        let (r, _, _) = crate::readout::compute(&puma());
        let html = readout_html(&r, Units::default());
        assert_eq!(
            html.matches(r#"<figure class="matrix">"#).count(),
            TITLES.len()
        );
        for (k, title) in TITLES.iter().enumerate() {
            assert!(html.contains(&format!(
                r#"<button class="copy" aria-label="Copy {title}" data-copy="{k}">"#
            )));
        }
        // Three 4×4 transforms and the 6×n Jacobian.
        assert_eq!(html.matches("<tr>").count(), 3 * 4 + 6);
        assert_eq!(html.matches("<td>").count(), 3 * 16 + 6 * r.jacob0[0].len());
        assert_eq!(r.jacob0[0].len(), 6);
        assert_eq!(matrix(&r, 3).len(), 6);
        assert!(matrix(&r, 2).iter().all(|row| row.len() == 4));
    }

    #[test]
    fn a_near_singular_pose_is_marked() {
        let (mut r, _, _) = crate::readout::compute(&puma());
        r.near_singular = false;
        assert!(readout_html(&r, Units::default()).contains(r#"<p class="singularity" "#));
        r.near_singular = true;
        assert!(readout_html(&r, Units::default()).contains(r#"<p class="singularity warning" "#));
    }
}
