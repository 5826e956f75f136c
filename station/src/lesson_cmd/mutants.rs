//! Mutants of a solution's exercise region: small wrong versions of the
//! right code (an operator swapped, a condition turned, a function that
//! returns a constant), in the manner of cargo-mutants. A lesson's tests
//! and scenarios are good when every mutant fails them; one that passes (a
//! survivor) names a mistake a student could make and still pass.
//!
//! Only the region between `// ANCHOR: exercise` and `// ANCHOR_END:
//! exercise` is mutated: the rest of the file is the station's. Pure: text
//! in, mutants out; `station lesson check` builds and judges them.
//!
//! cargo-mutants itself cannot do this job: it mutates whole packages and
//! judges by `cargo test` alone, where a lesson's verdict is its tests and
//! then its driving scenarios or its node's run, and only the region is the
//! student's. The operators are the ones cargo-mutants uses.

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};

/// One wrong version of the region.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mutant {
    /// Line (1-based) and column (1-based, in characters) in the file.
    pub line: usize,
    pub col: usize,
    /// What was changed, as cargo-mutants says it: "replace + with -".
    pub what: String,
    start: usize,
    end: usize,
    replacement: String,
}

impl Mutant {
    /// The file with this mutant in it.
    #[must_use]
    pub fn apply(&self, source: &str) -> String {
        let mut s = String::with_capacity(source.len() + self.replacement.len());
        s.push_str(&source[..self.start]);
        s.push_str(&self.replacement);
        s.push_str(&source[self.end..]);
        s
    }
}

impl std::fmt::Display for Mutant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}:{}: {}", self.line, self.col, self.what)
    }
}

/// A solution's author may say a line's mutants change nothing a test
/// could see, with this mark and a reason in a comment on that line (or on
/// a comment of its own just before it); `mutants: equivalent
/// (replace < with <=; replace + with *)` names the ones meant, otherwise
/// all the line's are.
pub const EQUIVALENT: &str = "mutants: equivalent";

/// The lines (in the file) marked [`EQUIVALENT`], each with the mutants
/// named (none: all of them).
fn equivalence_marks(region: &str, first_line: usize) -> Vec<(usize, Vec<String>)> {
    let lines: Vec<&str> = region.lines().collect();
    let mut marks = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let Some(at) = l.find(EQUIVALENT) else {
            continue;
        };
        let rest = l[at + EQUIVALENT.len()..].trim_start();
        let whats = rest
            .strip_prefix('(')
            .and_then(|r| r.split_once(')'))
            .map(|(inside, _)| inside.split(';').map(|w| w.trim().to_owned()).collect())
            .unwrap_or_default();
        // A comment of its own marks the next line of code.
        let is_comment = |l: &str| l.trim_start().starts_with("//");
        let target = if is_comment(l) {
            (i + 1..lines.len())
                .find(|&j| !is_comment(lines[j]))
                .unwrap_or(i)
        } else {
            i
        };
        marks.push((first_line + target, whats));
    }
    marks
}

/// Every mutant of `source`'s exercise region, in order, none twice, none
/// on a line marked [`EQUIVALENT`]. An error if the region's markers are
/// missing or it does not lex as Rust.
pub fn mutants(source: &str) -> Result<Vec<Mutant>, String> {
    let begin = source
        .find(lessons::verdict::BEGIN)
        .map(|i| i + lessons::verdict::BEGIN.len())
        .ok_or("no `// ANCHOR: exercise` line")?;
    let end = source[begin..]
        .find(lessons::verdict::END)
        .map(|i| i + begin)
        .ok_or("no `// ANCHOR_END: exercise` line after `// ANCHOR: exercise`")?;
    let region = &source[begin..end];
    let tokens: TokenStream = region
        .parse()
        .map_err(|e| format!("the exercise region does not lex: {e}"))?;
    let first_line = source[..begin].matches('\n').count() + 1;
    let map = Positions::new(region, begin, first_line);
    let mut raw = Vec::new();
    walk(tokens, &mut raw);
    let mut found: Vec<Mutant> = raw
        .into_iter()
        .map(|r| Mutant {
            line: map.file_line(r.start),
            col: r.start.column + 1,
            what: r.what,
            start: map.byte(r.start),
            end: map.byte(r.end),
            replacement: r.replacement,
        })
        .collect();
    let marks = equivalence_marks(region, first_line);
    let mut seen = std::collections::HashSet::new();
    found.retain(|m| {
        !marks
            .iter()
            .any(|(line, whats)| m.line == *line && (whats.is_empty() || whats.contains(&m.what)))
            && seen.insert(m.apply(source))
    });
    found.sort_by_key(|m| (m.start, m.end));
    Ok(found)
}

