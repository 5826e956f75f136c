//! `station lesson check`, the maintainer's checker: every shipped
//! exercise compiles and fails its tests; every solution passes its tests,
//! its run (scenarios, node) and clippy; and every mutant of every
//! solution's exercise region ([`super::mutants`]) fails what the station
//! judges a lesson by, or the survivor is named.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use lessons::catalogue::{Kind, Lesson, LESSONS};

use super::decide::{as_built, decide, reference_exe};
use super::grade::fresh_seed;
use super::jail::Jail;
use super::mutants::{mutants, Mutant};
use super::package::{build_bins, cargo_sub, write_package, Built};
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
            write_if_changed(&file, &as_built(l, text))?;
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
    let reference = reference_exe(l)?;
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

/// One lesson's mutants, each a program of its own in the mutation
/// package (`mNNkKKK`, beside the solution's `mNN`).
struct Plan {
    l: &'static Lesson,
    source: String,
    mutants: Vec<(Mutant, String)>,
    /// A lesson of the student's own design (the advisor, the capstone)
    /// has no answer to compare with: a mutant that still drives as well
    /// is an advisor too, unless the lesson's tests (its stated rules)
    /// tell it apart.
    by_tests: bool,
}

impl Plan {
    fn new(l: &'static Lesson) -> Result<Self> {
        let path = lessons::checkout()
            .join("lessons")
            .join("solutions")
            .join(l.file);
        let source = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let mutants = mutants(&source)
            .map_err(anyhow::Error::msg)
            .with_context(|| format!("mutating {}", path.display()))?
            .into_iter()
            .enumerate()
            .map(|(k, m)| (m, format!("m{:02}k{k:03}", l.number)))
            .collect();
        Ok(Self {
            l,
            source,
            mutants,
            by_tests: super::cases::for_lesson(l.number, 0).is_none(),
        })
    }

    fn solution_bin(&self) -> String {
        format!("m{:02}", self.l.number)
    }

    /// Its programs' sources, in `src` of the package: the solution's and
    /// each mutant's, as the station builds a student's copy.
    fn write(&self, src: &Path) -> Result<Vec<(String, std::path::PathBuf)>> {
        let mut bins = Vec::new();
        let solution = std::iter::once((self.solution_bin(), self.source.clone()));
        let wrong = self
            .mutants
            .iter()
            .map(|(m, bin)| (bin.clone(), m.apply(&self.source)));
        for (bin, text) in solution.chain(wrong) {
            let file = src.join(format!("{bin}.rs"));
            write_if_changed(&file, &as_built(self.l, &text))?;
            bins.push((bin, file));
        }
        Ok(bins)
    }

    /// The solution and every mutant built in one cargo run: cargo takes
    /// a second and more to find the project's crates fresh, once a
    /// lesson instead of once a mutant, and compiles two mutants at once.
    fn build(&self, dir: &Path) -> Result<Built> {
        let mut bins = vec![self.solution_bin()];
        bins.extend(self.mutants.iter().map(|(_, bin)| bin.clone()));
        let bins: Vec<&str> = bins.iter().map(String::as_str).collect();
        build_bins(&Jail::none(), dir, &bins, false)
    }

    /// Every mutant judged, one after another (the next lesson is built
    /// meanwhile); those that pass asked their tests where the verdict has
    /// no answer to compare with; tallied. The programs are removed after.
    fn judge(&self, dir: &Path, mut built: Built) -> Result<Tally> {
        let start = Instant::now();
        let (l, jail) = (self.l, Jail::none());
        let reference = reference_exe(l)?;
        let solution = built
            .take(&self.solution_bin())
            .map_err(|e| anyhow::anyhow!("the solution does not compile: {e}"))?;
        let mut t = Tally {
            mutants: self.mutants.len(),
            ..Tally::default()
        };
        let mut exes = vec![solution];
        let mut viable = Vec::new();
        for (m, bin) in &self.mutants {
            match built.take(bin) {
                Ok(exe) => viable.push((m, bin.as_str(), exe)),
                Err(_) => t.unviable += 1,
            }
        }
        // A verdict mostly waits on the subject's answers: several at once
        // (the ROS lesson's one at a time: its nodes share a folder).
        let workers = if l.kind == Kind::Node {
            1
        } else {
            VERDICTS_AT_ONCE
        };
        let viable_exes: Vec<&Path> = viable.iter().map(|(_, _, exe)| exe.as_path()).collect();
        let passes = each_in_parallel(&viable_exes, workers, |exe| {
            verdict_of(l, exe, &reference).map(|(p, _)| p)
        })?;
        let mut passing = Vec::new();
        for ((m, bin, exe), passes) in viable.into_iter().zip(passes) {
            if passes {
                passing.push((m, bin));
            } else {
                t.by_run += 1;
            }
            exes.push(exe);
        }
        if self.by_tests && !passing.is_empty() {
            let bins: Vec<&str> = passing.iter().map(|(_, bin)| *bin).collect();
            let mut tests = build_bins(&jail, dir, &bins, true)?;
            let mut still = Vec::new();
            for (m, bin) in passing {
                let mut passes = true;
                if let Ok(harness) = tests.take(bin) {
                    passes = super::exec::run_tests(&jail, &harness)?.failed == 0;
                    exes.push(harness);
                }
                if passes {
                    still.push((m, bin));
                } else {
                    t.by_run += 1;
                }
            }
            passing = still;
        }
        t.survivors = passing.into_iter().map(|(m, _)| m.clone()).collect();
        for exe in exes {
            forget(&exe);
        }
        t.seconds = start.elapsed().as_secs_f64();
        Ok(t)
    }
}

