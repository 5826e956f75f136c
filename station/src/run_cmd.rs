//! `station run SCENARIO`: the console's launcher without the screen, for
//! scripts and CI. Starts the scenario's processes under the supervisor,
//! shows a progress line, and when the simulation ends (or after
//! `--duration-s` on the real lot, or on Ctrl-C) stops everything and
//! prints a summary table.

use std::fmt::Write as _;
use std::time::Duration;

use anyhow::{anyhow, Context, Result};
use vehicle::plant::RunSummary;

use crate::launch::{Launch, Programs, SessionDir, SessionFiles};
use crate::session_bag::{BagTo, SessionBag};
use crate::supervisor::{EventKind, State, Supervisor, Table};

/// How long a real-lot session runs without `--duration-s`, or a simulated
/// one at most: an hour is longer than any class's drive.
pub const DEFAULT_LIMIT: Duration = Duration::from_secs(3600);
/// How often the spinner redraws.
const SPINNER_TICK: Duration = Duration::from_millis(200);

/// `station run SCENARIO` with its options; the summary.
///
/// # Errors
/// As [`run`].
pub fn from_cli(
    scenario: &str,
    session: crate::cli::SessionArgs,
    duration_s: Option<f64>,
) -> Result<String> {
    let bag = session.bag();
    let start = session.start();
    let programs = Programs::new(session.bin_dir);
    run(scenario, &programs, duration_s, true, &bag, &start)
}

