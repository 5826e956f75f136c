//! `station faults restarts`: the real node path under restarts. A
//! simulated scenario runs as a session of real processes (the sim, the
//! rsu, the cars, under the supervisor as always); at random moments the
//! sweep ends the rsu's process (`kill -9`, or the XML-RPC `shutdown` that
//! `rosnode kill` sends, in turn) and, with `--cars`, now and then a car's,
//! and the supervisor starts it again. The simulator's own light judges
//! every crossing; the table counts them with the other faults' columns.
//!
//! Unlike the in-process sweep's "RSU restarts", this is a new process, a
//! new publisher, ROS time to pick up and subscribers to reconnect: the
//! path on which a restarted RSU once published the light at its t = 0.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use vehicle::plant::RunSummary;

use crate::launch::{Launch, Programs, SessionDir};
use crate::supervisor::{EventKind, State, Supervisor};

/// Wall time between one node's return and the next restart: long enough
/// for the cars to hear the new RSU, short enough to land anywhere in the
/// cycle (at ×10 it is 4 to 25 s of the light's time).
const GAP_S: (f64, f64) = (0.4, 2.5);
/// Every this many restarts, a car's node instead of the rsu (`--cars`).
const CAR_EVERY: u32 = 5;
/// After the last restart, the run goes on this long (wall) before the
/// session is stopped (the simulator then writes what it judged).
const SETTLE: Duration = Duration::from_secs(3);
/// How many tenths of the light's cycle the kills are reported in.
const BINS: usize = 10;

/// How a node was ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    Kill9,
    Shutdown,
}

/// One session's sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub scenario: String,
    pub mode: rsu::Mode,
    pub rsu_restarts: u32,
    pub car_restarts: u32,
    /// Kills per tenth of the cycle (where in the cycle they fell).
    pub cycle_bins: [u32; BINS],
    pub summary: RunSummary,
    /// Each red-light entry the simulator logged, with the last node ended
    /// before it and how long before (wall): what to look at first.
    pub crossings: Vec<String>,
}

impl Outcome {
    #[must_use]
    pub fn red_light_crossings(&self) -> u32 {
        self.summary
            .cars
            .iter()
            .map(|c| c.red_light_violations)
            .sum()
    }
}