/// How many mutants' verdicts run at once: a driving lesson's verdict
/// waits on its subject's answers more than it computes (about 0.6 of a
/// core each, measured on lesson 16).
const VERDICTS_AT_ONCE: usize = 3;

/// `f` of every item, in order, by `workers` threads taking the next
/// item in turn; the first error, if any.
fn each_in_parallel<T: Sync, R: Send>(
    items: &[T],
    workers: usize,
    f: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done: std::sync::Mutex<Vec<Option<Result<R>>>> =
        std::sync::Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..workers.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                if let Ok(mut done) = done.lock() {
                    done[i] = Some(r);
                }
            });
        }
    });
    done.into_inner()
        .map_err(|_| anyhow::anyhow!("a verdict panicked"))?
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(anyhow::anyhow!("a verdict panicked"))))
        .collect()
}

/// Remove a built program, and cargo's copy of it in `deps/` (a mutation
/// pass builds hundreds, each rebuilt at the next pass anyway).
fn forget(exe: &Path) {
    let _ = std::fs::remove_file(exe);
    let (Some(name), Some(folder)) = (exe.file_name(), exe.parent()) else {
        return;
    };
    let prefix = format!("{}-", name.to_string_lossy());
    for deps in [folder.join("deps"), folder.to_path_buf()] {
        let Ok(entries) = std::fs::read_dir(&deps) else {
            continue;
        };
        for e in entries.filter_map(Result::ok) {
            let file = e.file_name().to_string_lossy().into_owned();
            if file.starts_with(&prefix) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// Every solution's mutants judged as the station judges a student's
/// copy: a table, and whether none survived. One package holds every
/// mutant; lesson N+1's are built while lesson N's are judged.
fn mutation_pass(dir: &Path, only: &[u8]) -> Result<(String, bool)> {
    let src = dir.join("src");
    std::fs::create_dir_all(&src).with_context(|| format!("creating {}", src.display()))?;
    let plans = LESSONS
        .iter()
        .filter(|l| only.is_empty() || only.contains(&l.number))
        .map(Plan::new)
        .collect::<Result<Vec<_>>>()?;
    let mut bins = Vec::new();
    for p in &plans {
        bins.extend(p.write(&src)?);
    }
    write_package(dir, "lesson-mutants", &bins)?;
    let tallies = std::thread::scope(|scope| -> Result<Vec<Tally>> {
        let mut tallies = Vec::new();
        let mut building = plans.first().map(|p| scope.spawn(|| p.build(dir)));
        for (i, p) in plans.iter().enumerate() {
            let built = building
                .take()
                .map(|b| {
                    b.join()
                        .map_err(|_| anyhow::anyhow!("a mutants' build panicked"))
                })
                .transpose()?
                .transpose()?
                .unwrap_or_default();
            building = plans.get(i + 1).map(|next| scope.spawn(|| next.build(dir)));
            let t = p
                .judge(dir, built)
                .with_context(|| format!("mutating lessons/solutions/{}", p.l.file))?;
            eprintln!(
                "lesson checker: lesson {:>2}: {} mutants, {} survived ({:.0} s)",
                p.l.number,
                t.mutants,
                t.survivors.len(),
                t.seconds
            );
            tallies.push(t);
        }
        Ok(tallies)
    })?;
    Ok(mutation_table(&plans, tallies))
}

/// The mutation pass's table, its survivors named; whether none survived.
fn mutation_table(plans: &[Plan], tallies: Vec<Tally>) -> (String, bool) {
    let mut s = format!(
        "\nmutants of the solutions' exercise regions (each must fail the station's verdict):\n{:>2} {:<36} {:>7} {:>8} {:>8} {:>9} {:>6}\n",
        "", "lesson", "mutants", "unviable", "by judge", "survivors", "s"
    );
    let mut total = Tally::default();
    let mut survivors = String::new();
    for (p, t) in plans.iter().zip(tallies) {
        let l = p.l;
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
    (s, total.survivors.is_empty())
}

fn truncate(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}
