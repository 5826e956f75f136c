//! The `station` command line: every command, option and example, as
//! clap types (parsing only; `main.rs` dispatches). Its `--help` is held to
//! a snapshot, and every `station ...` command the README and the book
//! show must parse.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

mod experiment;
mod lesson;
mod session;
mod tools;

pub use experiment::{positive_speed, unit_weight, ExperimentArgs, SweepArgs, SweepMode};
pub use lesson::LessonCmd;
pub use session::{SessionArgs, Start};
pub use tools::{CourseCmd, FaultTool, LightCmd, NodeCmd, RecordCmd, RehearseArgs, V2xCmd};

/// The operator's station for infrastructure-assisted intersection control.
///
/// With no command it opens the console on the built-in simulated crosswalk
/// lot (`station console builtin:sim-crosswalk`): no ROS install needed.
#[derive(Debug, Parser)]
#[command(
    version,
    about,
    after_help = "Examples:\n  station                                  the console on the simulated lot\n  station console builtin:sim-four-way     the four-way light\n  station run builtin:sim-crosswalk        the same lot headless, with a summary\n  station experiment --out results         the paper's experiment"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// With no command: the console's options (`station --journal-dir
    /// lanes` is `station console --journal-dir lanes`).
    #[command(flatten)]
    pub console: ConsoleArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The console's options (also `station`'s, with no command).
