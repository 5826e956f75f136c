//! The vehicle node's logic: localise on the lane from odometry, keep the
//! last SPaT with its age, run the driver, and turn its acceleration and
//! pure pursuit into a velocity command (`Twist`) for the car.

use waypoints::{Enu, LaneRoute, Tracker};

use crate::driver::Driver;
use crate::dynamics::{pure_pursuit, Pose};
use crate::params::Limits;
use crate::perception::{Command, LineSlot, Perception, StopAhead};
use crate::signal::{LightInput, LightMode, Signal, HELD_RED};

/// The last SPaT a car received: each group's light, and when it was
/// sent (its stamp on the car's clock: a light is aged from when it was
/// true, not from when it arrived, so latency is not read as time left).
#[derive(Debug, Clone, PartialEq)]
pub struct HeardSpat {
    pub groups: Vec<(String, Signal)>,
    pub stamp_s: f64,
    pub phase_count: u64,
    /// The RSU had an edit waiting for the next phase boundary.
    pub plan_pending: bool,
    /// The car's slot in its approach's queue, if the RSU gave one.
    pub slot: Option<HeardSlot>,
}

/// A car's place in its approach's queue as a SPaT carried it: before
/// the stop line of `group`, where the RSU saw it `distance_m` before the
/// line (at the SPaT's stamp); its slot, and where the cars about it were.
#[derive(Debug, Clone, PartialEq)]
pub struct HeardSlot {
    pub group: String,
    pub distance_m: f64,
    pub slot: Option<LineSlot>,
    /// The car just ahead of it in the queue: its distance to the line
    /// and speed (m, m/s).
    pub ahead: Option<(f64, f64)>,
    /// For the queue's first car: the queue's last one (on a loop with one
    /// line, the car that crossed last: the one ahead of it, a lap on).
    pub last: Option<(f64, f64)>,
}

/// A place is the car's for the line it approaches only if the RSU saw it
/// within this of where the car is (reckoned to now), m: one given as the
/// car crossed is not for the next lap's line.
pub const SLOT_MATCH_M: f64 = 10.0;

impl HeardSpat {
    /// The car's place for group `group`'s line `to_stop_m` ahead at `t_s`,
    /// going `v_mps`: the RSU's distance at the stamp, less what the car
    /// went since, within [`SLOT_MATCH_M`].
    #[must_use]
    pub fn place_for(
        &self,
        group: &str,
        to_stop_m: f64,
        v_mps: f64,
        t_s: f64,
    ) -> Option<&HeardSlot> {
        let h = self.slot.as_ref().filter(|h| h.group == group)?;
        let since = (t_s - self.stamp_s).max(0.0) * v_mps.max(0.0);
        ((h.distance_m - since - to_stop_m).abs() <= SLOT_MATCH_M).then_some(h)
    }
}

impl HeardSlot {
    /// The car ahead as the queue shows it, for a car `to_stop_m` before
    /// the line now and `length_m` long; `wrap_m`: the lap's length, on a
    /// loop whose one line this is. The leader is where the RSU saw it,
    /// not reckoned on: the gap is never larger than it was.
    #[must_use]
    pub fn leader(
        &self,
        to_stop_m: f64,
        length_m: f64,
        wrap_m: Option<f64>,
    ) -> Option<crate::following::Leader> {
        let (d, v) = match (self.ahead, self.last, wrap_m) {
            (Some(a), _, _) => a,
            (None, Some((d, v)), Some(lap)) => (d - lap, v),
            _ => return None,
        };
        let gap = to_stop_m - d - length_m;
        // Behind this car (a stale place): no leader.
        (gap > -length_m).then_some(crate::following::Leader {
            gap_m: gap.max(0.0),
            v_mps: v,
            standing: v < 0.1,
        })
    }
}

fn light_state(s: v2x::spatem::LightState) -> rsu::LightState {
    match s {
        v2x::spatem::LightState::Red => rsu::LightState::Red,
        v2x::spatem::LightState::Green => rsu::LightState::Green,
        v2x::spatem::LightState::Yellow => rsu::LightState::Yellow,
        v2x::spatem::LightState::Dark => rsu::LightState::Dark,
    }
}

