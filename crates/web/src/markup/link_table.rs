//! The link table's rows and heading row.

use linklab_kin::robot::{Convention, JointType, Link, LinkField};

use crate::plot::escape;
use crate::state::Field;
use crate::units::Units;

/// The rows: inputs tagged with `data-link` (the link's index), `data-field` (`name`, `joint`
/// or the index in [`Field::ALL`]) and `data-path` (the design-file path errors name); values
/// and labels in `units`.
pub fn rows_html(links: &[Link], convention: Convention, units: Units) -> String {
    let mut out = String::new();
    for (i, l) in links.iter().enumerate() {
        let n = i + 1;
        let revolute = l.joint == JointType::Revolute;
        let chosen = |yes: bool| if yes { " selected" } else { "" };
        out.push_str(&format!(
            r#"<tr data-link="{i}"><th scope="row">{n}</th><td><input type="text" aria-label="Link {n} name" data-link="{i}" data-field="name" data-path="{path}" value="{name}"></td><td><select aria-label="Link {n} joint type" data-link="{i}" data-field="joint"><option value="revolute"{r}>revolute</option><option value="prismatic"{p}>prismatic</option></select></td>"#,
            path = LinkField::Name.path(i, &[]),
            name = escape(&l.name),
            r = chosen(revolute),
            p = chosen(!revolute),
        ));
        for k in Field::columns(convention) {
            let f = Field::ALL[k];
            let q = f.quantity(l.joint);
            out.push_str(&format!(
                r#"<td><input class="num" type="text" inputmode="decimal" aria-label="{name} {label}{unit}" data-link="{i}" data-field="{k}" data-path="{path}" value="{value}"{disabled}></td>"#,
                name = escape(&l.name),
                label = f.label(),
                unit = match units.symbol(q) {
                    "" => String::new(),
                    u => format!(" ({u})"),
                },
                path = f.path(i),
                value = units.show(q, f.get(l)),
                disabled = if f.applies(l.joint) { "" } else { " disabled" },
            ));
        }
        out.push_str("</tr>");
    }
    out
}

