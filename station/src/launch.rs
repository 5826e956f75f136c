//! Launch files: which processes make up a session (the master, the RSU,
//! the simulator when simulated, the vehicles), as serde structs read
//! through the project's one YAML module, typed down to the light's
//! [`Mode`] and each car's [`DriverKind`].
//!
//! [`Launch::load`] checks everything before any process starts (the
//! course and its lanes, the light's mode and durations, unique names, the
//! speed factor and laps, the ssh fields) and loads the course once; every
//! error names the file, the field's path and the value.
//!
//! Scenarios ship inside the binary as `builtin:<name>` ([`BUILTIN`]), so
//! `station` works from any directory. A relative `course:` path is read
//! from the launch file's folder.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use rsu::{Mode, PlanConfig, SignalPlan};
use serde::Deserialize;
use vehicle::DriverKind;

use crate::supervisor::{Restart, Spec};

/// The scenarios shipped in the binary: (name, launch file).
pub const BUILTIN: [(&str, &str); 3] = [
    (
        "sim-crosswalk",
        include_str!("../scenarios/sim-crosswalk.yaml"),
    ),
    (
        "sim-four-way",
        include_str!("../scenarios/sim-four-way.yaml"),
    ),
    ("real-lot", include_str!("../scenarios/real-lot.yaml")),
];

/// The scenario `station` opens with no arguments.
pub const DEFAULT_SCENARIO: &str = "builtin:sim-crosswalk";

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
pub struct UnknownDriver(String, String);

fn driving_lessons() -> String {
    lessons::LESSONS
        .iter()
        .filter(|l| l.kind == lessons::Kind::Driving)
        .map(|l| format!("lesson-{}", l.number))
        .collect::<Vec<_>>()
        .join(", ")
}

impl TryFrom<String> for DriverChoice {
    type Error = UnknownDriver;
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
                .ok_or_else(|| UnknownDriver(s.clone(), driving_lessons()));
        }
        s.parse()
            .map(Self::Kind)
            .map_err(|_| UnknownDriver(s.clone(), driving_lessons()))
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

/// A checked launch file with its course, loaded once.
#[derive(Debug, Clone)]
pub struct Launch {
    pub file: LaunchFile,
    /// Where it came from (a path, or `builtin:<name>`), for messages.
    pub source: String,
    /// The course argument the nodes get (a relative path resolved).
    pub course_arg: String,
    pub course: waypoints::Course,
    pub route: waypoints::Route,
    /// The light's plan over the course's signal groups, validated.
    pub plan: PlanConfig,
    /// The SPaT key files (secret, public), resolved and checked.
    pub keys: Option<(PathBuf, PathBuf)>,
    /// A lot launch with no key pair named: the folder its pair is made
    /// in ([`Launch::ensure_keys`]) before anything starts.
    pub keys_to_make: Option<PathBuf>,
}

/// The key pair: both readable, the secret private to its owner, and the
/// public key the secret's own.
fn check_keys(secret: &Path, public: &Path, source: &str) -> Result<(PathBuf, PathBuf)> {
    let (secret, public) = (secret.to_owned(), public.to_owned());
    let key = rsu::auth::keyfile::load_secret(&secret)
        .map_err(|e| anyhow!("{source}: security.spat_key: {e}"))?;
    let public_key = rsu::auth::keyfile::load_public(&public)
        .map_err(|e| anyhow!("{source}: security.spat_pubkey: {e}"))?;
    if key.verifying_key() != public_key {
        bail!(
            "{source}: security.spat_pubkey: {} is not the public key of {} (key ids {} and {})",
            public.display(),
            secret.display(),
            rsu::auth::key_id(&public_key),
            rsu::auth::key_id(&key.verifying_key())
        );
    }
    Ok((secret, public))
}

/// A SPaT key pair's files: the secret and the public key.
type KeyPair = (PathBuf, PathBuf);

