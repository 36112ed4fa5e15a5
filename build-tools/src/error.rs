//! Why a build-tools task failed: a program that did not run or did not succeed, a file of
//! the project's formats, a model description, or the task's own message. `main` prints it.

use vibratory_wrist::fmi::error::DescriptionError;
use vibratory_wrist::io::FileError;

#[derive(Debug, thiserror::Error)]
pub enum ToolError {
    #[error("cannot start {program}: {source}")]
    NotStarted {
        program: String,
        source: std::io::Error,
    },
    #[error("`{command}` failed ({status})")]
    Failed {
        command: String,
        status: std::process::ExitStatus,
    },
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Description(#[from] DescriptionError),
    /// The task's own finding, or a lower layer's message with the file it concerns.
    #[error("{0}")]
    Message(String),
}

impl From<String> for ToolError {
    fn from(message: String) -> Self {
        ToolError::Message(message)
    }
}

impl From<&str> for ToolError {
    fn from(message: &str) -> Self {
        ToolError::Message(message.to_string())
    }
}

impl ToolError {
    /// `program` run with `args` that exited with `status`.
    pub fn failed(program: &str, args: &[&str], status: std::process::ExitStatus) -> Self {
        ToolError::Failed {
            command: format!("{program} {}", args.join(" ")),
            status,
        }
    }
}

/// `Err` with the task's own `message`.
pub fn fail<T>(message: String) -> Result<T, ToolError> {
    Err(ToolError::Message(message))
}
