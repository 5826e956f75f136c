//! The world: a course, the RSU's controller and the vehicles, stepped at a
//! fixed rate. Each step is five phases, in this order:
//!
//! 1. **broadcast** ([`World::broadcast`], at the end of the step before):
//!    the lamps now, a SPaT on the air when one is due, what has arrived;
//! 2. **perceive** ([`World::perceive`]): what a car knows (its stop, its
//!    leader, what the radio says, its own position or its estimate);
//! 3. **decide** ([`Vehicle::decide`]): its driver's command under car
//!    following;
//! 4. **integrate** ([`Vehicle::drive`]): its motion over the step;
//! 5. **judge** ([`Vehicle::judge`]): red-light entries, its laps, the zone
//!    it is in; then its senses ([`World::sense`]: its trajectory, a GPS
//!    fix) and, for every car at once, the collision count.

use std::time::Duration;

use rayon::prelude::*;
use rsu::{Controller, LightState, SignalPlan};
use waypoints::{Course, LaneRoute, LocalFrame, Route};

use super::car::{gps_fix, zone_behind, Estimate, Sample, Vehicle};
use super::config::{ns, SimConfig, SimError, VehicleSpec, PARALLEL_MIN_CARS};
use super::radio::{Message, Radio};
use super::traffic::{check_overlaps, follow, Traffic};
use crate::driver::Driver;
use crate::following::Leader;
use crate::params::Limits;
use crate::perception::{Command, Perception, StopAhead};
use crate::signal::{LightMode, LightView, Signal, HELD_GREEN};

/// The world: a course, a light and vehicles.
#[derive(Debug)]
pub struct World {
    cfg: SimConfig,
    route: Route,
    controller: Controller,
    pub vehicles: Vec<Vehicle>,
    step: u64,
    /// The lamps (true light) at this step, per group.
    lamps: Vec<Signal>,
    /// The air between the RSU and the cars.
    radio: Radio,
    /// Plan edits so far.
    revision: u64,
    /// The controller's last answer, when, and its sequence number.
    snap_lamps: Vec<Signal>,
    snap_t_s: f64,
    snap_seq: u64,
    /// The threads that step the cars (`None`: this one).
    pool: Option<rayon::ThreadPool>,
    speed_limit_mps: f64,
    spat_every: u64,
    gps_every: u64,
    /// Leaders, conflicts and collisions.
    traffic: Traffic,
    /// How the RSU spaces the queue's slots (`None`: it sends none: no
    /// car here reads them).
    queue: Option<rsu::queue::QueueParams>,
    /// The RSU's queues: slots, and the greens it gave.
    queues: super::queue::Queues,
}

/// What the radio says at a step, read once for every car.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RadioView {
    /// Per signal group, the light as the cars read it.
    views: Vec<LightView>,
    /// Per signal group, how long until a crossing approach turns green.
    conflicts: Vec<Option<f64>>,
    /// The age of the last message, s.
    age_s: Option<f64>,
    /// The last delivery changed what the light says.
    updated: bool,
    /// Each car's slot at its next stop line, as last heard.
    slots: Option<std::sync::Arc<[Option<crate::perception::LineSlot>]>>,
}

