//! Glide in a platoon: the speed that keeps the slot the RSU's queue gives
//! a car at its next stop line ([`rsu::queue`], sent with the SPaT). A
//! child of [`super`], so it sees the planner's own state.

use rsu::LightState;

use super::{arrival_s, speed_for, Glide, Plan, DISCHARGE_HEADWAY_S};
use crate::params::Limits;
use crate::perception::Perception;
use crate::signal::{Green, LightMode, MAX_GREENS};

/// In a platoon, a car moving slower than this to keep its slot holds
/// this crawl instead (it arrives a little early, and the queue's car
/// following keeps it back), m/s.
pub const CREEP_MPS: f64 = 0.15;

/// A car keeping a slot reaches the line at least this long before its
/// green ends, s: the stop-line rule's spare for a moving car (0.5 s) and
/// as much again for a lag behind its slot.
pub const SLOT_CLOSE_MARGIN_S: f64 = 1.0;

/// A car moving towards a green that closes before its slot takes that
/// green if it makes it this much before the end at its top speed, s (the
/// stop-line rule's spare and a half).
const TAKE_GREEN_SPARE_S: f64 = 1.0;

/// A crawl reaches its stop point this much short of it, m (the rule
/// that holds it there counts the stop point as the line).
const CRAWL_SHORT_M: f64 = 0.15;

/// A car standing in a platoon pulls away once its slot is so near that
/// holding this share of its top speed from here would reach the line
/// then: it waits where it stands and reaches the line at speed.
pub const LAUNCH_SHARE: f64 = 0.8;

/// A held speed may bring a car to the line this much before its slot, s
/// (the car ahead's following keeps it back if need be).
pub const SLOT_EARLY_S: f64 = 0.5;

/// ... or this much after it, s (the queue behind waits that much more).
pub const SLOT_LATE_S: f64 = 1.0;

/// When the green open at (or next after) `at_s` from now closes, s.
fn green_close(sig: &crate::signal::Signal, at_s: f64) -> Option<f64> {
    let mut found = [Green {
        open_s: 0.0,
        close_s: 0.0,
    }; MAX_GREENS];
    let n = sig.greens_ahead(&mut found);
    found[..n]
        .iter()
        .find(|w| w.close_s > at_s.max(0.0))
        .map(|w| w.close_s)
        .filter(|c| c.is_finite())
}

/// Time to cover `d` metres from `v0` holding `v1`, then speeding up at
/// `up` so as to reach the end at `vx` (when `v1` is slower): a glide that
/// crosses at speed.
#[must_use]
pub fn at_speed_s(d: f64, v0: f64, v1: f64, vx: f64, up: f64, down: f64) -> f64 {
    if v1 >= vx {
        return arrival_s(d, v0, v1, up, down);
    }
    let d_up = (vx * vx - v1 * v1) / (2.0 * up);
    if d_up >= d {
        return arrival_s(d, v0, vx, up, down);
    }
    arrival_s(d - d_up, v0, v1, up, down) + (vx - v1) / up
}

