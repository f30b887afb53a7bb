//! Where a program goes wrong, and how programs name the trajectory's way-points.

use std::fmt;

/// Why a program cannot run: where (1-based line and column, in characters) and what was
/// expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgramError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl fmt::Display for ProgramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for ProgramError {}

/// The name of the trajectory panel's way-point `index` (0-based) in programs: `P1`, `P2`, …
pub fn waypoint_name(index: usize) -> String {
    format!("P{}", index + 1)
}
