//! A child on another machine, over ssh: how it is started (printing its
//! remote pid and clock first), signalled and stopped in steps.

use std::process::Stdio;
use std::time::Duration;

use nix::sys::signal::Signal;
use tokio::process::Command;

use super::signal_group;
use super::REMOTE_SIGNAL_TIMEOUT;

/// An ssh destination and the options to reach it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remote {
    /// `user@host` as ssh takes it.
    pub destination: String,
    /// Extra ssh options (`-p`, `-i`, `-o ...`), as separate arguments.
    pub options: Vec<String>,
}

/// The first line a remote child prints: its pid on the remote machine and
/// that machine's clock (Unix seconds), so the station knows the offset
/// before the node says anything.
pub(super) const REMOTE_PID_TAG: &str = "__station_remote_pid__";

/// `s` quoted for a POSIX shell.
#[must_use]
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

impl Remote {
    /// ssh arguments that run `program args` with `env` there, first
    /// printing the remote pid and clock, then replacing the shell with the
    /// program.
    pub(super) fn ssh_args(
        &self,
        program: &std::path::Path,
        args: &[String],
        env: &[(String, String)],
    ) -> Vec<String> {
        let mut cmd = format!("echo {REMOTE_PID_TAG} $$ $(date +%s.%N); exec env");
        for (k, v) in env {
            cmd.push(' ');
            cmd.push_str(&shell_quote(&format!("{k}={v}")));
        }
        cmd.push(' ');
        cmd.push_str(&shell_quote(&program.to_string_lossy()));
        for a in args {
            cmd.push(' ');
            cmd.push_str(&shell_quote(a));
        }
        let mut out = self.options.clone();
        out.extend([
            "-o".into(),
            "BatchMode=yes".into(),
            self.destination.clone(),
            "--".into(),
            cmd,
        ]);
        out
    }

    /// Send `sig` to the remote pid (best effort, bounded in time).
    pub(super) async fn signal(&self, pid: u32, sig: &str) {
        let mut cmd = Command::new("ssh");
        cmd.args(&self.options)
            .args([
                "-o",
                "BatchMode=yes",
                &self.destination,
                "--",
                &format!("kill -{sig} {pid}"),
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        if let Ok(mut c) = cmd.spawn() {
            let _ = tokio::time::timeout(REMOTE_SIGNAL_TIMEOUT, c.wait()).await;
        }
    }
}

/// A remote child's first line after its tag: its pid and, where the
/// remote `date` gave one, its clock in Unix seconds.
pub(super) fn remote_hello(rest: &str) -> Option<(u32, Option<f64>)> {
    let mut words = rest.split_whitespace();
    let pid = words.next()?.parse().ok()?;
    let clock = words.next().and_then(|c| c.parse::<f64>().ok());
    Some((pid, clock.filter(|c| c.is_finite() && *c > 0.0)))
}

/// This machine's clock, Unix seconds.
pub(super) fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// A remote clock `remote_s` less this station's `now_s`; none where this
/// station's own clock is unknown.
pub(super) fn clock_offset(remote_s: f64, now_s: f64) -> Option<f64> {
    (now_s > 0.0).then_some(remote_s - now_s)
}

/// The same steps for a child on another machine: the signals go to its
/// remote pid over ssh; the local ssh ends with it (and is killed if not).
pub(super) async fn stop_remote_in_steps(
    child: &mut tokio::process::Child,
    pid: u32,
    remote: &Remote,
    remote_pid: Option<u32>,
    ask_grace: Duration,
    term_grace: Duration,
) {
    if let Some(rpid) = remote_pid {
        for (sig, grace) in [("INT", ask_grace), ("TERM", term_grace)] {
            remote.signal(rpid, sig).await;
            if tokio::time::timeout(grace, child.wait()).await.is_ok() {
                signal_group(pid, Signal::SIGKILL);
                return;
            }
        }
        remote.signal(rpid, "KILL").await;
    }
    signal_group(pid, Signal::SIGKILL);
    let _ = child.wait().await;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_remote_hello_gives_the_pid_and_the_clock_where_date_gave_one() {
        assert_eq!(
            remote_hello(" 4242 1797589845.849011602"),
            Some((4242, Some(1_797_589_845.849_011_6)))
        );
        // An older station's hello, or a date without %N (busybox prints
        // it as is): the pid alone, no clock (a whole second is too coarse).
        assert_eq!(remote_hello(" 4242"), Some((4242, None)));
        assert_eq!(remote_hello(" 4242 1797589845.N"), Some((4242, None)));
        assert_eq!(remote_hello(" 4242 inf"), Some((4242, None)));
        assert_eq!(remote_hello(" x 1797589845.8"), None);
        assert_eq!(clock_offset(100.0, 103.25), Some(-3.25));
        assert_eq!(clock_offset(100.0, 0.0), None);
    }
}
