//! `station lesson grade PATH...`: the instructor's verdict on students'
//! work folders (or `.tar`/`.tar.gz` archives of them). Every lesson is
//! judged again as `station lesson run` judges it (the shipped tests
//! around the student's exercise region, the station's harness), with the
//! driving lessons on a hidden scenario set drawn from a seed no student
//! saw; `progress.json` is never read. Other people's code runs on the
//! instructor's laptop: every unpacking, build and run happens in a
//! sandbox ([`Jail`]) unless `--no-sandbox` is given.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use lessons::catalogue::{Lesson, LESSONS};
use serde::{Deserialize, Serialize};

use super::decide::{decide, reference_exe};
use super::exec::run_tests;
use super::jail::Jail;
use super::package::{build, write_package};
use super::work::{write_if_changed, VERDICT_DIR};

/// One student's verdict on one lesson.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradeRow {
    pub student: String,
    pub lesson: u8,
    pub title: String,
    pub passed: bool,
    pub tests_passed: u32,
    pub tests_total: u32,
    /// Driving lessons: the hidden scenarios driven, and the student's
    /// figures summed over them.
    pub scenarios: usize,
    pub red_crossings: u32,
    pub stops: u32,
    pub abs_accel_mps: Option<f64>,
    /// `None`: not a driving lesson, or a scenario not finished.
    pub time_lost_s: Option<f64>,
    /// The capstone's composite score over the hidden scenarios (lower is
    /// better), and the paper rule's and glide's on the same ones.
    #[serde(default)]
    pub composite: Option<f64>,
    #[serde(default)]
    pub paper_composite: Option<f64>,
    #[serde(default)]
    pub glide_composite: Option<f64>,
    /// Why it did not pass (empty when it did).
    pub reason: String,
}

/// How `grade` runs.
#[derive(Debug, Clone)]
pub struct GradeOptions {
    /// Where submissions are unpacked and built (one folder each).
    pub scratch: PathBuf,
    /// The build folder (dependencies are built once for all students).
    pub target: PathBuf,
    pub sandbox: bool,
    /// The hidden scenarios' seed.
    pub seed: u64,
    /// Only these lessons (empty: all).
    pub only: Vec<u8>,
}

impl GradeOptions {
    fn lessons(&self) -> impl Iterator<Item = &'static Lesson> + '_ {
        LESSONS
            .iter()
            .filter(|l| self.only.is_empty() || self.only.contains(&l.number))
    }
}

/// A seed no one can know before the grading.
#[must_use]
pub fn fresh_seed() -> u64 {
    u64::from_str_radix(&super::exec::nonce(), 16).unwrap_or(1)
}

/// Grade every submission: a row per student and lesson.
///
/// # Errors
/// If the sandbox is asked for and cannot be made, or the scratch folder
/// cannot be written; a bad submission is a failing row, not an error.
pub fn grade(paths: &[PathBuf], opts: &GradeOptions) -> Result<Vec<GradeRow>> {
    if let Some(n) = opts
        .only
        .iter()
        .find(|n| lessons::catalogue::lesson_by_number(**n).is_none())
    {
        anyhow::bail!("--lessons: there is no lesson {n} (1 to {})", LESSONS.len());
    }
    std::fs::create_dir_all(&opts.scratch)
        .with_context(|| format!("creating {}", opts.scratch.display()))?;
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let opts = &GradeOptions {
        scratch: absolute(&opts.scratch),
        target: absolute(&opts.target),
        ..opts.clone()
    };
    // The project's answers the verdicts compare with stay out of every
    // folder a submission's build may write.
    let reference = absolute(&super::decide::reference_dir());
    for (flag, p) in [("--scratch", &opts.scratch), ("--target-dir", &opts.target)] {
        if reference.starts_with(p) || p.starts_with(&reference) {
            anyhow::bail!(
                "{flag} {}: it would hold the project's answers ({}), and a submission's build may write there; choose a folder apart",
                p.display(),
                reference.display()
            );
        }
    }
    let mut rows = Vec::new();
    for path in paths {
        let path = &absolute(path);
        let name = student_name(path);
        eprintln!("grading {name} ({})", path.display());
        let dir = opts.scratch.join(safe(&name));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
        }
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let fail_all = |rows: &mut Vec<GradeRow>, reason: &str| {
            for l in opts.lessons() {
                rows.push(row(&name, l, reason));
            }
        };
        let root = match unpack(path, &dir, opts) {
            Ok(root) => root,
            Err(why) => {
                fail_all(&mut rows, &why);
                continue;
            }
        };
        if let Some(why) = runs_at_build(&root) {
            fail_all(&mut rows, &why);
            continue;
        }
        rows.extend(grade_one(&name, &root, &dir.join("pkg"), opts)?);
    }
    Ok(rows)
}

