//! The student's commands beside `run`: list, hint, reset, solution, and
//! the self-reported progress report.

use super::work::{lesson, Work};
use anyhow::{bail, Context, Result};
use lessons::catalogue::LESSONS;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// `station lesson list`.
pub fn list(work: &Work) -> Result<String> {
    let rows = work.progress()?;
    let mut s = format!(
        "{:>2}  {:<50} {:>4}  {:<8} {:>8} {:>9}\n",
        "#", "lesson", "min", "state", "tests", "∫|a|dt"
    );
    for (l, p) in &rows {
        let st = p.state_name();
        let _ = writeln!(
            s,
            "{:>2}  {:<50} {:>4}  {:<8} {:>8} {:>9}",
            l.number,
            l.title,
            l.minutes,
            st,
            p.best_tests
                .map_or_else(String::new, |(a, b)| format!("{a}/{b}")),
            p.best_abs_accel
                .map_or_else(String::new, |a| format!("{a:.2}"))
        );
    }
    let total: u32 = LESSONS.iter().map(|l| l.minutes).sum();
    let _ = writeln!(
        s,
        "{} of {} passed; {total} minutes in all. Your copies: {}",
        rows.iter().filter(|(_, p)| p.passed).count(),
        LESSONS.len(),
        work.dir.display()
    );
    Ok(s)
}

/// `station lesson hint N`: the next hint (all of them once seen).
pub fn hint(work: &Work, n: u8) -> Result<String> {
    let l = lesson(n)?;
    let mut state = work.state()?;
    let p = state.lessons.entry(n).or_default();
    p.hints_shown = (p.hints_shown + 1).min(l.hints.len());
    let shown = p.hints_shown;
    work.save(&state)?;
    let mut s = format!("lesson {n}: {}\n", l.title);
    for (i, h) in l.hints.iter().take(shown).enumerate() {
        let _ = writeln!(s, "hint {}: {h}", i + 1);
    }
    if shown < l.hints.len() {
        let _ = writeln!(s, "(again for the next hint)");
    }
    Ok(s)
}

/// `station lesson reset N`: the shipped exercise back, the copy kept as
/// `<file>.bak`.
pub fn reset(work: &Work, n: u8) -> Result<String> {
    let l = lesson(n)?;
    let file = work.file(l);
    let bak = file.with_extension("rs.bak");
    if file.exists() {
        std::fs::copy(&file, &bak).with_context(|| format!("keeping {}", bak.display()))?;
    }
    std::fs::write(&file, l.exercise).with_context(|| format!("writing {}", file.display()))?;
    Ok(format!(
        "{} is the shipped exercise again (your copy: {})\n",
        file.display(),
        bak.display()
    ))
}

/// `station lesson solution N`: only once the lesson has passed.
pub fn solution(work: &Work, n: u8) -> Result<String> {
    let l = lesson(n)?;
    if !work.state()?.lessons.get(&n).is_some_and(|p| p.passed) {
        bail!("lesson {n} has not passed yet: the solution is shown once it has (`station lesson run {n}`)");
    }
    Ok(l.solution.to_owned())
}

/// One row of the instructor's report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportRow {
    /// Who the work folder is (`--student`, else the login name), so the
    /// instructor's joined files still say whose row each is.
    pub student: String,
    pub lesson: u8,
    pub title: String,
    pub passed: bool,
    pub attempts: u32,
    pub best_tests: Option<String>,
    pub best_abs_accel: Option<f64>,
    /// From the first attempt to the first pass, s.
    pub first_pass_s: Option<f64>,
}

/// Who a report is of when `--student` does not say: the login name.
#[must_use]
pub fn default_student() -> String {
    ["USER", "LOGNAME"]
        .iter()
        .find_map(|v| std::env::var(v).ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "student".to_owned())
}

/// The report's rows, every lesson, of `student`.
pub fn report_rows(work: &Work, student: &str) -> Result<Vec<ReportRow>> {
    Ok(work
        .progress()?
        .into_iter()
        .map(|(l, p)| ReportRow {
            student: student.to_owned(),
            lesson: l.number,
            title: l.title.to_owned(),
            passed: p.passed,
            attempts: p.attempts,
            best_tests: p.best_tests.map(|(a, b)| format!("{a}/{b}")),
            best_abs_accel: p.best_abs_accel,
            first_pass_s: p
                .first_pass_unix
                .zip(p.first_attempt_unix)
                .map(|(pass, first)| pass - first),
        })
        .collect())
}

/// `station lesson report`: CSV or JSON, every row naming `student`.
pub fn report(work: &Work, json: bool, student: &str) -> Result<String> {
    let rows = report_rows(work, student)?;
    if json {
        return serde_json::to_string_pretty(&rows).context("encoding the report");
    }
    let mut s = String::from(
        "student,lesson,title,passed,attempts,best_tests,best_abs_accel,first_pass_s\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "\"{}\",{},\"{}\",{},{},{},{},{}",
            r.student.replace('"', "\"\""),
            r.lesson,
            r.title.replace('"', "\"\""),
            r.passed,
            r.attempts,
            r.best_tests.unwrap_or_default(),
            r.best_abs_accel
                .map_or_else(String::new, |a| format!("{a:.3}")),
            r.first_pass_s
                .map_or_else(String::new, |t| format!("{t:.0}"))
        );
    }
    Ok(s)
}
