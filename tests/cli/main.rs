//! The command and the repository as a user meets them: first-contact mistakes, rig and data files, the documentation, and the source tree's layering.
//! One test binary, a module per file.

#[path = "../common/mod.rs"]
mod common;
mod docs;
mod files;
mod first_contact;
mod structure;
