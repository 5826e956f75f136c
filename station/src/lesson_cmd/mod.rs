//! `station lesson`: the lessons, rustlings-style, offline, on plain cargo.
//!
//! A student works on copies of the exercises in a work folder
//! (`lessons/work/` of the checkout, or `--dir`, or `STATION_LESSONS_DIR`).
//! The folder is a small cargo package this module writes: one binary per
//! lesson (`l01` ...), built against the project's crates in the target
//! folder of the station's own build (the checkout's `target/`, with the
//! station's profile and features: [`write_package`]), so the first run
//! reuses what the station's build compiled and a one-line edit rebuilds
//! one binary. Progress (attempts, passes, best scores, hints seen) is kept in
//! `progress.json` beside the copies.
//!
//! `run N` compiles the copy and runs its tests; a driving lesson then runs
//! its scenarios (the exercise's `main` prints a [`LessonScore`] as JSON)
//! and plots them; the ROS lesson runs the node against an RSU on an
//! embedded master. `check` is the maintainer's: every shipped exercise
//! compiles and fails its tests, every solution passes them and clippy.

mod check;
pub mod grade;
pub mod jail;
pub mod judge;
pub mod mutants;

pub use jail::Jail;

pub use check::check;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{anyhow, bail, Context, Result};
use lessons::catalogue::{lesson_by_number, Kind, Lesson, LESSONS};
use lessons::drive::LessonScore;
use serde::{Deserialize, Serialize};

/// How often `watch` looks at the file besides its file events (they do
/// not arrive on every file system a class uses: a network share, some
/// editors' containers; a poll always works).
pub const WATCH_POLL: Duration = Duration::from_millis(400);
/// How long the ROS lesson's node is listened to beyond the light's
/// longer phase (so a change of state is always heard).
pub const NODE_LISTEN_EXTRA: Duration = Duration::from_secs(2);
/// How long the ROS lesson waits for its node's first line.
pub const NODE_FIRST_LINE: Duration = Duration::from_secs(30);
/// Countdown lines the ROS lesson wants to see.
const NODE_LINES: usize = 5;

/// Where the student's copies and progress are.
#[must_use]
pub fn default_dir() -> PathBuf {
    std::env::var_os("STATION_LESSONS_DIR").map_or_else(
        || lessons::checkout().join("lessons").join("work"),
        PathBuf::from,
    )
}

/// The student's built binary of lesson `n` (what `run` last built).
#[must_use]
pub fn lesson_exe(n: u8) -> PathBuf {
    target_dir().join(PROFILE_DIR).join(format!("l{n:02}"))
}

/// The target folder the lesson builds share: the checkout's own, so a
/// lesson build reuses every dependency the station's build compiled (the
/// work package's features and profiles are the station's: see
/// [`write_package`]).
fn target_dir() -> PathBuf {
    std::env::var_os("STATION_LESSONS_TARGET")
        .map_or_else(|| lessons::checkout().join("target"), PathBuf::from)
}

/// The lessons build with the station's own profile (`cargo run --release`
/// built the dependencies in release: a lesson reuses them), the student's
/// code itself unoptimised with debug assertions and overflow checks.
const RELEASE: bool = !cfg!(debug_assertions);
const PROFILE_DIR: &str = if RELEASE { "release" } else { "debug" };

