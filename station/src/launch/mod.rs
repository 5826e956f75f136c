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

//!
//! The parts: [`file`] (the serde schema), `check` (every field checked),
//! `keys` (the lot's SPaT key pair), `processes` (the session's specs,
//! its files, the programs that run the nodes).

pub mod changes;
mod check;
pub mod file;
mod keys;
mod processes;
pub mod ready;

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use rsu::PlanConfig;

pub use file::{
    BoardLink, DriverChoice, LaunchFile, Light, MasterMode, RestartEntry, Security, Sim,
    UnknownDriverChoice, VehicleEntry,
};
pub use processes::{Node, Programs, SessionDir, SessionFiles};

/// The scenarios shipped in the binary: (name, launch file).
pub const BUILTIN: [(&str, &str); 4] = [
    (
        "sim-crosswalk",
        include_str!("../../scenarios/sim-crosswalk.yaml"),
    ),
    (
        "sim-four-way",
        include_str!("../../scenarios/sim-four-way.yaml"),
    ),
    ("real-lot", include_str!("../../scenarios/real-lot.yaml")),
    ("sim-v2x", include_str!("../../scenarios/sim-v2x.yaml")),
];

/// The scenario `station` opens with no arguments.
pub const DEFAULT_SCENARIO: &str = "builtin:sim-crosswalk";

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
    /// With a broadcast: the folder of the lot's root and the RSU's
    /// ticket (IEEE 1609.2), made or renewed by [`Launch::ensure_keys`].
    pub pki: Option<PathBuf>,
}

impl Launch {
    /// Read and check a launch file: a path, or `builtin:<name>`.
    pub fn load(arg: &str) -> Result<Self> {
        Self::load_changed(arg, &changes::Changes::default())
    }

    /// [`Launch::load`], with the command line's changes applied to the
    /// file before it is checked.
    pub fn load_changed(arg: &str, changes: &changes::Changes) -> Result<Self> {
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
                // Absolute: a node on another machine reads the course
                // and the keys at the same paths (`ready` checks them).
                path.parent().map(|d| {
                    let d = if d.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        d
                    };
                    std::path::absolute(d).unwrap_or_else(|_| d.to_path_buf())
                }),
            )
        };
        let file: LaunchFile = waypoints::yaml::from_str(&text, arg)?;
        let file = changes.apply(file, arg)?;
        Self::check(file, arg, dir.as_deref())
    }

    /// Check the text of a launch file; `source` names it in errors, `dir`
    /// is where its relative paths start.
    pub fn parse(text: &str, source: &str, dir: Option<&Path>) -> Result<Self> {
        let file: LaunchFile = waypoints::yaml::from_str(text, source)?;
        Self::check(file, source, dir)
    }

    /// A simulated lot that runs until stopped (the console's demo of a
    /// built-in scenario): laps without end.
    pub fn endless(&mut self) {
        if let Some(sim) = &mut self.file.sim {
            sim.laps = 0.0;
        }
    }

    /// Whether the station hosts the session's master itself: the real
    /// lot with `master: embedded`. A simulated lot's master is the
    /// simulator's, which ends the session when it ends; on the real lot
    /// the RSU may crash and be started again (on the Pi, over ssh), and a
    /// master inside it would take every registration with it.
    #[must_use]
    pub fn station_hosts_master(&self) -> bool {
        self.file.master == MasterMode::Embedded && self.file.sim.is_none()
    }

    /// Whether the nodes follow the simulator's `/clock`.
    #[must_use]
    pub fn sim_time(&self) -> bool {
        self.file
            .sim
            .as_ref()
            .is_some_and(|s| (s.speed_factor - 1.0).abs() > 1e-9)
    }
}

#[cfg(test)]
mod tests;