impl HeardSpat {
    /// A SPATEM as a car keeps it, arrived at `arrived_s`: its groups by
    /// their names, stamped when its content was true (or at its arrival,
    /// if its stamp is later); the revision changes with the phase, and a
    /// light that is neither fixed-time nor manual has an edit waiting.
    #[must_use]
    pub fn from_spatem(r: &v2x::spatem::Reading, arrived_s: f64) -> Self {
        let manual = r.intersections.iter().any(|i| i.manual);
        let fixed = r.intersections.iter().all(|i| i.fixed_time);
        Self {
            groups: r
                .intersections
                .iter()
                .flat_map(|i| &i.groups)
                .map(|g| {
                    (
                        g.name.clone(),
                        Signal {
                            state: light_state(g.state),
                            time_left_s: g.time_left_s,
                            next_duration_s: g.next_duration_s,
                            cycle_s: g.cycle_s,
                        },
                    )
                })
                .collect(),
            stamp_s: r.stamp_s.min(arrived_s),
            // The standard's SPATEM carries no per-car queue.
            slot: None,
            phase_count: r.intersections.first().map_or(0, |i| u64::from(i.revision)),
            plan_pending: !manual && !fixed,
        }
    }
}

/// One control step's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Forward speed to drive now, m/s.
    pub speed_mps: f64,
    /// The speed the car last measured (its odometry), m/s: what its
    /// status reports.
    pub measured_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    pub command: Command,
    /// To the next stop point, m.
    pub to_stop_m: Option<f64>,
    /// Age of the last SPaT, s.
    pub spat_age_s: Option<f64>,
    /// How the light was read.
    pub light_mode: LightMode,
}

/// A car's onboard state.
#[derive(Debug, Clone)]
pub struct Onboard {
    pub driver: Driver,
    pub limits: Limits,
    pub spat_timeout_s: f64,
    pub speed_limit_mps: f64,
    pose: Option<Pose>,
    speed_mps: f64,
    tracker: Option<Tracker>,
    spat: Option<HeardSpat>,
    spat_changed: bool,
    /// When the last odometry came (on the car's clock), s.
    odometry_at_s: f64,
    /// The curvature steered last and the light as read last (held
    /// while the odometry is stale).
    kappa: f64,
    light_mode: LightMode,
    /// The speed commanded last: the driver's acceleration is integrated
    /// into it, so the car's speed loop follows a ramp of that slope.
    commanded_mps: Option<f64>,
    /// The operator's all-stop holds ([`rsu::all_stop::Hold`]): brake at
    /// the car's hardest to rest and stay there, whatever the driver says.
    pub all_stop: bool,
}

/// The commanded speed stays within this of the measured speed, m/s: it
/// leads the car by about the drive's response, never by a runaway.
const COMMAND_LEAD_MPS: f64 = 0.5;

/// Odometry that came longer ago than this (s, on the car's clock: six
/// periods of the simulator's 20 Hz) no longer says where the car is.
/// Until then the car reckons on from it at its speed; after, it brakes
/// to a stop until odometry comes again: a car that drove on a stale
/// position would reach a red stop line it believes metres away.
pub const ODOMETRY_TIMEOUT_S: f64 = 0.3;

impl Onboard {
    #[must_use]
    pub fn new(driver: Driver, limits: Limits, speed_limit_mps: f64) -> Self {
        Self {
            driver,
            limits,
            spat_timeout_s: crate::DEFAULT_SPAT_TIMEOUT.as_secs_f64(),
            speed_limit_mps,
            pose: None,
            speed_mps: 0.0,
            tracker: None,
            spat: None,
            spat_changed: false,
            odometry_at_s: f64::NEG_INFINITY,
            kappa: 0.0,
            light_mode: LightMode::Unheard,
            commanded_mps: None,
            all_stop: false,
        }
    }

