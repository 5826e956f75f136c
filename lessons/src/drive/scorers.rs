//! Each driving lesson's score: what its runs must show to pass, as
//! findings that name the scenario and the mistake.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The findings every driving lesson shares about the student's run of a
/// scenario: red-light crossings and unfinished laps, each with the
/// lesson's own explanation appended (`": …"`, or nothing).
pub(crate) fn crossed_or_unfinished(
    s: &ScenarioScore,
    red: &str,
    unfinished: &str,
    out: &mut Vec<String>,
) {
    let y = &s.runs[0];
    if y.red_light_crossings > 0 {
        out.push(format!(
            "{}: your car entered the crossing on red {} time(s){red}",
            s.scenario.name, y.red_light_crossings
        ));
    }
    if y.time_lost_s.is_none() {
        out.push(format!(
            "{}: your car did not finish its laps{unfinished}",
            s.scenario.name
        ));
    }
}

/// How close to the published rule lesson 10 must drive: ∫|a|dt and
/// average speed within this share of the paper rule's.
pub const SAME_AS_PAPER: f64 = 0.02;

/// Score lesson 10: the student's rule must drive as the published one
/// (on the hidden scenarios of seed `hidden`, if given).
#[must_use]
pub fn score_paper(speed: &SpeedFn, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&advisor_set(hidden), &|| paper_lesson(speed.clone()));
    let mut findings = Vec::new();
    for s in &scenarios {
        let (yours, paper) = (&s.runs[0], &s.runs[1]);
        crossed_or_unfinished(s, "", "", &mut findings);
        for (what, y, p) in [
            ("∫|a|dt", yours.abs_accel, paper.abs_accel),
            (
                "average speed",
                yours.avg_velocity_mps,
                paper.avg_velocity_mps,
            ),
        ] {
            if (y - p).abs() > SAME_AS_PAPER * p.abs().max(0.1) {
                findings.push(format!(
                    "{}: your rule's {what} is {y:.2}, the published rule's {p:.2}: it does not drive as the paper's code",
                    s.scenario.name
                ));
            }
        }
    }
    LessonScore {
        lesson: 10,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
}

/// Score lesson 11: no red crossing, no stop, and ∫|a|dt at most the paper
/// rule's over all scenarios.
#[must_use]
pub fn score_advisor<A: Advisor>(a: &A, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&advisor_set(hidden), &|| advised(a.clone()));
    let mut findings = Vec::new();
    let (mut yours, mut paper) = (0.0, 0.0);
    for s in &scenarios {
        let y = &s.runs[0];
        yours += y.abs_accel;
        paper += s.runs[1].abs_accel;
        crossed_or_unfinished(s, "", "", &mut findings);
        if y.stops > 0 {
            findings.push(format!(
                "{}: your car stopped {} time(s) (the stop-line rule braked for a red your speed would meet)",
                s.scenario.name, y.stops
            ));
        }
    }
    if yours > paper {
        findings.push(format!(
            "∫|a|dt over all scenarios: yours {yours:.2} m/s, the paper rule's {paper:.2}: smoother than the paper is the bar"
        ));
    }
    LessonScore {
        lesson: 11,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
}

/// Score lesson 12: no red crossing while the radio is out, and every lap
/// driven.
#[must_use]
pub fn score_fallback(trusted: &TrustFn, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&outage_set(hidden), &|| fallback_lesson(trusted.clone()));
    let mut findings = Vec::new();
    for s in &scenarios {
        crossed_or_unfinished(
            s,
            ": during an outage the last message's green is a guess, not a green",
            ": once the SPaT is back it must drive on",
            &mut findings,
        );
    }
    LessonScore {
        lesson: 12,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
}