/// The `[profile.*]` tables of the checkout's `Cargo.toml`, as they are
/// (less those of [`REBUILT`]): a registry crate built with the same
/// profile, features and lock has the same hash, so the lesson build finds
/// it built.
fn workspace_profiles(manifest: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for line in manifest.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            inside = t.starts_with("[profile.")
                && !REBUILT
                    .iter()
                    .any(|(name, _)| t == format!("[profile.release.package.{name}]"));
        }
        if inside && !t.starts_with('#') {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The crates a lesson's release build compiles again whatever the
/// station built: the project's own (cargo hashes a path crate by its
/// path from the workspace's root, and the work folder is a workspace of
/// its own) and those built on the patched XML-RPC crate. Each at the
/// lowest optimisation that keeps the lessons quick: the simulator's
/// crates run the scenarios, the others are only linked or send a few
/// messages.
const REBUILT: [(&str, u8); 9] = [
    ("xml-rpc", 0),
    ("rosrust", 0),
    ("ros-core-rs", 0),
    ("ros-glue", 0),
    ("station", 0),
    ("lessons", 2),
    ("waypoints", 3),
    ("rsu", 3),
    ("vehicle", 3),
];

fn lesson(n: u8) -> Result<&'static Lesson> {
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
const NUMBERING: u32 = 2;

/// Numbering 1's lessons 8 to 12 as they are numbered now (by their files:
/// `08_paper_rule.rs` is `10_paper_rule.rs`).
const RENUMBERED: [(u8, u8); 5] = [(8, 10), (9, 11), (10, 12), (11, 8), (12, 9)];

impl State {
    /// The progress of a file in an older numbering, renumbered.
    fn renumbered(mut self) -> Self {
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

fn now_unix() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The student's work folder.
#[derive(Debug, Clone)]
pub struct Work {
    pub dir: PathBuf,
}

/// The folder (in the work folder) of the sources the station judges.
const VERDICT_DIR: &str = ".verdict";

/// Write `text` unless the file holds it already (cargo rebuilds on a
/// file's time).
fn write_if_changed(path: &Path, text: &str) -> Result<()> {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// A copy saved under an older number (`08_paper_rule.rs`) takes its
/// lesson's file name now (`10_paper_rule.rs`); nothing is overwritten.
fn renumber_copies(dir: &Path) -> Result<()> {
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
            .map(|l| (l.bin(), Path::new(VERDICT_DIR).join(l.file)))
            .collect();
        write_package(dir, "lesson-work", &bins)?;
        Ok(Self {
            dir: dir.to_owned(),
        })
    }

    fn state_path(&self) -> PathBuf {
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

    fn save(&self, state: &State) -> Result<()> {
        let path = self.state_path();
        let tmp = path.with_extension("json.tmp");
        let text = serde_json::to_string_pretty(state).context("encoding the progress")?;
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, &path))
            .with_context(|| format!("writing {}", path.display()))
    }

    /// Every lesson with its progress (none yet: the default), in order.
    pub fn progress(&self) -> Result<Vec<(&'static Lesson, Progress)>> {
        let mut state = self.state()?;
        Ok(LESSONS
            .iter()
            .map(|l| (l, state.lessons.remove(&l.number).unwrap_or_default()))
            .collect())
    }

    /// The student's copy of lesson `l`.
    #[must_use]
    pub fn file(&self, l: &Lesson) -> PathBuf {
        self.dir.join(l.file)
    }
}

/// Write `dir/Cargo.toml`: a package of `bins` against the checkout.
fn write_package(dir: &Path, name: &str, bins: &[(String, PathBuf)]) -> Result<()> {
    let root = lessons::checkout();
    let path = |p: &str| root.join(p).display().to_string().replace('\\', "/");
    let workspace = root.join("Cargo.toml");
    let profiles = workspace_profiles(
        &std::fs::read_to_string(&workspace)
            .with_context(|| format!("reading {}", workspace.display()))?,
    );
    let mut rebuilt = String::new();
    for (crate_name, opt) in REBUILT {
        let _ = write!(
            rebuilt,
            "[profile.release.package.{crate_name}]\nopt-level = {opt}\ndebug = false\n\n"
        );
    }
    // `station` is a dependency only so that cargo resolves every shared
    // crate with the station's features (and so finds them built); an
    // exercise may not name it (`lessons::verdict`).
    let mut toml = format!(
        "# Written by `station lesson`: the exercises, built against the project.\n\
         [package]\nname = \"{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
         [workspace]\n\n[dependencies]\n\
         waypoints = {{ path = \"{}\" }}\nrsu = {{ path = \"{}\" }}\nvehicle = {{ path = \"{}\" }}\n\
         lessons = {{ path = \"{}\" }}\nros-glue = {{ path = \"{}\" }}\nrosrust = \"0.9.12\"\n\
         station = {{ path = \"{}\" }}\n\n\
         [dev-dependencies]\nproptest = {{ version = \"1.6\", default-features = false, features = [\"std\"] }}\n\n\
         # The project's profiles (its Cargo.toml), then the student's code\n\
         # unoptimised and checked in either.\n\
         {profiles}\n\
         [profile.release.package.{name}]\nopt-level = 0\ndebug = \"line-tables-only\"\ndebug-assertions = true\noverflow-checks = true\n\n\
         {rebuilt}\
         [patch.crates-io]\nxml-rpc = {{ path = \"{}\" }}\n",
        path("waypoints"),
        path("rsu"),
        path("vehicle"),
        path("lessons"),
        path("rsu/ros"),
        path("station"),
        // The project's patched XML-RPC server (rsu/ros/vendor/xml-rpc/PATCHED.md).
        path("rsu/ros/vendor/xml-rpc"),
    );
    for (bin, file) in bins {
        let _ = write!(
            toml,
            "\n[[bin]]\nname = \"{bin}\"\npath = \"{}\"\n",
            file.display().to_string().replace('\\', "/")
        );
    }
    let manifest = dir.join("Cargo.toml");
    if std::fs::read_to_string(&manifest).ok().as_deref() != Some(toml.as_str()) {
        std::fs::write(&manifest, toml)
            .with_context(|| format!("writing {}", manifest.display()))?;
    }
    // The project's own lock, every time (cargo trims it to what the
    // package uses): the same versions as the project, nothing to fetch.
    let lock = dir.join("Cargo.lock");
    std::fs::copy(root.join("Cargo.lock"), &lock)
        .with_context(|| format!("copying the project's Cargo.lock to {}", lock.display()))?;
    Ok(())
}

fn cargo(jail: &Jail, dir: &Path) -> Command {
    let mut c = jail.build_command(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(dir)
        .env(
            "CARGO_TARGET_DIR",
            jail.target.clone().unwrap_or_else(target_dir),
        )
        .stdin(Stdio::null());
    if jail.is_sandbox() {
        // Nothing to fetch: the project's lock, the registry as it is.
        c.arg("--offline");
    }
    c
}

/// `cargo SUB` in `dir`, with the station's own profile.
pub(super) fn cargo_sub(jail: &Jail, dir: &Path, sub: &str) -> Command {
    let mut c = cargo(jail, dir);
    c.arg(sub);
    if RELEASE {
        c.arg("--release");
    }
    c
}

/// What one cargo build of some binaries gave: each binary's executable,
/// or the compiler's errors about it.
#[derive(Debug, Default)]
struct Built {
    exes: BTreeMap<String, PathBuf>,
    errors: BTreeMap<String, String>,
}

impl Built {
    /// `bin`'s executable, or what stopped it.
    fn take(&mut self, bin: &str) -> std::result::Result<PathBuf, String> {
        match (self.exes.remove(bin), self.errors.remove(bin)) {
            (Some(exe), None) => Ok(exe),
            (_, Some(errors)) => Err(errors),
            (None, None) => Err(format!("cargo did not build {bin}")),
        }
    }
}

/// Build the test harnesses (or the binaries) of `bins`, every binary of
/// the package if none is named, in one cargo run that goes on past a
/// binary that does not compile.
fn build_bins(jail: &Jail, dir: &Path, bins: &[&str], tests: bool) -> Result<Built> {
    // Past a binary that does not compile: `test` says it its own way.
    let mut c = if tests {
        let mut c = cargo_sub(jail, dir, "test");
        c.args(["--no-run", "--no-fail-fast"]);
        c
    } else {
        let mut c = cargo_sub(jail, dir, "build");
        c.arg("--keep-going");
        c
    };
    if bins.is_empty() {
        c.arg("--bins");
    }
    for bin in bins {
        c.args(["--bin", bin]);
    }
    let out = with_progress(
        c.arg("--message-format=json-diagnostic-rendered-ansi")
            .env("CARGO_TERM_COLOR", "never"),
    )
    .context("running cargo (is the Rust toolchain installed?)")?;
    let mut built = Built::default();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let Some(target) = msg["target"]["name"].as_str() else {
            continue;
        };
        match msg["reason"].as_str() {
            Some("compiler-artifact") => {
                if let Some(e) = msg["executable"].as_str() {
                    built.exes.insert(target.to_owned(), PathBuf::from(e));
                }
            }
            Some("compiler-message") if msg["message"]["level"] == "error" => {
                if let Some(r) = msg["message"]["rendered"].as_str() {
                    built
                        .errors
                        .entry(target.to_owned())
                        .or_default()
                        .push_str(&strip_ansi(r));
                }
            }
            _ => {}
        }
    }
    // A failure no compiler message explains (a bad manifest, a missing
    // crate) is every binary's.
    if !out.status.success() && built.errors.is_empty() {
        let why = String::from_utf8_lossy(&out.stderr).into_owned();
        for bin in bins {
            built.errors.insert((*bin).to_owned(), why.clone());
        }
        if bins.is_empty() {
            bail!("cargo failed: {why}");
        }
    }
    Ok(built)
}

/// How many crates a build compiles before it says how far it is (a
/// one-line edit compiles one; a fresh checkout's first build ~200).
const PROGRESS_AFTER: usize = 8;

/// Run cargo `c` (JSON messages on stdout) to its end, saying on stderr how
/// far a long build is: the first build of a fresh checkout compiles every
/// dependency once, a few minutes of silence otherwise.
fn with_progress(c: &mut Command) -> std::io::Result<std::process::Output> {
    let mut child = c.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()?;
    let err = child.stderr.take().map(|e| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            let _ = std::io::Read::read_to_end(&mut BufReader::new(e), &mut buf);
            buf
        })
    });
    let mut stdout = Vec::new();
    let (mut crates, start) = (0_usize, Instant::now());
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out)
            .split(b'\n')
            .map_while(std::result::Result::ok)
        {
            // A crate compiled now (cargo also reports the fresh ones).
            let has = |needle: &[u8]| line.windows(needle.len()).any(|w| w == needle);
            if has(b"\"reason\":\"compiler-artifact\"") && has(b"\"fresh\":false") {
                crates += 1;
                if crates == PROGRESS_AFTER {
                    eprintln!("building the lessons' dependencies (once: about two minutes on a fresh checkout)...");
                } else if crates > PROGRESS_AFTER && crates % 25 == 0 {
                    eprintln!(
                        "  {crates} crates built, {:.0} s",
                        start.elapsed().as_secs_f64()
                    );
                }
            }
            stdout.extend_from_slice(&line);
            stdout.push(b'\n');
        }
    }
    let status = child.wait()?;
    if crates >= PROGRESS_AFTER {
        eprintln!(
            "  built {crates} crates in {:.0} s",
            start.elapsed().as_secs_f64()
        );
    }
    let stderr = err.and_then(|h| h.join().ok()).unwrap_or_default();
    Ok(std::process::Output {
        status,
        stdout,
        stderr,
    })
}

