//! The console's ROS link: it listens to `/spat` and each car's status and
//! odometry, and asks the RSU for plan changes through `/rsu/set_plan`.
//! Everything it hears becomes an [`Action`] on the console's channel.

use std::collections::HashMap;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::{anyhow, Result};
use ros_glue::msg::intersection_msgs::{
    AllStop, LightLink, SetPlan, SetPlanReq, Spat, VehicleStatus,
};
use ros_glue::msg::nav_msgs::Odometry;
use ros_glue::msg::sensor_msgs::NavSatFix;
use ros_glue::msg_check::{Checked, CheckedService};

use crate::session_bag::Tap;

use super::{Action, Approach, Board, Car};

/// The RSU's plan service.
const SET_PLAN: &str = "/rsu/set_plan";
/// The simulator's light (the world's lamps, which judge crossings) is
/// edited with the RSU's when a simulator runs.
const SIM_SET_PLAN: &str = "/sim/set_plan";
/// How long to wait for the RSU's service to appear.
const SERVICE_WAIT: Duration = Duration::from_secs(5);

/// The console's subscriptions, one listener thread for them all
/// ([`crate::tcpros`]); they end when the link drops.
pub struct Link {
    count: usize,
    _listener: crate::tcpros::Listener,
}

impl std::fmt::Debug for Link {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Link({} topics)", self.count)
    }
}

/// A topic's callback: the message's bytes.
type OnBytes = Box<dyn FnMut(&[u8]) + Send>;

/// The link's topics as they are gathered: each with its callback.
#[derive(Default)]
struct Topics(Vec<(crate::tcpros::Topic, OnBytes)>);

impl Topics {
    /// Listen to `topic`: recorded through `tap` when the session is
    /// bagged (one connection feeds both), then decoded as `T` for `cb`.
    fn add<T: rosrust::Message>(
        &mut self,
        topic: &str,
        tap: Option<&Tap>,
        cb: impl Fn(T) + Send + 'static,
    ) {
        let to_bag = tap.and_then(|t| t.on(topic));
        self.0.push((
            crate::tcpros::Topic::of::<T>(topic),
            Box::new(move |bytes: &[u8]| {
                if let Some(b) = &to_bag {
                    b.record(bytes.to_vec());
                }
                // Checked before decoding: a rogue publisher's lengths do
                // not reach rosrust's decoder.
                if let Ok(m) = ros_glue::msg_check::decode::<T>(bytes) {
                    cb(m);
                }
            }),
        ));
    }

    fn listen(self) -> Result<Link> {
        let (topics, mut callbacks): (Vec<_>, Vec<_>) = self.0.into_iter().unzip();
        let count = topics.len();
        let listener = crate::tcpros::listen(
            topics,
            Box::new(move |i, bytes| {
                if let Some(cb) = callbacks.get_mut(i) {
                    cb(bytes);
                }
            }),
        )?;
        Ok(Link {
            count,
            _listener: listener,
        })
    }
}

/// The topics the link listens to (a bagged session's bag takes them
/// from the link).
#[must_use]
pub fn topics(cars: &[(String, String, String)]) -> Vec<String> {
    let mut t = vec![
        "/spat".to_owned(),
        "/rsu/light_link".to_owned(),
        rsu::all_stop::TOPIC.to_owned(),
    ];
    for (name, _, _) in cars {
        t.extend(["gps", "odom", "status"].map(|leaf| format!("/{name}/{leaf}")));
    }
    t
}

/// Join the ROS graph as node `station` (the link and the session's bag
/// share it).
pub fn join() -> Result<()> {
    ros_glue::master::default_to_loopback();
    ros_glue::node::init("station", false)
}

/// `/spat` as the lights and the plan's cycle.
fn spat(topics: &mut Topics, tx: &Sender<Action>, tap: Option<&Tap>) {
    let t = tx.clone();
    topics.add("/spat", tap, move |s: Spat| {
        let lights = s
            .groups
            .iter()
            .map(|g| Approach {
                name: g.name.clone(),
                state: vehicle::ros::state_of(g.state),
                time_left_s: (g.time_left_s >= 0.0).then_some(g.time_left_s),
                next: (g.time_left_s >= 0.0).then(|| {
                    (
                        vehicle::ros::state_of(g.next_state),
                        (g.next_duration_s >= 0.0).then_some(g.next_duration_s),
                    )
                }),
                queue: g
                    .queue
                    .iter()
                    .map(|q| super::Queued {
                        vehicle: q.vehicle.clone(),
                        lane: q.lane.clone(),
                        distance_m: q.distance_m,
                        slot_in_s: (q.at.nanos() > 0)
                            .then(|| q.at.seconds() - s.header.stamp.seconds())
                            .filter(|x| x.is_finite()),
                    })
                    .collect(),
            })
            .collect();
        let _ = t.send(Action::from(super::LightAction::Lights(lights)));
        let _ = t.send(Action::from(super::LightAction::Plan {
            cycle_s: (s.cycle_s > 0.0).then_some(s.cycle_s),
            pending: s.plan_pending,
        }));
    });
}

