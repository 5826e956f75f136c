//! A remote machine made ready before the launch starts a node there:
//! the files the node will read (the course, the lot's key, a student's
//! lesson program) at the paths it is given and with the same contents as
//! here (SHA-256), and a build of the same version as this station.
//! Checked over ssh for every remote process; with `copy`, a file missing
//! or different there is copied first (scp): the next student's program
//! replaces the last one's. A machine that is not ready refuses the
//! start, naming the host and what differs.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::supervisor::{shell_quote, Remote, Spec};

/// The files a node reads at start, from its arguments: the course (a
/// file, not `builtin:`), the RSU's secret key and ticket, a car's public
/// key and the lot's root, the student's program of a lesson driver.
#[must_use]
pub fn files_read(spec: &Spec) -> Vec<PathBuf> {
    spec.args
        .windows(2)
        .filter(|w| {
            matches!(
                w[0].as_str(),
                "--course"
                    | "--spat-key"
                    | "--spat-pubkey"
                    | "--subject"
                    | "--v2x-ticket"
                    | "--v2x-ticket-key"
                    | "--v2x-root"
            ) && !w[1].starts_with("builtin:")
        })
        .map(|w| PathBuf::from(&w[1]))
        .collect()
}

/// The shell line that says, on the remote machine, which of `files` it
/// cannot read (`missing PATH`), the SHA-256 of the others (as
/// `sha256sum` prints it: `HEX  PATH`) and the program's version
/// (`version: ...`).
#[must_use]
pub fn probe(program: &Path, files: &[PathBuf]) -> String {
    use std::fmt::Write as _;
    let mut cmd = String::new();
    for f in files {
        let q = shell_quote(&f.to_string_lossy());
        let _ = write!(
            cmd,
            "if test -r {q}; then sha256sum {q}; else echo missing {q}; fi; "
        );
    }
    let p = shell_quote(&program.to_string_lossy());
    let _ = write!(cmd, "echo \"version: $({p} --version 2>&1 | head -n 1)\"");
    cmd
}

/// A file's SHA-256 here, in hex; `None` when it cannot be read.
#[must_use]
pub fn local_sum(f: &Path) -> Option<String> {
    use sha2::Digest as _;
    use std::fmt::Write as _;
    let bytes = std::fs::read(f).ok()?;
    Some(
        sha2::Sha256::digest(&bytes)
            .iter()
            .fold(String::new(), |mut hex, b| {
                let _ = write!(hex, "{b:02x}");
                hex
            }),
    )
}

/// The files the probe's output `said` names as missing there, or with
/// contents other than `here` says (path, SHA-256 here).
#[must_use]
pub fn stale(said: &str, here: &[(PathBuf, Option<String>)]) -> Vec<(PathBuf, &'static str)> {
    let mut out = Vec::new();
    for (f, sum) in here {
        let path = f.to_string_lossy();
        if said
            .lines()
            .any(|l| l.strip_prefix("missing ") == Some(path.as_ref()))
        {
            out.push((f.clone(), "is not there (or not readable)"));
            continue;
        }
        let theirs = said.lines().find_map(|l| {
            let (hex, p) = l.split_once("  ")?;
            (p == path && hex.len() == 64 && hex.bytes().all(|b| b.is_ascii_hexdigit()))
                .then_some(hex)
        });
        if sum.is_some() && theirs.is_none() {
            tracing::warn!(file = %path, "the remote machine gave no SHA-256 of it: not compared");
        }
        if sum.is_some() && theirs.is_some() && theirs != sum.as_deref() {
            out.push((f.clone(), "differs from this machine's copy"));
        }
    }
    out
}