/// Run `scenario` (a simulated one) with `restarts` restarts.
pub fn run(
    scenario: &str,
    programs: &Programs,
    restarts: u32,
    cars: bool,
    seed: u64,
    log: Option<&std::path::Path>,
) -> Result<Outcome> {
    let mut launch = Launch::load(scenario)?;
    // A broadcast's PKI (the sim's own), made or renewed.
    launch.ensure_keys()?;
    let Some(sim) = launch.file.sim.clone() else {
        return Err(anyhow!(
            "{scenario}: the restart sweep needs a simulated scenario (its simulator judges the crossings)"
        ));
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the runtime")?;
    let dir = SessionDir::new()?;
    let files = dir.files();
    let mut specs = launch.processes(programs, &files);
    sweep_specs(&mut specs, restarts, sim.speed_factor, log.is_some());
    let car_names: Vec<String> = launch
        .file
        .vehicles
        .iter()
        .filter(|v| v.start)
        .map(|v| v.name.clone())
        .collect();
    let cycle_s = rsu::SignalPlan::new(launch.plan.clone())
        .ok()
        .and_then(|p| rsu::Controller::new(p, Duration::ZERO).cycle())
        .map_or(1.0, |c| c.as_secs_f64());
    let mut sweep = Sweep {
        rng: Xoshiro256PlusPlus::seed_from_u64(seed),
        pids: HashMap::new(),
        started: None,
        speed: sim.speed_factor,
        cycle_s,
        bins: [0; BINS],
        rsu_restarts: 0,
        car_restarts: 0,
        last_end: None,
        crossings: Vec::new(),
        sim_said: String::new(),
        log: match log {
            Some(path) => Some(std::io::BufWriter::new(
                std::fs::OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(path)
                    .with_context(|| format!("--log {}: cannot write it", path.display()))?,
            )),
            None => None,
        },
        t0: Instant::now(),
    };
    sweep.note("sweep", &format!("{scenario}, seed {seed}"));
    rt.block_on(sweep.session(specs, restarts, cars.then_some(&car_names[..])))?;
    let summary = crate::run_cmd::read_summary(files.summary.as_deref())?
        .ok_or_else(|| anyhow!("the simulator wrote no summary"))?;
    Ok(Outcome {
        scenario: launch.file.name.clone(),
        mode: launch.file.light.mode,
        rsu_restarts: sweep.rsu_restarts,
        car_restarts: sweep.car_restarts,
        cycle_bins: sweep.bins,
        summary,
        crossings: sweep.crossings,
    })
}

/// The session's specs made for the sweep: the simulator runs laps
/// without end (a bound only: the sweep stops the session after its last
/// restart) and says at info when it starts; every other node is
/// restarted every time, and with a log logs at info too.
fn sweep_specs(specs: &mut [crate::supervisor::Spec], restarts: u32, speed_factor: f64, log: bool) {
    let sim_s = (f64::from(restarts) * (GAP_S.1 + 2.0) + 60.0) * speed_factor;
    for s in specs {
        if s.name == "sim" {
            set_arg(&mut s.args, "--laps", "1000");
            s.args.push(format!("--max-s={sim_s}"));
            // Its "simulation running" line starts the sweep's clock.
            s.env.push(("RUST_LOG".into(), "info".into()));
        } else {
            if log {
                // Every node's reasons (the cars' advisories) in the log.
                s.env.push(("RUST_LOG".into(), "info".into()));
            }
            // Restarted every time: each run lasts a second or more.
            s.restart.max_restarts = u32::MAX;
            s.restart.stable_after = Duration::from_millis(300);
        }
    }
}

/// Replace `flag`'s value in `args` (`--flag VALUE` or `--flag=VALUE`).
fn set_arg(args: &mut Vec<String>, flag: &str, value: &str) {
    if let Some(i) = args.iter().position(|a| a == flag) {
        if i + 1 < args.len() {
            value.clone_into(&mut args[i + 1]);
            return;
        }
    }
    let eq = format!("{flag}=");
    args.retain(|a| !a.starts_with(&eq));
    args.push(format!("{flag}={value}"));
}

struct Sweep {
    rng: Xoshiro256PlusPlus,
    pids: HashMap<String, u32>,
    /// When the simulation began (its "simulation running").
    started: Option<Instant>,
    speed: f64,
    cycle_s: f64,
    bins: [u32; BINS],
    rsu_restarts: u32,
    car_restarts: u32,
    /// The last node ended: its name, how, and when.
    last_end: Option<(String, How, Instant)>,
    crossings: Vec<String>,
    /// The simulator's last line: what an error of it says it ended on.
    sim_said: String,
    /// Every node's lines and states, with wall time (`--log`).
    log: Option<std::io::BufWriter<std::fs::File>>,
    t0: Instant,
}

impl Sweep {
    /// Write what happened to the log, if one is kept.
    fn note(&mut self, name: &str, what: &dyn std::fmt::Display) {
        use std::io::Write as _;
        if let Some(w) = &mut self.log {
            let t = self.t0.elapsed().as_secs_f64();
            if writeln!(w, "{t:9.3} {name}: {what}").is_err() {
                tracing::warn!("the sweep's log could not be written: it is left off");
                self.log = None;
            }
        }
    }

    /// The simulator said a car entered on red: keep it with the last end.
    fn crossed(&mut self, line: &str) {
        let after = self.last_end.as_ref().map_or_else(
            || "before any restart".to_owned(),
            |(name, how, at)| {
                let how = match how {
                    How::Kill9 => "kill -9",
                    How::Shutdown => "shutdown",
                };
                format!(
                    "{:.2} s (wall) after the {how} of {name}",
                    at.elapsed().as_secs_f64()
                )
            },
        );
        self.crossings.push(format!("{}; {after}", line.trim()));
    }

    fn gap(&mut self) -> Duration {
        Duration::from_secs_f64(self.rng.random_range(GAP_S.0..GAP_S.1))
    }

    async fn session(
        &mut self,
        specs: Vec<crate::supervisor::Spec>,
        restarts: u32,
        cars: Option<&[String]>,
    ) -> Result<()> {
        let (mut sup, mut rx) = Supervisor::new();
        sup.start_in_order(specs).await;
        let mut next = tokio::time::Instant::now() + Duration::from_secs(3600);
        let mut done = 0u32;
        let settle = tokio::time::sleep(Duration::from_secs(24 * 3600));
        tokio::pin!(settle);
        let outcome = loop {
            tokio::select! {
                ev = rx.recv() => {
                    let Some(ev) = ev else { break Ok(()) };
                    match &ev.kind {
                        EventKind::Line(l) => {
                            self.note(&ev.name, l);
                            if ev.name == "sim" {
                                l.trim().clone_into(&mut self.sim_said);
                            }
                        }
                        EventKind::State(st) => self.note(&ev.name, st),
                        EventKind::Clock { offset_s } => self.note(&ev.name, &format!("clock offset {offset_s:+.3} s")),
                    }
                    match ev.kind {
                        EventKind::Line(l) if ev.name == "sim" && l.contains("simulation running") && self.started.is_none() => {
                            self.started = Some(Instant::now());
                            next = tokio::time::Instant::now() + self.gap();
                        }
                        EventKind::Line(l) if ev.name == "sim" && l.contains("entered the crossing zone on red") => self.crossed(&l),
                        EventKind::State(State::Running { pid }) => { self.pids.insert(ev.name, pid); }
                        EventKind::State(s) if ev.name == "sim" && matches!(s, State::Exited { .. } | State::GaveUp | State::FailedToStart { .. }) => {
                            break match s {
                                State::Exited { code: Some(0), .. } => Ok(()),
                                other => Err(anyhow!("the simulator ended: {other}; its last line: {}", self.sim_said)),
                            };
                        }
                        EventKind::State(State::GaveUp | State::FailedToStart { .. }) => {
                            break Err(anyhow!("{} could not be kept running", ev.name));
                        }
                        EventKind::State(_) => { self.pids.remove(&ev.name); }
                        EventKind::Line(_) | EventKind::Clock { .. } => {}
                    }
                }
                () = &mut settle, if done == restarts => break Ok(()),
                () = tokio::time::sleep_until(next), if done < restarts => {
                    let target = match cars {
                        Some(c) if !c.is_empty() && (done + 1).is_multiple_of(CAR_EVERY) => c[(done / CAR_EVERY) as usize % c.len()].clone(),
                        _ => "rsu".to_owned(),
                    };
                    let how = if done.is_multiple_of(2) { How::Kill9 } else { How::Shutdown };
                    if self.end(&target, how).await {
                        done += 1;
                        if done == restarts {
                            settle.as_mut().reset(tokio::time::Instant::now() + SETTLE);
                        }
                        if target == "rsu" { self.rsu_restarts += 1 } else { self.car_restarts += 1 }
                        next = tokio::time::Instant::now() + self.gap();
                    } else {
                        // Not up yet (still restarting): look again soon.
                        next = tokio::time::Instant::now() + Duration::from_millis(100);
                    }
                }
            }
        };
        // The simulator, asked to stop, writes its summary.
        sup.shutdown().await;
        outcome
    }

    /// End `name`'s process now; whether it was running and was ended. A
    /// shutdown the node did not take (it has not yet registered, and the
    /// master still names the one before it) is tried again later.
    async fn end(&mut self, name: &str, how: How) -> bool {
        let Some(pid) = self.pids.remove(name) else {
            return false;
        };
        match how {
            How::Kill9 => {
                if let Ok(p) = i32::try_from(pid) {
                    let _ = nix::sys::signal::kill(
                        nix::unistd::Pid::from_raw(p),
                        nix::sys::signal::Signal::SIGKILL,
                    );
                }
            }
            How::Shutdown => {
                let node = format!("/{name}");
                let sent = tokio::task::spawn_blocking(move || shutdown(&node)).await;
                if let Ok(Err(e)) | Err(e) = sent.map_err(anyhow::Error::from) {
                    self.note("sweep", &format!("shutdown of {name} not taken: {e:#}"));
                    self.pids.insert(name.to_owned(), pid);
                    return false;
                }
            }
        }
        if let Some(t0) = self.started {
            let t = t0.elapsed().as_secs_f64() * self.speed;
            let bin = ((t % self.cycle_s) / self.cycle_s * BINS as f64) as usize;
            self.bins[bin.min(BINS - 1)] += 1;
        }
        self.last_end = Some((name.to_owned(), how, Instant::now()));
        self.note("sweep", &format!("ended {name} by {how:?}"));
        true
    }
}

/// What `rosnode kill NODE` does: look the node up, call its `shutdown`.
fn shutdown(node: &str) -> Result<()> {
    let uri = ros_glue::master::master_uri();
    let master = rosrust::api::Master::new(&uri, "/station_restart_sweep", "http://127.0.0.1:0/")
        .map_err(|e| anyhow!("the master at {uri}: {e}"))?;
    let api = master
        .lookup_node(node)
        .map_err(|e| anyhow!("looking up {node}: {e}"))?;
    let url: ros_glue::xml_rpc::Url = api
        .parse()
        .map_err(|e| anyhow!("{node}'s API {api:?}: {e:?}"))?;
    let answer: Result<(i32, String, i32), _> = ros_glue::xml_rpc::call(
        &url,
        "shutdown",
        ("/station_restart_sweep", "station faults restarts"),
    )
    .map_err(|e| anyhow!("shutdown of {node}: {e:?}"))?;
    answer.map_err(|f| anyhow!("shutdown of {node} refused: {f:?}"))?;
    Ok(())
}

/// The restarts' verdict: every red-light crossing of every session (0 is
/// the only pass).
#[must_use]
pub fn red_light_crossings(rows: &[Outcome]) -> u32 {
    rows.iter().map(Outcome::red_light_crossings).sum()
}

/// The sweep's rows, with the fault sweep's columns.
#[must_use]
pub fn table(rows: &[Outcome]) -> String {
    let mut s = String::from(
        "fault (real processes)        restarts  red crossings  stops/car  ∫|a|dt/car (m/s)  kills per tenth of the cycle\n",
    );
    for r in rows {
        let n = r.summary.cars.len().max(1) as f64;
        let stops: u32 = r.summary.cars.iter().map(|c| c.stops).sum();
        let abs: f64 = r.summary.cars.iter().map(|c| c.abs_accel_run).sum();
        let bins: Vec<String> = r.cycle_bins.iter().map(ToString::to_string).collect();
        let _ = writeln!(
            s,
            "{:<29} {:>8}  {:>13}  {:>9.2}  {:>16.2}  {}",
            format!("{} ({})", "node restarts", r.mode),
            format!("{}+{}", r.rsu_restarts, r.car_restarts),
            r.red_light_crossings(),
            f64::from(stops) / n,
            abs / n,
            bins.join(" ")
        );
    }
    s.push_str("(restarts: the rsu's + the cars'; each ended by kill -9 or by the XML-RPC shutdown of rosnode kill, in turn)\n");
    for r in rows {
        for c in &r.crossings {
            let _ = writeln!(s, "red crossing ({}): {c}", r.mode);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flag_is_replaced_where_it_is_or_added() {
        let mut a = vec!["--laps".into(), "2".into(), "--x".into()];
        set_arg(&mut a, "--laps", "1000");
        assert_eq!(a, ["--laps", "1000", "--x"]);
        let mut b = vec!["--laps=2".into()];
        set_arg(&mut b, "--laps", "7");
        assert_eq!(b, ["--laps=7"]);
    }
}