fn row(student: &str, l: &Lesson, reason: &str) -> GradeRow {
    GradeRow {
        student: student.to_owned(),
        lesson: l.number,
        title: l.title.to_owned(),
        passed: false,
        tests_passed: 0,
        tests_total: 0,
        scenarios: 0,
        red_crossings: 0,
        stops: 0,
        abs_accel_mps: None,
        time_lost_s: None,
        composite: None,
        paper_composite: None,
        glide_composite: None,
        reason: reason.to_owned(),
    }
}

/// A submission's name: its folder's, or its archive's without the
/// extension.
fn student_name(path: &Path) -> String {
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    [".tar.gz", ".tgz", ".tar"]
        .iter()
        .find_map(|ext| name.strip_suffix(ext).map(str::to_owned))
        .unwrap_or(name)
}

fn is_archive(path: &Path) -> bool {
    let name = path.to_string_lossy();
    [".tar.gz", ".tgz", ".tar"]
        .iter()
        .any(|ext| name.ends_with(ext))
}

/// A name as a folder name: letters, digits, `-`, `_`, `.` only.
fn safe(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.trim_matches('.').is_empty() {
        "_".to_owned()
    } else {
        s
    }
}

/// The folder holding the submission's lesson copies: the folder itself,
/// or an archive unpacked (in the sandbox) into `dir`.
fn unpack(path: &Path, dir: &Path, opts: &GradeOptions) -> std::result::Result<PathBuf, String> {
    let meta = std::fs::symlink_metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let root = if meta.is_dir() {
        path.to_path_buf()
    } else if meta.is_file() && is_archive(path) {
        let dest = dir.join("unpacked");
        std::fs::create_dir_all(&dest).map_err(|e| format!("{}: {e}", dest.display()))?;
        let parent = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let jail = if opts.sandbox {
            Jail::sandbox(&[parent], &[dest.as_path()]).map_err(|e| e.to_string())?
        } else {
            Jail::none()
        };
        // GNU tar drops a leading `/` and refuses members with `..`.
        let out = jail
            .build_command("tar")
            .args(["--no-same-owner", "--no-same-permissions", "-xf"])
            .arg(path)
            .arg("-C")
            .arg(&dest)
            .output()
            .map_err(|e| format!("running tar: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "{}: not an archive tar can read: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        dest
    } else {
        return Err(format!(
            "{}: not a work folder nor a .tar, .tar.gz or .tgz archive of one",
            path.display()
        ));
    };
    find_copies(&root).ok_or_else(|| {
        format!(
            "{}: no lesson copies in it (a work folder holds {} and the others)",
            path.display(),
            LESSONS[0].file
        )
    })
}

/// The folder, at most two levels down, that holds lesson copies.
fn find_copies(root: &Path) -> Option<PathBuf> {
    let holds = |d: &Path| LESSONS.iter().any(|l| d.join(l.file).is_file());
    if holds(root) {
        return Some(root.to_path_buf());
    }
    let subdirs = |d: &Path| -> Vec<PathBuf> {
        std::fs::read_dir(d)
            .map(|r| {
                r.filter_map(std::result::Result::ok)
                    .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
                    .map(|e| e.path())
                    .collect()
            })
            .unwrap_or_default()
    };
    for a in subdirs(root) {
        if holds(&a) {
            return Some(a);
        }
        if let Some(b) = subdirs(&a).into_iter().find(|b| holds(b)) {
            return Some(b);
        }
    }
    None
}

/// Why a submission is refused for carrying what cargo would run at build
/// time (a build script, a cargo configuration), if it does. The station
/// builds only the lessons' exercise regions; nothing of it is run.
fn runs_at_build(root: &Path) -> Option<String> {
    let mut stack = vec![(root.to_path_buf(), 0)];
    while let Some((d, depth)) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.filter_map(std::result::Result::ok) {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = e.path();
            let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
            if name == "build.rs" || (name == ".cargo" && is_dir) {
                return Some(format!(
                    "refused: the submission carries {} (a build script or cargo configuration): a work folder holds only the lessons' copies, and nothing of it was built or run",
                    path.strip_prefix(root).unwrap_or(&path).display()
                ));
            }
            if name == "Cargo.toml" {
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                if text.lines().any(|l| l.trim_start().starts_with("build")) {
                    return Some(format!(
                        "refused: {} names a build script: a work folder's manifest is the station's, and nothing of it was built or run",
                        path.strip_prefix(root).unwrap_or(&path).display()
                    ));
                }
            }
            if is_dir && depth < 4 && name != "target" {
                stack.push((path, depth + 1));
            }
        }
    }
    None
}

/// A lesson copy's text: a regular file only (a link could point at any
/// file of the instructor's).
fn read_copy(path: &Path) -> std::result::Result<String, String> {
    match std::fs::symlink_metadata(path) {
        Err(_) => Err(format!(
            "no copy of this lesson ({})",
            path.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        )),
        Ok(m) if !m.is_file() => Err(format!(
            "{}: not a regular file (a link or a folder is refused)",
            path.display()
        )),
        Ok(m) if m.len() > 1 << 20 => Err(format!("{}: over 1 MB", path.display())),
        Ok(_) => std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display())),
    }
}

