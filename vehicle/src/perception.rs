//! What every driver sees and answers, and the rule they share: a
//! [`Perception`] in, a [`Command`] out (with its [`Advisory`]), and
//! [`stop_line_guard`], the stop-line rule of the automated drivers. The
//! driver modules ([`crate::human`], [`crate::paper`], [`crate::glide`])
//! and [`crate::driver`], which picks among them, all build on this.

use std::fmt;

use rsu::LightState;

use crate::dynamics::{braking_needed, speed_keeping, stopping, STOP_MARGIN_M};
use crate::params::Limits;
use crate::signal::{LightMode, Signal, HELD_RED};

/// The next stop point ahead on the car's lane.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StopAhead {
    /// Distance along the lane to the stop point, m.
    pub distance_m: f64,
    /// Length of the crossing zone after it, m.
    pub zone_m: f64,
}

/// Everything a driver may use at one step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Perception {
    pub t_s: f64,
    pub v_mps: f64,
    pub stop: Option<StopAhead>,
    /// The car is inside a crossing zone (its front past a stop point, its
    /// rear not yet out): it must clear it, whatever it plans next.
    pub clearing: bool,
    /// How uncertain the car's own position along its lane is (1σ), m; 0
    /// when it knows (odometry on a known track). The stop-line rule stops
    /// before the nearest place the line could be.
    pub position_sd_m: f64,
    /// The radio light for the next stop's group to act on: fresh, aged to
    /// now; or, in [`LightMode::Predicted`], the last message's prediction
    /// kept to what it promised ([`Signal::conservative`]); `None` when the
    /// car must fall back (treat it as red) or never heard it.
    pub signal: Option<Signal>,
    /// How `signal` was read: fresh, predicted, fallback or unheard.
    pub light_mode: LightMode,
    /// The last message's prediction, however old; `None` if none came.
    pub predicted: Option<Signal>,
    /// How old the last light message is, s; `None` if none came.
    pub heard_age_s: Option<f64>,
    /// A light message with new content (a phase change or a plan edit,
    /// not just the countdown) arrived at this step.
    pub updated: bool,
    /// Length of the car's lane if it is a loop (the next stop after this
    /// one is a lap further on), m.
    pub lap_m: Option<f64>,
    /// The lamp at the stop line (what a human sees), with its timing (the
    /// experimenter's spoken warning before a change).
    pub lamp: Signal,
    /// The course's speed limit.
    pub speed_limit_mps: f64,
    /// The car ahead on the lane, if the car can see one (the simulator's
    /// cars do; a car's node has no view of other cars).
    pub leader: Option<crate::following::Leader>,
    /// How long until an approach of the same intersection that is red
    /// while the car's is green turns green (from the SPaT's other groups:
    /// four-way mode's crossing approach), s; `None`: none is. A car enters
    /// the zone only if it can be out of it by then.
    pub conflict_green_s: Option<f64>,
    /// How far the car still has to go on its route (its laps and the
    /// crossing after the last), m; `None`: no end (the car drives on).
    pub route_left_m: Option<f64>,
    /// When the RSU expects the car at its next stop line, and how fast
    /// (its slot in the approach's queue, [`rsu::queue`]); `None`: the RSU
    /// sent no queue, or has no slot for it.
    pub line_slot: Option<LineSlot>,
}

/// The RSU's slot for a car at its next stop line.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LineSlot {
    /// When, s on the light's clock (the same as [`Perception::t_s`]).
    pub at_s: f64,
    /// Cross no slower than this, m/s: another car has a slot right behind
    /// in the same green (0: none).
    pub min_speed_mps: f64,
    /// Cars ahead of it in the approach's queue (0: it leads), and behind.
    pub ahead: u32,
    pub behind: u32,
}

impl LineSlot {
    /// It shares its approach with another car: a slot to keep (alone, a
    /// car's own plan over its next greens does better).
    #[must_use]
    pub fn shared(&self) -> bool {
        self.ahead > 0 || self.behind > 0
    }
}

/// What a driver advises itself at a step (shown by the console).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Advisory {
    /// Hold the target speed.
    Cruise,
    /// Drive a lower (or higher) speed to arrive on green.
    Glide,
    /// Stop at the line: red, or no green reachable.
    Stop,
    /// The light is lost; fall back.
    Lost,
}

impl fmt::Display for Advisory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.token())
    }
}

impl Advisory {
    pub const ALL: [Self; 4] = [Self::Cruise, Self::Glide, Self::Stop, Self::Lost];

    /// The token on the wire (`VehicleStatus.advisory`), as [`fmt::Display`].
    #[must_use]
    pub fn token(self) -> &'static str {
        match self {
            Self::Cruise => "cruise",
            Self::Glide => "glide",
            Self::Stop => "stop",
            Self::Lost => "lost",
        }
    }

    /// What the driver tells its driver, in words (the console's cars
    /// table): whatever the driver kind, the same four.
    #[must_use]
    pub fn words(self) -> &'static str {
        match self {
            Self::Cruise => "cruise",
            Self::Glide => "slow to arrive on green",
            Self::Stop => "stop at red",
            Self::Lost => "no light",
        }
    }
}