/// Run `scenario` headless (see `station run --help`); its report.
///
/// # Errors
/// A launch that does not load, or a session that cannot start.
pub fn run(
    scenario: &str,
    programs: &Programs,
    duration_s: Option<f64>,
    progress: bool,
    bag_to: &BagTo,
    start: &crate::cli::Start,
) -> Result<String> {
    if let Some(d) = duration_s.filter(|d| !(d.is_finite() && *d > 0.0)) {
        return Err(anyhow!("--duration-s {d}: expected seconds, more than 0"));
    }
    start.use_a_master_here();
    let mut launch = Launch::load_changed(scenario, &start.changes)?;
    // The real lot signs: its key pair, made on the first start.
    if let Some(said) = launch.ensure_keys()? {
        eprintln!("{said}");
    }
    // The summary and the RSU's state file, removed when the session ends.
    let dir = SessionDir::new()?;
    // Every machine a node starts on over ssh, made ready first.
    crate::launch::ready::ready(
        &launch.processes(programs, &dir.files()),
        start.copy_to_remotes,
    )?;
    // The real lot's master, here: it outlives a restarted RSU.
    let _master = if launch.station_hosts_master() {
        ros_glue::master::start(true)?
    } else {
        None
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the runtime")?;
    let bag = bag_to.resolve(&launch.file.name);
    rt.block_on(session(
        &launch,
        programs,
        &dir.files(),
        duration_s,
        progress,
        bag,
    ))
}

/// Join ROS once the session's master answers and record the bag; `None`
/// when there is no master to join (a warning says so).
fn record(launch: &Launch, path: &std::path::Path) -> Option<SessionBag> {
    let addr = ros_glue::master::socket_addr(&ros_glue::master::master_uri()).ok()?;
    let started = std::time::Instant::now();
    while !ros_glue::master::answers(&addr) {
        if started.elapsed() > crate::console_cmd::MASTER_WAIT {
            eprintln!("no bag: no ROS master answered at {addr}");
            return None;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let joined = ros_glue::node::init("station", false)
        .and_then(|()| crate::console_cmd::start_bag(path, launch, &[]));
    match joined {
        Ok(b) => Some(b),
        Err(e) => {
            eprintln!("no bag: {e:#}");
            None
        }
    }
}

/// The simulator's summary, once it wrote one.
pub(crate) fn read_summary(path: Option<&std::path::Path>) -> Result<Option<RunSummary>> {
    let Some(path) = path else { return Ok(None) };
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .with_context(|| format!("the simulator's summary {}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("reading {}", path.display())),
    }
}

async fn session(
    launch: &Launch,
    programs: &Programs,
    files: &SessionFiles,
    duration_s: Option<f64>,
    progress: bool,
    bag: Option<std::path::PathBuf>,
) -> Result<String> {
    let specs = launch.processes(programs, files);
    let (mut sup, mut rx) = Supervisor::new();
    let bar = if progress {
        indicatif::ProgressBar::new_spinner()
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.enable_steady_tick(SPINNER_TICK);
    let mut children = Table::new(specs.iter().map(|s| s.name.clone()));
    sup.start_in_order(specs).await;
    let recorder = bag.map(|path| {
        let launch = launch.clone();
        tokio::task::spawn_blocking(move || record(&launch, &path))
    });
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .context("listening for SIGTERM")?;
    let has_sim = launch.file.sim.is_some();
    let deadline = tokio::time::sleep(duration_s.map_or(DEFAULT_LIMIT, Duration::from_secs_f64));
    tokio::pin!(deadline);
    let outcome: Result<()> = loop {
        tokio::select! {
            ev = rx.recv() => {
                let Some(ev) = ev else { break Ok(()) };
                let c = children.fold(&ev);
                match &ev.kind {
                    EventKind::Clock { offset_s } => bar.suspend(|| eprintln!("{}", clock_said(&ev.name, *offset_s))),
                    EventKind::State(s) => if let Some(end) = ended_by(&ev.name, s, &c.last_line) {
                        break end;
                    },
                    EventKind::Line(_) => {}
                }
                let line: Vec<String> = children.rows().iter().map(|r| format!("{}: {}", r.name, r.state_name())).collect();
                bar.set_message(line.join(" | "));
            }
            () = &mut deadline, if !has_sim || duration_s.is_some() => break Ok(()),
            _ = tokio::signal::ctrl_c() => break Ok(()),
            _ = term.recv() => break Ok(()),
        }
    };
    // Everything the run sent is in: the bag is finished before the nodes stop.
    let kept = match recorder {
        Some(r) => close_bag(r).await,
        None => None,
    };
    bar.finish_and_clear();
    sup.shutdown().await;
    // Drain the last states (stopped).
    while let Ok(ev) = rx.try_recv() {
        children.fold(&ev);
    }
    let out = report(launch, &children, files, kept.as_deref())?;
    outcome.map(|()| out)
}

/// Whether child `name` entering state `s` ends the run, and how: the
/// simulator's end ends it (well, if it exited 0), any child given up on
/// or never started fails it.
fn ended_by(name: &str, s: &State, last_line: &str) -> Option<Result<()>> {
    let failed = matches!(s, State::GaveUp | State::FailedToStart { .. });
    if name == "sim" && (failed || matches!(s, State::Exited { .. })) {
        return Some(match s {
            State::Exited { code: Some(0), .. } => Ok(()),
            other => Err(anyhow!(
                "the simulator ended: {other}; last line: {last_line}"
            )),
        });
    }
    failed.then(|| Err(anyhow!("{name}: {s}; last line: {last_line}")))
}

/// The session's bag finished, and what to say of it.
async fn close_bag(recorder: tokio::task::JoinHandle<Option<SessionBag>>) -> Option<String> {
    match recorder.await.ok().flatten().map(SessionBag::close)? {
        Ok(w) => Some(format!(
            "session kept in {} ({} messages)",
            w.path.display(),
            w.messages
        )),
        Err(e) => Some(format!("the session's bag: {e:#}")),
    }
}

/// What `station run` says of a remote node's clock as it starts.
fn clock_said(name: &str, offset_s: f64) -> String {
    let said = crate::clocks::concern(name, offset_s).map_or_else(String::new, |c| {
        format!(
            "; warning: {c}, and signed SPaT will be refused; {}",
            crate::clocks::ADVICE
        )
    });
    format!("{name}: its machine's clock is {offset_s:+.3} s from this station's{said}")
}

/// What the session says at its end: each process's final state and
/// restarts, each car's figures from the simulator's summary, and where
/// the session's bag went.
fn report(
    launch: &Launch,
    children: &Table,
    files: &SessionFiles,
    kept: Option<&str>,
) -> Result<String> {
    let mut out = String::new();
    let _ = writeln!(out, "scenario {}", launch.file.name);
    let _ = writeln!(
        out,
        "{:<10} {:<28} {:>8}",
        "process", "final state", "restarts"
    );
    for c in children.rows() {
        let _ = writeln!(
            out,
            "{:<10} {:<28} {:>8}",
            c.name,
            c.state_name(),
            c.restarts
        );
    }
    if let Some(summary) = read_summary(files.summary.as_deref())? {
        let _ = writeln!(
            out,
            "\n{:<8} {:<12} {:>8} {:>8} {:>6} {:>6} {:>8} {:>8} {:>8}",
            "car", "lane", "finished", "time s", "stops", "viol", "v m/s", "|a| run", "|a| win"
        );
        for c in &summary.cars {
            let _ = writeln!(
                out,
                "{:<8} {:<12} {:>8} {:>8.1} {:>6} {:>6} {:>8.2} {:>8.3} {:>8.3}",
                c.name,
                c.lane,
                c.finished,
                c.finished_s.unwrap_or(f64::NAN),
                c.stops,
                c.red_light_violations,
                c.avg_velocity_mps,
                c.abs_accel_run,
                c.abs_accel_window
            );
        }
    }
    if let Some(k) = kept {
        let _ = writeln!(out, "\n{k}");
    }
    Ok(out)
}
