//! The `station` binary from the outside, one module per subcommand.
#![allow(clippy::must_use_candidate)]

/// Every test of this binary is named `outside::...`: the gate runs them
/// beside the workspace's others (`--skip outside::` there, `--test cli`
/// here), and no other test's name has the word.
mod outside {
    mod console;
    mod course;
    mod docs;
    mod experiment;
    mod faults;
    mod help;
    mod lesson;
    mod light;
    mod record;
    mod remote;
    mod run;
}

use std::process::{Command, Output};

/// Run `station` with arguments; returns (exit ok, stdout, stderr).
pub fn station(args: &[&str]) -> (bool, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = Command::new(env!("CARGO_BIN_EXE_station"))
        .args(args)
        // A lesson's build needs no network: the project's lock, crates
        // already in cargo's cache.
        .env("CARGO_NET_OFFLINE", "true")
        .output()
        .expect("station runs");
    (
        status.success(),
        String::from_utf8_lossy(&stdout).into_owned(),
        String::from_utf8_lossy(&stderr).into_owned(),
    )
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("station-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Processes whose environment points at `uri` (our children).
pub fn left_behind(uri: &str) -> Vec<String> {
    left_behind_pids(uri)
        .into_iter()
        .map(|(_, cmd)| cmd)
        .collect()
}

/// As [`left_behind`], with each process's pid.
pub fn left_behind_pids(uri: &str) -> Vec<(u32, String)> {
    let needle = format!("ROS_MASTER_URI={uri}");
    std::fs::read_dir("/proc")
        .expect("/proc")
        .filter_map(Result::ok)
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .chars()
                .all(|c| c.is_ascii_digit())
        })
        .filter(|e| {
            let env = std::fs::read(e.path().join("environ")).unwrap_or_default();
            env.split(|b| *b == 0).any(|kv| kv == needle.as_bytes())
        })
        .filter(|e| {
            // Zombies hold no resources; only live processes count.
            let stat = std::fs::read_to_string(e.path().join("stat")).unwrap_or_default();
            stat.rsplit_once(')')
                .is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z'))
        })
        .map(|e| {
            let pid = e.file_name().to_string_lossy().parse().unwrap_or(0);
            let cmd = std::fs::read_to_string(e.path().join("cmdline"))
                .unwrap_or_default()
                .replace('\0', " ");
            (pid, cmd)
        })
        .collect()
}