/// From the lexer's (line, column) in the region to bytes and lines in the
/// file.
struct Positions {
    /// Byte offset in the file of each region line's start.
    line_starts: Vec<usize>,
    text: String,
    offset: usize,
    first_line: usize,
}

impl Positions {
    fn new(region: &str, offset: usize, first_line: usize) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(region.match_indices('\n').map(|(i, _)| i + 1));
        Self {
            line_starts,
            text: region.to_owned(),
            offset,
            first_line,
        }
    }

    /// The file's byte offset of region (line, column in chars).
    fn byte(&self, lc: proc_macro2::LineColumn) -> usize {
        let start = self.line_starts.get(lc.line - 1).copied().unwrap_or(0);
        let within = self.text[start..]
            .char_indices()
            .nth(lc.column)
            .map_or(self.text.len() - start, |(i, _)| i);
        self.offset + start + within
    }

    fn file_line(&self, lc: proc_macro2::LineColumn) -> usize {
        self.first_line + lc.line - 1
    }
}

/// A token as the walk sees it: an operator assembled from joint
/// punctuation, or anything else.
#[derive(Debug)]
enum Tok {
    Op {
        op: String,
        start: proc_macro2::LineColumn,
        end: proc_macro2::LineColumn,
    },
    Ident(String, proc_macro2::Span),
    Literal,
    Group(Delimiter, proc_macro2::Group),
}

/// The operators cargo-mutants knows, longest first (a joint run of
/// punctuation is split greedily into them).
const OPS: &[&str] = &[
    "..=", "...", "<<=", ">>=", "::", "->", "=>", "==", "!=", "<=", ">=", "&&", "||", "+=", "-=",
    "*=", "/=", "%=", "^=", "&=", "|=", "..", "<<", ">>",
];

fn flatten(tokens: TokenStream) -> Vec<Tok> {
    let mut out = Vec::new();
    let mut run: Vec<proc_macro2::Punct> = Vec::new();
    let flush = |run: &mut Vec<proc_macro2::Punct>, out: &mut Vec<Tok>| {
        let chars: String = run.iter().map(proc_macro2::Punct::as_char).collect();
        let mut i = 0;
        while i < chars.len() {
            let len = OPS
                .iter()
                .find(|op| chars[i..].starts_with(**op))
                .map_or(1, |op| op.len());
            out.push(Tok::Op {
                op: chars[i..i + len].to_owned(),
                start: run[i].span().start(),
                end: run[i + len - 1].span().end(),
            });
            i += len;
        }
        run.clear();
    };
    for tt in tokens {
        match tt {
            TokenTree::Punct(p) => {
                let joint = p.spacing() == Spacing::Joint;
                run.push(p);
                if !joint {
                    flush(&mut run, &mut out);
                }
            }
            other => {
                flush(&mut run, &mut out);
                out.push(match other {
                    TokenTree::Ident(i) => Tok::Ident(i.to_string(), i.span()),
                    TokenTree::Literal(_) => Tok::Literal,
                    TokenTree::Group(g) => Tok::Group(g.delimiter(), g),
                    TokenTree::Punct(_) => unreachable!("punctuation is handled above"),
                });
            }
        }
    }
    flush(&mut run, &mut out);
    out
}

const KEYWORDS: &[&str] = &[
    "return", "in", "if", "else", "match", "let", "while", "for", "break", "as", "mut", "move",
];
const PRIMITIVES: &[&str] = &[
    "f64", "f32", "u8", "u16", "u32", "u64", "usize", "i8", "i16", "i32", "i64", "isize", "bool",
    "str", "char", "Self",
];

/// Whether the token before an operator ends an operand (so the operator is
/// binary, not unary).
fn ends_operand(prev: Option<&Tok>) -> bool {
    match prev {
        Some(Tok::Ident(i, _)) => !KEYWORDS.contains(&i.as_str()),
        Some(Tok::Literal | Tok::Group(Delimiter::Parenthesis | Delimiter::Bracket, _)) => true,
        _ => false,
    }
}

