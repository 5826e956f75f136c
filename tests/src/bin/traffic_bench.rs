//! `traffic_bench`: a bench command. Our simulator and SUMO on the same
//! traffic, side by side: [`vehicle::arterial::Arterials`] (by default ten
//! 6 km one-lane loops, twelve fixed-time lights each, 1,000 cars with car
//! following: the IDM in both, with our car's accelerations, gaps and
//! length), the same step and duration. Ours steps its cars on `--threads`
//! threads (default: one per core; the result is the same for any count);
//! SUMO is single-threaded. Prints vehicle updates per second of each (ours
//! timed around the stepping loop; SUMO's own "UPS", which excludes
//! loading) and the ratio. Without `sumo` and `netconvert` on the PATH
//! (Debian: `apt install sumo`) it prints ours and says so. `--open` runs
//! the open corridors instead (ours only): every car to the end of its
//! lane, and whether each got there without a collision.
//!
//! `cargo build --release -p system-tests --bin traffic_bench && target/release/traffic_bench --help`

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use clap::Parser;
use vehicle::arterial::Arterials;

/// Our simulator against SUMO on the same traffic (or, with `--open`, our
/// open corridors run to their end).
#[derive(Debug, Parser)]
#[command(name = "traffic_bench")]
struct Args {
    /// Lanes: loops (or, with `--open`, corridors).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
    loops: u32,
    /// Cars in all, spread evenly over the lanes.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    cars: u32,
    /// Simulated time of each run, s (default 300; with `--open`: the most
    /// it may take, default 3600, time for every car to reach the end).
    #[arg(long, value_parser = positive_seconds)]
    seconds: Option<f64>,
    /// Threads stepping our world (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// The step, ms.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1000))]
    dt_ms: u64,
    /// Runs of ours; the median is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    repeat: u32,
    /// Ours only.
    #[arg(long)]
    no_sumo: bool,
    /// The open corridors (6 km, five lights, 11.1 m/s), every car to the
    /// end of its lane: ours only.
    #[arg(long)]
    open: bool,
    /// The cars' driver.
    #[arg(long, default_value = "non-adaptive")]
    driver: vehicle::DriverKind,
}

/// A run's simulated time, s, by default.
const RUN_S: f64 = 300.0;
/// The most an open-corridor run may take by default, s: the last car of a
/// 6 km lane behind 99 others and five lights needs about 1,000.
const OPEN_LIMIT_S: f64 = 3600.0;

/// One run of ours on `threads`: (vehicle updates, seconds, mean speed
/// m/s, collisions, red-light entries, cars that ended their run). With
/// `to_end`, it runs until every car has ended its run (or `seconds`).
fn ours(
    a: &Arterials,
    seconds: f64,
    dt: Duration,
    threads: usize,
    to_end: bool,
) -> (u64, f64, f64, u32, u32, usize) {
    let mut w = a.world(dt, threads).expect("world");
    let steps = (seconds / dt.as_secs_f64()).round() as u64;
    let n = w.vehicles.len() as u64;
    let mut updates = 0;
    let t0 = Instant::now();
    let cpu0 = thread_cpu_s();
    for _ in 0..steps {
        if to_end && w.done() {
            break;
        }
        updates += w
            .vehicles
            .iter()
            .filter(|v| v.end_fair_s().is_none())
            .count() as u64;
        w.step();
    }
    let wall = t0.elapsed().as_secs_f64();
    // On a shared machine the wall clock counts other tenants' time too;
    // on one thread its own CPU time does not (10 ms ticks: long runs
    // only). Several threads: the wall clock.
    let cpu = thread_cpu_s() - cpu0;
    let single = threads == 1 || n < vehicle::sim::PARALLEL_MIN_CARS as u64;
    let wall = if single && cpu > 0.5 {
        cpu.min(wall)
    } else {
        wall
    };
    let mean_v = w
        .vehicles
        .iter()
        .map(|v| v.distance_m(w.route()))
        .sum::<f64>()
        / (n as f64 * w.t_s()).max(1e-9);
    let red = w
        .vehicles
        .iter()
        .map(vehicle::sim::Vehicle::red_light_violations)
        .sum();
    let ended = w
        .vehicles
        .iter()
        .filter(|v| v.end_fair_s().is_some())
        .count();
    (updates, wall, mean_v, w.collisions(), red, ended)
}

