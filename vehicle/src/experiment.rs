//! The paper's experiment in the simulator: light configs × drivers, one car
//! per lane (or a platoon of several, queued at the line), two laps from the
//! stop line, starting as the light turns green.
//!
//! Two ends of run: the paper's (the car back at the stop line after its
//! last lap, before any wait there) and the fair one (the crossing after it
//! cleared, so a car that arrives on red pays for the red). The fair
//! figures are the headline; the paper's are kept for its tables.

use std::fmt;
use std::str::FromStr;

use rsu::{LightState, Mode, SignalPlan};
use waypoints::Course;

use crate::driver::DriverKind;
use crate::dynamics::STOP_MARGIN_M;
use crate::metrics::{figures, median, reduction_pct, Figures};
use crate::sim::{Sample, SimConfig, SimError, VehicleSpec, World};

/// A fixed-time light: green and red seconds (crosswalk mode).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightConfig {
    pub green_s: f64,
    pub red_s: f64,
}

/// The paper's three configs.
pub const PAPER_CONFIGS: [LightConfig; 3] = [
    LightConfig {
        green_s: 40.0,
        red_s: 10.0,
    },
    LightConfig {
        green_s: 25.0,
        red_s: 25.0,
    },
    LightConfig {
        green_s: 10.0,
        red_s: 40.0,
    },
];

impl fmt::Display for LightConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.green_s, self.red_s)
    }
}

/// A light config that is not `GREEN/RED` in positive seconds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("light config {0:?}: expected GREEN/RED in seconds, both greater than 0 (e.g. 25/25)")]
pub struct BadConfig(pub String);

impl FromStr for LightConfig {
    type Err = BadConfig;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BadConfig(s.to_owned());
        let (g, r) = s.split_once('/').ok_or_else(bad)?;
        let (green_s, red_s) = (
            g.trim().parse::<f64>().map_err(|_| bad())?,
            r.trim().parse::<f64>().map_err(|_| bad())?,
        );
        if !(green_s.is_finite() && red_s.is_finite() && green_s > 0.0 && red_s > 0.0) {
            return Err(bad());
        }
        Ok(Self { green_s, red_s })
    }
}

impl LightConfig {
    /// The crosswalk plan for the course's signal groups.
    pub fn plan(&self, course: &Course) -> Result<SignalPlan, rsu::PlanError> {
        let groups = course.signal_groups();
        let groups: Vec<&str> = groups.iter().map(String::as_str).collect();
        SignalPlan::fixed(&groups, Mode::Crosswalk, self.green_s, self.red_s)
    }
}

/// One car's run.
#[derive(Debug, Clone)]
pub struct Run {
    pub config: LightConfig,
    pub driver: DriverKind,
    pub lane: String,
    /// The car's name.
    pub name: String,
    /// Its place in its lane's platoon (0: the first at the line).
    pub position: usize,
    /// Cars on its lane.
    pub cars_per_lane: usize,
    pub light_offset_s: f64,
    /// Figures up to the paper's end of run (back at the stop line).
    pub figures: Figures,
    /// Figures up to the fair end of run (the crossing after it cleared).
    pub figures_fair: Figures,
    /// When its run ended, fairly: `None` if it did not within the limit.
    pub end_fair_s: Option<f64>,
    pub red_light_violations: u32,
    /// Collisions it was in (overlaps, conflicting cars in a zone).
    pub collisions: u32,
    /// Smallest bumper-to-bumper gap to the car ahead of it on its lane
    /// over the run, m (infinite alone).
    pub min_gap_m: f64,
    /// The speed cap every driver of the comparison had, m/s.
    pub max_speed_mps: Option<f64>,
    pub finished: bool,
    pub trajectory: Vec<Sample>,
}

/// A lane's queue at its light over a run.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneQueue {
    pub config: LightConfig,
    pub driver: DriverKind,
    pub lane: String,
    pub cars_per_lane: usize,
    pub light_offset_s: f64,
    /// Most cars standing before the stop line at once.
    pub max_queue: usize,
    /// Median time between successive stop-line crossings of cars that
    /// had stood in the queue, s (`None`: no queue discharged).
    pub discharge_headway_s: Option<f64>,
    /// From the green to the first queued car crossing the line, median
    /// over the greens that discharged a queue, s.
    pub first_crossing_s: Option<f64>,
}

/// How the experiment's traffic is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traffic {
    /// Cars per lane, queued at the line one behind another.
    pub cars_per_lane: usize,
}

