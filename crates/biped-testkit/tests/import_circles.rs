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

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Circles tolerated for now: none. A circle may only be listed here with the issue that
/// removes it, and an entry that no longer matches a circle fails the test too, so that it is
/// taken out as soon as its circle is gone.
///
/// (crate, graph, the circle's nodes in sorted order)
const ALLOWED: &[(&str, Graph, &[&str])] = &[];

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Graph {
    Files,
    Folders,
}

impl Graph {
    fn describe(self) -> &'static str {
        match self {
            Graph::Files => "between files",
            Graph::Folders => "between module folders",
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Lexing: blank comments and literals, then cut into tokens.
// ---------------------------------------------------------------------------------------------

/// `src` with comments, string, byte-string, raw-string and char literals replaced by spaces
/// (newlines kept, so that line numbers still hold). Lifetimes are kept.
fn strip(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let at = |k: usize| c.get(k).copied().unwrap_or('\0');
        // Line comment (`//`, `//!`, `///`).
        if at(i) == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                blank(&mut out, c[i]);
                i += 1;
            }
            continue;
        }
        // Block comment, nested.
        if at(i) == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            continue;
        }
        let word_start = i == 0 || !ident(c[i - 1]);
        // Raw strings: r"…", r#"…"#, br"…", cr#"…"#.
        if word_start {
            let mut j = i;
            if matches!(at(j), 'b' | 'c') && at(j + 1) == 'r' {
                j += 1;
            }
            if at(j) == 'r' && matches!(at(j + 1), '"' | '#') {
                let mut k = j + 1;
                let mut hashes = 0;
                while at(k) == '#' {
                    hashes += 1;
                    k += 1;
                }
                if at(k) == '"' {
                    k += 1;
                    loop {
                        if k >= c.len() {
                            break;
                        }
                        if c[k] == '"' && (1..=hashes).all(|h| at(k + h) == '#') {
                            k += 1 + hashes;
                            break;
                        }
                        k += 1;
                    }
                    for &ch in &c[i..k.min(c.len())] {
                        blank(&mut out, ch);
                    }
                    i = k;
                    continue;
                }
                // `r#ident`: a raw identifier; keep the identifier.
            }
        }
        // Strings: "…", b"…", c"…".
        let prefixed = word_start && matches!(at(i), 'b' | 'c') && at(i + 1) == '"';
        if at(i) == '"' || prefixed {
            let mut k = if prefixed { i + 2 } else { i + 1 };
            while k < c.len() && c[k] != '"' {
                k += if c[k] == '\\' { 2 } else { 1 };
            }
            let end = (k + 1).min(c.len());
            for &ch in &c[i..end] {
                blank(&mut out, ch);
            }
            i = end;
            continue;
        }
        // Char literals ('a', '\n', '\'', b'x'); a lifetime ('a) is left as it is.
        let byte_char = word_start && at(i) == 'b' && at(i + 1) == '\'';
        let q = if byte_char { i + 1 } else { i };
        if at(q) == '\'' && (byte_char || i == 0 || !ident(c[i - 1])) {
            let end = if at(q + 1) == '\\' {
                let mut k = q + 3;
                while k < c.len() && c[k] != '\'' {
                    k += 1;
                }
                Some(k + 1)
            } else if at(q + 2) == '\'' {
                Some(q + 3)
            } else {
                None
            };
            if let Some(end) = end {
                let end = end.min(c.len());
                for &ch in &c[i..end] {
                    blank(&mut out, ch);
                }
                i = end;
                continue;
            }
        }
        out.push(c[i]);
        i += 1;
    }
    out
}

#[derive(Clone, Debug)]
struct Tok {
    text: String,
    line: usize,
}