impl std::str::FromStr for Advisory {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|a| a.token() == s)
            .ok_or_else(|| format!("{s:?} is not an advisory (cruise, glide, stop, lost)"))
    }
}

/// A driver's command for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    pub a_mps2: f64,
    pub target_mps: f64,
    pub advisory: Advisory,
}

/// Hold `target_mps`, and brake for a red the car would meet at the line
/// (the stop-line rule, [`stop_line_guard`]): how every automated driver
/// ends its step. `advisory` is what it says when it need not brake.
#[must_use]
pub fn hold_and_guard(
    p: &Perception,
    sig: &Signal,
    target_mps: f64,
    advisory: Advisory,
    wait_for_green: bool,
    lim: &Limits,
) -> Command {
    let a = speed_keeping(p.v_mps, target_mps, lim);
    match stop_line_guard(p, sig, lim.comfort_brake_mps2, wait_for_green, lim) {
        Some(brake) => Command {
            a_mps2: a.min(brake),
            target_mps,
            advisory: Advisory::Stop,
        },
        None => Command {
            a_mps2: a,
            target_mps,
            advisory,
        },
    }
}

/// How long until a crossing approach turns green, from what the SPaT says
/// of the car's own group (`mine`) and the other groups of its
/// intersection (`others`): while `mine` is green, the soonest green of an
/// approach that is red now (four-way mode's crossing approach; in
/// crosswalk mode every group is green together and none counts), s.
#[must_use]
pub fn conflict_green_s(
    mine: Option<&Signal>,
    others: impl IntoIterator<Item = Option<Signal>>,
) -> Option<f64> {
    if mine?.state != LightState::Green {
        return None;
    }
    others
        .into_iter()
        .flatten()
        .filter(|o| o.state != LightState::Green)
        .map(|o| o.time_left_s.unwrap_or(0.0))
        .reduce(f64::min)
}

/// Slowest a car drives inside a crossing zone, m/s: it clears the zone
/// (a crawl there, which the paper's rule can plan, would still be in it
/// when the conflicting approach gets its green after the clearance).
pub const CLEARING_MPS: f64 = 1.5;

/// Whether a car whose front is `at_m` along `lane` is in a crossing zone.
#[must_use]
pub fn clearing(lane: &waypoints::LaneRoute, at_m: f64, length_m: f64) -> bool {
    lane.zone_at(at_m).is_some() || lane.zone_at(at_m - length_m).is_some()
}

/// No light to trust: hold `target_mps` and stop at the line as for a
/// red (the fallback every automated driver shares).
#[must_use]
pub fn lost_light(p: &Perception, target_mps: f64, lim: &Limits) -> Command {
    let mut c = hold_and_guard(p, &HELD_RED, target_mps, Advisory::Lost, false, lim);
    c.advisory = Advisory::Lost;
    c
}

/// Time until the light is green for `sig` (0 when green now).
fn time_to_green(sig: &Signal) -> Option<f64> {
    match sig.state {
        LightState::Green => Some(0.0),
        LightState::Red => sig.time_left_s,
        LightState::Yellow | LightState::Dark => None,
    }
}

/// Braking below which a stopping driver just keeps rolling: braking
/// starts once the constant deceleration needed reaches this share of the
/// driver's braking, so every stop is one steady deceleration.
const BRAKE_ONSET: f64 = 0.9;

/// Below this speed a car's arrival is judged from rest, m/s.
const MOVING: f64 = 0.5;

/// ... except before a green, where only a car slower than this is judged
/// from rest (a crawling car arrives at its crawl), m/s.
const CRAWL_MPS: f64 = 0.1;

/// A moving car goes on into a green only if it reaches the line this long
/// before the green ends, s; otherwise it stops while it still can. Without
/// it a car whose arrival and the green's end fall in the same 50 ms step
/// enters on red (a yellow's job, which this light does not have).
const ARRIVE_SPARE_S: f64 = 0.5;

/// A standing car pulls away into a green only with this much of it to
/// spare beyond its estimated arrival, s: the estimate (constant comfort
/// acceleration) ignores the jerk limit and the speed loop's lag, and a
/// standing car loses nothing by waiting for the next green.
const START_SPARE_S: f64 = 1.0;

/// Whether a car `d` m from the line at `v` (from rest: `from_rest_s`)
/// reaches it before the green that is to come, or none is coming. A car
/// crawling towards it (a platoon's car keeping its slot) arrives at its
/// crawl; only one standing could pull away sooner. Slow as it is, it can
/// stop within centimetres whenever it speeds up.
fn before_green(sig: &Signal, from_rest_s: f64, d: f64, v: f64) -> bool {
    let arrive_s = if v < CRAWL_MPS { from_rest_s } else { d / v };
    time_to_green(sig).is_none_or(|g| arrive_s < g + 0.5)
}

