//! The source a lesson's verdict is built from: the shipped exercise, with
//! the student's exercise region (between `// ANCHOR: exercise` and
//! `// ANCHOR_END: exercise`) in place of its own. Everything else (the
//! `use` lines, `main`, the tests) is the station's: a student who deletes,
//! edits or replaces the shipped tests, or writes a `main` that prints a
//! verdict, changes nothing: the program built is a subject that only
//! answers the station's calls ([`crate::subject`]), and the verdict is
//! the station's. The region is checked first, with Rust's own lexer: it
//! may not name the project's own answer to the lesson (waypoints'
//! haversine in lesson 1, say) nor the ways around naming it (`unsafe`,
//! `extern`, another file, a macro of its own); a refusal names the word,
//! its line and why.
//!
//! The region keeps its line numbers: the shipped part before it is padded
//! to the length of the student's, so a failure reported at "line 65" is
//! line 65 of the student's file.

use crate::catalogue::{Kind, Lesson};

/// The markers of the region a student writes.
pub const BEGIN: &str = "// ANCHOR: exercise\n";
pub const END: &str = "// ANCHOR_END: exercise\n";

/// Why a student's copy cannot be judged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    #[error("the lines `// ANCHOR: exercise` and `// ANCHOR_END: exercise` must stay, once each and in that order: your code goes between them (`station lesson reset {0}` restores the file)")]
    Anchors(u8),
    #[error("lesson {lesson}'s exercise cannot be read as Rust ({why}): its brackets and quotes must pair up")]
    Unreadable { lesson: u8, why: String },
    #[error("line {line}: `{word}` is not allowed in lesson {lesson}'s exercise: {why}")]
    Forbidden {
        lesson: u8,
        line: usize,
        word: String,
        why: &'static str,
    },
}

/// What no exercise region may name: the ways around the language's own
/// boundaries to reach the project's answer without naming it (a symbol
/// linked by its mangled name, code run from another file, a macro that
/// rewrites the shipped part). Ending or steering the process is not
/// here: the subject only answers, and nothing else it does is read.
const BYPASS: &[&str] = &[
    "unsafe",
    "extern",
    "asm",
    "global_asm",
    "macro_rules",
    "include",
    "include_str",
    "include_bytes",
    "mod",
    "path",
    "link_name",
    "link_section",
    "no_mangle",
    "export_name",
];
const BYPASS_WHY: &str =
    "an exercise is written in plain safe Rust in this file: no foreign symbols, other files or macros of its own";

/// What the capstone must not name: every piece of the project that
/// already composes a car (its planner, the paper's rule, the filter, the
/// car following).
const CAPSTONE_ANSWERS: &[&str] = &[
    "vehicle",
    "lessons",
    "capstone",
    "glide",
    "Glide",
    "paper",
    "PaperRule",
    "kalman",
    "Idm",
    "following",
    "Driver",
    "DriverKind",
];

/// Per lesson, the project's own implementations of what it asks for: the
/// crate they live in (a region needs none of its paths: the shipped `use`
/// lines bring the types it works with), and their names.
const ANSWERS: &[(&[u8], &[&str])] = &[
    (
        &[1, 2],
        &[
            "waypoints",
            "geodesy",
            "initial_bearing_deg",
            "LocalFrame",
            "to_enu",
            "to_geo",
            "Route",
            "Polyline",
        ],
    ),
    (
        &[3],
        &[
            "waypoints",
            "route",
            "Route",
            "LaneRoute",
            "Polyline",
            "Tracker",
            "next_stop_index",
            "project_onto",
        ],
    ),
    (
        &[4],
        &[
            "waypoints",
            "record",
            "Recorder",
            "RecorderConfig",
            "kalman",
            "journal",
        ],
    ),
    (
        &[5, 6, 7],
        &[
            "rsu",
            "Controller",
            "controller",
            "Light",
            "snapshot",
            "GroupTiming",
            "PlanConfig",
            "fixed",
        ],
    ),
    (
        &[9],
        &[
            "vehicle", "lessons", "metrics", "drives", "Running", "figures", "energy",
        ],
    ),
    (
        &[10, 11],
        &[
            "vehicle",
            "lessons",
            "paper",
            "PaperRule",
            "glide",
            "Glide",
            "Driver",
            "DriverKind",
        ],
    ),
    (
        &[12],
        &[
            "vehicle",
            "lessons",
            "LightInput",
            "view",
            "conservative",
            "Driver",
            "DriverKind",
        ],
    ),
    (&[13], &["rsu", "SignalPlan", "PlanConfig", "PlanError"]),
    (&[14], &["rsu", "auth", "Verifier", "timely", "Rejection"]),
    (&[15], &["vehicle", "following", "Leader"]),
    (&[16], CAPSTONE_ANSWERS),
    (
        &[17],
        &[
            "v2x",
            "rsu",
            "Reading",
            "GroupReading",
            "until",
            "tenths_between",
            "spatems",
            "capture_file",
            "Frame",
        ],
    ),
];

