//! `station lesson run N`: the copy judged (the shipped exercise with the
//! student's region put in), its tests, then a driving lesson's scenarios.

use super::exec::{indent, listed_tests, nonce, output_with_input, run_tests, RUN_LIMIT};
use super::jail::Jail;
use super::node_run::node;
use super::package::build;
use super::work::{
    default_dir, lesson, now_unix, text_hash, write_if_changed, Progress, Work, VERDICT_DIR,
};
use anyhow::{Context, Result};
use lessons::catalogue::{Kind, Lesson, LESSONS};
use lessons::drive::LessonScore;
use std::fmt::Write as _;
use std::path::Path;

/// The outcome of `run`.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub passed: bool,
    pub report: String,
}

/// Judge the copy of lesson `n` in the default work folder as `run` does
/// (the shipped tests, the station's scenarios), recording nothing:
/// whether it passes, and the report. What unlocks a real car.
pub fn judge(n: u8) -> Result<(bool, String)> {
    let l = lesson(n)?;
    let work = Work::open(&default_dir())?;
    let mut report = String::new();
    let plots = std::env::temp_dir().join(format!("station-judge-{}-l{n:02}", std::process::id()));
    let passed = check_copy(
        &work,
        l,
        Some(&plots),
        &mut Progress::default(),
        &mut report,
    )?;
    let _ = std::fs::remove_dir_all(&plots);
    Ok((passed, report))
}

/// `station lesson run N`.
pub fn run(work: &Work, n: u8, out_dir: Option<&Path>) -> Result<Outcome> {
    let l = lesson(n)?;
    let mut state = work.state()?;
    let progress = state.lessons.entry(n).or_default();
    progress.attempts += 1;
    progress.first_attempt_unix.get_or_insert_with(now_unix);
    let mut report = format!("lesson {n}: {}\n", l.title);
    let text = std::fs::read_to_string(work.file(l))
        .with_context(|| format!("reading {}", work.file(l).display()))?;
    let outcome = check_copy(work, l, out_dir, progress, &mut report);
    let passed = matches!(outcome, Ok(true));
    if passed {
        progress.passed_hash = Some(text_hash(&text));
        if !progress.passed {
            progress.passed = true;
            progress.first_pass_unix = Some(now_unix());
        }
    }
    work.save(&state)?;
    outcome?;
    if passed {
        let next = if usize::from(n) < LESSONS.len() {
            format!("next: lesson {}", n + 1)
        } else {
            "that was the last lesson: `station lesson grade` is the instructor's".to_owned()
        };
        let _ = writeln!(
            report,
            "passed. `station lesson solution {n}` shows the instructor's solution; {next}"
        );
    } else {
        let _ = writeln!(report, "not yet: `station lesson hint {n}` gives a hint");
    }
    Ok(Outcome { passed, report })
}

pub(super) fn check_copy(
    work: &Work,
    l: &Lesson,
    out_dir: Option<&Path>,
    progress: &mut Progress,
    report: &mut String,
) -> Result<bool> {
    let bin = l.bin();
    let copy = work.file(l);
    let text =
        std::fs::read_to_string(&copy).with_context(|| format!("reading {}", copy.display()))?;
    match lessons::verdict::source(l, &text) {
        Ok(src) => write_if_changed(&work.dir.join(VERDICT_DIR).join(l.file), &src)?,
        Err(why) => {
            let _ = writeln!(report, "{}: {why}", copy.display());
            return Ok(false);
        }
    }
    let jail = Jail::none();
    let exe = match build(&jail, &work.dir, &bin, true)? {
        Ok(exe) => exe,
        Err(errors) => {
            // The judged source keeps the copy's lines: name the copy.
            let errors = errors.replace(&format!("{VERDICT_DIR}/"), "");
            let _ = writeln!(report, "{} does not compile:\n{errors}", copy.display());
            return Ok(false);
        }
    };
    let t = run_tests(&jail, &exe)?;
    let shipped = listed_tests(&jail, &exe)?;
    let total = t.passed + t.failed;
    if progress.best_tests.is_none_or(|(p, _)| t.passed > p) {
        progress.best_tests = Some((t.passed, total));
    }
    let _ = writeln!(report, "tests: {} of {total} pass", t.passed);
    for (name, said) in &t.failures {
        let _ = writeln!(
            report,
            "  {name} failed:\n{}",
            indent(said.trim_end(), "    ")
        );
    }
    if t.failed > 0 || total == 0 {
        return Ok(false);
    }
    if t.passed != shipped {
        let _ = writeln!(
            report,
            "the run reported {} of the {shipped} shipped tests: did the code end the run early?",
            t.passed
        );
        return Ok(false);
    }
    let plots = out_dir.map_or_else(|| work.dir.join("out").join(l.bin()), Path::to_path_buf);
    match l.kind {
        Kind::Unit => Ok(true),
        Kind::Driving => {
            let score = drive(&jail, &work.dir, &l.bin(), l, Some(&plots), None, report)?
                .filter(|s| s.passed)
                .map(|s| total_abs_accel(&s));
            if let Some(total) = score {
                if progress.best_abs_accel.is_none_or(|b| total < b) {
                    progress.best_abs_accel = Some(total);
                }
            }
            Ok(score.is_some())
        }
        Kind::Node => node(&jail, &work.dir, &l.bin(), report),
    }
}