impl Glide {
    /// With the RSU's slot for it at the next line (`p.line_slot`): the
    /// speed to drive now so that it reaches the line at its slot, no
    /// slower than the slot asks (a car following in the same green): it
    /// glides at a lower speed and speeds up just before the line, in time. Standing,
    /// it waits (speed 0) until pulling away now arrives just then; too
    /// early even at a crawl, it crawls to its stop point, where the
    /// stop-line rule holds it until the green; due or late, its top speed.
    /// `None`: no slot to keep (no fresh or predicted light, no stop, or
    /// its route ends before it).
    pub(super) fn slot_speed(
        &self,
        p: &Perception,
        sig: &crate::signal::Signal,
        vmax: f64,
        lim: &Limits,
    ) -> Option<f64> {
        let (slot, d) = Self::slot_to_keep(p)?;
        let (v0, left) = (p.v_mps, slot.at_s - p.t_s);
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        let vx = Self::crossing_speed(p, &slot, vmax);
        // Behind a car standing in the queue: at its place no sooner than
        // it leaves.
        let cap = Self::behind_standing(p, sig, left, vmax, lim).max(CREEP_MPS);
        let latest = green_close(sig, left).map_or(f64::INFINITY, |c| c - SLOT_CLOSE_MARGIN_S);
        if arrival_s(d, v0, vmax, up, down) >= left - 1e-9 {
            // Due or late.
            return Some(vmax.min(cap));
        }
        if Self::takes_this_green(p, sig, (left, v0, vmax), lim) && cap >= vmax {
            return Some(vmax);
        }
        let t_cross = arrival_s(d, v0, vx.max(v0), up, down);
        let go = if v0 < 0.1 {
            // Standing: it pulls away once that no longer arrives early.
            t_cross >= left - SLOT_EARLY_S
        } else {
            // Moving: holding (or crossing speed) no earlier than the slot,
            // and still inside the slot's green (later, it must hurry).
            t_cross >= left - SLOT_EARLY_S && t_cross <= latest
        };
        if go {
            return Some(vx.max(v0).min(vmax).min(cap));
        }
        if v0 < 0.1 {
            // Standing: it waits where it is.
            return Some(0.0);
        }
        Some(self.glide_to_slot(p, (d, left, latest), (vx, cap, vmax), lim))
    }

    /// The RSU's slot for this car at its next line and the distance
    /// there, if it has one to keep: a slot shared with cars of its
    /// approach (alone, its own plan over the next greens is better), a
    /// fresh or predicted light, and a stop inside its route.
    fn slot_to_keep(p: &Perception) -> Option<(crate::perception::LineSlot, f64)> {
        let slot = p.line_slot.filter(crate::perception::LineSlot::shared)?;
        if !matches!(p.light_mode, LightMode::Fresh | LightMode::Predicted) {
            return None;
        }
        let d = p.stop?.distance_m;
        (d <= p.route_left_m.unwrap_or(f64::INFINITY)).then_some((slot, d))
    }

    /// The speed to cross the line at: where a car follows in the same
    /// green, and before a conflicting approach's green (a slow crossing
    /// would still be in the zone), a standing car launches to that speed
    /// in any case; else no slower than the slot asks.
    fn crossing_speed(p: &Perception, slot: &crate::perception::LineSlot, vmax: f64) -> f64 {
        if p.v_mps < 0.1 || p.conflict_green_s.is_some() {
            LAUNCH_SHARE * vmax
        } else {
            slot.min_speed_mps.min(vmax)
        }
    }