impl Default for Traffic {
    fn default() -> Self {
        Self { cars_per_lane: 1 }
    }
}

/// Gap between the cars of a platoon at the start, bumper to bumper, m:
/// the IDM's standstill gap.
pub const PLATOON_GAP_M: f64 = crate::following::MIN_GAP_M;

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error(transparent)]
    Sim(#[from] SimError),
    // The reason in the message, not as a `source` too (said twice).
    #[error("light config {config}: {error}")]
    Plan {
        config: LightConfig,
        error: rsu::PlanError,
    },
    #[error("the course has no intersection: nothing to start the cars at")]
    NoIntersection,
    #[error("--cars-per-lane {cars}: a platoon of {cars} ({slot_m:.2} m a car) does not fit on lane {lane:?} ({length_m:.1} m of room: the loop, or an open lane before its first stop line); at most {max}")]
    PlatoonTooLong {
        cars: usize,
        lane: String,
        length_m: f64,
        slot_m: f64,
        max: usize,
    },
}

/// The one speed cap of every driver in the experiment by default: the
/// human's fitted cruise, m/s.
pub const DEFAULT_MAX_SPEED_MPS: f64 = crate::human::FITTED.cruise_mps;

/// The world's settings of a comparison: every driver capped at
/// [`DEFAULT_MAX_SPEED_MPS`], the rest as [`SimConfig::default`].
#[must_use]
pub fn comparison() -> SimConfig {
    SimConfig {
        max_speed_mps: Some(DEFAULT_MAX_SPEED_MPS),
        ..SimConfig::default()
    }
}

/// Laps per run, as in the paper.
pub const LAPS: f64 = 2.0;

/// The experiment's cars: one on every lane with a stop, at rest just
/// before its first stop point, driven by `driver` for [`LAPS`] laps.
#[must_use]
pub fn one_per_lane(route: &waypoints::Route, driver: DriverKind) -> Vec<VehicleSpec> {
    platoons(route, driver, 1, crate::params::GEM_E2.length_m)
}

/// `n` cars on every lane with a stop, queued at rest before its first
/// stop point (the first just before it, each next one a car length and
/// [`PLATOON_GAP_M`] behind), driven by `driver` for [`LAPS`] laps each.
#[must_use]
pub fn platoons(
    route: &waypoints::Route,
    driver: DriverKind,
    n: usize,
    length_m: f64,
) -> Vec<VehicleSpec> {
    route
        .lanes()
        .iter()
        .filter_map(|lane| {
            let stop = lane.stops().first()?;
            Some((0..n.max(1)).map(move |k| VehicleSpec {
                name: if n <= 1 {
                    format!("{driver}-{}", lane.name)
                } else {
                    format!("{driver}-{}-{}", lane.name, k + 1)
                },
                lane: lane.name.clone(),
                driver,
                start_m: lane.line.wrap_s(
                    stop.stop_m - 2.0 * STOP_MARGIN_M - k as f64 * (length_m + PLATOON_GAP_M),
                ),
                start_speed_mps: 0.0,
                laps: LAPS,
            }))
        })
        .flatten()
        .collect()
}

/// One config with one driver kind: a car on every lane, each at rest just
/// before its first stop point, two laps.
pub fn run(
    course: &Course,
    config: LightConfig,
    driver: DriverKind,
    cfg: &SimConfig,
) -> Result<Vec<Run>, ExperimentError> {
    run_traffic(course, config, driver, cfg, Traffic::default()).map(|(runs, _)| runs)
}