/// Whether `<` or `>` after `prev` is a type's angle bracket: after a
/// CamelCase or primitive type name, or a path's `::`.
fn is_angle(prev: Option<&Tok>) -> bool {
    match prev {
        Some(Tok::Ident(i, _)) => {
            PRIMITIVES.contains(&i.as_str())
                || (i.starts_with(|c: char| c.is_ascii_uppercase())
                    && i.chars().any(|c| c.is_ascii_lowercase()))
        }
        Some(Tok::Op { op, .. }) => op == "::",
        _ => false,
    }
}

fn binary_replacements(op: &str) -> &'static [&'static str] {
    match op {
        "+" => &["-", "*"],
        "-" | "*" => &["+", "/"],
        "/" => &["*", "%"],
        "%" => &["/", "+"],
        "<" => &["<=", ">"],
        "<=" => &["<", ">"],
        ">" => &[">=", "<"],
        ">=" => &[">", "<"],
        "==" => &["!="],
        "!=" => &["=="],
        "&&" => &["||"],
        "||" => &["&&"],
        "+=" => &["-=", "*="],
        "-=" => &["+=", "/="],
        "*=" => &["/=", "+="],
        "/=" => &["*=", "%="],
        _ => &[],
    }
}

/// The constant bodies a function returning `ret` is replaced with.
fn defaults(ret: &str) -> Vec<&'static str> {
    let ret = ret.trim();
    match ret {
        "" | "()" => vec![""],
        "f64" | "f32" => vec!["0.0", "1.0", "-1.0"],
        "u8" | "u16" | "u32" | "u64" | "usize" => vec!["0", "1"],
        "i8" | "i16" | "i32" | "i64" | "isize" => vec!["0", "1", "-1"],
        "bool" => vec!["true", "false"],
        "String" => vec!["String::new()"],
        _ if ret.starts_with("Option") => vec!["None"],
        _ if ret.starts_with("Vec") => vec!["Vec::new()"],
        _ => vec!["Default::default()"],
    }
}

/// A change found by the walk, at the lexer's positions in the region.
struct Raw {
    start: proc_macro2::LineColumn,
    end: proc_macro2::LineColumn,
    what: String,
    replacement: String,
}

fn walk(tokens: TokenStream, found: &mut Vec<Raw>) {
    let toks = flatten(tokens);
    let mut i = 0;
    while i < toks.len() {
        let prev = i.checked_sub(1).and_then(|p| toks.get(p));
        match &toks[i] {
            Tok::Op { op, start, end } => {
                let binary = ends_operand(prev);
                let angle = (op == "<" || op == ">") && is_angle(prev);
                if binary && !angle {
                    for r in binary_replacements(op) {
                        found.push(Raw {
                            start: *start,
                            end: *end,
                            what: format!("replace {op} with {r}"),
                            replacement: (*r).to_owned(),
                        });
                    }
                } else if !binary && (op == "-" || op == "!") {
                    // A macro's `!` follows its name: `todo!(…)`.
                    let is_macro = op == "!" && matches!(prev, Some(Tok::Ident(..)));
                    if !is_macro {
                        found.push(Raw {
                            start: *start,
                            end: *end,
                            what: format!("delete {op}"),
                            replacement: String::new(),
                        });
                    }
                }
            }
            Tok::Ident(word, span) if word == "true" || word == "false" => {
                let flipped = if word == "true" { "false" } else { "true" };
                found.push(Raw {
                    start: span.start(),
                    end: span.end(),
                    what: format!("replace {word} with {flipped}"),
                    replacement: flipped.to_owned(),
                });
            }
            Tok::Ident(word, _) if word == "fn" => {
                if let Some(body) = function(&toks, i, found) {
                    // The signature is done; the body is walked as a group.
                    i = body;
                    continue;
                }
            }
            Tok::Group(_, g) => walk(g.stream(), found),
            _ => {}
        }
        i += 1;
    }
}