/// A launch's SPaT keys: the pair it names (checked), or for the real lot
/// the folder a pair is to be made in; neither in a simulated lot without
/// keys or with `allow_unsigned`.
fn security(
    file: &LaunchFile,
    dir: Option<&Path>,
    source: &str,
) -> Result<(Option<KeyPair>, Option<PathBuf>)> {
    let resolve = |p: &Path| match dir {
        Some(d) if p.is_relative() => d.join(p),
        _ => p.to_owned(),
    };
    let k = file.security.clone().unwrap_or_default();
    match (&k.spat_key, &k.spat_pubkey) {
        (Some(secret), Some(public)) => {
            if k.allow_unsigned {
                bail!("{source}: security.allow_unsigned: true with a key pair: the lot signs with it, or runs unsigned; leave one out");
            }
            Ok((
                Some(check_keys(&resolve(secret), &resolve(public), source)?),
                None,
            ))
        }
        (Some(_), None) => {
            bail!("{source}: security.spat_pubkey: missing (the cars' key, beside spat_key)")
        }
        (None, Some(_)) => {
            bail!("{source}: security.spat_key: missing (the RSU's key, beside spat_pubkey)")
        }
        (None, None) if file.sim.is_some() || k.allow_unsigned => Ok((None, None)),
        (None, None) => {
            let folder = k.keys_dir.as_deref().map_or_else(
                || {
                    dir.unwrap_or_else(|| Path::new("."))
                        .join(format!("{}-keys", file.name))
                },
                resolve,
            );
            Ok((None, Some(folder)))
        }
    }
}

/// Most laps a simulated session may ask for (a lap of the lot is a
/// minute; this is more than a day).
const MAX_LAPS: f64 = 2000.0;
/// Most restarts a launch file may allow a child in a row.
const MAX_RESTARTS: u32 = 1000;

/// The key files of a folder of keys (`rsu keygen DIR`'s names).
fn key_files(folder: &Path) -> (PathBuf, PathBuf) {
    (
        folder.join(rsu::auth::keyfile::SECRET_FILE),
        folder.join(rsu::auth::keyfile::PUBLIC_FILE),
    )
}

