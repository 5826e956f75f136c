//! Glide: our planner. On every light update it picks the highest speed,
//! within its minimum and maximum, that brings the car to the stop point
//! inside a green window (with a margin after it opens) and through the
//! crossing zone before that window closes (with a margin), reaching the
//! speed at comfort acceleration. The speed loop and the jerk limit of the
//! dynamics turn that into a smooth profile; re-planning at every update
//! closes the loop. No window reachable: it plans to stop at the line.
//!
//! On a loop the next stop after the crossing is a lap away, so the same
//! search picks a cruise speed whose lap time lands inside a later green.
//! When the light goes quiet it keeps the plan it made from the last fresh
//! message while the prediction holds ([`LightMode::Predicted`]), with the
//! stop-line rule treating a predicted red as red; lost for longer, it
//! stops at the line until the light is heard again.

use rsu::LightState;

use crate::dynamics::speed_keeping;
use crate::params::Limits;
use crate::perception::{lost_light, stop_line_guard, Advisory, Command, Perception};
use crate::signal::{Green, LightMode, MAX_GREENS};

// The platoon's plan: a car that keeps the queue's slot (glide/platoon.rs).
mod platoon;
pub use platoon::{
    at_speed_s, CREEP_MPS, LAUNCH_SHARE, SLOT_CLOSE_MARGIN_S, SLOT_EARLY_S, SLOT_LATE_S,
};

/// Glide's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlideParams {
    /// Slowest speed it will cruise at, m/s (a crawl is not a glide).
    pub min_mps: f64,
    /// Fastest, m/s; `None`: the course's speed limit.
    pub max_mps: Option<f64>,
    /// Arrive at least this long after a green opens, s.
    pub open_margin_s: f64,
    /// Leave the zone at least this long before it closes, s.
    pub close_margin_s: f64,
    /// How many of the next stops one speed should make on green (on a
    /// loop, laps apart); fewer if no speed makes them all.
    pub arrivals: usize,
    /// Comfort against speed, 0 to 1: which of the speeds that make the
    /// greens it picks. 0 takes the fastest; higher weights stay nearer the
    /// speed it has (less ∫|a|dt, more travel time); 1 changes speed only
    /// as much as the greens demand.
    pub weight: f64,
}

/// Glide's default weight: speed first (the fastest speed that arrives on
/// green, which also keeps its ∫|a|dt low: it never stops).
pub const DEFAULT_WEIGHT: f64 = 0.0;

/// A queue at the line discharges about one car per this long, s: the
/// base saturation headway of the Highway Capacity Manual (HCM 2010,
/// chapter 18: 1900 vehicles per hour of green per lane, 1.9 s), rounded
/// up for the lot's slow cars.
pub const DISCHARGE_HEADWAY_S: f64 = 2.0;

impl Default for GlideParams {
    fn default() -> Self {
        Self {
            min_mps: 1.0,
            max_mps: None,
            open_margin_s: 1.0,
            close_margin_s: 0.5,
            arrivals: 2,
            weight: DEFAULT_WEIGHT,
        }
    }
}

/// The glide planner and its last plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Glide {
    pub params: GlideParams,
    plan: Option<Plan>,
    planned_at_s: f64,
    /// The last plan was slowed to the car ahead's speed: it is not kept
    /// for its smoothness once the car ahead speeds up.
    held_back: bool,
}

/// A plan: the speed to hold, or a stop at the line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plan {
    Speed(f64),
    StopAtLine,
}

// ANCHOR: arrival
/// Time to cover `d` metres from speed `v0` when the car changes to speed
/// `v` at acceleration `up` (or deceleration `down`) and then holds it.
#[must_use]
pub fn arrival_s(d: f64, v0: f64, v: f64, up: f64, down: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    if v >= v0 {
        let d_change = (v * v - v0 * v0) / (2.0 * up);
        if d_change >= d {
            // Still accelerating at the line.
            return (-v0 + (v0 * v0 + 2.0 * up * d).sqrt()) / up;
        }
        (v - v0) / up + (d - d_change) / v
    } else {
        let d_change = (v0 * v0 - v * v) / (2.0 * down);
        if d_change >= d {
            // Still slowing at the line.
            let disc = (v0 * v0 - 2.0 * down * d).max(0.0);
            return (v0 - disc.sqrt()) / down;
        }
        if v <= 0.0 {
            return f64::INFINITY;
        }
        (v0 - v) / down + (d - d_change) / v
    }
}

