//! Route queries on a lane: progress by projection onto the polyline, a
//! forward-only tracker, and the distance to the next stop point.
//!
//! Lengths along a lane are haversine sums over its waypoints, as the paper's
//! cars measure them; projection happens in the course's local plane, where
//! the fraction along a 3 m segment is the same to well under a millimetre.

use crate::course::Course;
use crate::geodesy::{haversine_m, Enu, LatLon, LocalFrame};
use crate::validate::{validate, Problem};

/// Where a point projects onto a polyline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Index of the segment (from point `segment` to the next one).
    pub segment: usize,
    /// Distance along the polyline from its first point, metres.
    pub s_m: f64,
    /// Distance from the point to the polyline, metres.
    pub offset_m: f64,
}

/// One segment, precomputed for the hot path (projection at every step of
/// every simulated car).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Seg {
    a: Enu,
    d: Enu,
    /// 1 / |d|² (0 for a degenerate segment).
    inv_len2: f64,
    /// Unit direction.
    unit: Enu,
    /// 1 / its length along the lane (`cum_m`'s), 0 if none.
    inv_len_m: f64,
}

/// A lane's geometry: points in the local plane and distances along them.
#[derive(Debug, Clone)]
pub struct Polyline {
    closed: bool,
    points: Vec<Enu>,
    segs: Vec<Seg>,
    /// `cum_m[i]`: distance from point 0 to point i; one more entry than
    /// points on a closed lane (the way back to point 0).
    cum_m: Vec<f64>,
    /// The shortest segment's length, m.
    shortest_m: f64,
}

impl Polyline {
    /// `None` with fewer than two points: there is no segment to follow.
    #[must_use]
    pub fn new(frame: &LocalFrame, points: &[LatLon], closed: bool) -> Option<Self> {
        if points.len() < 2 {
            return None;
        }
        let mut cum_m = Vec::with_capacity(points.len() + 1);
        cum_m.push(0.0);
        let mut total = 0.0;
        let segments = points.len() - 1 + usize::from(closed);
        for i in 0..segments {
            total += haversine_m(points[i], points[(i + 1) % points.len()]);
            cum_m.push(total);
        }
        let local: Vec<Enu> = points.iter().map(|&p| frame.to_local(p)).collect();
        let segs = (0..segments)
            .map(|i| {
                let (a, b) = (local[i], local[(i + 1) % local.len()]);
                let d = Enu::new(b.east_m - a.east_m, b.north_m - a.north_m);
                let len2 = d.east_m * d.east_m + d.north_m * d.north_m;
                let len = len2.sqrt();
                Seg {
                    a,
                    d,
                    inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
                    unit: if len > 0.0 {
                        Enu::new(d.east_m / len, d.north_m / len)
                    } else {
                        Enu::new(1.0, 0.0)
                    },
                    inv_len_m: {
                        let along = cum_m[i + 1] - cum_m[i];
                        if along > 0.0 {
                            1.0 / along
                        } else {
                            0.0
                        }
                    },
                }
            })
            .collect();
        let shortest_m = cum_m
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        Some(Self {
            closed,
            points: local,
            segs,
            cum_m,
            shortest_m,
        })
    }

    /// The shortest of its segments, m (a car that moved less than this
    /// has passed at most one vertex).
    #[must_use]
    pub fn shortest_segment_m(&self) -> f64 {
        self.shortest_m
    }

