//! `station faults`: the in-process fault sweep with the loss target,
//! the TCP proxy, and the restart sweep on the real node path; each
//! prints its table and says whether every run was safe.

use std::path::PathBuf;

use crate::cli::FaultTool;

/// `station faults`: the sweep's table and the loss target's; false
/// (exit 1) on any red-light crossing or collision.
fn faults(runs: u32, seed: u64) -> anyhow::Result<bool> {
    use vehicle::faults;
    let course = waypoints::builtin::campus_lot();
    let started = std::time::Instant::now();
    let rows = faults::sweep(&course, runs, seed)?;
    crate::emit(&faults::table(&rows));
    let loss = faults::loss_target(&course, 0.3, 10)?;
    crate::emit(&format!(
        "\n{}({} runs and their clean twins in {:.1} s)\n",
        faults::loss_table(0.3, &loss),
        runs as usize * rows.len(),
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
pub fn from_cli(runs: u32, seed: u64, tool: Option<FaultTool>) -> anyhow::Result<bool> {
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
        }) => restart_sweep(&scenarios, restarts, cars, bin_dir, seed, log.as_deref()),
        None => faults(runs, seed),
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
