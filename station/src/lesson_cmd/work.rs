//! The student's work folder: where it is, the copies of the exercises in
//! it (renamed for a new numbering), and `progress.json`.

use super::package::write_package;
use anyhow::{anyhow, Context, Result};
use lessons::catalogue::{lesson_by_number, Lesson, LESSONS};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// Where the student's copies and progress are.
#[must_use]
pub fn default_dir() -> PathBuf {
    std::env::var_os("STATION_LESSONS_DIR").map_or_else(
        || lessons::checkout().join("lessons").join("work"),
        PathBuf::from,
    )
}

pub(super) fn lesson(n: u8) -> Result<&'static Lesson> {
    lesson_by_number(n)
        .ok_or_else(|| anyhow!("lesson {n}: there are lessons 1 to {}", LESSONS.len()))
}

/// One lesson's progress.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Progress {
    pub attempts: u32,
    pub passed: bool,
    /// Most tests passed in one attempt, of how many.
    pub best_tests: Option<(u32, u32)>,
    /// A driving lesson's lowest ∫|a|dt over its scenarios (a passed run).
    pub best_abs_accel: Option<f64>,
    /// Unix seconds of the first attempt and of the first pass.
    pub first_attempt_unix: Option<f64>,
    pub first_pass_unix: Option<f64>,
    pub hints_shown: usize,
    /// A hash of the copy as it last passed: a launch file's lesson driver
    /// runs only code that passed as it is.
    pub passed_hash: Option<u64>,
}

impl Progress {
    /// How the lists show it: new, working or passed.
    #[must_use]
    pub fn state_name(&self) -> &'static str {
        if self.passed {
            "passed"
        } else if self.attempts > 0 {
            "working"
        } else {
            "new"
        }
    }
}

/// A hash of a file's text (`DefaultHasher`: stable on one toolchain,
/// which is all a progress file needs).
#[must_use]
pub fn text_hash(text: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut h);
    h.finish()
}

/// Every lesson's progress, by number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct State {
    /// Which numbering `lessons` uses: absent (0) in a file written before
    /// the metrics and ROS lessons moved ahead of the paper's rule.
    #[serde(default)]
    pub numbering: u32,
    pub lessons: BTreeMap<u8, Progress>,
}

impl Default for State {
    fn default() -> Self {
        Self {
            numbering: NUMBERING,
            lessons: BTreeMap::new(),
        }
    }
}

/// The catalogue's numbering: 1 put the paper's rule, the advisor and the
/// fallback at 8 to 10, the ROS node at 11 and the real drive at 12.
pub(super) const NUMBERING: u32 = 2;

/// Numbering 1's lessons 8 to 12 as they are numbered now (by their files:
/// `08_paper_rule.rs` is `10_paper_rule.rs`).
pub(super) const RENUMBERED: [(u8, u8); 5] = [(8, 10), (9, 11), (10, 12), (11, 8), (12, 9)];

impl State {
    /// The progress of a file in an older numbering, renumbered.
    pub(super) fn renumbered(mut self) -> Self {
        if self.numbering < NUMBERING {
            let mut old = std::mem::take(&mut self.lessons);
            for (from, to) in RENUMBERED {
                if let Some(p) = old.remove(&from) {
                    self.lessons.insert(to, p);
                }
            }
            self.lessons.append(&mut old);
            self.numbering = NUMBERING;
        }
        self
    }
}

pub(super) fn now_unix() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The student's work folder.
#[derive(Debug, Clone)]
pub struct Work {
    pub dir: PathBuf,
}

/// The name of lesson `l`'s program in the work folder `dir`: a name of
/// its own (from the folder's path), so two work folders on one checkout
/// never build, run or launch each other's.
#[must_use]
pub fn bin_of(dir: &Path, l: &Lesson) -> String {
    use std::hash::{Hash as _, Hasher as _};
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let dir = dir.canonicalize().unwrap_or(dir);
    let mut h = std::hash::DefaultHasher::new();
    dir.hash(&mut h);
    format!("{}-{:08x}", l.bin(), h.finish() as u32)
}

/// The student's built program of lesson `n` in the default work folder
/// (what `run` last built there).
#[must_use]
pub fn lesson_exe(n: u8) -> PathBuf {
    let name = lessons::catalogue::lesson_by_number(n)
        .map_or_else(|| format!("l{n:02}"), |l| bin_of(&default_dir(), l));
    super::package::target_dir()
        .join(super::package::PROFILE_DIR)
        .join(name)
}

/// The built program of lesson `l` in the work folder `dir`.
#[must_use]
pub fn exe_of(dir: &Path, l: &lessons::Lesson) -> PathBuf {
    super::package::target_dir()
        .join(super::package::PROFILE_DIR)
        .join(bin_of(dir, l))
}

/// The folder (in the work folder) of the sources the station judges.
pub(super) const VERDICT_DIR: &str = ".verdict";

