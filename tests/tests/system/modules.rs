//! No module circle in any crate: two sibling modules that import each
//! other (directly or round a loop) are one job split badly or two jobs
//! tangled, and a newcomer cannot change one without the other. Read from
//! the sources' own `crate::` and `super::` paths; a module's use of its
//! parent or its children is how Rust nests, and is not counted.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Each crate's source root (where `lib.rs` or `main.rs` is).
const CRATES: [&str; 8] = [
    "waypoints/src",
    "rsu/src",
    "rsu/ros-glue/src",
    "rsu/v2x/src",
    "vehicle/src",
    "lessons/src",
    "station/src",
    "tests/src",
];

type Module = Vec<String>;

/// Every `.rs` file under `root` but the binaries (crates of their own),
/// with its module path.
fn modules(root: &Path) -> BTreeMap<Module, PathBuf> {
    let mut out = BTreeMap::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d)
            .expect("a source folder reads")
            .filter_map(Result::ok)
        {
            let p = e.path();
            if p.is_dir() {
                if p != root.join("bin") {
                    dirs.push(p);
                }
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = p
                .strip_prefix(root)
                .expect("under its root")
                .with_extension("");
            let mut m: Module = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            out.insert(m, p);
        }
    }
    out
}

/// The paths a source names after `crate::` or `super::` (a `use` group
/// expanded), as written: `crate::a::b` gives `["crate", "a", "b"]`.
fn paths(src: &str) -> Vec<Vec<String>> {
    let code: String = src
        .lines()
        .map(|l| l.split("//").next().unwrap_or_default())
        .collect::<Vec<_>>()
        .join("\n");
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(i) = code[from..].find(start).map(|i| i + from) {
            from = i + start.len();
            let before = i.checked_sub(1).map(|b| bytes[b]);
            if before.is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b':') {
                continue;
            }
            let head = vec![start.trim_end_matches(':').to_owned()];
            expand(&code[i + start.len()..], head, &mut out);
        }
    }
    out
}

/// The path (or `use` group) at the start of `rest`, after `head`.
fn expand(rest: &str, mut head: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut rest = rest;
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            // Split the group at its top-level commas.
            let (mut depth, mut item) = (0, String::new());
            let mut items = Vec::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        items.push(std::mem::take(&mut item));
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            items.push(item);
            for it in items {
                let it = it.trim();
                if !it.is_empty() {
                    expand(it, head.clone(), out);
                }
            }
            return;
        }
        let word: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if word.is_empty() {
            break;
        }
        head.push(word.clone());
        rest = &rest[word.len()..];
        match rest.strip_prefix("::") {
            Some(r) => rest = r,
            None => break,
        }
    }
    out.push(head);
}

/// The module a path names, from module `at`: its longest prefix that is a
/// module of the crate.
fn target(at: &Module, path: &[String], known: &BTreeMap<Module, PathBuf>) -> Option<Module> {
    let mut base: Module = Vec::new();
    let mut rest = path;
    match path.first().map(String::as_str) {
        Some("crate") => rest = &path[1..],
        Some("super") => {
            base.clone_from(at);
            while rest.first().is_some_and(|w| w == "super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        _ => return None,
    }
    let mut best = None;
    let mut m = base;
    if known.contains_key(&m) {
        best = Some(m.clone());
    }
    for w in rest {
        m.push(w.clone());
        if known.contains_key(&m) {
            best = Some(m.clone());
        } else {
            break;
        }
    }
    best
}

/// Whether one module holds the other (or is it).
fn nested(a: &Module, b: &Module) -> bool {
    a.starts_with(b) || b.starts_with(a)
}

/// The import arrows between modules of the crate at `root` that are not
/// parent and child.
fn arrows(root: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let known = modules(root);
    let mut out: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (m, file) in &known {
        let src = std::fs::read_to_string(file).expect("a source file reads");
        // A file's tests may reach anywhere: they are not the module's job.
        let src = src.split("#[cfg(test)]").next().unwrap_or_default();
        for p in paths(src) {
            if let Some(t) = target(m, &p, &known) {
                if !nested(m, &t) {
                    out.entry(m.clone()).or_default().insert(t);
                }
            }
        }
    }
    out
}

/// The circles of a graph: its strongly connected parts of more than one
/// module (Tarjan's algorithm).
fn circles(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    struct Walk<'a> {
        graph: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<Module, usize>,
        low: BTreeMap<Module, usize>,
        stack: Vec<Module>,
        on: BTreeSet<Module>,
        out: Vec<Vec<Module>>,
    }
    impl Walk<'_> {
        fn visit(&mut self, v: &Module) {
            let i = self.index.len();
            self.index.insert(v.clone(), i);
            self.low.insert(v.clone(), i);
            self.stack.push(v.clone());
            self.on.insert(v.clone());
            for w in self.graph.get(v).into_iter().flatten() {
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let l = self.low[w].min(self.low[v]);
                    self.low.insert(v.clone(), l);
                } else if self.on.contains(w) {
                    let l = self.index[w].min(self.low[v]);
                    self.low.insert(v.clone(), l);
                }
            }
            if self.low[v] == self.index[v] {
                let mut part = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on.remove(&w);
                    let done = &w == v;
                    part.push(w);
                    if done {
                        break;
                    }
                }
                if part.len() > 1 {
                    self.out.push(part);
                }
            }
        }
    }
    let mut walk = Walk {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !walk.index.contains_key(v) {
            walk.visit(v);
        }
    }
    walk.out
}

