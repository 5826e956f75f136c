//! `console_load`: a bench command for the console on a live run. One node
//! plays N cars on the built-in lot (each car's `status`, `odom` and `gps`
//! at `--hz`, driving its lane at 1.5–2 m/s), so that the console and its
//! bag see the traffic of N vehicle nodes without N processes on this
//! machine. It writes the launch file that lists the cars (`start: false`:
//! the console starts only the RSU), waits for the console's master, and
//! after `--warmup-s` measures the console's CPU from `/proc` over
//! `--seconds`: the whole process, its drawing thread (main) and its bag
//! writer.
//!
//! ```sh
//! cargo build --release --workspace
//! target/release/console_load --cars 100 --write-launch /tmp/load.yaml  # writes, exits
//! station console /tmp/load.yaml                # in another terminal (tmux)
//! target/release/console_load --cars 100 --measure "$(pgrep -f 'station console /tmp/load.yaml')"
//! ```

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use ros_glue::msg::intersection_msgs::VehicleStatus;
use ros_glue::msg::nav_msgs::Odometry;
use ros_glue::msg::sensor_msgs::NavSatFix;

struct Args {
    cars: usize,
    hz: f64,
    write_launch: Option<String>,
    measure: Option<u32>,
    warmup_s: f64,
    seconds: f64,
}

fn args() -> Result<Args> {
    let mut a = Args {
        cars: 100,
        hz: 20.0,
        write_launch: None,
        measure: None,
        warmup_s: 10.0,
        seconds: 20.0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| anyhow!("{flag} needs a value"));
        match flag.as_str() {
            "--cars" => a.cars = value()?.parse().context("--cars")?,
            "--hz" => a.hz = value()?.parse().context("--hz")?,
            "--write-launch" => a.write_launch = Some(value()?),
            "--measure" => a.measure = Some(value()?.parse().context("--measure")?),
            "--warmup-s" => a.warmup_s = value()?.parse().context("--warmup-s")?,
            "--seconds" => a.seconds = value()?.parse().context("--seconds")?,
            other => return Err(anyhow!("unknown argument {other}")),
        }
    }
    if !(a.hz > 0.0 && a.hz <= 200.0 && a.cars > 0) {
        return Err(anyhow!("--cars > 0 and --hz in (0, 200]"));
    }
    Ok(a)
}

fn name(i: usize) -> String {
    format!("c{i:03}")
}

fn launch(cars: usize) -> String {
    let mut s = String::from(
        "# console_load's lot: the cars are played by console_load.\nname: load\nmaster: embedded\ncourse: builtin:campus-lot\nlight: { mode: crosswalk, green_s: 25, red_s: 25 }\nvehicles:\n",
    );
    for i in 0..cars {
        let lane = if i % 2 == 0 {
            "northbound"
        } else {
            "southbound"
        };
        let _ = writeln!(
            s,
            "  - {{ name: {}, lane: {lane}, driver: glide, start: false }}",
            name(i)
        );
    }
    s.push_str("restart: { on_failure: true, max_restarts: 3 }\n");
    s
}

/// CPU ticks of a process and of its threads named `main`-thread and `bag`.
fn ticks(pid: u32) -> Result<(u64, u64, u64)> {
    let field = |stat: &str| -> u64 {
        // After the ")" of the command: fields 14 and 15 are utime, stime.
        let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
        let f: Vec<&str> = rest.split_whitespace().collect();
        f.get(11).and_then(|u| u.parse::<u64>().ok()).unwrap_or(0)
            + f.get(12).and_then(|s| s.parse::<u64>().ok()).unwrap_or(0)
    };
    let proc_stat = std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .with_context(|| format!("process {pid}"))?;
    let main = std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/stat")).unwrap_or_default();
    let mut bag = 0;
    for t in std::fs::read_dir(format!("/proc/{pid}/task"))?.flatten() {
        let comm = std::fs::read_to_string(t.path().join("comm")).unwrap_or_default();
        if comm.trim() == "bag" {
            bag += field(&std::fs::read_to_string(t.path().join("stat")).unwrap_or_default());
        }
    }
    Ok((field(&proc_stat), field(&main), bag))
}