// ANCHOR_END: arrival

/// The held speed whose [`arrival_s`] is `t` (the closed-form inverse of
/// the two quadratics); `None` if no speed arrives exactly then (too
/// early even accelerating all the way, or later than a stop allows).
#[must_use]
pub fn speed_for(d: f64, v0: f64, t: f64, up: f64, down: f64) -> Option<f64> {
    if t <= 0.0 || d <= 0.0 {
        return None;
    }
    let cruise_t = if v0 > 0.0 { d / v0 } else { f64::INFINITY };
    if t < cruise_t {
        // Faster: v²/(2a) − v(v0/a + t) + d + v0²/(2a) = 0, smaller root.
        let b = v0 / up + t;
        let c = d + v0 * v0 / (2.0 * up);
        let disc = b * b - 2.0 * c / up;
        if disc < 0.0 {
            return None;
        }
        let v = up * (b - disc.sqrt());
        ((v * v - v0 * v0) / (2.0 * up) <= d).then_some(v)
    } else {
        // Slower: v²/(2a) + v(t − v0/a) − (d − v0²/(2a)) = 0, larger root.
        let b = t - v0 / down;
        let c = d - v0 * v0 / (2.0 * down);
        let disc = b * b + 2.0 * c / down;
        if disc < 0.0 {
            return None;
        }
        let v = down * (-b + disc.sqrt());
        (v > 0.0 && (v0 * v0 - v * v) / (2.0 * down) <= d).then_some(v)
    }
}

/// Replan at least this often, s: closes the loop on speed errors between
/// light updates.
pub const REPLAN_PERIOD_S: f64 = 1.0;

/// A held speed this close to a feasible interval is still kept, m/s: the
/// speed loop settles within it.
const KEEP_TOLERANCE_MPS: f64 = 0.02;

/// A launch towards a green reaches the line at least this long after it
/// opens, s: more than the stop-line rule's half second, so the rule,
/// which judges the arrival at the present speed, never brakes a launch.
pub const LAUNCH_MARGIN_S: f64 = 0.6;

/// Closer to the stop point than this, a car is crossing now, m.
const AT_LINE_M: f64 = 1.5;

/// Speed intervals `[lo, hi]`, one per reachable green window.
type Intervals = ([(f64, f64); MAX_GREENS], usize);

impl Glide {
    /// Speeds that arrive `dist` ahead inside one of `greens` and
    /// leave the zone before it closes.
    #[allow(clippy::too_many_arguments)]
    fn intervals(
        &self,
        dist: f64,
        v0: f64,
        greens: &[Green],
        vmax: f64,
        clear_m: f64,
        queue_s: f64,
        lim: &Limits,
    ) -> Intervals {
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        let fastest = arrival_s(dist, v0, vmax, up, down);
        let mut out = ([(0.0, 0.0); MAX_GREENS], 0);
        for w in greens {
            // A green that is already open sets no earliest arrival; a
            // queue ahead must leave first.
            let earliest = if w.open_s <= 0.0 {
                queue_s
            } else {
                w.open_s + self.params.open_margin_s + queue_s
            };
            // Highest speed that does not arrive before `earliest`.
            let hi = if dist < AT_LINE_M {
                // At the line now: only a green open now lets it pass.
                if w.open_s > 0.0 {
                    continue;
                }
                vmax
            } else if fastest >= earliest {
                vmax
            } else {
                match speed_for(dist, v0, earliest, up, down) {
                    Some(v) => v.min(vmax),
                    None => continue,
                }
            };
            // Lowest speed that still leaves the zone before it closes.
            let lo = if w.close_s.is_infinite() {
                0.0
            } else {
                let latest = w.close_s - self.params.close_margin_s;
                if arrival_s(dist + clear_m, v0, vmax, up, down) > latest {
                    continue; // even the fastest is too late for this green
                }
                speed_for(dist + clear_m, v0, latest, up, down).unwrap_or(0.0)
            };
            let lo = lo.max(self.params.min_mps);
            if lo <= hi {
                out.0[out.1] = (lo, hi);
                out.1 += 1;
            }
        }
        out
    }

    /// Plan from the perception and a light (fresh or predicted): the
    /// highest speed that makes the next `arrivals` stops on green (a loop's
    /// next stops are laps apart), settling for fewer if none does.
    #[must_use]
    pub fn plan(&self, p: &Perception, sig: &crate::signal::Signal, lim: &Limits) -> Plan {
        self.decide(p, sig, lim).0
    }

