//! docs/cli.md holds `linklab --help` word for word, and every status key the operations can
//! answer with, so that the page cannot drift from the command. `LINKLAB_BLESS=1 cargo test -p
//! linklab-cli --test docs` writes the current help text into the page (between its markers)
//! instead of comparing.

use std::process::Command;

const PAGE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/cli.md");
const START: &str = "<!-- the output of `linklab --help`: -->\n```text\n";
const END: &str = "```\n";

#[test]
fn docs_cli_md_holds_the_help_text_word_for_word() {
    let out = Command::new(env!("CARGO_BIN_EXE_linklab"))
        .arg("--help")
        .output()
        .expect("linklab runs");
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).expect("the help is text");
    let page = std::fs::read_to_string(PAGE).expect("docs/cli.md exists");
    let from = page
        .find(START)
        .expect("docs/cli.md has the help block's marker")
        + START.len();
    let to = from + page[from..].find(END).expect("the help block ends");
    if std::env::var_os("LINKLAB_BLESS").is_some() {
        let blessed = format!("{}{help}{}", &page[..from], &page[to..]);
        std::fs::write(PAGE, blessed).expect("docs/cli.md is writable");
        return;
    }
    assert_eq!(
        &page[from..to],
        help,
        "docs/cli.md differs from `linklab --help`: run LINKLAB_BLESS=1 cargo test -p linklab-cli --test docs"
    );
}

/// Every status key the operations can answer with is listed in docs/cli.md, with its words.
#[test]
fn docs_cli_md_lists_every_status_key() {
    use linklab_kin::ik::IkStatus;
    use linklab_kin::trajectory::plan::WaypointStatus;
    let page = std::fs::read_to_string(PAGE).expect("docs/cli.md exists");
    for s in IkStatus::ALL {
        let row = format!("| `{}` | {} |", s.as_str(), s.message());
        assert!(
            page.contains(&row),
            "docs/cli.md lacks the IK status row {row}"
        );
    }
    for s in WaypointStatus::ALL {
        let row = format!("| `{}` | {} |", s.key(), s.words());
        assert!(
            page.contains(&row),
            "docs/cli.md lacks the way-point status row {row}"
        );
    }
}
