//! The `vehicle` node: one car, for the lot and the simulator alike; a
//! thin shell around [`Onboard`]. Subscribes its odometry
//! (`/<name>/odom`) and the SPaT (`/spat`), runs its driver on its lane,
//! and publishes `/<name>/cmd_vel` and `/<name>/status` at 20 Hz of ROS
//! time (so `/clock` paces it in a faster-than-real-time simulation).

use std::sync::{Arc, Mutex};

use anyhow::{anyhow, Result};
use ros_glue::msg::{geometry_msgs, intersection_msgs, nav_msgs};
use ros_glue::node::{publish, subscribe};

pub use super::car_args::{wall_now_s, Args, SpatSource};
use super::hearing::{Gate, Hearing};
use crate::onboard::Onboard;
use crate::Driver;

/// The status fields that come from one control step.
fn status_of(c: &crate::onboard::Control) -> intersection_msgs::VehicleStatus {
    intersection_msgs::VehicleStatus {
        // Measured (odometry), not commanded: the console's m/s column is
        // what the car does, and the go/no-go reads "at rest" there.
        speed_mps: c.measured_mps,
        target_mps: c.command.target_mps,
        distance_to_stop_m: c.to_stop_m.unwrap_or(-1.0),
        advisory: c.command.advisory.to_string(),
        spat_age_s: c.spat_age_s.unwrap_or(-1.0),
        light_mode: c.light_mode.to_string(),
        gps_hdop: -1.0,
        ..Default::default()
    }
}

/// The operator's all-stop ([`rsu::all_stop::TOPIC`]) into `hold`, checked
/// with the lot's key as SPaT is (`--spat-pubkey`), and into the onboard
/// logic: a car that holds brakes to rest and stays there until a release
/// verifies, whether or not it still hears the operator.
fn listen_to_all_stop(
    a: &Args,
    hold: &Arc<Mutex<rsu::all_stop::Hold>>,
    onboard: &Arc<Mutex<Onboard>>,
) -> Result<rosrust::Subscriber> {
    let (h, ob, name) = (Arc::clone(hold), Arc::clone(onboard), a.name.clone());
    subscribe(
        rsu::all_stop::TOPIC,
        4,
        move |m: intersection_msgs::AllStop| {
            let order = rsu::all_stop::Order {
                set: m.set,
                seq: m.auth_seq,
                stamp_ns: m.header.stamp.nanos(),
                operator: m.operator.clone(),
            };
            let Ok(mut h) = h.lock() else { return };
            let was = h.holding();
            match h.hear(&order, &m.key_id, &m.signature, wall_now_s()) {
                Ok(()) if h.holding() != was => {
                    if h.holding() {
                        tracing::warn!(car = %name, operator = %m.operator, seq = m.auth_seq, "ALL-STOP: braking to rest, holding until released");
                    } else {
                        tracing::info!(car = %name, operator = %m.operator, seq = m.auth_seq, "all-stop released: driving on");
                    }
                }
                Ok(()) => {}
                Err(why) => {
                    // Five a second from a console that cannot sign: said at
                    // the first and then now and then.
                    let n = h.counts().refused_total();
                    if n == 1 || n % 50 == 0 {
                        tracing::warn!(car = %name, %why, refused = n, "all-stop order refused");
                    }
                }
            }
            if let Ok(mut o) = ob.lock() {
                o.all_stop = h.holding();
            }
        },
    )
}

