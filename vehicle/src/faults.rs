//! The fault sweep: randomized runs of the paper's lot under each kind of
//! fault the radio, the RSU and the GPS can suffer, each beside a clean
//! twin (same seed, light and drivers), judged by the world's own light.
//! What must hold: no red-light crossing and no collision, whatever the
//! fault; what it costs: stops and ∫|a|dt against the clean twin.
//! `station faults` prints [`sweep`]'s table; pure and seeded.

use std::fmt;

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rsu::{Mode, SignalPlan};
use waypoints::Course;

use crate::driver::DriverKind;
use crate::experiment::{LightConfig, PAPER_CONFIGS};
use crate::metrics::{figures, reduction_pct};
use crate::sim::{GpsConfig, SimConfig, SimError, World};

/// What goes wrong in a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaultKind {
    /// SPaT lost at random, 0–50 % of messages.
    Loss,
    /// Every message late by 0–0.7 s, plus up to 0.3 s of jitter.
    Latency,
    /// One to three radio outages of 1–20 s.
    Outage,
    /// Messages duplicated (0–50 %) and held back behind newer ones (0–30 %).
    DuplicateReorder,
    /// The car localises from GPS with 0–0.5 m noise and spikes (0–5 % of
    /// fixes, 5 m to 10 km: the paper's data has 9.5e7 m/s samples).
    GpsSpikes,
    /// The RSU restarts one to three times, down 1–10 s each.
    RsuRestart,
}

impl FaultKind {
    pub const ALL: [Self; 6] = [
        Self::Loss,
        Self::Latency,
        Self::Outage,
        Self::DuplicateReorder,
        Self::GpsSpikes,
        Self::RsuRestart,
    ];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Loss => "loss 0-50 %",
            Self::Latency => "latency 0-1 s",
            Self::Outage => "outages 1-20 s",
            Self::DuplicateReorder => "duplicate/reorder",
            Self::GpsSpikes => "GPS noise+spikes",
            Self::RsuRestart => "RSU restarts",
        }
    }

    /// This fault, drawn at random, into a clean config.
    fn apply(self, rng: &mut Xoshiro256PlusPlus, cfg: &mut SimConfig, t_end_s: f64) {
        let f = &mut cfg.faults;
        match self {
            Self::Loss => f.loss = rng.random::<f64>() * 0.5,
            Self::Latency => {
                f.latency_s = rng.random::<f64>() * 0.7;
                f.jitter_s = rng.random::<f64>() * 0.3;
            }
            Self::Outage => {
                for _ in 0..rng.random_range(1..=3) {
                    let at = rng.random::<f64>() * t_end_s;
                    cfg.link_outages_s
                        .push((at, at + 1.0 + rng.random::<f64>() * 19.0));
                }
            }
            Self::DuplicateReorder => {
                f.duplicate = rng.random::<f64>() * 0.5;
                f.reorder = rng.random::<f64>() * 0.3;
            }
            Self::GpsSpikes => {
                cfg.gps = GpsConfig {
                    rate_hz: 10,
                    noise_sd_m: rng.random::<f64>() * 0.5,
                    outlier_prob: rng.random::<f64>() * 0.05,
                    // Log-uniform from 5 m to 10 km.
                    outlier_m: 5.0 * 2000f64.powf(rng.random::<f64>()),
                    localise: true,
                };
            }
            Self::RsuRestart => {
                for _ in 0..rng.random_range(1..=3) {
                    let at = rng.random::<f64>() * t_end_s;
                    f.rsu_restarts_s.push((at, 1.0 + rng.random::<f64>() * 9.0));
                }
            }
        }
    }
}

impl fmt::Display for FaultKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What one run did, summed over its cars.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunFigures {
    pub cars: u32,
    pub red_light_crossings: u32,
    /// Steps at which two cars of conflicting approaches were in the
    /// crossing zone together, or any two cars closer than a car length.
    pub collisions: u32,
    pub unfinished: u32,
    pub stops: u32,
    /// ∫|a|dt over each car's run, summed, m/s.
    pub abs_accel: f64,
}

/// The automated drivers a sweep runs (the human drives by the lamp and
/// hears no SPaT).
pub const DRIVERS: [DriverKind; 3] = [
    DriverKind::Glide,
    DriverKind::Paper,
    DriverKind::NonAdaptive,
];

/// The experiment's cars ([`crate::experiment::one_per_lane`]) under
/// `plan` and `cfg`, run to the end and judged.
pub fn run_one(
    course: &Course,
    plan: SignalPlan,
    driver: DriverKind,
    cfg: SimConfig,
) -> Result<RunFigures, SimError> {
    run_platoons(course, plan, driver, cfg, 1)
}