/// The master at `ROS_MASTER_URI`, waited for (two minutes at most).
fn wait_for_the_master() -> Result<()> {
    let addr = ros_glue::master::socket_addr(&ros_glue::master::master_uri())?;
    ros_glue::master::default_to_loopback();
    let started = Instant::now();
    while !ros_glue::master::answers(&addr) {
        if started.elapsed() > Duration::from_secs(120) {
            return Err(anyhow!("no master at {addr}"));
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    Ok(())
}

/// Car `i` at `t` s: its status, pose, position and speed.
fn car_at(
    route: &waypoints::Route,
    i: usize,
    t: f64,
    stamp: rosrust::Time,
) -> (VehicleStatus, vehicle::dynamics::Pose, waypoints::Enu, f64) {
    let lane = &route.lanes()[i % route.lanes().len()];
    let v = 1.5 + 0.5 * ((i % 2) as f64);
    let s = lane.line.wrap_s(i as f64 * 1.7 + v * t);
    let (p, d) = lane.line.pose_at(s);
    let pose = vehicle::onboard::pose(p.east_m, p.north_m, d.east_m, d.north_m);
    let mut st = VehicleStatus {
        vehicle: name(i),
        lane: lane.name.clone(),
        driver: "glide".into(),
        speed_mps: v,
        target_mps: v,
        distance_to_stop_m: lane.next_stop(s).map_or(-1.0, |n| n.distance_m),
        advisory: "glide".into(),
        spat_age_s: 0.05,
        light_mode: "fresh".into(),
        spat_auth: "unauthenticated".into(),
        ..VehicleStatus::default()
    };
    st.header.stamp = stamp;
    (st, pose, p, v)
}

fn main() -> Result<()> {
    let a = args()?;
    if let Some(path) = &a.write_launch {
        std::fs::write(path, launch(a.cars)).with_context(|| format!("writing {path}"))?;
        println!("wrote {path}: start `station console {path}`");
        return Ok(());
    }
    wait_for_the_master()?;
    ros_glue::node::init("console_load", false)?;
    let route = waypoints::Route::new(&waypoints::builtin::campus_lot())
        .map_err(|p| anyhow!("{}", waypoints::validate::describe(&p)))?;
    let frame = *route.frame();
    let mut pubs = Vec::new();
    for i in 0..a.cars {
        let n = name(i);
        pubs.push((
            ros_glue::node::publish::<VehicleStatus>(&format!("/{n}/status"), 2)?,
            ros_glue::node::publish::<Odometry>(&format!("/{n}/odom"), 2)?,
            ros_glue::node::publish::<NavSatFix>(&format!("/{n}/gps"), 2)?,
        ));
    }
    let measure = a.measure.map(|pid| (pid, a.warmup_s, a.seconds));
    let mut before = None;
    let t0 = Instant::now();
    let period = Duration::from_secs_f64(1.0 / a.hz);
    let mut k: u64 = 0;
    while rosrust::is_ok() {
        let t = t0.elapsed().as_secs_f64();
        let stamp = rosrust::now();
        for (i, (status, odom, gps)) in pubs.iter().enumerate() {
            let (st, pose, p, v) = car_at(&route, i, t, stamp);
            let _ = status.send(st);
            let _ = odom.send(vehicle::ros::odometry(&name(i), &pose, v, 0.0, stamp));
            let _ = gps.send(vehicle::ros::nav_sat_fix(&frame, p, stamp, &name(i)));
        }
        if let Some((pid, warmup, seconds)) = measure {
            if before.is_none() && t >= warmup {
                before = Some((ticks(pid)?, Instant::now()));
            }
            if let Some(((c0, m0, b0), at)) = before {
                let wall = at.elapsed().as_secs_f64();
                if wall >= seconds {
                    let (c1, m1, b1) = ticks(pid)?;
                    let hz = 100.0; // USER_HZ on Linux
                    let pct = |a: u64, b: u64| (b - a) as f64 / hz / wall * 100.0;
                    println!(
                        "{} cars at {} Hz ({} messages/s), over {wall:.1} s: the console {:.1} % of one core (drawing and state {:.1} %, bag writer {:.1} %)",
                        a.cars,
                        a.hz,
                        (a.cars as f64 * 3.0 * a.hz) as u64,
                        pct(c0, c1),
                        pct(m0, m1),
                        pct(b0, b1)
                    );
                    return Ok(());
                }
            }
        }
        k += 1;
        let due = t0 + period.mul_f64(k as f64);
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
    }
    Ok(())
}
