//! The simulator, in the role the paper gave GazelleSim: many vehicles on a
//! course with the RSU's controller in the loop, a deterministic fixed
//! step, simulated GPS and odometry, and seeded randomness. The same inputs
//! give bit-identical outputs.

use std::time::Duration;

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rsu::{Controller, LightState, SignalPlan};
use waypoints::route::TRACK_AHEAD_SEGMENTS;
use waypoints::{Course, Enu, LaneRoute, LatLon, LocalFrame, Route, Tracker};

use crate::driver::{Driver, DriverKind};
use crate::dynamics::{braking_needed, pure_pursuit, stopping, Longitudinal, Pose};
use crate::following::{Idm, Leader, QUEUE_GAP_M};
use crate::params::Limits;
use crate::perception::{Command, Perception, StopAhead};
use crate::signal::{LightInput, LightMode, LightView, Signal, HELD_GREEN};

/// Simulated GPS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsConfig {
    /// Fixes per second (0: none).
    pub rate_hz: u32,
    /// Standard deviation of each axis' error, m.
    pub noise_sd_m: f64,
    /// Chance that a fix is an outlier.
    pub outlier_prob: f64,
    /// Size of an outlier's jump, m.
    pub outlier_m: f64,
    /// The cars localise from these fixes (through the Kalman filter of
    /// [`waypoints::kalman`]) instead of knowing where they are; the judge
    /// still uses the true motion.
    pub localise: bool,
}

impl Default for GpsConfig {
    fn default() -> Self {
        Self {
            rate_hz: 10,
            noise_sd_m: 0.0,
            outlier_prob: 0.0,
            outlier_m: 15.0,
            localise: false,
        }
    }
}

/// Faults on the radio between the RSU and the cars (the kernel here has
/// no netem; the simulator injects them itself). Every draw comes from the
/// world's seed, so a faulty run is as repeatable as a clean one.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkFaults {
    /// Chance that a broadcast is lost.
    pub loss: f64,
    /// Delay of every message, s ...
    pub latency_s: f64,
    /// ... plus a uniform extra delay in `[0, jitter_s)`.
    pub jitter_s: f64,
    /// Chance that a message arrives a second time, up to a period later.
    pub duplicate: f64,
    /// Chance that a message is held back one to three broadcast periods,
    /// so newer ones overtake it.
    pub reorder: f64,
    /// RSU restarts as (at, down for), s: no broadcast while it is down;
    /// the light keeps its cycle (a fixed-time controller runs from its
    /// epoch) and the RSU's phase count starts again.
    pub rsu_restarts_s: Vec<(f64, f64)>,
}

impl LinkFaults {
    fn any(&self) -> bool {
        self.loss > 0.0
            || self.latency_s > 0.0
            || self.jitter_s > 0.0
            || self.duplicate > 0.0
            || self.reorder > 0.0
    }
}

/// How the world runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Fixed step.
    pub dt: Duration,
    pub seed: u64,
    /// How often the RSU broadcasts its SPaT.
    pub spat_period: Duration,
    /// A SPaT older than this is lost.
    pub spat_timeout: Duration,
    /// Where the light is in its cycle at t = 0, s.
    pub light_offset_s: f64,
    /// Radio outages (start, end) in seconds: no SPaT reaches any car.
    pub link_outages_s: Vec<(f64, f64)>,
    /// Loss, latency, duplicates, reordering and RSU restarts.
    pub faults: LinkFaults,
    pub gps: GpsConfig,
    /// Keep every vehicle's trajectory (and GPS fixes).
    pub record: bool,
    /// Stop the run here at the latest, s.
    pub t_max_s: f64,
    pub limits: Limits,
    /// One speed cap for every driver of a comparison, m/s: the human's
    /// desired speed (its wobble clipped to it), the non-adaptive car's and
    /// the paper rule's target, glide's maximum. `None`: each driver its
    /// own (the paper's 5 mph, the human's fitted cruise, the course limit).
    pub max_speed_mps: Option<f64>,
    /// Glide's comfort/speed weight ([`crate::glide::GlideParams::weight`]);
    /// `None`: its default.
    pub glide_weight: Option<f64>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: Duration::from_millis(50),
            seed: 1,
            spat_period: Duration::from_millis(100),
            spat_timeout: crate::DEFAULT_SPAT_TIMEOUT,
            light_offset_s: 0.0,
            link_outages_s: Vec::new(),
            faults: LinkFaults::default(),
            gps: GpsConfig::default(),
            record: true,
            t_max_s: 600.0,
            limits: Limits::default(),
            max_speed_mps: None,
            glide_weight: None,
        }
    }
}

/// Slower than this a car is standing, m/s.
const MOVING_MPS: f64 = 0.1;

/// A car ahead slower than this, too close beyond a stop line, blocks the
/// crossing zone for the car behind, m/s (one pulling away does not).
const BOX_BLOCKED_MPS: f64 = 0.5;

/// One vehicle to put in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSpec {
    pub name: String,
    pub lane: String,
    pub driver: DriverKind,
    /// Where it starts, metres along its lane.
    pub start_m: f64,
    pub start_speed_mps: f64,
    /// It is done after this many laps (0: never).
    pub laps: f64,
}

