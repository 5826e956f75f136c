//! The cars as the RSU sees them on the bus: each one's odometry (a pose
//! in the course's plane and a speed), placed on the lane it drives, and
//! what follows from it: the queue of each approach, the cars heading for
//! its stop line in arrival order, each with its slot
//! ([`crate::queue::slots`]). Pure: the node feeds it odometry and asks
//! for the queues with the lights' greens; times are the RSU's clock, s.
//!
//! Odometry comes from any host on the bus: a message that is not finite,
//! a car on no lane and more cars than [`MAX_CARS`] are refused, and a car
//! not heard of for [`STALE_S`] leaves the queue. A forged car can only
//! make real ones wait for a later green: a car crosses on the light, never
//! on its slot.

use std::collections::BTreeMap;

use waypoints::{Enu, Route, Tracker};

use crate::queue::{
    schedule_approaches, Green, Held, QueueParams, Scheduling, Waiting, MAX_GREENS,
};

/// The most cars the RSU follows at once.
pub const MAX_CARS: usize = 128;
/// A car not heard of for this long is gone, s.
pub const STALE_S: f64 = 2.0;
/// A car farther than this from every lane is on none, m.
pub const MAX_OFFSET_M: f64 = 4.0;
/// A car is on a lane only heading along it: within 60°.
const MIN_HEADING_COS: f64 = 0.5;
/// Faster than this no car of the lot goes: a larger speed is a fault, m/s.
const MAX_SPEED_MPS: f64 = 60.0;

/// Why an odometry message was not taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdometryRefused {
    #[error("odometry of {vehicle:?}: {field} is {value} (not finite, or out of range)")]
    Bad {
        vehicle: String,
        field: &'static str,
        value: f64,
    },
    #[error("odometry of {vehicle:?}: {offset_m:.1} m from the nearest lane heading its way (more than {MAX_OFFSET_M} m): on no lane")]
    OffLanes { vehicle: String, offset_m: f64 },
    #[error("odometry of {vehicle:?}: already following {MAX_CARS} cars")]
    Full { vehicle: String },
}

/// One car's last odometry, on its lane.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Seen {
    lane: usize,
    tracker: Tracker,
    v_mps: f64,
    at_s: f64,
    /// The slot it was given last, kept while it still works.
    held: Held,
}

/// A car in an approach's queue.
#[derive(Debug, Clone, PartialEq)]
pub struct Queued {
    pub vehicle: String,
    pub lane: String,
    /// Along its lane to the stop line now, m.
    pub distance_m: f64,
    pub v_mps: f64,
    /// When it is expected at the line (RSU clock, s), and the least speed
    /// to cross at (0: none); `None`: no green in the horizon takes it.
    pub slot: Option<(f64, f64)>,
}

/// One signal group's queue: its lanes' cars, lane by lane (in the
/// course's order), each lane nearest the line first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Queue {
    pub group: String,
    pub cars: Vec<Queued>,
}

/// The RSU's view of the cars.
#[derive(Debug, Clone, Default)]
pub struct Sightings {
    cars: BTreeMap<String, Seen>,
}