/// Lesson `lesson`'s entry of [`ANSWERS`] (none for a lesson with none).
fn answers(lesson: u8) -> &'static [&'static str] {
    ANSWERS
        .iter()
        .find(|(lessons, _)| lessons.contains(&lesson))
        .map_or(&[], |(_, names)| names)
}
const ANSWER_WHY: &str =
    "it names the project's own answer to this lesson (or the crate it lives in): write yours";

/// The region's byte range in `text`: after [`BEGIN`]'s line, up to [`END`].
fn region(text: &str) -> Option<(usize, usize)> {
    let begin = text.find(BEGIN)?;
    let end = text.find(END)?;
    let after = begin + BEGIN.len();
    (text.matches(BEGIN).count() == 1 && text.matches(END).count() == 1 && after <= end)
        .then_some((after, end))
}

/// Every identifier of `region` in source order, with its line (1 for
/// the region's first): Rust's own lexer rules (`proc-macro2`), so a
/// word in a comment or any kind of string literal is only text.
fn idents(region: &str) -> Result<Vec<(String, usize)>, String> {
    fn walk(ts: proc_macro2::TokenStream, out: &mut Vec<(String, usize)>) {
        for t in ts {
            match t {
                proc_macro2::TokenTree::Ident(i) => {
                    let word = i.to_string();
                    let word = word.strip_prefix("r#").unwrap_or(&word).to_owned();
                    out.push((word, i.span().start().line));
                }
                proc_macro2::TokenTree::Group(g) => walk(g.stream(), out),
                _ => {}
            }
        }
    }
    let ts: proc_macro2::TokenStream = region
        .parse()
        .map_err(|e: proc_macro2::LexError| format!("line {}: {e}", e.span().start().line))?;
    let mut out = Vec::new();
    walk(ts, &mut out);
    Ok(out)
}

/// The first forbidden word in `region` (which starts at line `first_line`).
fn forbidden(lesson: &Lesson, region: &str, first_line: usize) -> Option<Refusal> {
    let words = match idents(region) {
        Ok(w) => w,
        Err(why) => {
            return Some(Refusal::Unreadable {
                lesson: lesson.number,
                why,
            })
        }
    };
    let bypass = if lesson.kind == Kind::Node {
        &[][..]
    } else {
        BYPASS
    };
    for (word, line) in words {
        let why = if bypass.contains(&word.as_str()) {
            BYPASS_WHY
        } else if answers(lesson.number).contains(&word.as_str()) {
            ANSWER_WHY
        } else {
            continue;
        };
        return Some(Refusal::Forbidden {
            lesson: lesson.number,
            line: first_line + line - 1,
            word,
            why,
        });
    }
    None
}

/// The source the station builds and judges for `student`'s copy of
/// `lesson`: the shipped exercise around the student's region.
pub fn source(lesson: &Lesson, student: &str) -> Result<String, Refusal> {
    let (s_begin, s_end) = region(student).ok_or(Refusal::Anchors(lesson.number))?;
    let (x_begin, x_end) = region(lesson.exercise).ok_or(Refusal::Anchors(lesson.number))?;
    let student_before = student[..s_begin].matches('\n').count();
    let shipped_before = lesson.exercise[..x_begin].matches('\n').count();
    let body = &student[s_begin..s_end];
    if let Some(r) = forbidden(lesson, body, student_before + 1) {
        return Err(r);
    }
    // The ROS lesson's node is the student's `main`: renamed on its own
    // line, it is what the station's `main` runs as the node.
    let renamed;
    let body = if lesson.kind == Kind::Node {
        renamed = body.replacen("fn main()", "fn node_main()", 1);
        &renamed
    } else {
        body
    };
    let mut out = String::with_capacity(lesson.exercise.len() + body.len());
    out.push_str(&lesson.exercise[..x_begin - BEGIN.len()]);
    // Pad so the region starts on the student's line.
    for _ in shipped_before..student_before {
        out.push('\n');
    }
    out.push_str(BEGIN);
    out.push_str(body);
    out.push_str(&lesson.exercise[x_end..]);
    if lesson.kind == Kind::Node {
        out.push_str(NODE_MAIN);
    }
    Ok(out)
}

