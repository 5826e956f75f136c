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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopAhead {
    /// Distance along the lane to the stop point, m.
    pub distance_m: f64,
    /// Length of the crossing zone after it, m.
    pub zone_m: f64,
}

/// Everything a driver may use at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perception {
    pub t_s: f64,
    pub v_mps: f64,
    pub stop: Option<StopAhead>,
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
        f.write_str(match self {
            Self::Cruise => "cruise",
            Self::Glide => "glide",
            Self::Stop => "stop",
            Self::Lost => "lost",
        })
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

/// The stop-line rule every automated driver shares: if the car would reach
/// the stop point while the light is not green, brake to stop at it. With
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
    if d - STOP_MARGIN_M <= 0.1 && v < 0.5 {
        // At the line: stay unless it is green.
        return (sig.state != LightState::Green).then_some(-lim.max_brake_mps2);
    }
    // A moving car keeps its speed; a standing one pulls away gently.
    let arrive_s = if v < MOVING {
        (2.0 * d / lim.comfort_accel_mps2).sqrt()
    } else {
        d / v
    };
    let red_at_arrival = match (sig.state, sig.time_left_s) {
        (LightState::Green, None) => false,
        (LightState::Green, Some(left)) => {
            if arrive_s < left {
                false
            } else {
                // Arrives after this green: the next red follows.
                let red = sig.next_duration_s.unwrap_or(f64::INFINITY);
                !wait_for_green || arrive_s < left + red + 0.5
            }
        }
        _ => !wait_for_green || time_to_green(sig).is_none_or(|g| arrive_s < g + 0.5),
    };
    if !red_at_arrival {
        return None;
    }
    let need = braking_needed(v, d);
    if need > lim.max_brake_mps2 {
        None
    } else if need >= BRAKE_ONSET * brake_mps2 || d < 3.0 {
        Some(stopping(v, d, lim))
    } else {
        None
    }
}
