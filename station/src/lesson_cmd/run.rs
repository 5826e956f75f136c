//! `station lesson run N`: the copy judged (the shipped exercise with the
//! student's region put in), its tests, then a driving lesson's scenarios.

use super::decide::{decide, reference_exe};
use super::exec::{indent, run_tests};
use super::grade::fresh_seed;
use super::jail::Jail;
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
pub fn lesson_verdict(n: u8) -> Result<(bool, String)> {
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

/// The jail a student's own run uses: the sandbox where this machine can
/// make one (a pass unlocks a real car), else limits alone.
fn own_jail() -> Jail {
    if Jail::available() {
        // Nothing of the machine is bound for a subject but its own exe.
        Jail::sandbox(&[], &[]).unwrap_or_else(|_| Jail::none())
    } else {
        Jail::none()
    }
}

pub(super) fn check_copy(
    work: &Work,
    l: &Lesson,
    out_dir: Option<&Path>,
    progress: &mut Progress,
    report: &mut String,
) -> Result<bool> {
    let bin = work.bin(l);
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
    let builder = Jail::none();
    // The project's answers build (once) while the student's program does.
    let reference = std::thread::scope(|s| {
        let reference = s.spawn(|| reference_exe(l));
        let exe = build(&builder, &work.dir, &bin, false);
        (reference.join(), exe)
    });
    let exe = match reference.1? {
        Ok(exe) => exe,
        Err(errors) => {
            // The judged source keeps the copy's lines: name the copy.
            let errors = errors.replace(&format!("{VERDICT_DIR}/"), "");
            let _ = writeln!(report, "{} does not compile:\n{errors}", copy.display());
            return Ok(false);
        }
    };
    let reference = reference
        .0
        .map_err(|_| anyhow::anyhow!("building the project's answers panicked"))??;
    // The ROS lesson's node needs the network its RSU is on: on the
    // student's own account, as the node it is (`grade` sandboxes it
    // with its RSU and master inside).
    let jail = if l.kind == Kind::Node {
        Jail::none()
    } else {
        own_jail()
    };
    let seed = fresh_seed();
    // The shipped tests build and run (feedback) while the station judges.
    let mut feedback = String::new();
    let mut best_tests = progress.best_tests;
    let (passed, tests) = std::thread::scope(|s| {
        let tests = s.spawn(|| your_tests(&builder, work, &bin, &mut best_tests, &mut feedback));
        let passed = verdict(
            work, l, &jail, &exe, &reference, seed, out_dir, progress, report,
        );
        (passed, tests.join())
    });
    let passed = passed?;
    tests.map_err(|_| anyhow::anyhow!("running your tests panicked"))??;
    progress.best_tests = best_tests;
    report.push_str(&feedback);
    Ok(passed)
}

/// The station's verdict on the built program `exe` (and the plots and
/// best figures of a driving lesson).
#[allow(clippy::too_many_arguments)]
fn verdict(
    work: &Work,
    l: &Lesson,
    jail: &Jail,
    exe: &Path,
    reference: &Path,
    seed: u64,
    out_dir: Option<&Path>,
    progress: &mut Progress,
    report: &mut String,
) -> Result<bool> {
    let d = decide(jail, l, exe, reference, seed, None, report)?;
    if let Some(score) = &d.score {
        let plots = out_dir.map_or_else(|| work.dir.join("out").join(l.bin()), Path::to_path_buf);
        tell(score, l, Some(&plots), report)?;
        if d.passed {
            let total = total_abs_accel(score);
            if progress.best_abs_accel.is_none_or(|b| total < b) {
                progress.best_abs_accel = Some(total);
            }
        }
    }
    Ok(d.passed)
}

/// The shipped tests in the student's build: feedback, never the verdict.
fn your_tests(
    jail: &Jail,
    work: &Work,
    bin: &str,
    best_tests: &mut Option<(u32, u32)>,
    report: &mut String,
) -> Result<()> {
    // A copy that does not compile says so in the verdict's build.
    let Ok(exe) = build(jail, &work.dir, bin, true)? else {
        return Ok(());
    };
    let t = run_tests(jail, &exe)?;
    let total = t.passed + t.failed;
    if best_tests.is_none_or(|(p, _)| t.passed > p) {
        *best_tests = Some((t.passed, total));
    }
    let _ = writeln!(
        report,
        "your tests (the lesson's, as feedback; the verdict is the station's): {} of {total} pass",
        t.passed
    );
    for (name, said) in t.failures.iter().take(3) {
        let _ = writeln!(
            report,
            "  {name} failed:\n{}",
            indent(said.trim_end(), "    ")
        );
    }
    Ok(())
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