impl World {
    pub fn new(
        course: &Course,
        plan: SignalPlan,
        specs: &[VehicleSpec],
        cfg: SimConfig,
    ) -> Result<Self, SimError> {
        let route =
            Route::new(course).map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
        cfg.check()?;
        let dt_ns = ns(cfg.dt);
        let vehicles = specs
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                Vehicle::new(
                    &route,
                    &plan,
                    spec,
                    cfg.seed ^ 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(i as u64 + 1),
                    &cfg,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        check_overlaps(&route, &vehicles, cfg.limits.length_m)?;
        let traffic = Traffic::new(&route, &plan, &vehicles);
        let offset = Duration::from_secs_f64(cfg.light_offset_s);
        let mut controller = Controller::new(plan, Duration::ZERO);
        controller.advance(offset);
        let spat_every = (ns(cfg.spat_period) / dt_ns).max(1);
        let gps_every = if cfg.gps.rate_hz == 0 {
            0
        } else {
            (1_000_000_000 / u64::from(cfg.gps.rate_hz) / dt_ns).max(1)
        };
        let vmax = cfg
            .max_speed_mps
            .unwrap_or(course.speed_limit_mps)
            .min(cfg.limits.max_speed_mps);
        let queue = vehicles
            .iter()
            .any(|v| matches!(v.driver, Driver::Glide(_)))
            .then(|| super::queue::params(vmax, &cfg.limits));
        let mut world = Self {
            queue,
            queues: super::queue::Queues::default(),
            pool: pool(cfg.threads, vehicles.len()),
            radio: Radio::new(cfg.seed ^ 0x5EED_FA17),
            speed_limit_mps: course.speed_limit_mps,
            cfg,
            route,
            controller,
            vehicles,
            step: 0,
            lamps: Vec::new(),
            revision: 0,
            snap_lamps: Vec::new(),
            snap_t_s: 0.0,
            snap_seq: 0,
            spat_every,
            gps_every,
            traffic,
        };
        world.broadcast(true);
        Ok(world)
    }

    #[must_use]
    pub fn route(&self) -> &Route {
        &self.route
    }

    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }

    /// Simulation time, s.
    #[must_use]
    pub fn t_s(&self) -> f64 {
        self.now().as_secs_f64()
    }

    fn now(&self) -> Duration {
        Duration::from_nanos(self.step * ns(self.cfg.dt))
    }

    fn light_time(&self) -> Duration {
        self.now() + Duration::from_secs_f64(self.cfg.light_offset_s)
    }

    /// Give vehicle `i` another driver (a lesson's advisor, say).
    pub fn set_driver(&mut self, i: usize, driver: Driver) {
        if let Some(v) = self.vehicles.get_mut(i) {
            v.driver = driver;
        }
    }

    /// Ask the light for a new plan (takes effect at the next boundary).
    pub fn edit_plan(&mut self, plan: SignalPlan) -> Result<Duration, rsu::PlanError> {
        let next = plan.clone();
        let at = self.controller.edit(plan, self.light_time())?;
        // Conflicts of both plans hold until the new one takes effect.
        self.traffic.add_conflicts(&next);
        self.revision += 1;
        self.broadcast(true);
        Ok(at)
    }

    /// Phase 1, **broadcast**: the lamps now, and a SPaT on the air if one
    /// is due and the link and the RSU are up; then what has arrived. The
    /// controller is asked at broadcasts and edits (`force`); between them
    /// the lamps are its last answer aged forward (exact for fixed time).
    fn broadcast(&mut self, force: bool) {
        let t = self.t_s();
        let due = self.step.is_multiple_of(self.spat_every);
        if force || due {
            let spat = self.controller.snapshot(self.light_time());
            let cycle = spat.cycle.map(|c| c.as_secs_f64());
            self.snap_lamps.clear();
            self.snap_lamps.extend(
                spat.groups
                    .iter()
                    .map(|g| Signal::from_timing(g).with_cycle(cycle)),
            );
            self.snap_t_s = t;
            self.snap_seq = spat.seq;
        }
        let age = t - self.snap_t_s;
        self.lamps.clear();
        self.lamps
            .extend(self.snap_lamps.iter().map(|l| l.aged(age)));
        let faults = &self.cfg.faults;
        let link_up = !self
            .cfg
            .link_outages_s
            .iter()
            .any(|&(a, b)| (a..b).contains(&t));
        let restarts = faults
            .rsu_restarts_s
            .iter()
            .filter(|&&(at, _)| at <= t)
            .count() as u64;
        let rsu_up = !faults
            .rsu_restarts_s
            .iter()
            .any(|&(at, down)| (at..at + down).contains(&t));
        if due && link_up && rsu_up {
            let conflicting = self.traffic.any_conflict();
            let slots = self.queue.as_ref().map(|p| {
                std::sync::Arc::from(self.queues.update(
                    &self.route,
                    &self.vehicles,
                    &self.lamps,
                    (p, self.cfg.limits.length_m, conflicting),
                    t,
                ))
            });
            let msg = Message {
                sent_s: t,
                arrive_s: t,
                signals: self.lamps.clone(),
                key: (self.snap_seq, self.revision, restarts),
                plan_pending: self.controller.pending().is_some(),
                slots,
            };
            self.radio
                .transmit(msg, faults, self.cfg.spat_period.as_secs_f64());
        }
        self.radio.deliver(t);
    }

