//! Recording a lane while a student drives: a waypoint every ~3 m of
//! travel, GPS jumps and standing still ignored, the intersection's begin
//! and end marked at the car's position. Pure logic: the console feeds it
//! fixes and journals what it accepts.

use crate::course::{Approach, Course, Intersection, Lane};
use crate::geodesy::{haversine_m, LatLon, LocalFrame};
use crate::kalman::{Gated, Kalman, KalmanConfig};
use crate::validate::{gaps_m, median, validate, Problem};

/// How the recorder decides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecorderConfig {
    /// Travel between waypoints, m.
    pub spacing_m: f64,
    /// A fix implying more than this speed since the last one is a jump, m/s
    /// (a GEM e2 tops out at 11 m/s).
    pub max_speed_mps: f64,
    /// Below this speed the car is standing: GPS wander is not travel, m/s.
    pub standing_mps: f64,
    /// After this many jumps in a row the new place is believed (the
    /// receiver re-acquired), and recording goes on from there.
    pub jumps_to_reanchor: u32,
    /// The statistical gate in front of the speed gate: a fix improbable
    /// under a constant-velocity Kalman filter is refused ([`crate::kalman`]);
    /// `None`: the speed gate alone. Waypoints are the fixes themselves,
    /// never the filter's smoothed estimate (which would cut corners).
    pub filter: Option<KalmanConfig>,
}

impl Default for RecorderConfig {
    fn default() -> Self {
        Self {
            spacing_m: 3.0,
            max_speed_mps: 15.0,
            standing_mps: 0.3,
            jumps_to_reanchor: 5,
            filter: Some(KalmanConfig::default()),
        }
    }
}

/// What became of one fix.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Recorded as waypoint `index`.
    Added(usize),
    /// Less than the spacing from the last waypoint.
    TooClose,
    /// The car is standing still.
    Standing,
    /// Implies an impossible speed: ignored.
    Jump { distance_m: f64 },
    /// Improbable under the GPS filter (Mahalanobis distance² `d2` above
    /// its gate), `distance_m` from where it expected the car: ignored.
    Outlier { distance_m: f64, d2: f64 },
    /// Not a usable coordinate.
    Invalid(String),
}

/// Which end of the crossing zone a mark is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Begin,
    End,
}

/// Spacing statistics of what is recorded so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spacing {
    pub count: usize,
    pub min_m: f64,
    pub median_m: f64,
    pub max_m: f64,
}

/// A lane being recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorder {
    pub lane: String,
    pub config: RecorderConfig,
    points: Vec<LatLon>,
    begin: Option<LatLon>,
    end: Option<LatLon>,
    last_fix: Option<(f64, LatLon)>,
    jumps: u32,
    /// Accepted fixes of the last [`STANDING_WINDOW_S`]: speed over a
    /// second, so GPS noise between two fixes does not look like travel.
    recent: std::collections::VecDeque<(f64, LatLon)>,
    /// The filter and the plane it works in (anchored at the first fix).
    kalman: Option<(LocalFrame, Kalman)>,
}

/// The window over which standing still is judged, s.
pub const STANDING_WINDOW_S: f64 = 1.0;

impl Recorder {
    #[must_use]
    pub fn new(lane: &str, config: RecorderConfig) -> Self {
        Self {
            lane: lane.to_owned(),
            config,
            points: Vec::new(),
            begin: None,
            end: None,
            last_fix: None,
            jumps: 0,
            recent: std::collections::VecDeque::new(),
            kalman: None,
        }
    }

    #[must_use]
    pub fn points(&self) -> &[LatLon] {
        &self.points
    }

    /// The last fix taken as the car's position (for marks).
    #[must_use]
    pub fn position(&self) -> Option<LatLon> {
        self.last_fix.map(|f| f.1)
    }

