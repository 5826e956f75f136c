//! `traffic_bench`: a bench command. Our simulator and SUMO on the same
//! traffic, side by side: [`vehicle::arterial::Arterials`] (by default ten
//! 6 km one-lane loops, twelve fixed-time lights each, 1,000 cars with car
//! following: the IDM in both, with our car's accelerations, gaps and
//! length), the same step and duration. Ours runs on one core (the world is
//! single-threaded); SUMO is single-threaded too. Prints vehicle updates
//! per second of each (ours timed around the stepping loop; SUMO's own
//! "UPS", which excludes loading) and the ratio. Without `sumo` and
//! `netconvert` on the PATH (Debian: `apt install sumo`) it prints ours and
//! says so.
//!
//! `cargo build --release -p system-tests --bin traffic_bench && target/release/traffic_bench`
//! Options: `--loops N --cars-per-loop N --seconds S --dt-ms MS --repeat N
//! --no-sumo`.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use vehicle::arterial::Arterials;

/// One run of ours: (vehicle updates, wall seconds, mean speed m/s,
/// collisions, red-light entries).
fn ours(a: &Arterials, seconds: f64, dt: Duration) -> (u64, f64, f64, u32, u32) {
    let mut w = a.world(dt).expect("world");
    let steps = (seconds / dt.as_secs_f64()).round() as u64;
    let t0 = Instant::now();
    let cpu0 = thread_cpu_s();
    for _ in 0..steps {
        w.step();
    }
    let wall = t0.elapsed().as_secs_f64();
    // On a shared machine the wall clock counts other tenants' time too;
    // the thread's own CPU time does not (10 ms ticks: long runs only).
    let cpu = thread_cpu_s() - cpu0;
    let wall = if cpu > 0.5 { cpu.min(wall) } else { wall };
    let n = w.vehicles.len() as u64;
    let mean_v = w
        .vehicles
        .iter()
        .map(|v| v.distance_m(w.route()))
        .sum::<f64>()
        / (n as f64 * seconds).max(1e-9);
    let red = w
        .vehicles
        .iter()
        .map(vehicle::sim::Vehicle::red_light_violations)
        .sum();
    (n * steps, wall, mean_v, w.collisions(), red)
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

fn main() {
    let a = Arterials {
        loops: system_tests::bench_arg("--loops", 10.0) as usize,
        cars_per_loop: system_tests::bench_arg("--cars-per-loop", 100.0) as usize,
        ..Arterials::default()
    };
    let seconds = system_tests::bench_arg("--seconds", 300.0);
    let dt = Duration::from_millis(system_tests::bench_arg("--dt-ms", 100.0) as u64);
    let repeat = system_tests::bench_arg("--repeat", 3.0).max(1.0) as usize;
    let cars = a.loops * a.cars_per_loop;
    println!(
        "scenario: {} loops × {:.0} m, {} fixed-time lights each ({}/{} s), {cars} cars ({} per loop, {}), car following (IDM), step {} ms, {seconds} s simulated",
        a.loops,
        a.length_m,
        a.lights_per_loop,
        a.green_s,
        a.red_s,
        a.cars_per_loop,
        a.driver,
        dt.as_millis()
    );
    let mut rates: Vec<f64> = Vec::new();
    let mut last = (0, 0.0, 0.0, 0, 0);
    for _ in 0..repeat {
        last = ours(&a, seconds, dt);
        rates.push(last.0 as f64 / last.1);
    }
    rates.sort_by(f64::total_cmp);
    let ours_ups = rates[rates.len() / 2];
    println!(
        "{:<12} {:>16} {:>9} {:>14}  notes",
        "simulator", "vehicle updates", "wall s", "updates/s"
    );
    println!(
        "{:<12} {:>16} {:>9.2} {:>14}  median of {repeat}; mean speed {:.2} m/s, collisions {}, red-light entries {}",
        "ours",
        last.0,
        last.0 as f64 / ours_ups,
        format!("{:.2} M", ours_ups / 1e6),
        last.2,
        last.3,
        last.4
    );
    if std::env::args().any(|x| x == "--no-sumo") {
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
