//! The documentation as a new user meets it: every file the repository's text refers to is in
//! the repository (no `formats.md`, `design.md` or paper path from outside it), every Markdown
//! link resolves, the licences Cargo.toml names are there, and the README stays a front door.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Folders that are not part of the repository: build output, the Python venvs, caches.
const SKIPPED_DIRS: [&str; 5] = ["target", "out", ".git", ".venv", "__pycache__"];

/// Text not checked: the friction-rig data set's own README (third party), and this file,
/// which spells out the bad references it must catch.
const NOT_CHECKED: [&str; 2] = ["tests/data/zillen-friction", "tests/cli/docs.rs"];

const TEXT_EXTENSIONS: [&str; 7] = ["rs", "md", "toml", "py", "txt", "sh", "html"];

/// Every text file of the repository (relative paths) into `texts`, and every path in it
/// (files and folders) into `all`, for resolving references.
fn walk(dir: &Path, root: &Path, texts: &mut Vec<PathBuf>, all: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        let path = entry.path();
        let relative = path.strip_prefix(root).unwrap().to_path_buf();
        let name = entry.file_name().to_string_lossy().to_string();
        if entry.file_type().unwrap().is_dir() {
            if !SKIPPED_DIRS.contains(&name.as_str()) {
                all.push(relative);
                walk(&path, root, texts, all);
            }
            continue;
        }
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let text = TEXT_EXTENSIONS.contains(&extension) || relative == Path::new(".ci/run");
        if text && !NOT_CHECKED.iter().any(|n| relative.starts_with(n)) {
            texts.push(relative.clone());
        }
        all.push(relative);
    }
}

/// The repository's text files and every path it holds.
fn repository() -> (Vec<PathBuf>, Vec<PathBuf>) {
    let root = root();
    let (mut texts, mut all) = (Vec::new(), Vec::new());
    walk(&root, &root, &mut texts, &mut all);
    texts.sort();
    (texts, all)
}

/// Candidate path references in `text`: words (split at white space, quotes, brackets and
/// punctuation that cannot be in our paths) that end in `.md` or start with one of the
/// repository's top-level folders. Words with pattern characters (`{1,3}`, `<seal>`, `*`)
/// are templates, not paths.
fn references(text: &str) -> Vec<(usize, String)> {
    const PREFIXES: [&str; 8] = [
        "src/",
        "tests/",
        "docs/",
        "examples/",
        "build-tools/",
        "benches/",
        "modelDescription/",
        ".ci/",
    ];
    let mut found = Vec::new();
    for (number, line) in text.lines().enumerate() {
        for word in
            line.split(|c: char| c.is_whitespace() || "`()[]\"',;:|=!?".contains(c) || c == '\\')
        {
            let word = word.trim_end_matches(['.', ',']);
            if word.is_empty() || word.contains(['{', '}', '<', '>', '*', '$', '…', '#', '%']) {
                continue;
            }
            // `self.md` in Python is an attribute, not a file.
            let is_markdown = word.ends_with(".md") && word.len() > 3 && !word.starts_with("self.");
            let is_repository_path = PREFIXES.iter().any(|p| word.starts_with(p));
            if is_markdown || is_repository_path || word.contains("shared/") {
                found.push((number + 1, word.to_string()));
            }
        }
    }
    found
}

/// Whether `reference`, found in `file`, names something in the repository: a path from the
/// root, a path relative to `file`'s folder, or (for a bare file name such as `formats.md`)
/// the name of exactly one file of the repository.
fn resolves(reference: &str, file: &Path, all: &[PathBuf]) -> bool {
    if reference.contains("shared/") {
        return false;
    }
    let reference = reference.trim_end_matches('/');
    let from_root = PathBuf::from(reference);
    let from_file = file.parent().unwrap_or(Path::new("")).join(reference);
    let normal = |p: &Path| -> PathBuf {
        let mut out = PathBuf::new();
        for part in p.components() {
            match part {
                std::path::Component::ParentDir => {
                    out.pop();
                }
                std::path::Component::CurDir => {}
                other => out.push(other),
            }
        }
        out
    };
    let (from_root, from_file) = (normal(&from_root), normal(&from_file));
    if all.iter().any(|p| *p == from_root || *p == from_file) {
        return true;
    }
    if !reference.contains('/') {
        let named = all
            .iter()
            .filter(|p| p.file_name().and_then(|n| n.to_str()) == Some(reference))
            .count();
        return named == 1;
    }
    false
}

#[test]
fn every_file_the_repository_refers_to_is_in_it() {
    let (texts, all) = repository();
    assert!(texts.len() > 50, "only {} text files found", texts.len());
    let root = root();
    let mut missing = Vec::new();
    for file in &texts {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        for (line, reference) in references(&text) {
            if !resolves(&reference, file, &all) {
                missing.push(format!("{}:{line}: {reference}", file.display()));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "references to files the repository does not hold:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_reference_check_catches_what_the_issue_saw() {
    let (_, all) = repository();
    let file = Path::new("README.md");
    for bad in [
        "design.md",
        "shared/paper",
        "../shared/formats.md",
        "docs/nothing.md",
    ] {
        let found = references(&format!("see `{bad}` there"));
        assert_eq!(found.len(), 1, "{bad} not seen as a reference: {found:?}");
        assert!(!resolves(&found[0].1, file, &all), "{bad} resolved");
    }
    for good in [
        "docs/formats.md",
        "formats.md",
        "src/io/data.rs",
        "tests/data/README.md",
    ] {
        assert!(resolves(good, file, &all), "{good} not found");
    }
    // Relative to the file: docs/fmu.md links `model.md`.
    assert!(resolves("model.md", Path::new("docs/fmu.md"), &all));
}

#[test]
fn licences_named_in_cargo_toml_are_present() {
    let root = root();
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    assert!(manifest.contains("license = \"MIT OR Apache-2.0\""));
    let mit = std::fs::read_to_string(root.join("LICENSE-MIT")).unwrap();
    assert!(mit.contains("Permission is hereby granted, free of charge"));
    let apache = std::fs::read_to_string(root.join("LICENSE-APACHE")).unwrap();
    assert!(apache.contains("Apache License") && apache.contains("Version 2.0, January 2004"));
}

#[test]
fn the_readme_is_a_front_door() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= 300, "README.md has {lines} lines");
    let quick_start = readme.find("## Quick start").expect("a quick start");
    let main_job = readme
        .find("cargo run --release -p build-tools -- all")
        .expect("the main job command");
    assert!(
        quick_start < main_job,
        "the quick start comes before the slow main job"
    );
    assert!(readme.contains("cargo install --path ."));
    assert!(readme.contains("cargo run --release -p build-tools -- test"));
    // The paper is cited by its title, never by a path outside the repository.
    assert!(readme.contains("Development of a Pneumatic\nVibratory Wrist for Robotic Assembly"));
}

#[test]
fn the_robot_arm_example_has_its_own_requirements() {
    let root = root();
    let requirements =
        std::fs::read_to_string(root.join("examples/robot_arm/requirements.txt")).unwrap();
    for package in ["fmpy", "pythonfmu", "numpy", "matplotlib"] {
        assert!(requirements.contains(package), "{package} missing");
    }
    let example = std::fs::read_to_string(root.join("examples/robot_arm/README.md")).unwrap();
    assert!(example.contains("-r examples/robot_arm/requirements.txt"));
}
