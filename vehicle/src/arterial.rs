//! A benchmark scenario that SUMO can run too: a row of long one-lane
//! loops ("arterials"), each with fixed-time lights at even spacing and
//! cars spread evenly along it, all with car following. [`Arterials`]
//! builds it as our course and vehicles and writes it as SUMO's plain XML
//! network (nodes and edges for `netconvert`), its lights' programs and its
//! routes, so the two simulators run the same traffic side by side (the
//! `traffic_bench` command of the system tests). Pure: text out, no I/O.

use std::fmt::Write as _;

use rsu::{Mode, SignalPlan};
use waypoints::{Approach, Course, Enu, Intersection, Lane, LatLon, LocalFrame};

use crate::driver::DriverKind;
use crate::following::{MIN_GAP_M, TIME_GAP_S};
use crate::params::Limits;
use crate::sim::{GpsConfig, SimConfig, SimError, VehicleSpec, World};

/// The scenario's size and its light.
#[derive(Debug, Clone, PartialEq)]
pub struct Arterials {
    pub loops: usize,
    /// Length of each loop, m.
    pub length_m: f64,
    /// Lights per loop, evenly spaced.
    pub lights_per_loop: usize,
    pub cars_per_loop: usize,
    pub green_s: f64,
    pub red_s: f64,
    /// The course's speed limit, m/s (50 km/h).
    pub speed_limit_mps: f64,
    pub driver: DriverKind,
    /// Open lanes ("corridors"): each a straight road from its first
    /// waypoint to its last, its cars packed at its start, every car's run
    /// to the end (ours only: the SUMO files are of the loops).
    pub open: bool,
}

impl Default for Arterials {
    /// Ten 6 km loops, twelve lights each (25/25 s), 100 cars per loop:
    /// 1,000 cars.
    fn default() -> Self {
        Self {
            loops: 10,
            length_m: 6000.0,
            lights_per_loop: 12,
            cars_per_loop: 100,
            green_s: 25.0,
            red_s: 25.0,
            speed_limit_mps: 13.89,
            driver: DriverKind::NonAdaptive,
            open: false,
        }
    }
}

/// Gap between neighbouring cars' fronts at the start of a corridor, m.
const CORRIDOR_START_GAP_M: f64 = 20.0;

/// Waypoint spacing of the loops, m (as recorded in the lot).
const SPACING_M: f64 = 3.0;
/// Length of each light's crossing zone along the loop, m.
const ZONE_M: f64 = 10.0;
/// Centre to centre distance of neighbouring loops, m.
const ROW_M: f64 = 2500.0;
/// Where the row is, on the campus lot's origin.
const ORIGIN: LatLon = LatLon {
    lat_deg: 42.0,
    lon_deg: -83.0,
};

impl Arterials {
    /// Open corridors: `lanes` straight 6 km lanes, five lights each
    /// (25/25 s), `cars` per lane packed at the start, at most 11.1 m/s
    /// (40 km/h), every car to the end of its lane.
    #[must_use]
    pub fn corridors(lanes: usize, cars: usize, driver: DriverKind) -> Self {
        Self {
            loops: lanes,
            lights_per_loop: 5,
            cars_per_loop: cars,
            speed_limit_mps: 11.1,
            driver,
            open: true,
            ..Self::default()
        }
    }

    fn radius_m(&self) -> f64 {
        self.length_m / std::f64::consts::TAU
    }

    /// Centre of loop `k` in the local plane.
    fn centre(&self, k: usize) -> Enu {
        let x = (k as f64 - (self.loops as f64 - 1.0) / 2.0) * ROW_M;
        Enu::new(x, 0.0)
    }

    /// The point `s_m` along loop `k` (counter-clockwise from the east),
    /// or along corridor `k` (northwards).
    fn at(&self, k: usize, s_m: f64) -> Enu {
        let c = self.centre(k);
        if self.open {
            return Enu::new(c.east_m, c.north_m - self.length_m / 2.0 + s_m);
        }
        let r = self.radius_m();
        let a = s_m / r;
        Enu::new(c.east_m + r * a.cos(), c.north_m + r * a.sin())
    }

