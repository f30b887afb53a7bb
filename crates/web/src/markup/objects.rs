//! The objects table's rows.

use linklab_kin::robot::SceneObject;

use crate::plot::escape;
use crate::state::ObjectField;
use crate::units::Units;

/// The rows of the objects table, each input named for assistive technology ("box 1 x (mm)") and
/// tagged with `data-object` (its index) and `data-field` (its field's index in
/// [`ObjectField::all`], or `name`, `color`).
pub fn rows_html(objects: &[SceneObject], units: Units) -> String {
    let mut out = String::new();
    for (i, o) in objects.iter().enumerate() {
        let name = escape(&o.name);
        out.push_str(&format!(
            r#"<tr><th scope="row"><input type="text" class="name" aria-label="Object {n} name" data-object="{i}" data-field="name" value="{name}"></th><td>{shape}</td><td class="values">"#,
            n = i + 1,
            shape = o.shape.key()
        ));
        for (k, f) in ObjectField::all(o.shape).into_iter().enumerate() {
            let q = f.quantity();
            let unit = match f {
                ObjectField::Mass => "kg",
                _ => units.symbol(q),
            };
            out.push_str(&format!(
                r#"<label>{label} <input class="num" type="text" inputmode="decimal" aria-label="{name} {label} ({unit})" data-object="{i}" data-field="{k}" value="{value}"></label> "#,
                label = f.label(o.shape),
                value = units.show(q, f.get(o)),
            ));
        }
        let color = o
            .color
            .as_deref()
            .unwrap_or(linklab_kin::scene::OBJECT_COLOR);
        out.push_str(&format!(
            r#"<input type="color" aria-label="{name} colour" data-object="{i}" data-field="color" value="{color}"></td><td data-testid="object-now-{i}" data-now="{i}"></td><td><button data-object="{i}" data-action="delete">Delete</button></td></tr>"#
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markup::testing::MM_DEG;
    use crate::state::new_object;

    #[test]
    fn each_object_has_its_fields_in_display_units_a_colour_and_a_delete_button() {
        let mut cylinder = new_object("cylinder", 2, [0.5, -0.25, 0.025]).unwrap();
        cylinder.name = "<can> & \"lid\"".into();
        let objects = [new_object("box", 1, [0.4, 0.0, 0.025]).unwrap(), cylinder];
        let html = rows_html(&objects, MM_DEG);
        assert_eq!(html.matches("<tr>").count(), 2);
        assert_eq!(html.matches(r#"data-action="delete""#).count(), 2);
        assert!(html
            .contains(r#"aria-label="box 1 x (mm)" data-object="0" data-field="0" value="400""#));
        assert!(html.contains(r#"aria-label="box 1 mass (kg)""#));
        // The cylinder's radius and height, its name escaped wherever it shows.
        assert!(html.contains("radius (mm)") && html.contains("height (mm)"));
        assert!(html.contains("&lt;can&gt; &amp; &quot;lid&quot; y (mm)"));
        assert!(!html.contains("<can>"));
        assert!(html.contains(r#"data-object="1" data-field="color""#));
        let m = rows_html(&objects[..1], Units::default());
        assert!(
            m.contains(r#"aria-label="box 1 z (m)" data-object="0" data-field="2" value="0.025""#)
        );
    }
}
