//! The book's sources: every Rust listing is included from a file cargo
//! builds, every include names a file and anchor that exist, every
//! internal link and anchor resolves, every chapter is in the summary.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../book/src")
}

/// Every chapter (`.md` under book/src but the generated folder).
fn chapters() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("book/src").flatten() {
            let p = e.path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n != "generated") {
                    walk(&p, out);
                }
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&src(), &mut out);
    out.sort();
    out
}

/// mdBook's id of a heading.
fn heading_id(text: &str) -> String {
    text.trim()
        .chars()
        .filter_map(|c| {
            if c.is_alphanumeric() || c == '_' || c == '-' {
                Some(c.to_lowercase().collect::<String>())
            } else if c.is_whitespace() {
                Some("-".to_owned())
            } else {
                None
            }
        })
        .collect()
}

fn headings(md: &str) -> BTreeSet<String> {
    let mut in_code = false;
    md.lines()
        .filter(|l| {
            if l.starts_with("```") {
                in_code = !in_code;
            }
            !in_code && l.starts_with('#')
        })
        .map(|l| heading_id(l.trim_start_matches('#')))
        .collect()
}

/// `(target, line)` of every `](target)` in `md`, outside code blocks.
fn links(md: &str) -> Vec<(String, usize)> {
    let mut in_code = false;
    let mut out = Vec::new();
    for (i, line) in md.lines().enumerate() {
        if line.starts_with("```") {
            in_code = !in_code;
        }
        if in_code {
            continue;
        }
        let mut rest = line;
        while let Some(at) = rest.find("](") {
            rest = &rest[at + 2..];
            if let Some(end) = rest.find(')') {
                out.push((rest[..end].to_owned(), i + 1));
                rest = &rest[end..];
            }
        }
    }
    out
}

#[test]
fn every_rust_listing_is_included_from_a_built_file() {
    for ch in chapters() {
        let md = std::fs::read_to_string(&ch).expect("a chapter");
        let mut rust_block: Option<usize> = None;
        for (i, line) in md.lines().enumerate() {
            if rust_block.is_some() {
                if line.starts_with("```") {
                    rust_block = None;
                } else {
                    assert!(
                        line.trim().is_empty() || line.trim().starts_with("{{#include"),
                        "{}:{}: an inline Rust line: include it from a file cargo builds and tests:\n{line}",
                        ch.display(),
                        i + 1
                    );
                }
            } else if line.starts_with("```rust") {
                rust_block = Some(i);
            }
        }
    }
}

#[test]
fn every_include_names_a_file_and_anchor_that_exist() {
    let mut count = 0;
    for ch in chapters() {
        let md = std::fs::read_to_string(&ch).expect("a chapter");
        for (i, line) in md.lines().enumerate() {
            let Some(start) = line.find("{{#include ") else {
                continue;
            };
            let inner = &line[start + "{{#include ".len()..];
            let inner = &inner[..inner.find("}}").expect("a closed include")];
            let (file, sel) = inner.split_once(':').unwrap_or((inner, ""));
            if file.starts_with("generated/") || file.contains("/generated/") {
                continue; // made by book/build, which checks what it made
            }
            let path = ch.parent().expect("a folder").join(file);
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
                panic!(
                    "{}:{}: {} does not exist ({e})",
                    ch.display(),
                    i + 1,
                    path.display()
                )
            });
            let is_lines = sel.is_empty() || sel.chars().all(|c| c.is_ascii_digit() || c == ':');
            if !is_lines {
                assert!(
                    text.contains(&format!("ANCHOR: {sel}"))
                        && text.contains(&format!("ANCHOR_END: {sel}")),
                    "{}:{}: anchor {sel:?} is not in {}",
                    ch.display(),
                    i + 1,
                    path.display()
                );
            }
            count += 1;
        }
    }
    assert!(
        count >= 25,
        "only {count} includes: the book shows code from the tree"
    );
}

#[test]
fn every_internal_link_and_anchor_resolves_and_every_chapter_is_listed() {
    let summary = std::fs::read_to_string(src().join("SUMMARY.md")).expect("SUMMARY.md");
    let listed: BTreeSet<PathBuf> = links(&summary)
        .into_iter()
        .map(|(t, _)| src().join(t))
        .collect();
    for ch in chapters() {
        if ch.ends_with("SUMMARY.md") {
            continue;
        }
        assert!(
            listed.contains(&ch),
            "{} is not in SUMMARY.md",
            ch.display()
        );
        let md = std::fs::read_to_string(&ch).expect("a chapter");
        for (target, line) in links(&md) {
            if target.starts_with("http") || target.contains("generated/") {
                continue;
            }
            let (file, anchor) = target.split_once('#').unwrap_or((&target, ""));
            assert!(
                !file.ends_with("README.md"),
                "{}:{line}: mdBook renders a README.md as index.html, so a link to {target} breaks: name the chapter index.md",
                ch.display()
            );
            let path = if file.is_empty() {
                ch.clone()
            } else {
                ch.parent().expect("a folder").join(file)
            };
            assert!(
                path.exists(),
                "{}:{line}: link to {target}: {} does not exist",
                ch.display(),
                path.display()
            );
            if !anchor.is_empty() {
                let there = std::fs::read_to_string(&path).expect("the linked chapter");
                assert!(
                    headings(&there).contains(anchor),
                    "{}:{line}: #{anchor} is not a heading of {}",
                    ch.display(),
                    path.display()
                );
            }
        }
    }
}

#[test]
fn heading_ids_are_mdbooks() {
    assert_eq!(heading_id(" 3. Record a lane"), "3-record-a-lane");
    assert_eq!(heading_id("V2X, RSU, SPaT"), "v2x-rsu-spat");
}
