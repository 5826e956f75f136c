//! The paper's real drives: parsing, cleaning, smoothing, and the fit of
//! the human model.
//!
//! Format (one CSV per driver and light config): `time` (Unix s), then per
//! car `/actorN/acceleration_data`, `/actorN/distance_data`,
//! `/actorN/imu_data`, `/actorN/velocity_data`. Rows without a time carry
//! only high-rate IMU readings and are skipped. Velocity was derived from
//! GPS with a fixed 0.1 s step, so it has jumps.
//!
//! Repair first: where the GPS repeated a fix, the speed reads exactly 0
//! between moving samples and the next sample covers two steps (0, 5.4,
//! 0, 5.4 m/s for a car at 2.7); such a zero and the sample after it each
//! get half of that sample's speed.
//!
//! Cleaning rule (documented and tested): a sample is physically
//! impossible, and dropped, when its speed is negative, above the GEM e2's
//! top speed (11.1 m/s: this removes the 9.5·10⁷ m/s spike of a first
//! difference taken from (0, 0)), or when it lies more than 2.5 m/s from the
//! median of the samples within 0.5 s around it: getting there and back in
//! half a second takes more than 5 m/s², beyond the car's hardest braking
//! or acceleration, so it is a GPS jump. (A median, not the last kept
//! sample, so one jump cannot drag the samples after it along.) The kept
//! speeds are then smoothed with a
//! centred moving average over 1 s, and figures are computed on that.
//! A value that is not a number at all (NaN, text) is an error naming the
//! file, line and column: that is a broken file, not a noisy one.

use std::fmt;

use crate::metrics::{figures, Figures, STOP_SPEED_MPS};
use crate::params::GEM_E2;

/// Jump in speed per second beyond which a sample is a GPS jump, m/s².
pub const MAX_PLAUSIBLE_ACCEL_MPS2: f64 = 5.0;
/// Width of the centred moving average, s.
pub const SMOOTHING_S: f64 = 1.0;

/// Why a drive file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}:{line}: {message}")]
pub struct DriveError {
    pub path: String,
    pub line: u64,
    pub message: String,
}

/// The timed samples of one car.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RawDrive {
    pub t_s: Vec<f64>,
    pub v_mps: Vec<f64>,
    pub distance_m: Vec<f64>,
    /// Rows left out because their time was not after the row before
    /// (shuffled, repeated or out-of-order rows).
    pub dropped_not_after: usize,
    /// Rows left out because their time leapt more than [`MAX_TIME_GAP_S`]
    /// ahead and the next row did not follow it (a corrupted time).
    pub dropped_jumps: usize,
}

/// A row more than this after the one before is a jump, unless the rows
/// after it carry on from it (a logger paused): the paper's logs are at
/// 10 Hz with gaps of at most 0.103 s.
pub const MAX_TIME_GAP_S: f64 = 5.0;

impl RawDrive {
    /// What was left out of the file and why, for the user; `None` when
    /// every timed row was kept.
    #[must_use]
    pub fn dropped_note(&self) -> Option<String> {
        let mut why = Vec::new();
        if self.dropped_not_after > 0 {
            why.push(format!(
                "{} whose time is not after the row before",
                self.dropped_not_after
            ));
        }
        if self.dropped_jumps > 0 {
            why.push(format!(
                "{} whose time leaps more than {MAX_TIME_GAP_S} s ahead of its neighbours",
                self.dropped_jumps
            ));
        }
        (!why.is_empty()).then(|| format!("dropped rows: {}", why.join("; ")))
    }

    /// Why no figures should come from this drive, if none should: more
    /// than [`MAX_DROPPED_SHARE`] of its timed rows dropped (shuffled rows,
    /// corrupted times), or under [`MIN_DRIVE_S`] of samples left. Figures
    /// from what is left of such a file describe no drive.
    #[must_use]
    pub fn unusable(&self) -> Option<String> {
        unusable(&self.t_s, self.dropped_not_after + self.dropped_jumps)
    }
}

