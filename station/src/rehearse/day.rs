//! The day, step by step: each command of the page run on the laptop as
//! the instructor types it (in its network namespace, from the day's
//! folder, `station` on the `PATH`), each console in tmux, each `Keys:`
//! paragraph typed into it; what each step must leave behind is checked
//! as it ends.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};
use clap::Parser as _;

use super::checks::Check;
use super::lot::Lot;
use crate::cli::{Cli, LessonCmd};
use crate::launch::file::LaunchFile;

/// The student whose advisor the rehearsal hands in (the project's own
/// solution: a passing one).
pub const STUDENT: &str = "alice";

/// The day: the lot, the laptop's folder and environment, what ran.
pub struct Day {
    pub lot: Lot,
    pub dir: PathBuf,
    pub station: PathBuf,
    pub env: Vec<(String, String)>,
    /// The launch file as the page has it.
    pub page_file: LaunchFile,
    /// The world's receiver link for the GPS car, if the launch has one.
    pub gps: Option<(String, PathBuf)>,
    pub checks: Vec<Check>,
    /// Every command of the page, as run.
    pub ran: Vec<String>,
    pub n: usize,
    pub started: Instant,
    pub board: Child,
    pub board_log: PathBuf,
}

impl std::fmt::Debug for Day {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Day")
            .field("dir", &self.dir)
            .field("ran", &self.ran)
            .finish_non_exhaustive()
    }
}

/// The kinds of command the page may hold: what the rehearsal runs them
/// as. Anything else on the page is an error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Kind {
    /// A console, left open for the keys that follow.
    Console,
    /// A headless session to its end (the dry run).
    Run,
    /// The all-stop from a second terminal, while a console is open.
    AllStop { set: bool },
    /// A student's lesson, built and judged in their folder.
    LessonRun { n: u8 },
    /// The grades, written where the command says.
    Grade,
    /// Every other command of the station: run to its end, exit 0.
    Tool,
}

/// The words of `cmd` as `station` parses them: leading `VAR=value`
/// words and a `> file` redirection left out.
#[must_use]
pub fn words(cmd: &str) -> Vec<&str> {
    cmd.split_whitespace()
        .skip_while(|w| w.contains('=') && !w.starts_with('-'))
        .take_while(|w| !w.starts_with('>'))
        .collect()
}

/// What the page's command `cmd` is.
///
/// # Errors
/// Not a `station` command, or not one the rehearsal can run.
pub fn kind(cmd: &str) -> Result<Kind> {
    use crate::cli::Command as C;
    let w = words(cmd);
    if w.first() != Some(&"station") {
        bail!("{cmd:?}: not a station command (the rehearsal runs only those)");
    }
    let cli = Cli::try_parse_from(&w).map_err(|e| anyhow!("{cmd:?}: {}", e.kind()))?;
    Ok(match cli.command {
        Some(C::Console { .. }) => Kind::Console,
        Some(C::Run { .. }) => Kind::Run,
        Some(C::AllStop { order, .. }) => Kind::AllStop { set: order == "set" },
        Some(C::Lesson {
            command: LessonCmd::Run { n, .. },
            ..
        }) => Kind::LessonRun { n },
        Some(C::Lesson {
            command: LessonCmd::Grade { .. },
            ..
        }) => Kind::Grade,
        Some(C::Course(_) | C::Analyze { .. }) => Kind::Tool,
        _ => bail!("{cmd:?}: not a command a lot day runs (console, run, course, all-stop, lesson run, lesson grade, analyze)"),
    })
}

impl Day {
    /// Say how far the day is, on stderr.
    pub fn say(&self, what: &str) {
        let t = self.started.elapsed().as_secs();
        eprintln!("rehearsal {:>2}:{:02} {what}", t / 60, t % 60);
    }

    /// Record a check, and say it.
    pub fn check(&mut self, c: Check) {
        self.say(&format!(
            "{} {}: {}",
            if c.ok { "ok" } else { "FAILED" },
            c.what,
            c.detail
        ));
        self.checks.push(c);
    }

    /// A command of the page that needs no console: run, and what it
    /// must leave behind checked.
    ///
    /// # Errors
    /// It failed, or it is a console's or needs one.
    pub fn command(&mut self, cmd: &str, kind: &Kind) -> Result<()> {
        match kind {
            Kind::Run => self.dry_run(cmd),
            Kind::LessonRun { n } => {
                self.hand_in(cmd, *n)?;
                self.tool(cmd)
            }
            Kind::Grade => self.grade(cmd),
            Kind::Tool | Kind::AllStop { .. } => self.tool(cmd),
            Kind::Console => bail!("a console is run by the script, in tmux"),
        }
    }

    /// `cmd` in a shell on the laptop, from the day's folder.
    #[must_use]
    pub fn shell(&self, cmd: &str) -> Command {
        let laptop = self.lot.machine("laptop").expect("the lot has a laptop");
        let mut c = Lot::command(laptop, "sh");
        c.args(["-c", cmd])
            .current_dir(&self.dir)
            .envs(self.env.iter().map(|(k, v)| (k, v)))
            .stdin(Stdio::null());
        c
    }

