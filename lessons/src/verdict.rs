//! The source a lesson's verdict is built from: the shipped exercise, with
//! the student's exercise region (between `// ANCHOR: exercise` and
//! `// ANCHOR_END: exercise`) in place of its own. Everything else (the
//! `use` lines, `main`, the tests) is the station's: a student who deletes,
//! edits or replaces the shipped tests, or writes a `main` that prints a
//! verdict, changes nothing. The region is checked first: it may not reach
//! what ends or steers the process (exit, the environment, files, macros
//! that would rewrite the shipped tests) nor the project's own answer to
//! the lesson (waypoints' haversine in lesson 1, say); a refusal names the
//! word, its line and why.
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
    #[error("line {line}: `{word}` is not allowed in lesson {lesson}'s exercise: {why}")]
    Forbidden {
        lesson: u8,
        line: usize,
        word: String,
        why: &'static str,
    },
}

/// What no exercise region of a unit or driving lesson may name: ways to
/// end or steer the process, reach files, the environment or the network,
/// or rewrite the shipped tests.
const PROCESS: &[&str] = &[
    "process",
    "exit",
    "abort",
    "env",
    "fs",
    "io",
    "os",
    "net",
    "unsafe",
    "extern",
    "macro_rules",
    "include",
    "include_str",
    "include_bytes",
    "asm",
    "global_asm",
    "mod",
    "path",
    "Command",
    "File",
    "stdout",
    "stderr",
    "stdin",
    "set_var",
    "remove_var",
    "thread",
    "spawn",
    "TcpStream",
    "TcpListener",
    "UdpSocket",
    // The project's own ways out of the process: ROS nodes, the light
    // board's link, files it reads and writes.
    "node",
    "ros",
    "rosrust",
    "ros_glue",
    "light_link",
    "yaml",
    "write_atomic",
    "state_file",
    "keyfile",
    "journal",
    // The work package depends on the station only for its features.
    "station",
];
const PROCESS_WHY: &str =
    "an exercise computes its answer; it does not end, steer or look outside the process, nor rewrite the tests";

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
fn answers(lesson: u8) -> &'static [&'static str] {
    match lesson {
        1 | 2 => &[
            "waypoints",
            "geodesy",
            "initial_bearing_deg",
            "LocalFrame",
            "to_enu",
            "to_geo",
            "Route",
            "Polyline",
        ],
        3 => &[
            "waypoints",
            "route",
            "Route",
            "LaneRoute",
            "Polyline",
            "Tracker",
            "next_stop_index",
            "project_onto",
        ],
        4 => &[
            "waypoints",
            "record",
            "Recorder",
            "RecorderConfig",
            "kalman",
            "journal",
        ],
        5..=7 => &[
            "rsu",
            "Controller",
            "controller",
            "Light",
            "snapshot",
            "GroupTiming",
            "PlanConfig",
            "fixed",
        ],
        10 | 11 => &[
            "vehicle",
            "lessons",
            "paper",
            "PaperRule",
            "glide",
            "Glide",
            "Driver",
            "DriverKind",
        ],
        12 => &[
            "vehicle",
            "lessons",
            "LightInput",
            "view",
            "conservative",
            "Driver",
            "DriverKind",
        ],
        9 => &[
            "vehicle", "lessons", "metrics", "drives", "Running", "figures", "energy",
        ],
        13 => &["rsu", "SignalPlan", "PlanConfig", "PlanError"],
        14 => &["rsu", "auth", "Verifier", "timely", "Rejection"],
        15 => &["vehicle", "following", "Leader"],
        16 => CAPSTONE_ANSWERS,
        17 => &[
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
        _ => &[],
    }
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

/// `text` with comments, string and char literals blanked (newlines kept),
/// so only code is looked at.
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let rest = &text[i..];
        let skip_to = if rest.starts_with("//") {
            rest.find('\n').map_or(b.len(), |n| i + n)
        } else if let Some(inner) = rest.strip_prefix("/*") {
            inner.find("*/").map_or(b.len(), |n| i + 2 + n + 2)
        } else if rest.starts_with('"') {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            (j + 1).min(b.len())
        } else if rest.starts_with("'\\") || (rest.len() >= 3 && rest.as_bytes()[2] == b'\'') {
            // A char literal ('a', '\n'); a lifetime ('a) has no closing quote.
            rest[1..].find('\'').map_or(i + 1, |n| i + 1 + n + 1)
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            out.push(c);
            i += c.len_utf8();
            continue;
        };
        out.extend(
            text[i..skip_to]
                .chars()
                .map(|c| if c == '\n' { '\n' } else { ' ' }),
        );
        i = skip_to;
    }
    out
}

/// The first forbidden word in `region` (which starts at line `first_line`).
fn forbidden(lesson: &Lesson, region: &str, first_line: usize) -> Option<Refusal> {
    let code = code_only(region);
    let process = if lesson.kind == Kind::Node {
        &[][..]
    } else {
        PROCESS
    };
    for (k, line) in code.lines().enumerate() {
        for word in line.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            let why = if process.contains(&word) {
                PROCESS_WHY
            } else if answers(lesson.number).contains(&word) {
                ANSWER_WHY
            } else {
                continue;
            };
            return Some(Refusal::Forbidden {
                lesson: lesson.number,
                line: first_line + k,
                word: word.to_owned(),
                why,
            });
        }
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
    let mut out = String::with_capacity(lesson.exercise.len() + body.len());
    out.push_str(&lesson.exercise[..x_begin - BEGIN.len()]);
    // Pad so the region starts on the student's line.
    for _ in shipped_before..student_before {
        out.push('\n');
    }
    out.push_str(BEGIN);
    out.push_str(body);
    out.push_str(&lesson.exercise[x_end..]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LESSONS;

    #[test]
    fn every_solution_is_its_own_verdict_and_every_exercise_too() {
        for l in &LESSONS {
            assert_eq!(
                source(l, l.solution).as_deref(),
                Ok(l.solution),
                "lesson {}",
                l.number
            );
            assert_eq!(
                source(l, l.exercise).as_deref(),
                Ok(l.exercise),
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
    fn the_projects_answer_and_process_control_are_refused_by_name_and_line() {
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
        let exits = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "std::process::exit(0)",
        );
        assert!(matches!(
            source(l, &exits),
            Err(Refusal::Forbidden { word, .. }) if word == "process"
        ));
        // In a comment or a string it is only text.
        let said = calls.replace(
            "waypoints::geodesy::haversine_m(a, b)",
            "// geodesy, exit\n    \"process\".len() as f64",
        );
        assert!(source(l, &said).is_ok());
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