    #[must_use]
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Total length, metres (including the closing segment of a loop).
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.cum_m.last().copied().unwrap_or(0.0)
    }

    #[must_use]
    pub fn segments(&self) -> usize {
        self.cum_m.len() - 1
    }

    #[must_use]
    pub fn points(&self) -> &[Enu] {
        &self.points
    }

    /// Distance along the lane of waypoint `i`.
    #[must_use]
    pub fn s_of_point(&self, i: usize) -> f64 {
        self.cum_m[i]
    }

    /// Length of segment `i`, metres.
    #[must_use]
    pub fn segment_length_m(&self, i: usize) -> f64 {
        self.cum_m[i + 1] - self.cum_m[i]
    }

    /// The nearest point on the whole polyline (linear in its length).
    #[must_use]
    pub fn project(&self, p: Enu) -> Projection {
        self.nearest_of(p, 0, self.segments())
    }

    /// The nearest point on segments `segment - behind ..= segment + ahead`
    /// (wrapping on a loop, clipped on an open lane): constant time.
    #[must_use]
    pub fn project_window(
        &self,
        p: Enu,
        segment: usize,
        behind: usize,
        ahead: usize,
    ) -> Projection {
        let n = self.segments();
        let segment = segment.min(n - 1);
        let (first, span) = if self.closed {
            // `segment - behind` round the loop, without a division.
            let back = behind.min(n - 1);
            let first = if back <= segment {
                segment - back
            } else {
                segment + n - back
            };
            (first, (behind + ahead + 1).min(n))
        } else {
            let first = segment.saturating_sub(behind);
            (first, (segment + ahead).min(n - 1) - first + 1)
        };
        self.nearest_of(p, first, span)
    }

    /// The nearest point on `span` segments from `first` (wrapping on a
    /// loop); the first of equally near ones. One plain loop: the
    /// simulator asks this of every car at every step.
    fn nearest_of(&self, p: Enu, first: usize, span: usize) -> Projection {
        let n = self.segs.len();
        let (mut best, mut best_t, mut best_d2) = (first, 0.0, f64::INFINITY);
        let mut i = first;
        for _ in 0..span {
            let g = &self.segs[i];
            let (px, py) = (p.east_m - g.a.east_m, p.north_m - g.a.north_m);
            let t = ((px * g.d.east_m + py * g.d.north_m) * g.inv_len2).clamp(0.0, 1.0);
            let (ex, ey) = (px - t * g.d.east_m, py - t * g.d.north_m);
            let d2 = ex * ex + ey * ey;
            if d2 < best_d2 {
                (best, best_t, best_d2) = (i, t, d2);
            }
            i += 1;
            if i == n {
                i = 0;
            }
        }
        Projection {
            segment: best,
            s_m: self.cum_m[best] + best_t * (self.cum_m[best + 1] - self.cum_m[best]),
            offset_m: best_d2.sqrt(),
        }
    }

    /// Wrap a distance along the lane into `[0, length)` on a loop, or clamp
    /// it into `[0, length]` on an open lane.
    #[must_use]
    pub fn wrap_s(&self, s_m: f64) -> f64 {
        let len = self.length_m();
        if self.closed {
            // Nearly always within one lap of the range: skip the division.
            if (0.0..len).contains(&s_m) {
                s_m
            } else if (len..2.0 * len).contains(&s_m) {
                s_m - len
            } else if (-len..0.0).contains(&s_m) {
                s_m + len
            } else {
                s_m.rem_euclid(len)
            }
        } else {
            s_m.clamp(0.0, len)
        }
    }

    /// The segment that holds distance `s_m` (after wrapping).
    #[must_use]
    pub fn segment_at(&self, s_m: f64) -> usize {
        let s = self.wrap_s(s_m);
        let i = self.cum_m.partition_point(|&c| c <= s);
        i.saturating_sub(1).min(self.segments() - 1)
    }

    /// The segment holding `s_m` (already wrapped), searched forward from
    /// `hint`: a step or two when the hint is the caller's last segment.
    #[must_use]
    pub fn segment_from(&self, hint: usize, s_m: f64) -> usize {
        let n = self.segments();
        let mut seg = hint.min(n - 1);
        for _ in 0..n {
            if self.cum_m[seg] <= s_m && s_m < self.cum_m[seg + 1] {
                return seg;
            }
            seg = if seg + 1 == n { 0 } else { seg + 1 };
        }
        self.segment_at(s_m)
    }

    /// The point at distance `s_m` along the lane and the unit direction of
    /// travel there.
    #[must_use]
    pub fn pose_at(&self, s_m: f64) -> (Enu, Enu) {
        self.pose_on(self.segment_at(s_m), s_m)
    }

    /// As [`pose_at`](Self::pose_at), when the caller knows the segment.
    #[must_use]
    pub fn pose_on(&self, segment: usize, s_m: f64) -> (Enu, Enu) {
        let s = self.wrap_s(s_m);
        let g = &self.segs[segment];
        // 0 for a segment of no length: its start.
        let t = ((s - self.cum_m[segment]) * g.inv_len_m).clamp(0.0, 1.0);
        (
            Enu::new(g.a.east_m + t * g.d.east_m, g.a.north_m + t * g.d.north_m),
            g.unit,
        )
    }
}