/// Identifiers (a raw `r#x` as `x`), `::`, and every other character as its own token.
fn tokens(clean: &str) -> Vec<Tok> {
    let c: Vec<char> = clean.chars().collect();
    let mut toks = Vec::new();
    let mut line = 1;
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch.is_alphanumeric() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let mut text: String = c[start..i].iter().collect();
            if text == "r"
                && i + 1 < c.len()
                && c[i] == '#'
                && (c[i + 1].is_alphabetic() || c[i + 1] == '_')
            {
                let s = i + 1;
                i = s;
                while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                text = c[s..i].iter().collect();
            }
            toks.push(Tok { text, line });
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            toks.push(Tok {
                text: "::".into(),
                line,
            });
            i += 2;
        } else {
            toks.push(Tok {
                text: ch.to_string(),
                line,
            });
            i += 1;
        }
    }
    toks
}

fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|ch| ch.is_alphabetic() || ch == '_')
}

// ---------------------------------------------------------------------------------------------
// Paths: every `crate::…` / `super::…`, made absolute.
// ---------------------------------------------------------------------------------------------

/// One path that starts with `crate::` or `super::`.
#[derive(Clone, Debug, PartialEq)]
struct Ref {
    /// Absolute module path it names (for a path outside a `use`, without its last segment).
    target: Vec<String>,
    /// The path as written, a group expanded (`crate::a::{b, c}` gives `crate::a::b`, …).
    text: String,
    line: usize,
}

/// One use tree (or plain path) from `toks[i]`: its leaf paths, and where it ends.
fn parse_tree(toks: &[Tok], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let text = |k: usize| toks.get(k).map_or("", |t| t.text.as_str());
    let mut segs: Vec<String> = Vec::new();
    loop {
        let t = text(i);
        if t == "{" {
            i += 1;
            let mut out = Vec::new();
            while i < toks.len() && text(i) != "}" {
                let (sub, j) = parse_tree(toks, i);
                for s in sub {
                    out.push(segs.iter().cloned().chain(s).collect());
                }
                i = if j == i { i + 1 } else { j };
                if text(i) == "," {
                    i += 1;
                }
            }
            return (out, i + 1);
        }
        if t == "*" {
            return (vec![segs], i + 1);
        }
        if !is_ident(t) {
            return (if segs.is_empty() { vec![] } else { vec![segs] }, i);
        }
        segs.push(t.to_string());
        i += 1;
        if text(i) == "::" && text(i + 1) != "<" {
            i += 1;
            continue;
        }
        if text(i) == "as" {
            i += 2;
        }
        return (vec![segs], i);
    }
}

/// Every `crate::`/`super::` path of `src`, a file of module `module`.
fn extract(src: &str, module: &[String]) -> Vec<Ref> {
    let toks = tokens(&strip(src));
    let text = |k: usize| toks.get(k).map_or("", |t| t.text.as_str());
    let mut refs = Vec::new();
    let mut depth = 0usize;
    // Inline modules open in this file: (name, brace depth inside it).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut in_use = false;
    let mut i = 0;
    while i < toks.len() {
        let t = text(i);
        match t {
            "{" => {
                depth += 1;
                if i >= 2 && text(i - 2) == "mod" && is_ident(text(i - 1)) {
                    inline.push((text(i - 1).to_string(), depth));
                }
            }
            "}" => {
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
            }
            "use" => in_use = true,
            ";" => in_use = false,
            _ => {}
        }
        let starts = (t == "crate" || t == "super")
            && text(i + 1) == "::"
            && (i == 0 || text(i - 1) != "::");
        if !starts {
            i += 1;
            continue;
        }
        let line = toks[i].line;
        let (leaves, end) = parse_tree(&toks, i);
        let scope: Vec<String> = module
            .iter()
            .cloned()
            .chain(inline.iter().map(|(n, _)| n.clone()))
            .collect();
        for segs in leaves {
            let written = segs.join("::");
            let mut named: &[String] = &segs;
            if !in_use {
                named = &named[..named.len() - 1];
            }
            if let Some(target) = absolute(named, &scope) {
                refs.push(Ref {
                    target,
                    text: written,
                    line,
                });
            }
        }
        // The tree's braces were consumed with it: they are balanced, so `depth` holds.
        i = end.max(i + 1);
    }
    refs
}

