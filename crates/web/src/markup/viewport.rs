//! The 3D view's own markup: its toolbar, and the outlines and labels of its views when there
//! are several.

use linklab_render::camera::StandardView;
use linklab_render::{Layout, MAX_VIEWS};

/// The view toolbar: "Views", the standard view buttons (acting on the active view), the
/// background and grid colours, "Show frames", "Manipulability ellipsoid" and "Skeleton"
/// (events delegated by data-view and data-field).
pub const VIEW_TOOLS_HTML: &str = r#"<label>Views <select aria-label="Views" data-field="views"><option value="1" selected>1</option><option value="2">2 (iso + top)</option><option value="4">4 (iso, front, side, top)</option></select></label> <button data-view="fit">Fit arm</button> <button data-view="front">Front</button> <button data-view="side">Side</button> <button data-view="top">Top</button> <button data-view="iso">Iso</button> <label>Background <input type="color" aria-label="Background colour" data-field="background"></label> <label>Grid <input type="color" aria-label="Grid colour" data-field="grid"></label> <label><input type="checkbox" data-field="frames" checked> Show frames</label> <label><input type="checkbox" data-field="ellipsoid"> Manipulability ellipsoid</label> <label title="Draw the links as solids between the joint origins, not as the imported visuals"><input type="checkbox" data-field="skeleton"> Skeleton</label>"#;

/// What the outlines over the views show.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outlines {
    pub layout: Layout,
    /// The CSS class of their box: its grid ([`outline_class`]).
    pub class: &'static str,
    /// The view the last press or wheel was over.
    pub active: usize,
    /// Each view's standard view (its label), until it is orbited.
    pub looks: [Option<StandardView>; MAX_VIEWS],
}

/// The outlines' box class for `layout` on a canvas `w` × `h` (css px): two views side by side
/// on a wide canvas, one above the other on a tall one.
pub fn outline_class(layout: Layout, w: f32, h: f32) -> &'static str {
    match layout {
        Layout::One => "view-outlines",
        Layout::Two if w >= h => "view-outlines cols-2",
        Layout::Two => "view-outlines rows-2",
        Layout::Four => "view-outlines cols-2 rows-2",
    }
}

/// The outline of each view when there are several, the active one marked, each labelled with
/// its standard view; laid out by the grid of the box's class (the page's CSP allows no inline
/// styles).
pub fn outline_html(o: &Outlines) -> String {
    if o.layout == Layout::One {
        return String::new();
    }
    (0..o.layout.count())
        .map(|i| {
            let marked = if i == o.active { " active" } else { "" };
            let look = o.looks[i].map_or("", StandardView::key);
            format!(
                "<div class=\"view-outline{marked}\" data-testid=\"view-{}\"><span>{look}</span></div>",
                i + 1
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn several_views_are_outlined_the_active_one_marked_each_with_its_label() {
        let mut looks = [None; MAX_VIEWS];
        looks[0] = Some(StandardView::Iso);
        looks[1] = Some(StandardView::Top);
        let two = Outlines {
            layout: Layout::Two,
            class: outline_class(Layout::Two, 800.0, 400.0),
            active: 1,
            looks,
        };
        assert_eq!(two.class, "view-outlines cols-2");
        assert_eq!(
            outline_class(Layout::Two, 400.0, 800.0),
            "view-outlines rows-2"
        );
        let html = outline_html(&two);
        assert_eq!(html.matches("class=\"view-outline").count(), 2);
        assert!(html.contains(&format!(
            "<div class=\"view-outline\" data-testid=\"view-1\"><span>{}</span></div>",
            StandardView::Iso.key()
        )));
        assert!(html.contains("<div class=\"view-outline active\" data-testid=\"view-2\">"));
        // An orbited view has no label; one view has no outlines.
        let orbited = Outlines {
            looks: [None; MAX_VIEWS],
            ..two
        };
        assert!(outline_html(&orbited).contains("<span></span>"));
        let one = Outlines {
            layout: Layout::One,
            ..two
        };
        assert_eq!(outline_html(&one), "");
    }

    #[test]
    fn the_toolbar_names_every_control() {
        for name in ["Views", "Background colour", "Grid colour"] {
            assert!(
                VIEW_TOOLS_HTML.contains(&format!("aria-label=\"{name}\"")),
                "{name}"
            );
        }
        for field in [
            "views",
            "background",
            "grid",
            "frames",
            "ellipsoid",
            "skeleton",
        ] {
            assert!(
                VIEW_TOOLS_HTML.contains(&format!("data-field=\"{field}\"")),
                "{field}"
            );
        }
        for view in ["fit", "front", "side", "top", "iso"] {
            assert!(
                VIEW_TOOLS_HTML.contains(&format!("data-view=\"{view}\"")),
                "{view}"
            );
        }
    }
}