/// Each car's last position and heading (odometry), for its next status.
type Poses = Arc<Mutex<HashMap<String, ((f64, f64), f64)>>>;

/// The RSU's light board link, for the light panel.
fn light_link(topics: &mut Topics, tx: &Sender<Action>, tap: Option<&Tap>) {
    let t = tx.clone();
    topics.add("/rsu/light_link", tap, move |l: LightLink| {
        let _ = t.send(Action::from(super::LightAction::Board(Board {
            transport: l.transport,
            state: l.state,
            last_frame_age_s: (l.last_frame_age_s >= 0.0).then_some(l.last_frame_age_s),
            fallback: l.fallback,
            last_log: l.last_log,
        })));
    });
}

/// Listen (the node has [`join`]ed) and forward what it hears; with a
/// `tap`, every message goes to the session's bag as well.
pub fn connect(
    tx: &Sender<Action>,
    cars: &[(String, String, String)],
    tap: Option<&Tap>,
) -> Result<Link> {
    let mut topics = Topics::default();
    spat(&mut topics, tx, tap);
    light_link(&mut topics, tx, tap);
    // Bagged with the session (who ordered what, when); the console knows
    // its own orders.
    topics.add(rsu::all_stop::TOPIC, tap, |_: AllStop| {});
    // Position and heading (odometry), for the status that follows.
    let positions: Poses = Arc::default();
    let start = std::time::Instant::now();
    for (name, lane, driver) in cars {
        car_gps(&mut topics, tx, tap, name, start);
        car_odometry(&mut topics, tx, tap, name, &positions);
        let about = (lane.clone(), driver.clone());
        car_status(&mut topics, tx, tap, name, about, &positions);
    }
    topics.listen()
}

/// Car `name`'s GPS fixes, for the recorder.
fn car_gps(
    topics: &mut Topics,
    tx: &Sender<Action>,
    tap: Option<&Tap>,
    name: &str,
    start: std::time::Instant,
) {
    let (t, n) = (tx.clone(), name.to_owned());
    topics.add(&format!("/{name}/gps"), tap, move |f: NavSatFix| {
        // The fix's own stamp (the simulator's clock in a simulated
        // lot, however fast it runs): the recorder judges speeds from
        // it. A fix without one takes the console's clock.
        let stamp = crate::session::stamp(&f.header);
        let _ = t.send(Action::from(super::RecordAction::Gps {
            car: n.clone(),
            t_s: if stamp > 0.0 {
                stamp
            } else {
                start.elapsed().as_secs_f64()
            },
            fix: waypoints::LatLon::new(f.latitude, f.longitude),
        }));
    });
}

/// Car `name`'s odometry: the simulator's clock, and its position and
/// heading kept in `positions` for its next status.
fn car_odometry(
    topics: &mut Topics,
    tx: &Sender<Action>,
    tap: Option<&Tap>,
    name: &str,
    positions: &Poses,
) {
    let (t, n, p) = (tx.clone(), name.to_owned(), Arc::clone(positions));
    topics.add(&format!("/{name}/odom"), tap, move |o: Odometry| {
        let _ = t.send(Action::SimClock(crate::session::stamp(&o.header)));
        let q = &o.pose.pose.orientation;
        let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        if let Ok(mut p) = p.lock() {
            p.insert(
                n.clone(),
                ((o.pose.pose.position.x, o.pose.pose.position.y), yaw),
            );
        }
    });
}

