//! The source tree as a newcomer walks it: no module imports a sibling that imports it back
//! (each folder's files form a layering, read from the bottom up), no source file grows
//! past 800 lines without its reason written at its top, and errors are typed: no
//! `Result` carries a bare `String`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of each file of the crate rooted at `src` (`fmi::ssp` for
/// `src/fmi/ssp/mod.rs`; the crate root is the empty path), without `src/bin`.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files
        .into_iter()
        .filter_map(|file| {
            let relative = file.strip_prefix(src).unwrap().with_extension("");
            let mut path: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if path.first().is_some_and(|p| p == "bin") {
                return None;
            }
            if path.last().is_some_and(|l| l == "mod" || l == "lib") {
                path.pop();
            }
            Some((path, file))
        })
        .collect()
}

/// The module paths a file names through `crate::` and `super::` (comments left out),
/// each cut to the longest prefix that is a module of `known`.
fn imports(
    text: &str,
    module: &[String],
    known: &BTreeMap<Vec<String>, PathBuf>,
) -> BTreeSet<Vec<String>> {
    let parent = &module[..module.len().saturating_sub(1)];
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for (keyword, base) in [("crate::", &[][..]), ("super::", parent)] {
            for (at, _) in code.match_indices(keyword) {
                let before = code[..at].chars().last();
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                let rest = &code[at + keyword.len()..];
                let mut path: Vec<String> = base.to_vec();
                for segment in rest.split("::") {
                    let name: String = segment
                        .chars()
                        .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
                        .collect();
                    if name.is_empty() {
                        break;
                    }
                    path.push(name);
                }
                while !path.is_empty() && !known.contains_key(&path) {
                    path.pop();
                }
                if !path.is_empty() && path != module {
                    out.insert(path);
                }
            }
        }
    }
    out
}

/// Every circle among the sibling modules of one folder: a module that imports, directly
/// or through its siblings, a sibling that imports it back (an import of a sibling's
/// submodule counts as one of the sibling; a child naming its parent's items does not).
fn sibling_circles(src: &Path) -> Vec<Vec<String>> {
    let known = modules(src);
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (module, file) in &known {
        let text = std::fs::read_to_string(file).unwrap();
        for target in imports(&text, module, &known) {
            // The pair of siblings under the deepest common folder.
            let common = module
                .iter()
                .zip(&target)
                .take_while(|(a, b)| a == b)
                .count();
            if common < module.len() && common < target.len() {
                let from = module[..=common].to_vec();
                let to = target[..=common].to_vec();
                edges.entry(from).or_default().insert(to);
            }
        }
    }
    let mut circles = Vec::new();
    let mut state: BTreeMap<Vec<String>, u8> = BTreeMap::new();
    fn visit(
        node: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
        circles: &mut Vec<Vec<String>>,
    ) {
        state.insert(node.clone(), 1);
        stack.push(node.clone());
        for next in edges.get(node).into_iter().flatten() {
            match state.get(next) {
                Some(1) => {
                    let start = stack.iter().position(|n| n == next).unwrap();
                    circles.push(stack[start..].iter().map(|n| n.join("::")).collect());
                }
                None => visit(next, edges, state, stack, circles),
                _ => {}
            }
        }
        stack.pop();
        state.insert(node.clone(), 2);
    }
    for node in edges.keys() {
        if !state.contains_key(node) {
            visit(node, &edges, &mut state, &mut Vec::new(), &mut circles);
        }
    }
    circles
}

#[test]
fn no_module_imports_a_sibling_that_imports_it_back() {
    for crate_src in [root().join("src"), root().join("build-tools/src")] {
        let circles = sibling_circles(&crate_src);
        assert!(
            circles.is_empty(),
            "{}: import circles {circles:?}",
            crate_src.display()
        );
    }
}

#[test]
fn the_circle_check_sees_a_circle_through_a_submodule_and_not_a_child_naming_its_parent() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    let write = |path: &str, text: &str| {
        let file = src.join(path);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, text).unwrap();
    };
    write("lib.rs", "pub mod a;\npub mod b;\n");
    write(
        "a/mod.rs",
        "pub mod inner;\nuse crate::b::thing; // crate::a would be itself\n",
    );
    write("a/inner.rs", "use super::Parent;\n");
    write("b.rs", "pub fn thing() { crate::a::inner::f() }\n");
    assert_eq!(
        sibling_circles(src),
        [vec!["a".to_string(), "b".to_string()]]
    );
    write("b.rs", "pub fn thing() {}\n");
    assert!(sibling_circles(src).is_empty());
}

/// Most lines a source file may have without a `//! Long file:` line at its top saying why.
const MOST_LINES: usize = 800;

#[test]
fn no_source_file_is_over_800_lines_without_its_reason_at_the_top() {
    let mut files = Vec::new();
    for dir in ["src", "tests", "build-tools/src", "benches", "examples"] {
        rust_files(&root().join(dir), &mut files);
    }
    let long: Vec<String> = files
        .iter()
        .filter_map(|file| {
            let text = std::fs::read_to_string(file).unwrap();
            let lines = text.lines().count();
            let reason = text
                .lines()
                .take(10)
                .any(|l| l.starts_with("//! Long file:"));
            (lines > MOST_LINES && !reason).then(|| format!("{} ({lines})", file.display()))
        })
        .collect();
    assert!(long.is_empty(), "over {MOST_LINES} lines: {long:?}");
}

/// Whether `line` declares a `Result` whose error is a bare `String`.
fn string_error(line: &str) -> bool {
    line.match_indices("Result<").any(|(at, _)| {
        let rest = &line[at + "Result<".len()..];
        // The error type: after the last top-level comma of the generic arguments.
        let mut depth = 0;
        let mut last_comma = None;
        for (i, c) in rest.char_indices() {
            match c {
                '<' | '(' | '[' => depth += 1,
                '>' | ')' | ']' if depth == 0 => {
                    return last_comma.is_some_and(|k| rest[k + 1..i].trim() == "String");
                }
                '>' | ')' | ']' => depth -= 1,
                ',' if depth == 0 => last_comma = Some(i),
                _ => {}
            }
        }
        false
    })
}

#[test]
fn no_result_carries_a_bare_string_error() {
    assert!(string_error("fn f() -> Result<(), String> {"));
    assert!(string_error(
        "let r: Result<Vec<(String, f64)>, String> = x;"
    ));
    assert!(!string_error(
        "fn f() -> Result<Vec<(String, f64)>, FileError> {"
    ));
    assert!(!string_error("fn f() -> Result<String, ToolError> {"));
    let mut files = Vec::new();
    for dir in ["src", "tests", "build-tools/src", "benches", "examples"] {
        rust_files(&root().join(dir), &mut files);
    }
    let found: Vec<String> = files
        .iter()
        .filter(|f| !f.ends_with("tests/cli/structure.rs"))
        .flat_map(|file| {
            let text = std::fs::read_to_string(file).unwrap();
            text.lines()
                .enumerate()
                .filter(|(_, l)| string_error(l))
                .map(|(i, _)| format!("{}:{}", file.display(), i + 1))
                .collect::<Vec<_>>()
        })
        .collect();
    assert!(found.is_empty(), "String errors at {found:?}");
}
