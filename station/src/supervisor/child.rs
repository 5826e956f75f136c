//! One child's task: started (here or over ssh), its output streamed as
//! events, restarted by its [`RestartPolicy`], and stopped in steps (ask,
//! then SIGTERM, then SIGKILL) so nothing is left behind.

use std::os::unix::process::ExitStatusExt;
use std::process::Stdio;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use nix::sys::signal::Signal;
use tokio::io::{AsyncBufReadExt, BufReader};
use tokio::process::Command;
use tokio::sync::{mpsc, watch};

use super::remote::{clock_offset, remote_hello, stop_remote_in_steps, unix_now, REMOTE_PID_TAG};
use super::restart::{Decision, RestartPolicy};
use super::{signal_group, Event, EventKind, Spec, State, OUTPUT_DRAIN};

pub(super) fn send(events: &mpsc::UnboundedSender<Event>, name: &str, kind: EventKind) {
    let _ = events.send(Event {
        name: name.to_owned(),
        kind,
    });
}

/// Resolves once a stop is asked for (or the supervisor is gone).
pub(super) async fn stopped(rx: &mut watch::Receiver<bool>) {
    loop {
        if *rx.borrow_and_update() {
            return;
        }
        if rx.changed().await.is_err() {
            return;
        }
    }
}

/// Forward a child's stdout and stderr lines as events; the handles end
/// at the pipes' end.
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

/// How `spec` is started: here, or over ssh; its output piped, in a
/// process group of its own, killed if dropped.
pub(super) fn command(spec: &Spec) -> Command {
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
pub(super) fn failed_to_start(
    events: &mpsc::UnboundedSender<Event>,
    spec: &Spec,
    e: &std::io::Error,
) {
    let reason = format!("{}: {e}", spec.program.display());
    send(
        events,
        &spec.name,
        EventKind::State(State::FailedToStart { reason }),
    );
}

pub(super) async fn supervise(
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
