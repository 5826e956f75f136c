//! The judging rule: a car's progress as the simulator judges it from its
//! true motion (the next stop ahead, red-light entries, the end of its
//! laps and the fair end of run). One rule for the world here, the
//! simulator node ([`crate::plant::Fleet`]) and the station's sessions.

use waypoints::{LaneRoute, Tracker};

/// A car's progress as the simulator judges it from its true motion: the
/// distance since its start, the next stop ahead, entries into a crossing
/// zone while its lamp is not green, and the end of its laps. One rule for
/// every simulator: [`World`] and the simulator node ([`crate::plant::Fleet`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    start_odometer_m: f64,
    /// The next stop ahead (stop index, distance m) at the end of the last step.
    to_stop: Option<(usize, f64)>,
    /// Laps to drive on a loop (0: never done); an open lane's run is to
    /// its end, whatever the count.
    laps: f64,
    /// The lane is open: the run ends at its last waypoint, where the car
    /// leaves the world.
    open: bool,
    /// When it finished its laps, s (the paper's end of run: at the stop
    /// line, before any wait there).
    pub finished_at_s: Option<f64>,
    /// Odometer past which the run ends after the laps: out of the crossing
    /// zone it was in, or of the one just ahead (see [`Progress::advance`]).
    clear_odometer_m: Option<f64>,
    /// When it had cleared that zone, s: the fair end of run (a car that
    /// waits at a red after its last lap pays for the wait).
    pub cleared_at_s: Option<f64>,
    /// Entries into a crossing zone while its lamp was not green.
    pub red_light_violations: u32,
}

/// After its last lap, a car whose next stop point is this close ahead
/// still has that crossing to make before its run ends, m: the stop-line
/// rule's horizon, which takes in every car of a platoon queued at it.
pub const FAIR_END_REACH_M: f64 = 60.0;

/// A car this close to an open lane's last waypoint has reached it, m.
pub const END_REACHED_M: f64 = 1e-6;

/// What one step did, as [`Progress::advance`] saw it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stepped {
    /// It entered a crossing zone while the lamp was not green.
    pub entered_on_red: bool,
    /// It finished its last lap in this step.
    pub finished: bool,
}

impl Progress {
    /// A car whose tracker is at its start.
    #[must_use]
    pub fn new(lane: &LaneRoute, tracker: &Tracker, laps: f64) -> Self {
        Self {
            start_odometer_m: tracker.odometer_m(lane),
            to_stop: lane.next_stop_index(tracker.progress_m()),
            laps,
            open: !lane.line.closed(),
            finished_at_s: None,
            clear_odometer_m: None,
            cleared_at_s: None,
            red_light_violations: 0,
        }
    }

    /// The next stop ahead: (stop index, distance m).
    #[must_use]
    pub fn to_stop(&self) -> Option<(usize, f64)> {
        self.to_stop
    }

    /// Distance driven since the start, m.
    #[must_use]
    pub fn distance_m(&self, lane: &LaneRoute, tracker: &Tracker) -> f64 {
        tracker.odometer_m(lane) - self.start_odometer_m
    }

    /// It has driven its laps (it may still have a zone to clear).
    #[must_use]
    pub fn finished(&self) -> bool {
        self.finished_at_s.is_some()
    }

    /// Its run is over: laps driven and the crossing after them cleared
    /// (on an open lane: its end reached).
    #[must_use]
    pub fn done(&self) -> bool {
        self.cleared_at_s.is_some()
    }

    /// Its run has an end: laps to drive, or an open lane's end.
    #[must_use]
    pub fn has_end(&self) -> bool {
        self.open || self.laps > 0.0
    }

    /// On an open lane, a car whose front is at `s_m` has reached its end.
    #[must_use]
    pub fn at_lane_end(lane: &LaneRoute, s_m: f64) -> bool {
        !lane.line.closed() && s_m >= lane.length_m() - END_REACHED_M
    }

