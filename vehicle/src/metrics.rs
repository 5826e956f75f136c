//! Figures of a run from a speed trace (time and speed samples): the
//! simulator's true motion, or a real drive after cleaning.
//!
//! ∫|a|dt over an interval is the total variation of speed: the sum of
//! |Δv| between samples. A full stop from v and back costs 2v.

use crate::energy::{ev_power_w, fuel_rate_ml_s, GEM_E2_EV, LIGHT_CAR_FUEL};

/// The paper's window, seconds after the run starts.
pub const PAPER_WINDOW_S: (f64, f64) = (35.0, 65.0);
/// Below this a car is standing (a stop), m/s.
pub const STOP_SPEED_MPS: f64 = 0.1;
/// Above this a car has left (departure), m/s.
pub const MOVING_SPEED_MPS: f64 = 0.5;

/// A run's figures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Figures {
    /// When the car starts rolling (the run's start), s.
    pub start_s: f64,
    /// When it first reaches its cruise speed, s.
    pub cruise_from_s: f64,
    pub end_s: f64,
    pub distance_m: f64,
    /// ∫|a|dt in the paper's window after the start, m/s.
    pub abs_accel_window: f64,
    /// ∫|a|dt over the run, m/s.
    pub abs_accel_run: f64,
    /// ∫|a|dt from cruise speed on, m/s.
    pub abs_accel_cruise: f64,
    /// Distance over time, from the start to the end, m/s.
    pub avg_velocity_mps: f64,
    /// Times the car came to a stand after leaving.
    pub stops: u32,
    /// Time standing after leaving, s.
    pub idle_s: f64,
    /// EV battery energy (VT-CPEM form), Wh.
    pub energy_wh: f64,
    /// Fuel proxy (Biggs–Akçelik form), mL.
    pub fuel_ml: f64,
}

/// Total variation of speed between samples inside `[from, to]`.
#[must_use]
pub fn abs_accel(t: &[f64], v: &[f64], from: f64, to: f64) -> f64 {
    t.windows(2)
        .zip(v.windows(2))
        .filter(|(tt, _)| tt[0] >= from && tt[1] <= to)
        .map(|(_, vv)| (vv[1] - vv[0]).abs())
        .sum::<f64>()
        // An empty sum is -0.0, which prints as "-0.00".
        + 0.0
}

/// The median of `xs` (`None` if empty); sorts `xs`.
#[must_use]
pub fn median(xs: &mut [f64]) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(f64::total_cmp);
    let m = xs.len() / 2;
    Some(if xs.len() % 2 == 1 {
        xs[m]
    } else {
        0.5 * (xs[m - 1] + xs[m])
    })
}

/// Index of the first sample above the moving speed.
fn departure(v: &[f64]) -> Option<usize> {
    v.iter().position(|&x| x > MOVING_SPEED_MPS)
}

/// Figures of a trace; `None` if the car never leaves.
#[must_use]
pub fn figures(t: &[f64], v: &[f64]) -> Option<Figures> {
    let n = t.len().min(v.len());
    let (t, v) = (&t[..n], &v[..n]);
    let dep = departure(v)?;
    // The run starts at the last standstill before the departure.
    let start_i = v[..dep]
        .iter()
        .rposition(|&x| x < STOP_SPEED_MPS)
        .unwrap_or(0);
    let start_s = t[start_i];
    let end_s = t[n - 1];
    // Cruise from the first sample after departure where the speed stops
    // rising (acceleration under 0.02 m/s²) above 1 m/s.
    let cruise_i = (dep..n - 1)
        .find(|&i| v[i] > 1.0 && (v[i + 1] - v[i]) <= 0.02 * (t[i + 1] - t[i]))
        .unwrap_or(dep);
    let mut f = Figures {
        start_s,
        cruise_from_s: t[cruise_i],
        end_s,
        abs_accel_window: abs_accel(t, v, start_s + PAPER_WINDOW_S.0, start_s + PAPER_WINDOW_S.1),
        abs_accel_run: abs_accel(t, v, start_s, end_s),
        abs_accel_cruise: abs_accel(t, v, t[cruise_i], end_s),
        ..Figures::default()
    };
    let mut moving = false;
    for i in start_i..n - 1 {
        let dt = t[i + 1] - t[i];
        let vm = 0.5 * (v[i] + v[i + 1]);
        let a = (v[i + 1] - v[i]) / dt.max(1e-9);
        f.distance_m += vm * dt;
        f.energy_wh += ev_power_w(&GEM_E2_EV, vm, a) * dt / 3600.0;
        f.fuel_ml += fuel_rate_ml_s(&LIGHT_CAR_FUEL, vm, a) * dt;
        if v[i] > MOVING_SPEED_MPS {
            moving = true;
        }
        if i >= dep && v[i] < STOP_SPEED_MPS {
            f.idle_s += dt;
            if moving {
                f.stops += 1;
                moving = false;
            }
        }
    }
    f.avg_velocity_mps = f.distance_m / (end_s - start_s).max(1e-9);
    Some(f)
}