#[test]
fn the_reader_sees_paths_groups_and_parents() {
    let src = "use crate::{course::Course, geodesy::{Enu, LatLon}};\nuse super::super::x::Y;\nlet a = crate::b::c(); // crate::not::this\n";
    let p: Vec<String> = paths(src).iter().map(|p| p.join("::")).collect();
    assert_eq!(
        p,
        [
            "crate::course::Course",
            "crate::geodesy::Enu",
            "crate::geodesy::LatLon",
            "crate::b::c",
            "super::super::x::Y"
        ]
    );
    let m = |s: &str| -> Module {
        s.split('/')
            .filter(|w| !w.is_empty())
            .map(str::to_owned)
            .collect()
    };
    let known: BTreeMap<Module, PathBuf> = ["", "a", "a/b", "c"]
        .iter()
        .map(|s| (m(s), PathBuf::new()))
        .collect();
    let path = |s: &str| -> Vec<String> { s.split("::").map(str::to_owned).collect() };
    assert_eq!(
        target(&m("a/b"), &path("super::super::c::D"), &known),
        Some(m("c"))
    );
    assert_eq!(
        target(&m("c"), &path("crate::a::b::f"), &known),
        Some(m("a/b"))
    );
    assert_eq!(target(&m("c"), &path("crate::Thing"), &known), Some(m("")));
    let graph: BTreeMap<Module, BTreeSet<Module>> = [
        (m("a"), [m("c")].into()),
        (m("c"), [m("d")].into()),
        (m("d"), [m("a")].into()),
    ]
    .into();
    assert_eq!(circles(&graph).len(), 1, "a -> c -> d -> a is a circle");
}

/// Every member of the workspace is in [`CRATES`]: a new crate is checked
/// the day it is added.
#[test]
fn every_workspace_member_is_checked() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let manifest: toml::Table =
        toml::from_str(&std::fs::read_to_string(repo.join("Cargo.toml")).unwrap()).unwrap();
    let members: BTreeSet<String> = manifest["workspace"]["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| format!("{}/src", m.as_str().unwrap()))
        .collect();
    let checked: BTreeSet<String> = CRATES.iter().map(|c| (*c).to_owned()).collect();
    assert_eq!(
        members, checked,
        "the workspace's members and the crates the circle check reads"
    );
}

#[test]
fn no_crate_has_a_module_circle() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut found = Vec::new();
    for c in CRATES {
        for part in circles(&arrows(&repo.join(c))) {
            let names: Vec<String> = part.iter().map(|m| m.join("::")).collect();
            found.push(format!("{c}: {}", names.join(" <-> ")));
        }
    }
    assert!(
        found.is_empty(),
        "module circles (move what ties them into a module of its own):\n{}",
        found.join("\n")
    );
}
