//! Paths: every `crate::…` / `super::…` of a file, made absolute.

use crate::lex::{Tok, is_ident, strip, tokens};

// ---------------------------------------------------------------------------------------------
// Paths: every `crate::…` / `super::…`, made absolute.
// ---------------------------------------------------------------------------------------------

/// One path that starts with `crate::` or `super::`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ref {
    /// Absolute module path it names (for a path outside a `use`, without its last segment).
    pub(crate) target: Vec<String>,
    /// The path as written, a group expanded (`crate::a::{b, c}` gives `crate::a::b`, …).
    pub(crate) text: String,
    pub(crate) line: usize,
}

/// One use tree (or plain path) from `toks[i]`: its leaf paths, and where it ends.
pub(crate) fn parse_tree(toks: &[Tok], mut i: usize) -> (Vec<Vec<String>>, usize) {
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
pub(crate) fn extract(src: &str, module: &[String]) -> Vec<Ref> {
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
pub(crate) fn absolute(segs: &[String], scope: &[String]) -> Option<Vec<String>> {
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