/// At `fn` (index `at`): the body's replacements by constants of its
/// return type; the index of the body group to go on from.
fn function(toks: &[Tok], at: usize, found: &mut Vec<Raw>) -> Option<usize> {
    let Some(Tok::Ident(name, _)) = toks.get(at + 1) else {
        return None;
    };
    let body =
        (at + 2..toks.len()).find(|&j| matches!(toks[j], Tok::Group(Delimiter::Brace, _)))?;
    let arrow = (at + 2..body).find(|&j| matches!(&toks[j], Tok::Op { op, .. } if op == "->"));
    let ret = arrow.map_or_else(String::new, |a| {
        toks[a + 1..body]
            .iter()
            .take_while(|t| !matches!(t, Tok::Ident(w, _) if w == "where"))
            .map(|t| match t {
                Tok::Op { op, .. } => op.clone(),
                Tok::Ident(w, _) => w.clone(),
                Tok::Literal => String::new(),
                Tok::Group(_, g) => g.to_string(),
            })
            .collect()
    });
    let Tok::Group(_, g) = &toks[body] else {
        return None;
    };
    let span = g.span();
    for d in defaults(&ret) {
        found.push(Raw {
            start: span.start(),
            end: span.end(),
            what: format!(
                "replace {name} -> {} with {}",
                if ret.is_empty() { "()" } else { ret.as_str() },
                if d.is_empty() { "()" } else { d }
            ),
            replacement: format!("{{ {d} }}"),
        });
    }
    Some(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(region: &str) -> String {
        format!("use x::Y;\n// ANCHOR: exercise\n{region}// ANCHOR_END: exercise\nfn main() {{ let a = 1 + 2; }}\n")
    }

    fn whats(region: &str) -> Vec<String> {
        mutants(&file(region))
            .unwrap()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    #[test]
    fn operators_conditions_and_bodies_are_mutated_in_the_region_only() {
        let got = whats("pub fn f(a: f64, b: f64) -> bool {\n    a + b <= 2.0 && !false\n}\n");
        assert_eq!(
            got,
            [
                "line 3:34: replace f -> bool with true",
                "line 3:34: replace f -> bool with false",
                "line 4:7: replace + with -",
                "line 4:7: replace + with *",
                "line 4:11: replace <= with <",
                "line 4:11: replace <= with >",
                "line 4:18: replace && with ||",
                "line 4:21: delete !",
                "line 4:22: replace false with true",
            ],
            "the mutants of a small function (the `1 + 2` in main is not the region's)"
        );
    }

    #[test]
    fn a_mutant_changes_exactly_its_place() {
        let src = file("fn f(x: f64) -> f64 {\n    -x * 2.0\n}\n");
        let ms = mutants(&src).unwrap();
        let neg = ms
            .iter()
            .find(|m| m.what == "delete -")
            .expect("unary minus");
        assert!(
            neg.apply(&src).contains("\n    x * 2.0\n"),
            "{}",
            neg.apply(&src)
        );
        let mul = ms
            .iter()
            .find(|m| m.what == "replace * with /")
            .expect("times");
        assert!(mul.apply(&src).contains("\n    -x / 2.0\n"));
        let body = ms
            .iter()
            .find(|m| m.what == "replace f -> f64 with 1.0")
            .expect("body");
        assert!(body.apply(&src).contains("fn f(x: f64) -> f64 { 1.0 }\n"));
    }

    #[test]
    fn types_macros_and_closures_are_left_alone() {
        let got = whats(
            "fn g(v: Vec<f64>, o: Option<u32>) -> Option<f64> {\n    let c = || todo!();\n    let _: &Vec<f64> = &v;\n    o.map(|n| f64::from(n))\n}\n",
        );
        assert_eq!(got, ["line 3:50: replace g -> Option<f64> with None"]);
    }

    #[test]
    fn a_line_marked_equivalent_has_no_mutants() {
        let got = whats("fn h(a: u8) -> u8 {\n    a.min(3) // mutants: equivalent (the tests cannot tell)\n}\nfn k(a: u8) -> bool { a >= 1 }\n");
        assert_eq!(
            got,
            [
                "line 3:19: replace h -> u8 with 0",
                "line 3:19: replace h -> u8 with 1",
                "line 6:21: replace k -> bool with true",
                "line 6:21: replace k -> bool with false",
                "line 6:25: replace >= with >",
                "line 6:25: replace >= with <",
            ]
        );
    }

    #[test]
    fn a_mark_can_name_the_mutants_it_means_and_stand_above_its_line() {
        let got = whats("fn k(a: u8) -> bool {\n    // mutants: equivalent (replace >= with >): the reason\n    a >= 1\n}\n");
        assert_eq!(
            got,
            [
                "line 3:21: replace k -> bool with true",
                "line 3:21: replace k -> bool with false",
                "line 5:7: replace >= with <",
            ]
        );
    }

    #[test]
    fn a_file_without_its_region_is_an_error() {
        assert!(mutants("fn main() {}\n")
            .unwrap_err()
            .contains("ANCHOR: exercise"));
        assert!(
            mutants("// ANCHOR: exercise\nfn f() { \"open }\n// ANCHOR_END: exercise\n")
                .unwrap_err()
                .contains("does not lex")
        );
    }
}