/// As [`run_one`], with `n` cars queued on every lane
/// ([`crate::experiment::platoons`]). Collisions are the judge's own
/// (running cars closer than a car length, whatever their lanes, and cars
/// of conflicting approaches in a zone together); a car whose run has
/// ended has left the world and collides with nothing.
pub fn run_platoons(
    course: &Course,
    plan: SignalPlan,
    driver: DriverKind,
    cfg: SimConfig,
    n: usize,
) -> Result<RunFigures, SimError> {
    let route = waypoints::Route::new(course)
        .map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
    let specs = crate::experiment::platoons(&route, driver, n, cfg.limits.length_m);
    let conflicting = plan.mode() == Mode::FourWay;
    let mut world = World::new(course, plan, &specs, cfg)?;
    let length_m = world.config().limits.length_m;
    let mut collisions = 0;
    while !world.done() && world.t_s() < world.config().t_max_s {
        world.step();
        let vs = &world.vehicles;
        for i in 0..vs.len() {
            if vs[i].progress.done() {
                continue;
            }
            for j in (i + 1)..vs.len() {
                let (a, b) = (&vs[i], &vs[j]);
                if b.progress.done() {
                    continue;
                }
                let close = (a.pose.x_m - b.pose.x_m).hypot(a.pose.y_m - b.pose.y_m) < length_m;
                let both_in_zone = conflicting
                    && a.spec.lane != b.spec.lane
                    && world
                        .zone_intersection(i)
                        .is_some_and(|x| world.zone_intersection(j) == Some(x));
                if close || both_in_zone {
                    collisions += 1;
                }
            }
        }
    }
    let mut out = RunFigures {
        collisions,
        ..RunFigures::default()
    };
    for v in &world.vehicles {
        let t: Vec<f64> = v.trajectory.iter().map(|s| s.t_s).collect();
        let speed: Vec<f64> = v.trajectory.iter().map(|s| s.v_mps).collect();
        let f = figures(&t, &speed).unwrap_or_default();
        out.cars += 1;
        out.red_light_crossings += v.red_light_violations();
        out.unfinished += u32::from(v.finished_at_s().is_none());
        out.stops += f.stops;
        out.abs_accel += f.abs_accel_run;
    }
    Ok(out)
}

/// One kind's row of the sweep's table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub kind: FaultKind,
    pub runs: u32,
    pub red_light_crossings: u32,
    pub collisions: u32,
    pub unfinished: u32,
    /// Stops per car, clean twin and faulty.
    pub stops_clean: f64,
    pub stops_fault: f64,
    /// ∫|a|dt per car, m/s: clean twin and faulty.
    pub abs_accel_clean: f64,
    pub abs_accel_fault: f64,
    /// The clean twins' crossings and collisions (must be 0 too).
    pub clean_crossings: u32,
}

/// The four-way plan of the sweep: the shipped `sim-four-way` scenario's.
/// Its 5 s all-red covers a car crossing the lot's 8.3 m zone at the
/// paper's 2.24 m/s ((8.3 + 2.63) / 2.24 = 4.9 s, the ITE rule of W + L
/// over v); a 3 s one does not, and conflicting cars then share the zone.
pub const FOUR_WAY: LightConfig = LightConfig {
    green_s: 25.0,
    red_s: 5.0,
};

/// What a sweep runs beyond its faults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOptions {
    /// The light's mode: `None`, one of the paper's three crosswalk
    /// configs or the four-way plan at random; crosswalk, one of the
    /// three; four-way, [`FOUR_WAY`].
    pub mode: Option<Mode>,
    /// Cars queued on every lane (1: the experiment's one car).
    pub cars_per_lane: usize,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            mode: None,
            cars_per_lane: 1,
        }
    }
}