fn grade_one(name: &str, root: &Path, pkg: &Path, opts: &GradeOptions) -> Result<Vec<GradeRow>> {
    let verdicts = pkg.join(VERDICT_DIR);
    std::fs::create_dir_all(&verdicts)
        .with_context(|| format!("creating {}", verdicts.display()))?;
    let mut rows = Vec::new();
    let mut to_grade = Vec::new();
    for l in opts.lessons() {
        let source = read_copy(&root.join(l.file))
            .and_then(|text| lessons::verdict::source(l, &text).map_err(|e| e.to_string()));
        match source {
            Ok(src) => {
                write_if_changed(&verdicts.join(l.file), &src)?;
                to_grade.push(l);
            }
            Err(why) => rows.push(row(name, l, &why)),
        }
    }
    let bins: Vec<(String, PathBuf)> = LESSONS
        .iter()
        .map(|l| (l.bin(), Path::new(VERDICT_DIR).join(l.file)))
        .collect();
    write_package(pkg, "lesson-grade", &bins)?;
    let checkout = lessons::checkout();
    let station = std::env::current_exe().context("finding the station executable")?;
    let station_dir = station.parent().unwrap_or(Path::new("/")).to_path_buf();
    let mut jail = if opts.sandbox {
        // The paper's data (lesson 9 reads a real drive) read-only too.
        let data = lessons::data::reference_dir();
        let data = data.canonicalize().unwrap_or(data);
        Jail::sandbox(
            &[checkout.as_path(), station_dir.as_path(), data.as_path()],
            &[pkg, opts.target.as_path()],
        )?
    } else {
        Jail::none()
    };
    jail.target = Some(opts.target.clone());
    for l in to_grade {
        let mut r = row(name, l, "");
        let mut report = String::new();
        grade_lesson(&jail, pkg, l, opts, &mut r, &mut report)?;
        if !r.passed && r.reason.is_empty() {
            r.reason = report
                .trim()
                .lines()
                .take(6)
                .collect::<Vec<_>>()
                .join(" | ");
        }
        rows.push(r);
    }
    rows.sort_by_key(|r| r.lesson);
    Ok(rows)
}

