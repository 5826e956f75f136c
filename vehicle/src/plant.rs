//! The simulator node's world as pure logic. [`Plant`] is a car body that
//! follows velocity commands (a ROS `geometry_msgs/Twist`: forward speed
//! and yaw rate) within the car's limits, as GazelleSim's cars do;
//! [`Fleet`] steps many of them on a route and judges them with the
//! simulator's one [`Progress`] rule; [`RunSummary`] is the end-of-run
//! summary the node writes and `station run` reads. The driving logic
//! lives in the vehicle node ([`crate::onboard`]).

use rsu::LightState;
use serde::{Deserialize, Serialize};
use waypoints::{LaneRoute, Route, Tracker};

use crate::dynamics::{Longitudinal, Pose};
use crate::metrics::figures;
use crate::params::Limits;
use crate::sim::{lane_of, Progress, SimError, Stepped};

/// How quickly the drive-by-wire closes a speed error, s (a first-order
/// response, then the car's acceleration and jerk limits).
pub const SPEED_RESPONSE_S: f64 = 0.25;

/// A simulated car body on a lane.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    pub pose: Pose,
    pub lon: Longitudinal,
    /// Ground truth progress along the lane (for laps and violations).
    pub tracker: Tracker,
    /// The last command: speed (m/s) and yaw rate (rad/s); held until the
    /// next one arrives.
    pub command: (f64, f64),
}

impl Plant {
    /// A car at rest at `start_m` along `lane`.
    #[must_use]
    pub fn at(lane: &LaneRoute, start_m: f64) -> Self {
        let tracker = Tracker::at(lane, start_m);
        let (p, dir) = lane.line.pose_at(tracker.progress_m());
        Self {
            pose: Pose::new(p, dir),
            lon: Longitudinal::default(),
            tracker,
            command: (0.0, 0.0),
        }
    }

    /// Advance by `dt_s` under the held command.
    pub fn step(&mut self, lane: &LaneRoute, dt_s: f64, lim: &Limits) {
        let (speed, yaw_rate) = self.command;
        let a_cmd = (speed.max(0.0) - self.lon.v_mps) / SPEED_RESPONSE_S;
        self.lon.step(a_cmd, dt_s, lim);
        let v = self.lon.v_mps;
        let k_max = lim.max_curvature();
        let kappa = if v > 0.05 {
            (yaw_rate / v).clamp(-k_max, k_max)
        } else {
            0.0
        };
        self.pose.step(v, kappa, dt_s);
        self.tracker.update(lane, self.pose.position());
    }
}

/// One car of a [`Fleet`].
#[derive(Debug, Clone, PartialEq)]
pub struct FleetCar {
    pub name: String,
    /// Index of its lane in the route.
    pub lane: usize,
    pub plant: Plant,
    pub progress: Progress,
    /// The signal group of each of its lane's stops.
    groups: Vec<String>,
    /// (time since the start s, speed m/s) of every step, for the figures.
    trace_t: Vec<f64>,
    trace_v: Vec<f64>,
    /// Times it ran into the car ahead, and whether it touches it now.
    collisions: u32,
    touching: bool,
}

/// The simulator node's world: car bodies on a route that follow the
/// commands their drivers send, and the lamps of its own light (the same
/// plan as the RSU's, from the same start), judged by the same
/// [`Progress`] rule as [`crate::sim::World`]. Ground truth is the light
/// in the world, never a topic: a forged SPaT can fool a car but not the
/// judge. Time is a parameter: the node steps it at its own pace.
#[derive(Debug, Clone)]
pub struct Fleet {
    route: Route,
    cars: Vec<FleetCar>,
    limits: Limits,
    light: rsu::Light,
    /// Simulated time since the start, s (the light's time too).
    t_s: f64,
}

/// Where a car of a [`Fleet`] starts.
#[derive(Debug, Clone, PartialEq)]
pub struct CarStart {
    pub name: String,
    pub lane: String,
    /// Metres along the lane; `None`: 1 m before its first stop point.
    pub start_m: Option<f64>,
}

