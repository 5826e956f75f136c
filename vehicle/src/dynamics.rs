//! Motion: jerk-limited longitudinal dynamics, the kinematic bicycle, and
//! pure-pursuit path following on a lane.

use waypoints::{Enu, LaneRoute};

use crate::params::Limits;

/// Speed and acceleration along the path.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Longitudinal {
    pub v_mps: f64,
    pub a_mps2: f64,
}

impl Longitudinal {
    /// Advance by `dt_s` towards the commanded acceleration: the command is
    /// clipped to the limits, and the acceleration moves towards it no faster
    /// than the jerk limit. Speed never goes negative (no reversing).
    pub fn step(&mut self, a_cmd: f64, dt_s: f64, lim: &Limits) {
        let target = a_cmd.clamp(-lim.max_brake_mps2, lim.max_accel_mps2);
        let da = lim.max_jerk_mps3 * dt_s;
        self.a_mps2 += (target - self.a_mps2).clamp(-da, da);
        let v = self.v_mps + self.a_mps2 * dt_s;
        if v <= 0.0 {
            // Standing: the brakes hold, whatever was commanded.
            self.v_mps = 0.0;
            self.a_mps2 = self.a_mps2.max(0.0).min(target.max(0.0));
        } else {
            self.v_mps = v.min(lim.max_speed_mps);
        }
    }
}

/// Gain of the speed-keeping loop, 1/s: closes 63 % of a speed error in
/// about 1.25 s, as a calm driver or cruise control does.
pub const SPEED_GAIN_PER_S: f64 = 0.8;

/// Acceleration that brings the speed to `v_target` within comfort limits.
#[must_use]
pub fn speed_keeping(v: f64, v_target: f64, lim: &Limits) -> f64 {
    (SPEED_GAIN_PER_S * (v_target - v)).clamp(-lim.comfort_brake_mps2, lim.comfort_accel_mps2)
}

/// Where a stopping vehicle aims short of the stop point, m.
pub const STOP_MARGIN_M: f64 = 0.5;

/// Constant deceleration that stops from `v` within `d` metres (with the
/// margin), as a negative acceleration; hard braking if already too close.
#[must_use]
pub fn stopping(v: f64, d: f64, lim: &Limits) -> f64 {
    let room = d - STOP_MARGIN_M;
    if room <= 0.05 {
        -lim.max_brake_mps2
    } else {
        -(v * v) / (2.0 * room)
    }
}

/// Braking needed to stop before the stop point from `v` at distance `d`.
#[must_use]
pub fn braking_needed(v: f64, d: f64) -> f64 {
    let room = (d - STOP_MARGIN_M).max(1e-3);
    v * v / (2.0 * room)
}

/// `x.sin_cos()`, by its Taylor series where a step's turn is small (the
/// series' error is then below 1e-15, under an ulp of a unit vector), the
/// library call otherwise: the turn of one step is nearly always tiny, and
/// the call was a tenth of a step's time.
#[must_use]
pub fn small_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() < 0.01 {
        // Multiplications by the reciprocals (a division costs a dozen).
        const SIXTH: f64 = 1.0 / 6.0;
        const TWENTIETH: f64 = 1.0 / 20.0;
        const TWELFTH: f64 = 1.0 / 12.0;
        const THIRTIETH: f64 = 1.0 / 30.0;
        let x2 = x * x;
        let s = x * (1.0 - x2 * SIXTH * (1.0 - x2 * TWENTIETH));
        let c = 1.0 - x2 * 0.5 * (1.0 - x2 * TWELFTH * (1.0 - x2 * THIRTIETH));
        (s, c)
    } else {
        x.sin_cos()
    }
}

/// A pose in the course's local plane; the heading is kept as a unit
/// vector so a step needs no trigonometry but one small rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub x_m: f64,
    pub y_m: f64,
    pub cos: f64,
    pub sin: f64,
}

impl Pose {
    #[must_use]
    pub fn new(at: Enu, heading: Enu) -> Self {
        let n = heading.east_m.hypot(heading.north_m).max(f64::MIN_POSITIVE);
        Self {
            x_m: at.east_m,
            y_m: at.north_m,
            cos: heading.east_m / n,
            sin: heading.north_m / n,
        }
    }