    /// A GPS fix at time `t_s`.
    pub fn push(&mut self, t_s: f64, fix: LatLon) -> Outcome {
        if let Some(why) = fix.problem() {
            return Outcome::Invalid(why);
        }
        let mut reset = false;
        if let Some(cfg) = self.config.filter {
            let (frame, kf) = self
                .kalman
                .get_or_insert_with(|| (LocalFrame::new(fix), Kalman::new(cfg)));
            let z = frame.to_local(fix);
            let expected = kf.position(t_s);
            match kf.update(t_s, z) {
                Gated::Rejected { d2 } => {
                    let distance_m = expected.map_or(f64::NAN, |e| {
                        (z.east_m - e.east_m).hypot(z.north_m - e.north_m)
                    });
                    return Outcome::Outlier { distance_m, d2 };
                }
                Gated::Reset => reset = true,
                Gated::Started | Gated::Accepted { .. } | Gated::Invalid => {}
            }
        }
        if reset {
            // The filter believed the new place: so does the recorder.
            self.jumps = self.config.jumps_to_reanchor;
            self.recent.clear();
        } else if let Some((t0, last)) = self.last_fix {
            let d = haversine_m(last, fix);
            let dt = (t_s - t0).max(1e-3);
            if d / dt > self.config.max_speed_mps {
                self.jumps += 1;
                if self.jumps < self.config.jumps_to_reanchor {
                    return Outcome::Jump { distance_m: d };
                }
                self.recent.clear();
            }
        }
        let reanchored = self.jumps >= self.config.jumps_to_reanchor;
        self.jumps = 0;
        self.last_fix = Some((t_s, fix));
        while self
            .recent
            .front()
            .is_some_and(|&(t, _)| t < t_s - STANDING_WINDOW_S)
        {
            self.recent.pop_front();
        }
        let standing = self.recent.front().is_some_and(|&(t, p)| {
            t_s - t >= 0.5 * STANDING_WINDOW_S
                && haversine_m(p, fix) / (t_s - t) < self.config.standing_mps
        });
        self.recent.push_back((t_s, fix));
        if standing {
            return Outcome::Standing;
        }
        if reanchored {
            return Outcome::TooClose;
        }
        match self.points.last() {
            Some(&p) if haversine_m(p, fix) < self.config.spacing_m => Outcome::TooClose,
            _ => {
                self.points.push(fix);
                Outcome::Added(self.points.len() - 1)
            }
        }
    }

    /// Restore a waypoint from a journal.
    pub fn restore_point(&mut self, p: LatLon) {
        self.points.push(p);
        self.last_fix = None;
        self.kalman = None;
    }

    /// Mark the crossing zone's begin or end at `at` (the car's position).
    pub fn mark(&mut self, which: Mark, at: LatLon) {
        match which {
            Mark::Begin => self.begin = Some(at),
            Mark::End => self.end = Some(at),
        }
    }

    #[must_use]
    pub fn marks(&self) -> (Option<LatLon>, Option<LatLon>) {
        (self.begin, self.end)
    }

    /// Spacing so far (the closing gap of a loop not included).
    #[must_use]
    pub fn spacing(&self) -> Option<Spacing> {
        let gaps = gaps_m(&self.points, false);
        Some(Spacing {
            count: self.points.len(),
            min_m: gaps.iter().copied().reduce(f64::min)?,
            median_m: median(&gaps)?,
            max_m: gaps.iter().copied().reduce(f64::max)?,
        })
    }

    /// The recording as a one-lane course (validated): a loop if `closed`,
    /// with one intersection if both marks are set.
    pub fn to_course(
        &self,
        name: &str,
        speed_limit_mps: f64,
        closed: bool,
    ) -> Result<Course, Vec<Problem>> {
        let origin = self
            .begin
            .or_else(|| self.points.first().copied())
            .unwrap_or(LatLon::new(0.0, 0.0));
        let intersections = match (self.begin, self.end) {
            (Some(stop), Some(end)) => vec![Intersection {
                id: "intersection".into(),
                approaches: vec![Approach {
                    lane: self.lane.clone(),
                    stop_deg: stop,
                    end_deg: end,
                    signal_group: self.lane.clone(),
                }],
            }],
            _ => Vec::new(),
        };
        let course = Course {
            name: name.to_owned(),
            origin_deg: origin,
            speed_limit_mps,
            lanes: vec![Lane {
                name: self.lane.clone(),
                closed,
                points_deg: self.points.clone(),
            }],
            intersections,
        };
        let problems = validate(&course);
        if problems.is_empty() {
            Ok(course)
        } else {
            Err(problems)
        }
    }
}

/// The first line of a recording journal (the station writes one as a
/// student records, so a crash loses at most the line being written).
pub const JOURNAL_MAGIC: &str = "# intersection-station recording journal v1";

/// One journal line for a waypoint (`P`) or a mark (`B`, `E`).
#[must_use]
pub fn journal_line(tag: char, p: LatLon) -> String {
    format!("{tag} {} {}", p.lat_deg, p.lon_deg)
}

