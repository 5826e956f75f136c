//! The standard's clocks, from and to seconds on the RSU's clock (Unix
//! time: ROS time, which is the simulator's time in a simulation).
//!
//! - A **time mark** (`TimeMark`, 0..=36001) is tenths of a second within
//!   the current hour: 0 is the top of the hour, 35999 is 0.1 s before the
//!   next one, 36000 marks a leap second and 36001 means "unknown". A
//!   light's end time is sent as a mark, so a receiver reads "the state
//!   ends at 42.7 s past the hour", not "in 5 s": latency on the way does
//!   not shift it. Marks wrap every hour; a receiver takes the instant
//!   nearest its own clock, so any time within half an hour is exact.
//! - **Minute of the year** (`MinuteOfTheYear`, 0..=527039, 527040 is
//!   "unknown") and **`DSecond`** (milliseconds within that minute,
//!   0..=59999) stamp when the message's content was true.

/// A time mark that says "unknown".
pub const MARK_UNKNOWN: u16 = 36001;
/// Tenths of a second in an hour: marks are taken modulo this.
pub const MARKS_PER_HOUR: u16 = 36000;
/// A minute of the year that says "unknown".
pub const MOY_UNKNOWN: u32 = 527_040;

/// Which way a time is rounded to a mark's tenth of a second.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Round {
    /// The earliest mark not after the time (a state's earliest end).
    Down,
    /// The latest mark not before the time (a state's latest end).
    Up,
    Nearest,
}

/// The mark of `t_s` (seconds on the RSU's clock), rounded as asked.
/// `MARK_UNKNOWN` for a time that is not a number.
#[must_use]
pub fn mark(t_s: f64, round: Round) -> u16 {
    if !t_s.is_finite() {
        return MARK_UNKNOWN;
    }
    let tenths = t_s.rem_euclid(3600.0) * 10.0;
    // A time a hair below a tenth (float noise) is that tenth.
    let tenths = match round {
        Round::Down => (tenths + 1e-6).floor(),
        Round::Up => (tenths - 1e-6).ceil(),
        Round::Nearest => tenths.round(),
    };
    (tenths as u32 % u32::from(MARKS_PER_HOUR)) as u16
}

/// Seconds from `now_s` to the instant `mark` names nearest to it (within
/// half an hour either way); `None` for a mark that is not a time (a leap
/// second or unknown).
#[must_use]
pub fn until(mark: u16, now_s: f64) -> Option<f64> {
    if mark >= MARKS_PER_HOUR || !now_s.is_finite() {
        return None;
    }
    let now_tenths = now_s.rem_euclid(3600.0) * 10.0;
    let hour = f64::from(MARKS_PER_HOUR);
    let mut d = (f64::from(mark) - now_tenths).rem_euclid(hour);
    if d >= hour / 2.0 {
        d -= hour;
    }
    Some(d / 10.0)
}

/// Tenths of a second from mark `a` to mark `b`, forward, within an hour.
#[must_use]
pub fn tenths_between(a: u16, b: u16) -> Option<u16> {
    (a < MARKS_PER_HOUR && b < MARKS_PER_HOUR)
        .then(|| ((u32::from(b) + u32::from(MARKS_PER_HOUR) - u32::from(a)) % 36000) as u16)
}

/// Days from 1970-01-01 to the first of January of `year` (proleptic
/// Gregorian).
fn days_to_year(year: i64) -> i64 {
    let y = year - 1;
    365 * (year - 1970) + (y / 4 - y / 100 + y / 400) - (1969 / 4 - 1969 / 100 + 1969 / 400)
}

/// The year `t_s` (Unix seconds) falls in, and the Unix time its first
/// of January began.
fn year_of(t_s: f64) -> (i64, f64) {
    let days = (t_s / 86_400.0).floor() as i64;
    // An estimate, then corrected by at most one either way.
    let mut year = 1970 + days.div_euclid(365);
    while days_to_year(year) > days {
        year -= 1;
    }
    while days_to_year(year + 1) <= days {
        year += 1;
    }
    (year, days_to_year(year) as f64 * 86_400.0)
}

/// The minute of the year and the millisecond within it (`DSecond`) of
/// `t_s`, in UTC; the unknowns for a time that is not a number or before
/// 1970.
#[must_use]
pub fn moy_dsecond(t_s: f64) -> (u32, u16) {
    if !t_s.is_finite() || t_s < 0.0 {
        return (MOY_UNKNOWN, u16::MAX);
    }
    let (_, start) = year_of(t_s);
    let in_year = t_s - start;
    let moy = (in_year / 60.0).floor();
    let ms = ((in_year - moy * 60.0) * 1000.0)
        .floor()
        .clamp(0.0, 59_999.0);
    (moy as u32, ms as u16)
}

/// The instant (Unix seconds) a minute of the year and `DSecond` name, in
/// the year of `near_s` or the one before or after, whichever is nearest
/// (a message sent at New Year's midnight); `None` for the unknowns or a
/// leap second.
#[must_use]
pub fn instant(moy: u32, dsecond: u16, near_s: f64) -> Option<f64> {
    if moy >= MOY_UNKNOWN || dsecond >= 60_000 || !near_s.is_finite() {
        return None;
    }
    let (year, _) = year_of(near_s.max(0.0));
    let within = f64::from(moy) * 60.0 + f64::from(dsecond) / 1000.0;
    (year - 1..=year + 1)
        .map(|y| days_to_year(y) as f64 * 86_400.0 + within)
        .min_by(|a, b| (a - near_s).abs().total_cmp(&(b - near_s).abs()))
}