    /// Odometry: position in the course's plane, heading, speed, and when
    /// it came (on the car's clock), s.
    pub fn on_odometry(&mut self, lane: &LaneRoute, pose: Pose, speed_mps: f64, at_s: f64) {
        if at_s < self.odometry_at_s {
            // Overtaken on the way: the newer one stands.
            return;
        }
        self.odometry_at_s = at_s;
        match &mut self.tracker {
            Some(t) => {
                t.update(lane, pose.position());
            }
            None => self.tracker = Some(Tracker::acquire(lane, pose.position())),
        }
        self.pose = Some(pose);
        self.speed_mps = speed_mps;
    }

    /// A SPaT arrived. One not stamped after the last one kept (a
    /// duplicate, or one overtaken on the way) is dropped: `false`.
    pub fn on_spat(&mut self, spat: HeardSpat) -> bool {
        if self
            .spat
            .as_ref()
            .is_some_and(|s| spat.stamp_s <= s.stamp_s)
        {
            return false;
        }
        self.spat_changed |= self.spat.as_ref().is_none_or(|s| {
            s.phase_count != spat.phase_count || s.plan_pending != spat.plan_pending
        });
        self.spat = Some(spat);
        true
    }

    /// Progress along the lap, m (once localised).
    #[must_use]
    pub fn progress_m(&self) -> Option<f64> {
        self.tracker.map(|t| t.progress_m())
    }

    /// How old the odometry is at `t_s`, s (`None` before the first).
    #[must_use]
    pub fn odometry_age_s(&self, t_s: f64) -> Option<f64> {
        self.pose.map(|_| (t_s - self.odometry_at_s).max(0.0))
    }

    /// The command for now; `None` until the first odometry. With no
    /// odometry for [`ODOMETRY_TIMEOUT_S`], or under the operator's
    /// all-stop, a stop at the car's hardest braking.
    pub fn control(&mut self, lane: &LaneRoute, t_s: f64, dt_s: f64) -> Option<Control> {
        let (pose, tracker) = (self.pose?, self.tracker?);
        let age = self.odometry_age_s(t_s)?;
        if age > ODOMETRY_TIMEOUT_S || self.all_stop {
            return Some(self.stop_blind(lane, tracker.progress_m(), t_s, dt_s));
        }
        // Where the car is now: on from its last odometry at its speed.
        let progress_m = tracker.progress_m() + self.speed_mps * age;
        let next = lane.next_stop_index(progress_m);
        let perception = self.perceive(lane, next, progress_m, t_s);
        let light_mode = perception.light_mode;
        let mut command = self.driver.command(&perception, dt_s, &self.limits);
        // Behind the car ahead in the queue, whatever the driver wants.
        if let Some(l) = &perception.leader {
            let idm = crate::following::Idm::automated(&self.limits);
            let follow = idm.following(self.speed_mps, l, self.limits.max_brake_mps2);
            command.a_mps2 = command.a_mps2.min(follow);
        }
        let speed = self.commanded_speed(command.a_mps2, dt_s);
        let k_max = self.limits.max_curvature();
        let kappa = pure_pursuit(
            lane,
            tracker.segment(),
            tracker.progress_m(),
            &pose,
            speed,
            k_max,
        );
        self.kappa = kappa;
        self.light_mode = light_mode;
        Some(Control {
            speed_mps: speed,
            measured_mps: self.speed_mps,
            yaw_rate: speed * kappa,
            command,
            to_stop_m: next.map(|(_, d)| d),
            spat_age_s: self.spat.as_ref().map(|s| t_s - s.stamp_s),
            light_mode,
        })
    }