/// `segs` (starting with `crate` or `super`), seen from module `scope`, as an absolute path.
fn absolute(segs: &[String], scope: &[String]) -> Option<Vec<String>> {
    let mut abs: Vec<String> = match segs.first().map(String::as_str) {
        Some("crate") => Vec::new(),
        Some("super") => {
            let mut p = scope.to_vec();
            p.pop()?;
            p
        }
        _ => return None,
    };
    for s in &segs[1..] {
        match s.as_str() {
            "super" => {
                abs.pop()?;
            }
            "self" => {}
            _ => abs.push(s.clone()),
        }
    }
    Some(abs)
}

// ---------------------------------------------------------------------------------------------
// Files, modules and graphs of one crate.
// ---------------------------------------------------------------------------------------------

/// Module path of a file, from its path relative to the crate (`src/a/b.rs` → `[a, b]`).
fn module_of(rel: &str) -> Vec<String> {
    let parts: Vec<&str> = rel.trim_start_matches("src/").split('/').collect();
    let (dirs, file) = parts.split_at(parts.len() - 1);
    let mut m: Vec<String> = dirs.iter().map(|s| s.to_string()).collect();
    match file[0] {
        "mod.rs" => {}
        "lib.rs" | "main.rs" if dirs.is_empty() => {}
        f => m.push(f.trim_end_matches(".rs").to_string()),
    }
    m
}

/// The folder node of a file: the module folder it is in (`src/study/`), or for a top-level
/// file the file itself (`src/adult.rs`, `src/lib.rs`), with that node's module path.
fn folder_of(rel: &str) -> (String, Vec<String>) {
    let m = module_of(rel);
    let parts: Vec<&str> = rel.split('/').collect();
    if parts.len() <= 2 {
        (rel.to_string(), m)
    } else {
        let dir = parts[..parts.len() - 1].join("/") + "/";
        let depth = parts.len() - 2;
        (dir, m[..depth].to_vec())
    }
}

fn related(a: &[String], b: &[String]) -> bool {
    a.starts_with(b) || b.starts_with(a)
}

/// Why `from` depends on `to`: (file, line, file it names, the path).
type Why = (String, usize, String, String);

#[derive(Default)]
struct Edges {
    edges: BTreeMap<(String, String), Vec<Why>>,
}

impl Edges {
    fn add(&mut self, from: &str, to: &str, why: Why) {
        self.edges
            .entry((from.to_string(), to.to_string()))
            .or_default()
            .push(why);
    }
}

/// A circle: its graph, its nodes (sorted) and the edges between them.
struct Circle {
    graph: Graph,
    nodes: Vec<String>,
    edges: Vec<((String, String), Vec<Why>)>,
}

/// The crate root's re-exports: each name `pub use` brings to the root, with the module path
/// it comes from (`pub use error::{LabError, Other};` gives `LabError → [error]`), for the
/// names whose path starts at one of the crate's modules.
fn root_reexports(root: &str) -> BTreeMap<String, Vec<String>> {
    let clean = strip(root);
    let mut out = BTreeMap::new();
    for stmt in clean.split(';') {
        let stmt: String = stmt.split_whitespace().collect::<Vec<_>>().join(" ");
        let Some(tree) = stmt
            .strip_prefix("pub use ")
            .or_else(|| stmt.rsplit_once(" pub use ").map(|(_, t)| t))
        else {
            continue;
        };
        let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
        let tree = tree.strip_prefix("crate::").unwrap_or(&tree);
        let (prefix, items): (&str, Vec<&str>) = match tree.split_once("::{") {
            Some((p, rest)) => (p, rest.trim_end_matches('}').split(',').collect()),
            None => ("", vec![tree]),
        };
        for item in items
            .into_iter()
            .filter(|i| !i.is_empty() && !i.contains('{'))
        {
            let (path, alias) = match item.split_once("as") {
                Some((p, a)) if !a.is_empty() && !p.ends_with(':') => (p, Some(a)),
                _ => (item, None),
            };
            let mut segs: Vec<String> = prefix
                .split("::")
                .chain(path.split("::"))
                .filter(|x| !x.is_empty())
                .map(str::to_string)
                .collect();
            let Some(last) = segs.pop() else { continue };
            if segs.is_empty() || last == "self" || last == "*" {
                continue;
            }
            out.insert(alias.unwrap_or(&last).to_string(), segs);
        }
    }
    out
}

