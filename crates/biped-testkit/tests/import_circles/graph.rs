//! Files, modules and the two graphs of one crate, and their circles.

use crate::lex::strip;
use crate::paths::extract;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Graph {
    Files,
    Folders,
}

impl Graph {
    pub(crate) fn describe(self) -> &'static str {
        match self {
            Graph::Files => "between files",
            Graph::Folders => "between module folders",
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Files, modules and graphs of one crate.
// ---------------------------------------------------------------------------------------------

/// Module path of a file, from its path relative to the crate (`src/a/b.rs` → `[a, b]`).
pub(crate) fn module_of(rel: &str) -> Vec<String> {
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
pub(crate) fn folder_of(rel: &str) -> (String, Vec<String>) {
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

pub(crate) fn related(a: &[String], b: &[String]) -> bool {
    a.starts_with(b) || b.starts_with(a)
}

/// Why `from` depends on `to`: (file, line, file it names, the path).
type Why = (String, usize, String, String);

#[derive(Default)]
pub(crate) struct Edges {
    pub(crate) edges: BTreeMap<(String, String), Vec<Why>>,
}

impl Edges {
    pub(crate) fn add(&mut self, from: &str, to: &str, why: Why) {
        self.edges
            .entry((from.to_string(), to.to_string()))
            .or_default()
            .push(why);
    }
}

/// A circle: its graph, its nodes (sorted) and the edges between them.
pub(crate) struct Circle {
    pub(crate) graph: Graph,
    pub(crate) nodes: Vec<String>,
    pub(crate) edges: Vec<((String, String), Vec<Why>)>,
}

/// The crate root's re-exports: each name `pub use` brings to the root, with the module path
/// it comes from (`pub use error::{LabError, Other};` gives `LabError → [error]`), for the
/// names whose path starts at one of the crate's modules.
pub(crate) fn root_reexports(root: &str) -> BTreeMap<String, Vec<String>> {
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
pub(crate) fn graphs(files: &[(String, String)]) -> (Edges, Edges) {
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
pub(crate) fn circles(files: &[(String, String)]) -> Vec<Circle> {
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
pub(crate) fn strongly_connected(edges: &Edges) -> Vec<Vec<String>> {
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
    pub(crate) fn visit<'a>(s: &mut State<'a>, v: &'a str) {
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

pub(crate) fn describe(krate: &str, c: &Circle) -> String {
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
