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

pub mod check;
pub mod exec;
pub mod grade;
pub mod jail;
pub mod judge;
pub mod mutants;
pub mod node_run;
pub mod package;
pub mod run;
pub mod student;
pub mod watch;
pub mod work;

pub use check::check;
pub use jail::Jail;
pub use node_run::{NODE_FIRST_LINE, NODE_LISTEN_EXTRA};
pub use package::lesson_exe;
pub use run::{judge, run};
pub use student::{default_student, hint, list, report, reset, solution};
pub use watch::{watch, WATCH_POLL};
pub use work::{default_dir, Work};