/// A random light of `mode` (see [`SweepOptions::mode`]), at a random
/// point of its cycle.
fn random_light(
    rng: &mut Xoshiro256PlusPlus,
    course: &Course,
    mode: Option<Mode>,
) -> Result<(SignalPlan, f64), SimError> {
    let groups = course.signal_groups();
    let groups: Vec<&str> = groups.iter().map(String::as_str).collect();
    let k = match mode {
        None => rng.random_range(0..=PAPER_CONFIGS.len()),
        Some(Mode::Crosswalk) => rng.random_range(0..PAPER_CONFIGS.len()),
        Some(Mode::FourWay) => PAPER_CONFIGS.len(),
        Some(other) => {
            return Err(SimError::Bad {
                field: "mode",
                value: format!("{other:?}"),
                why: "a sweep runs fixed-time plans: crosswalk or four-way",
            })
        }
    };
    let (mode, LightConfig { green_s, red_s }) = match PAPER_CONFIGS.get(k) {
        Some(c) => (Mode::Crosswalk, *c),
        None => (Mode::FourWay, FOUR_WAY),
    };
    let plan = SignalPlan::fixed(&groups, mode, green_s, red_s).map_err(|e| SimError::Bad {
        field: "mode",
        value: format!("{mode:?} on signal groups {groups:?} ({e})"),
        why: "the light's mode cannot run on the course's signal groups",
    })?;
    let cycle = plan
        .phases()
        .iter()
        .filter_map(|p| p.duration)
        .sum::<std::time::Duration>();
    let offset = rng.random::<f64>() * cycle.as_secs_f64();
    Ok((plan, offset))
}

/// `runs` randomized runs of each fault kind, seeded.
pub fn sweep(course: &Course, runs: u32, seed: u64) -> Result<Vec<Row>, SimError> {
    sweep_with(course, runs, seed, SweepOptions::default())
}

/// How long a run of `cars_per_lane` cars on every lane of `course` takes
/// (the faults are drawn within it), s: the longest route (two laps of a
/// loop, or an open lane) at the speed limit, half a minute of waiting at
/// each of its lights and two seconds for each car of the queue; at least
/// the lot's 150 s.
fn horizon_s(course: &Course, cars_per_lane: usize) -> Result<f64, SimError> {
    let route = waypoints::Route::new(course)
        .map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
    let v = course.speed_limit_mps.max(0.5);
    let longest = route
        .lanes()
        .iter()
        .map(|l| {
            let laps = if l.line.closed() {
                crate::experiment::LAPS
            } else {
                1.0
            };
            laps * (l.length_m() / v + 30.0 * l.stops().len() as f64)
        })
        .fold(0.0, f64::max);
    Ok((longest + 2.0 * cars_per_lane as f64).max(150.0))
}

/// As [`sweep`], under `opts`: the light's mode and cars per lane.
pub fn sweep_with(
    course: &Course,
    runs: u32,
    seed: u64,
    opts: SweepOptions,
) -> Result<Vec<Row>, SimError> {
    let n = opts.cars_per_lane.max(1);
    let horizon = horizon_s(course, n)?;
    let mut rows = Vec::new();
    for (ki, kind) in FaultKind::ALL.into_iter().enumerate() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ ((ki as u64 + 1) * 0x9E37_79B9));
        let mut row = Row {
            kind,
            runs,
            red_light_crossings: 0,
            collisions: 0,
            unfinished: 0,
            stops_clean: 0.0,
            stops_fault: 0.0,
            abs_accel_clean: 0.0,
            abs_accel_fault: 0.0,
            clean_crossings: 0,
        };
        let mut cars = 0u32;
        for _ in 0..runs {
            let (plan, offset) = random_light(&mut rng, course, opts.mode)?;
            let driver = DRIVERS[rng.random_range(0..DRIVERS.len())];
            let clean = SimConfig {
                seed: rng.random(),
                light_offset_s: offset,
                record: true,
                // The lot's 400 s for its 150 s horizon, and five minutes
                // more for each car queued behind the first (the paper's
                // driver crawls behind a queue).
                t_max_s: horizon * 8.0 / 3.0 + 300.0 * (n - 1) as f64,
                ..SimConfig::default()
            };
            let mut faulty = clean.clone();
            kind.apply(&mut rng, &mut faulty, horizon);
            let c = run_platoons(course, plan.clone(), driver, clean, n)?;
            let f = run_platoons(course, plan, driver, faulty, n)?;
            cars += f.cars;
            row.red_light_crossings += f.red_light_crossings;
            row.collisions += f.collisions;
            row.unfinished += f.unfinished;
            row.clean_crossings += c.red_light_crossings + c.collisions;
            row.stops_clean += f64::from(c.stops);
            row.stops_fault += f64::from(f.stops);
            row.abs_accel_clean += c.abs_accel;
            row.abs_accel_fault += f.abs_accel;
        }
        let n = f64::from(cars.max(1));
        row.stops_clean /= n;
        row.stops_fault /= n;
        row.abs_accel_clean /= n;
        row.abs_accel_fault /= n;
        rows.push(row);
    }
    Ok(rows)
}

/// The sweep's verdict: the runs that crossed on red or collided, the
/// faulty runs and their clean twins alike (0 is the only pass).
#[must_use]
pub fn unsafe_runs(rows: &[Row]) -> u32 {
    rows.iter()
        .map(|r| r.red_light_crossings + r.collisions + r.clean_crossings)
        .sum()
}

