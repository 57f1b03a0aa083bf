//! The checker itself, on small made-up crates.

use crate::graph::*;
use crate::paths::*;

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