    /// A moving car too early for its slot: the speed it glides at to
    /// arrive on time (`d` m to the line, due in `left` s, no later than
    /// `latest`; crossing at `vx`, no faster than `cap`), the one it holds
    /// if that still does.
    fn glide_to_slot(
        &self,
        p: &Perception,
        (d, left, latest): (f64, f64, f64),
        (vx, cap, vmax): (f64, f64, f64),
        lim: &Limits,
    ) -> f64 {
        let (v0, up, down) = (p.v_mps, lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        // Just past a crossing (a loop's last line is a lap less this
        // stop ahead), it leaves the zone behind at the clearing speed at
        // least: the car behind may still be in it.
        let zone_m = p.stop.map_or(0.0, |s| s.zone_m);
        let floor = match p.lap_m {
            Some(lap) if lap - d < zone_m + 3.0 * lim.length_m => {
                crate::perception::CLEARING_MPS.min(vmax)
            }
            _ => CREEP_MPS,
        };
        let cap = cap.max(floor);
        let at = |v1: f64| at_speed_s(d, v0, v1, vx, up, down);
        let on_time = |at: f64| at >= left - SLOT_EARLY_S && at <= (left + SLOT_LATE_S).min(latest);
        // Smoothness first: the speed it holds, if it still arrives on time.
        if let Some(Plan::Speed(cur)) = self.plan {
            if (floor..=cap).contains(&cur) && on_time(at(cur)) {
                return cur;
            }
        }
        Self::glide_or_crawl((d, v0, left), (floor, cap, vmax), at, lim)
    }

    /// The cruise `v1` whose glide `at(v1)` reaches the line at `left` s
    /// from now (between `floor` and `vmax`, no faster than `cap`); too
    /// early even at `floor`, a crawl to the stop point by then.
    fn glide_or_crawl(
        (d, v0, left): (f64, f64, f64),
        (floor, cap, vmax): (f64, f64, f64),
        at: impl Fn(f64) -> f64,
        lim: &Limits,
    ) -> f64 {
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        if at(floor) >= left {
            let (mut lo, mut hi) = (floor, vmax);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if at(mid) > left {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return hi.min(cap);
        }
        // Too early even at a crawl: crawl to the stop point, there by the
        // slot (the stop-line rule holds a crawl there until the green).
        let crawl_d = (d - crate::dynamics::STOP_MARGIN_M - CRAWL_SHORT_M).max(0.0);
        let v = speed_for(crawl_d, v0, left, up, down).unwrap_or(CREEP_MPS);
        v.clamp(CREEP_MPS, cap.max(CREEP_MPS))
    }

    /// Moving, its slot beyond the green that is open now, which it can
    /// still make at its top speed (into it with the stop-line rule's
    /// spare; out of the zone too before a conflicting green): it takes
    /// this green rather than crawl to the next (the RSU re-plans the
    /// queue behind from where it is).
    fn takes_this_green(
        p: &Perception,
        sig: &crate::signal::Signal,
        (left, v0, vmax): (f64, f64, f64),
        lim: &Limits,
    ) -> bool {
        let (LightState::Green, Some(green_left), Some(stop)) =
            (sig.state, sig.time_left_s, p.stop)
        else {
            return false;
        };
        if v0 < 0.1 || left <= green_left {
            return false;
        }
        let clear = if p.conflict_green_s.is_some() {
            stop.zone_m + lim.length_m
        } else {
            0.0
        };
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        arrival_s(stop.distance_m + clear, v0, vmax, up, down) + TAKE_GREEN_SPARE_S < green_left
    }

    /// Behind a car standing between it and the line (one waiting for its
    /// own slot, a headway before this car's at `slot_left_s` from now):
    /// the fastest this car may go now and reach the standing car's place
    /// only once that car has pulled away (it launches as
    /// [`Self::slot_speed`] does), m/s; unbounded if no car stands ahead.
    fn behind_standing(
        p: &Perception,
        sig: &crate::signal::Signal,
        slot_left_s: f64,
        vmax: f64,
        lim: &Limits,
    ) -> f64 {
        let (Some(l), Some(stop)) = (p.leader.filter(|l| l.standing), p.stop) else {
            return f64::INFINITY;
        };
        let ahead_d = stop.distance_m - l.gap_m - lim.length_m;
        if ahead_d < 0.0 {
            return f64::INFINITY;
        }
        let (up, down) = (lim.comfort_accel_mps2, lim.comfort_brake_mps2);
        let headway = crate::following::TIME_GAP_S
            + (lim.length_m + crate::following::MIN_GAP_M) / vmax.max(0.1);
        // It leaves no sooner than its slot says, nor than a queue standing
        // at the line can let it: the green's start, and a discharge
        // headway for each car standing between it and the line.
        let queued = (ahead_d / (lim.length_m + crate::following::QUEUE_GAP_M)).floor();
        let mut found = [Green {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_GREENS];
        let n = sig.greens_ahead(&mut found);
        let green_s = found[..n]
            .first()
            .map_or(f64::INFINITY, |w| w.open_s.max(0.0));
        let its_launch =
            (slot_left_s - headway - arrival_s(ahead_d, 0.0, LAUNCH_SHARE * vmax, up, down))
                .max(green_s + queued * DISCHARGE_HEADWAY_S)
                + crate::following::AUTOMATED_STARTUP_S;
        if its_launch <= 0.0 {
            return f64::INFINITY;
        }
        (l.gap_m - crate::following::MIN_GAP_M).max(0.0) / its_launch
    }
}
