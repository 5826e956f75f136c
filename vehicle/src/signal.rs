//! What a car knows of its approach's light: the SPaT timing for its signal
//! group, how old it is, and the green windows that follow from it.

use rsu::{GroupTiming, LightState};

/// One approach's light as a car sees it, times in seconds from "now".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Signal {
    pub state: LightState,
    /// Time until the state changes; `None` when it holds (manual mode).
    pub time_left_s: Option<f64>,
    /// Length of the next state's run.
    pub next_duration_s: Option<f64>,
    /// The cycle; `None` in manual mode.
    pub cycle_s: Option<f64>,
}

/// A green window, seconds from now (the light is green on `[open, close)`),
/// and how many a planner looks at: the RSU's queue's own.
pub use rsu::queue::{Green, MAX_GREENS};

impl Signal {
    #[must_use]
    pub fn from_timing(g: &GroupTiming) -> Self {
        Self {
            state: g.state,
            time_left_s: g.time_left.map(|d| d.as_secs_f64()),
            next_duration_s: g.next_duration.map(|d| d.as_secs_f64()),
            cycle_s: None,
        }
    }

    #[must_use]
    pub fn with_cycle(mut self, cycle_s: Option<f64>) -> Self {
        self.cycle_s = cycle_s;
        self
    }

    /// The same fixed-time light `age_s` later: counts down, and rolls over
    /// into the next state (green and red alternate per group) as often as
    /// the age requires. Held or untimed lights stay as they are.
    #[must_use]
    pub fn aged(&self, age_s: f64) -> Self {
        let (Some(mut left), Some(mut next), Some(cycle)) =
            (self.time_left_s, self.next_duration_s, self.cycle_s)
        else {
            return *self;
        };
        let mut state = self.state;
        let mut age = age_s.max(0.0);
        if !matches!(state, LightState::Green | LightState::Red) || cycle <= 0.0 {
            return *self;
        }
        // Skip whole cycles first so a very old message costs nothing more
        // (the division only when it is more than a cycle old).
        if age >= cycle {
            age %= cycle;
        }
        while age >= left {
            age -= left;
            state = if state == LightState::Green {
                LightState::Red
            } else {
                LightState::Green
            };
            let run = next;
            next = cycle - run;
            left = run;
        }
        Self {
            state,
            time_left_s: Some(left - age),
            next_duration_s: Some(next),
            cycle_s: Some(cycle),
        }
    }

    /// The greens from now on, earliest first, into `out`; returns how
    /// many. A held green is one endless green, a held red none.
    pub fn greens_ahead(&self, out: &mut [Green; MAX_GREENS]) -> usize {
        rsu::queue::greens(
            self.state,
            self.time_left_s,
            self.next_duration_s,
            self.cycle_s,
            out,
        )
    }
}

/// A red that holds: what a car assumes of a light it cannot trust.
pub const HELD_RED: Signal = Signal {
    state: LightState::Red,
    time_left_s: None,
    next_duration_s: None,
    cycle_s: None,
};

/// A green that holds.
pub const HELD_GREEN: Signal = Signal {
    state: LightState::Green,
    time_left_s: None,
    next_duration_s: None,
    cycle_s: None,
};

/// How a car reads its light at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum LightMode {
    /// No light message yet.
    Unheard,
    /// The last message is no older than the timeout.
    Fresh,
    /// Older, but within [`PREDICT_FOR_S`] and with no plan change
    /// pending: the last message aged forward, kept within what it
    /// announced and with a margin that grows with its age
    /// ([`Signal::conservative`]); the car keeps the power to stop at the
    /// line.
    Predicted,
    /// Lost for longer than [`PREDICT_FOR_S`], or lost with an edit
    /// pending in the last message: stop at the line until a fresh message.
    Fallback,
}

impl LightMode {
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Unheard => "none",
            Self::Fresh => "fresh",
            Self::Predicted => "predicted",
            Self::Fallback => "fallback",
        }
    }
}

