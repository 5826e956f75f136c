//! A launch as the supervisor's specs: the nodes' arguments, the
//! session's files, and the programs that run the nodes.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::keys::KeyPair;
use super::{DriverChoice, Launch, MasterMode, Sim, VehicleEntry};
use crate::supervisor::{Restart, Spec};

impl Launch {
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
        }
        // On the real lot the station hosts the master itself
        // ([`Launch::station_hosts_master`]): a crashed RSU, started again,
        // must not take the ROS graph with it.
        if sim_time {
            rsu.push("--sim-time".into());
        }
        // Checked at load.
        if let Some(args) = f.light.board.as_ref().and_then(|b| b.args().ok()) {
            rsu.extend(args);
        }
        if let Ok(Some(g)) = f.light.v2x_group() {
            rsu.extend(["--v2x".into(), g.to_string()]);
            if let Some((ticket, key, _)) = self.pki_files() {
                rsu.extend([
                    "--v2x-ticket".into(),
                    ticket.display().to_string(),
                    "--v2x-ticket-key".into(),
                    key.display().to_string(),
                ]);
            }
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
        // Its queues hold the session's cars only.
        for v in &f.vehicles {
            rsu.push(format!("--car={}", v.name));
        }
        if f.sim.is_none() {
            // On the lot, only the station's `~set_plan` edits the light.
            rsu.push("--params-show-only".into());
        }
        rsu
    }

    /// A car's node's arguments.
    fn vehicle_args(&self, v: &VehicleEntry, keys: Option<&KeyPair>) -> Vec<String> {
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
        if self.sim_time() {
            args.push("--sim-time".into());
        }
        if let Some((_, public)) = keys {
            args.extend(["--spat-pubkey".into(), public.display().to_string()]);
        }
        // Checked at load.
        if let Ok(Some(source)) = v.spat_source(&self.file.light) {
            args.extend(["--spat-source".into(), source]);
            if let Some((_, _, root)) = self.pki_files() {
                args.extend(["--v2x-root".into(), root.display().to_string()]);
            }
        }
        if let Some(gps) = &v.gps {
            args.extend(["--gps-serial".into(), gps.clone()]);
        }
        args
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
        let mut out = Vec::new();
        if let Some(sim) = &f.sim {
            // The sim's run ends the session: it is not restarted when done.
            let mut s = spec("sim", Node::Sim, self.sim_args(sim, summary));
            s.restart.on_failure = false;
            out.push(s);
        }
        let keys = self.signing_keys();
        let remote_rsu = f.light.host.as_ref().map(|_| SessionFiles {
            // The laptop's session folder is not on the Pi: its own.
            rsu_state: Some(PathBuf::from(format!("/tmp/{}-rsu-state.yaml", f.name))),
            ..files.clone()
        });
        let rsu = self.rsu_args(remote_rsu.as_ref().unwrap_or(files), keys.as_ref());
        let mut r = spec("rsu", Node::Rsu, rsu.clone());
        if let Some(host) = &f.light.host {
            self.remote(&mut r, host, Node::Rsu, rsu);
        }
        out.push(r);
        for v in f.vehicles.iter().filter(|v| v.start) {
            let mut args = self.vehicle_args(v, keys.as_ref());
            let node = if let DriverChoice::Lesson(n) = v.driver {
                // The car's node is the station's; the student's program
                // answers beside it (`lesson_cmd::car`).
                args.extend([
                    "--lesson".to_owned(),
                    n.to_string(),
                    "--subject".to_owned(),
                    crate::lesson_cmd::lesson_exe(n).display().to_string(),
                ]);
                Node::LessonVehicle
            } else {
                Node::Vehicle
            };
            let mut s = spec(&v.name, node, args.clone());
            if let Some(host) = &v.host {
                self.remote(&mut s, host, node, args);
            }
            out.push(s);
        }
        out
    }

    /// `s` run on `host` over ssh: with `remote_bin_dir`, that folder's
    /// `node` binary with `args`; else the same program as here. Its node
    /// must find the master this session uses; its own `ROS_IP` is set on
    /// its machine.
    fn remote(&self, s: &mut Spec, host: &str, node: Node, args: Vec<String>) {
        let f = &self.file;
        s.remote = Some(crate::supervisor::Remote {
            destination: host.to_owned(),
            options: f.ssh_options.clone(),
        });
        if let Some(dir) = &f.remote_bin_dir {
            s.program = dir.join(node.binary());
            s.args = node.prefix();
            s.args.extend(args);
        }
        s.env = std::env::var("ROS_MASTER_URI")
            .map(|v| vec![("ROS_MASTER_URI".to_owned(), v)])
            .unwrap_or_default();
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

/// The three nodes a session runs (a car's in two kinds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    Rsu,
    Sim,
    Vehicle,
    /// A car driven by a student's lesson program: only the station's own
    /// `station node vehicle` holds the in-car boundary, so it runs as
    /// that wherever the others run from their own binaries.
    LessonVehicle,
}

impl Node {
    /// Its binary's name.
    #[must_use]
    pub fn binary(self) -> &'static str {
        match self {
            Self::Rsu => "rsu",
            Self::Sim => "sim",
            Self::Vehicle => "vehicle",
            Self::LessonVehicle => "station",
        }
    }

    /// Its `station node` subcommand.
    #[must_use]
    pub fn subcommand(self) -> &'static str {
        match self {
            Self::LessonVehicle => "vehicle",
            other => other.binary(),
        }
    }

    /// The arguments its binary takes before the node's own.
    #[must_use]
    pub fn prefix(self) -> Vec<String> {
        match self {
            Self::LessonVehicle => vec!["node".into(), "vehicle".into()],
            _ => Vec::new(),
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
            Self::Station(exe) => (exe.clone(), vec!["node".into(), node.subcommand().into()]),
            Self::BinDir(dir) => (dir.join(node.binary()), node.prefix()),
        }
    }
}