impl Fleet {
    /// Cars at rest where `starts` put them, each to drive `laps` laps (0:
    /// until stopped).
    pub fn new(
        route: Route,
        starts: &[CarStart],
        laps: f64,
        limits: Limits,
        plan: rsu::SignalPlan,
    ) -> Result<Self, SimError> {
        if !(laps.is_finite() && laps >= 0.0) {
            return Err(SimError::Bad {
                field: "laps",
                value: laps.to_string(),
                why: "must be a finite number of laps, at least 0",
            });
        }
        let mut cars = Vec::new();
        for s in starts {
            let lane = lane_of(&route, &s.name, &s.lane)?;
            if cars.iter().any(|c: &FleetCar| c.name == s.name) {
                return Err(SimError::Bad {
                    field: "cars",
                    value: s.name.clone(),
                    why: "a car's name may appear only once",
                });
            }
            let lr = &route.lanes()[lane];
            let start_m = s
                .start_m
                .unwrap_or_else(|| lr.stops().first().map_or(0.0, |st| st.stop_m - 1.0));
            if !start_m.is_finite() {
                return Err(SimError::Bad {
                    field: "start_m",
                    value: start_m.to_string(),
                    why: "must be a finite distance along the lane",
                });
            }
            let plant = Plant::at(lr, start_m);
            cars.push(FleetCar {
                name: s.name.clone(),
                lane,
                progress: Progress::new(lr, &plant.tracker, laps),
                plant,
                groups: lr
                    .stops()
                    .iter()
                    .map(|st| st.signal_group.clone())
                    .collect(),
                trace_t: Vec::new(),
                trace_v: Vec::new(),
                collisions: 0,
                touching: false,
            });
        }
        for c in &cars {
            if let Some(g) = c.groups.iter().find(|g| !plan.groups().contains(g)) {
                return Err(SimError::UnknownGroup {
                    vehicle: c.name.clone(),
                    group: g.clone(),
                });
            }
        }
        Ok(Self {
            route,
            cars,
            limits,
            light: rsu::Light::new(plan, std::time::Duration::ZERO),
            t_s: 0.0,
        })
    }

    fn light_time(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(self.t_s.max(0.0))
    }

    /// What each signal group's lamp shows now.
    pub fn lamps(&mut self) -> Vec<(String, LightState)> {
        let now = self.light_time();
        self.light
            .snapshot(now)
            .groups
            .into_iter()
            .map(|g| (g.name, g.state))
            .collect()
    }

    /// An edit of the world's light (as the RSU's, at the next boundary).
    pub fn edit_light(
        &mut self,
        edit: rsu::Edit,
    ) -> Result<rsu::light::Accepted, rsu::EditRefused> {
        let now = self.light_time();
        self.light.edit(edit, now)
    }

    #[must_use]
    pub fn route(&self) -> &Route {
        &self.route
    }

    #[must_use]
    pub fn cars(&self) -> &[FleetCar] {
        &self.cars
    }

    /// Simulated time since the start, s.
    #[must_use]
    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    /// Car `i`'s latest command (forward speed m/s, yaw rate rad/s), held
    /// until the next one.
    pub fn command(&mut self, i: usize, speed_mps: f64, yaw_rate: f64) {
        if let Some(c) = self.cars.get_mut(i) {
            c.plant.command = (speed_mps, yaw_rate);
        }
    }

    /// Whether every car has ended its run: its laps done and the crossing
    /// after them cleared (never, with 0 laps).
    #[must_use]
    pub fn done(&self) -> bool {
        !self.cars.is_empty() && self.cars.iter().all(|c| c.progress.done())
    }

    /// Advance every car by `dt_s` under its held command, judged by the
    /// lamps at the step's start. A car whose run has ended is held at rest.
    /// Returns what each car did (same order as [`cars`](Self::cars)).
    pub fn step(&mut self, dt_s: f64) -> Vec<Stepped> {
        let lamps = self.lamps();
        let lamps = &lamps;
        let t_end = self.t_s + dt_s;
        let lim = self.limits;
        let out = self
            .cars
            .iter_mut()
            .map(|c| {
                // The figures end with the run (a car held at rest after
                // it is not stopping at a light).
                let running = !c.progress.done();
                if !running {
                    c.plant.command = (0.0, 0.0);
                }
                let lane = &self.route.lanes()[c.lane];
                let before = c.plant.tracker.odometer_m(lane);
                c.plant.step(lane, dt_s, &lim);
                let groups = &c.groups;
                let stepped = c.progress.advance(
                    lane,
                    &c.plant.tracker,
                    before,
                    t_end,
                    lim.length_m,
                    |stop| {
                        lamps
                            .iter()
                            .any(|(g, s)| *g == groups[stop] && *s == LightState::Green)
                    },
                );
                if running {
                    c.trace_t.push(t_end);
                    c.trace_v.push(c.plant.lon.v_mps);
                }
                stepped
            })
            .collect();
        self.t_s = t_end;
        self.detect_contact();
        out
    }

