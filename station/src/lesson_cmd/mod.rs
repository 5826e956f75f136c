//! `station lesson`: the lessons, rustlings-style, offline, on plain cargo.
//!
//! A student works on copies of the exercises in a work folder
//! (`lessons/work/` of the checkout, or `--dir`, or `STATION_LESSONS_DIR`).
//! The folder is a small cargo package this module writes: one binary per
//! lesson (`l01` ...), built against the project's crates in the target
//! folder of the station's own build (the checkout's `target/`, with the
//! station's profile and features), so the first run reuses what the
//! station's build compiled and a one-line edit rebuilds one binary.
//! Progress (attempts, passes, best scores, hints seen) is kept in
//! `progress.json` beside the copies.
//!
//! One job per module:
//!
//! - [`work`]: the work folder, its copies and `progress.json`;
//! - [`package`]: the work folder's cargo package, written and built;
//! - [`exec`]: child processes with time limits, the harness's output read;
//! - [`run`]: `run N`: the judged copy's tests, a driving lesson's scenarios
//!   (the exercise's `main` prints a `LessonScore` as JSON) and plots;
//! - [`node_run`]: the ROS lesson's node against an RSU on an embedded
//!   master, heard by [`judge`];
//! - [`student`]: list, hint, reset, solution, report;
//! - [`watch`]: `watch`, a run at every save;
//! - [`check`]: the maintainer's checker (with [`mutants`]);
//! - [`grade`]: the instructor's verdict, in the sandbox of [`jail`].

pub mod car;
pub mod cases;
pub mod check;
pub mod decide;
pub mod differential;
pub mod exec;
pub mod grade;
pub mod jail;
pub mod judge;
pub mod mistakes;
pub mod mutants;
pub mod node_run;
pub mod package;
pub mod remote;
pub mod run;
pub mod student;
pub mod subject;
pub mod watch;
pub mod work;

pub use check::check;
pub use jail::Jail;
pub use node_run::{NODE_FIRST_LINE, NODE_LISTEN_EXTRA};
pub use run::{lesson_verdict, run};
pub use student::{default_student, hint, list, report, reset, solution};
pub use watch::{watch, WATCH_POLL};
pub use work::{default_dir, lesson_exe, Work};

/// `station lesson ...`: the command line's subcommand run in the work
/// folder `dir` (default: the checkout's), its text printed; whether it
/// passed.
///
/// # Errors
/// The subcommand's.
pub fn from_cli(
    dir: Option<std::path::PathBuf>,
    command: crate::cli::LessonCmd,
) -> anyhow::Result<bool> {
    use crate as station;
    use crate::cli::LessonCmd;
    use station::lesson_cmd as l;
    let dir = dir.unwrap_or_else(l::default_dir);
    let work = || l::Work::open(&dir);
    let (text, ok) = match command {
        LessonCmd::Check { no_mutants, mutate } => {
            l::check(&dir.join("check"), !no_mutants, &mutate)?
        }
        LessonCmd::List => (l::list(&work()?)?, true),
        LessonCmd::Run { n, out } => {
            let o = l::run(&work()?, n, out.as_deref())?;
            (o.report, o.passed)
        }
        LessonCmd::Watch { n } => {
            l::watch(&work()?, n, &mut std::io::stdout())?;
            (String::new(), true)
        }
        LessonCmd::Hint { n } => (l::hint(&work()?, n)?, true),
        LessonCmd::Reset { n } => (l::reset(&work()?, n)?, true),
        LessonCmd::Solution { n } => (l::solution(&work()?, n)?, true),
        LessonCmd::Grade {
            paths,
            json,
            no_sandbox,
            seed,
            scratch,
            target_dir,
            lessons: only,
        } => {
            let scratch =
                scratch.unwrap_or_else(|| lessons::checkout().join("target").join("lessons-grade"));
            let seed = seed.unwrap_or_else(l::grade::fresh_seed);
            eprintln!("hidden scenarios: seed {seed}");
            let opts = l::grade::GradeOptions {
                target: target_dir.unwrap_or_else(|| scratch.join("target")),
                scratch,
                sandbox: !no_sandbox,
                seed,
                only,
            };
            let rows = l::grade::grade(&paths, &opts)?;
            let text = if json {
                serde_json::to_string_pretty(&rows)?
            } else {
                l::grade::csv(&rows)
            };
            (text, rows.iter().all(|r| r.passed))
        }
        LessonCmd::Leaderboard { files } => (l::grade::leaderboard(&files)?, true),
        LessonCmd::Report { json, student } => (
            l::report(&work()?, json, &student.unwrap_or_else(l::default_student))?,
            true,
        ),
    };
    crate::emit(&text);
    Ok(ok)
}
