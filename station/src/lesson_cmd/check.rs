//! `station lesson check`, the maintainer's checker: every shipped
//! exercise compiles and fails its tests; every solution passes its tests,
//! its run (scenarios, node) and clippy; and every mutant of every
//! solution's exercise region ([`super::mutants`]) fails what the station
//! judges a lesson by, or the survivor is named.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use lessons::catalogue::{Kind, Lesson, LESSONS};

use super::exec::indent;
use super::exec::{listed_tests, run_tests, run_tests_within};
use super::jail::Jail;
use super::mutants::{mutants, Mutant};
use super::node_run::node;
use super::package::{build, build_bins, cargo_sub, write_package, Built};
use super::run::drive;
use super::work::write_if_changed;

/// Whether harness `bin` passes (`want_pass`) or fails as it should: the
/// verdict, and whether it held.
fn verdict(built: &mut Built, bin: &str, want_pass: bool) -> Result<(String, bool)> {
    Ok(match built.take(bin) {
        Err(e) => (
            format!("{bin} does not compile: {}", e.lines().next().unwrap_or("")),
            false,
        ),
        Ok(exe) => {
            let t = run_tests(&Jail::none(), &exe)?;
            let passes = t.failed == 0 && t.passed > 0;
            let said = match (want_pass, passes) {
                (true, true) => "passes",
                (false, false) => "fails as shipped",
                (true, false) => "FAILS",
                (false, true) => "PASSES AS SHIPPED",
            };
            (
                format!(
                    "{bin} {said} ({} of {} tests pass)",
                    t.passed,
                    t.passed + t.failed
                ),
                passes == want_pass,
            )
        }
    })
}

/// The checker's report and whether all held. `mutate`: also the
/// mutation pass, of the lessons `only` (empty: all).
pub fn check(dir: &Path, mutate: bool, only: &[u8]) -> Result<(String, bool)> {
    let root = lessons::checkout().join("lessons");
    let mut bins = Vec::new();
    for l in &LESSONS {
        bins.push((
            format!("e{:02}", l.number),
            root.join("exercises").join(l.file),
        ));
        bins.push((
            format!("s{:02}", l.number),
            root.join("solutions").join(l.file),
        ));
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    write_package(dir, "lesson-check", &bins)?;
    // One build of every harness; then each is judged alone.
    let jail = Jail::none();
    let mut built = build_bins(&jail, dir, &[], true)?;
    let mut s = String::new();
    let mut ok = true;
    for l in &LESSONS {
        let mut line = format!("{:>2} {:<50}", l.number, l.title);
        for (bin, want_pass) in [
            (format!("e{:02}", l.number), false),
            (format!("s{:02}", l.number), true),
        ] {
            let (verdict, held) = verdict(&mut built, &bin, want_pass)?;
            ok &= held;
            let _ = write!(line, "  {verdict}");
        }
        // The verdict is built from the exercise's tests around a region:
        // the solution must be judged by the same ones.
        if let Some(why) = differ_outside_region(&root, l)? {
            ok = false;
            let _ = write!(line, "  FAILS: {why}");
        }
        // A solution must pass what `station lesson run` asks beyond tests.
        let bin = format!("s{:02}", l.number);
        let mut said = String::new();
        let beyond = match l.kind {
            Kind::Unit => None,
            Kind::Driving => {
                Some(drive(&jail, dir, &bin, l, None, None, &mut said)?.is_some_and(|s| s.passed))
            }
            Kind::Node => Some(node(&jail, dir, &bin, &mut said)?),
        };
        match beyond {
            Some(true) => line.push_str(" and its run"),
            Some(false) => {
                ok = false;
                let _ = write!(line, "; its run FAILS:\n{}", indent(&said, "    "));
            }
            None => {}
        }
        let _ = writeln!(s, "{line}");
    }
    let clean = solutions_lint_clean(&jail, dir)?;
    let _ = writeln!(
        s,
        "clippy on the solutions: {}",
        if clean {
            "clean"
        } else {
            "WARNINGS (see above)"
        }
    );
    ok &= clean;
    if mutate {
        let (table, held) = mutation_pass(&dir.join("mutants"), only)?;
        s.push_str(&table);
        ok &= held;
    }
    Ok((s, ok))
}

/// Whether clippy finds nothing in any solution (`-D warnings`).
fn solutions_lint_clean(jail: &Jail, dir: &Path) -> Result<bool> {
    let mut clippy = cargo_sub(jail, dir, "clippy");
    clippy.arg("--quiet");
    for l in &LESSONS {
        clippy.args(["--bin", &format!("s{:02}", l.number)]);
    }
    Ok(clippy
        .args(["--", "-D", "warnings"])
        .status()
        .context("running cargo clippy")?
        .success())
}

/// Where lesson `l`'s exercise and solution differ outside the exercise
/// region, if they do.
fn differ_outside_region(root: &Path, l: &Lesson) -> Result<Option<String>> {
    let read = |kind: &str| {
        let path = root.join(kind).join(l.file);
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))
    };
    let (exercise, solution) = (read("exercises")?, read("solutions")?);
    let outside = |text: &str| -> Option<(String, String)> {
        let (before, rest) = text.split_once(lessons::verdict::BEGIN)?;
        let (_, after) = rest.split_once(lessons::verdict::END)?;
        Some((before.to_owned(), after.to_owned()))
    };
    Ok(match (outside(&exercise), outside(&solution)) {
        (Some(e), Some(s)) if e == s => None,
        (Some(e), Some(s)) => Some(if e.0 == s.0 {
            "the exercise and the solution differ after the exercise region (the tests the verdict uses are the exercise's)".to_owned()
        } else {
            "the exercise and the solution differ before the exercise region".to_owned()
        }),
        _ => Some("the exercise or the solution lacks its exercise region".to_owned()),
    })
}