/// Build `bin`'s test harness (or the binary itself); the executable, or
/// the compiler's errors.
fn build(
    jail: &Jail,
    dir: &Path,
    bin: &str,
    tests: bool,
) -> Result<std::result::Result<PathBuf, String>> {
    Ok(build_bins(jail, dir, &[bin], tests)?.take(bin))
}

fn strip_ansi(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// What a test harness run said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TestRun {
    pub passed: u32,
    pub failed: u32,
    /// Each failing test's name and what it said.
    pub failures: Vec<(String, String)>,
}

/// How long a lesson's tests, or its scenarios, may run: far more than
/// any solution takes (well under a second), so only a loop that never
/// ends meets it.
pub const RUN_LIMIT: Duration = Duration::from_secs(60);

/// Run `cmd` to its end, or kill it after `limit`; `None` if it was killed.
fn output_within(cmd: &mut Command, limit: Duration) -> Result<Option<std::process::Output>> {
    output_with_input(cmd, limit, None)
}

/// [`output_within`], with `input` on its stdin (then closed).
fn output_with_input(
    cmd: &mut Command,
    limit: Duration,
    input: Option<&[u8]>,
) -> Result<Option<std::process::Output>> {
    use std::os::unix::process::CommandExt;
    // Its own process group: a kill reaches whatever it started, and so
    // nothing keeps its pipes open after it.
    let mut child = cmd
        .stdin(if input.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()?;
    if let (Some(bytes), Some(mut stdin)) = (input, child.stdin.take()) {
        use std::io::Write as _;
        // A child that does not read it is its own business.
        let _ = stdin.write_all(bytes);
    }
    let pipe = |r: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = pipe(
        child
            .stdout
            .take()
            .map(|o| Box::new(o) as Box<dyn std::io::Read + Send>),
    );
    let err = pipe(
        child
            .stderr
            .take()
            .map(|e| Box::new(e) as Box<dyn std::io::Read + Send>),
    );
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if start.elapsed() > limit {
            if let Ok(pid) = i32::try_from(child.id()) {
                if pid > 1 {
                    let _ = nix::sys::signal::killpg(
                        nix::unistd::Pid::from_raw(pid),
                        nix::sys::signal::Signal::SIGKILL,
                    );
                }
            }
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (stdout, stderr) = (
        out.join().unwrap_or_default(),
        err.join().unwrap_or_default(),
    );
    Ok(status.map(|status| std::process::Output {
        status,
        stdout,
        stderr,
    }))
}

/// How many tests the harness holds (its `--list`: no test runs).
fn listed_tests(jail: &Jail, exe: &Path) -> Result<u32> {
    let out = output_within(jail.command(exe).args(["--list"]), RUN_LIMIT)
        .with_context(|| format!("listing the tests of {}", exe.display()))?
        .ok_or_else(|| anyhow!("listing the tests of {} did not end", exe.display()))?;
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.ends_with(": test"))
        .count() as u32)
}