/// A ROS graph name's base: a letter, then letters, digits or `_`.
fn ros_name_ok(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// Every vehicle entry: a ROS name used once, a lane of the course, an
/// ssh destination that is one, a lesson driver that may drive.
fn check_vehicles(file: &LaunchFile, course: &waypoints::Course, source: &str) -> Result<()> {
    for (i, v) in file.vehicles.iter().enumerate() {
        let at = format!("{source}: vehicles[{i}]");
        if !ros_name_ok(&v.name) {
            bail!(
                "{at}.name: {:?} is not a ROS name (a letter, then letters, digits or _)",
                v.name
            );
        }
        if file.vehicles[..i].iter().any(|o| o.name == v.name) {
            bail!("{at}.name: {:?} is used twice", v.name);
        }
        if ["rsu", "sim"].contains(&v.name.as_str()) {
            bail!(
                "{at}.name: {:?} is the name of the session's {} node (two nodes of one name: the master would shut one down)",
                v.name,
                v.name
            );
        }
        if course.lane(&v.lane).is_none() {
            let lanes: Vec<&str> = course.lanes.iter().map(|l| l.name.as_str()).collect();
            bail!(
                "{at}.lane: {:?} is not a lane of course {:?} (it has {})",
                v.lane,
                course.name,
                lanes.join(", ")
            );
        }
        if let DriverChoice::Lesson(n) = v.driver {
            check_lesson_driver(&at, n, v.host.is_some(), file.sim.is_some())?;
        }
        if v.host.is_some() && !v.start {
            bail!("{at}: host: and start: false disagree (who starts the car's node?)");
        }
        if let Some(h) = &v.host {
            // ssh would read a leading '-' as an option.
            if h.is_empty() || h.starts_with('-') || h.chars().any(char::is_whitespace) {
                bail!("{at}.host: {h:?} is not an ssh destination (user@host)");
            }
        }
    }
    Ok(())
}

/// A lesson's driver runs from the student's built copy, on this machine,
/// and drives a real car (a launch with no simulator) only once the lesson
/// has passed its simulator scenarios.
fn check_lesson_driver(at: &str, n: u8, remote: bool, simulated: bool) -> Result<()> {
    if remote {
        bail!("{at}.driver: lesson-{n} runs from your copy on this machine: leave out `host`");
    }
    let exe = crate::lesson_cmd::lesson_exe(n);
    if !exe.is_file() {
        bail!(
            "{at}.driver: lesson-{n}: {} is not built yet: `station lesson run {n}` builds it",
            exe.display()
        );
    }
    if !simulated {
        // A real car: the station judges the copy again, now, with its own
        // tests and scenarios; progress.json is the student's file and
        // decides nothing here.
        let (passed, report) = crate::lesson_cmd::judge(n)?;
        if !passed {
            bail!(
                "{at}.driver: lesson-{n} does not pass the station's tests and scenarios now, so it drives no real car:\n{}",
                report.trim_end()
            );
        }
    }
    Ok(())
}

impl Launch {
    /// Read and check a launch file: a path, or `builtin:<name>`.
    pub fn load(arg: &str) -> Result<Self> {
        let (text, dir) = if let Some(name) = arg.strip_prefix("builtin:") {
            let text = BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, t)| (*t).to_owned())
                .ok_or_else(|| {
                    let names: Vec<String> = BUILTIN
                        .iter()
                        .map(|(n, _)| format!("builtin:{n}"))
                        .collect();
                    anyhow!(
                        "{arg}: no such built-in scenario (there are {})",
                        names.join(", ")
                    )
                })?;
            (text, None)
        } else {
            let path = Path::new(arg);
            (
                waypoints::yaml::read(path)?,
                path.parent().map(Path::to_path_buf),
            )
        };
        Self::parse(&text, arg, dir.as_deref())
    }

    /// Check the text of a launch file; `source` names it in errors, `dir`
    /// is where its relative paths start.
    pub fn parse(text: &str, source: &str, dir: Option<&Path>) -> Result<Self> {
        let file: LaunchFile = waypoints::yaml::from_str(text, source)?;
        Self::check(file, source, dir)
    }

    fn check(file: LaunchFile, source: &str, dir: Option<&Path>) -> Result<Self> {
        if file.name.trim().is_empty() {
            bail!("{source}: name: {:?} is empty", file.name);
        }
        let course_arg = match dir {
            Some(d)
                if !file.course.starts_with("builtin:")
                    && Path::new(&file.course).is_relative() =>
            {
                d.join(&file.course).display().to_string()
            }
            _ => file.course.clone(),
        };
        let (_, course) = waypoints::load_course_or_builtin(&course_arg)
            .with_context(|| format!("{source}: course: {:?}", file.course))?;
        let route = waypoints::Route::new(&course).map_err(|p| {
            anyhow!(
                "{source}: course: {:?}: {}",
                file.course,
                waypoints::validate::describe(&p)
            )
        })?;
        let plan = PlanConfig::fixed(
            course.signal_groups(),
            file.light.mode,
            file.light.green_s,
            file.light.red_s,
        );
        SignalPlan::new(plan.clone()).map_err(|e| anyhow!("{source}: light.{e}"))?;
        if let Some(b) = &file.light.board {
            b.args().map_err(|e| anyhow!("{source}: {e:#}"))?;
        }
        check_vehicles(&file, &course, source)?;
        let (keys, keys_to_make) = security(&file, dir, source)?;
        for (i, o) in file.ssh_options.iter().enumerate() {
            if o.is_empty() || o.contains(['\n', '\r', '\0']) {
                bail!("{source}: ssh_options[{i}]: {o:?} is not an ssh argument");
            }
        }
        if let Some(d) = &file.remote_bin_dir {
            if !d.is_absolute() {
                bail!(
                    "{source}: remote_bin_dir: {:?} must be an absolute path",
                    d.display().to_string()
                );
            }
        }
        if let Some(sim) = &file.sim {
            if !(sim.speed_factor.is_finite()
                && sim.speed_factor > 0.0
                && sim.speed_factor <= 1000.0)
            {
                bail!(
                    "{source}: sim.speed_factor: {} is not in (0, 1000]",
                    sim.speed_factor
                );
            }
            if !(sim.laps.is_finite() && sim.laps >= 0.0 && sim.laps <= MAX_LAPS) {
                bail!(
                    "{source}: sim.laps: {} is not in [0, {MAX_LAPS}] (0: until stopped)",
                    sim.laps
                );
            }
            if file.vehicles.is_empty() {
                bail!("{source}: vehicles: a simulated lot needs at least one vehicle");
            }
        }
        for (i, h) in file.operators.iter().enumerate() {
            if h.is_empty() || h.starts_with('-') || h.chars().any(char::is_whitespace) {
                bail!("{source}: operators[{i}]: {h:?} is not a host name or address");
            }
            ros_glue::access::Operators::with(std::slice::from_ref(h))
                .map_err(|e| anyhow!("{source}: operators[{i}]: {e}"))?;
        }
        if file.restart.max_restarts > MAX_RESTARTS {
            bail!(
                "{source}: restart.max_restarts: {} is more than {MAX_RESTARTS}",
                file.restart.max_restarts
            );
        }
        Ok(Self {
            file,
            source: source.to_owned(),
            course_arg,
            course,
            route,
            plan,
            keys,
            keys_to_make,
        })
    }

    /// The key pair a lot launch signs with, made on its first start in
    /// the folder it names (the secret 0600) and taken from there after;
    /// what the operator should know about it (a new pair's key id and
    /// where the cars' key is), if anything.
    pub fn ensure_keys(&mut self) -> Result<Option<String>> {
        let Some(folder) = self.keys_to_make.clone() else {
            return Ok(None);
        };
        let (secret, public) = key_files(&folder);
        let made = if !secret.exists() && !public.exists() {
            let g = rsu::auth::keyfile::generate_into(&folder)
                .map_err(|e| anyhow!("{}: making the SPaT key pair: {e}", self.source))?;
            Some(format!(
                "made the lot's SPaT key pair in {} (key id {}): each car needs {} (the same path, or --spat-pubkey)",
                folder.display(),
                g.key_id,
                g.public.display()
            ))
        } else {
            None
        };
        self.keys = Some(check_keys(&secret, &public, &self.source)?);
        self.keys_to_make = None;
        Ok(made)
    }

    /// The pair the nodes sign and verify with. A lot launch whose pair
    /// was not made yet names where it will be: its nodes refuse to start
    /// without it, never run unsigned.
    fn signing_keys(&self) -> Option<KeyPair> {
        self.keys
            .clone()
            .or_else(|| self.keys_to_make.as_deref().map(key_files))
    }

    /// A simulated lot that runs until stopped (the console's demo of a
    /// built-in scenario): laps without end.
    pub fn endless(&mut self) {
        if let Some(sim) = &mut self.file.sim {
            sim.laps = 0.0;
        }
    }

    /// Whether the nodes follow the simulator's `/clock`.
    #[must_use]
    pub fn sim_time(&self) -> bool {
        self.file
            .sim
            .as_ref()
            .is_some_and(|s| (s.speed_factor - 1.0).abs() > 1e-9)
    }

    /// The simulator's arguments.
    fn sim_args(&self, sim: &Sim, summary: Option<&Path>) -> Vec<String> {
        let cars: Vec<String> = self
            .file
            .vehicles
            .iter()
            .map(|v| format!("{}:{}", v.name, v.lane))
            .collect();
        let mut args = vec![
            "--course".into(),
            self.course_arg.clone(),
            "--cars".into(),
            cars.join(","),
            "--speed-factor".into(),
            sim.speed_factor.to_string(),
            "--laps".into(),
            sim.laps.to_string(),
            // The world's own light, which judges crossings: the RSU's plan.
            "--mode".into(),
            self.file.light.mode.to_string(),
            format!("--green-s={}", self.file.light.green_s),
            format!("--red-s={}", self.file.light.red_s),
        ];
        if sim.laps == 0.0 {
            // Until stopped: no time limit either.
            args.push("--max-s=inf".into());
        }
        if let Some(s) = summary {
            args.extend(["--summary".into(), s.display().to_string()]);
        }
        if self.file.master == MasterMode::Embedded {
            args.push("--embedded-master".into());
        }
        args
    }

    /// The RSU's arguments.
    fn rsu_args(&self, files: &SessionFiles, keys: Option<&KeyPair>) -> Vec<String> {
        let f = &self.file;
        let embed = f.master == MasterMode::Embedded;
        let sim_time = self.sim_time();
        let mut rsu = vec![
            "--course".into(),
            self.course_arg.clone(),
            "--mode".into(),
            f.light.mode.to_string(),
            // `=`: a value is never read as a flag.
            format!("--green-s={}", f.light.green_s),
            format!("--red-s={}", f.light.red_s),
        ];
        if f.sim.is_some() {
            // The sim holds /clock at 1 s until every node is up.
            rsu.extend(["--epoch-s".into(), "1".into()]);
        } else if embed {
            rsu.push("--embedded-master".into());
        }
        if sim_time {
            rsu.push("--sim-time".into());
        }
        // Checked at load.
        if let Some(args) = f.light.board.as_ref().and_then(|b| b.args().ok()) {
            rsu.extend(args);
        }
        if let Some((secret, _)) = keys {
            rsu.extend(["--spat-key".into(), secret.display().to_string()]);
        }
        if let Some(state) = &files.rsu_state {
            // A restarted RSU goes on with the cycle and the operator's edits.
            rsu.extend(["--state".into(), state.display().to_string()]);
        }
        for h in &f.operators {
            rsu.push(format!("--operator={h}"));
        }
        if f.sim.is_none() {
            // On the lot, only the station's `~set_plan` edits the light.
            rsu.push("--params-show-only".into());
        }
        rsu
    }

    /// The processes, in start order (the one that may host the master
    /// first), writing the session's files to `files`.
    #[must_use]
    pub fn processes(&self, programs: &Programs, files: &SessionFiles) -> Vec<Spec> {
        let summary = files.summary.as_deref();
        let f = &self.file;
        let restart = Restart {
            on_failure: f.restart.on_failure,
            max_restarts: f.restart.max_restarts,
            ..Restart::default()
        };
        let spec = |name: &str, node: Node, args: Vec<String>| {
            let (program, mut all) = programs.command(node);
            all.extend(args);
            Spec {
                name: name.to_owned(),
                program,
                args: all,
                env: Vec::new(),
                restart,
                remote: None,
            }
        };
        let sim_time = self.sim_time();
        let mut out = Vec::new();
        if let Some(sim) = &f.sim {
            // The sim's run ends the session: it is not restarted when done.
            let mut s = spec("sim", Node::Sim, self.sim_args(sim, summary));
            s.restart.on_failure = false;
            out.push(s);
        }
        let keys = self.signing_keys();
        let rsu = self.rsu_args(files, keys.as_ref());
        out.push(spec("rsu", Node::Rsu, rsu));
        for v in f.vehicles.iter().filter(|v| v.start) {
            let mut args = vec![
                "--name".into(),
                v.name.clone(),
                "--lane".into(),
                v.lane.clone(),
                "--course".into(),
                self.course_arg.clone(),
            ];
            if let DriverChoice::Kind(k) = v.driver {
                args.extend(["--driver".into(), k.to_string()]);
            }
            if sim_time {
                args.push("--sim-time".into());
            }
            if let Some((_, public)) = &keys {
                args.extend(["--spat-pubkey".into(), public.display().to_string()]);
            }
            let mut s = spec(&v.name, Node::Vehicle, args.clone());
            if let DriverChoice::Lesson(n) = v.driver {
                // The student's binary is the car's node.
                s.program = crate::lesson_cmd::lesson_exe(n);
                s.args = std::iter::once("node".to_owned())
                    .chain(args.clone())
                    .collect();
            }
            if let Some(host) = &v.host {
                s.remote = Some(crate::supervisor::Remote {
                    destination: host.clone(),
                    options: f.ssh_options.clone(),
                });
                // Without `remote_bin_dir`, the same program as here.
                if let Some(dir) = &f.remote_bin_dir {
                    s.program = dir.join(Node::Vehicle.binary());
                    s.args = args;
                }
                // The car's node must find the master this session uses;
                // its own ROS_IP is set on its machine.
                s.env = std::env::var("ROS_MASTER_URI")
                    .map(|v| vec![("ROS_MASTER_URI".to_owned(), v)])
                    .unwrap_or_default();
            }
            out.push(s);
        }
        out
    }
}

