//! The vehicle node's logic: localise on the lane from odometry, keep the
//! last SPaT with its age, run the driver, and turn its acceleration and
//! pure pursuit into a velocity command (`Twist`) for the car.

use waypoints::{Enu, LaneRoute, Tracker};

use crate::driver::Driver;
use crate::dynamics::{pure_pursuit, Pose};
use crate::params::Limits;
use crate::perception::{Command, Perception, StopAhead};
use crate::signal::{LightInput, LightMode, Signal, HELD_RED};

/// The last SPaT a car received: each group's light, and when it was
/// sent (its stamp on the car's clock: a light is aged from when it was
/// true, not from when it arrived, so latency is not read as time left).
#[derive(Debug, Clone, PartialEq)]
pub struct HeardSpat {
    pub groups: Vec<(String, Signal)>,
    pub stamp_s: f64,
    pub phase_count: u64,
    /// The RSU had an edit waiting for the next phase boundary.
    pub plan_pending: bool,
}

/// One control step's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Forward speed to drive now, m/s.
    pub speed_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    pub command: Command,
    /// To the next stop point, m.
    pub to_stop_m: Option<f64>,
    /// Age of the last SPaT, s.
    pub spat_age_s: Option<f64>,
    /// How the light was read.
    pub light_mode: LightMode,
}

/// A car's onboard state.
#[derive(Debug, Clone)]
pub struct Onboard {
    pub driver: Driver,
    pub limits: Limits,
    pub spat_timeout_s: f64,
    pub speed_limit_mps: f64,
    pose: Option<Pose>,
    speed_mps: f64,
    tracker: Option<Tracker>,
    spat: Option<HeardSpat>,
    spat_changed: bool,
    /// The speed commanded last: the driver's acceleration is integrated
    /// into it, so the car's speed loop follows a ramp of that slope.
    commanded_mps: Option<f64>,
}

/// The commanded speed stays within this of the measured speed, m/s: it
/// leads the car by about the drive's response, never by a runaway.
const COMMAND_LEAD_MPS: f64 = 0.5;

impl Onboard {
    #[must_use]
    pub fn new(driver: Driver, limits: Limits, speed_limit_mps: f64) -> Self {
        Self {
            driver,
            limits,
            spat_timeout_s: crate::DEFAULT_SPAT_TIMEOUT.as_secs_f64(),
            speed_limit_mps,
            pose: None,
            speed_mps: 0.0,
            tracker: None,
            spat: None,
            spat_changed: false,
            commanded_mps: None,
        }
    }

    /// Odometry: position in the course's plane, heading, speed.
    pub fn on_odometry(&mut self, lane: &LaneRoute, pose: Pose, speed_mps: f64) {
        match &mut self.tracker {
            Some(t) => {
                t.update(lane, pose.position());
            }
            None => self.tracker = Some(Tracker::acquire(lane, pose.position())),
        }
        self.pose = Some(pose);
        self.speed_mps = speed_mps;
    }

    /// A SPaT arrived. One not stamped after the last one kept (a
    /// duplicate, or one overtaken on the way) is dropped: `false`.
    pub fn on_spat(&mut self, spat: HeardSpat) -> bool {
        if self
            .spat
            .as_ref()
            .is_some_and(|s| spat.stamp_s <= s.stamp_s)
        {
            return false;
        }
        self.spat_changed |= self.spat.as_ref().is_none_or(|s| {
            s.phase_count != spat.phase_count || s.plan_pending != spat.plan_pending
        });
        self.spat = Some(spat);
        true
    }

    /// Progress along the lap, m (once localised).
    #[must_use]
    pub fn progress_m(&self) -> Option<f64> {
        self.tracker.map(|t| t.progress_m())
    }

    /// The command for now; `None` until the first odometry.
    pub fn control(&mut self, lane: &LaneRoute, t_s: f64, dt_s: f64) -> Option<Control> {
        let (pose, tracker) = (self.pose?, self.tracker?);
        let next = lane.next_stop_index(tracker.progress_m());
        let group = next.map(|(i, _)| lane.stops()[i].signal_group.as_str());
        let input = match (&self.spat, group) {
            (Some(h), Some(g)) => h
                .groups
                .iter()
                .find(|(n, _)| n == g)
                .map(|(_, s)| LightInput {
                    signal: *s,
                    received_at_s: h.stamp_s,
                    plan_pending: h.plan_pending,
                }),
            _ => None,
        };
        let view = input.map(|i| i.view(t_s, self.spat_timeout_s));
        // One RSU, one intersection: the SPaT's other groups are the other
        // approaches of the car's crossing.
        let conflict_green_s = match (&self.spat, group) {
            (Some(h), Some(g)) => crate::perception::conflict_green_s(
                view.and_then(|v| v.signal).as_ref(),
                h.groups.iter().filter(|(n, _)| n != g).map(|(_, s)| {
                    LightInput {
                        signal: *s,
                        received_at_s: h.stamp_s,
                        plan_pending: h.plan_pending,
                    }
                    .view(t_s, self.spat_timeout_s)
                    .signal
                }),
            ),
            _ => None,
        };
        // A car has no lamp of its own to look at: it sees what it heard
        // (a human in the real lot would look at the lamp).
        let lamp = view.map_or(HELD_RED, |v| v.predicted);
        let light_mode = view.map_or(LightMode::Unheard, |v| v.mode);
        let perception = Perception {
            t_s,
            v_mps: self.speed_mps,
            stop: next.map(|(i, d)| StopAhead {
                distance_m: d,
                zone_m: lane.stops()[i].zone_m,
            }),
            clearing: crate::perception::clearing(lane, tracker.progress_m(), self.limits.length_m),
            position_sd_m: 0.0,
            signal: view.and_then(|v| v.signal),
            light_mode,
            predicted: view.map(|v| v.predicted),
            heard_age_s: self.spat.as_ref().map(|h| t_s - h.stamp_s),
            updated: std::mem::take(&mut self.spat_changed),
            lap_m: lane.line.closed().then(|| lane.length_m()),
            lamp,
            speed_limit_mps: self.speed_limit_mps,
            leader: None,
            route_left_m: None,
            conflict_green_s,
        };
        let command = self.driver.command(&perception, dt_s, &self.limits);
        // Integrate the acceleration into the commanded speed (commanding
        // "measured + a·dt" would brake only dt/τ as hard as asked).
        let base = self.commanded_mps.unwrap_or(self.speed_mps);
        let speed = (base + command.a_mps2 * dt_s)
            .clamp(
                self.speed_mps - COMMAND_LEAD_MPS,
                self.speed_mps + COMMAND_LEAD_MPS,
            )
            .max(0.0);
        self.commanded_mps = Some(speed);
        let k_max = self.limits.max_curvature();
        let kappa = pure_pursuit(
            lane,
            tracker.segment(),
            tracker.progress_m(),
            &pose,
            speed,
            k_max,
        );
        Some(Control {
            speed_mps: speed,
            yaw_rate: speed * kappa,
            command,
            to_stop_m: next.map(|(_, d)| d),
            spat_age_s: self.spat.as_ref().map(|s| t_s - s.stamp_s),
            light_mode,
        })
    }
}

/// Where a car at (`x`, `y`) heading (`cos`, `sin`) is, as a pose.
#[must_use]
pub fn pose(x: f64, y: f64, cos: f64, sin: f64) -> Pose {
    Pose::new(Enu::new(x, y), Enu::new(cos, sin))
}