    /// What the car knows at `t_s`, `progress_m` along `lane`, the stop
    /// `next` (index, distance) ahead: the light it heard for that stop,
    /// its place in the queue, the clearing ahead.
    fn perceive(
        &mut self,
        lane: &LaneRoute,
        next: Option<(usize, f64)>,
        progress_m: f64,
        t_s: f64,
    ) -> Perception {
        let group = next.map(|(i, _)| lane.stops()[i].signal_group.as_str());
        let (view, conflict_green_s) = self.light_for(group, t_s);
        // A car has no lamp of its own to look at: it sees what it heard
        // (a human in the real lot would look at the lamp).
        let lamp = view.map_or(HELD_RED, |v| v.predicted);
        let (line_slot, leader) = self.in_queue(lane, next, t_s);
        let light_mode = view.map_or(LightMode::Unheard, |v| v.mode);
        Perception {
            t_s,
            v_mps: self.speed_mps,
            stop: next.map(|(i, d)| StopAhead {
                distance_m: d,
                zone_m: lane.stops()[i].zone_m,
            }),
            clearing: crate::perception::clearing(lane, progress_m, self.limits.length_m),
            position_sd_m: 0.0,
            signal: view.and_then(|v| v.signal),
            light_mode,
            predicted: view.map(|v| v.predicted),
            heard_age_s: self.spat.as_ref().map(|h| t_s - h.stamp_s),
            updated: std::mem::take(&mut self.spat_changed),
            lap_m: lane.line.closed().then(|| lane.length_m()),
            lamp,
            speed_limit_mps: self.speed_limit_mps,
            leader,
            route_left_m: None,
            conflict_green_s,
            line_slot,
        }
    }

    /// The speed to command after `a_mps2` for `dt_s`: the acceleration
    /// integrated into the commanded speed (commanding "measured + a·dt"
    /// would brake only dt/τ as hard as asked), kept near the measured.
    fn commanded_speed(&mut self, a_mps2: f64, dt_s: f64) -> f64 {
        let base = self.commanded_mps.unwrap_or(self.speed_mps);
        let speed = (base + a_mps2 * dt_s)
            .clamp(
                self.speed_mps - COMMAND_LEAD_MPS,
                self.speed_mps + COMMAND_LEAD_MPS,
            )
            .max(0.0);
        self.commanded_mps = Some(speed);
        speed
    }
}

impl Onboard {
    /// Its place in the RSU's queue for the stop `next` (index, distance)
    /// of `lane` at `t_s`: its slot, and the car ahead (the node has no
    /// sensor of its own for it).
    fn in_queue(
        &self,
        lane: &LaneRoute,
        next: Option<(usize, f64)>,
        t_s: f64,
    ) -> (Option<LineSlot>, Option<crate::following::Leader>) {
        let (Some(h), Some((i, d))) = (&self.spat, next) else {
            return (None, None);
        };
        let group = &lane.stops()[i].signal_group;
        let Some(place) = h.place_for(group, d, self.speed_mps, t_s) else {
            return (None, None);
        };
        let wrap_m = (lane.line.closed() && lane.stops().len() == 1).then(|| lane.length_m());
        (place.slot, place.leader(d, self.limits.length_m, wrap_m))
    }

    /// The light of `group` as heard, at `t_s`, and how long until a
    /// crossing approach turns green (one RSU, one intersection: the
    /// SPaT's other groups are the other approaches of the car's crossing).
    fn light_for(
        &self,
        group: Option<&str>,
        t_s: f64,
    ) -> (Option<crate::signal::LightView>, Option<f64>) {
        let (Some(h), Some(g)) = (&self.spat, group) else {
            return (None, None);
        };
        let view_of = |s: &Signal| {
            LightInput {
                signal: *s,
                received_at_s: h.stamp_s,
                plan_pending: h.plan_pending,
            }
            .view(t_s, self.spat_timeout_s)
        };
        let view = h
            .groups
            .iter()
            .find(|(n, _)| n == g)
            .map(|(_, s)| view_of(s));
        let conflict = crate::perception::conflict_green_s(
            view.and_then(|v| v.signal).as_ref(),
            h.groups
                .iter()
                .filter(|(n, _)| n != g)
                .map(|(_, s)| view_of(s).signal),
        );
        (view, conflict)
    }