    /// Whether vehicle `i` is inside a crossing zone now (true motion).
    #[must_use]
    pub fn in_zone(&self, i: usize) -> bool {
        self.vehicles.get(i).is_some_and(|v| v.zone.is_some())
    }

    /// The intersection (index in the route) whose crossing zone vehicle
    /// `i` is in now (true motion).
    #[must_use]
    pub fn zone_intersection(&self, i: usize) -> Option<usize> {
        let v = self.vehicles.get(i)?;
        let k = v.zone?;
        Some(self.route.lanes()[v.lane].stops()[k].intersection)
    }

    /// Whether every vehicle whose run has an end (a lap count, or an open
    /// lane) has ended it.
    #[must_use]
    pub fn done(&self) -> bool {
        self.vehicles
            .iter()
            .all(|v| !v.progress.has_end() || v.progress.done())
    }

    /// The car ahead of car `i` on its lane at the last step's start.
    #[must_use]
    pub fn leader_of(&self, i: usize) -> Option<Leader> {
        self.traffic.leader(i).map(|(l, _)| l)
    }

    /// Collisions so far, counted once per car in each.
    #[must_use]
    pub fn collisions(&self) -> u32 {
        self.vehicles.iter().map(|v| v.collisions).sum()
    }

    /// Run until every vehicle is done or the time limit.
    pub fn run(&mut self) {
        while !self.done() && self.t_s() < self.cfg.t_max_s {
            self.step();
        }
    }

    /// What the radio says at `t`, read once for every car.
    fn hear(&self, t: f64) -> RadioView {
        let views = self.radio.views(t, self.cfg.spat_timeout.as_secs_f64());
        RadioView {
            conflicts: self.traffic.conflicts_heard(&views),
            views,
            age_s: self.radio.age_s(t),
            updated: self.radio.changed(),
            slots: self.radio.slots(),
        }
    }

    /// Phase 2, **perceive**: what car `i` knows at `t`, and the true lamp
    /// of its next stop's approach.
    #[cfg(test)]
    fn perceive(&self, i: usize, t: f64, heard: &RadioView) -> (Perception, Signal) {
        self.context(t, heard, false).perceive(i, &self.vehicles[i])
    }

    /// What every car's step reads: the world at the step's start.
    #[cfg(test)]
    fn context<'a>(&'a self, t: f64, heard: &'a RadioView, gps_due: bool) -> StepCtx<'a> {
        step_ctx(
            (&self.cfg, &self.route, &self.traffic, &self.lamps),
            heard,
            (t, self.speed_limit_mps),
            gps_due,
        )
    }