    /// Where light `j` is along a lane, m: evenly round a loop from its
    /// start; a corridor's in the middle of each of its stretches.
    fn light_s(&self, j: usize) -> f64 {
        let j = if self.open { j as f64 + 0.5 } else { j as f64 };
        self.length_m * j / self.lights_per_loop as f64
    }

    /// Our course: one closed lane per loop, its lights as intersections of
    /// one approach each, all of loop `k` in signal group `g{k}`.
    #[must_use]
    pub fn course(&self) -> Course {
        let frame = LocalFrame::new(ORIGIN);
        let n = (self.length_m / SPACING_M).round().max(3.0) as usize;
        // A corridor's last waypoint is at its far end.
        let points = if self.open { n + 1 } else { n };
        let lanes = (0..self.loops)
            .map(|k| Lane {
                name: format!("loop{k}"),
                closed: !self.open,
                points_deg: (0..points)
                    .map(|i| frame.to_geo(self.at(k, self.length_m * i as f64 / n as f64)))
                    .collect(),
            })
            .collect();
        let intersections = (0..self.loops)
            .flat_map(|k| (0..self.lights_per_loop).map(move |j| (k, j)))
            .map(|(k, j)| {
                // A little after the light's point, so the stop sits on a
                // segment rather than a vertex.
                let s = self.light_s(j) + 1.0;
                Intersection {
                    id: format!("x{k}_{j}"),
                    approaches: vec![Approach {
                        lane: format!("loop{k}"),
                        stop_deg: frame.to_geo(self.at(k, s)),
                        end_deg: frame.to_geo(self.at(k, s + ZONE_M)),
                        signal_group: format!("g{k}"),
                    }],
                }
            })
            .collect();
        Course {
            name: "arterials".into(),
            origin_deg: ORIGIN,
            speed_limit_mps: self.speed_limit_mps,
            lanes,
            intersections,
        }
    }

    /// The light: every loop's lights in one crosswalk plan (all change
    /// together).
    pub fn plan(&self) -> Result<SignalPlan, rsu::PlanError> {
        let groups: Vec<String> = (0..self.loops).map(|k| format!("g{k}")).collect();
        let groups: Vec<&str> = groups.iter().map(String::as_str).collect();
        SignalPlan::fixed(&groups, Mode::Crosswalk, self.green_s, self.red_s)
    }

    /// Where the cars of a loop start, m along it: evenly spread, clear of
    /// the lights' zones (a corridor's: packed at its start).
    fn starts(&self) -> Vec<f64> {
        if self.open {
            // Packed from the start, the first car farthest along.
            return (0..self.cars_per_loop)
                .map(|i| (self.cars_per_loop - 1 - i) as f64 * CORRIDOR_START_GAP_M)
                .collect();
        }
        let gap = self.length_m / self.cars_per_loop.max(1) as f64;
        (0..self.cars_per_loop)
            .map(|i| (i as f64 * gap + gap / 2.0) % self.length_m)
            .collect()
    }

    /// The cars: `cars_per_loop` on each loop, at rest, driving on for
    /// ever (on a corridor, to its end).
    #[must_use]
    pub fn vehicles(&self) -> Vec<VehicleSpec> {
        (0..self.loops)
            .flat_map(|k| {
                self.starts()
                    .into_iter()
                    .enumerate()
                    .map(move |(i, s)| VehicleSpec {
                        name: format!("c{k}_{i}"),
                        lane: format!("loop{k}"),
                        driver: self.driver,
                        start_m: s,
                        start_speed_mps: 0.0,
                        laps: 0.0,
                    })
            })
            .collect()
    }

    /// The world for it: step `dt`, the course limit as every car's cap,
    /// no GPS, no trajectories kept, no end (a corridor's at its end),
    /// stepped on `threads` (0: one per core).
    pub fn world(&self, dt: std::time::Duration, threads: usize) -> Result<World, SimError> {
        let cfg = SimConfig {
            dt,
            threads,
            record: false,
            t_max_s: f64::INFINITY,
            max_speed_mps: Some(self.speed_limit_mps),
            gps: GpsConfig {
                rate_hz: 0,
                ..GpsConfig::default()
            },
            ..SimConfig::default()
        };
        let plan = self.plan().map_err(|e| SimError::Course(e.to_string()))?;
        World::new(&self.course(), plan, &self.vehicles(), cfg)
    }