/// The figures that can be kept as samples arrive (the console's live
/// columns), by the same rules as [`figures`]: ∫|a|dt is the sum of |Δv|,
/// a stop is coming to a stand after leaving. ∫|a|dt counts from the first
/// sample ([`figures`] from the last stand before leaving: the same for a
/// car that starts from rest).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Running {
    last_v: Option<f64>,
    moving: bool,
    pub abs_accel: f64,
    pub stops: u32,
}

impl Running {
    /// Take the next speed sample (a non-finite one is skipped).
    pub fn push(&mut self, v_mps: f64) {
        if !v_mps.is_finite() {
            return;
        }
        if let Some(last) = self.last_v {
            self.abs_accel += (v_mps - last).abs();
        }
        self.last_v = Some(v_mps);
        if v_mps > MOVING_SPEED_MPS {
            self.moving = true;
        } else if v_mps < STOP_SPEED_MPS && self.moving {
            self.stops += 1;
            self.moving = false;
        }
    }
}

/// Below this ∫|a|dt (m/s) a reference run has nothing to reduce: a
/// percentage of it would be a ratio of rounding errors.
pub const REDUCTION_FLOOR: f64 = 0.05;

/// Percentage by which `ours` is below `base`: 100·(base − ours)/base;
/// `None` when `base` is under [`REDUCTION_FLOOR`].
#[must_use]
pub fn reduction_pct(base: f64, ours: f64) -> Option<f64> {
    (base >= REDUCTION_FLOOR).then(|| 100.0 * (base - ours) / base)
}

#[cfg(test)]
mod tests {
    #[test]
    fn running_figures_match_the_whole_trace_figures() {
        // Stand, leave, cruise, stop, stand, leave again, stop.
        let mut v = vec![0.0; 10];
        for (to, step, hold) in [
            (2.0, 0.2, 50),
            (0.0, -0.25, 10),
            (1.5, 0.1, 30),
            (0.0, -0.3, 5),
        ] {
            while (to - v[v.len() - 1]) * f64::signum(step) > 1e-9 {
                let next: f64 = v[v.len() - 1] + step;
                v.push(if step > 0.0 {
                    next.min(to)
                } else {
                    next.max(to)
                });
            }
            v.extend(std::iter::repeat_n(to, hold));
        }
        let t: Vec<f64> = (0..v.len()).map(|i| i as f64 * 0.1).collect();
        let mut r = super::Running::default();
        for &x in &v {
            r.push(x);
        }
        let f = super::figures(&t, &v).unwrap();
        assert_eq!(r.stops, f.stops);
        assert!(
            (r.abs_accel - f.abs_accel_run).abs() < 1e-9,
            "{} {}",
            r.abs_accel,
            f.abs_accel_run
        );
    }

    use super::*;

    /// 0 → 2 m/s, cruise, a stop to 0 and back, cruise.
    fn trace() -> (Vec<f64>, Vec<f64>) {
        let mut t = Vec::new();
        let mut v = Vec::new();
        for k in 0..=1000 {
            let x = f64::from(k) * 0.1;
            let speed = if x < 5.0 {
                0.0
            } else if x < 7.0 {
                x - 5.0
            } else if x < 40.0 {
                2.0
            } else if x < 42.0 {
                2.0 - (x - 40.0)
            } else if x < 50.0 {
                0.0
            } else if x < 52.0 {
                x - 50.0
            } else {
                2.0
            };
            t.push(x);
            v.push(speed);
        }
        (t, v)
    }

    #[test]
    fn a_stop_and_back_costs_twice_the_speed() {
        let (t, v) = trace();
        let f = figures(&t, &v).unwrap();
        assert!((f.start_s - 5.0).abs() < 0.11, "{f:?}");
        assert!(
            (f.abs_accel_run - 6.0).abs() < 1e-9,
            "departure 2 + stop 2 + back 2"
        );
        assert!((f.abs_accel_cruise - 4.0).abs() < 1e-9);
        assert_eq!(f.stops, 1);
        assert!((f.idle_s - 8.0).abs() < 0.25, "{}", f.idle_s);
        // The window, 35–65 s after the start at 5 s, holds the stop.
        assert!(
            (f.abs_accel_window - 4.0).abs() < 1e-9,
            "{}",
            f.abs_accel_window
        );
        assert!(f.energy_wh > 0.0 && f.fuel_ml > 0.0);
        assert!((reduction_pct(6.0, 1.5).unwrap() - 75.0).abs() < 1e-12);
        assert_eq!(reduction_pct(0.02, 0.01), None);
    }
}
