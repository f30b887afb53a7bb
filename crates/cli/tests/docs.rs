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

/// The row of docs/cli.md's operations table for `op`.
fn operation_row(page: &str, op: linklab_kin::api::Op) -> String {
    let start = format!("| `{}` |", op.name());
    page.lines()
        .find(|l| l.starts_with(&start))
        .unwrap_or_else(|| {
            panic!(
                "docs/cli.md's operations table lacks a row for {}",
                op.name()
            )
        })
        .to_string()
}

/// Every operation is in docs/cli.md's table with every field its request reads, and every
/// error path the code produces for a field names a field of that row.
#[test]
fn docs_cli_md_lists_every_operation_its_fields_and_the_error_paths_they_give() {
    use linklab_kin::api::{Api, Op};
    use serde_json::json;
    let page = std::fs::read_to_string(PAGE).expect("docs/cli.md exists");
    let mut robot = linklab_kin::presets::robot("puma560").unwrap();
    robot.trajectory = Some(linklab_kin::robot::TrajectorySpec {
        rate_hz: 10.0,
        waypoints: Vec::new(),
    });
    let mut api = Api::new(linklab_kin::Model::new(robot).unwrap());
    for op in Op::ALL {
        let row = operation_row(&page, op);
        let request_column = row.split(" | ").nth(1).unwrap_or_default();
        for field in op.fields() {
            assert!(
                request_column.contains(&format!("`{field}`")),
                "docs/cli.md's row for {} lacks its field {field}: {row}",
                op.name()
            );
        }
        if op.fields().is_empty() {
            assert!(request_column.contains("(none)"), "{row}");
        }
        // A field of the wrong type, and the nested fields of a simulation's objects.
        let mut requests: Vec<_> = op.fields().iter().map(|f| json!({ *f: "x" })).collect();
        if op == Op::Simulate {
            for (object, field) in [
                ("controller", "kind"),
                ("controller", "kp"),
                ("controller", "kd"),
                ("controller", "gravity_compensation"),
                ("payload", "mass"),
                ("payload", "com"),
                ("payload", "inertia"),
                ("payload", "model_error"),
            ] {
                requests.push(json!({ object: { field: "x" } }));
            }
        }
        for request in requests {
            let e = api
                .call(op, request.clone())
                .expect_err("a string is no field's value");
            for issue in &e.issues {
                for word in issue
                    .path
                    .split(['.', '[', ']'])
                    .filter(|w| !w.is_empty() && !w.chars().all(|c| c.is_ascii_digit()))
                {
                    assert!(
                        row.contains(&format!("`{word}`")),
                        "{} {request}: the error path {:?} names {word}, which docs/cli.md's row does not: {row}",
                        op.name(),
                        issue.path
                    );
                }
            }
        }
    }
}