fn run_tests(jail: &Jail, exe: &Path) -> Result<TestRun> {
    run_tests_within(jail, exe, RUN_LIMIT)
}

/// [`run_tests`], killed after `limit`.
fn run_tests_within(jail: &Jail, exe: &Path, limit: Duration) -> Result<TestRun> {
    let out = output_within(
        jail.command(exe)
            .args(["--test-threads", "1"])
            .env("RUST_BACKTRACE", "0"),
        limit,
    )
    .with_context(|| format!("running {}", exe.display()))?;
    let Some(out) = out else {
        return Ok(TestRun {
            passed: 0,
            failed: 1,
            failures: vec![(
                "the tests".to_owned(),
                format!(
                    "did not finish within {} s: is there a loop that never ends?",
                    limit.as_secs()
                ),
            )],
        });
    };
    let text = String::from_utf8_lossy(&out.stdout);
    let count = |word: &str| {
        text.lines()
            .filter(|l| l.starts_with("test ") && l.ends_with(word))
            .count() as u32
    };
    let mut failures = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in text.lines() {
        if let Some(name) = line
            .strip_prefix("---- ")
            .and_then(|l| l.strip_suffix(" stdout ----"))
        {
            failures.extend(current.take());
            current = Some((name.to_owned(), String::new()));
        } else if line == "failures:" || line.starts_with("test result:") {
            failures.extend(current.take());
        } else if let Some((_, said)) = &mut current {
            if line.starts_with("note: run with `RUST_BACKTRACE") || line.trim().is_empty() {
                continue;
            }
            // `thread 'tests::x' (123) panicked at 03_x.rs:65:9:` → `line 65:`
            if let Some(at) = line
                .strip_prefix("thread '")
                .and_then(|l| l.split_once(" panicked at "))
                .map(|(_, at)| at)
            {
                let place: Vec<&str> = at.trim_end_matches(':').rsplitn(3, ':').collect();
                if let [_, line_no, _] = place[..] {
                    let _ = write!(said, "line {line_no}: ");
                    continue;
                }
            }
            said.push_str(line);
            if line == "not yet implemented" {
                said.push_str(" (a TODO still stands here: this part is yours to write)");
            }
            said.push('\n');
        }
    }
    Ok(TestRun {
        passed: count(" ... ok"),
        failed: count(" ... FAILED"),
        failures,
    })
}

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

