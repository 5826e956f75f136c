//! `station faults`: the in-process fault sweep with the loss target,
//! the TCP proxy, and the restart sweep on the real node path; each
//! prints its table and says whether every run was safe.

use std::path::PathBuf;

use crate::cli::FaultTool;

pub use crate::cli::SweepArgs as Sweep;

/// `station faults`: the sweep's table and, on the built-in lot with one
/// car per lane, the loss target's; false (exit 1) on any red-light
/// crossing or collision.
fn faults(sw: &Sweep) -> anyhow::Result<bool> {
    use crate::cli::SweepMode;
    use vehicle::faults;
    let course = match &sw.course {
        Some(p) => crate::course_cmd::load(p)?.1,
        None => waypoints::builtin::campus_lot(),
    };
    let opts = faults::SweepOptions {
        mode: sw.mode.map(|m| match m {
            SweepMode::Crosswalk => rsu::Mode::Crosswalk,
            SweepMode::FourWay => rsu::Mode::FourWay,
        }),
        cars_per_lane: sw.cars_per_lane as usize,
    };
    let started = std::time::Instant::now();
    let rows = faults::sweep_with(&course, sw.runs, sw.seed, opts)?;
    crate::emit(&format!(
        "course {:?}, {} car(s) per lane, {}\n{}",
        course.name,
        opts.cars_per_lane,
        sw.mode
            .map_or("crosswalk and four-way at random", |m| match m {
                SweepMode::Crosswalk => "crosswalk",
                SweepMode::FourWay => "four-way",
            }),
        faults::table(&rows)
    ));
    if sw.course.is_none() && sw.mode.is_none() && sw.cars_per_lane == 1 {
        // The loss target is the paper's: its lot, its one car per lane.
        let loss = faults::loss_target(&course, 0.3, 10)?;
        crate::emit(&format!("\n{}", faults::loss_table(0.3, &loss)));
    }
    crate::emit(&format!(
        "({} runs and their clean twins in {:.1} s)\n",
        sw.runs as usize * rows.len(),
        started.elapsed().as_secs_f64()
    ));
    let unsafe_runs = faults::unsafe_runs(&rows);
    if unsafe_runs > 0 {
        eprintln!("station faults: {unsafe_runs} red-light crossings or collisions");
    }
    Ok(unsafe_runs == 0)
}

/// `station faults [proxy | restarts]`.
///
/// # Errors
/// The sweep's, the proxy's, or a session's.
pub fn from_cli(sweep: &Sweep, tool: Option<FaultTool>) -> anyhow::Result<bool> {
    match tool {
        Some(FaultTool::Proxy {
            listen,
            to,
            mirror_pid,
            listen_ip,
            to_ip,
            mode,
        }) => crate::proxy::interactive(
            listen.zip(to),
            mirror_pid.zip(listen_ip.zip(to_ip)),
            mode,
            &mut std::io::stdout(),
        )
        .map(|()| true),
        Some(FaultTool::Restarts {
            scenarios,
            restarts,
            cars,
            bin_dir,
            log,
        }) => restart_sweep(
            &scenarios,
            restarts,
            cars,
            bin_dir,
            sweep.seed,
            log.as_deref(),
        ),
        None => faults(sweep),
    }
}

/// `station faults restarts`: one session per scenario, the table; false
/// (exit 1) on any red-light crossing.
fn restart_sweep(
    scenarios: &[String],
    restarts: u32,
    cars: bool,
    bin_dir: Option<PathBuf>,
    seed: u64,
    log: Option<&std::path::Path>,
) -> anyhow::Result<bool> {
    use crate::restart_sweep;
    use anyhow::Context as _;
    let programs = crate::launch::Programs::new(bin_dir);
    if let Some(path) = log {
        // Each session appends its part.
        std::fs::write(path, "")
            .with_context(|| format!("--log {}: cannot write it", path.display()))?;
    }
    let started = std::time::Instant::now();
    let mut rows = Vec::new();
    for (i, s) in scenarios.iter().enumerate() {
        rows.push(restart_sweep::run(
            s,
            &programs,
            restarts,
            cars,
            seed + i as u64,
            log,
        )?);
    }
    crate::emit(&restart_sweep::table(&rows));
    crate::emit(&format!(
        "({} sessions in {:.0} s)\n",
        rows.len(),
        started.elapsed().as_secs_f64()
    ));
    let crossings = restart_sweep::red_light_crossings(&rows);
    if crossings > 0 {
        eprintln!("station faults restarts: {crossings} red-light crossings");
    }
    Ok(crossings == 0)
}