    #[must_use]
    pub fn position(&self) -> Enu {
        Enu::new(self.x_m, self.y_m)
    }

    /// Kinematic bicycle step: travel `v·dt` along an arc of curvature
    /// `kappa` (= tan(steer) / wheelbase), midpoint heading.
    pub fn step(&mut self, v: f64, kappa: f64, dt_s: f64) {
        let ds = v * dt_s;
        let dtheta = ds * kappa;
        let half = 0.5 * dtheta;
        self.x_m += ds * (self.cos - self.sin * half);
        self.y_m += ds * (self.sin + self.cos * half);
        let (s, c) = small_sin_cos(dtheta);
        let (cos, sin) = (self.cos * c - self.sin * s, self.sin * c + self.cos * s);
        self.cos = cos;
        self.sin = sin;
    }
}

/// Pure-pursuit look-ahead: 1.2 s of travel, at least 3 m (one waypoint
/// gap) and at most 8 m.
#[must_use]
pub fn lookahead_m(v: f64) -> f64 {
    (1.2 * v).clamp(3.0, 8.0)
}

// ANCHOR: pursuit
/// Pure pursuit: the curvature that takes the car through the lane point
/// one look-ahead ahead of its progress `s_m` (segment hint `segment`).
/// Clipped to `k_max`, what the steering can do ([`Limits::max_curvature`]).
#[must_use]
pub fn pure_pursuit(
    lane: &LaneRoute,
    segment: usize,
    s_m: f64,
    pose: &Pose,
    v: f64,
    k_max: f64,
) -> f64 {
    let line = &lane.line;
    let target_s = line.wrap_s(s_m + lookahead_m(v));
    let seg = line.segment_from(segment, target_s);
    let (p, _) = line.pose_on(seg, target_s);
    let (dx, dy) = (p.east_m - pose.x_m, p.north_m - pose.y_m);
    // Lateral offset of the target in the car's frame, left positive.
    let lateral = -pose.sin * dx + pose.cos * dy;
    let d2 = (dx * dx + dy * dy).max(1e-6);
    (2.0 * lateral / d2).clamp(-k_max, k_max)
}
// ANCHOR_END: pursuit

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::GEM_E2;

    #[test]
    fn small_turns_match_the_library() {
        for k in -1000..=1000 {
            let x = f64::from(k) * 1.3e-5;
            let (s, c) = small_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s - s0).abs() <= 2e-16 && (c - c0).abs() <= 2e-16,
                "{x}: {s} {c}"
            );
        }
    }

    #[test]
    fn jerk_limit_shapes_the_acceleration() {
        let mut lon = Longitudinal {
            v_mps: 0.0,
            a_mps2: 0.0,
        };
        lon.step(1.5, 0.1, &GEM_E2);
        assert!((lon.a_mps2 - 0.3).abs() < 1e-12, "3 m/s³ × 0.1 s");
        for _ in 0..100 {
            lon.step(10.0, 0.1, &GEM_E2);
        }
        assert!(
            (lon.a_mps2 - GEM_E2.max_accel_mps2).abs() < 1e-12,
            "clipped to the limit"
        );
    }

    #[test]
    fn braking_stops_and_holds_without_reversing() {
        let mut lon = Longitudinal {
            v_mps: 2.0,
            a_mps2: 0.0,
        };
        for _ in 0..200 {
            lon.step(-3.0, 0.05, &GEM_E2);
        }
        assert_eq!(lon.v_mps, 0.0);
        assert_eq!(lon.a_mps2, 0.0);
    }

    #[test]
    fn bicycle_drives_a_circle_of_the_commanded_radius() {
        let mut pose = Pose::new(Enu::new(0.0, 0.0), Enu::new(1.0, 0.0));
        let r = 10.0;
        let steps = 2000;
        let circumference = 2.0 * std::f64::consts::PI * r;
        for _ in 0..steps {
            pose.step(circumference / (f64::from(steps) * 0.05), 1.0 / r, 0.05);
        }
        assert!(
            pose.position().distance_m(Enu::new(0.0, 0.0)) < 1e-3,
            "{pose:?}"
        );
        assert!((pose.cos - 1.0).abs() < 1e-6);
    }
}