impl std::fmt::Display for LightMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How long a lost light is still predicted from its last message, s.
/// A fixed-time plan repeats, and an edit takes effect only at a phase
/// boundary and shows in every message after it is made: the longer the
/// silence, the likelier an edit the car has not heard of. After this the
/// car stops at the line.
pub const PREDICT_FOR_S: f64 = 3.0;

/// Margin of a prediction, s: taken off each end of a predicted green
/// (clock offset between machines, the stamp's rounding) ...
pub const MARGIN_BASE_S: f64 = 0.25;
/// ... plus this much per second of the message's age.
pub const MARGIN_PER_S: f64 = 0.1;

/// The margin for a message `age_s` old, s.
#[must_use]
pub fn margin_s(age_s: f64) -> f64 {
    MARGIN_BASE_S + MARGIN_PER_S * age_s.max(0.0)
}

impl Signal {
    /// What may be relied on in a prediction, with `margin_s` taken off
    /// each end of a green. `firm_green`: the green now is the one the
    /// message itself was in (its end is fixed: edits wait for the phase
    /// boundary), so the car may cross in it. Any other green is a guess
    /// about a phase the message only announced, which an edit made since
    /// could have changed: shown as a red that ends when that green would
    /// begin, so a planner can aim for it but the stop-line rule keeps the
    /// car able to stop. Nothing after the next green is known.
    #[must_use]
    pub fn conservative(&self, margin_s: f64, firm_green: bool) -> Self {
        let m = margin_s.max(0.0);
        match (self.state, self.time_left_s, self.next_duration_s) {
            (LightState::Green, None, _) | (LightState::Yellow | LightState::Dark, _, _) => *self,
            (LightState::Green, Some(left), next) if firm_green && left > m => Self {
                state: LightState::Green,
                time_left_s: Some(left - m),
                next_duration_s: next.map(|n| n + 2.0 * m),
                cycle_s: None,
            },
            (LightState::Green, Some(left), _) if !firm_green && left > 2.0 * m => Self {
                state: LightState::Red,
                time_left_s: Some(m),
                next_duration_s: Some(left - 2.0 * m),
                cycle_s: None,
            },
            (LightState::Red, Some(left), Some(green)) if green > 2.0 * m => Self {
                state: LightState::Red,
                time_left_s: Some(left + m),
                next_duration_s: Some(green - 2.0 * m),
                cycle_s: None,
            },
            _ => HELD_RED,
        }
    }
}

/// A car's light at one step, as [`LightInput::view`] reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightView {
    pub mode: LightMode,
    /// The light to act on: fresh, or the conservative prediction; `None`
    /// in fallback (treat as red).
    pub signal: Option<Signal>,
    /// The last message aged forward, however old.
    pub predicted: Signal,
    /// The message's age, s.
    pub age_s: f64,
}

/// The last light message a car received, and when it was sent (its
/// stamp on the car's clock, seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightInput {
    pub signal: Signal,
    pub received_at_s: f64,
    /// The message said an edit waits for the next boundary.
    pub plan_pending: bool,
}

impl LightInput {
    // ANCHOR: view
    /// The light now: fresh within `timeout_s`, then predicted within
    /// [`PREDICT_FOR_S`] (unless an edit was pending), then fallback.
    #[must_use]
    pub fn view(&self, now_s: f64, timeout_s: f64) -> LightView {
        let age = now_s - self.received_at_s;
        let predicted = self.signal.aged(age);
        let (mode, signal) = if age <= timeout_s {
            (LightMode::Fresh, Some(predicted))
        } else if age <= PREDICT_FOR_S && !self.plan_pending {
            // Still the green the message was in: its end is fixed.
            let firm = self.signal.state == LightState::Green
                && self.signal.time_left_s.is_none_or(|l| age < l);
            (
                LightMode::Predicted,
                Some(predicted.conservative(margin_s(age), firm)),
            )
        } else {
            (LightMode::Fallback, None)
        };
        LightView {
            mode,
            signal,
            predicted,
            age_s: age,
        }
    }
    // ANCHOR_END: view
}

#[cfg(test)]
mod tests {
    use super::*;

    fn green(left: f64, red: f64, cycle: f64) -> Signal {
        Signal {
            state: LightState::Green,
            time_left_s: Some(left),
            next_duration_s: Some(red),
            cycle_s: Some(cycle),
        }
    }