/// The stop-line rule every automated driver shares: if the car would reach
/// the stop point while the light is not green, or could not be out of the
/// crossing zone before the green ends (the conflicting approach's green
/// follows the clearance), brake to stop at it. With
/// `wait_for_green`, a car that would arrive after the light turns green
/// anyway rolls on (adaptive drivers); without it, any red stops it
/// (non-adaptive). `None`: no need to brake. Past the point of no return
/// (more than the hardest braking), it goes on: a violation the metrics
/// count. On a predicted light ([`LightMode::Predicted`]) a red is always
/// a red: the car may aim for the next green but keeps the power to stop
/// until a fresh message confirms it.
#[must_use]
pub fn stop_line_guard(
    p: &Perception,
    sig: &Signal,
    brake_mps2: f64,
    wait_for_green: bool,
    lim: &Limits,
) -> Option<f64> {
    let stop = p.stop?;
    let wait_for_green = wait_for_green && p.light_mode != LightMode::Predicted;
    let d = stop.distance_m;
    let v = p.v_mps;
    if d > 60.0 {
        return None;
    }
    // Where the line could be: nearest and farthest, two sigma out.
    let u = 2.0 * p.position_sd_m.max(0.0);
    let (near, far) = ((d - u).max(0.0), d + u);
    // Into a green only with the time to be out of the zone before a
    // conflicting approach's green starts (when the SPaT tells one).
    let clear_m = stop.zone_m + lim.length_m;
    let conflict_s = p.conflict_green_s.unwrap_or(f64::INFINITY);
    if near - STOP_MARGIN_M <= 0.1 && v < 0.5 {
        let go = may_pull_away(sig, d, clear_m, conflict_s, lim);
        return (!go).then_some(-lim.max_brake_mps2);
    }
    if !red_at_arrival(sig, (d, v), (clear_m, conflict_s), wait_for_green, lim) {
        return None;
    }
    // Committed only if it could not stop before the line itself (not its
    // stopping point, half a metre short) even were the line as far as it
    // could be; otherwise it stops before the nearest place.
    if v * v / (2.0 * far.max(1e-3)) > lim.max_brake_mps2 {
        None
    } else if braking_needed(v, near) >= BRAKE_ONSET * brake_mps2 || near < 3.0 {
        Some(stopping(v, near, lim).max(-lim.max_brake_mps2))
    } else {
        None
    }
}

/// A car standing at its line (`d` m before it) may pull away: the light
/// is green with time to spare for the pull-away across the line, and out
/// of the zone (`clear_m`) before a conflicting green (in `conflict_s`).
fn may_pull_away(sig: &Signal, d: f64, clear_m: f64, conflict_s: f64, lim: &Limits) -> bool {
    let across_s = (2.0 * (d.max(STOP_MARGIN_M) + clear_m) / lim.comfort_accel_mps2).sqrt();
    match (sig.state, sig.time_left_s) {
        (LightState::Green, None) => true,
        (LightState::Green, Some(left)) => {
            let line_s = (2.0 * d.max(STOP_MARGIN_M) / lim.comfort_accel_mps2).sqrt();
            line_s + START_SPARE_S < left && across_s + START_SPARE_S < conflict_s
        }
        _ => false,
    }
}

/// Whether a car `d` m before its line at `v` would find it red on
/// arrival: a moving car keeps its speed, a standing one pulls away
/// gently, and then it crosses the zone (`clear_m`), no slower than the
/// clearing speed, before a conflicting green (in `conflict_s`). A car
/// told to wait for green (`wait_for_green`) is not stopped for a red it
/// will reach only once it has turned green again.
fn red_at_arrival(
    sig: &Signal,
    (d, v): (f64, f64),
    (clear_m, conflict_s): (f64, f64),
    wait_for_green: bool,
    lim: &Limits,
) -> bool {
    let arrive_s = if v < MOVING {
        (2.0 * d / lim.comfort_accel_mps2).sqrt()
    } else {
        d / v
    };
    let out_s = if v < MOVING {
        (2.0 * (d + clear_m) / lim.comfort_accel_mps2).sqrt()
    } else {
        arrive_s + clear_m / v.max(CLEARING_MPS)
    };
    match (sig.state, sig.time_left_s) {
        (LightState::Green, None) => false,
        (LightState::Green, Some(left)) => {
            let spare = if v < MOVING {
                START_SPARE_S
            } else {
                ARRIVE_SPARE_S
            };
            if arrive_s + spare < left && out_s + spare < conflict_s {
                false
            } else {
                // Arrives after this green: the next red follows.
                let red = sig.next_duration_s.unwrap_or(f64::INFINITY);
                !wait_for_green || arrive_s < left + red + 0.5
            }
        }
        _ => !wait_for_green || before_green(sig, arrive_s, d, v),
    }
}
