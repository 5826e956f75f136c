//! The operator's station, behind the `station` command.
//!
//! - [`console`]: the terminal UI as state ([`console::App`], updated by
//!   actions) and view, its event loop and its ROS link;
//!   [`console_cmd`] wires them to the terminal, the supervisor and the
//!   recording journal.
//! - [`launch`]: launch files (typed, checked at load, shipped scenarios
//!   inside the binary) and the processes a session runs.
//! - [`supervisor`]: child processes in their own groups, output as events,
//!   the restart policy, stops in steps; local or over ssh.
//! - [`run_cmd`]: a session headless, with its summary.
//! - [`journal`], [`record_cmd`]: crash-safe recording of a lane.
//! - [`course_cmd`]: course files (check, import).
//! - [`experiment_cmd`], [`plot`]: the paper's experiment, its tables and
//!   plots; [`analyze_cmd`]: the paper's real drives.
//! - [`rehearse`]: the book's lot day run on one machine (a network
//!   namespace per machine), its page's commands as the script.

pub mod all_stop_cmd;
pub mod analyze_cmd;
pub mod bag;
pub mod cli;
pub mod clocks;
pub mod console;
pub mod console_cmd;
pub mod course_cmd;
pub mod experiment_cmd;
pub mod faults_cmd;
pub mod gps;
pub mod journal;
pub mod keys_cmd;
pub mod launch;
pub mod lesson_cmd;
pub mod light_cmd;
pub mod plot;
pub mod proxy;
pub mod record_cmd;
pub mod rehearse;
pub mod restart_sweep;
pub mod run_cmd;
pub mod session;
pub mod session_bag;
pub mod supervisor;
pub mod tcpros;
pub mod v2x_cmd;

/// Write to stdout; a reader that went away (`| head`) is not an error.
pub fn emit(text: &str) {
    use std::io::Write as _;
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(text.as_bytes()).and_then(|()| o.flush());
}