/// What became of one lesson's mutants.
#[derive(Debug, Default)]
struct Tally {
    mutants: usize,
    /// Do not compile (a type the swap does not fit): no verdict.
    unviable: usize,
    /// Failed by the tests.
    by_tests: usize,
    /// Passed the tests, failed by the scenarios or the node's run.
    by_run: usize,
    survivors: Vec<Mutant>,
    seconds: f64,
}

/// How long a mutant's tests may run: a mutant can turn a loop into one
/// that never ends (`+=` into `-=`); every solution's tests take well
/// under a second here.
const MUTANT_LIMIT: Duration = Duration::from_secs(10);

/// Every solution's mutants judged as the station judges a student's
/// copy: a table, and whether none survived.
fn mutation_pass(dir: &Path, only: &[u8]) -> Result<(String, bool)> {
    std::fs::create_dir_all(dir.join("src"))
        .with_context(|| format!("creating {}", dir.display()))?;
    let root = lessons::checkout().join("lessons").join("solutions");
    let bins: Vec<(String, std::path::PathBuf)> = LESSONS
        .iter()
        .map(|l| {
            let bin = format!("m{:02}", l.number);
            let file = Path::new("src").join(format!("{bin}.rs"));
            (bin, file)
        })
        .collect();
    write_package(dir, "lesson-mutants", &bins)?;
    let mut s = format!(
        "\nmutants of the solutions' exercise regions (each must fail the lesson's tests or its run):\n{:>2} {:<36} {:>7} {:>8} {:>8} {:>6} {:>9} {:>6}\n",
        "", "lesson", "mutants", "unviable", "by tests", "by run", "survivors", "s"
    );
    let mut total = Tally::default();
    let mut survivors = String::new();
    for l in LESSONS
        .iter()
        .filter(|l| only.is_empty() || only.contains(&l.number))
    {
        let path = root.join(l.file);
        let source = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let t = mutate_lesson(dir, l, &source)
            .with_context(|| format!("mutating {}", path.display()))?;
        eprintln!(
            "lesson checker: lesson {:>2}: {} mutants, {} survived ({:.0} s)",
            l.number,
            t.mutants,
            t.survivors.len(),
            t.seconds
        );
        let _ = writeln!(
            s,
            "{:>2} {:<36} {:>7} {:>8} {:>8} {:>6} {:>9} {:>6.0}",
            l.number,
            truncate(l.title, 36),
            t.mutants,
            t.unviable,
            t.by_tests,
            t.by_run,
            t.survivors.len(),
            t.seconds
        );
        for m in &t.survivors {
            let _ = writeln!(
                survivors,
                "SURVIVED: lessons/solutions/{} {m}: the lesson's tests and run pass with it",
                l.file
            );
        }
        total.mutants += t.mutants;
        total.unviable += t.unviable;
        total.by_tests += t.by_tests;
        total.by_run += t.by_run;
        total.survivors.extend(t.survivors);
        total.seconds += t.seconds;
    }
    let _ = writeln!(
        s,
        "{:>2} {:<36} {:>7} {:>8} {:>8} {:>6} {:>9} {:>6.0}\n{survivors}",
        "",
        "all",
        total.mutants,
        total.unviable,
        total.by_tests,
        total.by_run,
        total.survivors.len(),
        total.seconds
    );
    Ok((s, total.survivors.is_empty()))
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

/// Build and judge every mutant of lesson `l`'s solution `source`.
fn mutate_lesson(dir: &Path, l: &Lesson, source: &str) -> Result<Tally> {
    let start = Instant::now();
    let bin = format!("m{:02}", l.number);
    let file = dir.join("src").join(format!("{bin}.rs"));
    let all = mutants(source).map_err(anyhow::Error::msg)?;
    // The solution itself first: what a mutant's run is held to.
    write_if_changed(&file, source)?;
    let jail = Jail::none();
    let exe = build(&jail, dir, &bin, true)?
        .map_err(|e| anyhow::anyhow!("the solution does not compile: {e}"))?;
    let shipped = listed_tests(&jail, &exe)?;
    let mut t = Tally {
        mutants: all.len(),
        ..Tally::default()
    };
    for m in all {
        write_if_changed(&file, &m.apply(source))?;
        let Ok(exe) = build(&jail, dir, &bin, true)? else {
            t.unviable += 1;
            continue;
        };
        let run = run_tests_within(&jail, &exe, MUTANT_LIMIT)?;
        if run.failed > 0 || run.passed != shipped {
            t.by_tests += 1;
            continue;
        }
        let mut said = String::new();
        let passes = match l.kind {
            Kind::Unit => true,
            Kind::Driving => {
                drive(&jail, dir, &bin, l, None, None, &mut said)?.is_some_and(|s| s.passed)
            }
            Kind::Node => node(&jail, dir, &bin, &mut said)?,
        };
        if passes {
            t.survivors.push(m);
        } else {
            t.by_run += 1;
        }
    }
    // Leave the solution in place: the next check starts from it.
    write_if_changed(&file, source)?;
    t.seconds = start.elapsed().as_secs_f64();
    Ok(t)
}