/// The sweep as a table.
#[must_use]
pub fn table(rows: &[Row]) -> String {
    use crate::report::{Column, Table};
    let mut t = Table::new(&[
        Column::left("fault", 18).gap(0),
        Column::right("runs", 5),
        Column::right("red crossings", 13).gap(2),
        Column::right("collisions", 10).gap(2),
        Column::right("unfinished", 10).gap(2),
        Column::left("stops/car clean→fault", 21).gap(2),
        Column::left("∫|a|dt/car clean→fault (m/s)", 0).gap(2),
    ]);
    for r in rows {
        t.row(&[
            r.kind.name().to_owned(),
            r.runs.to_string(),
            r.red_light_crossings.to_string(),
            r.collisions.to_string(),
            r.unfinished.to_string(),
            format!("{:>9.2} → {:<9.2}", r.stops_clean, r.stops_fault),
            format!(
                "{:>8.2} → {:<8.2} ({:+.0} %)",
                r.abs_accel_clean,
                r.abs_accel_fault,
                (r.abs_accel_fault / r.abs_accel_clean.max(1e-9) - 1.0) * 100.0
            ),
        ]);
    }
    t.finish()
}

/// Glide under a fixed SPaT loss against the human, per paper config.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossTarget {
    pub config: LightConfig,
    /// ∫|a|dt reduction against the human, %, clean and under loss (the
    /// mean over the seeds).
    pub reduction_clean_pct: f64,
    pub reduction_loss_pct: f64,
    /// Stops per car, clean and under loss (mean over the seeds).
    pub stops_clean: f64,
    pub stops_loss: f64,
}

impl LossTarget {
    /// The share of the clean reduction kept under loss.
    #[must_use]
    pub fn kept(&self) -> f64 {
        self.reduction_loss_pct / self.reduction_clean_pct
    }
}

/// The target's measurement: each paper config, glide and the human from
/// the light's start (as the experiment), glide again under `loss` with
/// `seeds` different loss draws.
pub fn loss_target(course: &Course, loss: f64, seeds: u32) -> Result<Vec<LossTarget>, SimError> {
    let mut out = Vec::new();
    for config in PAPER_CONFIGS {
        let plan = config.plan(course).map_err(|_| SimError::Bad {
            field: "light",
            value: config.to_string(),
            why: "not a valid plan",
        })?;
        let base = SimConfig::default();
        let human = run_one(course, plan.clone(), DriverKind::Human, base.clone())?;
        let glide = run_one(course, plan.clone(), DriverKind::Glide, base.clone())?;
        let (mut accel, mut stops) = (0.0, 0.0);
        for s in 0..seeds {
            let mut cfg = base.clone();
            cfg.seed = 1000 + u64::from(s);
            cfg.faults.loss = loss;
            let g = run_one(course, plan.clone(), DriverKind::Glide, cfg)?;
            accel += g.abs_accel;
            stops += f64::from(g.stops) / f64::from(g.cars.max(1));
        }
        let n = f64::from(seeds.max(1));
        out.push(LossTarget {
            config,
            reduction_clean_pct: reduction_pct(human.abs_accel, glide.abs_accel).unwrap_or(0.0),
            reduction_loss_pct: reduction_pct(human.abs_accel, accel / n).unwrap_or(0.0),
            stops_clean: f64::from(glide.stops) / f64::from(glide.cars.max(1)),
            stops_loss: stops / n,
        });
    }
    Ok(out)
}

/// The loss target as a table.
#[must_use]
pub fn loss_table(loss: f64, rows: &[LossTarget]) -> String {
    use crate::report::{Column, Table};
    let mut t = Table::new(&[
        Column::left("light", 7).gap(0),
        Column::right("reduction clean", 16),
        Column::right("under loss", 10).gap(2),
        Column::right("kept", 6).gap(2),
        Column::left("stops/car clean → loss", 0).gap(2),
    ]);
    for r in rows {
        t.row(&[
            r.config.to_string(),
            format!("{:.1} %", r.reduction_clean_pct),
            format!("{:.1} %", r.reduction_loss_pct),
            format!("{:.0} %", r.kept() * 100.0),
            format!("{:>9.2} → {:.2}", r.stops_clean, r.stops_loss),
        ]);
    }
    format!(
        "glide under {:.0} % SPaT loss vs the human (∫|a|dt over the run)\n{}",
        loss * 100.0,
        t.finish()
    )
}