/// Drive binary `bin`'s scenarios (the hidden ones of seed `hidden`, if
/// given) and plot them into `plots`; the harness's score, if it gave a
/// complete one.
pub(super) fn drive(
    jail: &Jail,
    dir: &Path,
    bin: &str,
    l: &Lesson,
    plots: Option<&Path>,
    hidden: Option<u64>,
    report: &mut String,
) -> Result<Option<LessonScore>> {
    let exe = match build(jail, dir, bin, false)? {
        Ok(exe) => exe,
        Err(errors) => {
            let _ = writeln!(report, "does not build:\n{errors}");
            return Ok(None);
        }
    };
    // The run's own word: only the harness's complete report says it back.
    let nonce = nonce();
    let input = match hidden {
        Some(seed) => format!("{nonce}\nhidden {seed}\n"),
        None => format!("{nonce}\n"),
    };
    let out = output_with_input(
        jail.command(&exe).arg("score"),
        RUN_LIMIT,
        Some(input.as_bytes()),
    )
    .with_context(|| format!("running {}", exe.display()))?;
    let Some(out) = out else {
        let _ = writeln!(
            report,
            "the scenarios did not finish within {} s: does your driver loop for ever?",
            RUN_LIMIT.as_secs()
        );
        return Ok(None);
    };
    if !out.status.success() {
        let _ = writeln!(
            report,
            "the scenarios did not run:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        return Ok(None);
    }
    let score = serde_json::from_slice::<LessonScore>(&out.stdout)
        .ok()
        .filter(|s| s.nonce == nonce && s.lesson == l.number && !s.scenarios.is_empty());
    let Some(score) = score else {
        let _ = writeln!(
            report,
            "the scenarios did not report: the station's harness scores a run and says so itself (did the code end the run early or print to stdout?)"
        );
        return Ok(None);
    };
    tell(&score, l, plots, report)?;
    Ok(Some(score))
}

/// The score's table, its composite, each scenario's plots (into
/// `plots`) and the harness's findings, into `report`.
fn tell(score: &LessonScore, l: &Lesson, plots: Option<&Path>, report: &mut String) -> Result<()> {
    let _ = writeln!(report, "{}", score_table(score));
    if let Some(c) = score.composite {
        let f = |x: Option<f64>| x.map_or_else(|| "failed".to_owned(), |v| format!("{v:.1}"));
        let _ = writeln!(
            report,
            "composite (∫|a|dt + energy Wh + time lost / 10, lower is better): yours {}, paper {}, glide {}",
            f(c.yours),
            f(c.paper),
            f(c.glide)
        );
    }
    for (i, s) in score.scenarios.iter().enumerate() {
        let Some(plots) = plots else { break };
        let files = crate::plot::lesson_scenario(
            plots,
            &format!("scenario-{}", i + 1),
            &format!("lesson {}: {}", l.number, s.scenario.name),
            s,
        )?;
        let _ = writeln!(
            report,
            "  plots: {}",
            files
                .iter()
                .map(|f| f.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    for f in &score.findings {
        let _ = writeln!(report, "  {f}");
    }
    Ok(())
}

/// A score's ∫|a|dt over its scenarios, the student's runs.
pub(super) fn total_abs_accel(score: &LessonScore) -> f64 {
    score.scenarios.iter().map(|s| s.runs[0].abs_accel).sum()
}

/// The scores as a table: one row per scenario and driver.
#[must_use]
pub fn score_table(score: &LessonScore) -> String {
    let mut s = format!(
        "{:<32} {:<6} {:>5} {:>5} {:>8} {:>7} {:>9}\n",
        "scenario", "driver", "red", "stops", "∫|a|dt", "v m/s", "lost s"
    );
    for sc in &score.scenarios {
        for r in &sc.runs {
            let _ = writeln!(
                s,
                "{:<32} {:<6} {:>5} {:>5} {:>8.2} {:>7.2} {:>9}",
                sc.scenario.name,
                r.driver,
                r.red_light_crossings,
                r.stops,
                r.abs_accel,
                r.avg_velocity_mps,
                r.time_lost_s
                    .map_or_else(|| "unfinished".to_owned(), |t| format!("{t:.1}"))
            );
        }
    }
    s
}