/// The civil date and time (UTC) of `secs` Unix seconds: year, month,
/// day, hour, minute, second (the civil-from-days algorithm of H. Hinnant,
/// "chrono-Compatible Low-Level Date Algorithms").
#[must_use]
pub fn civil(secs: i64) -> (i64, u32, u32, u32, u32, u32) {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    let rem = rem as u32;
    (y, m, d, rem / 3600, rem % 3600 / 60, rem % 60)
}

/// `2026-12-18 14:42:07 UTC` for Unix seconds `t_s` (cut to the second).
#[must_use]
pub fn utc(t_s: f64) -> String {
    if !t_s.is_finite() {
        return "no time".to_owned();
    }
    let (y, m, d, h, mi, s) = civil(t_s.floor() as i64);
    format!("{y:04}-{m:02}-{d:02} {h:02}:{mi:02}:{s:02} UTC")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates_are_utcs() {
        assert_eq!(utc(1_797_604_927.25), "2026-12-18 14:42:07 UTC");
        assert_eq!(utc(0.0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400.0), "2000-02-29 00:00:00 UTC");
    }

    /// 2026-12-18 14:42:07.25 UTC.
    const T: f64 = 1_797_604_927.25;

    #[test]
    fn a_mark_is_tenths_within_the_hour() {
        // 42 min 7.25 s past the hour.
        assert_eq!(mark(T, Round::Down), 25_272);
        assert_eq!(mark(T, Round::Up), 25_273);
        assert_eq!(mark(T, Round::Nearest), 25_273);
        assert_eq!(mark(3600.0 * 5.0, Round::Down), 0);
        // 0.05 s before the hour rounds up to the next hour's 0.
        assert_eq!(mark(3599.95, Round::Up), 0);
        assert_eq!(mark(f64::NAN, Round::Up), MARK_UNKNOWN);
        assert_eq!(mark(12.3, Round::Down), 123);
    }

    #[test]
    fn until_takes_the_nearest_instant_across_the_hour() {
        assert_eq!(until(25_322, T).map(|s| (s * 100.0).round()), Some(495.0));
        // A mark just past the top of the hour, from just before it.
        let before = 3600.0 * 7.0 - 2.0;
        assert_eq!(until(30, before).map(|s| (s * 10.0).round()), Some(50.0));
        // A mark just before the hour, from just after: in the past.
        assert_eq!(
            until(35_990, 3600.0 * 7.0 + 1.0).map(|s| (s * 10.0).round()),
            Some(-20.0)
        );
        assert_eq!(until(MARK_UNKNOWN, T), None);
        assert_eq!(until(36_000, T), None);
    }

    #[test]
    fn tenths_between_marks_wrap_forward() {
        assert_eq!(tenths_between(100, 350), Some(250));
        assert_eq!(tenths_between(35_900, 100), Some(200));
        assert_eq!(tenths_between(MARK_UNKNOWN, 100), None);
    }

    #[test]
    fn minute_of_the_year_and_back() {
        // 2026 began at 1_767_225_600; 351 days and 14:42 later is T.
        let (moy, ms) = moy_dsecond(T);
        assert_eq!(moy, 351 * 1440 + 14 * 60 + 42);
        assert_eq!(ms, 7_250);
        assert_eq!(instant(moy, ms, T + 30.0), Some(T));
        // Sent just before New Year, read just after.
        let eve = 1_798_761_599.5; // 2026-12-31 23:59:59.5
        let (m, d) = moy_dsecond(eve);
        assert_eq!(instant(m, d, eve + 1.0), Some(eve));
        assert_eq!(instant(MOY_UNKNOWN, 0, T), None);
        assert_eq!(instant(moy, 60_000, T), None);
        assert_eq!(moy_dsecond(f64::NAN), (MOY_UNKNOWN, u16::MAX));
    }

    #[test]
    fn years_begin_where_the_calendar_says() {
        assert_eq!(year_of(0.0), (1970, 0.0));
        assert_eq!(year_of(951_782_400.0).0, 2000); // 2000-02-29
        assert_eq!(year_of(1_767_225_600.0), (2026, 1_767_225_600.0));
        assert_eq!(year_of(1_767_225_599.0).0, 2025);
    }

    proptest::proptest! {
        #[test]
        fn marks_read_back_within_a_tenth(t in 0.0f64..4.0e9, ahead in -1700.0f64..1700.0) {
            let m = mark(t + ahead, Round::Nearest);
            let back = until(m, t).unwrap_or(f64::NAN);
            proptest::prop_assert!((back - ahead).abs() <= 0.051, "{back} vs {ahead}");
        }

        #[test]
        fn stamps_read_back_to_the_millisecond(t in 0.0f64..4.0e9, late in 0.0f64..600.0) {
            let (m, d) = moy_dsecond(t);
            let back = instant(m, d, t + late).unwrap_or(f64::NAN);
            proptest::prop_assert!((back - t).abs() < 0.0011 && back <= t + 1e-6);
        }
    }
}
