//! Car following: the Intelligent Driver Model (IDM) of Treiber, Hennecke
//! and Helbing, "Congested traffic states in empirical observations and
//! microscopic simulations", Phys. Rev. E 62, 1805 (2000), with the
//! parameters of Treiber and Kesting, *Traffic Flow Dynamics* (Springer
//! 2013), table 11.2 (city traffic: time gap 1.0 s, minimum gap 2 m), and
//! each driver's own accelerations.
//!
//! Every driver keeps its own free-road behaviour (the human its fitted
//! cruise, wobble and accelerations; the automated cars their speed loop
//! and their light rule). What the IDM adds is the interaction with the
//! car ahead: the free term `1 − (v/v₀)^δ` is the driver's own, so the
//! world applies `min(driver, a·(1 − (s*/s)²))`, with the desired gap
//! `s* = s₀ + v·T + v·Δv / (2·√(a·b))`. Far behind its leader a car drives
//! as it would alone; at the desired gap it holds its leader's speed; closer
//! it brakes, harder than `b` only when it must.
//!
//! A car standing in a queue pulls away a start-up delay after the car
//! ahead of it moved (the human its fitted reaction time), so a queue
//! discharges one car after another, as at a real light.

use crate::params::Limits;

/// The car ahead on the same lane, as the car behind it sees it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Leader {
    /// Bumper to bumper: from this car's front to the leader's rear, m.
    pub gap_m: f64,
    pub v_mps: f64,
    /// The leader is standing.
    pub standing: bool,
}

/// One car's IDM parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Idm {
    /// Maximum acceleration `a`, m/s² (the driver's own).
    pub accel_mps2: f64,
    /// Comfortable deceleration `b`, m/s² (the driver's own).
    pub brake_mps2: f64,
    /// Desired time gap `T`, s.
    pub time_gap_s: f64,
    /// Minimum gap at standstill `s₀`, m.
    pub min_gap_m: f64,
    /// Start-up delay: from the car ahead moving to this one moving, s.
    pub startup_s: f64,
}

/// Desired time gap, s (Treiber and Kesting 2013, table 11.2, city).
pub const TIME_GAP_S: f64 = 1.0;

/// Minimum gap at standstill, m (Treiber and Kesting 2013, table 11.2).
pub const MIN_GAP_M: f64 = 2.0;

/// Start-up delay of an automated car, s: its control period and the
/// drive train's response, far shorter than a human's reaction.
pub const AUTOMATED_STARTUP_S: f64 = 0.3;

/// A car standing this close behind a leader is in its queue, m.
pub const QUEUE_GAP_M: f64 = MIN_GAP_M + 2.0;

impl Idm {
    /// An automated car: its comfort accelerations.
    #[must_use]
    pub fn automated(lim: &Limits) -> Self {
        Self {
            accel_mps2: lim.comfort_accel_mps2,
            brake_mps2: lim.comfort_brake_mps2,
            time_gap_s: TIME_GAP_S,
            min_gap_m: MIN_GAP_M,
            startup_s: AUTOMATED_STARTUP_S,
        }
    }

    // ANCHOR: idm
    /// The desired gap `s*` at speed `v` closing on the leader at `dv`
    /// (own speed minus the leader's), m.
    #[must_use]
    pub fn desired_gap_m(&self, v: f64, dv: f64) -> f64 {
        let brake_term = v * dv / (2.0 * (self.accel_mps2 * self.brake_mps2).sqrt());
        self.min_gap_m + (v * self.time_gap_s + brake_term).max(0.0)
    }

    /// The whole IDM acceleration with desired speed `v0` (δ = 4).
    #[must_use]
    pub fn accel(&self, v: f64, v0: f64, leader: Option<&Leader>) -> f64 {
        let free = if v0 > 0.0 {
            1.0 - (v / v0).powi(4)
        } else {
            -1.0
        };
        self.accel_mps2 * (free - self.interaction(v, leader))
    }

    /// `(s*/s)²`: how much the leader holds this car back (0 without one).
    fn interaction(&self, v: f64, leader: Option<&Leader>) -> f64 {
        leader.map_or(0.0, |l| {
            let s = l.gap_m.max(0.01);
            let r = self.desired_gap_m(v, v - l.v_mps) / s;
            r * r
        })
    }

    /// The most this car may accelerate with `leader` ahead (its free term
    /// is its driver's): `a·(1 − (s*/s)²)`, no harder than `max_brake`.
    #[must_use]
    pub fn following(&self, v: f64, leader: &Leader, max_brake_mps2: f64) -> f64 {
        (self.accel_mps2 * (1.0 - self.interaction(v, Some(leader)))).max(-max_brake_mps2)
    }
    // ANCHOR_END: idm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_road_and_equilibrium() {
        let idm = Idm::automated(&Limits::default());
        // Alone, at its desired speed: no acceleration.
        assert!(idm.accel(3.0, 3.0, None).abs() < 1e-12);
        // At the desired gap behind a leader of the same speed: holds it.
        let v = 3.0;
        let l = Leader {
            gap_m: idm.desired_gap_m(v, 0.0),
            v_mps: v,
            standing: false,
        };
        assert!(idm.following(v, &l, 4.0).abs() < 1e-12);
        // Closer: brakes; far: free.
        let near = Leader { gap_m: 2.5, ..l };
        assert!(idm.following(v, &near, 4.0) < -0.5);
        let far = Leader { gap_m: 200.0, ..l };
        assert!(idm.following(v, &far, 4.0) > 0.99 * idm.accel_mps2);
        // Never harder than the brakes.
        let touching = Leader {
            gap_m: 0.0,
            v_mps: 0.0,
            standing: true,
        };
        assert!((idm.following(v, &touching, 4.0) + 4.0).abs() < 1e-12);
    }
}
