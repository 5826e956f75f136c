//! The launch file's schema: serde structs read through the project's one
//! YAML module, unknown keys refused, typed down to the light's mode and
//! each car's driver.

use std::path::PathBuf;

use anyhow::{anyhow, bail, Result};
use rsu::Mode;
use serde::Deserialize;
use vehicle::DriverKind;

/// Where the ROS master comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MasterMode {
    /// Hosted by the first process (the simulator, or else the RSU) when
    /// none answers at `ROS_MASTER_URI`; the default.
    #[default]
    Embedded,
    /// An existing master at `ROS_MASTER_URI` (roscore).
    Existing,
}

/// The light's fixed-time plan.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    pub mode: Mode,
    pub green_s: f64,
    pub red_s: f64,
    /// A physical light board the RSU serves over rosserial (the paper's
    /// Wemos D1): `{ tcp: "0.0.0.0:11411" }` or `{ serial: "/dev/ttyUSB0:57600" }`.
    #[serde(default)]
    pub board: Option<BoardLink>,
    /// The standard's broadcast beside `/spat`: SPATEM and MAPEM over UDP
    /// multicast to `"GROUP:PORT"` (`rsu --v2x`).
    #[serde(default)]
    pub v2x: Option<String>,
    /// Run the rsu on another machine over ssh (`user@host`: the Pi at the
    /// intersection, with the board on its port), as the cars' `host:`.
    #[serde(default)]
    pub host: Option<String>,
}

impl Light {
    /// The broadcast's group, checked.
    pub fn v2x_group(&self) -> Result<Option<std::net::SocketAddrV4>> {
        self.v2x
            .as_deref()
            .map(|g| v2x::net::parse_group(g).map_err(|e| anyhow!("light.v2x: {e}")))
            .transpose()
    }
}

/// How the RSU reaches a light board: one of the two.
#[derive(Debug, Clone, PartialEq, Eq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoardLink {
    /// Listen here; the board connects (`rsu --rosserial-tcp`).
    #[serde(default)]
    pub tcp: Option<String>,
    /// A USB serial device, `DEV[:BAUD]` (`rsu --rosserial-serial`).
    #[serde(default)]
    pub serial: Option<String>,
}

