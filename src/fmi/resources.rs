//! The FMU's `resources/` folder: where it is (FMI 2.0 gives a `file:` URI, FMI 3.0 a
//! path, either with or without a trailing separator) and the rig settings baked into it.
//!
//! `build-tools fmu --config RIG.toml` copies the rig settings to `resources/rig.toml` and
//! writes the same values as start values into the model description, so an instance
//! starts from them whether or not the importer sets the start values itself.

use std::path::{Path, PathBuf};

use crate::io::{rig, FileError};
use crate::simulation::Configuration;

/// File name of the baked rig settings inside `resources/`.
pub const RIG_FILE: &str = "rig.toml";

/// The folder an FMI 2.0 `fmuResourceLocation` URI names (`file:///dir`, `file:/dir`,
/// `file://localhost/dir`, percent-encoded), or `None` for an absent or non-file URI.
pub fn folder_of_uri(uri: &str) -> Option<PathBuf> {
    let url = url::Url::parse(uri).ok()?;
    if url.scheme() != "file" {
        return None;
    }
    url.to_file_path().ok()
}

/// The configuration an instance starts from: the rig settings in `folder/rig.toml` when
/// the FMU has them, the defaults otherwise. An unreadable or invalid file is an error
/// naming the file and key.
pub fn base_configuration(folder: Option<&Path>) -> Result<Configuration, FileError> {
    let Some(folder) = folder else {
        return Ok(Configuration::default());
    };
    let file = folder.join(RIG_FILE);
    if !file.is_file() {
        return Ok(Configuration::default());
    }
    rig::load(&file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_with_and_without_trailing_slash_name_the_same_folder() {
        let a = folder_of_uri("file:///tmp/fmu/resources").unwrap();
        let b = folder_of_uri("file:///tmp/fmu/resources/").unwrap();
        assert_eq!(a.join(RIG_FILE), b.join(RIG_FILE));
        assert_eq!(
            folder_of_uri("file:/tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(folder_of_uri("http://example.org/x"), None);
    }
}