#[derive(Debug, clap::Args)]
pub struct ConsoleArgs {
    #[command(flatten)]
    pub session: SessionArgs,
    /// Where recordings are journaled and saved.
    #[arg(long, default_value = ".")]
    pub journal_dir: PathBuf,
    /// Travel between recorded waypoints, m.
    #[arg(long, default_value_t = 3.0)]
    pub spacing_m: f64,
    /// A USB GPS receiver to record from, `DEV[:BAUD]` (9600 unless
    /// given): it appears among the cars as usb-gps.
    #[arg(long, value_name = "DEV[:BAUD]")]
    pub gps_serial: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Course (waypoint) files.
    #[command(subcommand)]
    Course(CourseCmd),
    /// The paper's experiment in the simulator: light configs × drivers, one
    /// car per lane (or platoons, with car following), two laps, every
    /// driver under one speed cap; prints the paper's tables beside ours,
    /// the fair end of run, the queues, and a Pareto plot with --out.
    #[command(
        after_help = "Examples:\n  station experiment --configs 25/25 --drivers human,glide --out results\n  station experiment --cars-per-lane 1,4 --sweep 10"
    )]
    Experiment(ExperimentArgs),
    /// The operator's console: launch a scenario, supervise its processes
    /// and show the lot, the light, the cars and the processes live; edit
    /// the light and record lanes.
    #[command(after_help = "Example: station console builtin:sim-four-way --journal-dir lanes")]
    Console {
        /// A launch file, or a built-in scenario: builtin:sim-crosswalk,
        /// builtin:sim-four-way, builtin:sim-v2x, builtin:real-lot.
        #[arg(default_value = crate::launch::DEFAULT_SCENARIO)]
        scenario: String,
        #[command(flatten)]
        options: ConsoleArgs,
    },
    /// Run a scenario headless: start its processes, supervise them, and
    /// print the processes' final states and each car's figures when the
    /// simulation ends.
    #[command(after_help = "Example: station run builtin:sim-crosswalk")]
    Run {
        /// A launch file, or a built-in scenario (see `station console --help`).
        scenario: String,
        #[command(flatten)]
        session: SessionArgs,
        /// Stop after this many seconds (the real lot has no end of its own).
        #[arg(long)]
        duration_s: Option<f64>,
    },
    /// Record a lane from GPS fixes, journaled to disk as it goes.
    #[command(subcommand)]
    Record(RecordCmd),
    /// Figures of the paper's real drive CSVs and of the station's session
    /// bags (same metrics as the simulator's runs; a bag's red-light
    /// crossings judged from its /spat), with a bag's plots.
    #[command(
        after_help = "Examples:\n  station analyze \"$REU2024_DIR\"/comfort_bags/michaels_bags/csv/*.csv\n  station analyze sessions/sim-crosswalk-20261215-074301.bag --plots plots"
    )]
    Analyze {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Write each bag's speed plot and time-space diagram (PNG and SVG) here.
        #[arg(long, value_name = "DIR")]
        plots: Option<PathBuf>,
    },
    /// The fault sweep: randomized runs of the lot under SPaT loss,
    /// latency, outages, duplicates and reordering, GPS spikes and RSU
    /// restarts, each beside a clean twin; prints red-light crossings,
    /// collisions, and what the faults cost in stops and ∫|a|dt, then glide
    /// under 30 % loss against the human. Exits non-zero on any crossing or
    /// collision.
    #[command(
        after_help = "Examples:\n  station faults --runs 200\n  station faults --course builtin:lot-and-corridor --mode four-way --cars-per-lane 4"
    )]
    Faults {
        #[command(flatten)]
        sweep: SweepArgs,
        #[command(subcommand)]
        tool: Option<FaultTool>,
    },
    /// Run one ROS node, as the `rsu`, `sim` and `vehicle` binaries do (the
    /// console and `station run` start their nodes this way).
    #[command(subcommand)]
    Node(NodeCmd),
    /// The physical light: a board emulator for classes without hardware.
    #[command(subcommand)]
    Light(LightCmd),
    /// The RSU's standard broadcast (`rsu --v2x`, `light: { v2x: ... }`):
    /// capture it to a file Wireshark opens, and decode a capture field by
    /// field.
    #[command(subcommand)]
    V2x(V2xCmd),
    /// The lot's PKI for the secured broadcast (IEEE 1609.2): a root, an
    /// RSU's ticket, the root exported for the cars (a lot launch makes
    /// and renews them itself).
    #[command(subcommand)]
    Keys(crate::keys_cmd::KeysCmd),
    /// The operator's all-stop from any terminal: every car brakes to rest
    /// and holds, and the light shows all-red, until `release` (the
    /// console's `space` and `G`). Signed with the lot's key, sent straight
    /// to the cars (it works with the RSU down).
    #[command(
        after_help = "Examples:\n  station all-stop set --key lot-keys/spat.key --car car1 --car car2\n  station all-stop release --key lot-keys/spat.key --car car1 --car car2"
    )]
    AllStop {
        /// `set` (hold) or `release`.
        #[arg(value_parser = ["set", "release"])]
        order: String,
        /// The lot's secret key (the launch's keys folder, `spat.key`);
        /// without it the order is unsigned and a car with the key refuses
        /// it.
        #[arg(long, value_name = "FILE")]
        key: Option<PathBuf>,
        /// How long to send it, s (the cars hold to the last order taken).
        #[arg(long, default_value_t = 2.0)]
        for_s: f64,
        /// A car whose acknowledgement to wait for and report (repeat).
        #[arg(long = "car", value_name = "NAME")]
        cars: Vec<String>,
    },
    /// The book's lot day rehearsed on this machine (as root): a network
    /// namespace per machine of its launch file (the laptop, the RSU's Pi
    /// with the light board on a pty, each car's computer with an sshd and
    /// its own clock, the simulator as the world), every command of the
    /// lot-day page run as written, each console in tmux with the page's
    /// keys; each session's bag judged (red crossings, collisions, the
    /// all-stop). Exits 1 if any check fails
    #[command(after_help = "Example: sudo station rehearse --dir /tmp/lot-day")]
    Rehearse(RehearseArgs),
    /// The lessons: exercises on the project's own code, run, scored and
    /// tracked offline (rustlings-style).
    Lesson {
        /// The folder of your copies and progress (default: lessons/work
        /// of the checkout, or `STATION_LESSONS_DIR`).
        #[arg(long, global = true)]
        dir: Option<PathBuf>,
        #[command(subcommand)]
        command: LessonCmd,
    },
}

impl Cli {
    /// The command asked for: `station` alone is the console on the
    /// built-in simulated lot, with the console's options given.
    #[must_use]
    pub fn into_command(self) -> Command {
        self.command.unwrap_or(Command::Console {
            scenario: crate::launch::DEFAULT_SCENARIO.to_owned(),
            options: self.console,
        })
    }
}

#[cfg(test)]
mod tests;
