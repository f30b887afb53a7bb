//! How a command fails.

/// Why a command failed: a message printed as `linklab: …`, or one printed as it is (a program
/// error, `line N, column C: …`).
pub enum Failure {
    Message(String),
    Bare(String),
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
