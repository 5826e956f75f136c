//! The `station` command line: every command, option and example, as
//! clap types (parsing only; `main.rs` dispatches). Its `--help` is held to
//! a snapshot, and every `station ...` command the README and the book
//! show must parse.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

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
    Rehearse(crate::rehearse::Args),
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

#[derive(Debug, Subcommand)]
pub enum FaultTool {
    /// A TCP proxy for the nodes' connections that can delay, stall and
    /// cut them (the kernel has no netem). Relays one port, or mirrors
    /// every port a process listens on (a ROS node started with
    /// `ROS_HOSTNAME` set to the proxy's address). Type `pass`, `delay MS`,
    /// `stall` or `cut` and enter to switch.
    #[command(
        after_help = "Example: station faults proxy --listen 0.0.0.0:11411 --to 127.0.0.1:11412"
    )]
    Proxy {
        /// Where to listen (with --to).
        #[arg(long, requires = "to", conflicts_with = "mirror_pid")]
        listen: Option<std::net::SocketAddr>,
        /// Where to relay to (with --listen).
        #[arg(long)]
        to: Option<std::net::SocketAddr>,
        /// Mirror every port this process listens on (with --listen-ip and
        /// --to-ip).
        #[arg(long, requires_all = ["listen_ip", "to_ip"])]
        mirror_pid: Option<u32>,
        #[arg(long)]
        listen_ip: Option<std::net::IpAddr>,
        #[arg(long)]
        to_ip: Option<std::net::IpAddr>,
        /// The mode to start in: pass, "delay MS", stall or cut.
        #[arg(long, default_value = "pass")]
        mode: crate::proxy::Mode,
    },
    /// Restarts on the real node path: a simulated scenario runs as real
    /// processes while its rsu's process (and with --cars a car's) is
    /// ended at random moments, by kill -9 and by rosnode kill's XML-RPC
    /// shutdown in turn, and restarted by the supervisor; the simulator's
    /// own light judges every crossing. Exits non-zero on any crossing.
    #[command(
        after_help = "Example: station faults restarts --restarts 50 builtin:sim-four-way builtin:sim-crosswalk"
    )]
    Restarts {
        /// Simulated scenarios (launch files or builtin:NAME), one session each.
        #[arg(default_values_t = ["builtin:sim-four-way".to_owned(), "builtin:sim-crosswalk".to_owned()])]
        scenarios: Vec<String>,
        /// Restarts per scenario.
        #[arg(long, default_value_t = 50)]
        restarts: u32,
        /// Every fifth restart is a car's node instead of the rsu's.
        #[arg(long)]
        cars: bool,
        /// Run the nodes from this folder's rsu, sim and vehicle binaries.
        #[arg(long)]
        bin_dir: Option<PathBuf>,
        /// Write every node's lines and states here, with the wall time
        /// since the start (the nodes log at info): what led to a crossing.
        #[arg(long, value_name = "FILE")]
        log: Option<PathBuf>,
    },
}