    /// Judge a step that moved the car from odometer `before_m` to where
    /// `tracker` is now, ending at `t_end_s`; `green(stop)` tells whether
    /// the lamp of the lane's stop number `stop` was green during it.
    ///
    /// The laps end where they began (the experiment starts a metre before
    /// a stop line); the run ends when the car, `length_m` long, has then
    /// cleared the crossing zone it is in, or the one whose stop point is
    /// within [`FAIR_END_REACH_M`] ahead (else at once).
    pub fn advance(
        &mut self,
        lane: &LaneRoute,
        tracker: &Tracker,
        before_m: f64,
        t_end_s: f64,
        length_m: f64,
        green: impl Fn(usize) -> bool,
    ) -> Stepped {
        let after = tracker.odometer_m(lane);
        let mut out = Stepped::default();
        if let Some((stop, d)) = self.to_stop {
            if d >= 0.0 && after - before_m >= d && !green(stop) {
                self.red_light_violations += 1;
                out.entered_on_red = true;
            }
        }
        // Short of the stop it was heading for, it still heads for it
        // (nearly every step: no search). Otherwise the next one; a car
        // that ends the step exactly on a stop point has reached it (judged
        // above): the next stop is the one after.
        let moved = after - before_m;
        self.to_stop = match self.to_stop {
            Some((i, d)) if d - moved > 1e-9 => Some((i, d - moved)),
            _ => {
                let p = tracker.progress_m();
                match lane.next_stop_index(p) {
                    Some((_, d)) if d <= 0.0 => lane.next_stop_index(p + 1e-6),
                    next => next,
                }
            }
        };
        let laps_driven = if self.open {
            // Laps on an open lane mean "to the end".
            Self::at_lane_end(lane, tracker.progress_m())
        } else {
            self.laps > 0.0 && after - self.start_odometer_m >= self.laps * lane.length_m()
        };
        if self.finished_at_s.is_none() && laps_driven {
            self.finished_at_s = Some(t_end_s);
            out.finished = true;
            // At an open lane's end the car leaves the world: nothing to clear.
            self.clear_odometer_m = if self.open {
                None
            } else {
                Self::zone_end(lane, tracker.progress_m(), length_m).map(|d| after + d)
            };
        }
        if self.finished_at_s.is_some() && self.cleared_at_s.is_none() {
            let cleared = self.clear_odometer_m.is_none_or(|end| after >= end);
            if cleared {
                self.cleared_at_s = Some(t_end_s);
            }
        }
        out
    }

    /// The odometer at which the run of a car on `lane`, `length_m` long,
    /// tracked by `tracker` at its start, ends: its laps and the crossing
    /// after them (`None` without laps); on an open lane, its end.
    #[must_use]
    pub fn end_odometer_m(
        &self,
        lane: &LaneRoute,
        tracker: &Tracker,
        length_m: f64,
    ) -> Option<f64> {
        if self.open {
            return Some(self.start_odometer_m + lane.length_m() - tracker.progress_m());
        }
        if self.laps <= 0.0 {
            return None;
        }
        let driven = self.laps * lane.length_m();
        let at = lane.line.wrap_s(tracker.progress_m() + driven);
        Some(self.start_odometer_m + driven + Self::zone_end(lane, at, length_m).unwrap_or(0.0))
    }

