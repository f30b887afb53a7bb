//! A design written in another tool's format ([`crate::urdf::export`],
//! [`crate::toolbox::script`]), with what that format cannot carry named, so that nothing is
//! lost without a word: the command line prints the omissions on stderr, the app in its notice,
//! and the file itself in a comment.

use crate::human::{exact, quoted};
use crate::robot::{Link, Robot};

/// The text of an exported file and the sentences naming what it leaves out (none: exact).
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    pub text: String,
    pub omitted: Vec<String>,
}

/// `joint 2 "elbow"` (1-based, the link's name where it has one).
pub(crate) fn joint_label(i: usize, l: &Link) -> String {
    match l.name.trim() {
        "" => format!("joint {}", i + 1),
        name => format!("joint {} {}", i + 1, quoted(name)),
    }
}

/// The sentence for a payload merged into the last link, where the design has one.
pub(crate) fn payload_merged(robot: &Robot) -> Option<String> {
    robot.payload.as_ref().map(|p| {
        format!(
            "the payload ({} kg) is merged into the last link's mass and inertia: it is not a separate body",
            exact(p.mass)
        )
    })
}