/// A lane's stop point at one intersection.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// Index into the course's intersections.
    pub intersection: usize,
    pub intersection_id: String,
    pub signal_group: String,
    /// Distance along the lane of the stop point (where the zone begins).
    pub stop_m: f64,
    /// Length of the crossing zone along the lane.
    pub zone_m: f64,
}

/// The next stop point ahead of a position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NextStop<'a> {
    pub stop: &'a Stop,
    /// Distance along the lane from the position to the stop point.
    pub distance_m: f64,
}

/// A lane ready for queries: its polyline and its stops in lane order.
#[derive(Debug, Clone)]
pub struct LaneRoute {
    pub name: String,
    pub line: Polyline,
    stops: Vec<Stop>,
    /// The longest of its zones, m: a position farther than this past the
    /// stop point behind it is in no zone.
    max_zone_m: f64,
}

impl LaneRoute {
    #[must_use]
    pub fn stops(&self) -> &[Stop] {
        &self.stops
    }

    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.line.length_m()
    }

    /// The first stop point at or ahead of `s_m`, wrapping on a loop (so
    /// after the last stop of a lap comes the first of the next). `None` on
    /// an open lane past its last stop, or a lane with no intersection.
    #[must_use]
    pub fn next_stop(&self, s_m: f64) -> Option<NextStop<'_>> {
        self.next_stop_index(s_m).map(|(i, distance_m)| NextStop {
            stop: &self.stops[i],
            distance_m,
        })
    }

    /// As [`next_stop`](Self::next_stop): the index into
    /// [`stops`](Self::stops) and the distance.
    #[must_use]
    pub fn next_stop_index(&self, s_m: f64) -> Option<(usize, f64)> {
        let s = self.line.wrap_s(s_m);
        let i = self.stops.partition_point(|st| st.stop_m < s);
        if let Some(stop) = self.stops.get(i) {
            Some((i, stop.stop_m - s))
        } else if self.line.closed() && !self.stops.is_empty() {
            Some((0, self.stops[0].stop_m + self.length_m() - s))
        } else {
            None
        }
    }

    /// The longest of its crossing zones, m.
    #[must_use]
    pub fn max_zone_m(&self) -> f64 {
        self.max_zone_m
    }

    /// The crossing zone that holds `s_m`, if any.
    #[must_use]
    pub fn zone_at(&self, s_m: f64) -> Option<&Stop> {
        self.zone_index_at(s_m).map(|i| &self.stops[i])
    }

    /// As [`zone_at`](Self::zone_at): the index into
    /// [`stops`](Self::stops). The stop point at or behind `s_m` is found by
    /// bisection; only where zones are long enough to overlap the next
    /// stop are the others looked at.
    #[must_use]
    pub fn zone_index_at(&self, s_m: f64) -> Option<usize> {
        let s = self.line.wrap_s(s_m);
        let len = self.length_m();
        let closed = self.line.closed();
        // How far `s` is past stop `i` (on a loop, from the lap before).
        let into = |i: usize| {
            let d = s - self.stops[i].stop_m;
            if closed && d < 0.0 {
                d + len
            } else {
                d
            }
        };
        let i = self.stops.partition_point(|st| st.stop_m <= s);
        let behind = match i.checked_sub(1) {
            Some(b) => b,
            None if closed && !self.stops.is_empty() => self.stops.len() - 1,
            None => return None,
        };
        let d = into(behind);
        if (0.0..self.stops[behind].zone_m).contains(&d) {
            return Some(behind);
        }
        if d >= self.max_zone_m {
            // Every other stop is farther behind than the longest zone.
            return None;
        }
        (0..self.stops.len()).find(|&k| (0.0..self.stops[k].zone_m).contains(&into(k)))
    }
}

/// A whole course ready for queries.
#[derive(Debug, Clone)]
pub struct Route {
    frame: LocalFrame,
    lanes: Vec<LaneRoute>,
    intersections: Vec<String>,
}