/// `/<name>/odom` into the onboard logic, localised on lane `lane_index`.
fn listen_to_odometry(
    a: &Args,
    onboard: &Arc<Mutex<Onboard>>,
    route: &Arc<waypoints::Route>,
    lane_index: usize,
) -> Result<rosrust::Subscriber> {
    let ob = Arc::clone(onboard);
    let rt = Arc::clone(route);
    let (name, sim_time) = (a.name.clone(), a.sim_time);
    // Said when the clocks first disagree, and again when they agree.
    let apart = std::sync::atomic::AtomicBool::new(false);
    subscribe(&format!("/{name}/odom"), 2, move |o: nav_msgs::Odometry| {
        let (pose, speed) = crate::ros::from_odometry(&o);
        // Aged from its arrival on this node's clock: a stamp may be on
        // another clock (the simulator's at 1x, an unstamped driver's 0).
        let at_s = rosrust::now().seconds();
        let said = crate::onboard::clocks_disagree(o.header.stamp.seconds(), at_s, sim_time);
        if said.is_some() != apart.swap(said.is_some(), std::sync::atomic::Ordering::Relaxed) {
            if let Some(why) = said {
                tracing::warn!(car = %name, "clocks disagree: {why}");
            } else {
                tracing::info!(car = %name, "clocks agree again");
            }
        }
        if let Ok(mut ob) = ob.lock() {
            ob.on_odometry(&rt.lanes()[lane_index], pose, speed, at_s);
        }
    })
}

/// What the node says of its control steps: each change of advisory or of
/// how the light was read, and odometry going stale and coming again.
#[derive(Debug, Default)]
struct Narrator {
    last: Option<(crate::perception::Advisory, crate::signal::LightMode)>,
    blind: bool,
}

impl Narrator {
    fn odometry(&mut self, age_s: Option<f64>, now_s: f64) {
        let stale = age_s.is_some_and(|a| a > crate::onboard::ODOMETRY_TIMEOUT_S);
        if stale == self.blind {
            return;
        }
        if stale {
            tracing::warn!(
                age_s = age_s.unwrap_or(0.0),
                ros_time_s = now_s,
                "odometry stale: braking to a stop until it comes again"
            );
        } else {
            tracing::info!(ros_time_s = now_s, "odometry again: driving on");
        }
        self.blind = stale;
    }

    fn control(&mut self, c: &crate::onboard::Control, now_s: f64) {
        if self.last == Some((c.command.advisory, c.light_mode)) {
            return;
        }
        tracing::info!(
            advisory = %c.command.advisory,
            light = %c.light_mode,
            speed_mps = c.speed_mps,
            ros_time_s = now_s,
            spat_age_s = c.spat_age_s.unwrap_or(-1.0),
            "advisory"
        );
        self.last = Some((c.command.advisory, c.light_mode));
    }
}

/// The course `--course` names, its route, and `--lane`'s index in it.
fn course_and_lane(a: &Args) -> Result<(waypoints::Course, waypoints::Route, usize)> {
    let (course, route) = ros_glue::node::course(&a.course)?;
    let lane_index = route
        .lanes()
        .iter()
        .position(|l| l.name == a.lane)
        .ok_or_else(|| anyhow!("--lane {:?} is not in the course {:?}", a.lane, course.name))?;
    Ok((course, route, lane_index))
}

/// What the car's status tells besides its control step: who it is, what
/// it made of the SPaT, the all-stop it holds to, its GPS fix's quality.
struct Told {
    gate: Arc<Mutex<Gate>>,
    hold: Arc<Mutex<rsu::all_stop::Hold>>,
    gps: Option<super::gps::Quality>,
    vehicle: String,
    lane: String,
    driver: String,
}

impl Told {
    /// The status for control step `c` at `now`.
    fn status(
        &self,
        now: rosrust::Time,
        c: &crate::onboard::Control,
    ) -> Result<intersection_msgs::VehicleStatus> {
        let (spat_auth, spat_refused) = self
            .gate
            .lock()
            .map_err(|_| anyhow!("the SPaT gate's lock is poisoned"))?
            .status();
        let (all_stop, all_stop_seq) = self
            .hold
            .lock()
            .map(|h| (h.holding(), h.acknowledged().unwrap_or(0)))
            .map_err(|_| anyhow!("the all-stop lock is poisoned"))?;
        let (gps_hdop, gps_satellites) = super::gps::status_fields(
            self.gps
                .as_ref()
                .and_then(|q| q.lock().ok().and_then(|q| *q)),
        );
        Ok(intersection_msgs::VehicleStatus {
            header: crate::ros::header(now),
            vehicle: self.vehicle.clone(),
            lane: self.lane.clone(),
            driver: self.driver.clone(),
            spat_auth,
            spat_refused,
            all_stop,
            all_stop_seq,
            gps_hdop,
            gps_satellites,
            ..status_of(c)
        })
    }
}