fn check_copy(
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

fn indent(s: &str, by: &str) -> String {
    s.lines()
        .map(|l| format!("{by}{l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A word no one can know before the run.
fn nonce() -> String {
    use std::hash::{BuildHasher as _, Hasher as _};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    format!("{:016x}", h.finish())
}

/// Drive binary `bin`'s scenarios (the hidden ones of seed `hidden`, if
/// given) and plot them into `plots`; the harness's score, if it gave a
/// complete one.
fn drive(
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
    let _ = writeln!(report, "{}", score_table(&score));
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
    Ok(Some(score))
}

/// A score's ∫|a|dt over its scenarios, the student's runs.
fn total_abs_accel(score: &LessonScore) -> f64 {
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

/// One countdown line of the northbound approach as heard.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Heard {
    /// Its arrival, s after the first line.
    at_s: f64,
    green: bool,
    left_s: f64,
}

/// Whether countdown lines follow a crosswalk light of `green_s`/`red_s`
/// (durations drawn for the run): each within its state's duration,
/// counting down within a state, two changes heard, each with the new
/// state's full duration, and the phase between them as long on the clock
/// as it is. What a node that prints without listening cannot fake.
fn follows_light(lines: &[Heard], green_s: f64, red_s: f64) -> std::result::Result<(), String> {
    let name = |h: &Heard| if h.green { "green" } else { "red" };
    let dur = |h: &Heard| if h.green { green_s } else { red_s };
    for h in lines {
        if !(0.0..=dur(h) + 0.3).contains(&h.left_s) {
            return Err(format!(
                "`{} {} s` is outside the {}'s {} s",
                name(h),
                h.left_s,
                name(h),
                dur(h)
            ));
        }
    }
    let mut changes = Vec::new();
    for w in lines.windows(2) {
        if w[0].green == w[1].green {
            if w[1].left_s > w[0].left_s + 0.15 {
                return Err(format!(
                    "{} s then {} s within one {}: a countdown goes down",
                    w[0].left_s,
                    w[1].left_s,
                    name(&w[0])
                ));
            }
        } else {
            let new = w[1];
            if !(dur(&new) - 0.4..=dur(&new) + 0.2).contains(&new.left_s) {
                return Err(format!(
                    "after the change to {} the first line says {} s; that phase lasts {} s",
                    name(&new),
                    new.left_s,
                    dur(&new)
                ));
            }
            changes.push(new);
        }
    }
    let [a, b, ..] = changes[..] else {
        return Err(format!(
            "{} change(s) of state heard, expected two",
            changes.len()
        ));
    };
    let lasted = b.at_s - a.at_s;
    if (lasted - dur(&a)).abs() > 0.5 {
        return Err(format!(
            "the {} printed lasted {lasted:.1} s, the light's lasts {} s",
            name(&a),
            dur(&a)
        ));
    }
    Ok(())
}

/// What the ROS lesson's run starts: the RSU, the station's judge (its
/// own processes, or both inside the node's sandbox) and the student's
/// node.
struct NodeRun {
    /// Held to be killed with the run.
    _rsu: Option<Killed>,
    /// The judge's lines: its stdout, or (in a sandbox) the shell's stderr.
    judge: Option<Killed>,
    node: Killed,
}

/// An RSU on an embedded master at `uri`, the judge and node `exe` against
/// it (in one sandbox when jailed: its own loopback is where they meet);
/// the node is told its car's distance and limit as private parameters.
/// The node's stdout is piped; the judge's lines come on the judge's
/// stdout, or in a sandbox on the shell's stderr (the node's own stderr
/// goes to its stdout there).
fn start_with_rsu(
    jail: &Jail,
    dir: &Path,
    exe: &Path,
    uri: &str,
    (green_s, red_s): (f64, f64),
    (distance_m, limit_mps): (f64, f64),
) -> Result<NodeRun> {
    let station = std::env::current_exe().context("finding the station executable")?;
    // In a sandbox nothing but its /tmp is writable.
    let ros_home = if jail.is_sandbox() {
        PathBuf::from("/tmp/ros-home")
    } else {
        dir.join("ros-home")
    };
    let env = |c: &mut Command| {
        c.env("ROS_MASTER_URI", uri)
            .env("ROS_IP", "127.0.0.1")
            .env("ROS_HOME", &ros_home)
            .env("RUST_LOG", "warn")
            .stdin(Stdio::null());
    };
    let (green, red) = (green_s.to_string(), red_s.to_string());
    let rsu_args = [
        "node",
        "rsu",
        "--embedded-master",
        "--green-s",
        &green,
        "--red-s",
        &red,
    ];
    let params = [
        format!("_distance_m:={distance_m:.1}"),
        format!("_limit_mps:={limit_mps:.1}"),
    ];
    let (rsu, judge, mut node_cmd) = if jail.is_sandbox() {
        // One sandbox for all three: its own loopback, where the RSU's
        // master and the nodes meet (and nothing else is).
        let mut c = jail.command("/bin/sh");
        c.arg("-c")
            .arg(format!(
                "\"$1\" {} >/dev/null 2>&1 & sleep 0.8; \"$1\" node judge >&2 2>/dev/null & sleep 0.3; exec \"$2\" \"$3\" \"$4\" 2>&1",
                rsu_args.join(" ")
            ))
            .arg("sh")
            .arg(&station)
            .arg(exe)
            .args(&params);
        (None, None, c)
    } else {
        let mut rsu_cmd = Command::new(&station);
        rsu_cmd.args(rsu_args);
        env(&mut rsu_cmd);
        let rsu = Killed(
            rsu_cmd
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .context("starting the RSU")?,
        );
        std::thread::sleep(Duration::from_millis(800));
        let mut judge_cmd = Command::new(&station);
        judge_cmd.args(["node", "judge"]);
        env(&mut judge_cmd);
        let judge = Killed(
            judge_cmd
                .stdout(Stdio::piped())
                .stderr(Stdio::null())
                .spawn()
                .context("starting the lesson's judge")?,
        );
        std::thread::sleep(Duration::from_millis(300));
        let mut c = Command::new(exe);
        c.args(&params);
        (Some(rsu), Some(judge), c)
    };
    env(&mut node_cmd);
    let node = Killed(
        std::os::unix::process::CommandExt::process_group(&mut node_cmd, 0)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .with_context(|| format!("starting {}", exe.display()))?,
    );
    Ok(NodeRun {
        _rsu: rsu,
        judge,
        node,
    })
}

/// The lines of `out` as they arrive, read on a thread.
fn collect_lines(
    out: Option<impl std::io::Read + Send + 'static>,
) -> std::sync::mpsc::Receiver<String> {
    let (tx, rx) = std::sync::mpsc::channel();
    if let Some(o) = out {
        std::thread::spawn(move || {
            for line in BufReader::new(o).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    return;
                }
            }
        });
    }
    rx
}

/// What `rx` has, and what arrives within `wait` (its writer ended).
fn drain(rx: &std::sync::mpsc::Receiver<String>, wait: Duration) -> Vec<String> {
    let end = Instant::now() + wait;
    let mut out = Vec::new();
    while let Some(left) = end.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) => out.push(line),
            Err(_) => break,
        }
    }
    out
}

