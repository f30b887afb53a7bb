//! The errors of the state actions are [`ValidationError`]s: every problem keeps its place in the
//! design (`links[2].alpha`), so the app can mark the cell that holds it.

use linklab_kin::ValidationError;

/// A problem with the link `link` as a whole (it does not exist, it cannot go).
pub(crate) fn no_link(link: usize) -> ValidationError {
    ValidationError::single(
        format!("links[{link}]"),
        format!("there is no link {}", link + 1),
    )
}

/// Whether `e` names the field at `path`, a part of it or the whole it belongs to: an issue at
/// `links[2].qlim` marks the cells `links[2].qlim[0]` and `links[2].qlim[1]`, one at
/// `links[2].inertia[0][1]` marks `links[2].inertia[0][1]` only, one at `links[2]` every cell of
/// link 3.
pub fn names_field(e: &ValidationError, path: &str) -> bool {
    let within = |inner: &str, outer: &str| {
        inner == outer
            || inner
                .strip_prefix(outer)
                .is_some_and(|rest| rest.starts_with('[') || rest.starts_with('.'))
    };
    e.issues
        .iter()
        .any(|i| !i.path.is_empty() && (within(path, &i.path) || within(&i.path, path)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_issue_marks_its_field_its_parts_and_its_whole_but_not_its_neighbours() {
        let e = ValidationError::single("links[2].qlim", "lower limit 1 is above upper limit 0");
        assert!(names_field(&e, "links[2].qlim[0]"));
        assert!(names_field(&e, "links[2].qlim[1]"));
        assert!(names_field(&e, "links[2]"));
        assert!(!names_field(&e, "links[2].qlimx"));
        assert!(!names_field(&e, "links[1].qlim[0]"));
        assert!(!names_field(&e, "links[20].qlim[0]"));
        assert!(names_field(&no_link(4), "links[4].a"));
        // A message without a place marks nothing.
        assert!(!names_field(
            &ValidationError::single("", "storage is full"),
            "links[0].a"
        ));
    }
}