/// Why a journal could not be read back; `line` counts from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JournalError {
    #[error("{file}:1: not a recording journal (expected {JOURNAL_MAGIC:?})")]
    NotAJournal { file: String },
    #[error("{file}:2: expected `lane <name>`")]
    NoLane { file: String },
    #[error("{file}:{line}: {text:?} is not `P|B|E <lat> <lon>`")]
    BadLine {
        file: String,
        line: usize,
        text: String,
    },
    #[error("{file}:{line}: {why}")]
    BadPoint {
        file: String,
        line: usize,
        why: String,
    },
}

/// A journal's text read back into a recorder, and its torn last line
/// (the write a crash interrupted), if any. `source` names it in errors.
pub fn parse_journal(
    text: &str,
    source: &str,
    config: RecorderConfig,
) -> Result<(Recorder, Option<String>), JournalError> {
    let mut lines: Vec<&str> = text.lines().collect();
    let torn = if text.ends_with('\n') {
        None
    } else {
        lines.pop().map(str::to_owned)
    };
    let file = source.to_owned();
    if lines.first() != Some(&JOURNAL_MAGIC) {
        return Err(JournalError::NotAJournal { file });
    }
    let Some(lane) = lines.get(1).and_then(|l| l.strip_prefix("lane ")) else {
        return Err(JournalError::NoLane { file });
    };
    let mut rec = Recorder::new(lane, config);
    for (i, line) in lines.iter().enumerate().skip(2) {
        let bad = || JournalError::BadLine {
            file: file.clone(),
            line: i + 1,
            text: (*line).to_owned(),
        };
        let mut f = line.split_whitespace();
        let (Some(tag), Some(lat), Some(lon), None) = (f.next(), f.next(), f.next(), f.next())
        else {
            return Err(bad());
        };
        let (Ok(lat), Ok(lon)) = (lat.parse(), lon.parse()) else {
            return Err(bad());
        };
        let p = LatLon::new(lat, lon);
        if let Some(why) = p.problem() {
            return Err(JournalError::BadPoint {
                file,
                line: i + 1,
                why,
            });
        }
        match tag {
            "P" => rec.restore_point(p),
            "B" => rec.mark(Mark::Begin, p),
            "E" => rec.mark(Mark::End, p),
            _ => return Err(bad()),
        }
    }
    Ok((rec, torn))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodesy::{Enu, LocalFrame};

    #[test]
    fn a_journal_reads_back_and_junk_is_named_by_line() {
        let p = LatLon::new(42.472, -83.25);
        let text = format!(
            "{JOURNAL_MAGIC}\nlane north\n{}\n{}\nP 42.4",
            journal_line('P', p),
            journal_line('B', p)
        );
        let (rec, torn) = parse_journal(&text, "j", RecorderConfig::default()).unwrap();
        assert_eq!((rec.points(), rec.marks().0), (&[p][..], Some(p)));
        assert_eq!(torn.as_deref(), Some("P 42.4"));
        let err = parse_journal(
            &format!("{JOURNAL_MAGIC}\nlane n\nP 1 2 3\n"),
            "j",
            RecorderConfig::default(),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "j:3: \"P 1 2 3\" is not `P|B|E <lat> <lon>`"
        );
        let err = parse_journal(
            &format!("{JOURNAL_MAGIC}\nlane n\nP 95 2\n"),
            "j",
            RecorderConfig::default(),
        )
        .unwrap_err();
        assert!(err.to_string().starts_with("j:3: "), "{err}");
        assert!(matches!(
            parse_journal("lane n\n", "j", RecorderConfig::default()),
            Err(JournalError::NotAJournal { .. })
        ));
    }

    /// A drive north at 2 m/s, 10 Hz, with ±5 cm noise (the paper's receiver
    /// wandered by millimetres while standing), a 40 m GPS jump
    /// at t = 10 s, and a 10 s stop at t = 20 s.
    #[test]
    fn records_every_three_metres_ignoring_jump_and_stop() {
        let frame = LocalFrame::new(LatLon::new(42.472, -83.25));
        let mut r = Recorder::new("north", RecorderConfig::default());
        let mut outcomes = Vec::new();
        let mut y = 0.0;
        for k in 0..600 {
            let t = f64::from(k) * 0.1;
            let moving = !(20.0..30.0).contains(&t);
            if moving {
                y += 0.2;
            }
            let n = (f64::from(k) * 12.9898).sin() * 43_758.545;
            let noise = ((n - n.floor()) - 0.5) * 0.1;
            let mut p = Enu::new(noise, y + noise);
            if (k == 100) || (k == 101) {
                p.east_m += 40.0;
            }
            outcomes.push(r.push(t, frame.to_geo(p)));
        }
        assert_eq!(
            outcomes
                .iter()
                .filter(|o| matches!(o, Outcome::Jump { .. } | Outcome::Outlier { .. }))
                .count(),
            2
        );
        // The filter saw them first; without it, the speed gate does.
        let mut speed_only = Recorder::new(
            "north",
            RecorderConfig {
                filter: None,
                ..RecorderConfig::default()
            },
        );
        let a = frame.to_geo(Enu::new(0.0, 0.0));
        let far = frame.to_geo(Enu::new(40.0, 0.2));
        assert_eq!(speed_only.push(0.0, a), Outcome::Added(0));
        assert!(matches!(speed_only.push(0.1, far), Outcome::Jump { .. }));
        assert!(
            outcomes.iter().filter(|o| **o == Outcome::Standing).count() > 50,
            "the stop is seen as standing"
        );
        let s = r.spacing().unwrap();
        // 50 s of driving at 2 m/s = 100 m: about 33 waypoints 3 m apart.
        assert!((30..=35).contains(&s.count), "{s:?}");
        assert!(s.min_m >= 3.0 && s.max_m < 4.5, "{s:?}");
        assert!((s.median_m - 3.2).abs() < 0.3, "{s:?}");
        // No waypoint off the straight line (the jump was ignored).
        assert!(r
            .points()
            .iter()
            .all(|&p| frame.to_local(p).east_m.abs() < 1.0));
    }

    #[test]
    fn a_persistent_jump_is_believed_after_a_few_fixes() {
        let mut r = Recorder::new("l", RecorderConfig::default());
        let a = LatLon::new(42.472, -83.25);
        let far = LatLon::new(42.473, -83.25); // 111 m north
        assert_eq!(r.push(0.0, a), Outcome::Added(0));
        for k in 1..5 {
            assert!(matches!(
                r.push(f64::from(k) * 0.1, far),
                Outcome::Jump { .. } | Outcome::Outlier { .. }
            ));
        }
        assert_eq!(
            r.push(0.5, far),
            Outcome::TooClose,
            "re-anchored, not recorded"
        );
        assert_eq!(r.position(), Some(far));
    }

    /// A spike too small for the speed gate (10 m in 1 s at walking pace
    /// reads as 10 m/s, under its 15 m/s) is refused by the filter.
    #[test]
    fn the_filter_refuses_a_spike_the_speed_gate_lets_through() {
        let frame = LocalFrame::new(LatLon::new(42.472, -83.25));
        let drive = |filter| {
            let mut r = Recorder::new(
                "l",
                RecorderConfig {
                    filter,
                    ..RecorderConfig::default()
                },
            );
            let mut out = Vec::new();
            for k in 0..60 {
                let t = f64::from(k);
                let mut p = Enu::new(0.0, 1.5 * t);
                if k == 30 {
                    p.east_m += 10.0;
                }
                out.push(r.push(t, frame.to_geo(p)));
            }
            (out, r)
        };
        let (out, r) = drive(Some(KalmanConfig::default()));
        assert!(
            matches!(out[30], Outcome::Outlier { d2, .. } if d2 > 13.8),
            "{:?}",
            out[30]
        );
        assert!(r
            .points()
            .iter()
            .all(|&p| frame.to_local(p).east_m.abs() < 0.5));
        let (out, r) = drive(None);
        assert!(!matches!(out[30], Outcome::Jump { .. }), "{:?}", out[30]);
        assert!(r.points().iter().any(|&p| frame.to_local(p).east_m > 9.0));
    }

    #[test]
    fn a_marked_loop_becomes_a_valid_course() {
        let frame = LocalFrame::new(LatLon::new(42.472, -83.25));
        let mut r = Recorder::new("loop", RecorderConfig::default());
        let mut t = 0.0;
        for k in 0..200 {
            let a = f64::from(k) / 200.0 * std::f64::consts::TAU;
            t += 0.1;
            r.push(t, frame.to_geo(Enu::new(16.0 * a.cos(), 16.0 * a.sin())));
        }
        r.mark(Mark::Begin, frame.to_geo(Enu::new(16.0, 0.0).rotated(0.5)));
        r.mark(Mark::End, frame.to_geo(Enu::new(16.0, 0.0).rotated(1.0)));
        let course = r.to_course("recorded", 3.0, true).unwrap();
        assert_eq!(course.intersections.len(), 1);
        assert!(
            r.to_course("", 3.0, true).is_err(),
            "an empty name is refused"
        );
    }
}