/// Run the node until ROS shuts down, with the driver `--driver` names.
pub fn run(a: &Args) -> Result<()> {
    run_with(a, Driver::new(a.driver, a.seed))
}

/// The arguments no parser checks: the rate, the GPS's serial port.
fn check_args(a: &Args) -> Result<()> {
    if !(a.rate_hz.is_finite() && a.rate_hz > 0.0 && a.rate_hz <= 1000.0) {
        return Err(anyhow!(
            "--rate-hz {}: expected a rate in (0, 1000] Hz",
            a.rate_hz
        ));
    }
    if let Some(spec) = &a.gps_serial {
        super::gps::check(spec)?;
    }
    Ok(())
}

/// The operator's all-stop as this car holds it, with `--spat-pubkey`'s
/// key to check it by when one is given.
fn all_stop_hold(a: &Args) -> Result<rsu::all_stop::Hold> {
    let key = match &a.spat_pubkey {
        Some(p) => {
            Some(rsu::auth::keyfile::load_public(p).map_err(|e| anyhow!("--spat-pubkey: {e}"))?)
        }
        None => None,
    };
    Ok(rsu::all_stop::Hold::new(key))
}

/// Run the node with `driver` (a lesson's, say) instead of `--driver`'s.
pub fn run_with(a: &Args, driver: Driver) -> Result<()> {
    let name = driver
        .kind()
        .map_or_else(|| "custom".to_owned(), |k| k.to_string());
    check_args(a)?;
    let gate = Arc::new(Mutex::new(Gate::new(a)?));
    let (course, route, lane_index) = course_and_lane(a)?;
    let route = Arc::new(route);
    ros_glue::master::default_to_loopback();
    ros_glue::node::init(&a.name, a.sim_time)?;
    let onboard = Arc::new(Mutex::new(Onboard::new(
        driver,
        crate::params::Limits::default(),
        course.speed_limit_mps,
    )));
    let _odom = listen_to_odometry(a, &onboard, &route, lane_index)?;
    let hold = Arc::new(Mutex::new(all_stop_hold(a)?));
    let _all_stop = listen_to_all_stop(a, &hold, &onboard)?;
    let told = Told {
        gps: a
            .gps_serial
            .as_deref()
            .map(|spec| super::gps::start(spec, &a.name))
            .transpose()?,
        gate: Arc::clone(&gate),
        hold,
        vehicle: a.name.clone(),
        lane: a.lane.clone(),
        driver: name.clone(),
    };
    let mut spat = Hearing::start(a, &gate, &onboard)?;
    let cmd_topic = format!("/{}/cmd_vel", a.name);
    let status_topic = format!("/{}/status", a.name);
    let cmd_pub = publish::<geometry_msgs::Twist>(&cmd_topic, 2)?;
    let status_pub = publish::<intersection_msgs::VehicleStatus>(&status_topic, 2)?;
    tracing::info!(name = %a.name, lane = %a.lane, driver = %name, "vehicle running");
    let rate = rosrust::rate(a.rate_hz);
    let dt = 1.0 / a.rate_hz;
    let mut say = Narrator::default();
    while rosrust::is_ok() {
        spat.check();
        let now = rosrust::now();
        let (control, odometry_age_s) = {
            let mut ob = onboard
                .lock()
                .map_err(|_| anyhow!("the onboard lock is poisoned"))?;
            let c = ob.control(&route.lanes()[lane_index], now.seconds(), dt);
            (c, ob.odometry_age_s(now.seconds()))
        };
        say.odometry(odometry_age_s, now.seconds());
        if let Some(c) = control {
            let status = told.status(now, &c)?;
            if cmd_pub
                .send(crate::ros::twist(c.speed_mps, c.yaw_rate))
                .is_err()
                || status_pub.send(status).is_err()
            {
                tracing::warn!("could not publish {cmd_topic} or {status_topic}");
            }
            say.control(&c, now.seconds());
        }
        rate.sleep();
    }
    ros_glue::node::check_not_displaced()
}
