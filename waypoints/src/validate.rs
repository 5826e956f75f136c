//! Course validation: every problem found, each naming where it is.
//!
//! Real recordings are uneven: the paper's lanes have gaps from about 1 m to
//! 8 m, and the end of the crossing zone lies a few metres off the nearest
//! waypoint. The limits below accept those and catch what is broken.

use std::collections::HashSet;
use std::fmt;

use crate::course::{Approach, Course};
use crate::geodesy::{haversine_m, LatLon, LocalFrame};
use crate::polyline::{zone_on, Polyline};

/// Two consecutive points closer than this are one point recorded twice.
pub const DUPLICATE_M: f64 = 0.01;
/// A gap longer than this many times the lane's median spacing is a jump
/// (a lost GPS fix or a pasted point), not an uneven recording.
pub const SPACING_JUMP_FACTOR: f64 = 5.0;
/// Gaps up to this length are never jumps, whatever the median.
pub const SPACING_JUMP_FLOOR_M: f64 = 10.0;
/// An intersection point further than this from its lane's polyline is on
/// the wrong lane or mistyped (the paper's lie within 3 m).
pub const MAX_OFFSET_M: f64 = 5.0;
/// Points further than this from the origin distort the local plane.
pub const MAX_FROM_ORIGIN_M: f64 = 20_000.0;
/// Upper bound of a course's speed limit (about 90 mph), m/s.
pub const MAX_SPEED_LIMIT_MPS: f64 = 40.0;
/// A crossing zone longer than this is a mistake in the file, metres.
pub const MAX_ZONE_M: f64 = 60.0;

/// One thing wrong with a course: where (a field path) and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    pub field: String,
    pub message: String,
}

impl Problem {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// Problems on one line, separated by "; " (for a one-line error).
#[must_use]
pub fn describe(problems: &[Problem]) -> String {
    problems
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// The median of the gaps between consecutive points (closing gap included
/// on a loop), metres; `None` with fewer than two points.
#[must_use]
pub fn gaps_m(points: &[LatLon], closed: bool) -> Vec<f64> {
    if points.len() < 2 {
        return Vec::new();
    }
    let n = points.len() - 1 + usize::from(closed);
    (0..n)
        .map(|i| haversine_m(points[i], points[(i + 1) % points.len()]))
        .collect()
}

/// Median of a list (the mean of the middle two for an even count).
#[must_use]
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len().is_multiple_of(2) {
        f64::midpoint(v[m - 1], v[m])
    } else {
        v[m]
    })
}

/// Every problem in the course; empty when it is usable.
#[must_use]
pub fn validate(course: &Course) -> Vec<Problem> {
    let mut out = Vec::new();
    let origin_ok = check_header(course, &mut out);
    let frame = LocalFrame::new(course.origin_deg);
    let lines = check_lanes(course, origin_ok, &frame, &mut out);
    check_intersections(course, &lines, &frame, &mut out);
    out
}

/// The course's own fields: its name, origin, speed limit and that it has
/// lanes. Whether the origin is usable (the geometry checks need it).
fn check_header(course: &Course, out: &mut Vec<Problem>) -> bool {
    if course.name.trim().is_empty() {
        out.push(Problem::new("name", "is empty"));
    }
    let origin_ok = match course.origin_deg.problem() {
        Some(p) => {
            out.push(Problem::new("origin_deg", p));
            false
        }
        None => true,
    };
    let v = course.speed_limit_mps;
    if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED_LIMIT_MPS) {
        out.push(Problem::new(
            "speed_limit_mps",
            format!("{v} is not in (0, {MAX_SPEED_LIMIT_MPS}] m/s"),
        ));
    }
    if course.lanes.is_empty() {
        out.push(Problem::new("lanes", "the course has no lane"));
    }
    origin_ok
}

/// Every lane: its name, its points, its distance from the origin. Each
/// lane's line, where its points and the origin make one.
fn check_lanes(
    course: &Course,
    origin_ok: bool,
    frame: &LocalFrame,
    out: &mut Vec<Problem>,
) -> Vec<Option<Polyline>> {
    let mut names = HashSet::new();
    let mut lines = Vec::new();
    for (li, lane) in course.lanes.iter().enumerate() {
        let at = format!("lane {:?} (lanes[{li}])", lane.name);
        if lane.name.trim().is_empty() {
            out.push(Problem::new(&at, "name is empty"));
        } else if !names.insert(lane.name.as_str()) {
            out.push(Problem::new(&at, "another lane has the same name"));
        }
        let usable = check_points(&at, &lane.points_deg, lane.closed, out);
        if origin_ok && usable {
            if let Some(far) = lane
                .points_deg
                .iter()
                .position(|&p| haversine_m(p, course.origin_deg) > MAX_FROM_ORIGIN_M)
            {
                out.push(Problem::new(
                    format!("{at} point {far}"),
                    format!("is more than {MAX_FROM_ORIGIN_M} m from origin_deg"),
                ));
            }
        }
        // Geometry checks below need finite points in range.
        lines.push(
            (origin_ok && usable)
                .then(|| Polyline::new(frame, &lane.points_deg, lane.closed))
                .flatten(),
        );
    }
    lines
}