#[derive(Debug, Subcommand)]
pub enum LessonCmd {
    /// Every lesson with its minutes, state and best score.
    #[command(after_help = "Example: station lesson list")]
    List,
    /// Compile your copy of lesson N and run its tests; a driving lesson
    /// then drives its scenarios beside the paper rule and glide (a score
    /// table, speed and time-space plots as PNG and SVG); the ROS lesson
    /// runs your node against an RSU on an embedded master.
    #[command(after_help = "Example: station lesson run 10")]
    Run {
        n: u8,
        /// Where the plots go (default: out/lNN in the lessons folder).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run lesson N (default: the first not passed) at every save of its
    /// file; type h (hint), n (next lesson) or q (quit) and enter.
    #[command(after_help = "Example: station lesson watch 3")]
    Watch { n: Option<u8> },
    /// The next hint of lesson N: a nudge first, then the key idea.
    #[command(after_help = "Example: station lesson hint 1")]
    Hint { n: u8 },
    /// Put the shipped exercise back (your copy is kept as .rs.bak).
    #[command(after_help = "Example: station lesson reset 4")]
    Reset { n: u8 },
    /// The instructor's solution of lesson N, once it has passed.
    #[command(after_help = "Example: station lesson solution 1")]
    Solution { n: u8 },
    /// The maintainer's checker: every exercise compiles and fails its
    /// tests as shipped; every solution passes them, its run and clippy;
    /// and no mutant of a solution's exercise region passes what the
    /// station judges the lesson by.
    #[command(after_help = "Example: station lesson check")]
    Check {
        /// Leave out the mutation pass (minutes): only the verdicts.
        #[arg(long)]
        no_mutants: bool,
        /// Mutate only these lessons' solutions (default: all), e.g. 13,14.
        #[arg(long, value_delimiter = ',')]
        mutate: Vec<u8>,
    },
    /// The instructor's verdict: every lesson of each student's work
    /// folder (or .tar/.tar.gz archive of one) judged again, the shipped
    /// tests and hidden scenarios, never progress.json; every build and run
    /// in a sandbox (bwrap: no network, no write outside the scratch
    /// folder). One row per student and lesson (CSV, or JSON with --json);
    /// exits 1 if any row fails.
    #[command(after_help = "Example: station lesson grade submissions/*.tar.gz > grades.csv")]
    Grade {
        /// Students' work folders or archives of them.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        #[arg(long)]
        json: bool,
        /// Run without the sandbox (trusted work only: a submission's code
        /// then runs as you).
        #[arg(long)]
        no_sandbox: bool,
        /// The hidden scenarios' seed (default: drawn now, and printed).
        #[arg(long)]
        seed: Option<u64>,
        /// Where submissions are unpacked and built (default:
        /// target/lessons-grade of the checkout).
        #[arg(long)]
        scratch: Option<PathBuf>,
        /// The build folder (default: SCRATCH/target; the first grading
        /// builds the dependencies once).
        #[arg(long)]
        target_dir: Option<PathBuf>,
        /// Only these lessons (default: all), e.g. 1,2,3.
        #[arg(long, value_delimiter = ',')]
        lessons: Vec<u8>,
    },
    /// The class's capstone ranked: the graded rows (`grade --json`
    /// files) of lesson 16 by composite score, lower first; failed runs
    /// listed, never ranked.
    #[command(
        after_help = "Example: station lesson grade --json class/* > graded.json && station lesson leaderboard graded.json"
    )]
    Leaderboard {
        /// Files written by `station lesson grade --json`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// The instructor's export of what the students' own progress.json
    /// says (self-reported: `grade` is the verdict): per lesson passed,
    /// attempts, best scores, time to the first pass (CSV, or JSON with
    /// --json).
    #[command(after_help = "Example: station lesson report --student alice --json > alice.json")]
    Report {
        #[arg(long)]
        json: bool,
        /// The name on every row (default: the login name).
        #[arg(long)]
        student: Option<String>,
    },
}

#[derive(Debug, clap::Args)]
pub struct SessionArgs {
    /// Start the nodes from the `rsu`, `sim` and `vehicle` binaries in this
    /// folder (default: as `station node ...` of this executable).
    #[arg(long)]
    pub bin_dir: Option<PathBuf>,
    /// Keep the session in this rosbag (default:
    /// sessions/<scenario>-<UTC date-time>.bag).
    #[arg(long, value_name = "FILE", conflicts_with = "no_bag")]
    pub bag: Option<PathBuf>,
    /// Record no rosbag of the session.
    #[arg(long)]
    pub no_bag: bool,
    /// Before starting a node over ssh, copy the files it reads (the
    /// course, the lot's key) to the same paths on its machine where they
    /// are missing (they are always checked, with the remote version).
    #[arg(long)]
    pub copy_to_remotes: bool,
    /// Change the launch file for this start, `KEY=VALUE` (repeatable):
    /// `course=FILE`, `CAR.lane=LANE`, `CAR.driver=DRIVER`, or
    /// `sim=SPEED_FACTOR` (the same day simulated here: every node on this
    /// machine, no board or receiver). The file itself is not touched.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Start only these cars of the launch file, comma separated.
    #[arg(long, value_name = "CAR,...", value_delimiter = ',')]
    pub cars: Vec<String>,
}

/// How a session starts, beside its launch file: the command line's
/// changes to it, and whether remote machines get missing files copied.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Start {
    pub changes: crate::launch::changes::Changes,
    pub copy_to_remotes: bool,
}