impl Route {
    /// Validate the course and build its routes.
    pub fn new(course: &Course) -> Result<Self, Vec<Problem>> {
        let problems = validate(course);
        if !problems.is_empty() {
            return Err(problems);
        }
        let frame = LocalFrame::new(course.origin_deg);
        let mut lanes: Vec<LaneRoute> = Vec::with_capacity(course.lanes.len());
        for lane in &course.lanes {
            let line = Polyline::new(&frame, &lane.points_deg, lane.closed).ok_or_else(|| {
                vec![Problem::new(
                    format!("lane {:?}", lane.name),
                    "fewer than two points",
                )]
            })?;
            lanes.push(LaneRoute {
                name: lane.name.clone(),
                line,
                stops: Vec::new(),
                max_zone_m: 0.0,
            });
        }
        for (k, inter) in course.intersections.iter().enumerate() {
            for a in &inter.approaches {
                let Some(lane) = lanes.iter_mut().find(|l| l.name == a.lane) else {
                    continue; // validate() has reported it
                };
                let (stop_m, zone_m) = zone_on(&lane.line, &frame, a.stop_deg, a.end_deg);
                lane.stops.push(Stop {
                    intersection: k,
                    intersection_id: inter.id.clone(),
                    signal_group: a.signal_group.clone(),
                    stop_m,
                    zone_m,
                });
            }
        }
        for lane in &mut lanes {
            lane.stops.sort_by(|a, b| a.stop_m.total_cmp(&b.stop_m));
            lane.max_zone_m = lane.stops.iter().map(|s| s.zone_m).fold(0.0, f64::max);
        }
        Ok(Self {
            frame,
            lanes,
            intersections: course.intersections.iter().map(|i| i.id.clone()).collect(),
        })
    }

    #[must_use]
    pub fn frame(&self) -> &LocalFrame {
        &self.frame
    }

    #[must_use]
    pub fn lanes(&self) -> &[LaneRoute] {
        &self.lanes
    }

    #[must_use]
    pub fn lane(&self, name: &str) -> Option<&LaneRoute> {
        self.lanes.iter().find(|l| l.name == name)
    }

    #[must_use]
    pub fn intersection_ids(&self) -> &[String] {
        &self.intersections
    }
}

/// Stop point and zone length along a lane for an approach.
pub(crate) fn zone_on(
    line: &Polyline,
    frame: &LocalFrame,
    stop: LatLon,
    end: LatLon,
) -> (f64, f64) {
    let s0 = line.project(frame.to_local(stop)).s_m;
    let s1 = line.project(frame.to_local(end)).s_m;
    let mut zone = s1 - s0;
    if line.closed() && zone < 0.0 {
        zone += line.length_m();
    }
    (s0, zone)
}

/// Segments the tracker looks behind its current one: GPS noise may put the
/// car a little back, and it must not lose its segment when it does.
pub const TRACK_BEHIND_SEGMENTS: usize = 1;
/// Segments it looks ahead: even at the paper's shortest gaps (1 m) and
/// 10 Hz GPS this covers 30 m/s, yet keeps the far side of a loop out.
pub const TRACK_AHEAD_SEGMENTS: usize = 3;

/// Follows a vehicle along one lane: progress only moves forward, within a
/// window of segments around the last one, so neither GPS noise nor another
/// lane passing nearby makes it jump. Constant time per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracker {
    segment: usize,
    s_m: f64,
    laps: u32,
    offset_m: f64,
}

impl Tracker {
    /// Start tracking at the nearest point of the whole lane.
    #[must_use]
    pub fn acquire(lane: &LaneRoute, p: Enu) -> Self {
        let pr = lane.line.project(p);
        Self {
            segment: pr.segment,
            s_m: lane.line.wrap_s(pr.s_m),
            laps: 0,
            offset_m: pr.offset_m,
        }
    }

    /// Start tracking at a known distance along the lane.
    #[must_use]
    pub fn at(lane: &LaneRoute, s_m: f64) -> Self {
        let s = lane.line.wrap_s(s_m);
        Self {
            segment: lane.line.segment_at(s),
            s_m: s,
            laps: 0,
            offset_m: 0.0,
        }
    }

    // ANCHOR: update
    /// Take a new position. Returns the progress along the lap.
    pub fn update(&mut self, lane: &LaneRoute, p: Enu) -> f64 {
        self.update_within(lane, p, TRACK_BEHIND_SEGMENTS, TRACK_AHEAD_SEGMENTS)
    }

