//! The `sim` node, in GazelleSim's role: a thin shell around
//! [`Fleet`]. Per car it subscribes `/<car>/cmd_vel`
//! (`geometry_msgs/Twist`, the last command held) and publishes
//! `/<car>/gps` (`sensor_msgs/NavSatFix`) and `/<car>/odom`
//! (`nav_msgs/Odometry`) at 20 Hz. With a speed factor other than 1 it runs
//! faster (or slower) than real time and drives `/clock` (and sets
//! `/use_sim_time`), so every node follows its time. When every car has
//! done its laps it prints the [`RunSummary`] as JSON (and writes it to
//! `--summary FILE`) and exits; so it does when asked to stop (SIGINT, as
//! the station's supervisor asks first), with what it judged so far.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use ros_glue::msg::{geometry_msgs, intersection_msgs, nav_msgs, rosgraph_msgs, sensor_msgs};
use ros_glue::node::{publish, subscribe};
use rsu::LightState;

use crate::plant::{CarStart, Commands, Fleet, RunSummary};

/// The simulator node.
#[derive(Debug, clap::Parser)]
#[command(version, about, long_about = None, after_help = "Example: sim --embedded-master --speed-factor 10 --cars car1:northbound,car2:southbound")]
pub struct Args {
    /// Course file (`builtin:campus-lot` for the built-in lot).
    #[arg(long, default_value = "builtin:campus-lot")]
    pub course: String,
    /// Cars as `NAME:LANE[:START_M]`, comma separated; `START_M` defaults to
    /// 1 m before the lane's first stop point.
    #[arg(long, value_delimiter = ',', required = true)]
    pub cars: Vec<String>,
    /// Simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    pub speed_factor: f64,
    /// Step, milliseconds.
    #[arg(long, default_value_t = 50)]
    pub dt_ms: u64,
    /// Laps each car drives before the run ends (0: run until killed).
    #[arg(long, default_value_t = 2.0)]
    pub laps: f64,
    /// Give up after this much simulated time, s (`inf`: never).
    #[arg(long, default_value_t = 600.0)]
    pub max_s: f64,
    /// Wait this long (wall) for every car's node and the RSU to connect.
    #[arg(long, default_value_t = 60.0)]
    pub wait_s: f64,
    /// Also write the end-of-run summary (JSON) to this file.
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Host a ROS master in this process when none answers.
    #[arg(long)]
    pub embedded_master: bool,
    /// The light in the world, which judges red-light crossings: the same
    /// plan as the RSU's (which starts with the cars: `rsu --epoch-s 1`).
    /// crosswalk, four-way or manual.
    #[arg(long, default_value = "crosswalk")]
    pub mode: rsu::Mode,
    /// Green, seconds.
    #[arg(long, default_value_t = 25.0)]
    pub green_s: f64,
    /// Red (in four-way mode: the all-red clearance), seconds.
    #[arg(long, default_value_t = 25.0)]
    pub red_s: f64,
    /// `CAR=LINK`: car CAR carries a GPS receiver. Its fixes go out as
    /// NMEA (GGA, 5 Hz) on a pty whose device is linked at LINK (what the
    /// car's node opens with `--gps-serial LINK`), not on `/CAR/gps`: the
    /// world in the receiver's place (the rehearsal's GPS car).
    #[arg(long, value_name = "CAR=LINK")]
    pub gps_pty: Vec<String>,
}

/// Simulated time at the start: /clock at zero reads as "no time yet".
pub const T0_S: f64 = 1.0;
/// Odometry and GPS rate, Hz of simulated time.
const SENSOR_HZ: f64 = 20.0;
/// How often the sim looks again while it waits for the others.
const WAIT_POLL: Duration = Duration::from_millis(50);

fn stamp(t_s: f64) -> rosrust::Time {
    rosrust::Time::from_nanos((t_s * 1e9).round() as i64)
}

/// `NAME:LANE[:START_M]`.
fn car_start(spec: &str) -> Result<CarStart> {
    let parts: Vec<&str> = spec.split(':').collect();
    let ([name, lane] | [name, lane, _]) = parts[..] else {
        return Err(anyhow!("--cars {spec:?}: expected NAME:LANE[:START_M]"));
    };
    let start_m = parts
        .get(2)
        .map(|s| {
            s.parse::<f64>()
                .map_err(|_| anyhow!("--cars {spec:?}: START_M {s:?} is not a number"))
        })
        .transpose()?;
    Ok(CarStart {
        name: name.to_owned(),
        lane: lane.to_owned(),
        start_m,
    })
}

