//! A lane's geometry: its points in the local plane, the distance along
//! them (haversine sums, as the paper's cars measure), projection onto the
//! segments and poses along it. [`route`](crate::route) builds lanes of it;
//! [`validate`](crate::validate) checks a course's zones with it.

use crate::geodesy::{haversine_m, Enu, LatLon, LocalFrame};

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
