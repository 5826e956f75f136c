//! The supervisor: starts each child process in its own process group,
//! streams its output, restarts it on failure with back-off and a limit,
//! and stops it in steps (ask, then SIGTERM, then SIGKILL) so nothing is
//! left behind.
//!
//! Each child has a task (`child`); the console reads one channel of
//! [`Event`]s. The restart rule is `restart`, a child over ssh `remote`,
//! and `table` folds the events into the process table.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Duration;

use nix::sys::signal::{killpg, Signal};
use nix::unistd::Pid;
use tokio::sync::{mpsc, watch};

use child::supervise;

mod child;
mod remote;
mod restart;
pub mod table;
pub use remote::{shell_quote, Remote};
pub use restart::{Decision, Restart, RestartPolicy, FIRST_BACKOFF, MAX_BACKOFF, STABLE_RUN};
pub use table::{Row, Table};

/// After asking a child to stop (SIGINT, as Ctrl-C would), how long it has
/// to shut down cleanly: a ROS node unregisters from the master in well
/// under a second.
pub const ASK_GRACE: Duration = Duration::from_secs(2);
/// After SIGTERM, how long before SIGKILL: enough to flush a log or a
/// journal, not enough to keep the operator waiting.
pub const TERM_GRACE: Duration = Duration::from_secs(2);

/// How long to wait, after a child exits, for the rest of its output.
pub const OUTPUT_DRAIN: Duration = Duration::from_secs(1);
/// How long an ssh that signals a remote child may take before it is
/// given up: a LAN answers in well under a second.
pub const REMOTE_SIGNAL_TIMEOUT: Duration = Duration::from_secs(5);
/// One process to supervise.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub name: String,
    pub program: PathBuf,
    pub args: Vec<String>,
    pub env: Vec<(String, String)>,
    pub restart: Restart,
    /// Run it on another machine over ssh (key-based, never a password).
    pub remote: Option<Remote>,
}

/// A child's state, as the console shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum State {
    Starting,
    Running {
        pid: u32,
    },
    /// Ended by itself: its exit code, or the signal that killed it.
    Exited {
        code: Option<i32>,
        signal: Option<i32>,
    },
    /// Waiting `after` before restart number `attempt`.
    Restarting {
        attempt: u32,
        after: Duration,
    },
    Stopping,
    Stopped,
    /// It failed more often than the restart limit allows.
    GaveUp,
    /// It could not be started at all.
    FailedToStart {
        reason: String,
    },
}

impl std::fmt::Display for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Starting => f.write_str("starting"),
            Self::Running { pid } => write!(f, "running (pid {pid})"),
            Self::Exited { code: Some(c), .. } => write!(f, "exited {c}"),
            Self::Exited { signal, .. } => write!(f, "killed by signal {}", signal.unwrap_or(0)),
            Self::Restarting { attempt, .. } => write!(f, "restarting (#{attempt})"),
            Self::Stopping => f.write_str("stopping"),
            Self::Stopped => f.write_str("stopped"),
            Self::GaveUp => f.write_str("gave up"),
            Self::FailedToStart { reason } => write!(f, "failed to start: {reason}"),
        }
    }
}

/// The longest the rest of a session waits for its master to answer once
/// the first process (which may host it) started; then they start anyway,
/// and each says what it cannot reach.
pub const MASTER_WAIT: Duration = Duration::from_secs(10);