    /// One fixed step of every vehicle: the five phases of the module's
    /// head, car by car (on every thread of the pool, each car reading
    /// only the step's start), then what the others read of each, the
    /// collision count and the next broadcast.
    pub fn step(&mut self) {
        let t = self.t_s();
        let heard = self.hear(t);
        let gps_due = (self.cfg.record || self.cfg.gps.localise)
            && self.gps_every > 0
            && self.step.is_multiple_of(self.gps_every);
        let lim = self.cfg.limits;
        self.traffic.find_leaders(&self.route, lim.length_m);
        let ctx = step_ctx(
            (&self.cfg, &self.route, &self.traffic, &self.lamps),
            &heard,
            (t, self.speed_limit_mps),
            gps_due,
        );
        let cars = &mut self.vehicles;
        let run = |base: usize, chunk: &mut [Vehicle]| {
            for (j, veh) in chunk.iter_mut().enumerate() {
                if !veh.progress.done() {
                    ctx.step_car(base + j, veh);
                }
            }
        };
        match &self.pool {
            Some(pool) => {
                let per = cars.len().div_ceil(pool.current_num_threads() * 4).max(1);
                pool.install(|| {
                    cars.par_chunks_mut(per)
                        .enumerate()
                        .for_each(|(c, chunk)| run(c * per, chunk));
                });
            }
            None => run(0, cars),
        }
        for (i, veh) in self.vehicles.iter().enumerate() {
            self.traffic.moved(i, veh, &self.route);
        }
        let groups = self.controller.plan().groups().len();
        self.traffic
            .count_collisions(&self.route, lim.length_m, groups, &mut self.vehicles);
        self.step += 1;
        self.broadcast(false);
    }
}

/// The pool for `threads` (0: one per core) stepping `cars`, if more than
/// one thread is worth it.
fn pool(threads: usize, cars: usize) -> Option<rayon::ThreadPool> {
    let n = match threads {
        0 => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
        n => n,
    };
    if n < 2 || cars < PARALLEL_MIN_CARS {
        return None;
    }
    // A pool that cannot start (no threads left) steps on this thread.
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .thread_name(|i| format!("world-{i}"))
        .build()
        .ok()
}

/// What every car's step reads, borrowed from the world at the step's
/// start (shared by the threads; nothing in it changes during the step).
struct StepCtx<'a> {
    cfg: &'a SimConfig,
    route: &'a Route,
    traffic: &'a Traffic,
    lamps: &'a [Signal],
    heard: &'a RadioView,
    t: f64,
    dt: f64,
    speed_limit_mps: f64,
    gps_due: bool,
    frame: LocalFrame,
    /// The tightest curvature a car can steer, 1/m.
    k_max: f64,
}

fn step_ctx<'a>(
    (cfg, route, traffic, lamps): (&'a SimConfig, &'a Route, &'a Traffic, &'a [Signal]),
    heard: &'a RadioView,
    (t, speed_limit_mps): (f64, f64),
    gps_due: bool,
) -> StepCtx<'a> {
    StepCtx {
        cfg,
        route,
        traffic,
        lamps,
        heard,
        t,
        dt: cfg.dt.as_secs_f64(),
        speed_limit_mps,
        gps_due,
        frame: *route.frame(),
        k_max: cfg.limits.max_curvature(),
    }
}