/// The two graphs of one crate (between files, between folders), from its files (path
/// relative to the crate, source).
fn graphs(files: &[(String, String)]) -> (Edges, Edges) {
    let modules: BTreeMap<Vec<String>, &str> = files
        .iter()
        .map(|(rel, _)| (module_of(rel), rel.as_str()))
        .collect();
    let reexports = files
        .iter()
        .find(|(rel, _)| module_of(rel).is_empty())
        .map(|(_, src)| root_reexports(src))
        .unwrap_or_default();
    let mut by_file = Edges::default();
    let mut by_folder = Edges::default();
    for (rel, src) in files {
        let from_mod = module_of(rel);
        for r in extract(src, &from_mod) {
            // A root re-export stands for the module it comes from.
            let target = match r.target.first().and_then(|n| reexports.get(n)) {
                Some(origin) if !modules.contains_key(&r.target[..1]) => {
                    origin.iter().chain(&r.target[1..]).cloned().collect()
                }
                _ => r.target.clone(),
            };
            let k = (0..=target.len())
                .rev()
                .find(|&k| modules.contains_key(&target[..k]));
            let Some(k) = k else { continue };
            let to = modules[&target[..k]];
            let to_mod = module_of(to);
            let why = (rel.clone(), r.line, to.to_string(), r.text.clone());
            if !related(&from_mod, &to_mod) {
                by_file.add(rel, to, why.clone());
            }
            let ((fa, ma), (fb, mb)) = (folder_of(rel), folder_of(to));
            if !related(&ma, &mb) {
                by_folder.add(&fa, &fb, why);
            }
        }
    }
    (by_file, by_folder)
}

/// The circles of one crate.
fn circles(files: &[(String, String)]) -> Vec<Circle> {
    let (by_file, by_folder) = graphs(files);
    let mut out = Vec::new();
    for (graph, edges) in [(Graph::Files, by_file), (Graph::Folders, by_folder)] {
        for nodes in strongly_connected(&edges) {
            let set: BTreeSet<&String> = nodes.iter().collect();
            let inner = edges
                .edges
                .iter()
                .filter(|((a, b), _)| set.contains(a) && set.contains(b))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            out.push(Circle {
                graph,
                nodes,
                edges: inner,
            });
        }
    }
    out
}

