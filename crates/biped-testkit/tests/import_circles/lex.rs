//! Lexing: blank comments and literals, then cut the source into tokens.

// ---------------------------------------------------------------------------------------------
// Lexing: blank comments and literals, then cut into tokens.
// ---------------------------------------------------------------------------------------------

/// `src` with comments, string, byte-string, raw-string and char literals replaced by spaces
/// (newlines kept, so that line numbers still hold). Lifetimes are kept.
pub(crate) fn strip(src: &str) -> String {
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
pub(crate) struct Tok {
    pub(crate) text: String,
    pub(crate) line: usize,
}

/// Identifiers (a raw `r#x` as `x`), `::`, and every other character as its own token.
pub(crate) fn tokens(clean: &str) -> Vec<Tok> {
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

pub(crate) fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|ch| ch.is_alphabetic() || ch == '_')
}