/// The ROS lesson's `main`, the station's: the student's node, or, with
/// `--answer`, the lesson's functions answering the station's calls (a
/// SPaT travels as its groups' name, state code and time left).
const NODE_MAIN: &str = r#"
/// The station's: your node (`node_main`), or (`--answer`) your functions
/// answering the station's calls.
fn main() {
    if std::env::args().nth(1).as_deref() != Some("--answer") {
        return node_main();
    }
    type Groups = Vec<(String, u8, f64)>;
    let spat = |groups: Groups| Spat {
        groups: groups
            .into_iter()
            .map(|(name, state, time_left_s)| SignalGroup {
                name,
                state,
                time_left_s,
                ..SignalGroup::default()
            })
            .collect(),
        ..Spat::default()
    };
    lessons::subject::serve(|name, call| match name {
        "countdown" => call.answer(|(groups, group): (Groups, String)| countdown(&spat(groups), &group)),
        "advised_speed" => call.answer(|(groups, group, distance_m, limit_mps): (Groups, String, f64, f64)| {
            advised_speed(&spat(groups), &group, distance_m, limit_mps)
        }),
        _ => call.unknown(),
    });
}
"#;

/// The program's arguments that make a lesson's program answer calls
/// (the ROS lesson's is a node without them).
#[must_use]
pub fn answer_args(lesson: &Lesson) -> &'static [&'static str] {
    if lesson.kind == Kind::Node {
        &["--answer"]
    } else {
        &[]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LESSONS;

    #[test]
    fn every_solution_is_its_own_verdict_and_every_exercise_too() {
        for l in &LESSONS {
            // The ROS lesson's: its node renamed, the station's main after.
            let as_built = |t: &str| {
                if l.kind == Kind::Node {
                    format!(
                        "{}{NODE_MAIN}",
                        t.replacen("fn main()", "fn node_main()", 1)
                    )
                } else {
                    t.to_owned()
                }
            };
            assert_eq!(
                source(l, l.solution),
                Ok(as_built(l.solution)),
                "lesson {}",
                l.number
            );
            assert_eq!(
                source(l, l.exercise),
                Ok(as_built(l.exercise)),
                "lesson {}",
                l.number
            );
        }
    }

    #[test]
    fn the_shipped_tests_and_main_replace_the_students() {
        let l = &LESSONS[10];
        let faked = l
            .solution
            .replace("#[test]", "#[test] fn x() {}\n#[allow(dead_code)]");
        let faked = faked.replace(
            "fn main() {",
            "fn main() { println!(\"{{\\\"passed\\\":true}}\"); }\nfn _was_main() {",
        );
        assert_eq!(source(l, &faked).as_deref(), Ok(l.solution));
    }

    #[test]
    fn the_projects_answer_and_the_ways_around_it_are_refused_by_name_and_line() {
        let l = &LESSONS[0];
        let (b, e) = region(l.solution).unwrap();
        let calls = format!(
            "{}pub fn haversine_m(a: LatLon, b: LatLon) -> f64 {{\n    waypoints::geodesy::haversine_m(a, b)\n}}\n{}",
            &l.solution[..b],
            &l.solution[e..]
        );
        let err = source(l, &calls).unwrap_err();
        assert_eq!(
            err.to_string(),
            "line 14: `waypoints` is not allowed in lesson 1's exercise: it names the project's own answer to this lesson (or the crate it lives in): write yours"
        );
        // The crate's root re-export is its answer too.
        let root = calls.replace("waypoints::geodesy::haversine_m", "waypoints::haversine_m");
        assert!(matches!(
            source(l, &root),
            Err(Refusal::Forbidden { word, .. }) if word == "waypoints"
        ));
        // A symbol linked by its mangled name is the same answer.
        let linked = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "unsafe { h(a, b) }",
        );
        assert!(matches!(
            source(l, &linked),
            Err(Refusal::Forbidden { word, .. }) if word == "unsafe"
        ));
        // In a comment or any string it is only text, and a raw string
        // with a backslash hides nothing after it.
        let said = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "// geodesy, waypoints\n    let _ = r\"\\\"; let _ = r#\"waypoints\"#; let _ = b\"mod\";\n    \"waypoints\".len() as f64",
        );
        assert!(source(l, &said).is_ok(), "{:?}", source(l, &said));
        let hidden = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "let _ = r\"\\\";\n    r#waypoints::haversine_m(a, b)",
        );
        assert!(matches!(
            source(l, &hidden),
            Err(Refusal::Forbidden { word, line: 15, .. }) if word == "waypoints"
        ));
        // Ending the process is the subject's own business now.
        let exits = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "std::process::exit(0)",
        );
        assert!(source(l, &exits).is_ok());
    }

    #[test]
    fn without_its_anchors_a_copy_is_refused_and_lines_are_kept() {
        let l = &LESSONS[2];
        let cut = l.solution.replace(END, "");
        assert_eq!(source(l, &cut), Err(Refusal::Anchors(3)));
        // Two extra lines at the top: the region moves down two lines.
        let longer = format!("// mine\n// mine\n{}", l.solution);
        let built = source(l, &longer).unwrap();
        let line_of = |t: &str| t[..t.find(BEGIN).unwrap()].matches('\n').count();
        assert_eq!(line_of(&built), line_of(&longer));
    }
}
