//! A time plot's SVG body and legend, in SVG user units (y down).

use std::fmt::Write;

use crate::plot::escape;

/// The plot's width.
pub const W: f64 = 360.0;
/// The plot's height.
pub const H: f64 = 150.0;
/// The left margin (tick labels).
pub const ML: f64 = 46.0;
/// The right margin.
pub const MR: f64 = 8.0;
/// The top margin.
pub const MT: f64 = 16.0;
/// The bottom margin (time axis).
pub const MB: f64 = 24.0;

/// A joint's entry in a plot's legend: a button that hides or shows its curve.
#[derive(Clone, PartialEq)]
pub struct LegendKey {
    pub name: String,
    pub color: &'static str,
    /// Whether its curve is drawn.
    pub shown: bool,
}

/// What a plot draws for one source, in SVG user units.
#[derive(Clone, PartialEq)]
pub struct PlotData {
    /// Each joint's polyline points (inside the plot area) and colour.
    pub lines: Vec<(String, &'static str)>,
    /// Tick positions (y or x) and labels.
    pub y_ticks: Vec<(f64, String)>,
    pub x_ticks: Vec<(f64, String)>,
    /// Shaded spans `(x, width)`.
    pub spans: Vec<(f64, f64)>,
    /// Each joint's legend entry.
    pub legend: Vec<LegendKey>,
    /// The values' unit, as the y axis is labelled.
    pub unit: String,
}

/// The SVG markup of a plot's grid, ticks, axes, shaded spans and lines (numbers and colours
/// only: nothing a user typed).
pub fn svg_body(d: &PlotData) -> String {
    let mut m = String::new();
    for (x, w) in &d.spans {
        let _ = write!(
            m,
            r##"<rect class="limit" x="{x:.1}" y="{MT}" width="{w:.1}" height="{}" fill="#e0525240"/>"##,
            H - MT - MB
        );
    }
    for (y, label) in &d.y_ticks {
        let _ = write!(
            m,
            r#"<line x1="{}" x2="{}" y1="{y:.1}" y2="{y:.1}" class="grid"/><text x="{}" y="{:.1}" text-anchor="end" class="tick">{label}</text>"#,
            ML - 3.0,
            W - MR,
            ML - 5.0,
            y + 3.0
        );
    }
    for (x, label) in &d.x_ticks {
        let _ = write!(
            m,
            r#"<line x1="{x:.1}" x2="{x:.1}" y1="{MT}" y2="{}" class="grid"/><text x="{x:.1}" y="{}" text-anchor="middle" class="tick">{label}</text>"#,
            H - MB + 3.0,
            H - MB + 13.0
        );
    }
    let _ = write!(
        m,
        r#"<line x1="{ML}" x2="{ML}" y1="{MT}" y2="{b}" class="axis"/><line x1="{ML}" x2="{r}" y1="{b}" y2="{b}" class="axis"/><text x="{r}" y="{}" text-anchor="end" class="label">t (s)</text><text x="4" y="10" class="label">{}</text>"#,
        H - 4.0,
        d.unit,
        b = H - MB,
        r = W - MR,
    );
    for (pts, color) in &d.lines {
        let _ = write!(
            m,
            r#"<polyline points="{pts}" fill="none" stroke="{color}" stroke-width="1.5" transform="translate({ML},{MT})"/>"#
        );
    }
    m
}

/// The legend: per joint a toggle button (`data-joint`, its index; `aria-pressed` while its
/// curve is drawn) holding a drawn swatch (the page's policy allows no inline styles) and the
/// joint's name.
pub fn legend_html(d: &PlotData) -> String {
    d.legend
        .iter()
        .enumerate()
        .map(|(j, key)| {
            format!(
                r#"<button type="button" class="key" data-joint="{j}" aria-pressed="{}" title="Show or hide this joint's curve"><svg class="swatch" viewBox="0 0 10 10" width="10" height="10" aria-hidden="true"><rect width="10" height="10" rx="2" fill="{}"/></svg>{}</button>"#,
                key.shown,
                key.color,
                escape(&key.name)
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> PlotData {
        PlotData {
            lines: vec![
                ("0.0,10.0 100.0,20.0".into(), "#ff0000"),
                ("0.0,30.0 100.0,40.0".into(), "#00ff00"),
            ],
            y_ticks: vec![(20.0, "-1".into()), (80.0, "1".into())],
            x_ticks: vec![
                (46.0, "0".into()),
                (100.3, "0.5".into()),
                (352.0, "1".into()),
            ],
            spans: vec![(60.0, 12.34)],
            legend: vec![
                LegendKey {
                    name: "L1".into(),
                    color: "#ff0000",
                    shown: true,
                },
                LegendKey {
                    name: r#"<b>&"2'"#.into(),
                    color: "#00ff00",
                    shown: false,
                },
            ],
            unit: "° | m".into(),
        }
    }

    #[test]
    fn the_legend_names_each_joint_with_its_colour() {
        let html = legend_html(&data());
        assert_eq!(
            html.matches(r#"<button type="button" class="key""#).count(),
            2
        );
        assert!(html.contains(r##"data-joint="0" aria-pressed="true""##));
        assert!(html.contains(r##"fill="#ff0000"/></svg>L1</button>"##));
        // A hidden curve's key is not pressed; a name a user typed is escaped.
        assert!(html.contains(r##"data-joint="1" aria-pressed="false""##));
        assert!(html.contains(r##"fill="#00ff00"/></svg>&lt;b&gt;&amp;&quot;2&#39;</button>"##));
        assert!(!html.contains("<b>"));
        let none = PlotData {
            legend: Vec::new(),
            ..data()
        };
        assert_eq!(legend_html(&none), "");
    }

    #[test]
    fn the_body_draws_each_line_tick_and_span() {
        let svg = svg_body(&data());
        assert_eq!(svg.matches("<polyline ").count(), 2);
        assert!(svg.contains(r##"<polyline points="0.0,10.0 100.0,20.0" fill="none" stroke="#ff0000" stroke-width="1.5" transform="translate(46,16)"/>"##));
        // Grid lines: one per tick; axes: two.
        assert_eq!(svg.matches(r#"class="grid"/>"#).count(), 2 + 3);
        assert_eq!(svg.matches(r#"class="axis"/>"#).count(), 2);
        assert!(svg.contains(r#"<line x1="43" x2="352" y1="80.0" y2="80.0" class="grid"/><text x="41" y="83.0" text-anchor="end" class="tick">1</text>"#));
        assert!(svg.contains(r#"<line x1="100.3" x2="100.3" y1="16" y2="129" class="grid"/><text x="100.3" y="139" text-anchor="middle" class="tick">0.5</text>"#));
        assert!(svg.contains(
            r##"<rect class="limit" x="60.0" y="16" width="12.3" height="110" fill="#e0525240"/>"##
        ));
        assert!(svg.contains(r#"<text x="4" y="10" class="label">° | m</text>"#));
        assert!(svg.contains(r#"class="label">t (s)</text>"#));
    }
}