/// Wait until the master at `uri` accepts connections, or `within` has
/// passed: whether it answered.
pub async fn master_answers(uri: &str, within: Duration) -> bool {
    let Ok(addr) = ros_glue::master::socket_addr(uri) else {
        return false;
    };
    let deadline = tokio::time::Instant::now() + within;
    loop {
        let probe = tokio::net::TcpStream::connect(addr);
        if matches!(
            tokio::time::timeout(Duration::from_millis(300), probe).await,
            Ok(Ok(_))
        ) {
            return true;
        }
        if tokio::time::Instant::now() >= deadline {
            return false;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// What a child did.
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    State(State),
    /// A line it wrote (stdout or stderr).
    Line(String),
    /// A remote child's machine told its clock as the child started: that
    /// clock less this station's, s (the ssh's one-way delay, a few ms on
    /// a LAN, is in it).
    Clock {
        offset_s: f64,
    },
}

/// An event of the child named `name`.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub name: String,
    pub kind: EventKind,
}

/// Supervises children; stop them all with [`Supervisor::shutdown`].
#[derive(Debug)]
pub struct Supervisor {
    events: mpsc::UnboundedSender<Event>,
    children: HashMap<String, (watch::Sender<bool>, tokio::task::JoinHandle<()>)>,
    ask_grace: Duration,
    term_grace: Duration,
}

impl Supervisor {
    /// A supervisor and the channel its events arrive on.
    #[must_use]
    pub fn new() -> (Self, mpsc::UnboundedReceiver<Event>) {
        Self::with_graces(ASK_GRACE, TERM_GRACE)
    }

    /// As [`new`](Self::new), with other grace periods (tests).
    #[must_use]
    pub fn with_graces(
        ask_grace: Duration,
        term_grace: Duration,
    ) -> (Self, mpsc::UnboundedReceiver<Event>) {
        let (tx, rx) = mpsc::unbounded_channel();
        (
            Self {
                events: tx,
                children: HashMap::new(),
                ask_grace,
                term_grace,
            },
            rx,
        )
    }

    /// Start supervising `spec`.
    pub fn start(&mut self, spec: Spec) {
        let (stop_tx, stop_rx) = watch::channel(false);
        let name = spec.name.clone();
        let task = tokio::spawn(supervise(
            spec,
            self.events.clone(),
            stop_rx,
            self.ask_grace,
            self.term_grace,
        ));
        self.children.insert(name, (stop_tx, task));
    }

    /// Start a session's processes: the first (which may host the master),
    /// then, once the master answers (at most [`MASTER_WAIT`]), the rest.
    pub async fn start_in_order(&mut self, specs: Vec<Spec>) {
        let mut specs = specs.into_iter();
        if let Some(first) = specs.next() {
            let uri = first
                .env
                .iter()
                .find(|(k, _)| k == "ROS_MASTER_URI")
                .map_or_else(ros_glue::master::master_uri, |(_, v)| v.clone());
            self.start(first);
            if !master_answers(&uri, MASTER_WAIT).await {
                tracing::warn!(
                    uri,
                    "the session's master does not answer: starting the others anyway"
                );
            }
        }
        for s in specs {
            self.start(s);
        }
    }

    /// Stop every child in steps and wait until all have ended.
    pub async fn shutdown(&mut self) {
        for (stop, _) in self.children.values() {
            let _ = stop.send(true);
        }
        for (_, (_, task)) in self.children.drain() {
            let _ = task.await;
        }
    }
}

/// Signal a child's whole process group; a group already gone is fine.
/// Never group 0 or 1: `killpg(0)` is our own group, and a pid we do not
/// know must not become one.
fn signal_group(pid: u32, sig: Signal) {
    if let Ok(pid) = i32::try_from(pid) {
        if pid > 1 {
            let _ = killpg(Pid::from_raw(pid), sig);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nix::sys::signal::Signal;
    use nix::unistd::Pid;

    fn sh(name: &str, script: &str, restart: Restart) -> Spec {
        Spec {
            name: name.into(),
            program: "/bin/sh".into(),
            args: vec!["-c".into(), script.into()],
            env: Vec::new(),
            restart,
            remote: None,
        }
    }

    /// Events until `pred` holds for one (or `limit` passes).
    async fn until(
        rx: &mut mpsc::UnboundedReceiver<Event>,
        limit: Duration,
        pred: impl Fn(&Event) -> bool,
    ) -> Vec<Event> {
        let mut seen = Vec::new();
        let _ = tokio::time::timeout(limit, async {
            while let Some(e) = rx.recv().await {
                let done = pred(&e);
                seen.push(e);
                if done {
                    break;
                }
            }
        })
        .await;
        seen
    }

    fn alive(pid: u32) -> bool {
        nix::sys::signal::kill(Pid::from_raw(i32::try_from(pid).unwrap()), None).is_ok()
    }

    /// Live (not zombie) processes of process group `pgid`, from /proc.
    fn group_alive(pgid: u32) -> bool {
        std::fs::read_dir("/proc")
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| {
                let stat = std::fs::read_to_string(e.path().join("stat")).unwrap_or_default();
                let Some((_, rest)) = stat.rsplit_once(')') else {
                    return false;
                };
                let f: Vec<&str> = rest.split_whitespace().collect();
                // state is field 3, pgrp field 5 (1-based): 0 and 2 after ')'.
                f.len() > 2 && f[0] != "Z" && f[2] == pgid.to_string()
            })
    }

    #[tokio::test]
    async fn a_crashing_child_is_restarted_with_backoff_then_given_up() {
        let (mut sup, mut rx) = Supervisor::new();
        let restart = Restart {
            max_restarts: 2,
            backoff: Duration::from_millis(20),
            ..Restart::default()
        };
        sup.start(sh("crash", "echo boom; exit 3", restart));
        let seen = until(&mut rx, Duration::from_secs(10), |e| {
            e.kind == EventKind::State(State::GaveUp)
        })
        .await;
        let states: Vec<&State> = seen
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::State(s) => Some(s),
                EventKind::Line(_) | EventKind::Clock { .. } => None,
            })
            .collect();
        let exits = states
            .iter()
            .filter(|s| matches!(s, State::Exited { code: Some(3), .. }))
            .count();
        assert_eq!(exits, 3, "one run and two restarts: {states:?}");
        let backoffs: Vec<Duration> = states
            .iter()
            .filter_map(|s| match s {
                State::Restarting { after, .. } => Some(*after),
                _ => None,
            })
            .collect();
        assert_eq!(
            backoffs,
            [Duration::from_millis(20), Duration::from_millis(40)]
        );
        assert_eq!(
            seen.iter()
                .filter(|e| e.kind == EventKind::Line("boom".into()))
                .count(),
            3
        );
        assert_eq!(states.last(), Some(&&State::GaveUp));
    }

    #[tokio::test]
    async fn a_child_killed_with_9_is_restarted_after_the_first_backoff() {
        let (mut sup, mut rx) = Supervisor::new();
        sup.start(sh("sleeper", "sleep 30", Restart::default()));
        let seen = until(&mut rx, Duration::from_secs(5), |e| {
            matches!(e.kind, EventKind::State(State::Running { .. }))
        })
        .await;
        let Some(EventKind::State(State::Running { pid })) = seen.last().map(|e| e.kind.clone())
        else {
            panic!("{seen:?}")
        };
        nix::sys::signal::kill(Pid::from_raw(i32::try_from(pid).unwrap()), Signal::SIGKILL)
            .unwrap();
        let seen = until(&mut rx, Duration::from_secs(5), |e| {
            matches!(e.kind, EventKind::State(State::Running { .. }))
        })
        .await;
        assert!(
            seen.iter().any(|e| e.kind
                == EventKind::State(State::Exited {
                    code: None,
                    signal: Some(9)
                })),
            "{seen:?}"
        );
        let Some(EventKind::State(State::Running { pid: again })) =
            seen.last().map(|e| e.kind.clone())
        else {
            panic!("{seen:?}")
        };
        assert_ne!(pid, again);
        assert!(
            seen.iter().any(|e| e.kind
                == EventKind::State(State::Restarting {
                    attempt: 1,
                    after: FIRST_BACKOFF
                })),
            "restarted after the first back-off: {seen:?}"
        );
        sup.shutdown().await;
        assert!(!alive(again));
    }

    #[tokio::test]
    async fn shutdown_escalates_past_a_child_that_ignores_sigint_and_sigterm() {
        let (mut sup, mut rx) =
            Supervisor::with_graces(Duration::from_millis(200), Duration::from_millis(200));
        // The shell and its own child `sleep` ignore both polite signals.
        sup.start(sh(
            "stubborn",
            "trap '' INT TERM; sleep 30 & while true; do sleep 0.05; done",
            Restart::default(),
        ));
        let seen = until(&mut rx, Duration::from_secs(5), |e| {
            matches!(e.kind, EventKind::State(State::Running { .. }))
        })
        .await;
        let Some(EventKind::State(State::Running { pid })) = seen.last().map(|e| e.kind.clone())
        else {
            panic!("{seen:?}")
        };
        tokio::time::sleep(Duration::from_millis(100)).await;
        let t = std::time::Instant::now();
        sup.shutdown().await;
        let took = t.elapsed();
        assert!(
            took >= Duration::from_millis(400),
            "waited both graces: {took:?}"
        );
        assert!(
            !alive(pid) && !group_alive(pid),
            "nothing of the group is left"
        );
        let rest = until(&mut rx, Duration::from_millis(200), |e| {
            e.kind == EventKind::State(State::Stopped)
        })
        .await;
        assert!(
            rest.iter()
                .any(|e| e.kind == EventKind::State(State::Stopped)),
            "{rest:?}"
        );
    }

    /// Whether this process ignores SIGINT (a shell starting us in the
    /// background does that, and children inherit it: a shell cannot even
    /// trap a signal ignored on entry).
    fn sigint_ignored() -> bool {
        let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
        status
            .lines()
            .find_map(|l| l.strip_prefix("SigIgn:"))
            .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
            .is_some_and(|mask| mask & (1 << (libc_sigint() - 1)) != 0)
    }

    fn libc_sigint() -> u32 {
        Signal::SIGINT as u32
    }

    #[tokio::test]
    async fn a_child_that_stops_when_asked_is_not_signalled_further() {
        let (mut sup, mut rx) =
            Supervisor::with_graces(Duration::from_secs(2), Duration::from_secs(2));
        sup.start(sh(
            "polite",
            "trap 'echo bye; exit 0' INT TERM; while true; do sleep 0.05; done",
            Restart::default(),
        ));
        let _ = until(&mut rx, Duration::from_secs(5), |e| {
            matches!(e.kind, EventKind::State(State::Running { .. }))
        })
        .await;
        tokio::time::sleep(Duration::from_millis(100)).await;
        let t = std::time::Instant::now();
        sup.shutdown().await;
        let took = t.elapsed();
        if sigint_ignored() {
            // Asking cannot reach it here: it must stop at SIGTERM, not KILL.
            assert!(
                took >= Duration::from_secs(2) && took < Duration::from_secs(3),
                "stopped at SIGTERM: {took:?}"
            );
        } else {
            assert!(
                took < Duration::from_secs(1),
                "stopped at the ask: {took:?}"
            );
        }
        let rest = until(&mut rx, Duration::from_millis(300), |e| {
            e.kind == EventKind::State(State::Stopped)
        })
        .await;
        assert!(
            rest.iter().any(|e| e.kind == EventKind::Line("bye".into())),
            "{rest:?}"
        );
    }

    #[tokio::test]
    async fn a_missing_program_is_reported() {
        let (mut sup, mut rx) = Supervisor::new();
        let mut spec = sh("ghost", "true", Restart::default());
        spec.program = "/nonexistent/program".into();
        sup.start(spec);
        let seen = until(&mut rx, Duration::from_secs(5), |e| {
            matches!(e.kind, EventKind::State(State::FailedToStart { .. }))
        })
        .await;
        assert!(
            matches!(&seen.last().unwrap().kind, EventKind::State(State::FailedToStart { reason }) if reason.starts_with("/nonexistent/program: ")),
            "{seen:?}"
        );
    }
}
