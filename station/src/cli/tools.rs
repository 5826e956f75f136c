//! The nodes and the tools: `node`, `light`, `v2x`, `record`, `course`,
//! `faults`, `rehearse`.

use std::path::PathBuf;

use clap::Subcommand;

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

/// `station rehearse`'s options.
#[derive(Debug, Clone, clap::Args)]
pub struct RehearseArgs {
    /// The lot-day page whose commands are run (default: the checkout's
    /// book/src/lot-day.md); its launch file is the one it includes.
    #[arg(long)]
    pub page: Option<PathBuf>,
    /// The day's folder: the laptop's working folder, each machine's logs
    /// (default: a new folder in the system's temporary folder). It must
    /// be empty or an earlier rehearsal's.
    #[arg(long)]
    pub dir: Option<PathBuf>,
    /// The lot's network is 10.N.0.0/24.
    #[arg(long, default_value_t = 77)]
    pub net: u8,
}