    /// Run `cmd` to its end; it must exit 0. Its output is kept in the
    /// day's `logs/`.
    ///
    /// # Errors
    /// It did not start, or failed.
    pub fn tool(&mut self, cmd: &str) -> Result<()> {
        let out = self.shell(cmd).output().context("running it")?;
        let log = self
            .dir
            .join("logs")
            .join(format!("{:02}-command.log", self.n));
        let text = format!(
            "$ {cmd}\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let _ = std::fs::write(&log, &text);
        if !out.status.success() {
            bail!("it failed ({}):\n{}", out.status, tail(&text, 40));
        }
        Ok(())
    }

    /// The dry run: the day's launch simulated on the laptop, to its end,
    /// with no red crossing in its summary.
    fn dry_run(&mut self, cmd: &str) -> Result<()> {
        self.tool(cmd)?;
        let log = self
            .dir
            .join("logs")
            .join(format!("{:02}-command.log", self.n));
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        let viol = summary_column(&text, "viol");
        self.check(Check::new(
            "dry run: no red crossing",
            !viol.is_empty() && viol.iter().all(|v| *v == 0.0),
            format!("red crossings by car: {viol:?}"),
        ));
        Ok(())
    }

    /// Before `lesson run N` in a student's folder (`STATION_LESSONS_DIR`
    /// of the command): the student's passing copy is there.
    fn hand_in(&mut self, cmd: &str, n: u8) -> Result<()> {
        let folder = cmd
            .split_whitespace()
            .find_map(|w| w.strip_prefix("STATION_LESSONS_DIR="))
            .ok_or_else(|| {
                anyhow!(
                    "a student's lesson runs in their folder: STATION_LESSONS_DIR=... is missing"
                )
            })?;
        let l = lessons::catalogue::lesson_by_number(n)
            .ok_or_else(|| anyhow!("there is no lesson {n}"))?;
        let dir = self.dir.join(folder);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        std::fs::write(dir.join(l.file), l.solution)
            .with_context(|| format!("handing in {}", l.file))?;
        self.say(&format!(
            "{folder}/{}: a student's passing copy, handed in",
            l.file
        ));
        Ok(())
    }

    /// The grades: written to the command's `> FILE`, a row per graded
    /// lesson, every one passed.
    fn grade(&mut self, cmd: &str) -> Result<()> {
        let file = cmd
            .split_once('>')
            .map(|(_, f)| f.trim().to_owned())
            .ok_or_else(|| anyhow!("the grades go to a file: `> FILE` is missing"))?;
        self.tool(cmd)?;
        let text = std::fs::read_to_string(self.dir.join(&file))
            .with_context(|| format!("the grade file {file}"))?;
        let rows = text
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .count();
        self.check(Check::new(
            "grade file written",
            rows > 0,
            format!("{file}: {rows} rows"),
        ));
        Ok(())
    }

    /// The sessions' bags in the day's `sessions/`.
    #[must_use]
    pub fn bags(&self) -> BTreeSet<PathBuf> {
        std::fs::read_dir(self.dir.join("sessions"))
            .map(|d| {
                d.filter_map(Result::ok)
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|x| x == "bag"))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Wait for `cond`, up to `within`, looking every 200 ms.
    ///
    /// # Errors
    /// It did not hold in time: `what` says what was awaited.
    pub fn wait(&self, what: &str, within: Duration, mut cond: impl FnMut() -> bool) -> Result<()> {
        let start = Instant::now();
        while !cond() {
            if start.elapsed() > within {
                bail!("waited {within:?} for {what}");
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        Ok(())
    }

    /// The laptop's `var`.
    #[must_use]
    pub fn env_of(&self, var: &str) -> String {
        self.env
            .iter()
            .find(|(k, _)| k == var)
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    }

    /// A path in the day's folder.
    #[must_use]
    pub fn path(&self, p: impl AsRef<Path>) -> PathBuf {
        self.dir.join(p)
    }
}

/// The last `n` lines of `text`.
#[must_use]
pub fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// A column of `station run`'s cars table, by its header.
#[must_use]
pub fn summary_column(text: &str, column: &str) -> Vec<f64> {
    let mut lines = text.lines().skip_while(|l| !l.starts_with("car "));
    let Some(header) = lines.next() else {
        return Vec::new();
    };
    // Headers of two words (`time s`, `v m/s`, `|a| run`): one column.
    let mut names: Vec<String> = Vec::new();
    for w in header.split_whitespace() {
        match names.last_mut() {
            Some(last) if ["s", "m/s", "run", "win"].contains(&w) => {
                last.push(' ');
                last.push_str(w);
            }
            _ => names.push(w.to_owned()),
        }
    }
    let Some(k) = names.iter().position(|h| h == column) else {
        return Vec::new();
    };
    lines
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().nth(k)?.parse().ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pages_kinds_of_command_are_known_and_others_refused() {
        assert_eq!(
            kind("station console lot-day.yaml --set car3.driver=lesson-11").unwrap(),
            Kind::Console
        );
        assert_eq!(
            kind("STATION_LESSONS_DIR=submissions/alice station lesson run 11").unwrap(),
            Kind::LessonRun { n: 11 }
        );
        assert_eq!(
            kind("station lesson grade --lessons 11 submissions/alice > grades.csv").unwrap(),
            Kind::Grade
        );
        assert_eq!(
            kind("station all-stop set --key k --car car1").unwrap(),
            Kind::AllStop { set: true }
        );
        assert!(kind("rm -rf sessions").is_err());
        assert!(kind("station experiment").is_err());
        assert!(kind("station console --no-such-flag").is_err());
    }

    #[test]
    fn a_summary_column_is_read_by_its_header() {
        let text = "scenario x\n\ncar      lane  finished   time s  stops   viol    v m/s  |a| run  |a| win\n\
                    car1 n true 50 1 0 1.27 3.252 0.000\ncar2 s true 60 0 2 1.99 1.981 0.000\n\nmore";
        assert_eq!(summary_column(text, "viol"), [0.0, 2.0]);
        assert_eq!(summary_column(text, "|a| run"), [3.252, 1.981]);
        assert!(summary_column("nothing", "viol").is_empty());
    }
}