impl BoardLink {
    /// The rsu node's arguments for this link, checked.
    pub fn args(&self) -> Result<Vec<String>> {
        let mut args = Vec::new();
        if let Some(a) = &self.tcp {
            a.parse::<std::net::SocketAddr>()
                .map_err(|e| anyhow!("light.board.tcp: {a:?} is not ADDR:PORT ({e})"))?;
            args.extend(["--rosserial-tcp".into(), a.clone()]);
        }
        if let Some(spec) = &self.serial {
            rsu::light_link::Transport::serial(spec)
                .map_err(|e| anyhow!("light.board.serial: {e:#}"))?;
            args.extend(["--rosserial-serial".into(), spec.clone()]);
        }
        if args.is_empty() {
            bail!("light.board: give tcp: \"ADDR:PORT\" or serial: \"DEV[:BAUD]\"");
        }
        Ok(args)
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sim {
    /// Simulated seconds per wall second, in (0, 1000].
    pub speed_factor: f64,
    /// Laps each car drives before the run ends; 0: until stopped.
    pub laps: f64,
}

/// A car's driver: one of the project's, or a student's driving lesson
/// (`lesson-11`: the advisor in the student's copy of lesson 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "String")]
pub enum DriverChoice {
    Kind(DriverKind),
    Lesson(u8),
}

/// A driver name that is neither.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown driver {0:?}: expected one of human, non-adaptive, paper, glide, or lesson-N of a driving lesson ({1})")]
pub struct UnknownDriverChoice(String, String);

fn driving_lessons() -> String {
    lessons::LESSONS
        .iter()
        .filter(|l| l.kind == lessons::Kind::Driving)
        .map(|l| format!("lesson-{}", l.number))
        .collect::<Vec<_>>()
        .join(", ")
}

impl TryFrom<String> for DriverChoice {
    type Error = UnknownDriverChoice;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        if let Some(n) = s.strip_prefix("lesson-") {
            return n
                .parse::<u8>()
                .ok()
                .filter(|n| {
                    lessons::catalogue::lesson_by_number(*n)
                        .is_some_and(|l| l.kind == lessons::Kind::Driving)
                })
                .map(Self::Lesson)
                .ok_or_else(|| UnknownDriverChoice(s.clone(), driving_lessons()));
        }
        s.parse()
            .map(Self::Kind)
            .map_err(|_| UnknownDriverChoice(s.clone(), driving_lessons()))
    }
}

impl std::fmt::Display for DriverChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Kind(k) => k.fmt(f),
            Self::Lesson(n) => write!(f, "lesson-{n}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleEntry {
    pub name: String,
    pub lane: String,
    pub driver: DriverChoice,
    /// Run this car's node on another machine over ssh (`user@host`), as
    /// roslaunch's machine entries do; key-based only.
    #[serde(default)]
    pub host: Option<String>,
    /// `false`: the car's node is started on the car itself (or by anyone
    /// else); the session starts nothing for it, and the console shows it.
    #[serde(default = "yes")]
    pub start: bool,
    /// Where the car hears the light: `ros` (`/spat`, the default), `v2x`
    /// (the light's broadcast, `light.v2x`) or `v2x:GROUP:PORT`.
    #[serde(default)]
    pub spat_source: Option<String>,
    /// The car's GPS receiver on its own computer, `DEV[:BAUD]`
    /// (`vehicle --gps-serial`): its fixes on `/<car>/gps`, its HDOP and
    /// satellites in the car's status.
    #[serde(default)]
    pub gps: Option<String>,
}

impl VehicleEntry {
    /// The car node's `--spat-source`, checked against the light's
    /// broadcast; `None` for `/spat`.
    pub fn spat_source(&self, light: &Light) -> Result<Option<String>> {
        match self.spat_source.as_deref() {
            None | Some("ros") => Ok(None),
            Some("v2x") => match light.v2x_group()? {
                Some(g) => Ok(Some(format!("v2x:{g}"))),
                None => bail!(
                    "vehicles: {}: spat_source v2x, but light.v2x names no group (add light: {{ v2x: \"239.20.20.20:5004\" }})",
                    self.name
                ),
            },
            Some(other) => vehicle::node::car::SpatSource::parse(other)
                .map(|_| Some(other.to_owned()))
                .map_err(|e| anyhow!("vehicles: {}: spat_source: {e}", self.name)),
        }
    }
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartEntry {
    pub on_failure: bool,
    pub max_restarts: u32,
}

impl Default for RestartEntry {
    /// A launch file that says nothing of restarts: a crashed node is
    /// started again, three times in a row at most (the shipped scenarios').
    fn default() -> Self {
        Self {
            on_failure: true,
            max_restarts: 3,
        }
    }
}

/// A launch file, as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchFile {
    pub name: String,
    #[serde(default)]
    pub master: MasterMode,
    /// A course file, or `builtin:campus-lot`.
    pub course: String,
    pub light: Light,
    /// Absent for the real lot.
    #[serde(default)]
    pub sim: Option<Sim>,
    pub vehicles: Vec<VehicleEntry>,
    #[serde(default)]
    pub restart: RestartEntry,
    /// Options for every ssh connection (`-i KEY`, `-p PORT`, ...).
    #[serde(default)]
    pub ssh_options: Vec<String>,
    /// Where the binaries are on remote hosts (an absolute path).
    #[serde(default)]
    pub remote_bin_dir: Option<PathBuf>,
    /// Signed SPaT: the RSU signs with `spat_key`, the cars accept only
    /// what verifies with `spat_pubkey` (from `rsu keygen DIR`; relative
    /// paths are beside the launch file, and a car on another machine
    /// reads the same path there).
    #[serde(default)]
    pub security: Option<Security>,
    /// Hosts (addresses or names) besides the station's own whose orders
    /// the RSU takes: `~set_plan` and `shutdown` (`rosnode kill`). ROS1
    /// takes them from any host on the network.
    #[serde(default)]
    pub operators: Vec<String>,
}

/// The SPaT key pair of a session. A launch of the real lot (no `sim:`)
/// signs whatever it says: with the pair it names, or with one the station
/// makes on first start in `keys_dir` (default: `<name>-keys/` beside the
/// launch file, or in the current folder for a built-in launch). Only
/// `allow_unsigned: true` runs the lot unsigned.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Security {
    #[serde(default)]
    pub spat_key: Option<PathBuf>,
    #[serde(default)]
    pub spat_pubkey: Option<PathBuf>,
    /// Where the station keeps the pair it makes.
    #[serde(default)]
    pub keys_dir: Option<PathBuf>,
    /// Run the real lot unsigned (a forged SPaT then reaches its cars).
    #[serde(default)]
    pub allow_unsigned: bool,
}
