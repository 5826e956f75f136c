//! A constant-velocity Kalman filter for GPS fixes in the local east/north
//! plane, with innovation gating: a fix whose innovation is improbable
//! under the filter's own uncertainty (Mahalanobis distance² above a χ²
//! quantile) is rejected, so a spike is refused by statistics, not only by
//! a speed threshold. The car's localisation in the simulator and the lane
//! recorder both use it. Pure: time is a parameter.
//!
//! State `[east, north, v_east, v_north]`; process noise from white
//! acceleration of standard deviation `accel_sd_mps2` (the discrete
//! "white noise acceleration" model, Bar-Shalom, Li & Kirubarajan,
//! *Estimation with Applications to Tracking and Navigation*, 2001,
//! §6.3.2); measurement noise `fix_sd_m` on each axis.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};

use crate::geodesy::Enu;

/// χ² with 2 degrees of freedom at 99.9 %: a good fix is rejected once in
/// a thousand.
pub const GATE_CHI2_2DOF_999: f64 = 13.816;

/// How the filter weighs motion against fixes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanConfig {
    /// Standard deviation of the car's acceleration, m/s² (a GEM e2 in a
    /// lot: gentle).
    pub accel_sd_mps2: f64,
    /// Standard deviation of a fix on each axis, m (a consumer receiver).
    pub fix_sd_m: f64,
    /// Mahalanobis distance² above which a fix is rejected.
    pub gate_chi2: f64,
    /// After this many rejections in a row the filter starts again at the
    /// fix (the receiver re-acquired somewhere else, or the filter lost
    /// the car): a gate must never lock the car out of its own position.
    pub rejects_to_reset: u32,
    /// Velocity uncertainty at the start, m/s.
    pub initial_speed_sd_mps: f64,
    /// Fixes accepted since a (re)start before it is trusted: the first
    /// fix may itself be a spike, and then the good ones look like spikes
    /// until the reset. (A spike refused later does not unsettle it.)
    pub fixes_to_settle: u32,
}

impl Default for KalmanConfig {
    fn default() -> Self {
        Self {
            accel_sd_mps2: 1.0,
            fix_sd_m: 1.5,
            gate_chi2: GATE_CHI2_2DOF_999,
            rejects_to_reset: 5,
            initial_speed_sd_mps: 5.0,
            fixes_to_settle: 3,
        }
    }
}

/// What the filter did with a fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gated {
    /// The first fix: the filter starts there.
    Started,
    /// Taken into the estimate; `d2` its Mahalanobis distance².
    Accepted { d2: f64 },
    /// Refused as improbable.
    Rejected { d2: f64 },
    /// Refused too often in a row: the filter started again at this fix.
    Reset,
    /// Not a number, or time going backwards: ignored.
    Invalid,
}

/// The filter and its estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Kalman {
    pub config: KalmanConfig,
    state: Option<(f64, Vector4<f64>, Matrix4<f64>)>,
    rejects_in_row: u32,
    accepted_in_row: u32,
}

const H: Matrix2x4<f64> = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);

impl Kalman {
    #[must_use]
    pub fn new(config: KalmanConfig) -> Self {
        Self {
            config,
            state: None,
            rejects_in_row: 0,
            accepted_in_row: 0,
        }
    }

    /// Whether the estimate is trusted: enough fixes accepted since the
    /// filter (re)started.
    #[must_use]
    pub fn settled(&self) -> bool {
        self.state.is_some() && self.accepted_in_row >= self.config.fixes_to_settle
    }

    fn start(&mut self, t_s: f64, z: Enu) {
        let r = self.config.fix_sd_m.powi(2);
        let v = self.config.initial_speed_sd_mps.powi(2);
        self.state = Some((
            t_s,
            Vector4::new(z.east_m, z.north_m, 0.0, 0.0),
            Matrix4::from_diagonal(&Vector4::new(r, r, v, v)),
        ));
        self.rejects_in_row = 0;
        self.accepted_in_row = 0;
    }

    /// State and covariance predicted to `t_s` (not stored).
    fn predicted(&self, t_s: f64) -> Option<(Vector4<f64>, Matrix4<f64>)> {
        let (t0, x, p) = self.state?;
        let dt = (t_s - t0).max(0.0);
        let f = Matrix4::new(
            1.0, 0.0, dt, 0.0, //
            0.0, 1.0, 0.0, dt, //
            0.0, 0.0, 1.0, 0.0, //
            0.0, 0.0, 0.0, 1.0,
        );
        let q = self.config.accel_sd_mps2.powi(2);
        let (dt2, dt3, dt4) = (dt * dt, dt * dt * dt / 2.0, dt * dt * dt * dt / 4.0);
        let qm = Matrix4::new(
            dt4, 0.0, dt3, 0.0, //
            0.0, dt4, 0.0, dt3, //
            dt3, 0.0, dt2, 0.0, //
            0.0, dt3, 0.0, dt2,
        ) * q;
        Some((f * x, f * p * f.transpose() + qm))
    }