/// The ROS lesson: an RSU on an embedded master, the student's node
/// against it; its countdown lines must arrive and count down, and what it
/// publishes on `/advised_speed` (heard by the station's judge) must be
/// the lesson's advice for each SPaT.
fn node(jail: &Jail, dir: &Path, bin: &str, report: &mut String) -> Result<bool> {
    let exe = match build(jail, dir, bin, false)? {
        Ok(exe) => exe,
        Err(errors) => {
            let _ = writeln!(report, "does not build:\n{errors}");
            return Ok(false);
        }
    };
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .context("finding a free port for the master")?;
    let uri = format!("http://127.0.0.1:{port}/");
    // What the node cannot know unless it listens and reads its
    // parameters: the light's durations, 4.0 s (the minimum green) to
    // 9.0 s in tenths; the car's limit, 4 to 8 m/s, and its distance, one
    // that the limit covers in 30 to 60 % of the red (so part of each red
    // advises less than the limit).
    let draw = u64::from_str_radix(&nonce(), 16).unwrap_or(0);
    let pick = |k: u64, n: u64| f64::from(u32::try_from(k % n).unwrap_or(0)) / 10.0;
    let (green_s, red_s) = (4.0 + pick(draw, 51), 4.0 + pick(draw / 51, 51));
    let limit_mps = 4.0 + pick(draw / 2601, 41);
    let share = 0.3 + pick(draw / 2601 / 41, 4);
    let distance_m = (limit_mps * red_s * share * 10.0).round() / 10.0;
    let mut run = start_with_rsu(
        jail,
        dir,
        &exe,
        &uri,
        (green_s, red_s),
        (distance_m, limit_mps),
    )?;
    let judged = match run.judge.as_mut() {
        Some(j) => collect_lines(j.0.stdout.take()),
        None => collect_lines(run.node.0.stderr.take()),
    };
    // Long enough for two changes from anywhere in the cycle.
    let listen = Duration::from_secs_f64(green_s + red_s) + NODE_LISTEN_EXTRA;
    let lines = read_lines(&mut run.node.0, NODE_FIRST_LINE, listen);
    let stderr = run.node.0.stderr.take();
    drop(run);
    let heard: Vec<judge::Heard> = drain(&judged, Duration::from_millis(500))
        .iter()
        .filter_map(|l| judge::Heard::parse(l))
        .collect();
    Ok(node_verdict(
        &lines,
        stderr,
        &heard,
        (green_s, red_s),
        (distance_m, limit_mps),
        report,
    ))
}