/// Judge lesson `l` of the package into `r`: the station's verdict
/// ([`decide`]); the shipped tests only fill in the row's test counts.
fn grade_lesson(
    jail: &Jail,
    pkg: &Path,
    l: &Lesson,
    opts: &GradeOptions,
    r: &mut GradeRow,
    report: &mut String,
) -> Result<()> {
    let bin = l.bin();
    let exe = match build(jail, pkg, &bin, false)? {
        Ok(exe) => exe,
        Err(errors) => {
            let first = errors
                .lines()
                .find(|l| l.starts_with("error"))
                .or_else(|| errors.lines().find(|l| !l.trim().is_empty()))
                .unwrap_or("")
                .to_owned();
            r.reason = format!("does not compile: {first}");
            return Ok(());
        }
    };
    if let Ok(tests) = build(jail, pkg, &bin, true)? {
        let t = run_tests(jail, &tests)?;
        (r.tests_passed, r.tests_total) = (t.passed, t.passed + t.failed);
    }
    let reference = reference_exe(l)?;
    let d = decide(
        jail,
        l,
        &exe,
        &reference,
        opts.seed,
        Some(opts.seed),
        report,
    )?;
    if let Some(s) = &d.score {
        r.scenarios = s.scenarios.len();
        let runs = s.scenarios.iter().filter_map(|s| s.runs.first());
        r.red_crossings = runs.clone().map(|x| x.red_light_crossings).sum();
        r.stops = runs.clone().map(|x| x.stops).sum();
        r.abs_accel_mps = Some(runs.clone().map(|x| x.abs_accel).sum());
        r.time_lost_s = runs.map(|x| x.time_lost_s).sum();
        if let Some(c) = s.composite {
            (r.composite, r.paper_composite, r.glide_composite) = (c.yours, c.paper, c.glide);
        }
    }
    r.passed = d.passed;
    if !d.passed {
        r.reason = d.reason;
    }
    Ok(())
}