    /// No position to trust: brake at the car's hardest to a stop, on the
    /// curvature steered last.
    fn stop_blind(&mut self, lane: &LaneRoute, progress_m: f64, t_s: f64, dt_s: f64) -> Control {
        let brake = self.limits.max_brake_mps2;
        let base = self.commanded_mps.unwrap_or(self.speed_mps);
        let speed = (base - brake * dt_s).max(0.0);
        self.commanded_mps = Some(speed);
        Control {
            speed_mps: speed,
            measured_mps: self.speed_mps,
            yaw_rate: speed * self.kappa,
            command: Command {
                a_mps2: -brake,
                target_mps: 0.0,
                advisory: crate::perception::Advisory::Stop,
            },
            to_stop_m: lane.next_stop_index(progress_m).map(|(_, d)| d),
            spat_age_s: self.spat.as_ref().map(|s| t_s - s.stamp_s),
            light_mode: self.light_mode,
        }
    }
}

/// Stamps this far from the node's clock are on another clock, s: more
/// than any link's latency or any simulator's hold.
pub const CLOCKS_APART_S: f64 = 30.0;

/// What to say when odometry stamped `stamp_s` arrives at `now_s` on a
/// node that follows `/clock` (`sim_time`) or not: `None` when the two
/// clocks agree (or the message has no stamp). A simulator stamps on its
/// simulated clock, near 0; a car's own stack on the wall clock.
#[must_use]
pub fn clocks_disagree(stamp_s: f64, now_s: f64, sim_time: bool) -> Option<String> {
    let apart = now_s - stamp_s;
    if stamp_s <= 0.0 || !apart.is_finite() || apart.abs() <= CLOCKS_APART_S {
        return None;
    }
    let wall = 1.0e9;
    Some(if !sim_time && stamp_s < wall && now_s >= wall {
        format!("odometry is stamped {stamp_s:.1} s, this node's clock reads {now_s:.1} s: the odometry runs on a simulator's /clock this node does not follow; start it with --sim-time")
    } else if sim_time && stamp_s >= wall && now_s < wall {
        format!("odometry is stamped on the wall clock ({stamp_s:.1} s) and this node follows /clock ({now_s:.1} s): leave out --sim-time on a real car")
    } else {
        format!("odometry is stamped {:.1} s {} this node's clock: the car's computer and this one keep different times; sync them (chrony: the lot chapter)", apart.abs(), if apart > 0.0 { "behind" } else { "ahead of" })
    })
}