impl StepCtx<'_> {
    /// Phases 2 to 5 for car `i`, then its senses.
    fn step_car(&self, i: usize, veh: &mut Vehicle) {
        let (t, dt) = (self.t, self.dt);
        let lim = &self.cfg.limits;
        let (perception, lamp) = self.perceive(i, veh);
        let leader = self.traffic.leader(i);
        let lane = &self.route.lanes()[veh.lane];
        let cmd = veh.decide(&perception, leader, dt, lim);
        let before = veh.drive(lane, cmd.a_mps2, (t, dt), lim, self.k_max);
        veh.advance(lane, before, t + dt, lim.length_m, self.lamps);
        self.sense(veh, t + dt, lamp, &cmd);
    }

    /// Phase 2, **perceive**: what car `i` knows now, and the true lamp of
    /// its next stop's approach.
    fn perceive(&self, i: usize, veh: &Vehicle) -> (Perception, Signal) {
        let (t, heard) = (self.t, self.heard);
        let lane = &self.route.lanes()[veh.lane];
        let (next, position_sd_m) = match &veh.estimate {
            Some(e) if self.cfg.gps.localise => e.to_stop(lane, t, veh.tracker.odometer_m(lane)),
            _ => (veh.progress.to_stop(), 0.0),
        };
        let group = next.map(|(i, _)| veh.groups[i]);
        // No stop ahead: nothing to stop for.
        let lamp = group.map_or(HELD_GREEN, |g| self.lamps[g]);
        let read = group.and_then(|g| heard.views.get(g).copied());
        let perception = Perception {
            t_s: t,
            v_mps: veh.lon.v_mps,
            stop: next.map(|(i, d)| StopAhead {
                distance_m: d,
                zone_m: lane.stops()[i].zone_m,
            }),
            clearing: veh.zone.is_some(),
            position_sd_m,
            signal: read.and_then(|r| r.signal),
            light_mode: read.map_or(LightMode::Unheard, |r| r.mode),
            predicted: read.map(|r| r.predicted),
            heard_age_s: heard.age_s,
            updated: heard.updated,
            lap_m: lane.line.closed().then(|| lane.length_m()),
            lamp,
            speed_limit_mps: self.speed_limit_mps,
            leader: self.traffic.leader(i).map(|(l, _)| l),
            route_left_m: veh
                .end_odometer_m
                .map(|end| (end - veh.tracker.odometer_m(lane)).max(0.0)),
            conflict_green_s: group.and_then(|g| heard.conflicts.get(g).copied().flatten()),
            line_slot: heard
                .slots
                .as_ref()
                .and_then(|s| s.get(i).copied().flatten()),
        };
        (perception, lamp)
    }

    /// After the judge: what the car leaves behind at `t_end` (its
    /// trajectory's sample) and senses (a GPS fix when one is due, into
    /// its estimate when it localises).
    fn sense(&self, veh: &mut Vehicle, t_end: f64, lamp: Signal, cmd: &Command) {
        let lane = &self.route.lanes()[veh.lane];
        let record = self.cfg.record;
        if record {
            veh.trajectory.push(Sample {
                t_s: t_end,
                distance_m: veh.progress.distance_m(lane, &veh.tracker),
                v_mps: veh.lon.v_mps,
                a_mps2: veh.lon.a_mps2,
                x_m: veh.pose.x_m,
                y_m: veh.pose.y_m,
                to_stop_m: veh.progress.to_stop().map_or(f64::NAN, |(_, d)| d),
                lamp: lamp.state,
                target_mps: cmd.target_mps,
            });
        }
        if self.gps_due {
            let fix = gps_fix(
                &mut veh.rng,
                &self.cfg.gps,
                &self.frame,
                veh.pose.position(),
                t_end,
            );
            if self.cfg.gps.localise {
                let noise = self.cfg.gps.noise_sd_m;
                let odometer = veh.tracker.odometer_m(lane);
                let e = veh
                    .estimate
                    .get_or_insert_with(|| Box::new(Estimate::new(veh.tracker, noise)));
                e.fix(lane, t_end, self.frame.to_local(fix.position), odometer);
            }
            if record {
                veh.gps.push(fix);
            }
        }
    }
}

impl Vehicle {
    /// Phase 3, **decide**: its driver's command on what it perceives,
    /// under car following behind `leader`.
    pub(super) fn decide(
        &mut self,
        p: &Perception,
        leader: Option<(Leader, Option<f64>)>,
        dt: f64,
        lim: &Limits,
    ) -> Command {
        let mut cmd = self.driver.command(p, dt, lim);
        cmd.a_mps2 = follow(self, leader, p, cmd.a_mps2, lim);
        self.last = Some(cmd);
        self.light_mode = p.light_mode;
        cmd
    }

    /// Phase 5, **judge**: the step from odometer `before_m` to here, ending
    /// at `t_end_s`, by the true `lamps` (red-light entries, its laps), and
    /// the crossing zone it is in now.
    pub(super) fn advance(
        &mut self,
        lane: &LaneRoute,
        before_m: f64,
        t_end_s: f64,
        length_m: f64,
        lamps: &[Signal],
    ) {
        let groups = &self.groups;
        self.progress
            .advance(lane, &self.tracker, before_m, t_end_s, length_m, |stop| {
                lamps[groups[stop]].state == LightState::Green
            });
        self.zone = zone_behind(lane, &self.progress, self.tracker.progress_m(), length_m);
    }
}