/// This thread's CPU time (user + system) from `/proc`, s.
fn thread_cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    // Fields after the command's closing parenthesis: utime and stime are
    // the 12th and 13th of them, in clock ticks (100 per second here).
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// SUMO's run: (its UPS, its simulation seconds, vehicle updates), or why
/// it did not run.
fn sumo(a: &Arterials, seconds: f64, dt: Duration, dir: &Path) -> Result<(f64, f64, f64), String> {
    let have = |tool: &str| {
        Command::new(tool)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !(have("sumo") && have("netconvert")) {
        return Err("sumo and netconvert are not installed (apt install sumo)".into());
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let write = |name: &str, text: String| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    let lim = vehicle::params::Limits::default();
    let laps = (seconds * a.speed_limit_mps / a.length_m).ceil() as usize + 1;
    write("arterials.nod.xml", a.sumo_nodes())?;
    write("arterials.edg.xml", a.sumo_edges())?;
    write("arterials.tll.xml", a.sumo_lights())?;
    write("arterials.rou.xml", a.sumo_routes(&lim, laps))?;
    write(
        "arterials.sumocfg",
        a.sumo_config(seconds, dt.as_secs_f64()),
    )?;
    let net = Command::new("netconvert")
        .current_dir(dir)
        .args([
            "--node-files=arterials.nod.xml",
            "--edge-files=arterials.edg.xml",
            "--no-turnarounds=true",
            "--no-internal-links=false",
            "--output-file=arterials.net.xml",
        ])
        .output()
        .map_err(|e| format!("netconvert: {e}"))?;
    if !net.status.success() {
        return Err(format!(
            "netconvert: {}",
            String::from_utf8_lossy(&net.stderr)
        ));
    }
    let run = Command::new("sumo")
        .current_dir(dir)
        .args(["-c", "arterials.sumocfg"])
        .output()
        .map_err(|e| format!("sumo: {e}"))?;
    let out =
        String::from_utf8_lossy(&run.stdout).into_owned() + &String::from_utf8_lossy(&run.stderr);
    if !run.status.success() {
        return Err(format!("sumo: {out}"));
    }
    let field = |name: &str| {
        out.lines()
            .find_map(|l| l.trim().strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches('s').trim().parse::<f64>().ok())
    };
    let ups = field("UPS:").ok_or_else(|| format!("no UPS in sumo's report:\n{out}"))?;
    // "Duration: 12.34s" (older) or "Duration: 12345ms".
    let wall = out
        .lines()
        .find_map(|l| l.trim().strip_prefix("Duration:"))
        .map(str::trim)
        .and_then(|d| {
            d.strip_suffix("ms")
                .and_then(|ms| ms.trim().parse::<f64>().ok().map(|x| x / 1000.0))
                .or_else(|| d.trim_end_matches('s').parse().ok())
        })
        .unwrap_or(f64::NAN);
    Ok((ups, wall, ups * wall))
}

/// A simulated duration: finite, more than 0 and at most a day.
fn positive_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{s:?}: {e}"))?;
    if v.is_finite() && v > 0.0 && v <= 86_400.0 {
        Ok(v)
    } else {
        Err(format!("{s}: must be in (0, 86400] s"))
    }
}

fn main() {
    let args = Args::parse();
    let per_lane = (args.cars / args.loops).max(1) as usize;
    let a = if args.open {
        Arterials {
            loops: args.loops as usize,
            ..Arterials::corridors(args.loops as usize, per_lane, args.driver)
        }
    } else {
        Arterials {
            loops: args.loops as usize,
            cars_per_loop: per_lane,
            driver: args.driver,
            ..Arterials::default()
        }
    };
    let seconds = args
        .seconds
        .unwrap_or(if args.open { OPEN_LIMIT_S } else { RUN_S });
    let dt = Duration::from_millis(args.dt_ms);
    let cars = a.loops * a.cars_per_loop;
    println!(
        "scenario: {} {} × {:.0} m, {} fixed-time lights each ({}/{} s), {cars} cars ({} per lane, {}), car following (IDM), step {} ms, {seconds} s simulated{}, {} thread(s)",
        a.loops,
        if a.open { "open corridors" } else { "loops" },
        a.length_m,
        a.lights_per_loop,
        a.green_s,
        a.red_s,
        a.cars_per_loop,
        a.driver,
        dt.as_millis(),
        if a.open { " at most" } else { "" },
        match args.threads {
            0 => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
            n => n,
        }
    );
    let mut rates: Vec<f64> = Vec::new();
    let mut last = (0, 0.0, 0.0, 0, 0, 0);
    for _ in 0..args.repeat {
        last = ours(&a, seconds, dt, args.threads, a.open);
        rates.push(last.0 as f64 / last.1);
    }
    rates.sort_by(f64::total_cmp);
    let ours_ups = rates[rates.len() / 2];
    println!(
        "{:<12} {:>16} {:>9} {:>14}  notes",
        "simulator", "vehicle updates", "wall s", "updates/s"
    );
    println!(
        "{:<12} {:>16} {:>9.2} {:>14}  median of {}; mean speed {:.2} m/s, collisions {}, red-light entries {}, cars at the end of their run {}/{cars}",
        "ours",
        last.0,
        last.0 as f64 / ours_ups,
        format!("{:.2} M", ours_ups / 1e6),
        args.repeat,
        last.2,
        last.3,
        last.4,
        last.5
    );
    if args.no_sumo || a.open {
        return;
    }
    let dir = std::env::temp_dir().join(format!("traffic_bench-{}", std::process::id()));
    match sumo(&a, seconds, dt, &dir) {
        Ok((ups, wall, updates)) => {
            println!(
                "{:<12} {:>16.0} {:>9.2} {:>14}  sumo's own UPS (loading excluded); files in {}",
                "sumo",
                updates,
                wall,
                format!("{:.2} M", ups / 1e6),
                dir.display()
            );
            println!("ratio ours / sumo: {:.1}×", ours_ups / ups);
        }
        Err(why) => println!("{:<12} {why}", "sumo"),
    }
}
