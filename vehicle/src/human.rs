//! The human driver of the paper's experiment: told to hold 5 mph, given a
//! spoken warning 5 s before each change (like a yellow), stops at red.
//!
//! Speed keeping is a noisy target: the driver aims at a cruise speed plus
//! an Ornstein–Uhlenbeck wobble (standard deviation σ, correlation time τ)
//! and closes the gap with the same speed loop as the automated cars. The
//! cruise speed, σ, τ and the braking are fitted to the paper's three real
//! human drives by [`crate::drives::fit_human`] (see its documentation for
//! the cleaning rule and the fit); a test checks [`FITTED`] against the fit.
//! The reaction time cannot be fitted from those files (they carry no light
//! timestamps), so it is a common literature value for an expected signal
//! change (about 1 s).

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rsu::LightState;

use crate::dynamics::SPEED_GAIN_PER_S;
use crate::params::Limits;
use crate::perception::{stop_line_guard, Advisory, Command, Perception};
use crate::signal::Signal;

/// A human driver's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanParams {
    /// Mean speed while cruising, m/s.
    pub cruise_mps: f64,
    /// Standard deviation of the speed-keeping wobble, m/s.
    pub wobble_sd_mps: f64,
    /// Its correlation time, s.
    pub wobble_tau_s: f64,
    /// From the lamp turning green to the foot on the pedal, s.
    pub reaction_s: f64,
    /// Typical braking for a stop at the line, m/s².
    pub brake_mps2: f64,
    /// Typical acceleration away from the line, m/s².
    pub accel_mps2: f64,
    /// The spoken warning before a change, s.
    pub warning_s: f64,
}

/// Fitted to the paper's three real human drives (rounded); see
/// [`crate::drives::fit_human`] and its test.
pub const FITTED: HumanParams = HumanParams {
    cruise_mps: 2.64,
    wobble_sd_mps: 0.34,
    wobble_tau_s: 6.6,
    reaction_s: 1.0,
    brake_mps2: 1.28,
    accel_mps2: 1.94,
    warning_s: 5.0,
};

impl crate::following::Idm {
    /// A human with its fitted accelerations and reaction time (here, with
    /// the human, so car following need not know the human driver).
    #[must_use]
    pub fn human(h: &HumanParams) -> Self {
        Self {
            accel_mps2: h.accel_mps2,
            brake_mps2: h.brake_mps2,
            time_gap_s: crate::following::TIME_GAP_S,
            min_gap_m: crate::following::MIN_GAP_M,
            startup_s: h.reaction_s,
        }
    }
}

/// A human at the wheel, with its own random stream.
#[derive(Debug, Clone, PartialEq)]
pub struct Human {
    pub params: HumanParams,
    rng: Xoshiro256PlusPlus,
    wobble: f64,
    last_lamp: Option<LightState>,
    green_since_s: f64,
    /// Decision taken at the warning for the current green: stop or go.
    stop_at_warning: Option<bool>,
    /// (step, its decay factor, its noise factor), cached per step length.
    decay: (f64, f64, f64),
    /// Its speed never exceeds this, m/s.
    cap_mps: f64,
}

impl Human {
    #[must_use]
    pub fn new(params: HumanParams, seed: u64) -> Self {
        Self {
            params,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            wobble: 0.0,
            last_lamp: None,
            green_since_s: 0.0,
            stop_at_warning: None,
            decay: (f64::NAN, 0.0, 0.0),
            cap_mps: f64::INFINITY,
        }
    }

    /// The same driver, its speed (cruise and wobble) clipped to `cap_mps`.
    #[must_use]
    pub fn capped(mut self, cap_mps: f64) -> Self {
        self.cap_mps = cap_mps;
        self
    }

    /// One step of the wobble: an exact Ornstein–Uhlenbeck update, so the
    /// statistics do not depend on the step length.
    fn wobble(&mut self, dt_s: f64) -> f64 {
        let p = self.params;
        if self.decay.0.to_bits() != dt_s.to_bits() {
            let decay = (-dt_s / p.wobble_tau_s).exp();
            self.decay = (dt_s, decay, (1.0 - decay * decay).sqrt());
        }
        let (_, decay, spread) = self.decay;
        let n: f64 = StandardNormal.sample(&mut self.rng);
        self.wobble = self.wobble * decay + p.wobble_sd_mps * spread * n;
        self.wobble
    }

    pub fn command(&mut self, p: &Perception, dt_s: f64, lim: &Limits) -> Command {
        let hp = self.params;
        let target = (hp.cruise_mps + self.wobble(dt_s)).clamp(0.0, self.cap_mps);
        let mut a = (SPEED_GAIN_PER_S * (target - p.v_mps)).clamp(-hp.brake_mps2, hp.accel_mps2);
        let lamp = p.lamp;
        if self.last_lamp != Some(lamp.state) {
            self.last_lamp = Some(lamp.state);
            self.stop_at_warning = None;
            self.green_since_s = p.t_s;
        }
        let mut seen = lamp;
        if lamp.state == LightState::Green {
            if let (Some(left), Some(stop)) = (lamp.time_left_s, p.stop) {
                if left <= hp.warning_s {
                    // Like a yellow: go if the line can be reached before
                    // the change at the present speed, else stop.
                    let go = stop.distance_m <= p.v_mps * left;
                    let stop_now = *self.stop_at_warning.get_or_insert(!go);
                    if stop_now {
                        seen = Signal {
                            state: LightState::Red,
                            ..lamp
                        };
                    }
                }
            }
            if p.v_mps < 0.1 && p.t_s - self.green_since_s < hp.reaction_s {
                a = a.min(0.0);
            }
        }
        let mut advisory = Advisory::Cruise;
        if let Some(brake) = stop_line_guard(p, &seen, hp.brake_mps2, false, lim) {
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
