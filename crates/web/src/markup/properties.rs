//! The link-properties panel's fields.

use linklab_kin::robot::{JointType, Link};

use crate::plot::escape;
use crate::state::Prop;
use crate::units::{Quantity, Units};

/// The joint value's quantity for link `l`: an angle (revolute) or a length (prismatic).
pub fn joint_quantity(l: &Link) -> Quantity {
    if l.joint == JointType::Revolute {
        Quantity::Angle
    } else {
        Quantity::Length
    }
}

/// The fields of link `i`: the joint value (`data-field="q"`, filled in place), each [`Prop`]
/// (its index in [`Prop::ALL`], with the design-file path errors name; lengths in `units`, the
/// rest in SI) and the colour.
pub fn fields_html(i: usize, l: &Link, units: Units) -> String {
    let name = escape(&l.name);
    let field = |label: &str, unit: &str, attrs: String| {
        format!(
            r#"<label class="prop"><span>{label} <span class="unit">{unit}</span></span><input type="text" inputmode="decimal" {attrs}></label>"#
        )
    };
    let mut out = String::from(r#"<div class="props">"#);
    out.push_str(&field(
        "joint value",
        units.symbol(joint_quantity(l)),
        format!(r#"aria-label="{name} joint value" data-field="q""#),
    ));
    for (k, p) in Prop::ALL.into_iter().enumerate() {
        let unit = if p.quantity() == Quantity::Plain {
            p.si_unit()
        } else {
            units.symbol(p.quantity())
        };
        let unset = p.unset(l);
        let value = match unset {
            Some(_) => String::new(),
            None => units.show(p.quantity(), p.get(l)),
        };
        let label = p.label();
        out.push_str(&field(
            &label,
            unit,
            format!(
                r#"aria-label="{name} {label}" data-field="{k}" data-path="{}" value="{value}" placeholder="{}""#,
                p.path(i),
                unset.unwrap_or("")
            ),
        ));
    }
    let palette = linklab_kin::scene::PALETTE;
    let color = l.color.as_deref().unwrap_or(palette[i % palette.len()]);
    out.push_str(&format!(
        r#"<label class="prop"><span>colour</span><input type="color" aria-label="{name} colour" data-field="color" value="{}"></label></div>"#,
        escape(color)
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::markup::testing::{around, MM_DEG};

    /// The `<label …>…</label>` of `html` holding the input labelled `aria_label`.
    fn field_with<'a>(html: &'a str, aria_label: &str) -> &'a str {
        around(
            html,
            &format!(r#"aria-label="{aria_label}""#),
            "<label",
            "</label>",
        )
    }

    #[test]
    fn every_property_has_a_field_with_its_path_and_unit() {
        let r = linklab_kin::presets::robot("puma560").unwrap();
        let html = fields_html(1, &r.links[1], MM_DEG);
        // The joint value, each property and the colour.
        assert_eq!(html.matches("<input").count(), 1 + Prop::ALL.len() + 1);
        for (k, p) in Prop::ALL.into_iter().enumerate() {
            let tag = format!(r#"data-field="{k}" data-path="{}""#, p.path(1));
            assert!(html.contains(&tag), "{tag}");
        }
        let q = field_with(&html, "L2 joint value");
        assert!(q.contains(r#"<span class="unit">°</span>"#), "{q}");
        assert!(q.contains(r#"data-field="q""#), "{q}");
        // Puma 560 link 2: mass 17.4 kg, centre of mass x −0.3638 m (in mm here).
        let mass = field_with(&html, "L2 mass");
        assert!(mass.contains(r#"<span class="unit">kg</span>"#), "{mass}");
        assert!(mass.contains(r#"value="17.4""#), "{mass}");
        let com = field_with(&html, "L2 COM x");
        assert!(com.contains(r#"<span class="unit">mm</span>"#), "{com}");
        assert!(
            com.contains(r#"data-path="links[1].com[0]" value="-363.8""#),
            "{com}"
        );
        assert!(html.contains(r##"data-field="color" value="#3d85c6""##));
    }

    #[test]
    fn unset_properties_are_empty_with_a_placeholder() {
        let mut r = linklab_kin::presets::robot("puma560").unwrap();
        r.links[0].radius = None;
        r.links[0].tau_max = None;
        let html = fields_html(0, &r.links[0], MM_DEG);
        assert!(field_with(&html, "L1 display radius").contains(r#"value="" placeholder="auto""#));
        assert!(
            field_with(&html, "L1 torque limit tau_max").contains(r#"value="" placeholder="none""#)
        );
        r.links[0].radius = Some(0.05);
        let html = fields_html(0, &r.links[0], MM_DEG);
        assert!(field_with(&html, "L1 display radius").contains(r#"value="50" placeholder="""#));
    }

    #[test]
    fn prismatic_joint_values_are_lengths_and_names_are_escaped() {
        let mut r = linklab_kin::presets::robot("stanford").unwrap();
        r.links[2].name = r#"<s>&"x""#.into();
        let html = fields_html(2, &r.links[2], MM_DEG);
        assert!(!html.contains("<s>"));
        let q = field_with(&html, "&lt;s&gt;&amp;&quot;x&quot; joint value");
        assert!(q.contains(r#"<span class="unit">mm</span>"#), "{q}");
    }
}
