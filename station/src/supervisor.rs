//! The supervisor: starts each child process in its own process group,
//! streams its output, restarts it on failure with back-off and a limit,
//! and stops it in steps (ask, then SIGTERM, then SIGKILL) so nothing is
//! left behind.
//!
//! Each child has a task; the console reads one channel of [`Event`]s.

use std::collections::HashMap;
use std::os::unix::process::ExitStatusExt;
use std::path::PathBuf;
use std::process::Stdio;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use nix::sys::signal::{killpg, Signal};
use nix::unistd::Pid;
use tokio::io::{AsyncBufReadExt, BufReader};
use tokio::process::Command;
use tokio::sync::{mpsc, watch};

pub mod table;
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
/// First back-off after a failure: a child killed with -9 is back within
/// a second.
pub const FIRST_BACKOFF: Duration = Duration::from_millis(200);
/// The back-off doubles up to this.
pub const MAX_BACKOFF: Duration = Duration::from_secs(10);
/// A child that ran this long before it failed was not crash-looping: the
/// count of restarts in a row starts again (a node that fails once an hour
/// is restarted for ever, one that fails at once is given up).
pub const STABLE_RUN: Duration = Duration::from_secs(60);

/// When and how often to restart a child.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restart {
    /// Restart after a failure (non-zero exit or a signal).
    pub on_failure: bool,
    /// At most this many restarts in a row.
    pub max_restarts: u32,
    /// First back-off; it doubles after each restart.
    pub backoff: Duration,
    pub backoff_max: Duration,
    /// A run at least this long resets the count and the back-off.
    pub stable_after: Duration,
}

impl Default for Restart {
    fn default() -> Self {
        Self {
            on_failure: true,
            max_restarts: 5,
            backoff: FIRST_BACKOFF,
            backoff_max: MAX_BACKOFF,
            stable_after: STABLE_RUN,
        }
    }
}

/// What to do after a child ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// Leave it ended (it succeeded, or restarts are off).
    Done,
    /// It failed too often in a row.
    GiveUp,
    /// Start it again after `after`; this is restart number `attempt` in
    /// a row.
    RestartAfter { attempt: u32, after: Duration },
}

/// The restart rule as a pure type: fed each exit and how long the run
/// lasted, it says what to do. No processes, no clock.
#[derive(Debug, Clone, PartialEq)]
pub struct RestartPolicy {
    rule: Restart,
    in_a_row: u32,
    backoff: Duration,
}

impl RestartPolicy {
    #[must_use]
    pub fn new(rule: Restart) -> Self {
        Self {
            rule,
            in_a_row: 0,
            backoff: rule.backoff,
        }
    }

    /// A run of `ran_for` ended; `failed`: a non-zero exit or a signal.
    pub fn on_exit(&mut self, failed: bool, ran_for: Duration) -> Decision {
        if !(failed && self.rule.on_failure) {
            return Decision::Done;
        }
        if ran_for >= self.rule.stable_after {
            self.in_a_row = 0;
            self.backoff = self.rule.backoff;
        }
        if self.in_a_row >= self.rule.max_restarts {
            return Decision::GiveUp;
        }
        self.in_a_row += 1;
        let after = self.backoff;
        self.backoff = (self.backoff * 2).min(self.rule.backoff_max);
        Decision::RestartAfter {
            attempt: self.in_a_row,
            after,
        }
    }
}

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
const REMOTE_PID_TAG: &str = "__station_remote_pid__";

/// `s` quoted for a POSIX shell.
#[must_use]
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