    /// As [`update`](Self::update), looking `behind` and `ahead` segments
    /// around its own (a caller that knows the car's true motion, the
    /// simulator, looks no farther than it could have gone, and not back:
    /// the tracker never moves back anyway).
    pub fn update_within(&mut self, lane: &LaneRoute, p: Enu, behind: usize, ahead: usize) -> f64 {
        let line = &lane.line;
        let pr = line.project_window(p, self.segment, behind, ahead);
        self.offset_m = pr.offset_m;
        let len = line.length_m();
        let mut delta = pr.s_m - self.s_m;
        if line.closed() && delta < -len / 2.0 {
            delta += len;
        } else if line.closed() && delta > len / 2.0 {
            delta -= len;
        }
        if delta > 0.0 {
            let s = line.wrap_s(pr.s_m);
            // Moving forward to a smaller distance is passing the lap's start.
            self.laps += u32::from(s < self.s_m);
            self.s_m = s;
            self.segment = pr.segment;
        }
        self.s_m
    }
    // ANCHOR_END: update

    /// Distance along the lane from its first point, within the lap.
    #[must_use]
    pub fn progress_m(&self) -> f64 {
        self.s_m
    }

    /// Total distance since tracking began on lap 0: laps × length + progress.
    #[must_use]
    pub fn odometer_m(&self, lane: &LaneRoute) -> f64 {
        f64::from(self.laps) * lane.length_m() + self.s_m
    }

    #[must_use]
    pub fn laps(&self) -> u32 {
        self.laps
    }

    /// Distance from the last position to the lane, metres.
    #[must_use]
    pub fn offset_m(&self) -> f64 {
        self.offset_m
    }