    /// How far a car whose front is at `p` must go to clear the zone it is
    /// in or the one just ahead, m; `None` if neither.
    fn zone_end(lane: &LaneRoute, p: f64, length_m: f64) -> Option<f64> {
        let lap = lane.length_m();
        let into = |at: f64, st: &waypoints::route::Stop| {
            if lane.line.closed() {
                (at - st.stop_m).rem_euclid(lap)
            } else {
                at - st.stop_m
            }
        };
        // The rear in a zone: it leaves at the zone's end; the front in
        // one: the rear follows it out, a car length later.
        let inside = lane
            .zone_at(p - length_m)
            .map(|st| st.zone_m - into(p - length_m, st))
            .or_else(|| lane.zone_at(p).map(|st| st.zone_m - into(p, st) + length_m));
        inside.or_else(|| {
            let (i, d) = lane.next_stop_index(p)?;
            (d <= FAIR_END_REACH_M).then(|| d + lane.stops()[i].zone_m + length_m)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use waypoints::Route;

    /// The built-in lot's northbound loop: 75.7 m, its stop point at
    /// 67.25 m, a zone of 8.4 m.
    fn lane() -> LaneRoute {
        let route = Route::new(&waypoints::builtin::campus_lot()).expect("the built-in lot");
        route.lane("northbound").expect("northbound").clone()
    }

    const CAR_M: f64 = 2.7;

    /// Drive from where `tracker` is by `step_m` steps, `steps` of them,
    /// judging each at `dt` s apart with the lamp `green`; the steps'
    /// verdicts.
    fn drive(
        lane: &LaneRoute,
        tracker: &mut Tracker,
        p: &mut Progress,
        (step_m, steps): (f64, usize),
        t0: f64,
        green: &dyn Fn(f64) -> bool,
    ) -> Vec<(f64, Stepped)> {
        (1..=steps)
            .map(|k| {
                let before = tracker.odometer_m(lane);
                let s = lane.line.wrap_s(tracker.progress_m() + step_m);
                tracker.update(lane, lane.line.pose_at(s).0);
                let t = t0 + k as f64 * 0.1;
                (t, p.advance(lane, tracker, before, t, CAR_M, |_| green(t)))
            })
            .collect()
    }

    #[test]
    fn entering_the_zone_on_red_counts_once_and_on_green_never() {
        let lane = lane();
        let stop = lane.stops()[0].stop_m;
        for (green, want) in [(false, 1), (true, 0)] {
            let mut tr = Tracker::at(&lane, stop - 5.0);
            let mut p = Progress::new(&lane, &tr, 0.0);
            assert_eq!(p.to_stop().map(|(i, _)| i), Some(0));
            let d = p.to_stop().map_or(0.0, |(_, d)| d);
            assert!((d - 5.0).abs() < 0.05, "5 m to the line: {d}");
            let steps = drive(&lane, &mut tr, &mut p, (0.5, 20), 0.0, &|_| green);
            assert_eq!(p.red_light_violations, want, "green {green}");
            let entered: Vec<f64> = steps
                .iter()
                .filter(|(_, j)| j.entered_on_red)
                .map(|(t, _)| *t)
                .collect();
            assert_eq!(entered.len(), want as usize);
            // Past the line, the next stop is a lap on.
            let (_, d) = p.to_stop().expect("a loop has a stop ahead");
            assert!(d > lane.length_m() - 10.0, "a lap on: {d}");
        }
    }

    #[test]
    fn a_car_standing_at_the_line_crosses_nothing_until_it_moves() {
        let lane = lane();
        let stop = lane.stops()[0].stop_m;
        let mut tr = Tracker::at(&lane, stop - 0.5);
        let mut p = Progress::new(&lane, &tr, 0.0);
        drive(&lane, &mut tr, &mut p, (0.0, 50), 0.0, &|_| false);
        assert_eq!(p.red_light_violations, 0, "standing on red is no crossing");
        // It pulls away on green.
        drive(&lane, &mut tr, &mut p, (0.5, 4), 5.0, &|_| true);
        assert_eq!(p.red_light_violations, 0);
    }

    #[test]
    fn laps_end_at_the_start_and_the_run_when_the_zone_after_them_is_cleared() {
        let lane = lane();
        let stop = lane.stops()[0].stop_m;
        let zone = lane.stops()[0].zone_m;
        // The experiment's start: a metre before the line.
        let mut tr = Tracker::at(&lane, stop - 1.0);
        let mut p = Progress::new(&lane, &tr, 1.0);
        let lap = lane.length_m();
        let end = p.end_odometer_m(&lane, &tr, CAR_M).expect("a lap count");
        let start = tr.odometer_m(&lane);
        assert!(
            (end - start - (lap + 1.0 + zone + CAR_M)).abs() < 0.05,
            "the lap, then the metre to the line, the zone and the car: {}",
            end - start
        );
        let steps = drive(&lane, &mut tr, &mut p, (0.25, 400), 0.0, &|_| true);
        let finished: Vec<f64> = steps
            .iter()
            .filter(|(_, j)| j.finished)
            .map(|(t, _)| *t)
            .collect();
        assert_eq!(finished.len(), 1, "finished once");
        assert_eq!(p.finished_at_s, Some(finished[0]));
        assert!(p.finished() && p.done());
        let (fin, cleared) = (
            p.finished_at_s.unwrap_or(0.0),
            p.cleared_at_s.unwrap_or(0.0),
        );
        // From the end of the lap to out of the zone: 1 m + zone + car at
        // 0.25 m per 0.1 s.
        let want = (1.0 + zone + CAR_M) / 0.25 * 0.1;
        assert!(
            (cleared - fin - want).abs() <= 0.1 + 1e-9,
            "cleared {:.2} s after the lap (want {want:.2})",
            cleared - fin
        );
        assert!(
            (p.distance_m(&lane, &tr) - 100.0).abs() < 0.05,
            "400 × 0.25 m"
        );
    }

    #[test]
    fn without_laps_a_car_never_finishes() {
        let lane = lane();
        let mut tr = Tracker::at(&lane, 0.0);
        let mut p = Progress::new(&lane, &tr, 0.0);
        assert_eq!(p.end_odometer_m(&lane, &tr, CAR_M), None);
        drive(&lane, &mut tr, &mut p, (0.5, 600), 0.0, &|_| true);
        assert!(!p.finished() && !p.done());
        assert_eq!(p.red_light_violations, 0);
    }

    #[test]
    fn on_an_open_lane_the_run_is_to_its_end_whatever_the_laps() {
        // A straight 150 m lane, one light half way.
        let course = crate::arterial::Arterials {
            length_m: 150.0,
            lights_per_loop: 1,
            ..crate::arterial::Arterials::corridors(1, 1, crate::driver::DriverKind::Glide)
        }
        .course();
        let route = Route::new(&course).expect("a corridor");
        let lane = &route.lanes()[0];
        let len = lane.length_m();
        for laps in [0.0, 1.0, 3.0] {
            let mut tr = Tracker::at(lane, 10.0);
            let mut p = Progress::new(lane, &tr, laps);
            assert!(p.has_end(), "laps {laps}");
            let end = p.end_odometer_m(lane, &tr, CAR_M).expect("the lane's end");
            assert!((end - len).abs() < 1e-6, "to the end: {end} of {len}");
            let steps = drive(lane, &mut tr, &mut p, (0.5, 400), 0.0, &|_| true);
            let at: Vec<f64> = steps
                .iter()
                .filter(|(_, j)| j.finished)
                .map(|(t, _)| *t)
                .collect();
            assert_eq!(at.len(), 1, "laps {laps}: finished once, at the end");
            assert_eq!(p.cleared_at_s, Some(at[0]), "it leaves the world there");
            let want = ((len - 10.0) / 0.5).ceil() * 0.1;
            assert!((at[0] - want).abs() < 0.1 + 1e-9, "{} vs {want}", at[0]);
        }
    }
}
