//! A car in the world: its spec, motion, driver, car following and
//! judge's progress; its GPS and, when it localises, its Kalman estimate of
//! where it is; and what the traffic phase reads of it ([`Kin`]).

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rsu::{LightState, SignalPlan};
use waypoints::route::TRACK_AHEAD_SEGMENTS;
use waypoints::{Enu, LaneRoute, LatLon, LocalFrame, Route, Tracker};

use super::config::{GpsConfig, SimConfig, SimError, VehicleSpec};
use super::progress::Progress;
use crate::driver::Driver;
use crate::dynamics::{pure_pursuit, Longitudinal, Pose};
use crate::following::Idm;
use crate::params::Limits;
use crate::perception::Command;
use crate::signal::LightMode;

/// Slower than this a car is standing, m/s.
pub(super) const MOVING_MPS: f64 = 0.1;

/// One sample of a trajectory (true motion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    /// Distance driven since the start, m.
    pub distance_m: f64,
    pub v_mps: f64,
    pub a_mps2: f64,
    pub x_m: f64,
    pub y_m: f64,
    /// To the next stop point, m (NaN if none ahead).
    pub to_stop_m: f64,
    /// The lamp of the next stop's approach.
    pub lamp: LightState,
    pub target_mps: f64,
}

/// A simulated GPS fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsFix {
    pub t_s: f64,
    pub position: LatLon,
}

/// The index of `vehicle`'s lane `lane` in the route.
pub(crate) fn lane_of(route: &Route, vehicle: &str, lane: &str) -> Result<usize, SimError> {
    route
        .lanes()
        .iter()
        .position(|l| l.name == lane)
        .ok_or_else(|| SimError::UnknownLane {
            vehicle: vehicle.to_owned(),
            lane: lane.to_owned(),
        })
}

/// A vehicle in the world.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub spec: VehicleSpec,
    pub(super) lane: usize,
    /// Signal group index of each of the lane's stops.
    pub(super) groups: Vec<usize>,
    pub pose: Pose,
    pub lon: Longitudinal,
    pub tracker: Tracker,
    pub progress: Progress,
    pub driver: Driver,
    pub last: Option<Command>,
    /// How it read its light at the last step.
    pub light_mode: LightMode,
    pub trajectory: Vec<Sample>,
    pub gps: Vec<GpsFix>,
    /// Where the car believes it is, when it localises from GPS.
    pub estimate: Option<Box<Estimate>>,
    /// Its car following (IDM) with its driver's accelerations.
    pub idm: Idm,
    /// Since when it has been moving, s (`None`: standing).
    pub(super) moving_since_s: Option<f64>,
    /// Where its run ends on its odometer (`None`: it drives on).
    pub(super) end_odometer_m: Option<f64>,
    /// Collisions it was in: overlaps with the car ahead or behind, and
    /// times it shared a crossing zone with a car of a conflicting approach.
    pub collisions: u32,
    /// The stop whose crossing zone it is in (front or rear), as of the
    /// last step.
    pub(super) zone: Option<usize>,
    /// Its GPS's noise: a stream of its own, so cars can step in any
    /// order, on any thread, and draw the same.
    pub(super) rng: Xoshiro256PlusPlus,
}

/// Salt of a car's GPS stream (its driver's seed is the other use).
const GPS_SALT: u64 = 0x6E55_5EED_0F0C_A4B1;

/// What car following and the collision count read of a car, kept apart
/// from the car (a few cache lines for a thousand cars, where the cars
/// themselves are far larger).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Kin {
    /// Progress along the lap, m.
    pub(super) s_m: f64,
    pub(super) v_mps: f64,
    pub(super) moving_since_s: Option<f64>,
    pub(super) lane: usize,
    /// Its run has ended (it has left the world).
    pub(super) done: bool,
    /// In a crossing zone: (intersection, signal group).
    pub(super) zone: Option<(usize, usize)>,
}

impl Kin {
    pub(super) fn of(v: &Vehicle, route: &Route) -> Self {
        Self {
            s_m: v.tracker.progress_m(),
            v_mps: v.lon.v_mps,
            moving_since_s: v.moving_since_s,
            lane: v.lane,
            done: v.progress.done(),
            zone: v
                .zone
                .map(|k| (route.lanes()[v.lane].stops()[k].intersection, v.groups[k])),
        }
    }
}