/// Why no figures should come from samples at times `kept_t` (in order)
/// when `dropped` more were refused, if none should: more than
/// [`MAX_DROPPED_SHARE`] of them dropped (rows shuffled, times corrupted),
/// or under [`MIN_DRIVE_S`] kept. The one rule for a drive CSV, a session
/// bag's car and a replayed recording.
#[must_use]
pub fn unusable(kept_t: &[f64], dropped: usize) -> Option<String> {
    let total = dropped + kept_t.len();
    #[allow(clippy::cast_precision_loss)] // row counts
    if dropped as f64 > MAX_DROPPED_SHARE * total as f64 {
        return Some(format!(
            "{dropped} of its {total} timed rows were dropped (more than a fifth: rows shuffled or times corrupted), {} kept",
            kept_t.len()
        ));
    }
    let span = match (kept_t.first(), kept_t.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    (span < MIN_DRIVE_S).then(|| {
        format!(
            "{span:.1} s of samples ({} rows kept, {dropped} dropped): under the {MIN_DRIVE_S} s a drive's figures need",
            kept_t.len()
        )
    })
}

/// More than this share of a drive's rows dropped, and no figures come from
/// it.
pub const MAX_DROPPED_SHARE: f64 = 0.2;

/// Under this many seconds of samples, and no figures come from a drive.
pub const MIN_DRIVE_S: f64 = 10.0;

/// Keep the rows whose times increase: a row not after the last kept one
/// is dropped, and so is a lone leap of more than [`MAX_TIME_GAP_S`] that
/// the next row does not carry on from.
fn increasing(rows: &[(f64, f64, f64)], out: &mut RawDrive) {
    let mut last: Option<f64> = None;
    for (i, &(t, v, d)) in rows.iter().enumerate() {
        if last.is_some_and(|l| t <= l) {
            out.dropped_not_after += 1;
            continue;
        }
        let leap = last.is_some_and(|l| t - l > MAX_TIME_GAP_S);
        let carried_on = rows
            .get(i + 1)
            .is_some_and(|&(next, _, _)| next > t && next - t <= MAX_TIME_GAP_S);
        if leap && !carried_on {
            out.dropped_jumps += 1;
            continue;
        }
        out.t_s.push(t);
        out.v_mps.push(v);
        out.distance_m.push(d);
        last = Some(t);
    }
}

/// Parse a drive CSV for car `actor` (1 in the paper's files).
pub fn parse_csv(text: &str, path: &str, actor: u32) -> Result<RawDrive, DriveError> {
    let err = |line: u64, message: String| DriveError {
        path: path.to_owned(),
        line,
        message,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(text.as_bytes());
    let headers = rdr.headers().map_err(|e| err(1, e.to_string()))?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let time = col("time").ok_or_else(|| err(1, "no `time` column".into()))?;
    let vname = format!("/actor{actor}/velocity_data");
    let dname = format!("/actor{actor}/distance_data");
    let vel = col(&vname).ok_or_else(|| err(1, format!("no `{vname}` column")))?;
    let dist = col(&dname).ok_or_else(|| err(1, format!("no `{dname}` column")))?;
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec =
            rec.map_err(|e| err(e.position().map_or(0, csv::Position::line), e.to_string()))?;
        let line = rec.position().map_or(0, csv::Position::line);
        let field = |i: usize, name: &str| -> Result<Option<f64>, DriveError> {
            match rec.get(i).map(str::trim) {
                None | Some("") => Ok(None),
                Some(s) => match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(err(
                        line,
                        format!(
                            "column `{name}` (column {}): {s:?} is not a finite number",
                            i + 1
                        ),
                    )),
                },
            }
        };
        let Some(t) = field(time, "time")? else {
            continue; // an IMU-only row
        };
        let (Some(v), Some(d)) = (field(vel, &vname)?, field(dist, &dname)?) else {
            continue;
        };
        rows.push((t, v, d));
    }
    let mut out = RawDrive::default();
    increasing(&rows, &mut out);
    if out.t_s.len() < 2 {
        return Err(err(
            0,
            format!("fewer than two timed samples of actor {actor}"),
        ));
    }
    Ok(out)
}

/// A drive after the cleaning rule, times from its first sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CleanDrive {
    pub t_s: Vec<f64>,
    /// Kept raw speeds.
    pub v_mps: Vec<f64>,
    /// Smoothed over [`SMOOTHING_S`].
    pub v_smooth_mps: Vec<f64>,
    pub dropped: usize,
}