    /// Count each car that runs into the car ahead on its lane (bumper to
    /// bumper below zero; on a loop the first car's is the last one, a lap
    /// on). A car whose run has ended has left the lot.
    fn detect_contact(&mut self) {
        let length = self.limits.length_m;
        for (k, lane) in self.route.lanes().iter().enumerate() {
            let mut on: Vec<(f64, usize)> = self
                .cars
                .iter()
                .enumerate()
                .filter(|(_, c)| c.lane == k && !c.progress.done())
                .map(|(i, c)| (c.plant.tracker.progress_m(), i))
                .collect();
            on.sort_by(|a, b| a.0.total_cmp(&b.0));
            let n = on.len();
            for j in 0..n {
                let (s, i) = on[j];
                let ahead = match (j + 1 < n, lane.line.closed() && n > 1) {
                    (true, _) => Some(on[j + 1].0),
                    (false, true) => Some(on[0].0 + lane.length_m()),
                    (false, false) => None,
                };
                let touching = ahead.is_some_and(|a| a - s < length);
                let c = &mut self.cars[i];
                if touching && !c.touching {
                    c.collisions += 1;
                }
                c.touching = touching;
            }
        }
    }

    /// The run's summary, one entry per car.
    #[must_use]
    pub fn summary(&self) -> RunSummary {
        RunSummary {
            cars: self
                .cars
                .iter()
                .map(|c| {
                    let lane = &self.route.lanes()[c.lane];
                    let f = figures(&c.trace_t, &c.trace_v).unwrap_or_default();
                    CarSummary {
                        name: c.name.clone(),
                        lane: lane.name.clone(),
                        finished: c.progress.finished(),
                        finished_s: c.progress.finished_at_s,
                        end_fair_s: c.progress.cleared_at_s,
                        red_light_violations: c.progress.red_light_violations,
                        stops: f.stops,
                        distance_m: c.progress.distance_m(lane, &c.plant.tracker),
                        speed_mps: c.plant.lon.v_mps,
                        avg_velocity_mps: f.avg_velocity_mps,
                        abs_accel_run: f.abs_accel_run,
                        abs_accel_window: f.abs_accel_window,
                        collisions: c.collisions,
                    }
                })
                .collect(),
        }
    }
}

/// One car's figures at the end of a simulator node's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarSummary {
    pub name: String,
    pub lane: String,
    pub finished: bool,
    /// When it finished its laps, s since the start.
    pub finished_s: Option<f64>,
    /// When its run ended: the crossing after the last lap cleared, s.
    #[serde(default)]
    pub end_fair_s: Option<f64>,
    pub red_light_violations: u32,
    pub stops: u32,
    pub distance_m: f64,
    /// Its speed at the end, m/s.
    pub speed_mps: f64,
    pub avg_velocity_mps: f64,
    /// ∫|a|dt over the run and in the paper's window, m/s.
    pub abs_accel_run: f64,
    pub abs_accel_window: f64,
    /// Times it ran into the car ahead on its lane.
    #[serde(default)]
    pub collisions: u32,
}

/// The simulator node's end-of-run summary: written by the node (JSON, to
/// stdout and to `--summary FILE`), read back by `station run`. One type
/// for the writer and the reader.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSummary {
    pub cars: Vec<CarSummary>,
}

/// A car whose node has sent no command for this long (simulated s) is
/// braked to a stop, as a drive-by-wire's watchdog would: a node that
/// died must not leave its car driving at its last speed.
pub const COMMAND_TIMEOUT_S: f64 = 0.5;

/// A car whose last command is older than this (simulated s, three of its
/// 20 Hz control periods) lags behind the simulator: a loaded machine
/// that has not scheduled its node. The simulator holds its clock for it.
pub const LAG_S: f64 = 0.15;