/// How far `to_m` is ahead of `from_m` along a lane (both within a lap
/// of length `lap_m` on a loop), m.
pub(super) fn ahead_m(from_m: f64, to_m: f64, closed: bool, lap_m: f64) -> f64 {
    let d = to_m - from_m;
    if closed && d < 0.0 {
        d + lap_m
    } else {
        d
    }
}

/// As [`zone_of`], knowing the next stop ahead (`progress`, just judged):
/// a car can only be in the zone of the stop behind that one (unless zones
/// overlap the next stop, which [`zone_of`] then settles).
pub(super) fn zone_behind(
    lane: &LaneRoute,
    progress: &Progress,
    at_m: f64,
    length_m: f64,
) -> Option<usize> {
    let stops = lane.stops();
    let closed = lane.line.closed();
    let behind = match progress.to_stop() {
        Some((0, _)) if closed => stops.len().checked_sub(1)?,
        Some((0, _)) => return None,
        Some((i, _)) => i - 1,
        None => stops.len().checked_sub(1)?,
    };
    let st = &stops[behind];
    let into = ahead_m(st.stop_m, lane.line.wrap_s(at_m), closed, lane.length_m());
    if into < st.zone_m + length_m {
        // Front in the zone, or the rear still in it.
        return Some(behind);
    }
    if into < lane.max_zone_m() + length_m {
        return zone_of(lane, at_m, length_m);
    }
    None
}

/// The stop of `lane` whose zone holds the front (at `at_m`) or the rear of
/// a car `length_m` long.
pub(super) fn zone_of(lane: &LaneRoute, at_m: f64, length_m: f64) -> Option<usize> {
    lane.zone_index_at(at_m)
        .or_else(|| lane.zone_index_at(at_m - length_m))
}

/// A car's belief of where it is on its lane, from filtered GPS fixes.
#[derive(Debug, Clone)]
pub struct Estimate {
    pub kalman: waypoints::kalman::Kalman,
    /// Keeps the window of segments the estimate is looked for in.
    pub tracker: Tracker,
    /// Progress along the lap of the estimate itself, which may fall back
    /// a little (the tracker's forward-only progress would keep the
    /// largest of the noisy estimates: a bias past the line).
    pub s_m: f64,
    /// Fixes the filter refused.
    pub rejected: u32,
    /// The stop it last found just ahead (within [`LATCH_M`]): (stop
    /// index, distance m, the wheel odometer then, m). Near the line the
    /// car trusts its wheels over a fix: a stop the estimate jumps past
    /// while the car stands (or has not yet driven that far) is still
    /// ahead, so GPS noise never carries a car standing at a red line
    /// over it.
    near: Option<(usize, f64, f64)>,
}

/// How close ahead a stop is latched by the wheels, m.
const LATCH_M: f64 = 5.0;

impl Estimate {
    /// A filter for fixes of `noise_sd_m`, its lane window where the car
    /// starts.
    pub(super) fn new(tracker: Tracker, noise_sd_m: f64) -> Self {
        Self {
            kalman: waypoints::kalman::Kalman::new(waypoints::kalman::KalmanConfig {
                fix_sd_m: noise_sd_m.max(0.2),
                ..waypoints::kalman::KalmanConfig::default()
            }),
            tracker,
            s_m: tracker.progress_m(),
            rejected: 0,
            near: None,
        }
    }

    /// A GPS fix `z` (the local plane) at `t_s`, the wheel odometer at
    /// `odometer_m`.
    pub(super) fn fix(&mut self, lane: &LaneRoute, t_s: f64, z: Enu, odometer_m: f64) {
        use waypoints::kalman::Gated;
        let gated = self.kalman.update(t_s, z);
        if let Gated::Rejected { .. } = gated {
            self.rejected += 1;
        }
        let restarted = matches!(gated, Gated::Started | Gated::Reset);
        if let Some(p) = self.kalman.position(t_s) {
            self.follow(lane, p, restarted);
        }
        match self.gps_to_stop(lane, t_s).0 {
            Some((i, d)) if d <= LATCH_M => self.near = Some((i, d, odometer_m)),
            // The estimate went past the latched stop: the wheels decide.
            Some((i, _)) if self.near.is_some_and(|(k, _, _)| k != i) => {}
            None if self.near.is_some() => {}
            _ => self.near = None,
        }
    }