    #[must_use]
    pub fn segment(&self) -> usize {
        self.segment
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::{Approach, Intersection, Lane};
    use proptest::prelude::*;

    const ORIGIN: LatLon = LatLon::new(42.472, -83.25);

    /// A square loop of side 30 m, points every 3 m, anticlockwise from
    /// (0, 0), with stops at the given distances (zone 5 m).
    fn square(stops_m: &[f64]) -> Course {
        let frame = LocalFrame::new(ORIGIN);
        let mut pts = Vec::new();
        for side in 0..4 {
            for k in 0..10 {
                let d = 3.0 * f64::from(k);
                let (e, n) = match side {
                    0 => (d, 0.0),
                    1 => (30.0, d),
                    2 => (30.0 - d, 30.0),
                    _ => (0.0, 30.0 - d),
                };
                pts.push(frame.to_geo(Enu::new(e, n)));
            }
        }
        let lane = Lane {
            name: "sq".into(),
            closed: true,
            points_deg: pts,
        };
        let probe = Polyline::new(&frame, &lane.points_deg, true).unwrap();
        let at = |s: f64| frame.to_geo(probe.pose_at(s).0);
        Course {
            name: "square".into(),
            origin_deg: ORIGIN,
            speed_limit_mps: 2.0,
            intersections: stops_m
                .iter()
                .enumerate()
                .map(|(i, &s)| Intersection {
                    id: format!("i{i}"),
                    approaches: vec![Approach {
                        lane: "sq".into(),
                        stop_deg: at(s),
                        end_deg: at(s + 5.0),
                        signal_group: format!("g{i}"),
                    }],
                })
                .collect(),
            lanes: vec![lane],
        }
    }

    #[test]
    fn projection_lands_between_vertices() {
        let route = Route::new(&square(&[])).unwrap();
        let lane = &route.lanes()[0];
        let p = lane.line.project(Enu::new(4.5, 0.7));
        assert!((p.s_m - 4.5).abs() < 0.01, "{p:?}");
        assert!((p.offset_m - 0.7).abs() < 0.01);
        assert!((lane.length_m() - 120.0).abs() < 0.05);
    }

    #[test]
    fn next_stop_wraps_over_several_intersections() {
        let route = Route::new(&square(&[100.0, 20.0, 60.0])).unwrap();
        let lane = &route.lanes()[0];
        let ids: Vec<_> = lane
            .stops()
            .iter()
            .map(|s| s.intersection_id.as_str())
            .collect();
        assert_eq!(ids, ["i1", "i2", "i0"], "sorted along the lane");
        let n = lane.next_stop(10.0).unwrap();
        assert_eq!(
            (
                n.stop.intersection_id.as_str(),
                n.stop.signal_group.as_str()
            ),
            ("i1", "g1")
        );
        assert!((n.distance_m - 10.0).abs() < 0.05);
        let n = lane.next_stop(101.0).unwrap();
        assert_eq!(n.stop.intersection_id, "i1");
        assert!(
            (n.distance_m - (120.0 - 101.0 + 20.0)).abs() < 0.05,
            "{}",
            n.distance_m
        );
        assert_eq!(
            lane.zone_at(62.0).map(|s| s.intersection_id.as_str()),
            Some("i2")
        );
        assert_eq!(lane.zone_at(66.0), None);
    }

    #[test]
    fn zone_that_wraps_past_the_first_point() {
        let route = Route::new(&square(&[118.0])).unwrap();
        let lane = &route.lanes()[0];
        assert!((lane.stops()[0].zone_m - 5.0).abs() < 0.05);
        assert!(
            lane.zone_at(2.0).is_some(),
            "zone runs over the lap's start"
        );
    }

    #[test]
    fn open_lane_has_no_stop_behind_its_end() {
        let mut course = square(&[20.0]);
        course.lanes[0].closed = false;
        let route = Route::new(&course).unwrap();
        let lane = &route.lanes()[0];
        assert!(lane.next_stop(10.0).is_some());
        assert!(lane.next_stop(30.0).is_none());
    }

    #[test]
    fn tracker_ignores_the_far_side_of_the_loop() {
        // A point as near to the far side as to ours must not pull us there.
        let route = Route::new(&square(&[])).unwrap();
        let lane = &route.lanes()[0];
        let mut t = Tracker::at(lane, 3.0);
        t.update(lane, Enu::new(4.0, 14.9));
        assert!((t.progress_m() - 4.0).abs() < 0.01, "{t:?}");
    }

    #[test]
    fn tracker_counts_laps() {
        let route = Route::new(&square(&[])).unwrap();
        let lane = &route.lanes()[0];
        let mut t = Tracker::at(lane, 0.0);
        for k in 1..=500 {
            let (p, _) = lane.line.pose_at(f64::from(k) * 0.5);
            t.update(lane, p);
        }
        assert_eq!(t.laps(), 2);
        assert!(
            (t.odometer_m(lane) - 250.0).abs() < 0.05,
            "{}",
            t.odometer_m(lane)
        );
    }

    proptest! {
        /// The bisection finds a zone wherever a scan of every stop does,
        /// zones overlapping or not, across the loop's seam too.
        #[test]
        fn zone_lookup_agrees_with_a_scan(
            stops in proptest::collection::vec(0.0f64..119.0, 0..6),
            probes in proptest::collection::vec(-130.0f64..250.0, 40),
        ) {
            let route = Route::new(&square(&stops)).unwrap();
            let lane = &route.lanes()[0];
            let len = lane.length_m();
            for s in probes {
                let w = lane.line.wrap_s(s);
                let scan = lane
                    .stops()
                    .iter()
                    .any(|st| (0.0..st.zone_m).contains(&(w - st.stop_m).rem_euclid(len)));
                let found = lane.zone_at(s);
                prop_assert_eq!(found.is_some(), scan, "at {} (wrapped {})", s, w);
                if let Some(st) = found {
                    prop_assert!((0.0..st.zone_m).contains(&(w - st.stop_m).rem_euclid(len)));
                }
            }
        }

        #[test]
        fn tracker_never_moves_back_and_keeps_up(
            noise in proptest::collection::vec((-1.5f64..1.5, -1.5f64..1.5), 400),
            step in 0.05f64..1.5,
        ) {
            let route = Route::new(&square(&[])).unwrap();
            let lane = &route.lanes()[0];
            let mut t = Tracker::at(lane, 0.0);
            let mut last = 0.0;
            for (k, (dx, dy)) in noise.iter().enumerate() {
                let truth = step * (k + 1) as f64;
                let (p, _) = lane.line.pose_at(truth);
                t.update(lane, Enu::new(p.east_m + dx, p.north_m + dy));
                let odo = t.odometer_m(lane);
                prop_assert!(odo >= last, "moved back: {odo} < {last}");
                // Noise of 1.5 m per axis can lead by at most its size (and a
                // corner's shortcut), never by a lap or the far side.
                prop_assert!((odo - truth).abs() < 4.5, "odometer {odo} vs truth {truth}");
                last = odo;
            }
        }
    }
}