/// The ROS lesson's verdict on what the node printed (`lines`, its
/// `stderr`) and what the judge heard, for the light and the car drawn.
fn node_verdict(
    lines: &[(f64, String)],
    stderr: Option<std::process::ChildStderr>,
    heard: &[judge::Heard],
    (green_s, red_s): (f64, f64),
    (distance_m, limit_mps): (f64, f64),
    report: &mut String,
) -> bool {
    let good: Vec<Heard> = lines
        .iter()
        .filter_map(|(at_s, line)| {
            let mut w = line.split_whitespace();
            let (g, state, t, unit) = (w.next()?, w.next()?, w.next()?, w.next()?);
            (g == "northbound" && matches!(state, "green" | "red") && unit == "s")
                .then(|| {
                    Some(Heard {
                        at_s: *at_s,
                        green: state == "green",
                        left_s: t.parse().ok()?,
                    })
                })
                .flatten()
        })
        .collect();
    let _ = writeln!(
        report,
        "your node printed {} lines; the last ones:",
        lines.len()
    );
    for (_, line) in lines.iter().rev().take(3).rev() {
        let _ = writeln!(report, "  {line}");
    }
    let follows = follows_light(&good, green_s, red_s);
    if good.len() >= NODE_LINES && follows.is_ok() {
        let _ = writeln!(
            report,
            "the countdown arrives, counts down and follows the light ({green_s} s green, {red_s} s red this run)"
        );
        return match judge::advice_follows(heard, distance_m, limit_mps) {
            Ok(n) => {
                let _ = writeln!(
                    report,
                    "and the station heard {n} messages on {} that follow the rule ({distance_m} m away, limit {limit_mps} m/s this run)",
                    judge::TOPIC
                );
                true
            }
            Err(why) => {
                let _ = writeln!(
                    report,
                    "but its advice on {} does not follow the rule: {why}",
                    judge::TOPIC
                );
                false
            }
        };
    }
    if let (true, Err(why)) = (good.len() >= NODE_LINES, &follows) {
        let _ = writeln!(
            report,
            "the lines do not follow the light ({green_s} s green, {red_s} s red this run): {why}: print each message's own countdown"
        );
        return false;
    }
    if lines.is_empty() {
        let mut err = String::new();
        if let Some(mut s) = stderr {
            let _ = std::io::Read::read_to_string(&mut s, &mut err);
        }
        let _ = writeln!(
            report,
            "no line within {} s: does it subscribe to /spat and print each countdown?\n{}",
            NODE_FIRST_LINE.as_secs(),
            indent(err.trim_end(), "  ")
        );
    } else {
        let _ = writeln!(
            report,
            "expected at least {NODE_LINES} lines `northbound green|red <s> s` counting down"
        );
    }
    false
}

/// A child killed when dropped.
struct Killed(std::process::Child);

impl Drop for Killed {
    fn drop(&mut self) {
        // Its process group too, when it leads one (a sandbox's shell).
        if let Ok(pid) = i32::try_from(self.0.id()) {
            if pid > 1 {
                let _ = nix::sys::signal::killpg(
                    nix::unistd::Pid::from_raw(pid),
                    nix::sys::signal::Signal::SIGKILL,
                );
            }
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Lines a child prints: wait up to `first` for the first, then listen
/// for `then`.
/// The lines `child` prints, each with its arrival (s after the first):
/// for `first` until the first, then for `then`.
fn read_lines(
    child: &mut std::process::Child,
    first: Duration,
    then: Duration,
) -> Vec<(f64, String)> {
    let Some(out) = child.stdout.take() else {
        return Vec::new();
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                return;
            }
        }
    });
    let mut lines = Vec::new();
    let start = Instant::now();
    let mut deadline = start + first;
    let mut first_at = start;
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) => {
                if lines.is_empty() {
                    first_at = Instant::now();
                    deadline = first_at + then;
                }
                lines.push((first_at.elapsed().as_secs_f64(), line));
            }
            Err(_) => break,
        }
    }
    lines
}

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

/// `station lesson watch [N]`: run the lesson, and again at every save of
/// its file (file events, with a poll behind them); `h` + enter shows a
/// hint, `n` moves to the next lesson, `q` quits. Without N: the first
/// lesson not yet passed.
pub fn watch(work: &Work, n: Option<u8>, out: &mut dyn std::io::Write) -> Result<()> {
    let state = work.state()?;
    let mut n = match n {
        Some(n) => lesson(n)?.number,
        None => LESSONS
            .iter()
            .find(|l| !state.lessons.get(&l.number).is_some_and(|p| p.passed))
            .map_or(1, |l| l.number),
    };
    let (tx, inputs) = std::sync::mpsc::channel::<Input>();
    let keys_tx = tx.clone();
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines().map_while(Result::ok) {
            if keys_tx.send(Input::Key(line.trim().to_owned())).is_err() {
                return;
            }
        }
    });
    // File events where the file system gives them (a save is seen at
    // once); the poll below catches a save where they do not arrive.
    let events = tx.clone();
    let watcher = notify::recommended_watcher(move |e: notify::Result<notify::Event>| {
        if e.is_ok() {
            let _ = events.send(Input::Changed);
        }
    })
    .and_then(|mut w| {
        notify::Watcher::watch(&mut w, &work.dir, notify::RecursiveMode::NonRecursive)?;
        Ok(w)
    });
    let _watcher = match watcher {
        Ok(w) => Some(w),
        Err(e) => {
            writeln!(
                out,
                "no file events here ({e}): looking at the file every {} ms",
                WATCH_POLL.as_millis()
            )?;
            None
        }
    };
    drop(tx);
    let mtime = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let mut seen = None;
    loop {
        let l = lesson(n)?;
        let file = work.file(l);
        let now = mtime(&file);
        if now != seen {
            seen = now;
            let o = run(work, n, None)?;
            writeln!(out, "{}", o.report)?;
            writeln!(
                out,
                "watching {} (save to run again; h hint, n next, q quit)",
                file.display()
            )?;
            out.flush()?;
        }
        match inputs.recv_timeout(WATCH_POLL) {
            Ok(Input::Key(k)) if k == "q" => return Ok(()),
            Ok(Input::Key(k)) if k == "h" => writeln!(out, "{}", hint(work, n)?)?,
            Ok(Input::Key(k)) if k == "n" => {
                if usize::from(n) < LESSONS.len() {
                    n += 1;
                    seen = None;
                }
            }
            // An editor saves in steps: let it finish before reading.
            Ok(Input::Changed) => std::thread::sleep(SAVE_SETTLE),
            Ok(Input::Key(_)) | Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                std::thread::sleep(WATCH_POLL);
            }
        }
    }
}

