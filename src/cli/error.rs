//! Why a `wrist` command failed: a lower layer's typed error (a file, an output path, the
//! identification, the simulation leaving the model's domain) or the command's own message
//! about its options. `main` prints it after `error: `.

use crate::identify::wrist::pipeline::IdentifyError;
use crate::io::{FileError, OutputPathError};
use crate::solver::OutOfDomain;

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    OutputPath(#[from] OutputPathError),
    #[error(transparent)]
    Identify(#[from] IdentifyError),
    #[error(transparent)]
    OutOfDomain(#[from] OutOfDomain),
    #[error(transparent)]
    Fig6Point(#[from] crate::studies::fig6::PointError),
    /// The command's own finding about its options and their combination, or a lower
    /// layer's message with the option or file it concerns put in front.
    #[error("{0}")]
    Message(String),
}

impl From<String> for CliError {
    fn from(message: String) -> Self {
        CliError::Message(message)
    }
}

impl From<&str> for CliError {
    fn from(message: &str) -> Self {
        CliError::Message(message.to_string())
    }
}

/// `Err` with the command's own `message`.
pub fn fail<T>(message: String) -> Result<T, CliError> {
    Err(CliError::Message(message))
}