impl Sightings {
    /// Cars followed now.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cars.len()
    }

    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.cars.is_empty()
    }

    /// `vehicle`'s odometry, taken at `at_s`: at `position`, heading
    /// `heading_rad` (from east, counter-clockwise), at `v_mps`. A car on
    /// no lane is forgotten.
    pub fn odometry(
        &mut self,
        route: &Route,
        vehicle: &str,
        (position, heading_rad): (Enu, f64),
        v_mps: f64,
        at_s: f64,
    ) -> Result<(), OdometryRefused> {
        let bad = |field, value| OdometryRefused::Bad {
            vehicle: vehicle.to_owned(),
            field,
            value,
        };
        for (field, value) in [
            ("position.x", position.east_m),
            ("position.y", position.north_m),
            ("heading", heading_rad),
            ("time", at_s),
        ] {
            if !value.is_finite() {
                return Err(bad(field, value));
            }
        }
        if !(v_mps.is_finite() && v_mps.abs() <= MAX_SPEED_MPS) {
            return Err(bad("twist.linear.x", v_mps));
        }
        if !self.cars.contains_key(vehicle) && self.cars.len() >= MAX_CARS {
            return Err(OdometryRefused::Full {
                vehicle: vehicle.to_owned(),
            });
        }
        let heading = Enu::new(heading_rad.cos(), heading_rad.sin());
        let kept = self.cars.get(vehicle).and_then(|s| {
            let lane = &route.lanes()[s.lane];
            let mut t = s.tracker;
            t.update(lane, position);
            (t.offset_m() <= MAX_OFFSET_M && along(lane, t.progress_m(), heading))
                .then_some((s.lane, t))
        });
        let Some((lane, tracker)) = kept.or_else(|| place(route, position, heading)) else {
            let offset_m = nearest_offset(route, position);
            self.cars.remove(vehicle);
            return Err(OdometryRefused::OffLanes {
                vehicle: vehicle.to_owned(),
                offset_m,
            });
        };
        let old = self.cars.get(vehicle).filter(|s| s.lane == lane);
        let seen = Seen {
            lane,
            tracker,
            v_mps: v_mps.max(0.0),
            at_s,
            held: old.map_or_else(Held::default, |s| s.held),
        };
        self.cars.insert(vehicle.to_owned(), seen);
        Ok(())
    }

    /// The queues at `t_s` of the groups of `greens` (each group's green
    /// windows from `t_s` on), slots spaced by `p` (`conflicting`: some
    /// approaches' greens exclude others', a car must clear the zone). A
    /// car's distance is reckoned on from its last odometry at its speed.
    /// Cars not heard of for [`STALE_S`] are dropped first.
    pub fn queues(
        &mut self,
        route: &Route,
        greens: &[(String, Vec<Green>)],
        (p, conflicting): (&QueueParams, bool),
        t_s: f64,
    ) -> Vec<Queue> {
        self.cars.retain(|_, s| t_s - s.at_s <= STALE_S);
        // Every car before a line whose group has greens; `car` indexes
        // `names`.
        let mut names: Vec<&str> = Vec::new();
        let mut groups: Vec<usize> = Vec::new();
        let mut waiting: Vec<Waiting> = Vec::new();
        for (name, s) in &self.cars {
            let lane = &route.lanes()[s.lane];
            let ahead = s.v_mps * (t_s - s.at_s).clamp(0.0, STALE_S);
            let Some((stop, d)) = lane.next_stop_index(s.tracker.progress_m() + ahead) else {
                continue;
            };
            let group = &lane.stops()[stop].signal_group;
            if let Some(g) = greens.iter().position(|(n, _)| n == group) {
                waiting.push(Waiting {
                    lane: s.lane,
                    stop,
                    distance_m: d,
                    v_mps: s.v_mps,
                    held: s.held,
                    car: names.len(),
                });
                names.push(name);
                groups.push(g);
            }
        }
        let scheduling = Scheduling {
            params: p,
            car_length_m: crate::queue::CAR_LENGTH_M,
            conflicting,
            t_s,
        };
        let placed = schedule_approaches(&mut waiting, &scheduling, |first, out| {
            out.extend_from_slice(&greens[groups[first.car]].1);
            Some(route.lanes()[first.lane].stops()[first.stop].zone_m)
        });
        let mut out: Vec<Queue> = greens
            .iter()
            .map(|(g, _)| Queue {
                group: g.clone(),
                cars: Vec::new(),
            })
            .collect();
        let mut updates: Vec<(String, Held)> = Vec::new();
        for q in placed {
            let name = names[q.car.car];
            out[groups[q.car.car]].cars.push(Queued {
                vehicle: name.to_owned(),
                lane: route.lanes()[q.car.lane].name.clone(),
                distance_m: q.car.distance_m,
                v_mps: self.cars[name].v_mps,
                slot: q
                    .slot
                    .map(|s| (s.at_s, if s.at_speed { q.launch_mps } else { 0.0 })),
            });
            updates.push((name.to_owned(), q.held));
        }
        for (name, held) in updates {
            if let Some(s) = self.cars.get_mut(&name) {
                s.held = held;
            }
        }
        out
    }
}

/// Whether a car heading `heading` drives along `lane` at `s_m`.
fn along(lane: &waypoints::LaneRoute, s_m: f64, heading: Enu) -> bool {
    let (_, d) = lane.line.pose_at(s_m);
    d.east_m * heading.east_m + d.north_m * heading.north_m >= MIN_HEADING_COS
}

/// The lane a car at `p` heading `heading` drives: the nearest that runs
/// its way, within [`MAX_OFFSET_M`].
fn place(route: &Route, p: Enu, heading: Enu) -> Option<(usize, Tracker)> {
    route
        .lanes()
        .iter()
        .enumerate()
        .map(|(i, lane)| (i, Tracker::acquire(lane, p)))
        .filter(|(i, t)| {
            t.offset_m() <= MAX_OFFSET_M && along(&route.lanes()[*i], t.progress_m(), heading)
        })
        .min_by(|a, b| a.1.offset_m().total_cmp(&b.1.offset_m()))
}

/// How far `p` is from the nearest lane, m.
fn nearest_offset(route: &Route, p: Enu) -> f64 {
    route
        .lanes()
        .iter()
        .map(|l| Tracker::acquire(l, p).offset_m())
        .fold(f64::INFINITY, f64::min)
}