    /// SUMO's plain nodes (`netconvert --node-files`): a traffic-light
    /// node at each light.
    #[must_use]
    pub fn sumo_nodes(&self) -> String {
        let mut s = String::from("<nodes>\n");
        for k in 0..self.loops {
            for j in 0..self.lights_per_loop {
                let p = self.at(k, self.light_s(j));
                let _ = writeln!(
                    s,
                    r#"  <node id="n{k}_{j}" x="{:.3}" y="{:.3}" type="traffic_light" tl="t{k}_{j}"/>"#,
                    p.east_m, p.north_m
                );
            }
        }
        s.push_str("</nodes>\n");
        s
    }

    /// SUMO's plain edges: one lane from each light to the next, shaped
    /// along the arc (so its length is the loop's).
    #[must_use]
    pub fn sumo_edges(&self) -> String {
        let mut s = String::from("<edges>\n");
        let per = self.length_m / self.lights_per_loop as f64;
        let pieces = (per / 25.0).ceil().max(1.0) as usize;
        for k in 0..self.loops {
            for j in 0..self.lights_per_loop {
                let next = (j + 1) % self.lights_per_loop;
                let shape: Vec<String> = (0..=pieces)
                    .map(|q| {
                        let p = self.at(k, self.light_s(j) + per * q as f64 / pieces as f64);
                        format!("{:.3},{:.3}", p.east_m, p.north_m)
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    r#"  <edge id="e{k}_{j}" from="n{k}_{j}" to="n{k}_{next}" numLanes="1" speed="{:.2}" shape="{}"/>"#,
                    self.speed_limit_mps,
                    shape.join(" ")
                );
            }
        }
        s.push_str("</edges>\n");
        s
    }

    /// SUMO's light programs: green then red, fixed time, no yellow (as
    /// ours), every light in phase.
    #[must_use]
    pub fn sumo_lights(&self) -> String {
        let mut s = String::from("<additional>\n");
        for k in 0..self.loops {
            for j in 0..self.lights_per_loop {
                let _ = writeln!(
                    s,
                    r#"  <tlLogic id="t{k}_{j}" type="static" programID="bench" offset="0"><phase duration="{}" state="G"/><phase duration="{}" state="r"/></tlLogic>"#,
                    self.green_s, self.red_s
                );
            }
        }
        s.push_str("</additional>\n");
        s
    }

    /// SUMO's routes: the IDM with our car's accelerations, gaps and
    /// length; each car from where ours starts, round its loop for `laps`.
    #[must_use]
    pub fn sumo_routes(&self, lim: &Limits, laps: usize) -> String {
        let mut s = String::from("<routes>\n");
        let _ = writeln!(
            s,
            r#"  <vType id="car" carFollowModel="IDM" accel="{}" decel="{}" emergencyDecel="{}" tau="{}" minGap="{}" length="{}" maxSpeed="{}" sigma="0" speedDev="0"/>"#,
            lim.comfort_accel_mps2,
            lim.comfort_brake_mps2,
            lim.max_brake_mps2,
            TIME_GAP_S,
            MIN_GAP_M,
            lim.length_m,
            self.speed_limit_mps
        );
        let per = self.length_m / self.lights_per_loop as f64;
        let n = self.lights_per_loop;
        // SUMO wants vehicles in order of departure; all leave at 0.
        for k in 0..self.loops {
            for (i, start) in self.starts().into_iter().enumerate() {
                let first = ((start / per).floor() as usize).min(n - 1);
                let pos = start - first as f64 * per;
                let edges: Vec<String> = (0..n * laps.max(1))
                    .map(|q| format!("e{k}_{}", (first + q) % n))
                    .collect();
                let _ = writeln!(
                    s,
                    r#"  <vehicle id="c{k}_{i}" type="car" depart="0" departPos="{pos:.2}" departSpeed="0"><route edges="{}"/></vehicle>"#,
                    edges.join(" ")
                );
            }
        }
        s.push_str("</routes>\n");
        s
    }

    /// SUMO's configuration for `duration_s` at `step_s`.
    #[must_use]
    pub fn sumo_config(&self, duration_s: f64, step_s: f64) -> String {
        format!(
            r#"<configuration>
  <input>
    <net-file value="arterials.net.xml"/>
    <route-files value="arterials.rou.xml"/>
    <additional-files value="arterials.tll.xml"/>
  </input>
  <time>
    <begin value="0"/>
    <end value="{duration_s}"/>
    <step-length value="{step_s}"/>
  </time>
  <processing>
    <time-to-teleport value="-1"/>
  </processing>
  <report>
    <no-step-log value="true"/>
    <no-warnings value="true"/>
    <duration-log.statistics value="true"/>
  </report>
</configuration>
"#
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_course_is_valid_and_measures_as_built() {
        let a = Arterials {
            loops: 2,
            cars_per_loop: 10,
            ..Arterials::default()
        };
        let c = a.course();
        assert!(waypoints::validate::validate(&c).is_empty());
        let route = waypoints::Route::new(&c).expect("route");
        for lane in route.lanes() {
            // The polygon of 3 m chords is a hair shorter than the arc.
            assert!(
                (lane.length_m() - 6000.0).abs() < 1.0,
                "{}",
                lane.length_m()
            );
            assert_eq!(lane.stops().len(), 12);
            assert!((lane.stops()[0].zone_m - ZONE_M).abs() < 0.05);
        }
        assert_eq!(a.vehicles().len(), 20);
        let plan = a.plan().expect("plan");
        assert_eq!(plan.groups().len(), 2);
    }

    #[test]
    fn the_sumo_files_name_every_light_edge_and_car() {
        let a = Arterials {
            loops: 2,
            lights_per_loop: 3,
            cars_per_loop: 4,
            ..Arterials::default()
        };
        let nodes = a.sumo_nodes();
        let edges = a.sumo_edges();
        let lights = a.sumo_lights();
        let routes = a.sumo_routes(&Limits::default(), 2);
        assert_eq!(nodes.matches("<node ").count(), 6);
        assert_eq!(edges.matches("<edge ").count(), 6);
        assert!(edges.contains(r#"id="e1_2" from="n1_2" to="n1_0""#));
        assert_eq!(lights.matches("<tlLogic ").count(), 6);
        assert!(
            lights.contains(r#"<phase duration="25" state="G"/><phase duration="25" state="r"/>"#)
        );
        assert_eq!(routes.matches("<vehicle ").count(), 8);
        // Each route goes round its loop twice, from where the car starts.
        let first = routes
            .lines()
            .find(|l| l.contains(r#"id="c0_0""#))
            .expect("car");
        assert!(
            first.contains(r#"edges="e0_0 e0_1 e0_2 e0_0 e0_1 e0_2""#),
            "{first}"
        );
        assert!(routes.contains(r#"carFollowModel="IDM""#));
    }

    /// Run `a`'s world to its end (or `t_max_s`): (every car done,
    /// collisions, red-light entries, the farthest any car got past the
    /// end of its lane, m).
    fn run_to_end(a: &Arterials, t_max_s: f64) -> (bool, u32, u32, f64) {
        let mut w = a
            .world(std::time::Duration::from_millis(100), 0)
            .expect("world");
        while !w.done() && w.t_s() < t_max_s {
            w.step();
        }
        let route = w.route().clone();
        let past = w
            .vehicles
            .iter()
            .map(|v| {
                let lane = &route.lanes()[v.lane_index()];
                let end = lane.line.pose_at(lane.length_m()).0;
                let dir = lane.line.pose_at(lane.length_m() - 1.0).0;
                // Along the lane's last metre, how far beyond its end.
                let (ux, uy) = (end.east_m - dir.east_m, end.north_m - dir.north_m);
                (v.pose.x_m - end.east_m) * ux + (v.pose.y_m - end.north_m) * uy
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let red = w
            .vehicles
            .iter()
            .map(crate::sim::Vehicle::red_light_violations)
            .sum();
        let done = w.vehicles.iter().all(|v| v.end_fair_s().is_some());
        (done && w.done(), w.collisions(), red, past)
    }

    #[test]
    fn on_open_corridors_every_car_finishes_at_the_end_and_none_collides() {
        for driver in [DriverKind::NonAdaptive, DriverKind::Glide] {
            let a = Arterials {
                length_m: 1500.0,
                lights_per_loop: 3,
                ..Arterials::corridors(2, 30, driver)
            };
            let c = a.course();
            assert!(waypoints::validate::validate(&c).is_empty());
            let (done, collisions, red, past) = run_to_end(&a, 1500.0);
            assert!(done, "{driver}: every car reaches the end of its lane");
            assert_eq!(collisions, 0, "{driver}");
            assert_eq!(red, 0, "{driver}");
            assert!(
                past <= 1e-6,
                "{driver}: never past the last waypoint: {past} m"
            );
        }
    }

    #[test]
    fn full_corridors_of_a_hundred_cars_at_11_m_s_end_without_collision() {
        // The issue's corridors: 6 km, five lights, 100 cars per lane.
        for driver in [DriverKind::NonAdaptive, DriverKind::Glide] {
            let a = Arterials::corridors(2, 100, driver);
            let (done, collisions, red, past) = run_to_end(&a, 3000.0);
            assert!(done, "{driver}: every car finishes");
            assert_eq!((collisions, red), (0, 0), "{driver}");
            assert!(past <= 1e-6, "{driver}: {past} m past the end");
        }
    }

    #[test]
    fn a_course_of_a_loop_and_an_open_lane_runs_both_to_their_ends() {
        let a = Arterials {
            loops: 2,
            length_m: 1200.0,
            lights_per_loop: 3,
            cars_per_loop: 10,
            ..Arterials::default()
        };
        let mut course = a.course();
        // The second loop cut open a few waypoints short of its start.
        let lane = &mut course.lanes[1];
        lane.closed = false;
        let n = lane.points_deg.len();
        lane.points_deg.truncate(n - 5);
        let plan = a.plan().expect("plan");
        let mut specs = a.vehicles();
        for s in &mut specs {
            s.laps = 1.0;
        }
        let cfg = SimConfig {
            record: false,
            t_max_s: 2000.0,
            max_speed_mps: Some(a.speed_limit_mps),
            ..SimConfig::default()
        };
        let mut w = World::new(&course, plan, &specs, cfg).expect("world");
        w.run();
        assert!(w.done(), "every car's run ended by {} s", w.t_s());
        assert_eq!(w.collisions(), 0);
        let route = w.route().clone();
        for v in &w.vehicles {
            let d = v.distance_m(&route);
            let lane = &route.lanes()[v.lane_index()];
            if lane.line.closed() {
                assert!(d >= lane.length_m(), "{}: a lap, {d} m", v.spec.name);
            } else {
                let start = v.spec.start_m;
                assert!(
                    (d - (lane.length_m() - start)).abs() < 1e-6,
                    "{}: from {start} m to the end of {} m: {d} m",
                    v.spec.name,
                    lane.length_m()
                );
            }
        }
    }

    #[test]
    fn the_world_steps_the_same_on_any_number_of_threads() {
        let a = Arterials {
            loops: 2,
            length_m: 1500.0,
            lights_per_loop: 3,
            cars_per_loop: 100,
            driver: DriverKind::Glide,
            ..Arterials::default()
        };
        // Noisy GPS the cars localise from: every car draws from a stream.
        let state = |threads: usize| {
            let cfg = SimConfig {
                threads,
                record: true,
                max_speed_mps: Some(a.speed_limit_mps),
                gps: GpsConfig {
                    noise_sd_m: 0.3,
                    outlier_prob: 0.02,
                    localise: true,
                    ..GpsConfig::default()
                },
                ..SimConfig::default()
            };
            let plan = a.plan().expect("plan");
            let mut w = World::new(&a.course(), plan, &a.vehicles(), cfg).expect("world");
            for _ in 0..600 {
                w.step();
            }
            let cars: Vec<String> = w
                .vehicles
                .iter()
                .map(|v| {
                    format!(
                        "{:?} {:?} {:?} {:?} {}",
                        v.pose,
                        v.lon,
                        v.trajectory.last(),
                        v.gps.last(),
                        v.collisions
                    )
                })
                .collect();
            cars
        };
        let one = state(1);
        assert_eq!(one.len(), 200);
        for threads in [2, 3] {
            assert!(state(threads) == one, "{threads} threads differ from one");
        }
    }
}
