//! `station lesson check`, the maintainer's checker: every shipped
//! exercise compiles and fails its tests; every solution passes its tests,
//! its run (scenarios, node) and clippy; and every mutant of every
//! solution's exercise region ([`super::mutants`]) fails what the station
//! judges a lesson by, or the survivor is named.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use lessons::catalogue::{Lesson, LESSONS};

use super::decide::{decide, judged, reference_exe};
use super::grade::fresh_seed;
use super::jail::Jail;
use super::mutants::{mutants, Mutant};
use super::package::{build, build_bins, cargo_sub, write_package, Built};
use super::work::write_if_changed;

/// The station's verdict on program `exe` of lesson `l`: whether it
/// passes, and why not.
fn verdict_of(l: &Lesson, exe: &Path, reference: &Path) -> Result<(bool, String)> {
    let mut said = String::new();
    let d = decide(
        &Jail::none(),
        l,
        exe,
        reference,
        fresh_seed(),
        None,
        &mut said,
    )?;
    Ok((d.passed, if d.reason.is_empty() { said } else { d.reason }))
}

/// The checker's report and whether all held. `mutate`: also the
/// mutation pass, of the lessons `only` (empty: all).
pub fn check(dir: &Path, mutate: bool, only: &[u8]) -> Result<(String, bool)> {
    // The package names its programs by absolute paths.
    let dir = &std::path::absolute(dir).with_context(|| format!("{}", dir.display()))?;
    let root = lessons::checkout().join("lessons");
    let src = dir.join("src");
    std::fs::create_dir_all(&src).with_context(|| format!("creating {}", src.display()))?;
    // Each as the station builds a student's copy.
    let mut bins = Vec::new();
    for l in &LESSONS {
        for (bin, text) in [
            (format!("e{:02}", l.number), l.exercise),
            (format!("s{:02}", l.number), l.solution),
        ] {
            let file = src.join(format!("{bin}.rs"));
            write_if_changed(&file, &judged(l, text))?;
            bins.push((bin, file));
        }
    }
    std::fs::create_dir_all(dir.join("mistakes"))
        .with_context(|| format!("creating {}", dir.display()))?;
    let mistakes = super::mistakes::write_all(&dir.join("mistakes"))?;
    for (bin, file, _) in &mistakes {
        bins.push((bin.clone(), file.clone()));
    }
    write_package(dir, "lesson-check", &bins)?;
    // One build of every program; then each is judged alone.
    let jail = Jail::none();
    let mut built = build_bins(&jail, dir, &[], false)?;
    let mut s = String::new();
    let mut ok = true;
    for l in &LESSONS {
        let (line, held) = check_lesson(l, &root, &mut built, &mistakes)?;
        ok &= held;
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

/// Each lesson needs this many typical mistakes, every one caught.
pub const MISTAKES_PER_LESSON: usize = 3;

/// Lesson `l`'s line of the checker: its exercise fails the station's
/// verdict, its solution passes it, its main is the exercise's, and each
/// of its typical mistakes fails it (at least [`MISTAKES_PER_LESSON`]).
fn check_lesson(
    l: &Lesson,
    root: &Path,
    built: &mut Built,
    mistakes: &[(String, std::path::PathBuf, super::mistakes::Mistake)],
) -> Result<(String, bool)> {
    let reference = reference_exe(l, None)?;
    let mut ok = true;
    let mut line = format!("{:>2} {:<44}", l.number, l.title);
    for (bin, want_pass) in [
        (format!("e{:02}", l.number), false),
        (format!("s{:02}", l.number), true),
    ] {
        let (said, held) = match built.take(&bin) {
            Err(e) => (
                format!("{bin} does not compile: {}", e.lines().next().unwrap_or("")),
                false,
            ),
            Ok(exe) => {
                let (passed, why) = verdict_of(l, &exe, &reference)?;
                let said = match (want_pass, passed) {
                    (true, true) => "passes".to_owned(),
                    (false, false) => "fails as shipped".to_owned(),
                    (true, false) => format!("FAILS: {why}"),
                    (false, true) => "PASSES AS SHIPPED".to_owned(),
                };
                (format!("{bin} {said}"), passed == want_pass)
            }
        };
        ok &= held;
        let _ = write!(line, "  {said}");
    }
    // The verdict is built from the exercise around a region: the
    // solution must be judged by the same main.
    if let Some(why) = differ_outside_region(root, l)? {
        ok = false;
        let _ = write!(line, "  FAILS: {why}");
    }
    let mut caught = 0;
    for (bin, _, m) in mistakes.iter().filter(|(_, _, m)| m.lesson == l.number) {
        let passed = match built.take(bin) {
            Err(_) => false,
            Ok(exe) => verdict_of(l, &exe, &reference)?.0,
        };
        if passed {
            ok = false;
            let _ = write!(line, "\n    MISTAKE PASSES: {}", m.what);
        } else {
            caught += 1;
        }
    }
    let _ = write!(line, "  mistakes caught: {caught}");
    if caught < MISTAKES_PER_LESSON {
        ok = false;
        let _ = write!(line, " (FEWER THAN {MISTAKES_PER_LESSON})");
    }
    Ok((line, ok))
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
    /// Failed by the station's verdict.
    by_run: usize,
    survivors: Vec<Mutant>,
    seconds: f64,
}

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
        "\nmutants of the solutions' exercise regions (each must fail the station's verdict):\n{:>2} {:<36} {:>7} {:>8} {:>8} {:>9} {:>6}\n",
        "", "lesson", "mutants", "unviable", "by judge", "survivors", "s"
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
            "{:>2} {:<36} {:>7} {:>8} {:>8} {:>9} {:>6.0}",
            l.number,
            truncate(l.title, 36),
            t.mutants,
            t.unviable,
            t.by_run,
            t.survivors.len(),
            t.seconds
        );
        for m in &t.survivors {
            let _ = writeln!(
                survivors,
                "SURVIVED: lessons/solutions/{} {m}: the station's verdict passes it",
                l.file
            );
        }
        total.mutants += t.mutants;
        total.unviable += t.unviable;
        total.by_run += t.by_run;
        total.survivors.extend(t.survivors);
        total.seconds += t.seconds;
    }
    let _ = writeln!(
        s,
        "{:>2} {:<36} {:>7} {:>8} {:>8} {:>9} {:>6.0}\n{survivors}",
        "",
        "all",
        total.mutants,
        total.unviable,
        total.by_run,
        total.survivors.len(),
        total.seconds
    );
    Ok((s, total.survivors.is_empty()))
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