pub use crate::plant::COMMAND_TIMEOUT_S;

/// How long (wall) the simulator holds its clock for a node that lags
/// before it takes the node for gone.
const HOLD_WALL: Duration = Duration::from_millis(300);
/// How often it looks again while it holds.
const HOLD_POLL: Duration = Duration::from_millis(1);
/// A simulator this far (wall) behind its pace starts its pace again from
/// now instead of catching up in a burst of steps no node could follow.
const REANCHOR_AFTER: Duration = Duration::from_millis(100);

/// One car's ROS ends.
struct Wire {
    /// The last command, and how many have arrived.
    command: Arc<Mutex<(f64, f64, u64)>>,
    cmd_sub: rosrust::Subscriber,
    odom_pub: rosrust::Publisher<nav_msgs::Odometry>,
    gps: Gps,
}

/// Where a car's fixes go: its topic, or a receiver's pty.
enum Gps {
    Topic(rosrust::Publisher<sensor_msgs::NavSatFix>),
    Receiver(super::nmea_pty::Receiver),
}

/// The lamps as the last SPaT says, per signal group (to see the RSU is
/// up, and to notice a SPaT that disagrees with the world's light; never
/// to judge).
type Lamps = Arc<Mutex<Vec<(String, LightState)>>>;

/// A SPaT that disagrees with the world's light this long (simulated s)
/// is reported: forged, or an edit made at the RSU alone.
const DISAGREE_REPORT_S: f64 = 1.0;

fn listen_to_the_light() -> Result<(rosrust::Subscriber, Lamps)> {
    let lamps: Lamps = Arc::default();
    let heard = Arc::clone(&lamps);
    let sub = subscribe("/spat", 2, move |s: intersection_msgs::Spat| {
        if let Ok(mut l) = heard.lock() {
            *l = s
                .groups
                .iter()
                .map(|g| (g.name.clone(), crate::ros::state_of(g.state)))
                .collect();
        }
    })?;
    Ok((sub, lamps))
}

/// Since when `/spat` has disagreed with the world's light; reported once
/// per spell of [`DISAGREE_REPORT_S`].
#[derive(Default)]
struct Disagreement {
    since: Option<f64>,
}

impl Disagreement {
    fn check(&mut self, said: &[(String, LightState)], shown: &[(String, LightState)], t_s: f64) {
        if said.iter().all(|x| shown.contains(x)) {
            self.since = None;
            return;
        }
        let since = *self.since.get_or_insert(t_s);
        if t_s - since >= DISAGREE_REPORT_S {
            tracing::warn!(spat = ?said, light = ?shown,
                "for {DISAGREE_REPORT_S} s /spat has disagreed with the light in the world (a forged SPaT, or an edit the simulator was not told of); crossings are judged by the light");
            self.since = Some(f64::INFINITY);
        }
    }
}

/// Edits of the world's light asked through `~set_plan` (the console asks
/// the simulator as it asks the RSU), applied by the stepping loop.
/// An edit waiting for the loop, and where its answer goes.
type Pending = (rsu::Edit, std::sync::mpsc::Sender<Result<String, String>>);

struct Edits {
    queue: Arc<Mutex<Vec<Pending>>>,
    _service: ros_glue::service::GuardedService,
}

impl Edits {
    fn apply(&self, fleet: &mut Fleet) {
        let Ok(mut q) = self.queue.lock() else { return };
        for (edit, reply) in q.drain(..) {
            let answer = fleet
                .edit_light(edit)
                .map(|a| a.message())
                .map_err(|e| e.to_string());
            match &answer {
                Ok(m) => tracing::info!(%m, "the world's light accepted an edit"),
                Err(e) => tracing::warn!(%e, "the world's light refused an edit"),
            }
            let _ = reply.send(answer);
        }
    }
}

