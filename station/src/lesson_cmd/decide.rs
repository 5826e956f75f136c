//! One lesson's verdict, as `run` and `grade` both make it: the student's
//! subject is started beside the project's (the lesson's solution, built
//! by the station), and the station decides: a unit lesson by the
//! differential cases, a driving lesson by the station's simulator
//! calling the student's code at every step (with the differential
//! cases first where the lesson has a function), the ROS lesson by what
//! its node publishes, heard by the station's listener. The shipped tests are the student's feedback only.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

use anyhow::{Context, Result};
use lessons::catalogue::{Kind, Lesson};
use lessons::drive::LessonScore;

use super::differential::{self, Differential};
use super::jail::Jail;
use super::package::{build_bins, write_package};
use super::remote::{self, Remote, RemoteAdvisor};
use super::subject::Subject;

/// How long one call of a driving lesson may take (the in-car deadline
/// is far shorter: `STEP_DEADLINE` of the car).
pub const CALL_DEADLINE: Duration = Duration::from_secs(2);

/// What the station decided.
#[derive(Debug, Default)]
pub struct Decision {
    pub passed: bool,
    pub differential: Option<Differential>,
    pub score: Option<LessonScore>,
    /// Why it did not pass, in a line (empty: the report says).
    pub reason: String,
}

/// `text` as the station builds a student's copy of `l` (as it is, if the
/// station would refuse it: then the build or the verdict says why).
#[must_use]
pub fn as_built(l: &Lesson, text: &str) -> String {
    lessons::verdict::source(l, text).unwrap_or_else(|_| text.to_owned())
}

/// The project's answers to lesson `l`: its solution built as a subject
/// in a package of the station's own (never in a student's folder), in
/// `lesson-reference/` of the lessons' build folder ([`reference_dir`]),
/// whatever folder a grading builds students' work in: that one is
/// writable to their builds, this one never is. The first call of a
/// process builds every lesson's in one cargo run; the others find them
/// built.
///
/// # Errors
/// If it does not build: a fault of the station's.
pub fn reference_exe(l: &Lesson) -> Result<PathBuf> {
    static BUILT: Mutex<BTreeMap<u8, PathBuf>> = Mutex::new(BTreeMap::new());
    let mut built = BUILT
        .lock()
        .map_err(|_| anyhow::anyhow!("the project's answers: a build panicked"))?;
    if let Some(exe) = built.get(&l.number) {
        return Ok(exe.clone());
    }
    let dir = reference_dir();
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let bin = |n: u8| format!("r{n:02}");
    // Each solution as the station builds a student's copy (the ROS
    // lesson's with the station's main around its node).
    let src = dir.join("src");
    std::fs::create_dir_all(&src).with_context(|| format!("creating {}", src.display()))?;
    let mut bins = Vec::new();
    for l in &lessons::LESSONS {
        let text = lessons::verdict::source(l, l.solution)
            .map_err(|e| anyhow::anyhow!("the solution of lesson {}: {e}", l.number))?;
        let file = src.join(l.file);
        super::work::write_if_changed(&file, &text)?;
        bins.push((bin(l.number), file));
    }
    write_package(&dir, "lesson-reference", &bins)?;
    // Built by an earlier run of this same station: no cargo run (a no-op
    // one costs a second of a one-line edit, beside the student's build).
    if let Some(exes) = built_before(&dir, &bins) {
        for (other, exe) in lessons::LESSONS.iter().zip(exes) {
            built.insert(other.number, exe);
        }
        if let Some(exe) = built.get(&l.number) {
            return Ok(exe.clone());
        }
    }
    // A build folder of its own: cargo hashes the project's crates by the
    // package that builds them, so sharing the students' would rebuild
    // them at every switch between the two.
    let mut jail = Jail::none();
    jail.target = Some(dir.join("target"));
    let mut all = build_bins(&jail, &dir, &[], false)?;
    let mut why = String::new();
    for other in &lessons::LESSONS {
        match all.take(&bin(other.number)) {
            Ok(exe) => {
                built.insert(other.number, exe);
            }
            Err(e) if other.number == l.number => why = e,
            Err(_) => {}
        }
    }
    built.get(&l.number).cloned().ok_or_else(|| {
        anyhow::anyhow!(
            "the project's answers to lesson {} do not build:\n{why}",
            l.number
        )
    })
}