/// One config with one driver kind and `traffic`'s platoons: the runs of
/// every car, and each lane's queue.
pub fn run_traffic(
    course: &Course,
    config: LightConfig,
    driver: DriverKind,
    cfg: &SimConfig,
    traffic: Traffic,
) -> Result<(Vec<Run>, Vec<LaneQueue>), ExperimentError> {
    let plan = config
        .plan(course)
        .map_err(|error| ExperimentError::Plan { config, error })?;
    let route = waypoints::Route::new(course)
        .map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
    let n = traffic.cars_per_lane.max(1);
    let slot_m = cfg.limits.length_m + PLATOON_GAP_M;
    platoon_fits(&route, n, slot_m)?;
    let specs = platoons(&route, driver, n, cfg.limits.length_m);
    if specs.is_empty() {
        return Err(ExperimentError::NoIntersection);
    }
    let mut world = World::new(course, plan, &specs, cfg.clone())?;
    let mut min_gap = vec![f64::INFINITY; specs.len()];
    while !world.done() && world.t_s() < cfg.t_max_s {
        world.step();
        for (i, g) in min_gap.iter_mut().enumerate() {
            if let Some(l) = world.leader_of(i) {
                *g = g.min(l.gap_m);
            }
        }
    }
    let queues = lane_queues(&world, config, driver, n, cfg.light_offset_s);
    let runs = world
        .vehicles
        .into_iter()
        .zip(min_gap)
        .enumerate()
        .map(|(i, (v, min_gap_m))| {
            let t: Vec<f64> = v.trajectory.iter().map(|s| s.t_s).collect();
            let speed: Vec<f64> = v.trajectory.iter().map(|s| s.v_mps).collect();
            // The paper's end: back at the stop line after the laps.
            let paper_n = v
                .finished_at_s()
                .map_or(t.len(), |end| t.partition_point(|&x| x <= end + 1e-9));
            Run {
                config,
                driver,
                lane: v.spec.lane.clone(),
                name: v.spec.name.clone(),
                position: i % n,
                cars_per_lane: n,
                light_offset_s: cfg.light_offset_s,
                figures: figures(&t[..paper_n], &speed[..paper_n]).unwrap_or_default(),
                figures_fair: figures(&t, &speed).unwrap_or_default(),
                end_fair_s: v.end_fair_s(),
                red_light_violations: v.red_light_violations(),
                collisions: v.collisions,
                min_gap_m,
                max_speed_mps: cfg.max_speed_mps,
                finished: v.finished_at_s().is_some(),
                trajectory: v.trajectory,
            }
        })
        .collect();
    Ok((runs, queues))
}

/// `n` cars queued `slot_m` apart fit on every lane with a stop: round a
/// loop, or on an open lane before its first stop line.
fn platoon_fits(route: &waypoints::Route, n: usize, slot_m: f64) -> Result<(), ExperimentError> {
    for lane in route.lanes() {
        let Some(stop) = lane.stops().first() else {
            continue;
        };
        // Room for the platoon, and the standstill gap behind its last car;
        // on an open lane, between its start and its first stop line.
        let room = if lane.line.closed() {
            lane.length_m()
        } else {
            stop.stop_m - 2.0 * STOP_MARGIN_M + slot_m
        };
        let max = (room / slot_m).floor() as usize;
        if n > max {
            return Err(ExperimentError::PlatoonTooLong {
                cars: n,
                lane: lane.name.clone(),
                length_m: room,
                slot_m,
                max,
            });
        }
    }
    Ok(())
}

/// Standing this close before the line counts as queued, m.
const QUEUE_REACH_M: f64 = 40.0;
/// A car that stood within this long before it crossed was queued, s.
const QUEUED_WITHIN_S: f64 = 10.0;

/// Each lane's queue: cars standing before its stop line, and how the
/// queue discharged (from the cars' trajectories and the lamps they saw).
fn lane_queues(
    world: &World,
    config: LightConfig,
    driver: DriverKind,
    cars_per_lane: usize,
    light_offset_s: f64,
) -> Vec<LaneQueue> {
    let mut out = Vec::new();
    for lane in world.route().lanes() {
        let cars: Vec<&[Sample]> = world
            .vehicles
            .iter()
            .filter(|v| v.spec.lane == lane.name)
            .map(|v| v.trajectory.as_slice())
            .collect();
        if cars.is_empty() {
            continue;
        }
        let mut crossings: Vec<(f64, f64)> =
            cars.iter().flat_map(|tr| queued_crossings(tr)).collect();
        crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut headways, mut firsts) = discharge(&crossings);
        out.push(LaneQueue {
            config,
            driver,
            lane: lane.name.clone(),
            cars_per_lane,
            light_offset_s,
            max_queue: longest_queue(&cars),
            discharge_headway_s: median(&mut headways),
            first_crossing_s: median(&mut firsts),
        });
    }
    out
}

/// The most of `cars` (their trajectories, on one lane) standing before
/// the stop line at one step.
fn longest_queue(cars: &[&[Sample]]) -> usize {
    let steps = cars.iter().map(|tr| tr.len()).max().unwrap_or(0);
    (0..steps)
        .map(|k| {
            cars.iter()
                .filter_map(|tr| tr.get(k))
                .filter(|s| s.v_mps < 0.1 && s.to_stop_m >= 0.0 && s.to_stop_m < QUEUE_REACH_M)
                .count()
        })
        .max()
        .unwrap_or(0)
}