fn edit_service() -> Result<Edits> {
    let queue: Arc<Mutex<Vec<_>>> = Arc::default();
    let q = Arc::clone(&queue);
    let service = ros_glue::node::service::<intersection_msgs::SetPlan, _>(
        "~set_plan",
        ros_glue::access::Operators::this_host(),
        move |req| {
            let edit = rsu::Edit::from_request(&req.mode, req.green_s, req.red_s)
                .map_err(|e| e.to_string());
            let (ok, message) = match edit {
                Err(e) => (false, e),
                Ok(edit) => {
                    let (tx, rx) = std::sync::mpsc::channel();
                    q.lock()
                        .map_err(|_| "the simulator's edit queue is poisoned".to_owned())?
                        .push((edit, tx));
                    match rx.recv_timeout(Duration::from_secs(5)) {
                        Ok(Ok(m)) => (true, m),
                        Ok(Err(e)) => (false, e),
                        Err(_) => (false, "the simulator did not step within 5 s".to_owned()),
                    }
                }
            };
            Ok(intersection_msgs::SetPlanRes {
                ok,
                message,
                takes_effect_in_s: -1.0,
            })
        },
    )?;
    Ok(Edits {
        queue,
        _service: service,
    })
}

/// Car `name`'s topics; its GPS on a pty linked at `receiver`.
fn wire(name: &str, receiver: Option<&std::path::Path>) -> Result<Wire> {
    let command = Arc::new(Mutex::new((0.0, 0.0, 0)));
    let c2 = Arc::clone(&command);
    let cmd_sub = subscribe(
        &format!("/{name}/cmd_vel"),
        2,
        move |t: geometry_msgs::Twist| {
            if let Ok(mut c) = c2.lock() {
                *c = (t.linear.x, t.angular.z, c.2 + 1);
            }
        },
    )?;
    Ok(Wire {
        command,
        cmd_sub,
        odom_pub: publish(&format!("/{name}/odom"), 2)?,
        gps: match receiver {
            Some(link) => Gps::Receiver(super::nmea_pty::Receiver::open(link)?),
            None => Gps::Topic(publish(&format!("/{name}/gps"), 2)?),
        },
    })
}

fn check(a: &Args) -> Result<()> {
    if !(a.speed_factor.is_finite() && a.speed_factor > 0.0 && a.speed_factor <= 1000.0) {
        return Err(anyhow!(
            "--speed-factor {}: expected a factor in (0, 1000]",
            a.speed_factor
        ));
    }
    if a.dt_ms == 0 || a.dt_ms > 1000 {
        return Err(anyhow!("--dt-ms {}: expected 1..=1000", a.dt_ms));
    }
    // `inf`: no limit (laps without end, until stopped).
    if a.max_s.is_nan() || a.max_s <= 0.0 {
        return Err(anyhow!(
            "--max-s {}: expected seconds, more than 0 (inf: no limit)",
            a.max_s
        ));
    }
    Ok(())
}

/// The fleet the arguments ask for, checked before any ROS traffic.
fn fleet(a: &Args) -> Result<Fleet> {
    check(a)?;
    let (course, route) = ros_glue::node::course(&a.course)?;
    let starts = a
        .cars
        .iter()
        .map(|s| car_start(s))
        .collect::<Result<Vec<_>>>()?;
    let plan = rsu::SignalPlan::new(rsu::PlanConfig::fixed(
        course.signal_groups(),
        a.mode,
        a.green_s,
        a.red_s,
    ))
    .context("the light (--mode, --green-s, --red-s)")?;
    Fleet::new(
        route,
        &starts,
        a.laps,
        crate::params::Limits::default(),
        plan,
    )
    .map_err(|e| anyhow!("--cars: {e}"))
}

/// Say which cars entered on red or finished in the last step.
fn log_stepped(fleet: &Fleet, stepped: &[crate::sim::Stepped]) {
    let t_s = fleet.t_s();
    for (c, j) in fleet.cars().iter().zip(stepped) {
        if j.entered_on_red {
            tracing::warn!(car = %c.name, t_s, "entered the crossing zone on red");
        }
        if j.finished {
            tracing::info!(car = %c.name, t_s, "finished");
        }
    }
}

/// Set when Ctrl-C (SIGINT) asks the run to end.
fn stop_on_ctrl_c() -> Result<Arc<std::sync::atomic::AtomicBool>> {
    let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
    signal_hook::flag::register(signal_hook::consts::SIGINT, Arc::clone(&stop))
        .context("listening for Ctrl-C")?;
    Ok(stop)
}