impl Start {
    /// A start that simulates the day here (`--set sim=...`) runs its own
    /// master on this machine, whatever `ROS_MASTER_URI` names (the lot's
    /// Pi, on the day): set before any thread starts.
    pub fn use_a_master_here(&self) {
        if self.changes.simulated_here() {
            let here = "http://127.0.0.1:11311/";
            if std::env::var("ROS_MASTER_URI").is_ok_and(|u| u != here) {
                eprintln!("simulated here (--set sim): the session's master is {here}, not ROS_MASTER_URI's");
            }
            std::env::set_var("ROS_MASTER_URI", here);
        }
    }
}

impl SessionArgs {
    /// The start's options.
    #[must_use]
    pub fn start(&self) -> Start {
        Start {
            changes: crate::launch::changes::Changes {
                set: self.set.clone(),
                cars: self.cars.clone(),
            },
            copy_to_remotes: self.copy_to_remotes,
        }
    }

    #[must_use]
    pub fn bag(&self) -> crate::session_bag::BagTo {
        use crate::session_bag::BagTo;
        match (&self.bag, self.no_bag) {
            (_, true) => BagTo::Off,
            (Some(f), false) => BagTo::File(f.clone()),
            (None, false) => BagTo::Folder(PathBuf::from("sessions")),
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum NodeCmd {
    /// The roadside unit: the light, its SPaT and the paper's topics.
    #[command(
        after_help = "Example: station node rsu --embedded-master --mode four-way --green-s 25 --red-s 5"
    )]
    Rsu(rsu::node::Args),
    /// The simulator, in GazelleSim's role.
    #[command(
        after_help = "Example: station node sim --embedded-master --speed-factor 10 --cars car1:northbound"
    )]
    Sim(vehicle::node::sim::Args),
    /// One connected car.
    #[command(
        after_help = "Example: station node vehicle --name car1 --lane northbound --driver glide"
    )]
    Vehicle {
        #[command(flatten)]
        car: vehicle::node::car::Args,
        #[command(flatten)]
        lesson: crate::lesson_cmd::car::LessonDriver,
    },
    /// The ROS lesson's judge: prints what `/spat` and `/advised_speed`
    /// carry (the station reads it, never the student's node).
    #[command(hide = true)]
    Judge,
}

#[derive(Debug, Subcommand)]
pub enum LightCmd {
    /// Play the light board: speak rosserial to the RSU as the paper's
    /// Wemos D1 does and draw its heads; with no link they flash yellow.
    #[command(
        after_help = "Examples:\n  station light emulate --tcp 127.0.0.1:11411       then: station node rsu --embedded-master --rosserial-tcp 127.0.0.1:11411\n  station light emulate --pty                       prints the pty for: station node rsu --rosserial-serial PATH"
    )]
    Emulate {
        /// Connect to the RSU's rosserial TCP port.
        #[arg(long, value_name = "ADDR:PORT", group = "via")]
        tcp: Option<std::net::SocketAddr>,
        /// Open this serial device: `DEV[:BAUD]`.
        #[arg(long, value_name = "DEV[:BAUD]", group = "via")]
        serial: Option<String>,
        /// Make a pty pair and print the path the RSU opens.
        #[arg(long, group = "via")]
        pty: bool,
        /// The heads (signal groups), comma separated (default: the course's).
        #[arg(long, value_delimiter = ',')]
        groups: Vec<String>,
        /// Course whose signal groups give the heads.
        #[arg(long, default_value = "builtin:campus-lot")]
        course: String,
        /// One line per change (seconds, then each head) instead of drawing.
        #[arg(long)]
        plain: bool,
        /// Stop after this many seconds.
        #[arg(long)]
        for_s: Option<f64>,
    },
}

