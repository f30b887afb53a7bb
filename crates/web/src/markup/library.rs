//! The saved designs' list.

use crate::plot::escape;
use crate::storage::Entry;

/// The saved designs as list items (text escaped): name, links and date (`local_date` of the
/// entry's last change, ms since the Unix epoch; or why the entry cannot be read), and "Open",
/// "Rename" and "Delete" tagged with `data-action` and `data-entry` (its index in `list`).
pub fn entries_html(list: &[Entry], local_date: impl Fn(f64) -> String) -> String {
    if list.is_empty() {
        return r#"<li class="empty">No saved designs yet.</li>"#.into();
    }
    let mut out = String::new();
    for (k, e) in list.iter().enumerate() {
        let name = escape(&e.name);
        let (status, off) = match &e.content {
            Ok(s) => (
                format!(
                    "{} links · {}",
                    s.robot.links.len(),
                    local_date(e.modified_ms)
                ),
                "",
            ),
            Err(msg) => (format!("corrupted, left untouched: {msg}"), " disabled"),
        };
        out.push_str(&format!(
            r#"<li{}><span class="entry-name">{name}</span><span class="entry-meta">{}</span><button data-action="open" data-entry="{k}" aria-label="Open {name}"{off}>Open</button><button data-action="rename" data-entry="{k}" aria-label="Rename {name}"{off}>Rename</button><button data-action="delete" data-entry="{k}" aria-label="Delete {name}">Delete</button></li>"#,
            if off.is_empty() { "" } else { r#" class="corrupted""# },
            escape(&status),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::storage::Stored;

    fn entry(name: &str, modified_ms: f64) -> Entry {
        let robot = linklab_kin::presets::robot("puma560").unwrap();
        Entry {
            id: format!("id-{modified_ms}"),
            name: name.into(),
            modified_ms,
            content: Ok(Stored {
                q: vec![0.0; robot.links.len()],
                robot,
            }),
        }
    }

    fn date(ms: f64) -> String {
        format!("day {ms}")
    }

    /// The `<li …>…</li>` items of `html`.
    fn list_items(html: &str) -> Vec<&str> {
        html.split_inclusive("</li>").collect()
    }

    #[test]
    fn each_entry_has_its_open_rename_and_delete_buttons() {
        let list = [entry("first", 2000.0), entry("second", 1000.0)];
        let html = entries_html(&list, date);
        let items = list_items(&html);
        assert_eq!(items.len(), 2);
        for (k, (item, name)) in items.iter().zip(["first", "second"]).enumerate() {
            for (action, label) in [("open", "Open"), ("rename", "Rename"), ("delete", "Delete")] {
                let button = format!(
                    r#"<button data-action="{action}" data-entry="{k}" aria-label="{label} {name}">{label}</button>"#
                );
                assert!(item.contains(&button), "{item} lacks {button}");
            }
            assert!(item.contains(&format!(r#"<span class="entry-name">{name}</span>"#)));
        }
        assert!(items[0].contains(r#"<span class="entry-meta">6 links · day 2000</span>"#));
        assert!(items[1].contains(r#"<span class="entry-meta">6 links · day 1000</span>"#));
    }

    #[test]
    fn a_corrupted_entry_can_only_be_deleted() {
        let list = [Entry {
            id: "x".into(),
            name: "broken".into(),
            modified_ms: 0.0,
            content: Err("not JSON".into()),
        }];
        let html = entries_html(&list, date);
        assert!(html.starts_with(r#"<li class="corrupted">"#));
        assert!(
            html.contains(r#"<span class="entry-meta">corrupted, left untouched: not JSON</span>"#)
        );
        assert!(html.contains(r#"aria-label="Open broken" disabled>Open</button>"#));
        assert!(html.contains(r#"aria-label="Rename broken" disabled>Rename</button>"#));
        assert!(html.contains(r#"aria-label="Delete broken">Delete</button>"#));
    }

    #[test]
    fn names_are_escaped_and_an_empty_list_says_so() {
        let html = entries_html(&[entry(r#"<i>&"'"#, 1.0)], date);
        assert!(!html.contains("<i>"));
        let escaped = "&lt;i&gt;&amp;&quot;&#39;";
        assert!(html.contains(&format!(r#"<span class="entry-name">{escaped}</span>"#)));
        assert!(html.contains(&format!(r#"aria-label="Delete {escaped}""#)));
        assert_eq!(
            entries_html(&[], date),
            r#"<li class="empty">No saved designs yet.</li>"#
        );
    }
}
