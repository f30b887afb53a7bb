//! How a command fails.

/// Why a command failed: a message printed as `linklab: …` (exit 1), one printed as it is (a
/// program error, `line N, column C: …`; exit 1), or a command line that does not read (the
/// message and the subcommand's usage; exit 2).
#[derive(Debug)]
pub enum Failure {
    Message(String),
    Bare(String),
    Usage {
        message: String,
        usage: &'static str,
    },
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Message(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::Message(message.into())
    }
}