/// Strongly connected components of more than one node (Tarjan), each sorted.
fn strongly_connected(edges: &Edges) -> Vec<Vec<String>> {
    let mut adj: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (a, b) in edges.edges.keys() {
        adj.entry(a).or_default().push(b);
        adj.entry(b).or_default();
    }
    struct State<'a> {
        adj: &'a BTreeMap<&'a str, Vec<&'a str>>,
        next: usize,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        s.index.insert(v, s.next);
        s.low.insert(v, s.next);
        s.next += 1;
        s.stack.push(v);
        s.on_stack.insert(v);
        let adj = s.adj;
        for &w in &adj[v] {
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on_stack.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        adj: &adj,
        next: 0,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for &v in adj.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out.sort();
    s.out
}

fn describe(krate: &str, c: &Circle) -> String {
    let mut m = format!(
        "{krate}, {}: {}\n",
        c.graph.describe(),
        c.nodes.join(" <-> ")
    );
    for ((a, b), whys) in &c.edges {
        if c.graph == Graph::Folders {
            let _ = writeln!(m, "    {a} -> {b}:");
        }
        for (file, line, to, path) in whys {
            let _ = writeln!(m, "      {file}:{line} -> {to}: {path}");
        }
    }
    m
}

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

// ---------------------------------------------------------------------------------------------
// The checker itself.
// ---------------------------------------------------------------------------------------------

fn m(path: &str) -> Vec<String> {
    if path.is_empty() {
        Vec::new()
    } else {
        path.split("::").map(String::from).collect()
    }
}

fn targets(src: &str, module: &str) -> Vec<(String, String)> {
    extract(src, &m(module))
        .into_iter()
        .map(|r| (r.target.join("::"), r.text))
        .collect()
}

fn owned(files: &[(&str, &str)]) -> Vec<(String, String)> {
    files
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

#[test]
fn grouped_use_trees_expand_to_every_leaf() {
    let src = "use crate::a::{b, c::{d, e as f}, self, g::*};\nuse std::x;\n";
    let t = targets(src, "x");
    let want = [
        ("a::b", "crate::a::b"),
        ("a::c::d", "crate::a::c::d"),
        ("a::c::e", "crate::a::c::e"),
        ("a", "crate::a::self"),
        ("a::g", "crate::a::g"),
    ];
    assert_eq!(t, want.map(|(a, b)| (a.to_string(), b.to_string())));
    // A group with no prefix, and a `pub use`.
    let t = targets("pub use {crate::p::Q, super::r};", "a::b");
    assert_eq!(
        t,
        [
            ("p::Q".into(), "crate::p::Q".into()),
            ("a::r".into(), "super::r".into())
        ]
    );
}

#[test]
fn super_paths_follow_inline_modules() {
    // In module a::b: `super::c::f()` names module a::c (the call's last segment is an item).
    let src = "fn g() { super::c::f(); crate::store::signals::check(|| 1)?; }\n\
               #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::d::E;\n}\n\
               fn h() -> super::super::z::T { todo!() }";
    let t = targets(src, "a::b");
    let got: Vec<&str> = t.iter().map(|(a, _)| a.as_str()).collect();
    assert_eq!(got, ["a::c", "store::signals", "a::b", "a::d::E", "z"]);
    assert_eq!(extract(src, &m("a::b"))[1].line, 1);
    assert_eq!(extract(src, &m("a::b"))[3].line, 5);
    // Turbofish and `impl … for`: the item's module.
    let t = targets(
        "impl crate::store::Kind for X {} fn f() { crate::a::B::<u8>::new(); }",
        "",
    );
    assert_eq!(t[0].0, "store");
    assert_eq!(t[1].0, "a");
}

#[test]
fn comments_and_strings_are_ignored() {
    let src = r####"
//! See [`crate::doc::Link`].
/// Uses `crate::three::X`.
// use crate::two::Y;
/* crate::block::Z /* nested crate::n */ crate::after_nested */
fn f<'a>(x: &'a str) -> char {
    let s = "crate::string::S \" crate::escaped";
    let r = r#"crate::raw::R " still raw"#;
    let b = b"crate::bytes";
    let q = '"'; let e = '\''; let l = 'l';
    crate::real::f(s); q
}
"####;
    let t = targets(src, "");
    assert_eq!(t, [("real".to_string(), "crate::real::f".to_string())]);
    assert_eq!(extract(src, &[])[0].line, 11);
    // Modules that only look alike (`my_crate::`, `pub(crate)`, `pub(super)`) are not paths.
    assert!(
        targets(
            "pub(crate) fn f() { my_crate::x::y(); } pub(super) struct S;",
            "a"
        )
        .is_empty()
    );
}

#[test]
fn files_map_to_modules_and_resolve_to_the_deepest_file() {
    assert_eq!(module_of("src/lib.rs"), m(""));
    assert_eq!(module_of("src/main.rs"), m(""));
    assert_eq!(module_of("src/study/mod.rs"), m("study"));
    assert_eq!(module_of("src/study/run.rs"), m("study::run"));
    assert_eq!(module_of("src/human/walk/main.rs"), m("human::walk::main"));
    assert_eq!(
        folder_of("src/human/design/double_support.rs"),
        ("src/human/design/".into(), m("human::design"))
    );
    assert_eq!(
        folder_of("src/study/mod.rs"),
        ("src/study/".into(), m("study"))
    );
    assert_eq!(
        folder_of("src/adult.rs"),
        ("src/adult.rs".into(), m("adult"))
    );
    // `crate::human::walk::WalkRecord` → human/walk.rs; `crate::study::Shard` → study/mod.rs.
    let files = owned(&[
        ("src/lib.rs", "pub mod human; pub mod study; pub mod store;"),
        ("src/human/mod.rs", "pub mod walk;"),
        ("src/human/walk.rs", "pub struct WalkRecord;"),
        ("src/study/mod.rs", "mod run; pub struct Shard;"),
        (
            "src/study/run.rs",
            "use super::Shard; use crate::human::walk::WalkRecord;",
        ),
        ("src/store/mod.rs", "use crate::study::Shard;"),
    ]);
    let (by_file, by_folder) = graphs(&files);
    // study/run.rs → study/mod.rs is a child using its parent: not an edge.
    let pairs: Vec<(&str, &str)> = by_file
        .edges
        .keys()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    assert_eq!(
        pairs,
        [
            ("src/store/mod.rs", "src/study/mod.rs"),
            ("src/study/run.rs", "src/human/walk.rs")
        ]
    );
    let pairs: Vec<(&str, &str)> = by_folder
        .edges
        .keys()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    assert_eq!(
        pairs,
        [("src/store/", "src/study/"), ("src/study/", "src/human/")]
    );
    let why = &by_file.edges[&(
        "src/study/run.rs".to_string(),
        "src/human/walk.rs".to_string(),
    )];
    assert_eq!(why[0].3, "crate::human::walk::WalkRecord");
    assert!(circles(&files).is_empty());
}

#[test]
fn root_reexports_stand_for_their_modules() {
    let root = "//! docs\npub mod error;\npub mod store;\npub use error::{LabError, Other as Renamed};\npub use store::Folder;\npub use nalgebra::SVector;\n";
    let map = root_reexports(root);
    assert_eq!(map["LabError"], vec!["error".to_string()]);
    assert_eq!(map["Renamed"], vec!["error".to_string()]);
    assert_eq!(map["Folder"], vec!["store".to_string()]);
    // A re-export that closes a circle through the root is found.
    let files = owned(&[
        ("src/lib.rs", root),
        ("src/error.rs", "pub fn name() { crate::store::signal(); }"),
        ("src/store.rs", "use crate::LabError;\npub fn signal() {}"),
    ]);
    let found = circles(&files);
    assert!(
        found
            .iter()
            .any(|c| c.nodes.iter().any(|n| n == "src/error.rs")),
        "{:?}",
        found.iter().map(|c| &c.nodes).collect::<Vec<_>>()
    );
}

#[test]
fn a_two_file_circle_is_found() {
    let files = owned(&[
        ("src/lib.rs", "mod a; mod b; mod c;"),
        ("src/a.rs", "use crate::b::B;\npub struct A;"),
        ("src/b.rs", "pub struct B;\nfn f() { let _ = crate::a::A; }"),
        ("src/c.rs", "use crate::a::A;"),
    ]);
    let c = circles(&files);
    let files_circles: Vec<&Circle> = c.iter().filter(|c| c.graph == Graph::Files).collect();
    assert_eq!(files_circles.len(), 1);
    assert_eq!(files_circles[0].nodes, ["src/a.rs", "src/b.rs"]);
    let text = describe("t", files_circles[0]);
    assert!(
        text.contains("src/a.rs:1 -> src/b.rs: crate::b::B"),
        "{text}"
    );
    assert!(
        text.contains("src/b.rs:2 -> src/a.rs: crate::a::A"),
        "{text}"
    );
}

#[test]
fn a_circle_between_folders_only_is_found() {
    // No two files reach each other, but the folders x/ and y/ do.
    let files = owned(&[
        ("src/lib.rs", "mod x; mod y;"),
        ("src/x/mod.rs", "mod a; mod d;"),
        ("src/x/a.rs", "use crate::y::b::B;"),
        ("src/x/d.rs", "pub struct D;"),
        ("src/y/mod.rs", "pub mod b; mod c;"),
        ("src/y/b.rs", "pub struct B;"),
        ("src/y/c.rs", "use crate::x::d::D;"),
    ]);
    let c = circles(&files);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].graph, Graph::Folders);
    assert_eq!(c[0].nodes, ["src/x/", "src/y/"]);
}