/// Every intersection: its id, and each approach against its lane's
/// `lines` (as [`check_lanes`] gave them, in the course's lane order).
fn check_intersections(
    course: &Course,
    lines: &[Option<Polyline>],
    frame: &LocalFrame,
    out: &mut Vec<Problem>,
) {
    let mut ids = HashSet::new();
    for (ii, inter) in course.intersections.iter().enumerate() {
        let at = format!("intersection {:?} (intersections[{ii}])", inter.id);
        if inter.id.trim().is_empty() {
            out.push(Problem::new(&at, "id is empty"));
        } else if !ids.insert(inter.id.as_str()) {
            out.push(Problem::new(&at, "another intersection has the same id"));
        }
        if inter.approaches.is_empty() {
            out.push(Problem::new(&at, "has no approach"));
        }
        for (ai, a) in inter.approaches.iter().enumerate() {
            let at = format!("{at} approach {ai} (lane {:?})", a.lane);
            let line = match course.lanes.iter().position(|l| l.name == a.lane) {
                None => LaneGeometry::Missing,
                Some(li) => lines[li]
                    .as_ref()
                    .map_or(LaneGeometry::Unusable, LaneGeometry::Line),
            };
            check_approach(&at, a, line, frame, out);
        }
    }
}

/// What an approach's lane offers for geometry checks.
#[derive(Clone, Copy)]
enum LaneGeometry<'a> {
    /// The course has no lane of that name.
    Missing,
    /// The lane's points are broken (reported already).
    Unusable,
    Line(&'a Polyline),
}

/// Check one approach against its lane.
fn check_approach(
    at: &str,
    a: &Approach,
    line: LaneGeometry<'_>,
    frame: &LocalFrame,
    out: &mut Vec<Problem>,
) {
    if a.signal_group.trim().is_empty() {
        out.push(Problem::new(format!("{at} signal_group"), "is empty"));
    }
    let mut bad = false;
    for (field, p) in [("stop_deg", a.stop_deg), ("end_deg", a.end_deg)] {
        if let Some(msg) = p.problem() {
            out.push(Problem::new(format!("{at} {field}"), msg));
            bad = true;
        }
    }
    let line = match line {
        LaneGeometry::Missing => {
            out.push(Problem::new(at, "names a lane the course does not have"));
            return;
        }
        LaneGeometry::Line(line) if !bad => line,
        _ => return,
    };
    for (field, p) in [("stop_deg", a.stop_deg), ("end_deg", a.end_deg)] {
        let off = line.project(frame.to_local(p)).offset_m;
        if off > MAX_OFFSET_M {
            out.push(Problem::new(
                format!("{at} {field}"),
                format!(
                    "[{}, {}] is {off:.1} m from the lane (at most {MAX_OFFSET_M} m)",
                    p.lat_deg, p.lon_deg
                ),
            ));
        }
    }
    let (_, zone) = zone_on(line, frame, a.stop_deg, a.end_deg);
    if !(zone > 0.0 && zone <= MAX_ZONE_M) {
        out.push(Problem::new(
            at,
            format!(
                "the crossing zone from stop_deg to end_deg is {zone:.1} m along the lane \
                 (must be in (0, {MAX_ZONE_M}] m, in driving order)"
            ),
        ));
    }
}

/// Check a lane's points; `true` if its geometry can be built (at least two
/// points, all of them finite and in range), whatever else is wrong.
fn check_points(at: &str, points: &[LatLon], closed: bool, out: &mut Vec<Problem>) -> bool {
    if points.len() < 2 {
        out.push(Problem::new(
            format!("{at} points_deg"),
            format!("has {} point(s); a lane needs at least 2", points.len()),
        ));
    }
    let valid: Vec<bool> = points
        .iter()
        .enumerate()
        .map(|(i, p)| match p.problem() {
            Some(msg) => {
                out.push(Problem::new(format!("{at} point {i}"), msg));
                false
            }
            None => true,
        })
        .collect();
    if points.len() < 2 {
        return false;
    }
    // Gaps between consecutive usable points, with the index of the later.
    let n = points.len() - 1 + usize::from(closed);
    let gaps: Vec<(usize, usize, f64)> = (0..n)
        .map(|i| (i, (i + 1) % points.len()))
        .filter(|&(i, j)| valid[i] && valid[j])
        .map(|(i, j)| (i, j, haversine_m(points[i], points[j])))
        .collect();
    for &(i, j, g) in &gaps {
        if g < DUPLICATE_M {
            let what = if j == 0 {
                "the last point repeats the first (closed: true already joins them)".to_owned()
            } else {
                format!("repeats point {i} (consecutive duplicate)")
            };
            out.push(Problem::new(format!("{at} point {j}"), what));
        }
    }
    if gaps.len() >= 3 {
        let lengths: Vec<f64> = gaps.iter().map(|g| g.2).collect();
        let med = median(&lengths).unwrap_or(0.0);
        let limit = (SPACING_JUMP_FACTOR * med).max(SPACING_JUMP_FLOOR_M);
        for &(i, j, g) in &gaps {
            if g > limit {
                out.push(Problem::new(
                    format!("{at} point {j}"),
                    format!("is {g:.1} m from point {i}: a jump beyond {limit:.1} m ({SPACING_JUMP_FACTOR}× the median spacing {med:.2} m)"),
                ));
            }
        }
    }
    valid.iter().all(|&v| v)
}