/// Car `name`'s status (`about`: its lane and driver), with the last
/// position its odometry gave: a row of the cars' panel.
fn car_status(
    topics: &mut Topics,
    tx: &Sender<Action>,
    tap: Option<&Tap>,
    name: &str,
    (lane, driver): (String, String),
    positions: &Poses,
) {
    let (t, n, p) = (tx.clone(), name.to_owned(), Arc::clone(positions));
    topics.add(&format!("/{name}/status"), tap, move |s: VehicleStatus| {
        let position = p.lock().ok().and_then(|p| p.get(&n).copied());
        let car = Car {
            lane: lane.clone(),
            driver: driver.clone(),
            speed_mps: s.speed_mps,
            target_mps: s.target_mps,
            to_stop_m: (s.distance_to_stop_m >= 0.0).then_some(s.distance_to_stop_m),
            advisory: s.advisory.clone(),
            spat_age_s: (s.spat_age_s >= 0.0).then_some(s.spat_age_s),
            position: position.map(|(p, _)| p),
            heading_rad: position.map(|(_, h)| h),
            clock_offset_s: clock_offset(&s.header),
            spat_refused: s.spat_refused,
            all_stop: Some(s.all_stop),
            gps: (s.gps_hdop >= 0.0).then_some((s.gps_hdop, s.gps_satellites)),
            ..Car::default()
        };
        let _ = t.send(Action::Status {
            car: n.clone(),
            car_state: Box::new(car),
        });
    });
}

/// A status's stamp (its car's clock) less this laptop's clock now, s;
/// none for a message without a stamp. The message's own travel (a few
/// ms on the lot's Wi-Fi) is in it.
fn clock_offset(h: &ros_glue::msg::std_msgs::Header) -> Option<f64> {
    let stamp = crate::session::stamp(h);
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?
        .as_secs_f64();
    (stamp > 0.0).then_some(stamp - now)
}

/// The operator's all-stop as the console sends it: the order, set or
/// not, every [`rsu::all_stop::PERIOD_S`] on [`rsu::all_stop::TOPIC`],
/// straight to every car and the RSU, signed with the lot's key when the
/// console can read it. Dropping it stops the sending (a car that holds
/// keeps holding).
pub struct AllStopSender {
    set: Arc<std::sync::atomic::AtomicBool>,
    running: Arc<std::sync::atomic::AtomicBool>,
}

impl std::fmt::Debug for AllStopSender {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "AllStopSender(set: {})", self.is_set())
    }
}

impl AllStopSender {
    /// Start sending (the node has joined ROS), signed by `signer` if
    /// given, as `operator`; each order sent recorded to `to_bag` too.
    ///
    /// # Errors
    /// If the topic cannot be advertised.
    pub fn start(
        signer: Option<rsu::auth::Signer>,
        operator: &str,
        to_bag: Option<crate::session_bag::TapOn>,
    ) -> Result<Self> {
        use std::sync::atomic::{AtomicBool, Ordering};
        let publisher = ros_glue::node::publish::<AllStop>(rsu::all_stop::TOPIC, 4)?;
        let set = Arc::new(AtomicBool::new(false));
        let running = Arc::new(AtomicBool::new(true));
        let (s, r, operator) = (Arc::clone(&set), Arc::clone(&running), operator.to_owned());
        let mut signer = signer;
        std::thread::spawn(move || {
            // Above any earlier console's: sequence numbers start at the
            // wall clock in microseconds.
            let mut seq = wall_ns() / 1000;
            while r.load(Ordering::Relaxed) {
                seq += 1;
                let order = rsu::all_stop::Order {
                    set: s.load(Ordering::Relaxed),
                    seq: u64::try_from(seq).unwrap_or(0),
                    stamp_ns: wall_ns(),
                    operator: operator.clone(),
                };
                let msg = all_stop_message(&order, signer.as_mut());
                // As a bag holds it: without encode_vec's length prefix.
                if let (Some(b), Ok(bytes)) = (&to_bag, rosrust::RosMsg::encode_vec(&msg)) {
                    b.record(bytes.get(4..).unwrap_or_default().to_vec());
                }
                let _ = publisher.send(msg);
                std::thread::sleep(Duration::from_secs_f64(rsu::all_stop::PERIOD_S));
            }
        });
        Ok(Self { set, running })
    }

    /// Set or release the order (sent from the next period on, within
    /// [`rsu::all_stop::PERIOD_S`]).
    pub fn order(&self, set: bool) {
        self.set.store(set, std::sync::atomic::Ordering::Relaxed);
    }

