//! The paper's adaptive rule, as published and as its code behaves.
//!
//! At each light state change the car checks whether it can cross the
//! intersection at its current velocity before the state changes again. If
//! so (or, in the paper's code, if it has lost the RSU; here it stops at
//! the line as for a red) it keeps its target velocity. If not, it
//! drives the average velocity `v = Δx / Δt` that brings it to the stop
//! point as the light turns green: Δx the distance along the waypoints, Δt
//! the time until green plus the code's 1.5 s tolerance. The code's crossing
//! zone is 8.3 m; the rule only ever lowers the speed and has no minimum.
//!
//! One reading we had to make: a car standing at the line checks at its
//! target velocity (at zero velocity it could never cross, and the real
//! cars did leave on green).

use rsu::LightState;

use crate::params::Limits;
use crate::perception::{hold_and_guard, lost_light, Advisory, Command, Perception};
use crate::signal::{LightMode, Signal};

/// Added to Δt by the paper's code, seconds.
pub const TOLERANCE_S: f64 = 1.5;
/// The paper's crossing zone, metres.
pub const ZONE_M: f64 = 8.3;

/// A speed rule as [`PaperRule::speed`]: (Δx m, v m/s, target m/s, light)
/// to the speed to drive.
pub type SpeedRule<'a> = &'a dyn Fn(f64, f64, f64, &Signal) -> f64;

/// The paper's rule with its state: the last light state it acted on, and
/// the speed it set then.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperRule {
    pub target_mps: f64,
    last_state: Option<LightState>,
    set_mps: f64,
}

impl PaperRule {
    #[must_use]
    pub fn new(target_mps: f64) -> Self {
        Self {
            target_mps,
            last_state: None,
            set_mps: target_mps,
        }
    }

    // ANCHOR: evaluate
    /// The rule itself: the speed to drive `dx_m` before the stop point at
    /// `v_mps`, with the target `target_mps`, when the light has just
    /// become `sig`.
    #[must_use]
    pub fn speed(dx_m: f64, v_mps: f64, target_mps: f64, sig: &Signal) -> f64 {
        let avg = |dt: f64| (dx_m / (dt + TOLERANCE_S)).min(target_mps);
        match (sig.state, sig.time_left_s) {
            (LightState::Green, Some(left)) => {
                if (dx_m + ZONE_M) / v_mps <= left {
                    target_mps
                } else {
                    avg(left + sig.next_duration_s.unwrap_or(0.0))
                }
            }
            (_, Some(left)) => avg(left),
            (_, None) => target_mps,
        }
    }
    // ANCHOR_END: evaluate

    /// The speed the rule sets at a state change, with `rule` for
    /// [`speed`](Self::speed): no stop ahead, the target; a car standing at
    /// the line asks at its target speed.
    #[must_use]
    fn evaluate(&self, p: &Perception, sig: &Signal, rule: SpeedRule) -> f64 {
        let Some(stop) = p.stop else {
            return self.target_mps;
        };
        let v = if p.v_mps < 0.1 {
            self.target_mps
        } else {
            p.v_mps
        };
        rule(stop.distance_m, v, self.target_mps, sig)
    }

    pub fn command(&mut self, p: &Perception, lim: &Limits) -> Command {
        self.command_with(p, lim, &Self::speed)
    }

    /// [`command`](Self::command) with another rule for the speed set at a
    /// state change (a student's, in the lessons): everything around it,
    /// when it is asked and the stop-line rule, stays the paper's.
    pub fn command_with(&mut self, p: &Perception, lim: &Limits, rule: SpeedRule) -> Command {
        let Some(sig) = p.signal else {
            // The paper's code keeps its speed when it loses the RSU; ours
            // stops at the line as for a red until the light is heard.
            self.last_state = None;
            self.set_mps = self.target_mps;
            return lost_light(p, self.target_mps, lim);
        };
        // A prediction's own change of state (its margin, its red for a
        // green it cannot promise) is not one the rule should answer: it
        // answers a change it hears of (fresh, or news of a phase change
        // however late), and the stop-line rule keeps it safe meanwhile.
        let heard = p.light_mode == LightMode::Fresh || p.updated;
        if heard && self.last_state != Some(sig.state) {
            self.last_state = Some(sig.state);
            self.set_mps = self.evaluate(p, &sig, rule);
        }
        let advisory = if self.set_mps < self.target_mps {
            Advisory::Glide
        } else {
            Advisory::Cruise
        };
        // The paper's car is the non-adaptive stack with the rule on top: it
        // still stops at a red it would reach.
        hold_and_guard(p, &sig, self.set_mps, advisory, true, lim)
    }
}