/// Why a world could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("course: {0}")]
    Course(String),
    #[error("vehicle {vehicle:?}: lane {lane:?} is not in the course")]
    UnknownLane { vehicle: String, lane: String },
    #[error("vehicle {vehicle:?}: signal group {group:?} of its lane is not in the signal plan")]
    UnknownGroup { vehicle: String, group: String },
    #[error("vehicles {a:?} and {b:?} overlap at the start on lane {lane:?} ({gap_m:.2} m bumper to bumper; a car is {length_m} m long)")]
    Overlap {
        a: String,
        b: String,
        lane: String,
        gap_m: f64,
        length_m: f64,
    },
    #[error("{field}: {value} is not a usable value ({why})")]
    Bad {
        field: &'static str,
        value: String,
        why: &'static str,
    },
}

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

/// A car's progress as the simulator judges it from its true motion: the
/// distance since its start, the next stop ahead, entries into a crossing
/// zone while its lamp is not green, and the end of its laps. One rule for
/// every simulator: [`World`] and the simulator node ([`crate::plant::Fleet`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    start_odometer_m: f64,
    /// The next stop ahead (stop index, distance m) at the end of the last step.
    to_stop: Option<(usize, f64)>,
    /// Laps to drive (0: never done).
    laps: f64,
    /// When it finished its laps, s (the paper's end of run: at the stop
    /// line, before any wait there).
    pub finished_at_s: Option<f64>,
    /// Odometer past which the run ends after the laps: out of the crossing
    /// zone it was in, or of the one just ahead (see [`Progress::judge`]).
    clear_odometer_m: Option<f64>,
    /// When it had cleared that zone, s: the fair end of run (a car that
    /// waits at a red after its last lap pays for the wait).
    pub cleared_at_s: Option<f64>,
    /// Entries into a crossing zone while its lamp was not green.
    pub red_light_violations: u32,
}

/// After its last lap, a car whose next stop point is this close ahead
/// still has that crossing to make before its run ends, m: the stop-line
/// rule's horizon, which takes in every car of a platoon queued at it.
pub const FAIR_END_REACH_M: f64 = 60.0;

/// What one step did, as [`Progress::judge`] saw it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Judged {
    /// It entered a crossing zone while the lamp was not green.
    pub entered_on_red: bool,
    /// It finished its last lap in this step.
    pub finished: bool,
}

impl Progress {
    /// A car whose tracker is at its start.
    #[must_use]
    pub fn new(lane: &LaneRoute, tracker: &Tracker, laps: f64) -> Self {
        Self {
            start_odometer_m: tracker.odometer_m(lane),
            to_stop: lane.next_stop_index(tracker.progress_m()),
            laps,
            finished_at_s: None,
            clear_odometer_m: None,
            cleared_at_s: None,
            red_light_violations: 0,
        }
    }

    /// The next stop ahead: (stop index, distance m).
    #[must_use]
    pub fn to_stop(&self) -> Option<(usize, f64)> {
        self.to_stop
    }

    /// Distance driven since the start, m.
    #[must_use]
    pub fn distance_m(&self, lane: &LaneRoute, tracker: &Tracker) -> f64 {
        tracker.odometer_m(lane) - self.start_odometer_m
    }

    /// It has driven its laps (it may still have a zone to clear).
    #[must_use]
    pub fn finished(&self) -> bool {
        self.finished_at_s.is_some()
    }

    /// Its run is over: laps driven and the crossing after them cleared.
    #[must_use]
    pub fn done(&self) -> bool {
        self.cleared_at_s.is_some()
    }

    /// Judge a step that moved the car from odometer `before_m` to where
    /// `tracker` is now, ending at `t_end_s`; `green(stop)` tells whether
    /// the lamp of the lane's stop number `stop` was green during it.
    ///
    /// The laps end where they began (the experiment starts a metre before
    /// a stop line); the run ends when the car, `length_m` long, has then
    /// cleared the crossing zone it is in, or the one whose stop point is
    /// within [`FAIR_END_REACH_M`] ahead (else at once).
    pub fn judge(
        &mut self,
        lane: &LaneRoute,
        tracker: &Tracker,
        before_m: f64,
        t_end_s: f64,
        length_m: f64,
        green: impl Fn(usize) -> bool,
    ) -> Judged {
        let after = tracker.odometer_m(lane);
        let mut out = Judged::default();
        if let Some((stop, d)) = self.to_stop {
            if d >= 0.0 && after - before_m >= d && !green(stop) {
                self.red_light_violations += 1;
                out.entered_on_red = true;
            }
        }
        // Short of the stop it was heading for, it still heads for it
        // (nearly every step: no search). Otherwise the next one; a car
        // that ends the step exactly on a stop point has reached it (judged
        // above): the next stop is the one after.
        let moved = after - before_m;
        self.to_stop = match self.to_stop {
            Some((i, d)) if d - moved > 1e-9 => Some((i, d - moved)),
            _ => {
                let p = tracker.progress_m();
                match lane.next_stop_index(p) {
                    Some((_, d)) if d <= 0.0 => lane.next_stop_index(p + 1e-6),
                    next => next,
                }
            }
        };
        if self.finished_at_s.is_none()
            && self.laps > 0.0
            && after - self.start_odometer_m >= self.laps * lane.length_m()
        {
            self.finished_at_s = Some(t_end_s);
            out.finished = true;
            self.clear_odometer_m =
                Self::zone_end(lane, tracker.progress_m(), length_m).map(|d| after + d);
        }
        if self.finished_at_s.is_some() && self.cleared_at_s.is_none() {
            let cleared = self.clear_odometer_m.is_none_or(|end| after >= end);
            if cleared {
                self.cleared_at_s = Some(t_end_s);
            }
        }
        out
    }