/// The folder of the project's answers' package: `lesson-reference/` of
/// the lessons' build folder.
#[must_use]
pub fn reference_dir() -> PathBuf {
    super::package::target_dir().join("lesson-reference")
}

/// The reference package `dir`'s programs for `bins`, when each is newer
/// than the station's own program (which holds the solutions and the
/// project's code), its source and the package's manifest; else `None`
/// (cargo decides).
fn built_before(dir: &Path, bins: &[(String, PathBuf)]) -> Option<Vec<PathBuf>> {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let station = modified(&std::env::current_exe().ok()?)?;
    let manifest = modified(&dir.join("Cargo.toml"))?;
    bins.iter()
        .map(|(bin, src)| {
            let exe = dir
                .join("target")
                .join(super::package::PROFILE_DIR)
                .join(bin);
            let at = modified(&exe)?;
            (at > station && at > manifest && at > modified(src)?).then_some(exe)
        })
        .collect()
}

/// Decide lesson `l` for the student's built subject `exe`: the cases of
/// `seed`, the hidden scenarios of `hidden` (if given).
///
/// # Errors
/// The station's own faults (its reference, starting a process).
pub fn decide(
    jail: &Jail,
    l: &Lesson,
    exe: &Path,
    reference: &Path,
    seed: u64,
    hidden: Option<u64>,
    report: &mut String,
) -> Result<Decision> {
    let mut d = Decision::default();
    if let Some((cases, tol)) = super::cases::for_lesson(l.number, seed) {
        let args = lessons::verdict::answer_args(l);
        let mut student = Subject::start_with(jail, exe, args)?;
        let mut project = Subject::start_with(&Jail::none(), reference, args)?;
        let diff = differential::run(&mut student, &mut project, cases, tol)?;
        report.push_str(&diff.report(seed));
        let passed = diff.passed();
        if !passed {
            d.reason = diff.smallest.as_ref().map_or_else(
                || {
                    diff.fault
                        .as_ref()
                        .map_or_else(|| "no case judged".to_owned(), ToString::to_string)
                },
                |m| {
                    format!(
                        "{}: expected {}, yours {}",
                        m.calls.last().map_or("", String::as_str),
                        m.expected,
                        m.yours
                    )
                },
            );
        }
        d.differential = Some(diff);
        if !passed {
            return Ok(d);
        }
    }
    if l.kind == Kind::Node {
        let dir = exe.parent().unwrap_or(Path::new("."));
        // Its reason is the report's (what the node printed and sent).
        d.passed = super::node_run::node(jail, dir, exe, report)?;
        return Ok(d);
    }
    if l.kind == Kind::Driving {
        let remote = Remote::new(Subject::start(jail, exe)?, CALL_DEADLINE);
        let score = drive(l, &remote, hidden);
        if let Some(f) = remote.failure() {
            let _ = writeln!(report, "your code failed while driving: {f}");
            d.reason = format!("while driving: {f}");
            d.score = Some(score);
            return Ok(d);
        }
        if !score.passed {
            d.reason = score.findings.join("; ");
        }
        d.passed = score.passed;
        d.score = Some(score);
        return Ok(d);
    }
    d.passed = d.differential.as_ref().is_some_and(Differential::passed);
    Ok(d)
}

/// A driving lesson's scenarios, every figure the station's, the
/// student's part called across to the subject.
fn drive(l: &Lesson, remote: &Remote, hidden: Option<u64>) -> LessonScore {
    match l.number {
        10 => lessons::drive::score_paper(&remote::speed_rule(remote), hidden),
        12 => lessons::drive::score_fallback(&remote::trust_rule(remote), hidden),
        16 => lessons::capstone::score(&remote::capstone_parts(remote), hidden),
        _ => {
            let advisor = RemoteAdvisor {
                remote: remote.clone(),
                handle: remote.make(),
            };
            lessons::drive::score_advisor(&advisor, hidden)
        }
    }
}
