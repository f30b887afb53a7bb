//! The panels' HTML templates, as plain functions of the design and the display units (the
//! components set them as `inner_html` and delegate their events). Text a user typed is escaped
//! with [`crate::plot::escape`]; numbers are in the display units.

pub mod library;
pub mod link_table;
pub mod matrices;
pub mod objects;
pub mod properties;
pub mod time_plot;
pub mod trajectory;
pub mod viewport;

/// What the templates' tests share.
#[cfg(test)]
pub(crate) mod testing {
    use crate::units::Units;

    pub const MM_DEG: Units = Units {
        degrees: true,
        millimetres: true,
    };
    pub const M_RAD: Units = Units {
        degrees: false,
        millimetres: false,
    };

    /// The piece of `html` around its first `needle`: from the `open` before it to the end of
    /// the `close` after it (`"<"`, `">"` for the tag that holds an attribute).
    pub fn around<'a>(html: &'a str, needle: &str, open: &str, close: &str) -> &'a str {
        let at = html
            .find(needle)
            .unwrap_or_else(|| panic!("no {needle} in the markup"));
        let start = html[..at].rfind(open).expect("an opening before it");
        let end = at + html[at..].find(close).expect("a closing after it") + close.len();
        &html[start..end]
    }
}