    /// The odometer at which the run of a car on `lane`, `length_m` long,
    /// tracked by `tracker` at its start, ends: its laps and the crossing
    /// after them (`None` without laps).
    #[must_use]
    pub fn end_odometer_m(
        &self,
        lane: &LaneRoute,
        tracker: &Tracker,
        length_m: f64,
    ) -> Option<f64> {
        if self.laps <= 0.0 {
            return None;
        }
        let driven = self.laps * lane.length_m();
        let at = lane.line.wrap_s(tracker.progress_m() + driven);
        Some(self.start_odometer_m + driven + Self::zone_end(lane, at, length_m).unwrap_or(0.0))
    }

    /// How far a car whose front is at `p` must go to clear the zone it is
    /// in or the one just ahead, m; `None` if neither.
    fn zone_end(lane: &LaneRoute, p: f64, length_m: f64) -> Option<f64> {
        let lap = lane.length_m();
        let into = |at: f64, st: &waypoints::route::Stop| {
            if lane.line.closed() {
                (at - st.stop_m).rem_euclid(lap)
            } else {
                at - st.stop_m
            }
        };
        // The rear in a zone: it leaves at the zone's end; the front in
        // one: the rear follows it out, a car length later.
        let inside = lane
            .zone_at(p - length_m)
            .map(|st| st.zone_m - into(p - length_m, st))
            .or_else(|| lane.zone_at(p).map(|st| st.zone_m - into(p, st) + length_m));
        inside.or_else(|| {
            let (i, d) = lane.next_stop_index(p)?;
            (d <= FAIR_END_REACH_M).then(|| d + lane.stops()[i].zone_m + length_m)
        })
    }
}

/// A vehicle in the world.
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub spec: VehicleSpec,
    lane: usize,
    /// Signal group index of each of the lane's stops.
    groups: Vec<usize>,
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
    moving_since_s: Option<f64>,
    /// Where its run ends on its odometer (`None`: it drives on).
    end_odometer_m: Option<f64>,
    /// Collisions it was in: overlaps with the car ahead or behind, and
    /// times it shared a crossing zone with a car of a conflicting approach.
    pub collisions: u32,
    /// The stop whose crossing zone it is in (front or rear), as of the
    /// last step.
    zone: Option<usize>,
}

/// What car following and the collision count read of a car, kept apart
/// from the car (a few cache lines for a thousand cars, where the cars
/// themselves are far larger).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kin {
    /// Progress along the lap, m.
    s_m: f64,
    v_mps: f64,
    moving_since_s: Option<f64>,
    lane: usize,
    /// Its run has ended (it has left the world).
    done: bool,
    /// In a crossing zone: (intersection, signal group).
    zone: Option<(usize, usize)>,
}