/// The heading row of a design of `convention`: each column with its unit in `units` (the
/// joint's own values in both joint types' units).
pub fn headings_html(convention: Convention, units: Units) -> String {
    let mut out = String::from(
        r#"<th scope="col">#</th><th scope="col">name</th><th scope="col">joint</th>"#,
    );
    for k in Field::columns(convention) {
        let f = Field::ALL[k];
        let (rev, pri) = (
            units.symbol(f.quantity(JointType::Revolute)),
            units.symbol(f.quantity(JointType::Prismatic)),
        );
        let unit = match (rev, pri) {
            ("", _) => String::new(),
            (r, p) if r == p => format!(" ({r})"),
            (r, p) => format!(" ({r} | {p})"),
        };
        out.push_str(&format!(
            r#"<th scope="col">{}<span class="unit">{unit}</span></th>"#,
            f.label()
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markup::testing::{around, MM_DEG, M_RAD};

    /// The tag (`<input …>`) in `html` that carries `data-path="{path}"`.
    fn tag_with_path<'a>(html: &'a str, path: &str) -> &'a str {
        around(html, &format!(r#"data-path="{path}""#), "<", ">")
    }

    #[test]
    fn one_row_per_link_with_an_input_per_column() {
        let r = linklab_kin::presets::robot("puma560").unwrap();
        let html = rows_html(&r.links, r.convention, MM_DEG);
        let columns = Field::columns(r.convention).count();
        assert_eq!(columns, 8);
        assert_eq!(html.matches("<tr data-link=").count(), r.links.len());
        assert_eq!(html.matches("</tr>").count(), r.links.len());
        // Per row: the name, the joint type and one input per column.
        for i in 0..r.links.len() {
            let controls = html
                .matches(&format!(r#"data-link="{i}" data-field=""#))
                .count();
            assert_eq!(controls, 2 + columns, "row {i}");
        }
        assert_eq!(
            html.matches("<input").count(),
            r.links.len() * (1 + columns)
        );
        let a = tag_with_path(&html, "links[2].a");
        assert!(a.contains(r#"aria-label="L3 a (mm)""#), "{a}");
        assert!(a.contains(r#"data-link="2" data-field="0""#), "{a}");
        let name = tag_with_path(&html, "links[2].name");
        assert!(name.contains(r#"aria-label="Link 3 name""#), "{name}");
        assert!(name.contains(r#"value="L3""#), "{name}");
        let home = tag_with_path(&html, "links[5].home");
        assert!(home.contains(r#"aria-label="L6 home (°)""#), "{home}");
    }

    #[test]
    fn values_are_shown_in_the_chosen_units() {
        let r = linklab_kin::presets::robot("puma560").unwrap();
        // Puma 560 link 2: a = 0.4318 m, home = π/4 rad.
        let mm = rows_html(&r.links, r.convention, MM_DEG);
        assert!(tag_with_path(&mm, "links[1].a").contains(r#"value="431.8""#));
        assert!(tag_with_path(&mm, "links[1].home").contains(r#"value="45""#));
        let m = rows_html(&r.links, r.convention, M_RAD);
        assert!(tag_with_path(&m, "links[1].a").contains(r#"value="0.4318""#));
        assert!(tag_with_path(&m, "links[1].a").contains(r#"aria-label="L2 a (m)""#));
        assert!(tag_with_path(&m, "links[1].home").contains(r#"value="0.785398""#));
        assert!(tag_with_path(&m, "links[1].home").contains(r#"aria-label="L2 home (rad)""#));
    }

    #[test]
    fn the_joint_variable_is_disabled_and_the_joint_type_selected() {
        let r = linklab_kin::presets::robot("stanford").unwrap();
        assert_eq!(r.links[2].joint, JointType::Prismatic);
        let html = rows_html(&r.links, r.convention, M_RAD);
        // Revolute: θ is the variable; prismatic: d is.
        assert!(tag_with_path(&html, "links[0].theta").contains(" disabled>"));
        assert!(!tag_with_path(&html, "links[0].d").contains("disabled"));
        assert!(tag_with_path(&html, "links[2].d").contains(" disabled>"));
        assert!(!tag_with_path(&html, "links[2].theta").contains("disabled"));
        let row = |i: usize| {
            let start = html.find(&format!(r#"<tr data-link="{i}">"#)).unwrap();
            &html[start..start + html[start..].find("</tr>").unwrap()]
        };
        assert!(row(2).contains(r#"<option value="prismatic" selected>"#));
        assert!(row(2).contains(r#"<option value="revolute">"#));
        assert!(row(0).contains(r#"<option value="revolute" selected>"#));
    }

    #[test]
    fn names_are_escaped() {
        let mut r = linklab_kin::presets::robot("puma560").unwrap();
        r.links[0].name = r#"<b>&"q'"#.into();
        let html = rows_html(&r.links, r.convention, M_RAD);
        assert!(!html.contains("<b>"));
        let escaped = "&lt;b&gt;&amp;&quot;q&#39;";
        assert!(tag_with_path(&html, "links[0].name").contains(&format!(r#"value="{escaped}""#)));
        assert!(tag_with_path(&html, "links[0].a")
            .contains(&format!(r#"aria-label="{escaped} a (m)""#)));
    }

    #[test]
    fn headings_name_each_column_with_its_units() {
        let dh = headings_html(Convention::Standard, MM_DEG);
        assert_eq!(dh.matches(r#"<th scope="col">"#).count(), 3 + 8);
        assert!(dh.contains(r#"<th scope="col">a<span class="unit"> (mm)</span></th>"#));
        assert!(dh.contains(r#"<th scope="col">α<span class="unit"> (°)</span></th>"#));
        // The joint's own values: in a revolute joint's unit and a prismatic one's.
        assert!(dh.contains(r#"<th scope="col">offset<span class="unit"> (° | mm)</span></th>"#));
        let general = headings_html(Convention::General, M_RAD);
        assert_eq!(general.matches(r#"<th scope="col">"#).count(), 3 + 13);
        assert!(general.contains(r#"<th scope="col">x<span class="unit"> (m)</span></th>"#));
        assert!(general.contains(r#"<th scope="col">yaw<span class="unit"> (rad)</span></th>"#));
        assert!(general.contains(r#"<th scope="col">axis x<span class="unit"></span></th>"#));
        assert!(!general.contains(r#"<th scope="col">a<span"#));
    }
}