/// Split the double step after each repeated GPS fix (see the module doc).
#[must_use]
pub fn repair_repeated_fixes(v: &[f64]) -> Vec<f64> {
    let mut out = v.to_vec();
    let moving = |x: f64| x > 0.5 && x <= GEM_E2.max_speed_mps;
    for i in 1..v.len().saturating_sub(1) {
        if v[i] == 0.0 && moving(v[i - 1]) && moving(v[i + 1]) {
            out[i] = v[i + 1] / 2.0;
            out[i + 1] = v[i + 1] / 2.0;
        }
    }
    out
}

/// Half-width of the neighbourhood whose median judges a sample, s.
pub const OUTLIER_WINDOW_S: f64 = 0.5;

/// Apply the cleaning rule and smooth.
#[must_use]
pub fn clean(raw: &RawDrive) -> CleanDrive {
    let t0 = raw.t_s.first().copied().unwrap_or(0.0);
    let t = &raw.t_s;
    let v = &repair_repeated_fixes(&raw.v_mps);
    let limit = MAX_PLAUSIBLE_ACCEL_MPS2 * OUTLIER_WINDOW_S;
    let mut out = CleanDrive::default();
    let mut lo = 0;
    let mut around = Vec::new();
    for i in 0..t.len() {
        while t[lo] < t[i] - OUTLIER_WINDOW_S {
            lo += 1;
        }
        around.clear();
        around.extend(
            (lo..t.len())
                .take_while(|&j| t[j] <= t[i] + OUTLIER_WINDOW_S)
                .filter(|&j| j != i && (0.0..=GEM_E2.max_speed_mps).contains(&v[j]))
                .map(|j| v[j]),
        );
        let in_range = (0.0..=GEM_E2.max_speed_mps).contains(&v[i]);
        let rising = out.t_s.last().is_none_or(|&tp| t[i] - t0 > tp);
        let near_median = around.is_empty() || (v[i] - median(around.clone())).abs() <= limit;
        if in_range && rising && near_median {
            out.t_s.push(t[i] - t0);
            out.v_mps.push(v[i]);
        } else {
            out.dropped += 1;
        }
    }
    out.v_smooth_mps = smooth(&out.t_s, &out.v_mps, SMOOTHING_S);
    out
}

/// Centred moving average over `width_s`.
#[must_use]
pub fn smooth(t: &[f64], v: &[f64], width_s: f64) -> Vec<f64> {
    let half = width_s / 2.0;
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let mut out = Vec::with_capacity(t.len());
    for i in 0..t.len() {
        while hi < t.len() && t[hi] <= t[i] + half {
            sum += v[hi];
            hi += 1;
        }
        while t[lo] < t[i] - half {
            sum -= v[lo];
            lo += 1;
        }
        out.push(sum / (hi - lo) as f64);
    }
    out
}

impl CleanDrive {
    /// The figures of this drive, on the smoothed speed.
    #[must_use]
    pub fn figures(&self) -> Option<Figures> {
        figures(&self.t_s, &self.v_smooth_mps)
    }
}

/// Which driver and light config a file of the paper is, from its name
/// (`human_25green_25red.csv`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DriveName {
    /// `human`, `non-adaptive` (the paper's `stop`) or `paper` (`adaptive`).
    pub driver: &'static str,
    /// `"25/25"`: green/red seconds.
    pub config: String,
}

impl fmt::Display for DriveName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.config, self.driver)
    }
}

/// Read a paper file name; `None` if it is not of that form.
#[must_use]
pub fn drive_name(stem: &str) -> Option<DriveName> {
    let mut parts = stem.split('_');
    let driver = match parts.next()? {
        "human" => "human",
        "stop" => "non-adaptive",
        "adaptive" => "paper",
        _ => return None,
    };
    let green = parts.next()?.strip_suffix("green")?.parse::<u32>().ok()?;
    let red = parts.next()?.strip_suffix("red")?.parse::<u32>().ok()?;
    Some(DriveName {
        driver,
        config: format!("{green}/{red}"),
    })
}

/// What the fit measured on the real human drives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanFit {
    /// Mean smoothed speed while cruising, m/s.
    pub cruise_mps: f64,
    /// Its standard deviation, m/s.
    pub speed_sd_mps: f64,
    /// Lag at which its autocorrelation falls below 1/e, s.
    pub speed_tau_s: f64,
    /// Median of the hardest smoothed braking of each stop, m/s².
    pub brake_mps2: f64,
    /// Median of the hardest smoothed acceleration of each departure.
    pub accel_mps2: f64,
    /// The wobble of the *target* speed that gives that speed spread
    /// through the speed loop (gain k): `σ_T = σ_v·√((kτ + 1)/(kτ))`.
    pub wobble_sd_mps: f64,
}