#[derive(Debug, Subcommand)]
pub enum V2xCmd {
    /// Join the broadcast's multicast group and write what it hears to a
    /// pcap file: Ethernet frames with the GeoNetworking ethertype, as
    /// Wireshark opens them (`tshark -r FILE -V`).
    #[command(
        after_help = "Example: station v2x capture --listen 239.20.20.20:5004 --seconds 10 --out lot.pcap"
    )]
    Capture {
        /// The group, `GROUP:PORT`.
        #[arg(long, value_name = "GROUP:PORT", value_parser = v2x::net::parse_group)]
        listen: std::net::SocketAddrV4,
        /// How long to listen.
        #[arg(long, default_value_t = 10.0)]
        seconds: f64,
        #[arg(long, value_name = "FILE.pcap")]
        out: PathBuf,
        /// The interface's address to join on (default: `ROS_IP` if it is
        /// an address, else the kernel's choice).
        #[arg(long, value_name = "ADDR")]
        interface: Option<std::net::Ipv4Addr>,
        /// The lot's root certificate: judge each secured packet as a car
        /// does, and count the verdicts.
        #[arg(long, value_name = "lot-root.cert")]
        root: Option<PathBuf>,
    },
    /// Decode a capture, frame by frame and field by field (our decoder;
    /// a frame it refuses is named with the reason), with the security's
    /// signer, PSID and generation time.
    #[command(
        after_help = "Example: station v2x decode lot.pcap --root lot-day-keys/lot-root.cert"
    )]
    Decode {
        file: PathBuf,
        /// Only the first N frames.
        #[arg(long)]
        frames: Option<usize>,
        /// The lot's root certificate: judge each secured packet as a car
        /// does (at the instant it was captured), and say the verdict.
        #[arg(long, value_name = "lot-root.cert")]
        root: Option<PathBuf>,
    },
}

#[derive(Debug, Subcommand)]
pub enum RecordCmd {
    /// Feed fixes from a CSV (`t_s,lat,lon`) as a drive would; save the
    /// course at the end.
    #[command(
        after_help = "Example: station record replay --lane north --fixes drive.csv --journal north.journal --out north.yaml --closed"
    )]
    Replay {
        #[arg(long)]
        lane: String,
        #[arg(long)]
        fixes: PathBuf,
        /// The journal (must not exist yet).
        #[arg(long)]
        journal: PathBuf,
        /// The course file to write.
        #[arg(long)]
        out: PathBuf,
        /// Fixes per second of wall time (0: as fast as possible).
        #[arg(long, default_value_t = 0.0)]
        rate_hz: f64,
        /// Mark the crossing zone's begin at the car's position at this time.
        #[arg(long)]
        begin_at_s: Option<f64>,
        /// Mark its end likewise.
        #[arg(long)]
        end_at_s: Option<f64>,
        /// The lane is a loop.
        #[arg(long)]
        closed: bool,
        /// Travel between waypoints, m.
        #[arg(long, default_value_t = 3.0)]
        spacing_m: f64,
    },
    /// Record from a USB GPS receiver (NMEA 0183 GGA/RMC on a serial port),
    /// no ROS needed: type b and e (then Enter) to mark the crossing zone's
    /// begin and end, q to stop and save. Fixes without a fix, with a poor
    /// HDOP or from a bad sentence are shown and not recorded.
    #[command(
        after_help = "Example: station record serial --port /dev/ttyUSB0 --baud 9600 --lane north --out north.yaml --closed"
    )]
    Serial {
        /// The receiver's serial device.
        #[arg(long)]
        port: String,
        #[arg(long, default_value_t = 9600)]
        baud: u32,
        #[arg(long)]
        lane: String,
        /// The course file to write.
        #[arg(long)]
        out: PathBuf,
        /// The journal (default: the course file's path with `.journal`;
        /// must not exist yet).
        #[arg(long)]
        journal: Option<PathBuf>,
        /// Mark the zone's begin at this many seconds after the first fix.
        #[arg(long)]
        begin_at_s: Option<f64>,
        /// Mark its end likewise.
        #[arg(long)]
        end_at_s: Option<f64>,
        /// The lane is a loop.
        #[arg(long)]
        closed: bool,
        /// Travel between waypoints, m.
        #[arg(long, default_value_t = 3.0)]
        spacing_m: f64,
        /// Fixes with a higher HDOP are not recorded.
        #[arg(long, default_value_t = waypoints::nmea::GateConfig::default().max_hdop)]
        max_hdop: f64,
        /// Stop after this many seconds of fixes.
        #[arg(long)]
        for_s: Option<f64>,
    },
    /// Recover a journal left by a crash and save the course it holds.
    #[command(
        after_help = "Example: station record resume --journal north.journal --out north.yaml --closed"
    )]
    Resume {
        #[arg(long)]
        journal: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long)]
        closed: bool,
    },
}

