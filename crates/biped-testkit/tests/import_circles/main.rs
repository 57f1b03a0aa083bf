//! No import circles inside a crate: between its files, nor between its module folders.
//!
//! Every `.rs` file under `crates/*/src` and `xtask/src` (but `src/generated/`, generated code)
//! is read as plain text (std only, no parser dependency): comments and string literals are
//! blanked, then every path that starts with `crate::` or `super::` (in a `use`, grouped trees
//! included, or inline in code) is resolved to the deepest module *file* that exists, which
//! gives an edge file → file. Edges between a module and its own ancestors or descendants are
//! not counted (`study/run.rs` → `study/mod.rs`, a `mod.rs` → its children). Two graphs per
//! crate are checked: between files, and between module folders (each file collapsed to the
//! folder it is in; a top-level `foo.rs` is its own node). A strongly connected component of
//! more than one node is a circle, and the test lists its edges, with the path that ties them.
//!
//! Resolution rules, kept simple on purpose:
//! - `lib.rs`/`main.rs` are the crate root; `foo.rs` and `foo/mod.rs` are module `foo`
//!   (`#[path]` is not used; the test fails if it ever is);
//! - inline `mod name { … }` blocks are followed, so `super::` in `mod tests` is the file's
//!   own module;
//! - outside a `use`, the last segment of a path is an item (a type, function, constant or
//!   macro), never a module, so it is not looked up (`crate::study::run(…)` is the function
//!   `run`, not the module file `study/run.rs`); in a `use` it may be a module and is looked up;
//! - the crate root's own re-exports are followed (`pub use error::LabError;` in `lib.rs` makes
//!   `crate::LabError` resolve to `error.rs`, not to the root, which is every module's
//!   ancestor); re-exports elsewhere are not.

mod checker_tests;
mod graph;
mod lex;
mod paths;

use graph::{Graph, circles, describe};
use lex::strip;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Circles tolerated for now: none. A circle may only be listed here with the issue that
/// removes it, and an entry that no longer matches a circle fails the test too, so that it is
/// taken out as soon as its circle is gone.
///
/// (crate, graph, the circle's nodes in sorted order)
const ALLOWED: &[(&str, Graph, &[&str])] = &[];

// ---------------------------------------------------------------------------------------------
// The workspace.
// ---------------------------------------------------------------------------------------------

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n == "generated") {
                continue;
            }
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// (crate folder name, its files as (path relative to the crate, source)).
fn workspace() -> Vec<(String, Vec<(String, String)>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    crates.sort();
    crates.push(root.join("xtask"));
    crates
        .into_iter()
        .map(|dir| {
            let mut paths = Vec::new();
            rs_files(&dir.join("src"), &mut paths);
            let files = paths
                .iter()
                .map(|p| {
                    let rel = p
                        .strip_prefix(&dir)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/");
                    (rel, std::fs::read_to_string(p).unwrap())
                })
                .collect();
            (
                dir.file_name().unwrap().to_string_lossy().into_owned(),
                files,
            )
        })
        .collect()
}

#[test]
fn no_import_circles() {
    let ws = workspace();
    assert!(
        ws.len() > 5,
        "found only {} crates: wrong workspace root?",
        ws.len()
    );
    let mut fresh = String::new();
    let mut seen: BTreeSet<(String, Graph, Vec<String>)> = BTreeSet::new();
    let mut all = String::new();
    for (krate, files) in &ws {
        assert!(
            files
                .iter()
                .any(|(r, _)| r == "src/lib.rs" || r == "src/main.rs"),
            "{krate}: no crate root"
        );
        for (rel, src) in files {
            let clean = strip(src);
            assert!(
                !clean.contains("#[path") && !clean.contains("#![path"),
                "{krate}/{rel}: a `#[path]` attribute; this test maps files to modules by their place \
                 and must be taught it"
            );
        }
        for c in circles(files) {
            let text = describe(krate, &c);
            all.push_str(&text);
            let key = (krate.clone(), c.graph, c.nodes.clone());
            let allowed = ALLOWED
                .iter()
                .any(|(k, g, n)| *k == key.0 && *g == key.1 && *n == key.2.as_slice());
            if !allowed {
                fresh.push_str(&text);
            }
            seen.insert(key);
        }
    }
    eprintln!("import circles found (allowed ones included):\n{all}");
    let stale: Vec<String> = ALLOWED
        .iter()
        .filter(|(k, g, n)| {
            !seen.contains(&(k.to_string(), *g, n.iter().map(|s| s.to_string()).collect()))
        })
        .map(|(k, g, n)| format!("  {k}, {}: {}", g.describe(), n.join(" <-> ")))
        .collect();
    let mut msg = String::new();
    if !fresh.is_empty() {
        msg += "import circles (a module reaches itself through `crate::`/`super::` paths); move what \
                ties them into a leaf module that both sides use:\n";
        msg += &fresh;
    }
    if !stale.is_empty() {
        msg += "ALLOWED lists circles that are gone (or changed); take them out of the list:\n";
        msg += &stale.join("\n");
    }
    assert!(msg.is_empty(), "{msg}");
}