/// Each group's greens from a SPaT snapshot, s from its time: a light
/// with an edit waiting is known only to its boundary's next green.
#[must_use]
pub fn greens_of(spat: &crate::Spat) -> Vec<(String, Vec<Green>)> {
    let cycle = spat
        .cycle
        .filter(|_| !spat.plan_pending)
        .map(|c| c.as_secs_f64());
    spat.groups
        .iter()
        .map(|g| {
            let mut w = [Green {
                open_s: 0.0,
                close_s: 0.0,
            }; MAX_GREENS];
            let n = crate::queue::greens(
                g.state,
                g.time_left.map(|d| d.as_secs_f64()),
                g.next_duration.map(|d| d.as_secs_f64()),
                cycle,
                &mut w,
            );
            (g.name.clone(), w[..n].to_vec())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Controller, Mode, SignalPlan};
    use std::time::Duration;

    fn lot() -> Route {
        Route::new(&waypoints::builtin::campus_lot()).expect("the lot")
    }

    /// Where a car `before_m` before lane `lane`'s first stop is, and its
    /// heading.
    fn at(route: &Route, lane: usize, before_m: f64) -> (Enu, f64) {
        let l = &route.lanes()[lane];
        let (p, d) = l.line.pose_at(l.stops()[0].stop_m - before_m);
        (p, d.north_m.atan2(d.east_m))
    }

    #[test]
    fn three_cars_on_a_lane_queue_in_arrival_order_with_slots_a_headway_apart() {
        let route = lot();
        let mut w = Sightings::default();
        for (name, before) in [("car2", 20.0), ("car1", 6.0), ("car3", 34.0)] {
            w.odometry(&route, name, at(&route, 0, before), 0.0, 10.0)
                .expect("on its lane");
        }
        // A car of the other lane, in the other group's queue.
        w.odometry(&route, "car9", at(&route, 1, 10.0), 2.0, 10.0)
            .expect("on its lane");
        let plan = SignalPlan::fixed(&["northbound", "southbound"], Mode::Crosswalk, 10.0, 40.0)
            .expect("plan");
        let spat = Controller::new(plan, Duration::ZERO).snapshot(Duration::from_secs(12));
        let q = w.queues(
            &route,
            &greens_of(&spat),
            (&QueueParams::automated(2.64), false),
            10.5,
        );
        let group = &route.lanes()[0].stops()[0].signal_group;
        let mine = q.iter().find(|q| &q.group == group).expect("its group");
        let names: Vec<&str> = mine.cars.iter().map(|c| c.vehicle.as_str()).collect();
        assert_eq!(names, ["car1", "car2", "car3"]);
        let slots: Vec<f64> = mine
            .cars
            .iter()
            .map(|c| c.slot.expect("a slot").0)
            .collect();
        for s in slots.windows(2) {
            assert!(s[1] - s[0] >= 1.25 - 1e-9, "{slots:?}");
        }
        // The light is red for 38 s more: no slot before that green.
        assert!(slots[0] >= 10.5 + 38.0, "{slots:?}");
        let other = q.iter().find(|q| &q.group != group).expect("the other");
        assert_eq!(other.cars.len(), 1);
        assert_eq!(other.cars[0].vehicle, "car9");
    }

    #[test]
    fn bad_odometry_is_refused_by_name_and_a_silent_car_leaves_the_queue() {
        let route = lot();
        let mut w = Sightings::default();
        let e = w
            .odometry(&route, "car1", (Enu::new(f64::NAN, 0.0), 0.0), 1.0, 1.0)
            .expect_err("NaN");
        assert!(e.to_string().contains("\"car1\": position.x is NaN"), "{e}");
        let e = w
            .odometry(&route, "car1", at(&route, 0, 10.0), 1e9, 1.0)
            .expect_err("fast");
        assert!(e.to_string().contains("twist.linear.x"), "{e}");
        let e = w
            .odometry(&route, "car1", (Enu::new(5000.0, 5000.0), 0.0), 1.0, 1.0)
            .expect_err("far away");
        assert!(matches!(e, OdometryRefused::OffLanes { .. }), "{e}");
        w.odometry(&route, "car1", at(&route, 0, 10.0), 1.0, 1.0)
            .expect("on its lane");
        assert_eq!(w.len(), 1);
        let _ = w.queues(&route, &[], (&QueueParams::automated(2.64), false), 3.5);
        assert!(w.is_empty(), "silent for 2.5 s: gone");
        for k in 0..MAX_CARS {
            w.odometry(&route, &format!("c{k}"), at(&route, 0, 10.0), 1.0, 4.0)
                .expect("room");
        }
        let e = w
            .odometry(&route, "one-more", at(&route, 0, 10.0), 1.0, 4.0)
            .expect_err("full");
        assert!(matches!(e, OdometryRefused::Full { .. }), "{e}");
    }
}