/// A car's crossings of a stop line after it had queued: (the time, the
/// time its lamp turned green).
fn queued_crossings(tr: &[Sample]) -> Vec<(f64, f64)> {
    let mut crossings = Vec::new();
    let mut stood_at = f64::NEG_INFINITY;
    // A run that starts on green starts with it.
    let mut green_since = match tr.first() {
        Some(first) if first.lamp == LightState::Green => 0.0,
        _ => f64::NAN,
    };
    for w in tr.windows(2) {
        if w[1].lamp == LightState::Green && w[0].lamp != LightState::Green {
            green_since = w[1].t_s;
        }
        if w[1].v_mps < 0.1 {
            stood_at = w[1].t_s;
        }
        // The distance to the next stop jumps up as the line is passed.
        let passed = w[1].to_stop_m > w[0].to_stop_m + 1.0 && w[0].to_stop_m < 2.0;
        if passed && w[1].t_s - stood_at < QUEUED_WITHIN_S && green_since.is_finite() {
            crossings.push((w[1].t_s, green_since));
        }
    }
    crossings
}

/// A lane's queued crossings in time order, split by green: the headways
/// between crossings on one green, and each green's first crossing after
/// the lamp turned.
fn discharge(crossings: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    let mut headways = Vec::new();
    let mut firsts = Vec::new();
    for (k, c) in crossings.iter().enumerate() {
        match k.checked_sub(1).map(|j| crossings[j]) {
            Some(prev) if (prev.1 - c.1).abs() < 1e-9 => headways.push(c.0 - prev.0),
            _ => firsts.push(c.0 - c.1),
        }
    }
    (headways, firsts)
}

/// A run's reductions against the human and non-adaptive runs of the same
/// config and lane, in percent.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reductions {
    pub vs_human_window_pct: Option<f64>,
    pub vs_human_run_pct: Option<f64>,
    pub vs_nonadaptive_cruise_pct: Option<f64>,
    /// ∫|a|dt in the paper's window, both runs to their fair end.
    pub vs_human_window_fair_pct: Option<f64>,
    /// ∫|a|dt over the fair span of both runs.
    pub vs_human_fair_pct: Option<f64>,
    /// Average speed to the fair end as a share of the human's, percent.
    pub speed_vs_human_fair_pct: Option<f64>,
}

/// Reductions of `run` against the others of `all`: `None` without the
/// human's run in the same place (the non-adaptive one may be missing).
#[must_use]
pub fn reductions(run: &Run, all: &[Run]) -> Option<Reductions> {
    let find = |k: DriverKind| {
        all.iter().find(|r| {
            r.driver == k
                && r.config == run.config
                && r.lane == run.lane
                && r.position == run.position
                && r.cars_per_lane == run.cars_per_lane
                && r.light_offset_s.to_bits() == run.light_offset_s.to_bits()
        })
    };
    let human = find(DriverKind::Human)?;
    let na = find(DriverKind::NonAdaptive);
    Some(Reductions {
        vs_human_window_pct: reduction_pct(
            human.figures.abs_accel_window,
            run.figures.abs_accel_window,
        ),
        vs_human_run_pct: reduction_pct(human.figures.abs_accel_run, run.figures.abs_accel_run),
        vs_nonadaptive_cruise_pct: na.and_then(|na| {
            reduction_pct(na.figures.abs_accel_cruise, run.figures.abs_accel_cruise)
        }),
        vs_human_window_fair_pct: reduction_pct(
            human.figures_fair.abs_accel_window,
            run.figures_fair.abs_accel_window,
        ),
        vs_human_fair_pct: reduction_pct(
            human.figures_fair.abs_accel_run,
            run.figures_fair.abs_accel_run,
        ),
        speed_vs_human_fair_pct: (human.figures_fair.avg_velocity_mps > 0.0).then(|| {
            100.0 * run.figures_fair.avg_velocity_mps / human.figures_fair.avg_velocity_mps
        }),
    })
}

/// The paper's published figures, for the tables.
pub mod paper {
    /// ∫|a|dt reduction of the adaptive car against the human, window
    /// 35–65 s, percent: 40/10, 25/25, 10/40.
    pub const REDUCTION_PCT: [f64; 3] = [73.15, 75.35, 73.79];
    /// Average velocity over two laps, m/s: (human, non-adaptive,
    /// adaptive) per config 40/10, 25/25, 10/40.
    pub const AVG_VELOCITY_MPS: [[f64; 3]; 3] =
        [[2.34, 2.10, 2.07], [2.14, 2.16, 2.06], [2.14, 2.18, 1.95]];
}