/// Count each car's commands at the fleet's time.
fn count_commands(wires: &[Wire], commands: &mut Commands, t_s: f64) {
    for (i, w) in wires.iter().enumerate() {
        let n = w.command.lock().map_or(0, |x| x.2);
        commands.count(i, n, t_s);
    }
}

/// Hold the clock (wall time passes, simulated time does not) while a
/// car's node lags, up to [`HOLD_WALL`]; a node silent longer is given up.
fn hold_for_lagging(fleet: &Fleet, wires: &[Wire], commands: &mut Commands) {
    let t = fleet.t_s();
    let held = Instant::now();
    loop {
        count_commands(wires, commands, t);
        if !commands.lagging(t) {
            return;
        }
        if held.elapsed() >= HOLD_WALL {
            for i in commands.give_up(t) {
                tracing::info!(car = %fleet.cars()[i].name, t_s = t,
                    "its node is silent: the simulation goes on without it (the watchdog stops its car)");
            }
            return;
        }
        std::thread::sleep(HOLD_POLL);
    }
}

/// Each car's last command into the fleet, or a stop for a car whose
/// node has been quiet for [`COMMAND_TIMEOUT_S`].
fn apply_commands(wires: &[Wire], commands: &Commands, fleet: &mut Fleet) {
    let t = fleet.t_s();
    for (i, w) in wires.iter().enumerate() {
        let (v, yaw, _) = w.command.lock().map_or((0.0, 0.0, 0), |x| *x);
        fleet.command(i, if commands.quiet(i, t) { 0.0 } else { v }, yaw);
    }
}

/// Each car's odometry and GPS fix at simulated `t` (a receiver's at
/// [`super::nmea_pty::RECEIVER_HZ`]). A car whose run has ended has left the lot, as in
/// the simulator's world: it sends nothing more (the RSU drops it from its
/// queue, and the cars behind it, which know it only from there, no
/// longer stop for it).
fn publish_sensors(fleet: &Fleet, wires: &mut [Wire], t: f64, sim_time: bool) {
    let frame = *fleet.route().frame();
    // On simulated time, the simulated second; at the wall's pace, the
    // wall clock, as a car's computer stamps its odometry (`rosrust::now`
    // is the wall clock when /clock is not followed).
    let at = if sim_time { stamp(t) } else { rosrust::now() };
    for (c, w) in fleet.cars().iter().zip(wires) {
        if c.progress.done() {
            continue;
        }
        let (v, yaw) = (c.plant.lon.v_mps, c.plant.command.1);
        let odom = crate::ros::odometry(&c.name, &c.plant.pose, v, yaw, at);
        let sent = match &mut w.gps {
            Gps::Topic(p) => p
                .send(crate::ros::nav_sat_fix(
                    &frame,
                    c.plant.pose.position(),
                    at,
                    &c.name,
                ))
                .is_ok(),
            Gps::Receiver(r) => {
                r.fix(t, frame.to_geo(c.plant.pose.position()));
                true
            }
        };
        if w.odom_pub.send(odom).is_err() || !sent {
            tracing::warn!(car = %c.name, "could not publish odometry or GPS");
        }
    }
}

/// `/clock` at simulated `t`, when the simulator drives it.
fn send_clock(clock: Option<&rosrust::Publisher<rosgraph_msgs::Clock>>, t: f64) {
    if let Some(p) = clock {
        if p.send(rosgraph_msgs::Clock { clock: stamp(t) }).is_err() {
            tracing::warn!("could not publish /clock");
        }
    }
}

/// Hold the clock at the start until the RSU and every car's node are
/// connected and the light is heard (the RSU's /spat is latched, so a
/// late connection still brings the last one), so the run is the same
/// however fast the others start, and in whatever order.
fn wait_for_the_others(
    a: &Args,
    fleet: &Fleet,
    (wires, clock): (
        &mut [Wire],
        Option<&rosrust::Publisher<rosgraph_msgs::Clock>>,
    ),
    (spat_sub, lamps): (&rosrust::Subscriber, &Lamps),
    stop: &std::sync::atomic::AtomicBool,
) -> Result<()> {
    let waited = Instant::now();
    loop {
        send_clock(clock, T0_S);
        publish_sensors(fleet, wires, T0_S, clock.is_some());
        let connected =
            spat_sub.publisher_count() > 0 && wires.iter().all(|w| w.cmd_sub.publisher_count() > 0);
        if connected && lamps.lock().is_ok_and(|l| !l.is_empty()) {
            return Ok(());
        }
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(anyhow!("stopped before the run began"));
        }
        if waited.elapsed().as_secs_f64() > a.wait_s {
            return Err(anyhow!(
                "the RSU or a car's node did not connect within {} s (RSU on /spat: {}, cars on cmd_vel: {}/{})",
                a.wait_s,
                spat_sub.publisher_count() > 0,
                wires.iter().filter(|w| w.cmd_sub.publisher_count() > 0).count(),
                wires.len()
            ));
        }
        std::thread::sleep(WAIT_POLL);
    }
}