    /// Take the filter's estimate `p`; `restarted`: the filter began
    /// again, so the lane is searched whole, not near the old estimate.
    fn follow(&mut self, lane: &LaneRoute, p: Enu, restarted: bool) {
        if restarted {
            self.tracker = Tracker::acquire(lane, p);
        } else {
            self.tracker.update(lane, p);
        }
        let line = &lane.line;
        let pr = line.project_window(
            p,
            self.tracker.segment(),
            waypoints::route::TRACK_BEHIND_SEGMENTS,
            waypoints::route::TRACK_AHEAD_SEGMENTS,
        );
        self.s_m = line.wrap_s(pr.s_m);
    }

    /// The next stop ahead as the car believes it (stop index, distance m),
    /// and the estimate's uncertainty (1σ, m): unbounded until the filter
    /// has settled, so the car keeps to the line until it knows. A stop
    /// latched near the line stays ahead until the wheels (the odometer at
    /// `odometer_m`) have carried the car past it.
    pub(super) fn to_stop(
        &self,
        lane: &LaneRoute,
        t_s: f64,
        odometer_m: f64,
    ) -> (Option<(usize, f64)>, f64) {
        let (next, sd) = self.gps_to_stop(lane, t_s);
        if let Some((i, d0, o0)) = self.near {
            let driven = odometer_m - o0;
            if next.is_none_or(|(k, _)| k != i) && driven <= d0 {
                return (Some((i, d0 - driven)), sd);
            }
        }
        (next, sd)
    }

    /// The next stop ahead by the estimate alone, and its uncertainty.
    fn gps_to_stop(&self, lane: &LaneRoute, t_s: f64) -> (Option<(usize, f64)>, f64) {
        if !self.kalman.settled() {
            // The best guess for planners; for the stop-line rule the line
            // may be right here.
            return (lane.next_stop_index(self.s_m), f64::INFINITY);
        }
        let sd = self.kalman.position_sd_m(t_s).unwrap_or(f64::INFINITY);
        // A stop the estimate has just passed is still ahead while the car
        // could be behind it (two sigma): at distance 0 rather than a lap on.
        let back = 2.0 * sd;
        let rear = lane.line.wrap_s(self.s_m - back);
        let next = lane
            .next_stop_index(rear)
            .map(|(i, d)| (i, (d - back).max(0.0)));
        (next, sd)
    }
}