/// The rows as CSV, a header first (quoted where a field needs it; a
/// newline in a reason becomes a space, so each row is one line).
#[must_use]
pub fn csv(rows: &[GradeRow]) -> String {
    let opt =
        |x: Option<f64>, digits: usize| x.map_or_else(String::new, |v| format!("{v:.digits$}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = [
        "student",
        "lesson",
        "title",
        "passed",
        "tests_passed",
        "tests_total",
        "scenarios",
        "red_crossings",
        "stops",
        "abs_accel_mps",
        "time_lost_s",
        "composite",
        "reason",
    ];
    // Writing to memory cannot fail.
    let _ = w.write_record(header);
    for r in rows {
        let _ = w.write_record([
            r.student.replace('\n', " "),
            r.lesson.to_string(),
            r.title.replace('\n', " "),
            r.passed.to_string(),
            r.tests_passed.to_string(),
            r.tests_total.to_string(),
            r.scenarios.to_string(),
            r.red_crossings.to_string(),
            r.stops.to_string(),
            opt(r.abs_accel_mps, 2),
            opt(r.time_lost_s, 1),
            opt(r.composite, 2),
            r.reason.replace('\n', " "),
        ]);
    }
    w.into_inner()
        .map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
        .unwrap_or_default()
}

/// The capstone's lesson number.
pub const CAPSTONE: u8 = 16;

/// `station lesson leaderboard`: the graded capstone rows of `files`
/// (`station lesson grade --json` output) ranked by composite, lower
/// first; rows that failed listed after, with their reason.
///
/// # Errors
/// A file that cannot be read or is not grade rows, named.
pub fn leaderboard(files: &[PathBuf]) -> Result<String> {
    let mut rows: Vec<GradeRow> = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let these: Vec<GradeRow> = serde_json::from_str(&text).with_context(|| {
            format!(
                "{}: not the rows of `station lesson grade --json`",
                f.display()
            )
        })?;
        rows.extend(these.into_iter().filter(|r| r.lesson == CAPSTONE));
    }
    let (mut ranked, failed): (Vec<GradeRow>, Vec<GradeRow>) = rows
        .into_iter()
        .partition(|r| r.passed && r.composite.is_some());
    ranked.sort_by(|a, b| {
        a.composite
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.composite.unwrap_or(f64::INFINITY))
            .then_with(|| a.student.cmp(&b.student))
    });
    let mut s = format!(
        "capstone leaderboard (composite = ∫|a|dt + energy Wh + time lost / 10 over the hidden scenarios; lower is better)\n{:>4} {:<20} {:>9} {:>9} {:>9} {:>8} {:>9}\n",
        "rank", "student", "composite", "paper", "glide", "∫|a|dt", "lost s"
    );
    let num = |x: Option<f64>, d: usize| x.map_or_else(|| "-".to_owned(), |v| format!("{v:.d$}"));
    for (i, r) in ranked.iter().enumerate() {
        let rung = match (r.composite, r.glide_composite) {
            (Some(c), Some(g)) if c <= g => "  beats glide",
            _ => "  beats the paper rule",
        };
        let _ = writeln!(
            s,
            "{:>4} {:<20} {:>9} {:>9} {:>9} {:>8} {:>9}{rung}",
            i + 1,
            r.student,
            num(r.composite, 2),
            num(r.paper_composite, 2),
            num(r.glide_composite, 2),
            num(r.abs_accel_mps, 2),
            num(r.time_lost_s, 1),
        );
    }
    if ranked.is_empty() {
        s.push_str("     (no passing capstone)\n");
    }
    for r in &failed {
        let _ = writeln!(s, "   - {:<20} not ranked: {}", r.student, r.reason);
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_leaderboard_ranks_passing_capstones_by_composite() {
        let dir = std::env::temp_dir().join(format!("leaderboard-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let capstone = LESSONS.iter().find(|l| l.number == CAPSTONE).unwrap();
        let graded = |name: &str, passed: bool, c: Option<f64>| GradeRow {
            passed,
            composite: c,
            paper_composite: Some(90.0),
            glide_composite: Some(75.0),
            ..row(name, capstone, if passed { "" } else { "crossed on red" })
        };
        let a = vec![graded("ann", true, Some(80.0)), row("ann", &LESSONS[0], "")];
        let b = vec![
            graded("bo", true, Some(70.5)),
            graded("cy", false, Some(60.0)),
        ];
        std::fs::write(dir.join("a.json"), serde_json::to_string(&a).unwrap()).unwrap();
        std::fs::write(dir.join("b.json"), serde_json::to_string(&b).unwrap()).unwrap();
        let board = leaderboard(&[dir.join("a.json"), dir.join("b.json")]).unwrap();
        let lines: Vec<&str> = board.lines().collect();
        assert!(
            lines[2].contains("   1 bo")
                && lines[2].contains("70.50")
                && lines[2].ends_with("beats glide"),
            "{board}"
        );
        assert!(
            lines[3].contains("   2 ann") && lines[3].ends_with("beats the paper rule"),
            "{board}"
        );
        assert!(
            lines[4].contains("cy") && lines[4].contains("not ranked: crossed on red"),
            "a failed run is never ranked, whatever its score: {board}"
        );
        std::fs::write(dir.join("bad.json"), "[{\"x\": 1}]").unwrap();
        let err = leaderboard(&[dir.join("bad.json")]).unwrap_err();
        assert!(
            format!("{err:#}").contains("bad.json: not the rows of `station lesson grade --json`"),
            "{err:#}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn names_and_folders_of_submissions() {
        assert_eq!(student_name(Path::new("/x/alice.tar.gz")), "alice");
        assert_eq!(student_name(Path::new("bob.tgz")), "bob");
        assert_eq!(student_name(Path::new("work/carol")), "carol");
        assert_eq!(safe("../../etc"), ".._.._etc");
        assert_eq!(safe(".."), "_");
    }

    #[test]
    fn a_reason_with_commas_and_quotes_stays_one_csv_field() {
        let mut r = row("dave", &LESSONS[0], "line 3: `x`, then \"y\"");
        r.tests_total = 3;
        let text = csv(&[r]);
        let line = text.lines().nth(1).unwrap();
        assert!(line.ends_with(",\"line 3: `x`, then \"\"y\"\"\""), "{line}");
    }
}