    /// The fastest it drives: its own maximum or the road's limit, no
    /// faster than the car can.
    fn top_speed(&self, p: &Perception, lim: &Limits) -> f64 {
        self.params
            .max_mps
            .unwrap_or(p.speed_limit_mps)
            .min(lim.max_speed_mps)
    }

    /// As [`plan`](Self::plan), and whether the car ahead held the speed
    /// down (such a speed is not kept for its smoothness next time).
    fn decide(&self, p: &Perception, sig: &crate::signal::Signal, lim: &Limits) -> (Plan, bool) {
        let vmax = self.top_speed(p, lim);
        let Some(stop) = p.stop else {
            return (Plan::Speed(vmax), false);
        };
        let (d, v0) = (stop.distance_m, p.v_mps);
        let route_left = p.route_left_m.unwrap_or(f64::INFINITY);
        if d > route_left {
            // Its route ends before the next stop: nothing to time.
            return (Plan::Speed(vmax), false);
        }
        let clear_m = stop.zone_m + lim.length_m;
        // Feasibility with its own maximum (a leader pulling away from a
        // queue speeds up too); the speed it drives no faster than a leader
        // it follows.
        let (cap, queue_s) = Self::behind(p, d, vmax, self.params.min_mps, lim);
        let floor_cap = cap.max(self.params.min_mps);
        let mut found = [Green {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_GREENS];
        let n = sig.greens_ahead(&mut found);
        let found = &found[..n];
        let at =
            |dist: f64, queue_s: f64| self.intervals(dist, v0, found, vmax, clear_m, queue_s, lim);
        let first = at(d, queue_s);
        let mut set: Vec<(f64, f64)> = first.0[..first.1].to_vec();
        if let Some(lap) = p.lap_m {
            set = self.on_later_laps(set, d, lap, route_left, |dist| at(dist, 0.0));
        }
        if let Some(cur) = self.cruise_kept(p, floor_cap, &set) {
            return (Plan::Speed(cur), false);
        }
        // Otherwise the highest speed that works.
        match self.pick(&set, v0, vmax) {
            Some(v) => (
                Plan::Speed(v.min(floor_cap)),
                cap < vmax && v >= floor_cap - 1e-9,
            ),
            None => (Plan::StopAtLine, false),
        }
    }

    /// `set` narrowed to the speeds that also make the stops of the laps
    /// after this one on its route (`arrivals` stops in all; `at` gives a
    /// stop's speeds by its distance): as many laps as some speed makes,
    /// the most first; `set` itself if none does. Stops beyond the end of
    /// its route need no green.
    fn on_later_laps(
        &self,
        set: Vec<(f64, f64)>,
        d: f64,
        lap: f64,
        route_left: f64,
        at: impl Fn(f64) -> Intervals,
    ) -> Vec<(f64, f64)> {
        let on_route = (1..self.params.arrivals.max(1))
            .take_while(|&j| d + j as f64 * lap <= route_left)
            .count();
        for k in (1..=on_route).rev() {
            let mut all = set.clone();
            for j in 1..=k {
                let next = at(d + j as f64 * lap);
                all = all
                    .iter()
                    .flat_map(|&(a, b)| {
                        next.0[..next.1]
                            .iter()
                            .map(move |&(c, e)| (a.max(c), b.min(e)))
                    })
                    .filter(|(lo, hi)| lo <= hi)
                    .collect();
            }
            if !all.is_empty() {
                return all;
            }
        }
        set
    }

    /// Smoothness first: the cruise speed it holds, if that still makes
    /// `set` (every change of speed costs ∫|a|dt); not if the car ahead
    /// set it, if it is over `floor_cap` (the car ahead's pace), or if the
    /// car is below its own minimum speed.
    fn cruise_kept(&self, p: &Perception, floor_cap: f64, set: &[(f64, f64)]) -> Option<f64> {
        let Some(Plan::Speed(cur)) = self.plan else {
            return None;
        };
        (!self.held_back
            && cur <= floor_cap + KEEP_TOLERANCE_MPS
            && p.v_mps >= self.params.min_mps
            && set
                .iter()
                .any(|&(lo, hi)| lo - KEEP_TOLERANCE_MPS <= cur && cur <= hi + KEEP_TOLERANCE_MPS))
        .then_some(cur)
    }

    /// The car ahead, for planning: the highest speed worth planning
    /// behind it (no faster than a moving leader it is following) and how
    /// long a queue standing between it and the line takes to leave, s.
    fn behind(p: &Perception, d: f64, vmax: f64, min_mps: f64, lim: &Limits) -> (f64, f64) {
        let Some(l) = p.leader else {
            return (vmax, 0.0);
        };
        let slot = lim.length_m + crate::following::MIN_GAP_M;
        if l.standing && l.gap_m < d {
            // Cars between it and the line, the leader included.
            let ahead = 1.0 + ((d - l.gap_m - lim.length_m).max(0.0) / slot).floor();
            return (vmax, ahead * DISCHARGE_HEADWAY_S);
        }
        let following = crate::following::MIN_GAP_M
            + crate::following::TIME_GAP_S * p.v_mps.max(l.v_mps)
            + 2.0 * slot;
        if !l.standing && l.gap_m < following {
            return (vmax.min(l.v_mps.max(min_mps)), 0.0);
        }
        (vmax, 0.0)
    }

    /// Which speed of `set` (intervals `[lo, hi]`) to drive from `v0`: the
    /// one that minimises `w·((v − v0)/vmax)² + (1 − w)·(1 − v/vmax)`, the
    /// weight `w` trading a change of speed (∫|a|dt) against speed.
    fn pick(&self, set: &[(f64, f64)], v0: f64, vmax: f64) -> Option<f64> {
        let w = self.params.weight.clamp(0.0, 1.0);
        let vmax = vmax.max(1e-6);
        let cost = |v: f64| w * ((v - v0) / vmax).powi(2) + (1.0 - w) * (1.0 - v / vmax);
        // The unconstrained best: v0 + (1 − w)·vmax / (2w).
        let best = if w <= 0.0 {
            f64::INFINITY
        } else {
            v0 + (1.0 - w) * vmax / (2.0 * w)
        };
        set.iter()
            .map(|&(lo, hi)| best.clamp(lo, hi))
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
    }

    /// Cross at speed: a car gliding slower than its maximum towards the
    /// last crossing of its route, at a green that is yet to open (or open
    /// now), speeds up to its maximum as
    /// soon as doing so from here still reaches the line at least
    /// [`LAUNCH_MARGIN_S`] after the green opens and clears the zone before
    /// it closes: it arrives as the green starts, at speed, instead of
    /// holding its slow glide through the zone. `Some(speed)` to drive.
    fn launch(
        &self,
        p: &Perception,
        sig: &crate::signal::Signal,
        planned: f64,
        vmax: f64,
        lim: &Limits,
    ) -> Option<f64> {
        // A launch buys time with a change of speed: speed-first weights
        // only.
        if p.light_mode != LightMode::Fresh || planned >= vmax - 1e-9 || self.params.weight > 0.5 {
            return None;
        }
        let stop = p.stop?;
        let d = stop.distance_m;
        // Only into the last crossing of its route: elsewhere the next
        // lap's glide would take the speed back, at twice the ∫|a|dt.
        let route_left = p.route_left_m?;
        let last = p.lap_m.is_none_or(|lap| d + lap > route_left);
        if d > route_left || !last || d < AT_LINE_M {
            return None;
        }
        let (vmax, queue_s) = Self::behind(p, d, vmax, self.params.min_mps, lim);
        if queue_s > 0.0 || vmax <= planned {
            return None;
        }
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        let arrive = arrival_s(d, p.v_mps, vmax, up, down);
        // The speed loop closes on its target slower than the comfort
        // acceleration: for the zone's far end, half of it.
        let leave = arrival_s(
            d + stop.zone_m + lim.length_m,
            p.v_mps,
            vmax,
            0.5 * up,
            down,
        );
        let mut found = [Green {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_GREENS];
        let n = sig.greens_ahead(&mut found);
        let w = found[..n].iter().find(|w| w.close_s > arrive)?;
        let open_ok = w.open_s <= 0.0 || arrive >= w.open_s + LAUNCH_MARGIN_S;
        let close_ok = leave <= w.close_s - self.params.close_margin_s;
        (open_ok && close_ok).then_some(vmax)
    }

    /// A new plan when one is due (fresh news, a phase change, a period
    /// passed while stopped on a prediction), or the platoon's slot.
    fn replan(&mut self, p: &Perception, sig: &crate::signal::Signal, vmax: f64, lim: &Limits) {
        // A prediction keeps the plan made from the last fresh message
        // (the stop-line rule, which treats a predicted red as red, keeps
        // the car able to stop); it re-plans on news of a phase change, or
        // to get going again from a stop. Fresh news: as often as it likes.
        let due = p.t_s - self.planned_at_s >= REPLAN_PERIOD_S;
        let replan = match p.light_mode {
            LightMode::Fresh => p.updated || due,
            _ => p.updated || (due && self.plan == Some(Plan::StopAtLine)),
        };
        if let Some(v) = self.slot_speed(p, sig, vmax, lim) {
            // The platoon's plan, from the queue's slot: every step.
            self.plan = Some(Plan::Speed(v));
            self.held_back = false;
            self.planned_at_s = p.t_s;
        } else if self.plan.is_none() || replan {
            let (plan, held_back) = self.decide(p, sig, lim);
            self.held_back = held_back;
            self.plan = Some(plan);
            self.planned_at_s = p.t_s;
        }
    }

    /// The plan driven: the acceleration, the target speed and the advice
    /// (before the stop-line rule has its say).
    fn follow_plan(
        &self,
        p: &Perception,
        sig: &crate::signal::Signal,
        vmax: f64,
        lim: &Limits,
    ) -> (f64, f64, Advisory) {
        let slotted = p.line_slot.is_some_and(|s| s.shared());
        if let Some(Plan::Speed(planned)) = self.plan {
            let v = if slotted {
                planned
            } else {
                self.launch(p, sig, planned, vmax, lim).unwrap_or(planned)
            };
            let adv = if (v - vmax).abs() < 1e-9 {
                Advisory::Cruise
            } else {
                Advisory::Glide
            };
            (speed_keeping(p.v_mps, v, lim), v, adv)
        } else {
            // Roll on no faster than a comfortable stop at the line allows.
            let room = p.stop.map_or(f64::INFINITY, |s| {
                (s.distance_m - crate::dynamics::STOP_MARGIN_M).max(0.0)
            });
            // Standing, it waits where it is rather than creep up to the
            // line (a creep and a stop would cost more than waiting): in a
            // queue that this green will not clear, it leaves at the next.
            let v = if p.v_mps < 0.5 {
                0.0
            } else {
                // Half its comfortable braking: the stop-line rule's stop
                // at the end then never has to brake hard.
                vmax.min((lim.comfort_brake_mps2 * room).sqrt())
            };
            (speed_keeping(p.v_mps, v, lim), v, Advisory::Stop)
        }
    }

    /// This step's command: the plan (made again when due) driven, the
    /// stop-line rule over it.
    pub fn command(&mut self, p: &Perception, lim: &Limits) -> Command {
        let vmax = self.top_speed(p, lim);
        let Some(sig) = p.signal else {
            // Lost beyond prediction, or never heard: stop at the line, as
            // for a red, until the light is heard again.
            self.plan = None;
            return lost_light(p, vmax, lim);
        };
        self.replan(p, &sig, vmax, lim);
        let (mut a, target, mut advisory) = self.follow_plan(p, &sig, vmax, lim);
        let must_stop =
            matches!(self.plan, Some(Plan::StopAtLine)) && sig.state != LightState::Green;
        let wait_for_green = !must_stop;
        if let Some(brake) = stop_line_guard(p, &sig, lim.comfort_brake_mps2, wait_for_green, lim) {
            a = a.min(brake);
            advisory = Advisory::Stop;
        }
        Command {
            a_mps2: a,
            target_mps: target,
            advisory,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn speed_for_inverts_arrival(d in 1.0f64..200.0, v0 in 0.0f64..4.0, v in 0.3f64..4.0) {
            let (up, down) = (0.8, 1.2);
            let t = arrival_s(d, v0, v, up, down);
            prop_assume!(t.is_finite());
            // Only where the speed is reached before the line is it unique.
            let d_change = (v * v - v0 * v0).abs() / (2.0 * if v >= v0 { up } else { down });
            prop_assume!(d_change < d * 0.99);
            let back = speed_for(d, v0, t, up, down).unwrap();
            prop_assert!((back - v).abs() < 1e-6, "v {v} back {back} (t {t})");
        }

        #[test]
        fn arrival_is_monotone_in_speed(d in 1.0f64..200.0, v0 in 0.0f64..4.0, v in 0.3f64..3.9) {
            let (up, down) = (0.8, 1.2);
            prop_assert!(arrival_s(d, v0, v + 0.1, up, down) <= arrival_s(d, v0, v, up, down) + 1e-9);
        }
    }
}