/// What `station faults` sweeps: runs per kind, the seed, the course, the
/// light's mode and cars per lane.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Runs per fault kind.
    #[arg(long, default_value_t = 200)]
    pub runs: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Course file, loops, open lanes or both (default: the built-in
    /// campus lot; `builtin:lot-and-corridor` adds an open lane to it).
    #[arg(long)]
    pub course: Option<PathBuf>,
    /// The light's mode (default: the paper's three crosswalk configs
    /// and the four-way plan, drawn at random).
    #[arg(long, value_enum)]
    pub mode: Option<SweepMode>,
    /// Cars queued on every lane.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=200))]
    pub cars_per_lane: u32,
}

/// The light of `station faults --mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SweepMode {
    /// All approaches change together (the paper's 40/10, 25/25, 10/40).
    Crosswalk,
    /// Approaches alternate with an all-red clearance (25 s green, 5 s
    /// all-red).
    FourWay,
}

#[derive(Debug, clap::Args)]
pub struct ExperimentArgs {
    /// Course file (default: the built-in campus lot).
    #[arg(long)]
    pub course: Option<PathBuf>,
    /// Seed of every random stream (human drivers, GPS noise).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Light configs, GREEN/RED seconds, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "40/10,25/25,10/40")]
    pub configs: Vec<vehicle::experiment::LightConfig>,
    /// Drivers, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "human,non-adaptive,paper,glide"
    )]
    pub drivers: Vec<vehicle::DriverKind>,
    /// Folder for CSV trajectories and PNG/SVG plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write every figure of the tables as JSON (schema in the README).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also run N light phases at the start, evenly over the cycle.
    #[arg(long, default_value_t = 0)]
    pub sweep: usize,
    /// Skip the plots (CSV only).
    #[arg(long)]
    pub no_plots: bool,
    /// Simulation step, milliseconds.
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub dt_ms: u64,
    /// Cars per lane, queued at the line as a platoon (with car
    /// following); several, comma separated, run side by side.
    #[arg(long, value_delimiter = ',', default_value = "1", value_parser = clap::value_parser!(u64).range(1..=100))]
    pub cars_per_lane: Vec<u64>,
    /// One speed cap for every driver, m/s (default: the human's fitted
    /// cruise, 2.64).
    #[arg(long, default_value_t = vehicle::experiment::DEFAULT_MAX_SPEED_MPS, value_parser = positive_speed)]
    pub max_speed_mps: f64,
    /// Glide's comfort/speed weight, 0 (fastest speed that makes the
    /// green) to 1 (least change of speed).
    #[arg(long, default_value_t = vehicle::glide::DEFAULT_WEIGHT, value_parser = unit_weight)]
    pub glide_weight: f64,
}

#[derive(Debug, Subcommand)]
pub enum CourseCmd {
    /// Validate course files (ours or the paper's) and summarise them.
    /// `builtin:campus-lot` names the built-in course.
    #[command(after_help = "Example: station course check builtin:campus-lot lanes/north.yaml")]
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Merge the paper's waypoint files (one lane each, named after the
    /// file) into one course file with one intersection.
    #[command(
        after_help = "Example: station course import -o lot.yaml northbound.yaml eastbound.yaml"
    )]
    Import {
        /// The course's name.
        #[arg(long, default_value = "lot")]
        name: String,
        /// Where to write the course file.
        #[arg(short, long)]
        out: PathBuf,
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Merge course files (the lanes the console saved, one each) into one
    /// course: every lane, the approaches of each intersection id one
    /// intersection (the console's are all `intersection`), checked as
    /// `check` checks a file; refused where lanes clash or the files are
    /// not of one lot.
    #[command(
        after_help = "Example: station course merge -o lot.yaml lanes/northbound.yaml lanes/southbound.yaml"
    )]
    Merge {
        /// The course's name.
        #[arg(long, default_value = "lot")]
        name: String,
        /// Where to write the course file.
        #[arg(short, long)]
        out: PathBuf,
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Print the built-in course file.
    #[command(after_help = "Example: station course builtin > campus-lot.yaml")]
    Builtin,
}

/// A speed cap: a finite number of m/s above 0 (and within a GEM e2's).
pub fn positive_speed(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    let top = vehicle::params::GEM_E2.max_speed_mps;
    if v.is_finite() && v > 0.0 && v <= top {
        Ok(v)
    } else {
        Err(format!("{s} m/s is not a speed in (0, {top}] m/s"))
    }
}