#[cfg(test)]
mod tests {
    use rsu::{Mode, SignalPlan};
    use waypoints::builtin::campus_lot;

    use super::*;
    use crate::driver::DriverKind;

    fn world(specs: &[(&str, f64)], cfg: SimConfig) -> World {
        let course = campus_lot();
        let groups = course.signal_groups();
        let groups: Vec<&str> = groups.iter().map(String::as_str).collect();
        let plan = SignalPlan::fixed(&groups, Mode::Crosswalk, 25.0, 25.0).expect("plan");
        let specs: Vec<VehicleSpec> = specs
            .iter()
            .map(|&(name, start_m)| VehicleSpec {
                name: name.into(),
                lane: "northbound".into(),
                driver: DriverKind::Glide,
                start_m,
                start_speed_mps: 0.0,
                laps: 1.0,
            })
            .collect();
        World::new(&course, plan, &specs, cfg).expect("world")
    }

    #[test]
    fn perceive_gives_a_car_its_stop_its_leader_and_the_radio() {
        let mut w = world(&[("rear", 40.0), ("front", 50.0)], SimConfig::default());
        let t = w.t_s();
        let heard = w.hear(t);
        w.traffic.find_leaders(&w.route, w.cfg.limits.length_m);
        let (p, lamp) = w.perceive(0, t, &heard);
        let stop = p.stop.expect("the line ahead");
        assert!((stop.distance_m - (67.25 - 40.0)).abs() < 0.1, "{stop:?}");
        let leader = p.leader.expect("the front car");
        assert!(
            (leader.gap_m - (10.0 - w.cfg.limits.length_m)).abs() < 0.05,
            "{leader:?}"
        );
        assert!(leader.standing);
        assert_eq!(
            p.light_mode,
            LightMode::Fresh,
            "the first broadcast is heard"
        );
        assert_eq!(lamp.state, LightState::Green);
        let (front, _) = w.perceive(1, t, &heard);
        assert_eq!(
            front.leader.map(|l| l.gap_m > 60.0),
            Some(true),
            "round the loop"
        );
    }

    #[test]
    fn no_broadcast_in_an_outage_so_a_car_hears_nothing() {
        let cfg = SimConfig {
            link_outages_s: vec![(0.0, 5.0)],
            ..SimConfig::default()
        };
        let mut w = world(&[("car", 40.0)], cfg);
        for _ in 0..20 {
            w.step();
        }
        let t = w.t_s();
        let (p, _) = w.perceive(0, t, &w.hear(t));
        assert_eq!(p.light_mode, LightMode::Unheard);
        assert_eq!(p.signal, None);
    }

    #[test]
    fn decide_keeps_a_car_behind_a_standing_leader_from_driving_into_it() {
        let mut w = world(&[("rear", 40.0), ("front", 43.0)], SimConfig::default());
        let t = w.t_s();
        let heard = w.hear(t);
        w.traffic.find_leaders(&w.route, w.cfg.limits.length_m);
        let (mut p, _) = w.perceive(0, t, &heard);
        // Without the queue's slot (which would hold it: it is second in
        // its queue), so that alone on green it would go.
        p.line_slot = None;
        let leader = w.traffic.leader(0);
        let lim = w.cfg.limits;
        let alone = w.vehicles[0].driver.clone().command(&p, 0.05, &lim);
        let cmd = w.vehicles[0].decide(&p, leader, 0.05, &lim);
        assert!(alone.a_mps2 > 0.0, "alone on green it would go: {alone:?}");
        assert!(
            cmd.a_mps2 <= 0.0,
            "0.3 m behind a standing car it waits: {cmd:?}"
        );
        assert_eq!(w.vehicles[0].last, Some(cmd));
    }
}