/// What the remote machine lacks, from the probe's output `said`, against
/// this station's version `ours` and the files as they are here; empty
/// when it is ready.
#[must_use]
pub fn differences(said: &str, ours: &str, here: &[(PathBuf, Option<String>)]) -> Vec<String> {
    let mut out: Vec<String> = stale(said, here)
        .into_iter()
        .map(|(f, why)| format!("{} {why}", f.display()))
        .collect();
    match said.lines().find_map(|l| l.strip_prefix("version: ")) {
        None => out.push("its program did not answer --version".to_owned()),
        Some(v) => {
            let theirs = v.split_whitespace().last().unwrap_or("");
            if theirs != ours {
                out.push(format!(
                    "its program says {:?}, this station is {ours}",
                    v.trim()
                ));
            }
        }
    }
    out
}

/// Make every remote process of `specs` ready, or say why not. With
/// `copy`, missing files are copied to their paths there first.
///
/// # Errors
/// A host that cannot be reached, lacks a file, or runs another version.
pub fn ready(specs: &[Spec], copy: bool) -> Result<()> {
    let ours = env!("CARGO_PKG_VERSION");
    let elsewhere = |s: &&Spec| {
        s.remote.as_ref().is_some_and(|r| {
            let host = r
                .destination
                .rsplit_once('@')
                .map_or(r.destination.as_str(), |(_, h)| h);
            host != "localhost"
                && !host
                    .parse::<std::net::IpAddr>()
                    .is_ok_and(|ip| ip.is_loopback())
        })
    };
    if let Some(s) = specs.iter().find(elsewhere) {
        let uri = ros_glue::master::master_uri();
        if ros_glue::master::socket_addr(&uri).is_ok_and(|a| a.ip().is_loopback()) {
            bail!(
                "{} starts on another machine, but the session's master is {uri}, this machine's loopback, which no other machine reaches: set ROS_MASTER_URI to this machine's address on the lot (ROS_MASTER_URI=http://192.168.1.20:11311/)",
                s.name
            );
        }
    }
    for s in specs {
        let Some(r) = &s.remote else { continue };
        let files = files_read(s);
        let here: Vec<(PathBuf, Option<String>)> =
            files.iter().map(|f| (f.clone(), local_sum(f))).collect();
        let mut said = run(r, &probe(&s.program, &files))?;
        let to_copy = stale(&said, &here);
        if copy && !to_copy.is_empty() {
            for (f, _) in &to_copy {
                copy_to(r, f)?;
            }
            said = run(r, &probe(&s.program, &files))?;
        }
        let diff = differences(&said, ours, &here);
        if !diff.is_empty() {
            bail!(
                "{} ({}): not ready to start {}: {}{}",
                r.destination,
                s.name,
                s.program.display(),
                diff.join("; "),
                if copy {
                    ""
                } else {
                    " (--copy-to-remotes copies the files)"
                }
            );
        }
    }
    Ok(())
}