    /// A fix `z` at `t_s`.
    pub fn update(&mut self, t_s: f64, z: Enu) -> Gated {
        if !(t_s.is_finite() && z.east_m.is_finite() && z.north_m.is_finite()) {
            return Gated::Invalid;
        }
        let Some((t0, _, _)) = self.state else {
            self.start(t_s, z);
            return Gated::Started;
        };
        if t_s < t0 {
            return Gated::Invalid;
        }
        let Some((x, p)) = self.predicted(t_s) else {
            return Gated::Invalid;
        };
        let r = Matrix2::identity() * self.config.fix_sd_m.powi(2);
        let s = H * p * H.transpose() + r;
        let Some(s_inv) = s.try_inverse() else {
            self.start(t_s, z);
            return Gated::Reset;
        };
        let nu = Vector2::new(z.east_m, z.north_m) - H * x;
        let d2 = (nu.transpose() * s_inv * nu)[(0, 0)];
        // NaN (a degenerate innovation) is refused too.
        if d2.is_nan() || d2 > self.config.gate_chi2 {
            self.rejects_in_row += 1;
            if self.rejects_in_row >= self.config.rejects_to_reset {
                self.start(t_s, z);
                return Gated::Reset;
            }
            // The fix is refused; the estimate moves on by prediction.
            self.state = Some((t_s, x, p));
            return Gated::Rejected { d2 };
        }
        self.rejects_in_row = 0;
        self.accepted_in_row += 1;
        let k = p * H.transpose() * s_inv;
        let x = x + k * nu;
        // Joseph form: stays symmetric and positive under rounding.
        let i_kh = Matrix4::identity() - k * H;
        let p = i_kh * p * i_kh.transpose() + k * r * k.transpose();
        self.state = Some((t_s, x, p));
        Gated::Accepted { d2 }
    }

    /// The estimated position at `t_s` (predicted from the last fix).
    #[must_use]
    pub fn position(&self, t_s: f64) -> Option<Enu> {
        let (x, _) = self.predicted(t_s)?;
        Some(Enu::new(x[0], x[1]))
    }

    /// The larger standard deviation of the estimated position at `t_s`, m.
    #[must_use]
    pub fn position_sd_m(&self, t_s: f64) -> Option<f64> {
        let (_, p) = self.predicted(t_s)?;
        Some(p[(0, 0)].max(p[(1, 1)]).max(0.0).sqrt())
    }

    /// The estimated velocity (east, north), m/s.
    #[must_use]
    pub fn velocity(&self) -> Option<Enu> {
        self.state.map(|(_, x, _)| Enu::new(x[2], x[3]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-noise in [-0.5, 0.5).
    fn noise(k: u32) -> f64 {
        let n = (f64::from(k) * 12.9898).sin() * 43_758.545;
        n - n.floor() - 0.5
    }

    #[test]
    fn a_drive_with_spikes_is_tracked_and_the_spikes_refused() {
        let mut kf = Kalman::new(KalmanConfig::default());
        let (mut rejected, mut worst) = (0, 0.0_f64);
        for k in 0..600 {
            let t = f64::from(k) * 0.1;
            let truth = Enu::new(2.0 * t, 0.5 * t);
            let mut z = Enu::new(
                truth.east_m + 2.0 * noise(k),
                truth.north_m + 2.0 * noise(k + 7919),
            );
            // A 25 m spike every 10 s (never more than one in a row).
            if k % 100 == 50 {
                z.east_m += 25.0;
            }
            match kf.update(t, z) {
                Gated::Rejected { .. } => rejected += 1,
                Gated::Reset => panic!("reset at {t}"),
                _ => {}
            }
            if t > 5.0 {
                let e = kf.position(t).unwrap();
                worst = worst.max((e.east_m - truth.east_m).hypot(e.north_m - truth.north_m));
            }
        }
        assert_eq!(rejected, 6, "each spike refused, no good fix refused");
        assert!(worst < 1.5, "estimate within 1.5 m of the truth: {worst}");
        let v = kf.velocity().unwrap();
        assert!(
            (v.east_m - 2.0).abs() < 0.3 && (v.north_m - 0.5).abs() < 0.3,
            "{v:?}"
        );
    }

    #[test]
    fn a_real_move_is_believed_after_a_few_refusals() {
        let mut kf = Kalman::new(KalmanConfig::default());
        for k in 0..50 {
            kf.update(f64::from(k) * 0.1, Enu::new(0.0, 0.0));
        }
        let far = Enu::new(500.0, 0.0);
        let mut outcomes = Vec::new();
        for k in 50..56 {
            outcomes.push(kf.update(f64::from(k) * 0.1, far));
        }
        assert!(matches!(outcomes[0], Gated::Rejected { .. }));
        assert_eq!(outcomes[4], Gated::Reset);
        assert!(!kf.settled(), "a restart is not trusted at once");
        assert!(matches!(outcomes[5], Gated::Accepted { .. }));
        assert!((kf.position(5.5).unwrap().east_m - 500.0).abs() < 1.0);
    }

    #[test]
    fn junk_is_ignored() {
        let mut kf = Kalman::new(KalmanConfig::default());
        assert_eq!(kf.update(f64::NAN, Enu::new(0.0, 0.0)), Gated::Invalid);
        assert_eq!(kf.update(1.0, Enu::new(0.0, 0.0)), Gated::Started);
        assert_eq!(kf.update(0.5, Enu::new(0.0, 0.0)), Gated::Invalid);
        assert_eq!(kf.update(2.0, Enu::new(f64::INFINITY, 0.0)), Gated::Invalid);
    }
}