    #[test]
    fn windows_of_a_green_light() {
        let mut w = [Green {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_GREENS];
        assert_eq!(green(5.0, 40.0, 50.0).greens_ahead(&mut w), MAX_GREENS);
        assert_eq!(
            w[0],
            Green {
                open_s: 0.0,
                close_s: 5.0
            }
        );
        assert_eq!(
            w[1],
            Green {
                open_s: 45.0,
                close_s: 55.0
            }
        );
        assert_eq!(
            w[2],
            Green {
                open_s: 95.0,
                close_s: 105.0
            }
        );
    }

    #[test]
    fn ageing_rolls_over_states() {
        let s = green(5.0, 40.0, 50.0).aged(7.0);
        assert_eq!(s.state, LightState::Red);
        assert!((s.time_left_s.unwrap() - 38.0).abs() < 1e-9);
        assert!((s.next_duration_s.unwrap() - 10.0).abs() < 1e-9);
        let s = green(5.0, 40.0, 50.0).aged(50.0 * 7.0 + 46.0);
        assert_eq!(s.state, LightState::Green);
        assert!((s.time_left_s.unwrap() - 9.0).abs() < 1e-9);
    }

    #[test]
    fn a_light_is_fresh_then_predicted_with_a_margin_then_fallback() {
        let input = LightInput {
            signal: green(5.0, 40.0, 50.0),
            received_at_s: 10.0,
            plan_pending: false,
        };
        let v = input.view(10.2, 0.3);
        assert_eq!(v.mode, LightMode::Fresh);
        assert!((v.signal.unwrap().time_left_s.unwrap() - 4.8).abs() < 1e-9);
        // 1 s old: the same green, its end brought forward by the margin,
        // nothing promised after it.
        let v = input.view(11.0, 0.3);
        assert_eq!(v.mode, LightMode::Predicted);
        let s = v.signal.unwrap();
        assert_eq!(s.state, LightState::Green);
        assert!((s.time_left_s.unwrap() - (4.0 - margin_s(1.0))).abs() < 1e-9);
        assert_eq!(s.cycle_s, None);
        // A message from the end of a green: the red it announced, then a
        // green it only predicts, which is not firm.
        let long = LightInput {
            signal: green(0.5, 1.0, 20.0),
            received_at_s: 0.0,
            plan_pending: false,
        };
        let v = long.view(1.0, 0.3);
        assert_eq!(v.predicted.state, LightState::Red);
        let s = v.signal.unwrap();
        assert_eq!(s.state, LightState::Red);
        assert!((s.time_left_s.unwrap() - (0.5 + margin_s(1.0))).abs() < 1e-9);
        let v = long.view(2.0, 0.3);
        assert_eq!(v.predicted.state, LightState::Green);
        assert_eq!(
            v.signal.unwrap().state,
            LightState::Red,
            "a predicted green is not a green"
        );
        // Past the bound, or lost with an edit pending: fallback.
        assert_eq!(
            input.view(10.0 + PREDICT_FOR_S + 0.1, 0.3).mode,
            LightMode::Fallback
        );
        assert_eq!(input.view(10.0 + PREDICT_FOR_S + 0.1, 0.3).signal, None);
        let pending = LightInput {
            plan_pending: true,
            ..input
        };
        assert_eq!(pending.view(10.5, 0.3).mode, LightMode::Fallback);
        assert_eq!(pending.view(10.1, 0.3).mode, LightMode::Fresh);
        assert_eq!(input.view(16.0, 0.3).predicted.state, LightState::Red);
    }

    #[test]
    fn a_conservative_red_announces_one_window() {
        let red = Signal {
            state: LightState::Red,
            time_left_s: Some(3.0),
            next_duration_s: Some(10.0),
            cycle_s: Some(20.0),
        };
        let c = red.conservative(0.5, false);
        let mut w = [Green {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_GREENS];
        assert_eq!(c.greens_ahead(&mut w), 1);
        assert_eq!(
            w[0],
            Green {
                open_s: 3.5,
                close_s: 12.5
            }
        );
    }
}