/// A weight in [0, 1].
pub fn unit_weight(s: &str) -> Result<f64, String> {
    let w: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if (0.0..=1.0).contains(&w) {
        Ok(w)
    } else {
        Err(format!("{s} is not a weight in [0, 1]"))
    }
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
mod tests {
    use super::*;

    /// Every `station ...` command the README and the book show, as a
    /// console line (`$ station ...`) or in code (`` `station ...` ``).
    fn documented_commands() -> Vec<(String, String)> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut files = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
        let mut dirs = vec![root.join("book/src")];
        while let Some(d) = dirs.pop() {
            for e in std::fs::read_dir(&d).unwrap().filter_map(Result::ok) {
                let p = e.path();
                if p.is_dir() && !p.ends_with("generated") {
                    dirs.push(p);
                } else if p.extension().is_some_and(|x| x == "md") {
                    files.push(p);
                }
            }
        }
        let mut out = Vec::new();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            let name = f.display().to_string();
            for line in text.lines() {
                if let Some(cmd) = line.trim_start().strip_prefix("$ station") {
                    let cmd = cmd.split(" #").next().unwrap_or_default();
                    let cmd = cmd.split(['>', '|']).next().unwrap_or_default();
                    out.push((name.clone(), format!("station{cmd}")));
                }
            }
            // Code spans, joined across a line break.
            let flat = text.replace('\n', " ");
            for (i, span) in flat.split('`').enumerate() {
                if i % 2 == 1 && span.starts_with("station ") {
                    out.push((name.clone(), span.to_owned()));
                }
            }
        }
        out
    }

    /// Every command's `--help`, depth first, each under its path.
    fn all_help() -> String {
        fn walk(cmd: &mut clap::Command, path: &str, out: &mut String) {
            let help = cmd.render_long_help().to_string();
            let _ = writeln!(out, "==== {path} --help\n{}", help.trim_end());
            let subs: Vec<String> = cmd
                .get_subcommands()
                .filter(|s| s.get_name() != "help")
                .map(|s| s.get_name().to_owned())
                .collect();
            for name in subs {
                if let Some(sub) = cmd.find_subcommand_mut(&name) {
                    walk(sub, &format!("{path} {name}"), out);
                }
            }
        }
        use clap::CommandFactory as _;
        use std::fmt::Write as _;
        let mut cmd = Cli::command().term_width(100);
        cmd.build();
        let mut out = String::new();
        walk(&mut cmd, "station", &mut out);
        out
    }

    /// A change to any option, default or example shows here: review it,
    /// and the book's pages that name it (`cargo insta review`).
    #[test]
    fn the_help_of_every_command_is_as_reviewed() {
        insta::assert_snapshot!("help", all_help());
    }

    #[test]
    fn every_documented_command_is_one_the_station_takes() {
        use clap::error::ErrorKind;
        let mut wrong = Vec::new();
        let mut checked = 0;
        for (file, cmd) in documented_commands() {
            // A list of choices or an elided part is prose, not a command.
            if cmd.contains("...") || cmd.contains('|') {
                continue;
            }
            let mut placeholder = false;
            let words: Vec<String> = cmd
                .split_whitespace()
                .map(|w| w.trim_matches(|c| matches!(c, '"' | '\'' | '[' | ']')))
                .map(|w| {
                    let upper = !w.is_empty()
                        && w.chars().any(|c| c.is_ascii_uppercase())
                        && w.chars()
                            .all(|c| c.is_ascii_uppercase() || "._:-[]".contains(c));
                    if upper || w.starts_with('<') {
                        placeholder = true;
                        if w == "N" || w == "K" {
                            "1".to_owned()
                        } else {
                            "x".to_owned()
                        }
                    } else {
                        w.to_owned()
                    }
                })
                .collect();
            checked += 1;
            let Err(e) = Cli::try_parse_from(&words) else {
                continue;
            };
            // Naming a command without its arguments is prose too.
            let fine = match e.kind() {
                ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::MissingRequiredArgument
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => true,
                ErrorKind::InvalidValue | ErrorKind::ValueValidation => placeholder,
                _ => false,
            };
            if !fine {
                let first = e.to_string().lines().next().unwrap_or_default().to_owned();
                wrong.push(format!("{file}: `{cmd}`: {first}"));
            }
        }
        assert!(checked > 60, "{checked} commands found");
        assert!(
            wrong.is_empty(),
            "{} documented commands the station refuses:\n{}",
            wrong.len(),
            wrong.join("\n")
        );
    }
}