/// Where a car at (`x`, `y`) heading (`cos`, `sin`) is, as a pose.
#[must_use]
pub fn pose(x: f64, y: f64, cos: f64, sin: f64) -> Pose {
    Pose::new(Enu::new(x, y), Enu::new(cos, sin))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::Advisory;
    use crate::DriverKind;

    fn car() -> (waypoints::Route, Onboard) {
        let route = waypoints::Route::new(&waypoints::builtin::campus_lot()).expect("route");
        let driver = Driver::new(DriverKind::Glide, 1);
        (route, Onboard::new(driver, Limits::default(), 2.0))
    }

    /// The car at `s_m` along lane 0, at 2 m/s, as odometry stamped `t_s`.
    fn odometry(route: &waypoints::Route, ob: &mut Onboard, s_m: f64, t_s: f64) {
        let lane = &route.lanes()[0];
        let (p, d) = lane.line.pose_at(s_m);
        ob.on_odometry(
            lane,
            pose(p.east_m, p.north_m, d.east_m, d.north_m),
            2.0,
            t_s,
        );
    }

    #[test]
    fn a_car_reckons_on_from_late_odometry_and_stops_on_stale_odometry() {
        let (route, mut ob) = car();
        let lane = &route.lanes()[0];
        let stop_m = lane.stops()[0].stop_m;
        odometry(&route, &mut ob, stop_m - 30.0, 10.0);
        let now = ob.control(lane, 10.0, 0.05).expect("localised");
        let later = ob.control(lane, 10.2, 0.05).expect("localised");
        let (d0, d1) = (
            now.to_stop_m.expect("a stop"),
            later.to_stop_m.expect("a stop"),
        );
        assert!(
            (d0 - d1 - 0.4).abs() < 1e-6,
            "0.2 s on at 2 m/s: {d0} then {d1}"
        );
        assert_ne!(later.command.advisory, Advisory::Stop);
        // Six periods without odometry: it no longer knows where it is.
        let blind = ob.control(lane, 10.35, 0.05).expect("localised");
        assert_eq!(blind.command.advisory, Advisory::Stop);
        assert!(blind.speed_mps < later.speed_mps, "{blind:?}");
        assert_eq!(
            ob.odometry_age_s(10.35).map(|a| a > ODOMETRY_TIMEOUT_S),
            Some(true)
        );
        // An older message overtaken on the way changes nothing.
        odometry(&route, &mut ob, stop_m - 40.0, 9.0);
        assert_eq!(
            ob.control(lane, 10.4, 0.05).map(|c| c.command.advisory),
            Some(Advisory::Stop)
        );
        // Odometry again: it drives on.
        odometry(&route, &mut ob, stop_m - 29.0, 10.4);
        let again = ob.control(lane, 10.4, 0.05).expect("localised");
        assert_ne!(again.command.advisory, Advisory::Stop);
    }

    #[test]
    fn clocks_that_disagree_are_named_with_what_to_add() {
        // A simulator's stamps on a wall-clock node: add --sim-time.
        let sim = clocks_disagree(12.0, 1.798e9, false).expect("named");
        assert!(sim.contains("--sim-time"), "{sim}");
        // A real car's stamps on a node that follows /clock.
        let real = clocks_disagree(1.798e9, 40.0, true).expect("named");
        assert!(real.contains("leave out --sim-time"), "{real}");
        // Two machines a minute apart: chrony.
        let drift = clocks_disagree(1.798e9, 1.798e9 + 60.0, false).expect("named");
        assert!(
            drift.contains("chrony") && drift.contains("60.0 s behind"),
            "{drift}"
        );
        // Agreeing clocks, a late message, no stamp: nothing to say.
        assert_eq!(clocks_disagree(1.798e9, 1.798e9 + 0.2, false), None);
        assert_eq!(clocks_disagree(50.0, 52.0, true), None);
        assert_eq!(clocks_disagree(0.0, 1.798e9, false), None);
        assert_eq!(clocks_disagree(f64::NAN, 1.0, false), None);
    }

    #[test]
    fn under_all_stop_a_car_brakes_to_rest_within_its_braking_distance_and_holds() {
        let (route, mut ob) = car();
        let lane = &route.lanes()[0];
        let stop_m = lane.stops()[0].stop_m;
        let (dt, mut t, mut s) = (0.05, 10.0, stop_m - 60.0);
        odometry(&route, &mut ob, s, t);
        let driving = ob.control(lane, t, dt).expect("localised");
        assert_ne!(driving.command.advisory, Advisory::Stop);
        ob.all_stop = true;
        let v0 = 2.0_f64;
        let (mut v, start) = (v0, s);
        for _ in 0..200 {
            let c = ob.control(lane, t, dt).expect("localised");
            assert_eq!(c.command.advisory, Advisory::Stop);
            // The car follows its command (a perfect speed loop).
            v = c.speed_mps;
            s += v * dt;
            t += dt;
            let lane0 = &route.lanes()[0];
            let (p, d) = lane0.line.pose_at(s);
            ob.on_odometry(lane0, pose(p.east_m, p.north_m, d.east_m, d.north_m), v, t);
        }
        assert_eq!(v, 0.0, "at rest and holding");
        let braking = v0 * v0 / (2.0 * Limits::default().max_brake_mps2) + v0 * dt;
        assert!(s - start <= braking, "{:.2} m > {braking:.2} m", s - start);
        // Released: it drives on.
        ob.all_stop = false;
        let again = ob.control(lane, t, dt).expect("localised");
        assert_ne!(again.command.advisory, Advisory::Stop);
        assert!(again.speed_mps > 0.0, "{again:?}");
    }

    #[test]
    fn a_car_keeps_to_its_place_in_the_queue_behind_the_car_ahead() {
        let (route, mut ob) = car();
        let lane = &route.lanes()[0];
        let stop_m = lane.stops()[0].stop_m;
        let group = lane.stops()[0].signal_group.clone();
        let green = |stamp_s: f64, slot: Option<HeardSlot>| HeardSpat {
            groups: vec![(
                group.clone(),
                Signal {
                    state: rsu::LightState::Green,
                    time_left_s: Some(20.0),
                    next_duration_s: Some(20.0),
                    cycle_s: Some(40.0),
                },
            )],
            stamp_s,
            phase_count: 1,
            plan_pending: false,
            slot,
        };
        let place = |d: f64| HeardSlot {
            group: group.clone(),
            distance_m: d,
            slot: None,
            // A car standing 14 m before the line.
            ahead: Some((14.0, 0.0)),
            last: None,
        };
        // 20 m before the line at 2 m/s, on a long green: alone, it goes.
        odometry(&route, &mut ob, stop_m - 20.0, 10.0);
        assert!(ob.on_spat(green(10.0, None)));
        let free = ob.control(lane, 10.0, 0.05).expect("localised");
        assert!(free.command.a_mps2 >= 0.0, "{free:?}");
        // The RSU's queue has a car standing 3.4 m ahead of its bumper.
        ob.on_spat(green(10.01, Some(place(20.0))));
        let held = ob.control(lane, 10.02, 0.05).expect("localised");
        assert!(held.command.a_mps2 < -1.0, "{held:?}");
        assert!(held.speed_mps < free.speed_mps);
        // A place the RSU saw 30 m from where the car is was another
        // line's (the car crossed since): not its own.
        ob.on_spat(green(10.03, Some(place(50.0))));
        let other = ob.control(lane, 10.04, 0.05).expect("localised");
        assert!(other.command.a_mps2 >= 0.0, "{other:?}");
    }

    #[test]
    fn a_spatem_is_kept_as_the_ros_spat_is() {
        let layout = v2x::spatem::Layout::of(&waypoints::builtin::campus_lot(), 1);
        let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
        let plan = rsu::SignalPlan::fixed(&names, rsu::Mode::FourWay, 25.0, 5.0).expect("plan");
        let at = 1_797_604_927.25;
        let spat = rsu::Controller::new(plan, std::time::Duration::ZERO)
            .snapshot(std::time::Duration::from_secs(7));
        let mut snapshot = spat.v2x();
        let read = |s: &v2x::spatem::Snapshot| {
            let m = v2x::spatem::from_snapshot(s, at, &layout).expect("spatem");
            v2x::spatem::read(&m, at).expect("read")
        };
        // Arrived 0.2 s later: the light is aged from its stamp.
        let heard = HeardSpat::from_spatem(&read(&snapshot), at + 0.2);
        assert!((heard.stamp_s - at).abs() < 1e-3);
        assert!(!heard.plan_pending);
        assert_eq!(heard.phase_count, spat.seq % 128);
        for g in &spat.groups {
            let (_, s) = heard
                .groups
                .iter()
                .find(|(n, _)| *n == g.name)
                .expect("the group");
            assert_eq!(s.state, g.state);
            let left = g.time_left.expect("timed").as_secs_f64();
            assert!((s.time_left_s.expect("timed") - left).abs() <= 0.1 + 1e-9);
            assert!((s.cycle_s.expect("a cycle") - 60.0).abs() < 0.11);
        }
        // An edit waiting for the boundary: the standard's fixed-time bit
        // is cleared, and the car must not predict past it.
        snapshot.plan_pending = true;
        assert!(HeardSpat::from_spatem(&read(&snapshot), at).plan_pending);
        // Manual control holds: nothing pending, nothing timed.
        snapshot.manual = true;
        assert!(!HeardSpat::from_spatem(&read(&snapshot), at).plan_pending);
        // Stamped after its arrival (another clock): taken at its arrival.
        assert_eq!(
            HeardSpat::from_spatem(&read(&snapshot), at - 1.0).stamp_s,
            at - 1.0
        );
    }
}
