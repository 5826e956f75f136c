//! The rsu node's view of the cars on the bus: a thread asks the master
//! for every `/<car>/odom` topic (`nav_msgs/Odometry`, the course's plane)
//! once a second and subscribes each new one; each message goes into a
//! [`Sightings`], and every SPaT carries the queues it gives
//! ([`crate::sightings`]). The master may hang behind a dead link: the asking
//! runs on its own thread, never on the light's loop.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use ros_glue::msg::nav_msgs::Odometry;
use waypoints::{Enu, Route};

use crate::queue::QueueParams;
use crate::sightings::{Queue, Sightings, MAX_CARS};

/// How often the master is asked for new cars.
const FIND_EVERY: Duration = Duration::from_secs(1);

/// The cars the RSU follows.
#[derive(Debug)]
pub struct Cars {
    route: Arc<Route>,
    watch: Arc<Mutex<Sightings>>,
    params: QueueParams,
}

/// `/<name>/odom` → `name` (one level: a car's own namespace).
#[must_use]
pub fn vehicle_of(topic: &str) -> Option<&str> {
    let name = topic.strip_prefix('/')?.strip_suffix("/odom")?;
    (!name.is_empty() && !name.contains('/')).then_some(name)
}

impl Cars {
    /// Follow the cars of the course `--course` names (`course`): those
    /// named in `only` (`--car`), or (empty) any.
    pub fn follow(course: &str, only: &[String]) -> anyhow::Result<Self> {
        if let Some(bad) = only
            .iter()
            .find(|n| vehicle_of(&format!("/{n}/odom")).is_none())
        {
            anyhow::bail!("--car {bad:?}: a car's name is one ROS name, without '/'");
        }
        let (course, route) = ros_glue::node::course(course)?;
        Ok(Self::start(route, course.speed_limit_mps, only.to_vec()))
    }

    /// Start looking for cars on `route`, whose top speed is the course's
    /// limit: those named in `only`, or (empty) any.
    #[must_use]
    pub fn start(route: Route, speed_limit_mps: f64, only: Vec<String>) -> Self {
        let cars = Self {
            route: Arc::new(route),
            watch: Arc::default(),
            params: QueueParams::automated(speed_limit_mps),
        };
        let (route, watch) = (Arc::clone(&cars.route), Arc::clone(&cars.watch));
        std::thread::spawn(move || find(&route, &watch, &only));
        cars
    }

    /// Each group's queue at ROS time `now_s` for the light as `spat`
    /// shows it. In four-way mode the approaches' greens exclude each
    /// other: a car must clear the zone in its green. (A light held in
    /// manual mode has no green that ends.)
    #[must_use]
    pub fn queues(&self, spat: &crate::Spat, now_s: f64) -> Vec<Queue> {
        let greens = crate::sightings::greens_of(spat);
        let conflicting = spat.mode == crate::Mode::FourWay;
        self.watch.lock().map_or_else(
            |_| Vec::new(),
            |mut w| w.queues(&self.route, &greens, (&self.params, conflicting), now_s),
        )
    }
}

/// Ask the master for odometry topics and subscribe each new one (of
/// `only`, if it names any), until ROS shuts down. A topic no longer on
/// the master's list is let go: its room is another car's.
fn find(route: &Arc<Route>, watch: &Arc<Mutex<Sightings>>, only: &[String]) {
    let mut subs: BTreeMap<String, rosrust::Subscriber> = BTreeMap::new();
    let refused: Arc<Mutex<BTreeSet<String>>> = Arc::default();
    while rosrust::is_ok() {
        let Ok(topics) = rosrust::topics() else {
            std::thread::sleep(FIND_EVERY);
            continue;
        };
        let odometry: Vec<(&str, &str)> = topics
            .iter()
            .filter(|t| t.datatype == "nav_msgs/Odometry")
            .filter_map(|t| Some((t.name.as_str(), vehicle_of(&t.name)?)))
            .filter(|(_, car)| only.is_empty() || only.iter().any(|o| o == car))
            .collect();
        subs.retain(|topic, _| odometry.iter().any(|(t, _)| t == topic));
        for &(topic, name) in &odometry {
            if subs.contains_key(topic) || subs.len() >= MAX_CARS {
                continue;
            }
            let (route, watch, refused) =
                (Arc::clone(route), Arc::clone(watch), Arc::clone(&refused));
            let vehicle = name.to_owned();
            let sub = ros_glue::node::subscribe(topic, 2, move |o: Odometry| {
                on_odometry(&route, &watch, &refused, &vehicle, &o);
            });
            match sub {
                Ok(s) => {
                    tracing::info!(car = name, "following its odometry for the queue");
                    subs.insert(topic.to_owned(), s);
                }
                Err(e) => tracing::warn!("{e:#}"),
            }
        }
        std::thread::sleep(FIND_EVERY);
    }
}

/// One odometry message into the watch; the first refusal of each car
/// is logged (a car off the lanes sends twenty a second).
fn on_odometry(
    route: &Route,
    watch: &Mutex<Sightings>,
    refused: &Mutex<BTreeSet<String>>,
    vehicle: &str,
    o: &Odometry,
) {
    let q = &o.pose.pose.orientation;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    let p = Enu::new(o.pose.pose.position.x, o.pose.pose.position.y);
    let now_s = rosrust::now().seconds();
    let Ok(mut w) = watch.lock() else {
        return;
    };
    let result = w.odometry(route, vehicle, (p, yaw), o.twist.twist.linear.x, now_s);
    drop(w);
    let Ok(mut r) = refused.lock() else {
        return;
    };
    match result {
        Ok(()) => {
            r.remove(vehicle);
        }
        Err(e) => {
            if r.insert(vehicle.to_owned()) {
                tracing::warn!("{e}: not in the queue");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_cars_odometry_topic_names_it() {
        assert_eq!(super::vehicle_of("/car1/odom"), Some("car1"));
        assert_eq!(super::vehicle_of("/a/b/odom"), None);
        assert_eq!(super::vehicle_of("/odom"), None);
        assert_eq!(super::vehicle_of("//odom"), None);
        assert_eq!(super::vehicle_of("/car1/gps"), None);
    }
}