impl Remote {
    /// ssh arguments that run `program args` with `env` there, first
    /// printing the remote pid and clock, then replacing the shell with the
    /// program.
    fn ssh_args(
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
    async fn signal(&self, pid: u32, sig: &str) {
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

fn send(events: &mpsc::UnboundedSender<Event>, name: &str, kind: EventKind) {
    let _ = events.send(Event {
        name: name.to_owned(),
        kind,
    });
}

/// Resolves once a stop is asked for (or the supervisor is gone).
async fn stopped(rx: &mut watch::Receiver<bool>) {
    loop {
        if *rx.borrow_and_update() {
            return;
        }
        if rx.changed().await.is_err() {
            return;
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

/// Forward a child's stdout and stderr lines as events; the handles end
/// at the pipes' end.
/// A remote child's first line after its tag: its pid and, where the
/// remote `date` gave one, its clock in Unix seconds.
fn remote_hello(rest: &str) -> Option<(u32, Option<f64>)> {
    let mut words = rest.split_whitespace();
    let pid = words.next()?.parse().ok()?;
    let clock = words.next().and_then(|c| c.parse::<f64>().ok());
    Some((pid, clock.filter(|c| c.is_finite() && *c > 0.0)))
}

/// This machine's clock, Unix seconds.
fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// A remote clock `remote_s` less this station's `now_s`; none where this
/// station's own clock is unknown.
fn clock_offset(remote_s: f64, now_s: f64) -> Option<f64> {
    (now_s > 0.0).then_some(remote_s - now_s)
}

fn stream_output(
    child: &mut tokio::process::Child,
    events: &mpsc::UnboundedSender<Event>,
    name: &str,
    remote_pid: &Arc<Mutex<Option<u32>>>,
) -> Vec<tokio::task::JoinHandle<()>> {
    let streams = [
        child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn tokio::io::AsyncRead + Unpin + Send>),
        child.stderr.take().map(|s| Box::new(s) as Box<_>),
    ];
    streams
        .into_iter()
        .flatten()
        .map(|stream| {
            let (events, name, remote_pid) =
                (events.clone(), name.to_owned(), Arc::clone(remote_pid));
            tokio::spawn(async move {
                let mut lines = BufReader::new(stream).lines();
                while let Ok(Some(line)) = lines.next_line().await {
                    if let Some((pid, clock)) =
                        line.strip_prefix(REMOTE_PID_TAG).and_then(remote_hello)
                    {
                        if let Ok(mut p) = remote_pid.lock() {
                            *p = Some(pid);
                        }
                        if let Some(offset_s) = clock.and_then(|c| clock_offset(c, unix_now())) {
                            send(&events, &name, EventKind::Clock { offset_s });
                        }
                        continue;
                    }
                    send(&events, &name, EventKind::Line(line));
                }
            })
        })
        .collect()
}

/// Ask, then insist, then end it: SIGINT, SIGTERM, SIGKILL to the whole
/// group, each after its grace.
async fn stop_in_steps(
    child: &mut tokio::process::Child,
    pid: u32,
    ask_grace: Duration,
    term_grace: Duration,
) {
    for (sig, grace) in [(Signal::SIGINT, ask_grace), (Signal::SIGTERM, term_grace)] {
        signal_group(pid, sig);
        if tokio::time::timeout(grace, child.wait()).await.is_ok() {
            break;
        }
    }
    signal_group(pid, Signal::SIGKILL);
    let _ = child.wait().await;
    // Whatever the leader left in its group goes too.
    signal_group(pid, Signal::SIGKILL);
}

/// The same steps for a child on another machine: the signals go to its
/// remote pid over ssh; the local ssh ends with it (and is killed if not).
async fn stop_remote_in_steps(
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

/// How `spec` is started: here, or over ssh; its output piped, in a
/// process group of its own, killed if dropped.
fn command(spec: &Spec) -> Command {
    let mut cmd = match &spec.remote {
        None => {
            let mut c = Command::new(&spec.program);
            c.args(&spec.args)
                .envs(spec.env.iter().cloned())
                // The node stops when this station is gone.
                .env(
                    ros_glue::node::SUPERVISOR_PID,
                    std::process::id().to_string(),
                );
            c
        }
        Some(r) => {
            // The remote node stops when this ssh's input ends: when
            // this station is gone, however it ended.
            let mut env = spec.env.clone();
            env.push((ros_glue::node::WATCH_STDIN.to_owned(), "1".to_owned()));
            let mut c = Command::new("ssh");
            c.args(r.ssh_args(&spec.program, &spec.args, &env));
            c
        }
    };
    cmd.stdin(if spec.remote.is_some() {
        Stdio::piped()
    } else {
        Stdio::null()
    })
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .process_group(0)
    .kill_on_drop(true);
    cmd
}

/// Say that `spec`'s program could not be started, and why.
fn failed_to_start(events: &mpsc::UnboundedSender<Event>, spec: &Spec, e: &std::io::Error) {
    let reason = format!("{}: {e}", spec.program.display());
    send(
        events,
        &spec.name,
        EventKind::State(State::FailedToStart { reason }),
    );
}

async fn supervise(
    spec: Spec,
    events: mpsc::UnboundedSender<Event>,
    mut stop: watch::Receiver<bool>,
    ask_grace: Duration,
    term_grace: Duration,
) {
    let name = spec.name.as_str();
    let mut policy = RestartPolicy::new(spec.restart);
    loop {
        send(&events, name, EventKind::State(State::Starting));
        let mut cmd = command(&spec);
        let Ok(mut child) = cmd.spawn().map_err(|e| failed_to_start(&events, &spec, &e)) else {
            return;
        };
        let pid = child.id().unwrap_or(0);
        // Held, never written, for as long as the child runs (a remote
        // child's lifeline: see above).
        let _lifeline = child.stdin.take();
        let started = tokio::time::Instant::now();
        send(&events, name, EventKind::State(State::Running { pid }));
        let remote_pid: Arc<Mutex<Option<u32>>> = Arc::default();
        let readers = stream_output(&mut child, &events, &spec.name, &remote_pid);
        let status = tokio::select! {
            status = child.wait() => status.ok(),
            () = stopped(&mut stop) => {
                send(&events, name, EventKind::State(State::Stopping));
                match &spec.remote {
                    None => stop_in_steps(&mut child, pid, ask_grace, term_grace).await,
                    Some(r) => {
                        let rpid = remote_pid.lock().ok().and_then(|p| *p);
                        stop_remote_in_steps(&mut child, pid, r, rpid, ask_grace, term_grace).await;
                    }
                }
                send(&events, name, EventKind::State(State::Stopped));
                return;
            }
        };
        let (code, signal) = status.map_or((None, None), |s| (s.code(), s.signal()));
        // Its group may hold children of its own: they end with it (and
        // close the pipes they share).
        signal_group(pid, Signal::SIGKILL);
        // Its last lines come before its exit.
        for r in readers {
            let _ = tokio::time::timeout(OUTPUT_DRAIN, r).await;
        }
        send(
            &events,
            name,
            EventKind::State(State::Exited { code, signal }),
        );
        let (attempt, after) = match policy.on_exit(code != Some(0), started.elapsed()) {
            Decision::Done => return,
            Decision::GiveUp => {
                send(&events, name, EventKind::State(State::GaveUp));
                return;
            }
            Decision::RestartAfter { attempt, after } => (attempt, after),
        };
        send(
            &events,
            name,
            EventKind::State(State::Restarting { attempt, after }),
        );
        tokio::select! {
            () = tokio::time::sleep(after) => {}
            () = stopped(&mut stop) => {
                send(&events, name, EventKind::State(State::Stopped));
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: Duration = Duration::from_secs(60);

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

    #[test]
    fn a_crash_loop_backs_off_doubling_and_is_given_up() {
        let mut p = RestartPolicy::new(Restart {
            max_restarts: 3,
            ..Restart::default()
        });
        let quick = Duration::from_millis(50);
        let decisions: Vec<Decision> = (0..5).map(|_| p.on_exit(true, quick)).collect();
        let ms = Duration::from_millis;
        assert_eq!(
            decisions,
            [
                Decision::RestartAfter {
                    attempt: 1,
                    after: ms(200)
                },
                Decision::RestartAfter {
                    attempt: 2,
                    after: ms(400)
                },
                Decision::RestartAfter {
                    attempt: 3,
                    after: ms(800)
                },
                Decision::GiveUp,
                Decision::GiveUp,
            ]
        );
    }

    #[test]
    fn a_node_that_fails_once_an_hour_is_restarted_for_ever() {
        let mut p = RestartPolicy::new(Restart::default());
        for _ in 0..24 {
            assert_eq!(
                p.on_exit(true, 60 * MIN),
                Decision::RestartAfter {
                    attempt: 1,
                    after: FIRST_BACKOFF
                }
            );
        }
    }

    #[test]
    fn the_back_off_is_capped_and_a_stable_run_resets_it() {
        let mut p = RestartPolicy::new(Restart {
            max_restarts: 100,
            ..Restart::default()
        });
        let mut last = Duration::ZERO;
        for _ in 0..20 {
            if let Decision::RestartAfter { after, .. } = p.on_exit(true, Duration::ZERO) {
                last = after;
            }
        }
        assert_eq!(last, MAX_BACKOFF);
        // Just short of stable: still counting.
        assert!(matches!(
            p.on_exit(true, STABLE_RUN.saturating_sub(Duration::from_millis(1))),
            Decision::RestartAfter { attempt: 21, .. }
        ));
        assert_eq!(
            p.on_exit(true, STABLE_RUN),
            Decision::RestartAfter {
                attempt: 1,
                after: FIRST_BACKOFF
            }
        );
    }

    #[test]
    fn success_or_restarts_off_ends_it() {
        let mut p = RestartPolicy::new(Restart::default());
        assert_eq!(p.on_exit(false, Duration::ZERO), Decision::Done);
        let mut off = RestartPolicy::new(Restart {
            on_failure: false,
            ..Restart::default()
        });
        assert_eq!(off.on_exit(true, Duration::ZERO), Decision::Done);
    }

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
