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

/// The prose of a chapter: paragraphs outside code blocks, SVG, tables,
/// headings and includes, with code spans as one word and links as their
/// text.
fn prose(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_code = false;
    let mut in_svg = false;
    let mut para = String::new();
    let mut flush = |para: &mut String| {
        if !para.trim().is_empty() {
            out.push(std::mem::take(para));
        }
        para.clear();
    };
    for line in md.lines() {
        let t = line.trim_start();
        if t.starts_with("```") {
            in_code = !in_code;
            flush(&mut para);
            continue;
        }
        if t.starts_with("<svg") {
            in_svg = true;
        }
        if in_code || in_svg {
            if t.contains("</svg>") {
                in_svg = false;
            }
            continue;
        }
        if t.is_empty()
            || t.starts_with('-')
            || t.starts_with("* ")
            || t.chars().next().is_some_and(|c| c.is_ascii_digit())
                && t.contains(". ")
                && t.split(". ")
                    .next()
                    .is_some_and(|n| n.chars().all(|c| c.is_ascii_digit()))
        {
            // A blank line or a list item starts a new run of prose.
            flush(&mut para);
        }
        if t.is_empty() || t.starts_with('|') || t.starts_with('#') || t.starts_with("{{") {
            continue;
        }
        para.push(' ');
        para.push_str(t);
    }
    flush(&mut para);
    out
}

/// A sentence's words, a code span or a link's target counted as one.
fn words(sentence: &str) -> usize {
    let mut n = 0;
    let mut in_tick = false;
    let mut word = false;
    for c in sentence.chars() {
        if c == '`' {
            in_tick = !in_tick;
            if in_tick {
                n += 1;
                word = true;
            }
            continue;
        }
        if in_tick {
            continue;
        }
        if c.is_whitespace() {
            word = false;
        } else if !word {
            word = true;
            n += 1;
        }
    }
    n
}

#[test]
fn every_sentence_is_under_forty_words() {
    let mut long = Vec::new();
    for ch in chapters() {
        let md = std::fs::read_to_string(&ch).expect("a chapter");
        for para in prose(&md) {
            // Links count as their text.
            let para = para
                .split("](")
                .enumerate()
                .map(|(i, part)| {
                    if i == 0 {
                        part.to_owned()
                    } else {
                        part.split_once(')')
                            .map_or(part.to_owned(), |(_, rest)| format!("]{rest}"))
                    }
                })
                .collect::<String>();
            let mut sentence = String::new();
            let chars: Vec<char> = para.chars().collect();
            for (i, c) in chars.iter().enumerate() {
                sentence.push(*c);
                let next = chars.get(i + 1).copied().unwrap_or(' ');
                if matches!(c, '.' | '!' | '?') && next.is_whitespace() {
                    if words(&sentence) > 40 {
                        long.push(format!(
                            "{}: {} words: {}",
                            ch.strip_prefix(src()).unwrap_or(&ch).display(),
                            words(&sentence),
                            sentence.trim()
                        ));
                    }
                    sentence.clear();
                }
            }
            if words(&sentence) > 40 {
                long.push(format!(
                    "{}: {} words: {}",
                    ch.strip_prefix(src()).unwrap_or(&ch).display(),
                    words(&sentence),
                    sentence.trim()
                ));
            }
        }
    }
    assert!(
        long.is_empty(),
        "{} sentences over 40 words; split them:\n{}",
        long.len(),
        long.join("\n")
    );
}

/// Every lesson's chapter ends with its instructor's notes, folded: what to
/// show, the typical mistakes (every one the lesson checker proves the
/// verdict catches, none forgotten), the question to ask, the time.
#[test]
fn every_lesson_chapter_has_instructor_notes_with_its_typical_mistakes() {
    use station::lesson_cmd::mistakes::MISTAKES;
    for l in &lessons::catalogue::LESSONS {
        let file = src().join(l.chapter);
        let md =
            std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let Some((_, notes)) = md.split_once("<summary>Instructor's notes</summary>") else {
            panic!("{}: no instructor's notes", file.display());
        };
        let notes = &notes[..notes.find("</details>").expect("a closed block")];
        // Folded words: the mistakes wrap across lines.
        let flat = notes.split_whitespace().collect::<Vec<_>>().join(" ");
        for part in ["**Show**", "**Typical mistakes**", "**Ask**", "**Time**"] {
            assert!(flat.contains(part), "{}: no {part}", file.display());
        }
        assert!(
            flat.contains(&format!("**Time**: {} minutes", l.minutes)),
            "{}: the notes' time is not the lesson's {} minutes",
            file.display(),
            l.minutes
        );
        for m in MISTAKES.iter().filter(|m| m.lesson == l.number) {
            assert!(
                flat.contains(m.what),
                "{}: the typical mistake {:?} is not in the notes",
                file.display(),
                m.what
            );
        }
    }
}
