//! The `vehicle` node's arguments, and the wall clock it stamps the
//! operator's orders and the broadcast's security on (apart from the node
//! so that how it hears the light, [`super::hearing`], needs neither).

use crate::DriverKind;

/// A connected vehicle on ROS1.
#[derive(Debug, clap::Parser)]
#[command(version, about, long_about = None, after_help = "Example: vehicle --name car1 --lane northbound --driver glide")]
pub struct Args {
    /// The vehicle's name: its topics are under /<name>/.
    #[arg(long)]
    pub name: String,
    /// Its lane in the course.
    #[arg(long)]
    pub lane: String,
    /// Course file (`builtin:campus-lot` for the built-in lot).
    #[arg(long, default_value = "builtin:campus-lot")]
    pub course: String,
    /// human, non-adaptive, paper or glide.
    #[arg(long, default_value = "glide")]
    pub driver: DriverKind,
    /// Control rate, Hz of ROS time.
    #[arg(long, default_value_t = 20.0)]
    pub rate_hz: f64,
    /// Seed of a human driver's noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Follow `/clock` (sets `/use_sim_time` before joining, so it does not
    /// matter whether the simulator starts first).
    #[arg(long)]
    pub sim_time: bool,
    /// The RSU's public key (`spat.pub` from `rsu keygen`): accept only SPaT
    /// signed with it, newer than the last and stamped within a window of
    /// this node's clock. Without it every SPaT is taken at its word and
    /// the status says "unauthenticated". The operator's all-stop is
    /// checked with the same key (under its own domain tag).
    #[arg(long, value_name = "FILE")]
    pub spat_pubkey: Option<std::path::PathBuf>,
    /// Where the SPaT comes from: `ros` (the `/spat` topic) or
    /// `v2x:GROUP:PORT` (the RSU's SPATEM broadcast on that multicast
    /// group; checked against --v2x-root when given).
    #[arg(long, default_value = "ros", value_parser = SpatSource::parse)]
    pub spat_source: SpatSource,
    /// The address of the interface the broadcast is heard on (default:
    /// `ROS_IP` if it is an address, else the kernel's choice).
    #[arg(long, value_name = "ADDR")]
    pub v2x_interface: Option<std::net::Ipv4Addr>,
    /// The car's GPS receiver, `DEV[:BAUD]` (9600 unless given): its fixes
    /// are published on /<name>/gps, and its HDOP and satellites in the
    /// status.
    #[arg(long, value_name = "DEV[:BAUD]")]
    pub gps_serial: Option<String>,
    /// The lot's root certificate (`lot-root.cert` from `station keys
    /// root`): with `--spat-source v2x:...`, accept only broadcast secured
    /// as IEEE 1609.2 by a ticket it issued.
    #[arg(long, value_name = "FILE")]
    pub v2x_root: Option<std::path::PathBuf>,
    /// Where the last generation time of each broadcast signer is kept, so
    /// a restarted car refuses a replay of what it took before (default:
    /// `$ROS_HOME/v2x-replay-<name>.txt`).
    #[arg(long, value_name = "FILE")]
    pub v2x_replay_state: Option<std::path::PathBuf>,
}

/// Where a car hears the light.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpatSource {
    Ros,
    V2x(std::net::SocketAddrV4),
}

impl SpatSource {
    /// `ros` or `v2x:GROUP:PORT`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.split_once(':') {
            None if s == "ros" => Ok(Self::Ros),
            Some(("v2x", group)) => v2x::net::parse_group(group).map(Self::V2x),
            _ => Err(format!("{s:?}: expected ros or v2x:GROUP:PORT")),
        }
    }
}

/// The wall clock, s since the epoch: what the operator's all-stop is
/// stamped on (the lot's machines keep it with chrony), whatever clock the
/// simulation runs on.
#[must_use]
pub fn wall_now_s() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}