/// The cars' commands as the simulator counts them: when each car's count
/// last changed (simulated s), which nodes lag behind the clock, and
/// which the watchdog stops. A simulator that runs faster than real time
/// must not outrun a node the machine has not yet run (its car would
/// drive on a stale command, through a red its node saw); it holds its
/// clock for a node that lags, and only for a while: a node silent that
/// long is gone (killed, crashed), and the watchdog stops its car.
#[derive(Debug, Clone, PartialEq)]
pub struct Commands {
    /// Per car: the count, and when it last changed.
    heard: Vec<(u64, f64)>,
    /// Per car: the count at which the simulator stopped waiting for it.
    given_up: Vec<Option<u64>>,
}

impl Commands {
    /// `n` cars, none heard yet, at simulated `t_s`.
    #[must_use]
    pub fn new(n: usize, t_s: f64) -> Self {
        Self {
            heard: vec![(0, t_s); n],
            given_up: vec![None; n],
        }
    }

    /// Car `i`'s node has sent `count` commands in all, seen at `t_s`.
    pub fn count(&mut self, i: usize, count: u64, t_s: f64) {
        if let Some(h) = self.heard.get_mut(i) {
            if h.0 != count {
                *h = (count, t_s);
            }
        }
    }

    /// The cars whose nodes lag at `t_s` and are still waited for.
    fn waited_for(&self, t_s: f64) -> impl Iterator<Item = usize> + '_ {
        self.heard
            .iter()
            .zip(&self.given_up)
            .enumerate()
            .filter(move |(_, (&(n, at), &gave))| t_s - at > LAG_S && gave != Some(n))
            .map(|(i, _)| i)
    }

    /// Whether a car's node lags at `t_s` and is still waited for.
    #[must_use]
    pub fn lagging(&self, t_s: f64) -> bool {
        self.waited_for(t_s).next().is_some()
    }

    /// Stop waiting for the nodes that lag at `t_s` (until they send again).
    pub fn give_up(&mut self, t_s: f64) -> Vec<usize> {
        let out: Vec<usize> = self.waited_for(t_s).collect();
        for &i in &out {
            self.given_up[i] = Some(self.heard[i].0);
        }
        out
    }

    /// Whether car `i`'s node has been quiet past the watchdog's limit.
    #[must_use]
    pub fn quiet(&self, i: usize, t_s: f64) -> bool {
        self.heard
            .get(i)
            .is_none_or(|&(_, at)| t_s - at > COMMAND_TIMEOUT_S)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A light that holds: all red, or `green` green.
    fn held(green: Option<&str>) -> rsu::SignalPlan {
        let course = waypoints::builtin::campus_lot();
        let mut cfg = rsu::PlanConfig::fixed(course.signal_groups(), rsu::Mode::Manual, 25.0, 25.0);
        if let Some(g) = green {
            cfg.hold = rsu::Hold::Green(g.into());
        }
        rsu::SignalPlan::new(cfg).unwrap()
    }

    fn fleet_with(laps: f64, plan: rsu::SignalPlan) -> Fleet {
        let route = Route::new(&waypoints::builtin::campus_lot()).unwrap();
        let starts = [CarStart {
            name: "car1".into(),
            lane: "northbound".into(),
            start_m: None,
        }];
        Fleet::new(route, &starts, laps, Limits::default(), plan).unwrap()
    }

    fn fleet(laps: f64) -> Fleet {
        fleet_with(laps, held(None))
    }

    /// Command car 0 to `speed` along its lane (pure pursuit steers).
    fn drive(f: &mut Fleet, speed: f64) {
        let c = &f.cars()[0];
        let lane = &f.route().lanes()[c.lane];
        let v = c.plant.lon.v_mps.max(0.1);
        let kappa = crate::dynamics::pure_pursuit(
            lane,
            c.plant.tracker.segment(),
            c.plant.tracker.progress_m(),
            &c.plant.pose,
            v,
            Limits::default().max_curvature(),
        );
        f.command(0, speed, v * kappa);
    }

    #[test]
    fn a_car_driven_into_a_red_zone_is_counted_at_each_entry_and_ends_past_the_zone() {
        let mut f = fleet(1.0);
        let mut entered = 0;
        // Full speed ahead through the red light, one lap, and the crossing
        // after it.
        for _ in 0..2000 {
            drive(&mut f, 3.0);
            let j = f.step(0.05);
            entered += u32::from(j[0].entered_on_red);
            if f.done() {
                break;
            }
        }
        assert!(f.done(), "the run ends");
        // Once per passage of the stop point: the start (1 m before it) and
        // after the lap (it finishes 1 m before it again, and the run ends
        // past the zone).
        assert_eq!(entered, 2);
        let s = f.summary();
        assert_eq!(s.cars[0].red_light_violations, 2);
        assert!(s.cars[0].finished);
        let (lap_end, end) = (s.cars[0].finished_s.unwrap(), s.cars[0].end_fair_s.unwrap());
        assert!(end > lap_end, "{end} after {lap_end}");
        let lane = &f.route().lanes()[0];
        let stop = &lane.stops()[0];
        let past = lane.length_m() + 1.0 + stop.zone_m + Limits::default().length_m;
        assert!(
            (s.cars[0].distance_m - past).abs() < 0.5,
            "{} against {past}",
            s.cars[0].distance_m
        );
        // A finished car is held at rest.
        for _ in 0..100 {
            drive(&mut f, 3.0);
            f.step(0.05);
        }
        assert!(f.cars()[0].plant.lon.v_mps < 0.01);
    }

    #[test]
    fn on_green_nothing_is_counted() {
        let route = Route::new(&waypoints::builtin::campus_lot()).unwrap();
        let group = route.lanes()[0].stops()[0].signal_group.clone();
        let mut f = fleet_with(1.0, held(Some(&group)));
        for _ in 0..200 {
            drive(&mut f, 3.0);
            assert!(!f.step(0.05)[0].entered_on_red);
        }
    }

    #[test]
    fn the_summary_reads_back_as_written() {
        let s = fleet(1.0).summary();
        let json = serde_json::to_string(&s).unwrap();
        let back: RunSummary = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn bad_fleets_are_refused() {
        let route = Route::new(&waypoints::builtin::campus_lot()).unwrap();
        let car = |lane: &str| CarStart {
            name: "car1".into(),
            lane: lane.into(),
            start_m: None,
        };
        let err = Fleet::new(
            route.clone(),
            &[car("west")],
            1.0,
            Limits::default(),
            held(None),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "vehicle \"car1\": lane \"west\" is not in the course"
        );
        let err = Fleet::new(
            route.clone(),
            &[car("northbound"), car("southbound")],
            1.0,
            Limits::default(),
            held(None),
        )
        .unwrap_err();
        assert!(err.to_string().contains("only once"), "{err}");
        let err = Fleet::new(
            route,
            &[car("northbound")],
            f64::NAN,
            Limits::default(),
            held(None),
        )
        .unwrap_err();
        assert!(err.to_string().starts_with("laps: NaN"), "{err}");
    }

    #[test]
    fn a_lagging_node_is_waited_for_a_dead_one_given_up_and_its_car_stopped() {
        let mut c = Commands::new(2, 1.0);
        c.count(0, 1, 1.0);
        c.count(1, 1, 1.0);
        assert!(!c.lagging(1.1), "both heard 0.1 s ago");
        c.count(0, 2, 1.1);
        assert!(c.lagging(1.2), "car 1 silent for 0.2 s: hold the clock");
        // The machine ran its node: it answers and the clock goes on.
        c.count(1, 2, 1.2);
        assert!(!c.lagging(1.2));
        // Car 1's node dies: waited for, then given up.
        c.count(0, 3, 1.4);
        assert!(c.lagging(1.4));
        assert_eq!(c.give_up(1.4), [1]);
        assert!(!c.lagging(1.45), "not waited for again");
        assert!(!c.quiet(1, 1.65), "0.45 s: its last command still holds");
        assert!(c.quiet(1, 1.75), "0.55 s: the watchdog stops its car");
        // Restarted, it is waited for again once it has spoken.
        c.count(0, 9, 2.0);
        c.count(1, 4, 2.0);
        assert!(!c.quiet(1, 2.0));
        assert!(!c.lagging(2.0));
    }
}
