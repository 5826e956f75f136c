//! Route queries on a lane: progress by projection onto the polyline, a
//! forward-only tracker, and the distance to the next stop point.
//!
//! Lengths along a lane are haversine sums over its waypoints, as the paper's
//! cars measure them; projection happens in the course's local plane, where
//! the fraction along a 3 m segment is the same to well under a millimetre.

use crate::course::Course;
use crate::geodesy::{Enu, LocalFrame};
use crate::polyline::zone_on;
pub use crate::polyline::{Polyline, Projection};
use crate::validate::{validate, Problem};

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
    use crate::geodesy::LatLon;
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