impl Kin {
    fn of(v: &Vehicle, route: &Route) -> Self {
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

/// Call `f(me, ahead)` for each car of `order` (sorted along a lane) and
/// the car ahead of it; on a loop the last one's is the first.
fn for_each_pair(order: &[usize], closed: bool, mut f: impl FnMut(usize, usize)) {
    let n = order.len();
    for k in 0..n {
        if k + 1 < n {
            f(order[k], order[k + 1]);
        } else if closed && n > 1 {
            f(order[k], order[0]);
        }
    }
}

/// How far `to_m` is ahead of `from_m` along a lane (both within a lap
/// of length `lap_m` on a loop), m.
fn ahead_m(from_m: f64, to_m: f64, closed: bool, lap_m: f64) -> f64 {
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
fn zone_behind(lane: &LaneRoute, progress: &Progress, at_m: f64, length_m: f64) -> Option<usize> {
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
fn zone_of(lane: &LaneRoute, at_m: f64, length_m: f64) -> Option<usize> {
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
}

impl Estimate {
    /// A filter for fixes of `noise_sd_m`, its lane window where the car
    /// starts.
    fn new(tracker: Tracker, noise_sd_m: f64) -> Self {
        Self {
            kalman: waypoints::kalman::Kalman::new(waypoints::kalman::KalmanConfig {
                fix_sd_m: noise_sd_m.max(0.2),
                ..waypoints::kalman::KalmanConfig::default()
            }),
            tracker,
            s_m: tracker.progress_m(),
            rejected: 0,
        }
    }

    /// A GPS fix `z` (the local plane) at `t_s`.
    fn fix(&mut self, lane: &LaneRoute, t_s: f64, z: Enu) {
        use waypoints::kalman::Gated;
        let gated = self.kalman.update(t_s, z);
        if let Gated::Rejected { .. } = gated {
            self.rejected += 1;
        }
        let restarted = matches!(gated, Gated::Started | Gated::Reset);
        if let Some(p) = self.kalman.position(t_s) {
            self.follow(lane, p, restarted);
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
    /// has settled, so the car keeps to the line until it knows.
    fn to_stop(&self, lane: &LaneRoute, t_s: f64) -> (Option<(usize, f64)>, f64) {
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
    fn new(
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
        })
    }

    /// One step of motion under acceleration `a`: speed, steering by pure
    /// pursuit, pose, its place on `lane`, and since when it has been
    /// moving. Returns the odometer before.
    fn drive(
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
        self.pose.step(v, kappa, dt);
        // It went v·dt at most: the segments it can have reached, and one
        // more (the window keeps the nearest of them).
        let step = v * dt;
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

/// A SPaT on the air: sent at `sent_s` (its stamp), arriving at
/// `arrive_s`.
#[derive(Debug, Clone, PartialEq)]
struct Message {
    sent_s: f64,
    arrive_s: f64,
    signals: Vec<Signal>,
    /// Phase count, plan revision and RSU restarts at sending.
    key: (u64, u64, u64),
    plan_pending: bool,
}

/// What the cars last heard from the RSU.
#[derive(Debug, Clone, PartialEq)]
struct Heard {
    /// The message's stamp.
    t_s: f64,
    signals: Vec<Signal>,
    plan_pending: bool,
}

/// The world: a course, a light and vehicles.
#[derive(Debug)]
pub struct World {
    cfg: SimConfig,
    route: Route,
    controller: Controller,
    pub vehicles: Vec<Vehicle>,
    step: u64,
    /// The lamps (true light) at this step, per group.
    lamps: Vec<Signal>,
    heard: Option<Heard>,
    /// The heard message changed content (phase or plan), not just time.
    heard_changed: bool,
    /// Key of the last heard message.
    heard_key: Option<(u64, u64, u64)>,
    /// Messages on their way, earliest arrival first.
    in_flight: std::collections::VecDeque<Message>,
    /// Draws for the link's faults, apart from the GPS's.
    fault_rng: Xoshiro256PlusPlus,
    /// Plan edits so far.
    revision: u64,
    /// The controller's last answer, when, and its sequence number.
    snap_lamps: Vec<Signal>,
    snap_t_s: f64,
    snap_seq: u64,
    rng: Xoshiro256PlusPlus,
    speed_limit_mps: f64,
    spat_every: u64,
    gps_every: u64,
    /// Per lane, its cars still running, in order along it (rebuilt each
    /// step; kept for its allocation).
    order: Vec<Vec<usize>>,
    /// Per car, the car ahead at the step's start, and since when that one
    /// has been moving.
    leaders: Vec<Option<(Leader, Option<f64>)>>,
    /// Per pair of signal groups (row-major), whether they conflict: never
    /// green together, so their cars may never share an intersection.
    conflicts: Vec<bool>,
    /// Cars in a crossing zone (scratch): (intersection, group, car).
    in_zones: Vec<(usize, usize, usize)>,
    /// Per car, what car following and the collision count read.
    kin: Vec<Kin>,
    /// Per car, whether it overlaps another at this step (scratch).
    hit: Vec<bool>,
    /// Per car, whether it overlapped another at the last step.
    colliding: Vec<bool>,
    /// Per signal group, the other groups of its intersections.
    neighbours: Vec<Vec<usize>>,
}

/// Per signal group of `plan`, the other groups whose stops share an
/// intersection with one of its stops on `route`.
fn neighbours(route: &Route, plan: &SignalPlan) -> Vec<Vec<usize>> {
    let groups = plan.groups();
    let index = |name: &str| groups.iter().position(|g| g == name);
    let stops: Vec<(usize, usize)> = route
        .lanes()
        .iter()
        .flat_map(|l| l.stops().iter())
        .filter_map(|st| Some((st.intersection, index(&st.signal_group)?)))
        .collect();
    (0..groups.len())
        .map(|g| {
            let mut out: Vec<usize> = stops
                .iter()
                .filter(|&&(x, h)| h != g && stops.iter().any(|&(y, k)| k == g && y == x))
                .map(|&(_, h)| h)
                .collect();
            out.sort_unstable();
            out.dedup();
            out
        })
        .collect()
}

/// Car following on top of the driver's acceleration `a`: the IDM's
/// interaction with the car ahead, the start-up delay in a queue, and no
/// entering a crossing zone that the car ahead leaves no room beyond.
fn follow(
    veh: &Vehicle,
    leader: Option<(Leader, Option<f64>)>,
    p: &Perception,
    mut a: f64,
    lim: &Limits,
) -> f64 {
    let Some((l, since)) = leader else {
        return a;
    };
    let v = veh.lon.v_mps;
    a = a.min(veh.idm.following(v, &l, lim.max_brake_mps2));
    // In a queue, it pulls away a start-up delay after the car ahead did.
    let queued = v < MOVING_MPS && l.gap_m < QUEUE_GAP_M + 1.0;
    if queued && since.is_none_or(|t0| p.t_s < t0 + veh.idm.startup_s) {
        a = a.min(0.0);
    }
    // Keep the box clear: no entering a crossing zone while the car ahead
    // stands (or crawls) too close beyond the line to leave room past it.
    if let Some(stop) = p.stop {
        let room = l.gap_m - stop.distance_m;
        let blocked = room < stop.zone_m + lim.length_m + veh.idm.min_gap_m
            && l.v_mps < BOX_BLOCKED_MPS
            && !p.clearing
            && stop.distance_m > 0.0;
        let can_stop = braking_needed(v, stop.distance_m) <= lim.max_brake_mps2;
        if blocked && can_stop && stop.distance_m < 30.0 {
            a = a.min(stopping(v, stop.distance_m, lim).max(-lim.max_brake_mps2));
        }
    }
    a
}

/// Cars placed on top of one another are refused: car following cannot
/// untangle them (a simulation of ghosts is not one of traffic).
fn check_overlaps(route: &Route, vehicles: &[Vehicle], length_m: f64) -> Result<(), SimError> {
    for (li, lane) in route.lanes().iter().enumerate() {
        let mut on: Vec<&Vehicle> = vehicles.iter().filter(|v| v.lane == li).collect();
        if on.len() < 2 {
            continue;
        }
        on.sort_by(|a, b| a.tracker.progress_m().total_cmp(&b.tracker.progress_m()));
        let n = on.len();
        let closed = lane.line.closed();
        for k in 0..n {
            let (me, ahead) = match (k + 1 < n, closed) {
                (true, _) => (on[k], on[k + 1]),
                (false, true) => (on[k], on[0]),
                (false, false) => continue,
            };
            let mut d = ahead.tracker.progress_m() - me.tracker.progress_m();
            if closed {
                d = d.rem_euclid(lane.length_m());
            }
            if d < length_m {
                return Err(SimError::Overlap {
                    a: me.spec.name.clone(),
                    b: ahead.spec.name.clone(),
                    lane: lane.name.clone(),
                    gap_m: d - length_m,
                    length_m,
                });
            }
        }
    }
    Ok(())
}

/// Which signal groups of `plan` conflict (row-major, n × n): declared
/// conflicts, and in four-way mode every pair of different groups.
fn conflict_table(plan: &SignalPlan) -> Vec<bool> {
    let n = plan.groups().len();
    let four_way = plan.mode() == rsu::Mode::FourWay;
    (0..n * n)
        .map(|k| {
            let (a, b) = (k / n, k % n);
            a != b && (four_way || plan.conflict(a, b))
        })
        .collect()
}

fn ns(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

/// A GPS fix of the true position `p`, with noise and outliers.
fn gps_fix(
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

impl World {
    pub fn new(
        course: &Course,
        plan: SignalPlan,
        specs: &[VehicleSpec],
        cfg: SimConfig,
    ) -> Result<Self, SimError> {
        let route =
            Route::new(course).map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
        let dt_ns = ns(cfg.dt);
        if dt_ns == 0 || cfg.dt > Duration::from_secs(1) {
            return Err(SimError::Bad {
                field: "dt",
                value: format!("{:?}", cfg.dt),
                why: "a step must be in (0, 1] s",
            });
        }
        if !(cfg.light_offset_s.is_finite() && cfg.light_offset_s >= 0.0) {
            return Err(SimError::Bad {
                field: "light_offset_s",
                value: cfg.light_offset_s.to_string(),
                why: "must be a finite number of seconds, at least 0",
            });
        }
        if let Some(w) = cfg.glide_weight {
            if !(0.0..=1.0).contains(&w) {
                return Err(SimError::Bad {
                    field: "glide_weight",
                    value: w.to_string(),
                    why: "a weight between 0 (speed first) and 1 (comfort first)",
                });
            }
        }
        if let Some(cap) = cfg.max_speed_mps {
            if !(cap.is_finite() && cap > 0.0) {
                return Err(SimError::Bad {
                    field: "max_speed_mps",
                    value: cap.to_string(),
                    why: "a speed cap must be a finite speed above 0 m/s",
                });
            }
        }
        let vehicles = specs
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                Vehicle::new(
                    &route,
                    &plan,
                    spec,
                    cfg.seed ^ 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(i as u64 + 1),
                    &cfg,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        check_overlaps(&route, &vehicles, cfg.limits.length_m)?;
        let neighbours = neighbours(&route, &plan);
        let conflicts = conflict_table(&plan);
        let lanes = route.lanes().len();
        let n = vehicles.len();
        let offset = Duration::from_secs_f64(cfg.light_offset_s);
        let mut controller = Controller::new(plan, Duration::ZERO);
        controller.advance(offset);
        let spat_every = (ns(cfg.spat_period) / dt_ns).max(1);
        let gps_every = if cfg.gps.rate_hz == 0 {
            0
        } else {
            (1_000_000_000 / u64::from(cfg.gps.rate_hz) / dt_ns).max(1)
        };
        let fault_seed = cfg.seed ^ 0x5EED_FA17;
        let mut world = Self {
            rng: Xoshiro256PlusPlus::seed_from_u64(cfg.seed),
            speed_limit_mps: course.speed_limit_mps,
            cfg,
            route,
            controller,
            vehicles,
            step: 0,
            lamps: Vec::new(),
            heard: None,
            heard_changed: false,
            heard_key: None,
            in_flight: std::collections::VecDeque::new(),
            fault_rng: Xoshiro256PlusPlus::seed_from_u64(fault_seed),
            revision: 0,
            snap_lamps: Vec::new(),
            snap_t_s: 0.0,
            snap_seq: 0,
            spat_every,
            gps_every,
            order: vec![Vec::new(); lanes],
            leaders: vec![None; n],
            conflicts,
            in_zones: Vec::new(),
            kin: Vec::new(),
            hit: Vec::new(),
            colliding: vec![false; n],
            neighbours,
        };
        world.kin = world
            .vehicles
            .iter()
            .map(|v| Kin::of(v, &world.route))
            .collect();
        world.refresh_light(true);
        Ok(world)
    }

    #[must_use]
    pub fn route(&self) -> &Route {
        &self.route
    }

    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }

    /// Simulation time, s.
    #[must_use]
    pub fn t_s(&self) -> f64 {
        self.now().as_secs_f64()
    }

    fn now(&self) -> Duration {
        Duration::from_nanos(self.step * ns(self.cfg.dt))
    }

    fn light_time(&self) -> Duration {
        self.now() + Duration::from_secs_f64(self.cfg.light_offset_s)
    }

    /// Give vehicle `i` another driver (a lesson's advisor, say).
    pub fn set_driver(&mut self, i: usize, driver: Driver) {
        if let Some(v) = self.vehicles.get_mut(i) {
            v.driver = driver;
        }
    }

    /// Ask the light for a new plan (takes effect at the next boundary).
    pub fn edit_plan(&mut self, plan: SignalPlan) -> Result<Duration, rsu::PlanError> {
        let table = conflict_table(&plan);
        let at = self.controller.edit(plan, self.light_time())?;
        // Conflicts of both plans hold until the new one takes effect.
        for (c, new) in self.conflicts.iter_mut().zip(table) {
            *c |= new;
        }
        self.revision += 1;
        self.refresh_light(true);
        Ok(at)
    }

    /// The lamps now, and a broadcast if one is due and the link is up.
    /// The controller is asked at broadcasts and edits; between them the
    /// lamps are its last answer aged forward (exact for fixed time).
    fn refresh_light(&mut self, force: bool) {
        let t = self.t_s();
        let broadcast = self.step.is_multiple_of(self.spat_every);
        if force || broadcast {
            let spat = self.controller.snapshot(self.light_time());
            let cycle = spat.cycle.map(|c| c.as_secs_f64());
            self.snap_lamps.clear();
            self.snap_lamps.extend(
                spat.groups
                    .iter()
                    .map(|g| Signal::from_timing(g).with_cycle(cycle)),
            );
            self.snap_t_s = t;
            self.snap_seq = spat.seq;
        }
        let age = t - self.snap_t_s;
        self.lamps.clear();
        self.lamps
            .extend(self.snap_lamps.iter().map(|l| l.aged(age)));
        let faults = &self.cfg.faults;
        let link_up = !self
            .cfg
            .link_outages_s
            .iter()
            .any(|&(a, b)| (a..b).contains(&t));
        let restarts = faults
            .rsu_restarts_s
            .iter()
            .filter(|&&(at, _)| at <= t)
            .count() as u64;
        let rsu_up = !faults
            .rsu_restarts_s
            .iter()
            .any(|&(at, down)| (at..at + down).contains(&t));
        if broadcast && link_up && rsu_up {
            let pending = self.controller.pending().is_some();
            let msg = Message {
                sent_s: t,
                arrive_s: t,
                signals: self.lamps.clone(),
                key: (self.snap_seq, self.revision, restarts),
                plan_pending: pending,
            };
            self.transmit(msg);
        }
        self.heard_changed = false;
        while self
            .in_flight
            .front()
            .is_some_and(|m| m.arrive_s <= t + 1e-9)
        {
            let Some(m) = self.in_flight.pop_front() else {
                break;
            };
            // What a car's node does with every SPaT: one not sent after
            // the last it kept (a duplicate, an overtaken one) is dropped.
            // (An edit re-sends at the same instant with new content.)
            let stale = self.heard.as_ref().is_some_and(|h| {
                m.sent_s < h.t_s || (m.sent_s == h.t_s && self.heard_key == Some(m.key))
            });
            if stale {
                continue;
            }
            self.heard_changed |= self.heard_key != Some(m.key);
            self.heard_key = Some(m.key);
            self.heard = Some(Heard {
                t_s: m.sent_s,
                signals: m.signals,
                plan_pending: m.plan_pending,
            });
        }
    }

    /// Put a broadcast on the air, through the link's faults.
    fn transmit(&mut self, mut msg: Message) {
        let f = &self.cfg.faults;
        if !f.any() {
            self.in_flight.push_back(msg);
            return;
        }
        let rng = &mut self.fault_rng;
        let period = self.cfg.spat_period.as_secs_f64();
        let (lost, jitter, held, dup, dup_delay): (f64, f64, f64, f64, f64) = (
            rng.random(),
            rng.random(),
            rng.random(),
            rng.random(),
            rng.random(),
        );
        if lost < f.loss {
            return;
        }
        msg.arrive_s = msg.sent_s + f.latency_s + jitter * f.jitter_s;
        if held < f.reorder {
            msg.arrive_s += period * (1.0 + (held / f.reorder * 3.0).floor());
        }
        let copy = (dup < f.duplicate).then(|| {
            let mut c = msg.clone();
            c.arrive_s += dup_delay * period;
            c
        });
        for m in std::iter::once(msg).chain(copy) {
            let at = self
                .in_flight
                .iter()
                .position(|x| x.arrive_s > m.arrive_s)
                .unwrap_or(self.in_flight.len());
            self.in_flight.insert(at, m);
        }
    }

    /// Whether vehicle `i` is inside a crossing zone now (true motion).
    #[must_use]
    pub fn in_zone(&self, i: usize) -> bool {
        self.vehicles.get(i).is_some_and(|v| v.zone.is_some())
    }

    /// Whether every vehicle with a lap count has ended its run.
    #[must_use]
    pub fn done(&self) -> bool {
        self.vehicles
            .iter()
            .all(|v| v.spec.laps <= 0.0 || v.progress.done())
    }

    /// The car ahead of car `i` on its lane at the last step's start.
    #[must_use]
    pub fn leader_of(&self, i: usize) -> Option<Leader> {
        self.leaders.get(i).copied().flatten().map(|(l, _)| l)
    }

    /// Collisions so far, counted once per car in each.
    #[must_use]
    pub fn collisions(&self) -> u32 {
        self.vehicles.iter().map(|v| v.collisions).sum()
    }

    /// Per signal group, how long until a crossing approach turns green,
    /// from what the radio says now ([`crate::perception::conflict_green_s`]).
    fn conflicts_heard(&self, heard: &[LightView]) -> Vec<Option<f64>> {
        (0..self.neighbours.len())
            .map(|g| {
                let mine = heard.get(g).and_then(|v| v.signal);
                crate::perception::conflict_green_s(
                    mine.as_ref(),
                    self.neighbours[g]
                        .iter()
                        .map(|&h| heard.get(h).and_then(|v| v.signal)),
                )
            })
            .collect()
    }

    /// Each lane's running cars in order along it, and each car's leader
    /// (from the compact [`Kin`] of every car, not the cars themselves).
    fn find_leaders(&mut self) {
        for o in &mut self.order {
            o.clear();
        }
        for (i, k) in self.kin.iter().enumerate() {
            if !k.done {
                self.order[k.lane].push(i);
            }
        }
        let kin = &self.kin;
        let length = self.cfg.limits.length_m;
        self.leaders.iter_mut().for_each(|l| *l = None);
        for (lane, order) in self.route.lanes().iter().zip(&mut self.order) {
            // Cars do not overtake: the order only changes when one passes
            // the lap's start (and then it is nearly sorted).
            let by_place =
                |a: &usize, b: &usize| kin[*a].s_m.total_cmp(&kin[*b].s_m).then(a.cmp(b));
            if !order.is_sorted_by(|a, b| by_place(a, b).is_le()) {
                // A car passed the lap's start: the same ring, turned.
                let first = (0..order.len())
                    .min_by(|&x, &y| by_place(&order[x], &order[y]))
                    .unwrap_or(0);
                order.rotate_left(first);
                if !order.is_sorted_by(|a, b| by_place(a, b).is_le()) {
                    order.sort_by(by_place);
                }
            }
            let closed = lane.line.closed();
            let lap = lane.length_m();
            for_each_pair(order, closed, |me, ahead| {
                let l = &kin[ahead];
                self.leaders[me] = Some((
                    Leader {
                        gap_m: ahead_m(kin[me].s_m, l.s_m, closed, lap) - length,
                        v_mps: l.v_mps,
                        standing: l.v_mps < MOVING_MPS,
                    },
                    l.moving_since_s,
                ));
            });
        }
    }

    /// Count the collisions of the step just made: a car overlapping the
    /// one ahead of it, and cars of conflicting approaches in the same
    /// intersection's zone.
    fn count_collisions(&mut self) {
        let length = self.cfg.limits.length_m;
        let kin = &self.kin;
        let hit = &mut self.hit;
        hit.clear();
        hit.resize(kin.len(), false);
        for (lane, order) in self.route.lanes().iter().zip(&self.order) {
            let closed = lane.line.closed();
            let lap = lane.length_m();
            for_each_pair(order, closed, |me, ahead| {
                let (f, l) = (&kin[me], &kin[ahead]);
                if !(l.done || f.done) && ahead_m(f.s_m, l.s_m, closed, lap) < length {
                    hit[me] = true;
                    hit[ahead] = true;
                }
            });
        }
        self.in_zones.clear();
        // Without conflicting groups (crosswalk mode) no zone is shared
        // wrongly.
        let any_conflict = self.conflicts.iter().any(|&c| c);
        self.in_zones.extend(
            kin.iter()
                .take(if any_conflict { kin.len() } else { 0 })
                .enumerate()
                .filter(|(_, k)| !k.done)
                .filter_map(|(i, k)| k.zone.map(|(x, g)| (x, g, i))),
        );
        let groups = self.controller.plan().groups().len();
        for (a, &(xa, ga, ia)) in self.in_zones.iter().enumerate() {
            for &(xb, gb, ib) in &self.in_zones[a + 1..] {
                if xa == xb && self.conflicts.get(ga * groups + gb) == Some(&true) {
                    hit[ia] = true;
                    hit[ib] = true;
                }
            }
        }
        for (i, (&h, was)) in hit.iter().zip(&mut self.colliding).enumerate() {
            if h && !*was {
                self.vehicles[i].collisions += 1;
            }
            *was = h;
        }
    }

    /// Run until every vehicle is done or the time limit.
    pub fn run(&mut self) {
        while !self.done() && self.t_s() < self.cfg.t_max_s {
            self.step();
        }
    }

    /// What the radio says now, per group: read once for every car.
    fn radio(&self, t: f64, timeout: f64) -> Vec<LightView> {
        self.heard.as_ref().map_or_else(Vec::new, |h| {
            h.signals
                .iter()
                .map(|&signal| {
                    LightInput {
                        signal,
                        received_at_s: h.t_s,
                        plan_pending: h.plan_pending,
                    }
                    .view(t, timeout)
                })
                .collect()
        })
    }

    /// One fixed step of every vehicle.
    pub fn step(&mut self) {
        let dt = self.cfg.dt.as_secs_f64();
        let t = self.t_s();
        let timeout = self.cfg.spat_timeout.as_secs_f64();
        let lim = self.cfg.limits;
        let frame = *self.route.frame();
        let record = self.cfg.record;
        let k_max = lim.max_curvature();
        let heard_now = self.radio(t, timeout);
        let conflict_now = self.conflicts_heard(&heard_now);
        let heard_age_s = self.heard.as_ref().map(|h| t - h.t_s);
        let localise = self.cfg.gps.localise;
        let gps_due =
            (record || localise) && self.gps_every > 0 && self.step.is_multiple_of(self.gps_every);
        self.find_leaders();
        for (i, (veh, &leader)) in self.vehicles.iter_mut().zip(&self.leaders).enumerate() {
            if veh.progress.done() {
                continue;
            }
            let lane = &self.route.lanes()[veh.lane];
            let (next, position_sd_m) = match &veh.estimate {
                Some(e) if localise => e.to_stop(lane, t),
                _ => (veh.progress.to_stop(), 0.0),
            };
            let group = next.map(|(i, _)| veh.groups[i]);
            // No stop ahead: nothing to stop for.
            let lamp = group.map_or(HELD_GREEN, |g| self.lamps[g]);
            let read = group.and_then(|g| heard_now.get(g).copied());
            let perception = Perception {
                t_s: t,
                v_mps: veh.lon.v_mps,
                stop: next.map(|(i, d)| StopAhead {
                    distance_m: d,
                    zone_m: lane.stops()[i].zone_m,
                }),
                clearing: veh.zone.is_some(),
                position_sd_m,
                signal: read.and_then(|r| r.signal),
                light_mode: read.map_or(LightMode::Unheard, |r| r.mode),
                predicted: read.map(|r| r.predicted),
                heard_age_s,
                updated: self.heard_changed,
                lap_m: lane.line.closed().then(|| lane.length_m()),
                lamp,
                speed_limit_mps: self.speed_limit_mps,
                leader: leader.map(|(l, _)| l),
                route_left_m: veh
                    .end_odometer_m
                    .map(|end| (end - veh.tracker.odometer_m(lane)).max(0.0)),
                conflict_green_s: group.and_then(|g| conflict_now.get(g).copied().flatten()),
            };
            let mut cmd = veh.driver.command(&perception, dt, &lim);
            cmd.a_mps2 = follow(veh, leader, &perception, cmd.a_mps2, &lim);
            veh.last = Some(cmd);
            veh.light_mode = perception.light_mode;
            let before = veh.drive(lane, cmd.a_mps2, (t, dt), &lim, k_max);
            let v = veh.lon.v_mps;
            let lamps = &self.lamps;
            let groups = &veh.groups;
            veh.progress
                .judge(lane, &veh.tracker, before, t + dt, lim.length_m, |stop| {
                    lamps[groups[stop]].state == LightState::Green
                });
            veh.zone = zone_behind(lane, &veh.progress, veh.tracker.progress_m(), lim.length_m);
            self.kin[i] = Kin::of(veh, &self.route);
            let driven = veh.progress.distance_m(lane, &veh.tracker);
            if record {
                veh.trajectory.push(Sample {
                    t_s: t + dt,
                    distance_m: driven,
                    v_mps: v,
                    a_mps2: veh.lon.a_mps2,
                    x_m: veh.pose.x_m,
                    y_m: veh.pose.y_m,
                    to_stop_m: veh.progress.to_stop().map_or(f64::NAN, |(_, d)| d),
                    lamp: lamp.state,
                    target_mps: cmd.target_mps,
                });
            }
            if gps_due {
                let fix = gps_fix(
                    &mut self.rng,
                    &self.cfg.gps,
                    &frame,
                    veh.pose.position(),
                    t + dt,
                );
                if localise {
                    let e = veh.estimate.get_or_insert_with(|| {
                        Box::new(Estimate::new(veh.tracker, self.cfg.gps.noise_sd_m))
                    });
                    e.fix(lane, t + dt, frame.to_local(fix.position));
                }
                if record {
                    veh.gps.push(fix);
                }
            }
        }
        self.count_collisions();
        self.step += 1;
        self.refresh_light(false);
    }
}