/// Cruise samples: smoothed speed above 1.5 m/s and at least 3 s away from
/// any slower sample (so departures and stops are left out).
fn cruise_runs(d: &CleanDrive) -> Vec<std::ops::Range<usize>> {
    let slow: Vec<f64> = d
        .t_s
        .iter()
        .zip(&d.v_smooth_mps)
        .filter(|(_, &v)| v <= 1.5)
        .map(|(&t, _)| t)
        .collect();
    let ok = |t: f64| {
        let i = slow.partition_point(|&s| s < t);
        let before = i.checked_sub(1).map_or(f64::INFINITY, |j| t - slow[j]);
        let after = slow.get(i).map_or(f64::INFINITY, |&s| s - t);
        before.min(after) >= 3.0
    };
    let mut runs = Vec::new();
    let mut start = None;
    for i in 0..d.t_s.len() {
        match (ok(d.t_s[i]), start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                runs.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        runs.push(s..d.t_s.len());
    }
    runs.retain(|r| r.len() > 50);
    runs
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Fit the human model to cleaned human drives (see [`HumanFit`]).
#[must_use]
pub fn fit_human(drives: &[CleanDrive]) -> HumanFit {
    let mut cruise = Vec::new();
    let mut runs_of = Vec::new();
    for d in drives {
        for r in cruise_runs(d) {
            cruise.extend_from_slice(&d.v_smooth_mps[r.clone()]);
            runs_of.push((d, r));
        }
    }
    let n = cruise.len().max(1) as f64;
    let mean = cruise.iter().sum::<f64>() / n;
    let var = cruise.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    // Autocorrelation pooled over runs, at lags of 0.1 s.
    let mut tau = f64::NAN;
    for lag in 1..200 {
        let (mut num, mut cnt) = (0.0, 0.0);
        for (d, r) in &runs_of {
            let v = &d.v_smooth_mps[r.clone()];
            for i in 0..v.len().saturating_sub(lag) {
                num += (v[i] - mean) * (v[i + lag] - mean);
                cnt += 1.0;
            }
        }
        if cnt > 0.0 && num / cnt / var < (-1.0f64).exp() {
            tau = lag as f64 * 0.1;
            break;
        }
    }
    // Hardest braking and acceleration around each stop.
    let (mut brakes, mut accels) = (Vec::new(), Vec::new());
    for d in drives {
        let (t, v) = (&d.t_s, &d.v_smooth_mps);
        let acc: Vec<f64> = (1..t.len() - 1)
            .map(|i| (v[i + 1] - v[i - 1]) / (t[i + 1] - t[i - 1]))
            .collect();
        let mut i = 0;
        while i < acc.len() {
            if v[i + 1] < STOP_SPEED_MPS * 3.0 {
                let j = (i..acc.len())
                    .find(|&j| v[j + 1] >= 1.5)
                    .unwrap_or(acc.len());
                let back = (0..i).rev().find(|&k| v[k + 1] >= 1.5);
                if let Some(k) = back {
                    brakes.push(-acc[k..i].iter().copied().fold(0.0, f64::min));
                }
                if j < acc.len() {
                    accels.push(acc[i..j].iter().copied().fold(0.0, f64::max));
                }
                i = j.max(i + 1);
            } else {
                i += 1;
            }
        }
    }
    let k = crate::dynamics::SPEED_GAIN_PER_S;
    let sd = var.sqrt();
    HumanFit {
        cruise_mps: mean,
        speed_sd_mps: sd,
        speed_tau_s: tau,
        brake_mps2: median(brakes),
        accel_mps2: median(accels),
        wobble_sd_mps: sd * ((k * tau + 1.0) / (k * tau)).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drive_mostly_dropped_or_too_short_gives_no_figures() {
        let rows = |n: usize| RawDrive {
            t_s: (0..n).map(|k| k as f64 / 10.0).collect(),
            v_mps: vec![1.0; n],
            distance_m: vec![0.0; n],
            dropped_not_after: 0,
            dropped_jumps: 0,
        };
        assert_eq!(rows(200).unusable(), None, "20 s, nothing dropped");
        let mut shuffled = rows(200);
        shuffled.dropped_not_after = 51;
        let why = shuffled.unusable().expect("refused");
        assert!(
            why.starts_with("51 of its 251 timed rows were dropped"),
            "{why}"
        );
        let mut a_fifth = rows(200);
        a_fifth.dropped_jumps = 50;
        assert_eq!(
            a_fifth.unusable(),
            None,
            "exactly a fifth dropped is still a drive"
        );
        let why = rows(50).unusable().expect("refused");
        assert!(
            why.starts_with("4.9 s of samples (50 rows kept, 0 dropped)"),
            "{why}"
        );
        assert!(rows(0).unusable().is_some(), "an empty drive");
    }

    const CSV: &str = "time,/actor1/acceleration_data,/actor1/distance_data,/actor1/imu_data,/actor1/velocity_data
100.0,0,50,0,95000000.0
100.1,0,50,0,1.0
,,,0.1,
100.2,0,49.9,0,1.1
100.3,0,49.8,0,6.0
100.4,0,49.7,0,1.2
100.5,0,49.6,0,1.3
100.6,0,49.5,0,1.2
";

    #[test]
    fn cleaning_drops_spikes_and_jumps_and_skips_imu_rows() {
        let raw = parse_csv(CSV, "t.csv", 1).unwrap();
        assert_eq!(raw.t_s.len(), 7, "the IMU-only row is skipped");
        let c = clean(&raw);
        assert_eq!(c.dropped, 2, "the 9.5e7 spike and the 6 m/s jump");
        assert_eq!(c.v_mps, vec![1.0, 1.1, 1.2, 1.3, 1.2]);
    }

    #[test]
    fn shuffled_rows_and_a_leap_in_time_are_dropped_and_counted() {
        // Row 100.3 moved before 100.2, and 100.4 written as 1e7 s.
        let text = CSV
            .replace(
                "100.2,0,49.9,0,1.1\n100.3,0,49.8,0,6.0",
                "100.3,0,49.8,0,6.0\n100.2,0,49.9,0,1.1",
            )
            .replace("100.4,0,49.7", "10000100.4,0,49.7");
        let raw = parse_csv(&text, "t.csv", 1).unwrap();
        assert_eq!((raw.dropped_not_after, raw.dropped_jumps), (1, 1));
        assert!(raw.t_s.windows(2).all(|w| w[1] > w[0]), "{:?}", raw.t_s);
        let note = raw.dropped_note().unwrap();
        assert!(
            note.contains("1 whose time is not after") && note.contains("1 whose time leaps"),
            "{note}"
        );
        // A logger that paused: the rows after the gap carry on, all kept.
        let paused = CSV.replace("100.5,0,49.6,0,1.3\n100.6", "160.5,0,49.6,0,1.3\n160.6");
        let raw = parse_csv(&paused, "t.csv", 1).unwrap();
        assert_eq!((raw.t_s.len(), raw.dropped_note()), (7, None));
    }

    #[test]
    fn a_repeated_fix_splits_the_double_step() {
        assert_eq!(
            repair_repeated_fixes(&[2.5, 0.0, 5.2, 0.0, 5.0, 2.6]),
            vec![2.5, 2.6, 2.6, 2.5, 2.5, 2.6]
        );
        assert_eq!(
            repair_repeated_fixes(&[0.0, 0.0, 0.3]),
            vec![0.0, 0.0, 0.3],
            "standing still is not repaired"
        );
    }

    #[test]
    fn nan_is_an_error_naming_line_and_column() {
        let text = CSV.replace("49.8,0,6.0", "49.8,0,NaN");
        let err = parse_csv(&text, "t.csv", 1).unwrap_err().to_string();
        assert_eq!(
            err,
            "t.csv:6: column `/actor1/velocity_data` (column 5): \"NaN\" is not a finite number"
        );
    }

    #[test]
    fn missing_column_is_named() {
        let err = parse_csv("time,x\n1,2\n", "t.csv", 1)
            .unwrap_err()
            .to_string();
        assert!(err.contains("no `/actor1/velocity_data` column"), "{err}");
    }

    #[test]
    fn names_of_the_paper_files() {
        let n = drive_name("stop_10green_40red").unwrap();
        assert_eq!((n.driver, n.config.as_str()), ("non-adaptive", "10/40"));
        assert!(drive_name("other").is_none());
    }
}