    #[must_use]
    pub fn is_set(&self) -> bool {
        self.set.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl Drop for AllStopSender {
    fn drop(&mut self) {
        self.running
            .store(false, std::sync::atomic::Ordering::Relaxed);
    }
}

/// The wall clock in ns since the epoch (what orders are stamped on).
fn wall_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}

/// An order as its ROS message, signed if `signer` is given.
#[must_use]
pub fn all_stop_message(
    order: &rsu::all_stop::Order,
    signer: Option<&mut rsu::auth::Signer>,
) -> AllStop {
    let (key_id, signature) = signer.map_or_else(
        || (String::new(), Vec::new()),
        |s| (s.key_id().to_owned(), s.sign(&order.bytes()).to_vec()),
    );
    let header = ros_glue::msg::std_msgs::Header {
        stamp: rosrust::Time::from_nanos(order.stamp_ns),
        ..Default::default()
    };
    AllStop {
        header,
        set: order.set,
        operator: order.operator.clone(),
        key_id,
        auth_seq: order.seq,
        signature,
    }
}

/// Ask the RSU for a plan on a worker thread; the answer comes back as an
/// action.
pub fn set_plan(tx: &Sender<Action>, mode: rsu::Mode, green_s: f64, red_s: f64) {
    let tx = tx.clone();
    std::thread::spawn(move || {
        let req = Checked(SetPlanReq {
            mode: mode.name().to_owned(),
            green_s,
            red_s,
        });
        let call = |name: &str, wait: Duration| -> Result<(bool, String)> {
            rosrust::wait_for_service(name, Some(wait))
                .map_err(|e| anyhow!("waiting for service {name}: {e}"))?;
            // The answer's lengths are checked before it is decoded.
            let client = rosrust::client::<CheckedService<SetPlan>>(name)
                .map_err(|e| anyhow!("connecting to service {name}: {e}"))?;
            let Checked(res) = client
                .req(&req)
                .map_err(|e| anyhow!("calling service {name}: {e}"))?
                .map_err(|e| anyhow!("service {name} failed: {e}"))?;
            Ok((res.ok, res.message))
        };
        let answer = call(SET_PLAN, SERVICE_WAIT).map(|(ok, message)| {
            if !ok {
                return (ok, message);
            }
            match call(SIM_SET_PLAN, Duration::from_millis(300)) {
                // No simulator (a real lot), or it agreed: the RSU's answer.
                Err(_) | Ok((true, _)) => (ok, message),
                Ok((false, why)) => (false, format!("{message}; the simulator refused: {why}")),
            }
        });
        let (ok, message) = answer.unwrap_or_else(|e| (false, format!("{e:#}")));
        let _ = tx.send(Action::from(super::LightAction::PlanAnswer { ok, message }));
    });
}

/// The RSU's standard broadcast on `group`, each datagram decoded into the
/// V2X screen's text (at most five a second of each kind: the screen
/// shows the last) and judged against the lot's root certificate `root`
/// if the broadcast is secured, on a thread of its own until the
/// console's channel closes.
pub fn listen_to_broadcast(
    group: std::net::SocketAddrV4,
    root: Option<std::path::PathBuf>,
    tx: &Sender<Action>,
) {
    use super::V2xAction;
    let tx = tx.clone();
    std::thread::spawn(move || {
        let mut trust = match root.as_deref().map(crate::v2x_cmd::trust).transpose() {
            Ok(t) => t,
            Err(e) => {
                let _ = tx.send(Action::Notice(format!("V2X: {e:#}")));
                None
            }
        };
        let interface = v2x::net::default_interface();
        let rx = match v2x::net::Receiver::join(group, interface) {
            Ok(r) => r,
            Err(e) => {
                let _ = tx.send(Action::Notice(format!(
                    "V2X: cannot join {group} on {interface}: {e}"
                )));
                return;
            }
        };
        let mut buf = vec![0u8; v2x::wire::MAX_DATAGRAM + 1];
        // When each kind was last passed on (`None`: never).
        let mut last: [Option<std::time::Instant>; 2] = [None; 2];
        loop {
            let Ok(got) = rx.recv(&mut buf, Duration::from_millis(200)) else {
                return;
            };
            let Some(n) = got else { continue };
            let wall = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0.0, |d| d.as_secs_f64());
            let action = match v2x::wire::open(&buf[..n]) {
                Ok(r) => {
                    let spatem = matches!(r.message, v2x::Message::Spatem(_));
                    let k = usize::from(spatem);
                    if last[k].is_some_and(|t| t.elapsed() < Duration::from_millis(200)) {
                        // Stepped all the same: the replay state moves on.
                        if let Some(t) = trust.as_mut() {
                            crate::v2x_cmd::verdict(t, &buf[..n], wall);
                        }
                        continue;
                    }
                    last[k] = Some(std::time::Instant::now());
                    V2xAction::Heard {
                        spatem,
                        text: crate::v2x_cmd::describe_with_verdict(
                            &r,
                            &buf[..n],
                            wall,
                            trust.as_mut(),
                        ),
                    }
                }
                Err(e) => V2xAction::Refused(e.to_string()),
            };
            if tx.send(action.into()).is_err() {
                return;
            }
        }
    });
}