impl Vehicle {
    /// A vehicle at rest (or at its start speed) where `spec` puts it;
    /// `seed` gives a human driver its own noise.
    pub(super) fn new(
        route: &Route,
        plan: &SignalPlan,
        spec: &VehicleSpec,
        seed: u64,
        cfg: &SimConfig,
    ) -> Result<Self, SimError> {
        let lane = lane_of(route, &spec.name, &spec.lane)?;
        let lr = &route.lanes()[lane];
        let groups = lr
            .stops()
            .iter()
            .map(|st| {
                plan.groups()
                    .iter()
                    .position(|g| *g == st.signal_group)
                    .ok_or_else(|| SimError::UnknownGroup {
                        vehicle: spec.name.clone(),
                        group: st.signal_group.clone(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let tracker = Tracker::at(lr, spec.start_m);
        let (p, dir) = lr.line.pose_at(tracker.progress_m());
        let progress = Progress::new(lr, &tracker, spec.laps);
        let mut driver = match cfg.max_speed_mps {
            Some(cap) => Driver::capped(spec.driver, seed, cap),
            None => Driver::new(spec.driver, seed),
        };
        if let (Driver::Glide(g), Some(w)) = (&mut driver, cfg.glide_weight) {
            g.params.weight = w;
        }
        let idm = match &driver {
            Driver::Human(h) => Idm::human(&h.params),
            _ => Idm::automated(&cfg.limits),
        };
        Ok(Self {
            spec: spec.clone(),
            lane,
            groups,
            pose: Pose::new(p, dir),
            lon: Longitudinal {
                v_mps: spec.start_speed_mps.max(0.0),
                a_mps2: 0.0,
            },
            end_odometer_m: progress.end_odometer_m(lr, &tracker, cfg.limits.length_m),
            progress,
            tracker,
            driver,
            last: None,
            light_mode: LightMode::Unheard,
            trajectory: Vec::new(),
            gps: Vec::new(),
            estimate: None,
            idm,
            moving_since_s: (spec.start_speed_mps > MOVING_MPS).then_some(0.0),
            collisions: 0,
            zone: zone_of(lr, tracker.progress_m(), cfg.limits.length_m),
            rng: Xoshiro256PlusPlus::seed_from_u64(seed ^ GPS_SALT),
        })
    }

    /// One step of motion under acceleration `a`: speed, steering by pure
    /// pursuit, pose, its place on `lane`, and since when it has been
    /// moving; on an open lane, never past its last waypoint. Returns the
    /// odometer before.
    pub(super) fn drive(
        &mut self,
        lane: &LaneRoute,
        a: f64,
        (t, dt): (f64, f64),
        lim: &Limits,
        k_max: f64,
    ) -> f64 {
        let before = self.tracker.odometer_m(lane);
        self.lon.step(a, dt, lim);
        let v = self.lon.v_mps;
        let kappa = pure_pursuit(
            lane,
            self.tracker.segment(),
            self.tracker.progress_m(),
            &self.pose,
            v,
            k_max,
        );
        let step = v * dt;
        if !lane.line.closed() && self.tracker.progress_m() + step >= lane.length_m() {
            // It reaches the open lane's last waypoint in this step: it
            // stops being driven there (the judge ends its run, the world
            // lets it go), never past it.
            let end = lane.length_m();
            let (p, dir) = lane.line.pose_at(end);
            self.pose = Pose::new(p, dir);
            self.tracker = Tracker::at(lane, end);
            self.moving_since_s.get_or_insert(t + dt);
            return before;
        }
        self.pose.step(v, kappa, dt);
        // It went v·dt at most: the segments it can have reached, and one
        // more (the window keeps the nearest of them).
        let ahead = if step <= 0.0 {
            1
        } else if step <= lane.line.shortest_segment_m() {
            2
        } else {
            TRACK_AHEAD_SEGMENTS
        };
        self.tracker
            .update_within(lane, self.pose.position(), 0, ahead);
        if v < MOVING_MPS {
            self.moving_since_s = None;
        } else if self.moving_since_s.is_none() {
            self.moving_since_s = Some(t + dt);
        }
        before
    }

    /// Distance driven since the start, m.
    #[must_use]
    pub fn distance_m(&self, route: &Route) -> f64 {
        self.progress
            .distance_m(&route.lanes()[self.lane], &self.tracker)
    }

    /// When it finished its laps, s.
    #[must_use]
    pub fn finished_at_s(&self) -> Option<f64> {
        self.progress.finished_at_s
    }

    /// When its run ended (laps driven, the crossing after them cleared), s.
    #[must_use]
    pub fn end_fair_s(&self) -> Option<f64> {
        self.progress.cleared_at_s
    }

    /// Entries into a crossing zone while its lamp was not green.
    #[must_use]
    pub fn red_light_violations(&self) -> u32 {
        self.progress.red_light_violations
    }

    #[must_use]
    pub fn lane_index(&self) -> usize {
        self.lane
    }

    /// The next stop ahead: (stop index, distance m).
    #[must_use]
    pub fn to_stop(&self) -> Option<(usize, f64)> {
        self.progress.to_stop()
    }
}

/// A GPS fix of the true position `p`, with noise and outliers.
pub(super) fn gps_fix(
    rng: &mut Xoshiro256PlusPlus,
    g: &GpsConfig,
    frame: &LocalFrame,
    mut p: Enu,
    t_s: f64,
) -> GpsFix {
    if g.noise_sd_m > 0.0 {
        let (nx, ny): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
        p = Enu::new(p.east_m + g.noise_sd_m * nx, p.north_m + g.noise_sd_m * ny);
    }
    if g.outlier_prob > 0.0 && rng.random::<f64>() < g.outlier_prob {
        let ang = rng.random::<f64>() * std::f64::consts::TAU;
        p = Enu::new(
            p.east_m + g.outlier_m * ang.cos(),
            p.north_m + g.outlier_m * ang.sin(),
        );
    }
    GpsFix {
        t_s,
        position: frame.to_geo(p),
    }
}