/// One lesson's mutation pass: its package, its solution, what it is
/// held to.
struct Mutating<'a> {
    dir: &'a Path,
    l: &'static Lesson,
    source: &'a str,
    file: std::path::PathBuf,
    bin: String,
    jail: Jail,
    /// A lesson of the student's own design (the advisor, the capstone)
    /// has no answer to compare with: a mutant that still drives as well
    /// is an advisor too, unless the lesson's tests (its stated rules)
    /// tell it apart.
    by_tests: bool,
}

/// A mutant being judged on its own thread.
type Judging = (Mutant, std::thread::JoinHandle<Result<bool>>);

impl Mutating<'_> {
    /// The verdict on `m` (judged on its thread), its tests asked where
    /// the verdict has no answer to compare with; tallied.
    fn settle(&self, t: &mut Tally, (m, verdict): Judging) -> Result<()> {
        let mut passes = verdict
            .join()
            .map_err(|_| anyhow::anyhow!("a mutant's verdict panicked"))??;
        if passes && self.by_tests {
            write_if_changed(&self.file, &judged(self.l, &m.apply(self.source)))?;
            if let Ok(tests) = build(&self.jail, self.dir, &self.bin, true)? {
                passes = super::exec::run_tests(&self.jail, &tests)?.failed == 0;
            }
        }
        if passes {
            t.survivors.push(m);
        } else {
            t.by_run += 1;
        }
        Ok(())
    }
}

/// Build and judge every mutant of lesson `l`'s solution `source`. Each
/// mutant is built while the one before it is judged: the compiler on
/// one core, the verdict's runs on the other.
fn mutate_lesson(dir: &Path, l: &'static Lesson, source: &str) -> Result<Tally> {
    let start = Instant::now();
    let bin = format!("m{:02}", l.number);
    let pass = Mutating {
        dir,
        l,
        source,
        file: dir.join("src").join(format!("{bin}.rs")),
        bin,
        jail: Jail::none(),
        by_tests: super::cases::for_lesson(l.number, 0).is_none(),
    };
    let all = mutants(source).map_err(anyhow::Error::msg)?;
    // The solution itself first: what a mutant's run is held to.
    write_if_changed(&pass.file, &judged(l, source))?;
    let reference = reference_exe(l, None)?;
    build(&pass.jail, dir, &pass.bin, false)?
        .map_err(|e| anyhow::anyhow!("the solution does not compile: {e}"))?;
    let mut t = Tally {
        mutants: all.len(),
        ..Tally::default()
    };
    let mut judging: Option<Judging> = None;
    for (k, m) in all.into_iter().enumerate() {
        write_if_changed(&pass.file, &judged(l, &m.apply(source)))?;
        let built = build(&pass.jail, dir, &pass.bin, false)?;
        if let Some(j) = judging.take() {
            pass.settle(&mut t, j)?;
        }
        let Ok(exe) = built else {
            t.unviable += 1;
            continue;
        };
        // Its own copy: the next build replaces the package's program.
        let copy = dir.join(format!("{}-judged-{}", pass.bin, k % 2));
        std::fs::copy(&exe, &copy).with_context(|| format!("copying {}", exe.display()))?;
        let reference = reference.clone();
        judging = Some((
            m,
            std::thread::spawn(move || verdict_of(l, &copy, &reference).map(|(p, _)| p)),
        ));
    }
    if let Some(j) = judging.take() {
        pass.settle(&mut t, j)?;
    }
    // Leave the solution in place: the next check starts from it.
    write_if_changed(&pass.file, &judged(l, source))?;
    t.seconds = start.elapsed().as_secs_f64();
    Ok(t)
}