/// Pace: simulated time runs `speed_factor` times the wall clock, so the
/// step that ends at `wall_s` (its simulated time over the factor) waits
/// for it; behind it (a hold, a loaded machine), the pace starts again
/// from now rather than catching up in a burst no node could follow.
fn pace(wall_start: &mut Instant, wall_s: f64) {
    let due = *wall_start + Duration::from_secs_f64(wall_s);
    let now = Instant::now();
    match due.checked_duration_since(now) {
        Some(wait) => std::thread::sleep(wait),
        None if now - due > REANCHOR_AFTER => *wall_start += now - due,
        None => {}
    }
}

/// Run the node until the laps are done (or `--max-s`, or ROS shuts down).
pub fn run(a: &Args) -> Result<()> {
    let mut fleet = fleet(a)?;
    let stop = stop_on_ctrl_c()?;
    let _master = ros_glue::master::start(a.embedded_master)?;
    let sim_time = (a.speed_factor - 1.0).abs() > 1e-9;
    ros_glue::node::init("sim", sim_time)?;
    let clock_pub = sim_time
        .then(|| publish::<rosgraph_msgs::Clock>("/clock", 1))
        .transpose()?;
    let (spat_sub, lamps) = listen_to_the_light()?;
    let edits = edit_service()?;
    let names: Vec<&str> = fleet.cars().iter().map(|c| c.name.as_str()).collect();
    let receivers = super::nmea_pty::links(&a.gps_pty, &names)?;
    let mut wires = fleet
        .cars()
        .iter()
        .map(|c| wire(&c.name, receivers.get(&c.name).map(PathBuf::as_path)))
        .collect::<Result<Vec<_>>>()?;
    let clock = clock_pub.as_ref();
    wait_for_the_others(a, &fleet, (&mut wires, clock), (&spat_sub, &lamps), &stop)?;
    tracing::info!(
        cars = wires.len(),
        speed_factor = a.speed_factor,
        "simulation running"
    );
    let dt_s = Duration::from_millis(a.dt_ms).as_secs_f64();
    let sensor_every = ((1.0 / SENSOR_HZ) / dt_s).round().max(1.0) as u64;
    let mut wall_start = Instant::now();
    let mut k: u64 = 0;
    let mut watch = Disagreement::default();
    let mut commands = Commands::new(wires.len(), fleet.t_s());
    while rosrust::is_ok() {
        edits.apply(&mut fleet);
        let said = lamps.lock().map(|l| l.clone()).unwrap_or_default();
        let shown = fleet.lamps();
        watch.check(&said, &shown, fleet.t_s());
        hold_for_lagging(&fleet, &wires, &mut commands);
        apply_commands(&wires, &commands, &mut fleet);
        let stepped = fleet.step(dt_s);
        log_stepped(&fleet, &stepped);
        k += 1;
        let t_next = T0_S + fleet.t_s();
        send_clock(clock, t_next);
        if k.is_multiple_of(sensor_every) {
            publish_sensors(&fleet, &mut wires, t_next, sim_time);
        }
        if (a.laps > 0.0 && fleet.done())
            || fleet.t_s() >= a.max_s
            || stop.load(std::sync::atomic::Ordering::Relaxed)
        {
            break;
        }
        pace(&mut wall_start, fleet.t_s() / a.speed_factor);
    }
    ros_glue::node::check_not_displaced()?;
    write_summary(&fleet.summary(), a.summary.as_deref())
}

fn write_summary(summary: &RunSummary, file: Option<&std::path::Path>) -> Result<()> {
    let json = serde_json::to_string(summary).context("encoding the summary")?;
    println!("{json}");
    if let Some(path) = file {
        std::fs::write(path, &json)
            .with_context(|| format!("writing the summary to {}", path.display()))?;
    }
    Ok(())
}