/// What `watch` waits for.
enum Input {
    /// A line typed (h, n, q).
    Key(String),
    /// Something in the lessons folder changed.
    Changed,
}

/// How long after a file event `watch` reads the file.
const SAVE_SETTLE: Duration = Duration::from_millis(100);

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

    #[test]
    fn a_countdown_must_follow_the_light_it_heard() {
        // 10 lines a second of a light 5 s green, 7 s red, heard from 1.2 s
        // before a change to red.
        let light = |at_s: f64| {
            let t = (at_s + 3.8) % 12.0;
            if t < 5.0 {
                (true, 5.0 - t)
            } else {
                (false, 12.0 - t)
            }
        };
        let heard: Vec<Heard> = (0..100)
            .map(|k| {
                let at_s = f64::from(k) / 10.0 + 0.05;
                let (green, left_s) = light(at_s);
                Heard {
                    at_s,
                    green,
                    left_s,
                }
            })
            .collect();
        assert_eq!(follows_light(&heard, 5.0, 7.0), Ok(()));
        assert!(follows_light(&heard, 5.0, 7.5)
            .unwrap_err()
            .contains("that phase lasts 7.5 s"));
        assert!(follows_light(&heard[..60], 5.0, 7.0)
            .unwrap_err()
            .contains("1 change(s)"));
        // Printed without listening: 6 s phases, guessed.
        let guessed: Vec<Heard> = (0..150)
            .map(|k| Heard {
                at_s: f64::from(k) / 10.0,
                green: (k / 60) % 2 == 0,
                left_s: 6.0 - f64::from(k % 60) / 10.0,
            })
            .collect();
        assert!(
            follows_light(&guessed, 6.0, 6.8).is_err(),
            "a red guessed 0.8 s short fails"
        );
        assert!(follows_light(&guessed, 5.5, 7.0)
            .unwrap_err()
            .contains("outside the green's 5.5 s"));
        let up = [
            Heard {
                at_s: 0.0,
                green: false,
                left_s: 3.0,
            },
            Heard {
                at_s: 0.1,
                green: false,
                left_s: 4.0,
            },
        ];
        assert!(follows_light(&up, 5.0, 7.0)
            .unwrap_err()
            .contains("goes down"));
    }

    #[test]
    fn a_run_that_never_ends_is_killed_at_its_limit() {
        let out = output_within(
            Command::new("/bin/sh").args(["-c", "echo started; sleep 30"]),
            Duration::from_millis(300),
        )
        .unwrap();
        assert!(out.is_none(), "killed");
        let out = output_within(
            Command::new("/bin/sh").args(["-c", "echo done; exit 3"]),
            Duration::from_secs(30),
        )
        .unwrap()
        .expect("finished");
        assert_eq!(out.status.code(), Some(3));
        assert_eq!(out.stdout, b"done\n");
    }

    #[test]
    fn a_failing_tests_output_is_read_into_names_and_messages() {
        let dir = std::env::temp_dir().join(format!("lesson-parse-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fake = dir.join("fake-tests");
        std::fs::write(
            &fake,
            "#!/bin/sh\ncat <<'X'\nrunning 2 tests\ntest tests::a ... ok\ntest tests::b ... FAILED\n\nfailures:\n\n---- tests::b stdout ----\n\nthread 'tests::b' (7) panicked at 05_crosswalk.rs:40:9:\n25/25 at 3 s: expected 22\nnote: run with `RUST_BACKTRACE=1`\n\n\nfailures:\n    tests::b\n\ntest result: FAILED. 1 passed; 1 failed\nX\nexit 101\n",
        )
        .unwrap();
        std::fs::set_permissions(&fake, std::os::unix::fs::PermissionsExt::from_mode(0o755))
            .unwrap();
        let t = run_tests(&Jail::none(), &fake).unwrap();
        assert_eq!((t.passed, t.failed), (1, 1));
        assert_eq!(
            t.failures,
            [(
                "tests::b".to_owned(),
                "line 40: 25/25 at 3 s: expected 22\n".to_owned()
            )]
        );
        // A TODO the student has not filled in yet says so.
        std::fs::write(
            &fake,
            "#!/bin/sh\ncat <<'X'\ntest tests::c ... FAILED\n\nfailures:\n\n---- tests::c stdout ----\n\nthread 'tests::c' (7) panicked at 01_haversine.rs:20:5:\nnot yet implemented\n\nfailures:\n    tests::c\n\ntest result: FAILED. 0 passed; 1 failed\nX\nexit 101\n",
        )
        .unwrap();
        let t = run_tests(&Jail::none(), &fake).unwrap();
        assert_eq!(
            t.failures,
            [(
                "tests::c".to_owned(),
                "line 20: not yet implemented (a TODO still stands here: this part is yours to write)\n"
                    .to_owned()
            )]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