/// Write `text` unless the file holds it already (cargo rebuilds on a
/// file's time).
pub(super) fn write_if_changed(path: &Path, text: &str) -> Result<()> {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        super::package::write_whole(path, text)?;
    }
    Ok(())
}

/// A copy saved under an older number (`08_paper_rule.rs`) takes its
/// lesson's file name now (`10_paper_rule.rs`); nothing is overwritten.
pub(super) fn renumber_copies(dir: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    let names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    for l in &LESSONS {
        let stem = &l.file[2..];
        if dir.join(l.file).exists() {
            continue;
        }
        let old = names.iter().find(|n| {
            n.len() == l.file.len()
                && n.ends_with(stem)
                && n.as_bytes()[..2].iter().all(u8::is_ascii_digit)
        });
        if let Some(old) = old {
            std::fs::rename(dir.join(old), dir.join(l.file))
                .with_context(|| format!("renaming {old} to {} in {}", l.file, dir.display()))?;
        }
    }
    Ok(())
}

impl Work {
    /// The folder, with a copy of every exercise not yet copied and its
    /// cargo package written.
    pub fn open(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        renumber_copies(dir)?;
        for l in &LESSONS {
            let copy = dir.join(l.file);
            if !copy.exists() {
                std::fs::write(&copy, l.exercise)
                    .with_context(|| format!("writing {}", copy.display()))?;
            }
        }
        // What is built and judged: the shipped exercise around each
        // copy's region (`lessons::verdict`), never the copy itself.
        let verdicts = dir.join(VERDICT_DIR);
        std::fs::create_dir_all(&verdicts)
            .with_context(|| format!("creating {}", verdicts.display()))?;
        for l in &LESSONS {
            let file = verdicts.join(l.file);
            if !file.exists() {
                write_if_changed(&file, l.exercise)?;
            }
        }
        let bins: Vec<(String, PathBuf)> = LESSONS
            .iter()
            .map(|l| (bin_of(dir, l), Path::new(VERDICT_DIR).join(l.file)))
            .collect();
        write_package(dir, "lesson-work", &bins)?;
        Ok(Self {
            dir: dir.to_owned(),
        })
    }

    pub(super) fn state_path(&self) -> PathBuf {
        self.dir.join("progress.json")
    }

    pub fn state(&self) -> Result<State> {
        let path = self.state_path();
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str::<State>(&text)
                .map(State::renumbered)
                .with_context(|| format!("{}: not a progress file", path.display())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(State::default()),
            Err(e) => Err(e).with_context(|| format!("reading {}", path.display())),
        }
    }

    pub(super) fn save(&self, state: &State) -> Result<()> {
        let path = self.state_path();
        let text = serde_json::to_string_pretty(state).context("encoding the progress")?;
        super::package::write_whole(&path, &text)
    }

    /// Every lesson with its progress (none yet: the default), in order.
    pub fn progress(&self) -> Result<Vec<(&'static Lesson, Progress)>> {
        let mut state = self.state()?;
        Ok(LESSONS
            .iter()
            .map(|l| (l, state.lessons.remove(&l.number).unwrap_or_default()))
            .collect())
    }

    /// Lesson `l`'s program in this folder.
    #[must_use]
    pub fn bin(&self, l: &Lesson) -> String {
        bin_of(&self.dir, l)
    }

    /// The student's copy of lesson `l`.
    #[must_use]
    pub fn file(&self, l: &Lesson) -> PathBuf {
        self.dir.join(l.file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_work_folder_of_the_old_numbering_keeps_its_copies_and_progress() {
        let dir = std::env::temp_dir().join(format!("lesson-renumber-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        // Numbering 1: the paper's rule was 8 (passed), the ROS node 11.
        std::fs::write(dir.join("08_paper_rule.rs"), "// mine, the rule\n").unwrap();
        std::fs::write(dir.join("11_ros_node.rs"), "// mine, the node\n").unwrap();
        std::fs::write(
            dir.join("progress.json"),
            r#"{"lessons":{"1":{"passed":true,"attempts":1},"8":{"passed":true,"attempts":3},"11":{"attempts":2}}}"#,
        )
        .unwrap();
        let work = Work::open(&dir).unwrap();
        let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
        assert_eq!(read("10_paper_rule.rs"), "// mine, the rule\n");
        assert_eq!(read("08_ros_node.rs"), "// mine, the node\n");
        assert!(!dir.join("08_paper_rule.rs").exists() && !dir.join("11_ros_node.rs").exists());
        let lessons = work.state().unwrap().lessons;
        let got: Vec<(u8, bool, u32)> = lessons
            .iter()
            .map(|(n, p)| (*n, p.passed, p.attempts))
            .collect();
        assert_eq!(got, [(1, true, 1), (8, false, 2), (10, true, 3)]);
        // Saved in the new numbering, it is read as it is.
        work.save(&work.state().unwrap()).unwrap();
        assert!(read("progress.json").contains("\"numbering\": 2"));
        assert_eq!(work.state().unwrap().lessons, lessons);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