/// Where a session's processes keep their files.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SessionFiles {
    /// The simulator's end-of-run summary.
    pub summary: Option<PathBuf>,
    /// The RSU's state, which a restarted RSU goes on from.
    pub rsu_state: Option<PathBuf>,
}

/// A session's own folder for its files, removed when dropped.
#[derive(Debug)]
pub struct SessionDir(PathBuf);

impl SessionDir {
    /// A new folder under the system's temporary folder.
    pub fn new() -> Result<Self> {
        let path = std::env::temp_dir().join(format!(
            "station-session-{}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos())
        ));
        std::fs::create_dir_all(&path)
            .with_context(|| format!("making the session's folder {}", path.display()))?;
        Ok(Self(path))
    }

    /// The files of a session in this folder.
    #[must_use]
    pub fn files(&self) -> SessionFiles {
        SessionFiles {
            summary: Some(self.0.join("summary.json")),
            rsu_state: Some(self.0.join("rsu-state.yaml")),
        }
    }
}

impl Drop for SessionDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The three nodes a session runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    Rsu,
    Sim,
    Vehicle,
}

impl Node {
    /// Its binary's name, and its `station node` subcommand.
    #[must_use]
    pub fn binary(self) -> &'static str {
        match self {
            Self::Rsu => "rsu",
            Self::Sim => "sim",
            Self::Vehicle => "vehicle",
        }
    }
}

/// How the nodes are started.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Programs {
    /// As `station node <name>` of this executable: nothing else to build
    /// or install.
    Station(PathBuf),
    /// The `rsu`, `sim` and `vehicle` binaries in this folder.
    BinDir(PathBuf),
}

impl Programs {
    /// `--bin-dir` if given, else this executable.
    #[must_use]
    pub fn new(bin_dir: Option<PathBuf>) -> Self {
        bin_dir.map_or_else(
            || Self::Station(std::env::current_exe().unwrap_or_else(|_| PathBuf::from("station"))),
            Self::BinDir,
        )
    }

    /// The program and its first arguments for `node`.
    #[must_use]
    pub fn command(&self, node: Node) -> (PathBuf, Vec<String>) {
        match self {
            Self::Station(exe) => (exe.clone(), vec!["node".into(), node.binary().into()]),
            Self::BinDir(dir) => (dir.join(node.binary()), Vec::new()),
        }
    }
}

#[cfg(test)]
mod tests;