/// `cmd` on the remote machine; what it printed.
fn run(r: &Remote, cmd: &str) -> Result<String> {
    let out = Command::new("ssh")
        .args(&r.options)
        .args(["-o", "BatchMode=yes", &r.destination, "--", cmd])
        .output()
        .with_context(|| format!("running ssh to {}", r.destination))?;
    if !out.status.success() && out.stdout.is_empty() {
        bail!(
            "{}: ssh failed: {}",
            r.destination,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Copy local `f` to the same path on the remote machine (its folder made).
fn copy_to(r: &Remote, f: &Path) -> Result<()> {
    let abs = std::path::absolute(f).with_context(|| format!("{}", f.display()))?;
    if let Some(dir) = abs.parent() {
        run(
            r,
            &format!("mkdir -p {}", shell_quote(&dir.to_string_lossy())),
        )?;
    }
    // scp takes ssh's options but spells the port -P.
    let options: Vec<&str> = r
        .options
        .iter()
        .map(|w| if w == "-p" { "-P" } else { w.as_str() })
        .collect();
    let ok = Command::new("scp")
        .args(&options)
        .args(["-q", "-p", "-o", "BatchMode=yes"])
        .arg(&abs)
        .arg(format!("{}:{}", r.destination, abs.display()))
        .status()
        .with_context(|| format!("running scp to {}", r.destination))?;
    if !ok.success() {
        bail!("{}: copying {} failed", r.destination, abs.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_remote_node_reads_its_course_and_key_and_must_be_our_version() {
        let spec = Spec {
            name: "car1".into(),
            program: "/opt/bin/vehicle".into(),
            args: [
                "--name",
                "car1",
                "--course",
                "/home/i/lot.yaml",
                "--spat-pubkey",
                "/home/i/lot-day-keys/spat.pub",
            ]
            .map(String::from)
            .to_vec(),
            env: Vec::new(),
            restart: crate::supervisor::Restart::default(),
            remote: None,
        };
        assert_eq!(
            files_read(&spec),
            [
                PathBuf::from("/home/i/lot.yaml"),
                PathBuf::from("/home/i/lot-day-keys/spat.pub")
            ]
        );
        let p = probe(&spec.program, &files_read(&spec));
        assert!(
            p.contains("if test -r '/home/i/lot.yaml'; then sha256sum '/home/i/lot.yaml'; else echo missing '/home/i/lot.yaml'; fi"),
            "{p}"
        );
        assert!(
            p.ends_with("echo \"version: $('/opt/bin/vehicle' --version 2>&1 | head -n 1)\""),
            "{p}"
        );
        assert!(differences("version: vehicle 0.1.0\n", "0.1.0", &[]).is_empty());
        let here = [(PathBuf::from("/home/i/lot.yaml"), Some("aa".to_owned()))];
        let d = differences(
            "missing /home/i/lot.yaml\nversion: vehicle 0.0.9\n",
            "0.1.0",
            &here,
        );
        assert_eq!(d.len(), 2, "{d:?}");
        assert!(d[0].contains("/home/i/lot.yaml is not there"));
        assert!(
            d[1].contains("\"vehicle 0.0.9\", this station is 0.1.0"),
            "{d:?}"
        );
        assert_eq!(
            differences(
                "version: sh: 1: /opt/bin/vehicle: not found\n",
                "0.1.0",
                &[]
            )
            .len(),
            1
        );
        assert_eq!(
            differences("", "0.1.0", &[]),
            ["its program did not answer --version"]
        );
        // A built-in course is in the program.
        let builtin = Spec {
            args: vec!["--course".into(), "builtin:campus-lot".into()],
            ..spec
        };
        assert!(files_read(&builtin).is_empty());
    }

    #[test]
    fn a_file_that_differs_there_is_named_and_copied_again() {
        const A: &str = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        const B: &str = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
        const C: &str = "0000000000000000000000000000000000000000000000000000000000000000";
        let here = [
            (PathBuf::from("/home/i/lot.yaml"), Some(A.to_owned())),
            (PathBuf::from("/home/i/l11"), Some(B.to_owned())),
        ];
        let v = "version: vehicle 0.1.0\n";
        let same = format!("{A}  /home/i/lot.yaml\n{B}  /home/i/l11\n{v}");
        assert!(differences(&same, "0.1.0", &here).is_empty());
        // Last week's student's program is still on the car.
        let old = format!("{A}  /home/i/lot.yaml\n{C}  /home/i/l11\n{v}");
        assert_eq!(
            differences(&old, "0.1.0", &here),
            ["/home/i/l11 differs from this machine's copy"]
        );
        assert_eq!(
            stale(&old, &here),
            [(
                PathBuf::from("/home/i/l11"),
                "differs from this machine's copy"
            )]
        );
        // A machine that gives no sum is not said to differ.
        assert!(stale(&format!("  /home/i/l11\n{v}"), &here).is_empty());
        let file = std::env::temp_dir().join(format!("ready-sum-{}", std::process::id()));
        std::fs::write(&file, "abc").unwrap();
        assert_eq!(
            local_sum(&file).as_deref(),
            Some("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad")
        );
        assert_eq!(local_sum(&file.join("nothing")), None);
    }
}
