//! The paper's experiment in the simulator: light configs × drivers, one car
//! per lane, two laps from the stop line, starting as the light turns green.

use std::fmt;
use std::str::FromStr;

use rsu::{Mode, SignalPlan};
use waypoints::Course;

use crate::driver::DriverKind;
use crate::dynamics::STOP_MARGIN_M;
use crate::metrics::{figures, reduction_pct, Figures};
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
    pub light_offset_s: f64,
    pub figures: Figures,
    pub red_light_violations: u32,
    /// Smallest centre distance to another car over the run, m.
    pub min_gap_m: f64,
    pub finished: bool,
    pub trajectory: Vec<Sample>,
}

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("light config {config}: {source}")]
    Plan {
        config: LightConfig,
        #[source]
        source: rsu::PlanError,
    },
    #[error("the course has no intersection: nothing to start the cars at")]
    NoIntersection,
}

/// Laps per run, as in the paper.
pub const LAPS: f64 = 2.0;

/// The experiment's cars: one on every lane with a stop, at rest just
/// before its first stop point, driven by `driver` for [`LAPS`] laps.
#[must_use]
pub fn one_per_lane(route: &waypoints::Route, driver: DriverKind) -> Vec<VehicleSpec> {
    route
        .lanes()
        .iter()
        .filter_map(|lane| {
            let stop = lane.stops().first()?;
            Some(VehicleSpec {
                name: format!("{driver}-{}", lane.name),
                lane: lane.name.clone(),
                driver,
                start_m: stop.stop_m - 2.0 * STOP_MARGIN_M,
                start_speed_mps: 0.0,
                laps: LAPS,
            })
        })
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
    let plan = config
        .plan(course)
        .map_err(|source| ExperimentError::Plan { config, source })?;
    let route = waypoints::Route::new(course)
        .map_err(|p| SimError::Course(waypoints::validate::describe(&p)))?;
    let specs = one_per_lane(&route, driver);
    if specs.is_empty() {
        return Err(ExperimentError::NoIntersection);
    }
    let mut world = World::new(course, plan, &specs, cfg.clone())?;
    world.run();
    let gaps = min_gaps(&world);
    Ok(world
        .vehicles
        .into_iter()
        .zip(gaps)
        .map(|(v, min_gap_m)| {
            let t: Vec<f64> = v.trajectory.iter().map(|s| s.t_s).collect();
            let speed: Vec<f64> = v.trajectory.iter().map(|s| s.v_mps).collect();
            Run {
                config,
                driver,
                lane: v.spec.lane.clone(),
                light_offset_s: cfg.light_offset_s,
                figures: figures(&t, &speed).unwrap_or_default(),
                red_light_violations: v.red_light_violations(),
                min_gap_m,
                finished: v.finished_at_s().is_some(),
                trajectory: v.trajectory,
            }
        })
        .collect())
}

/// Per vehicle, the smallest centre distance to any other at the same step.
fn min_gaps(world: &World) -> Vec<f64> {
    let vs = &world.vehicles;
    (0..vs.len())
        .map(|i| {
            let mut best = f64::INFINITY;
            for (j, other) in vs.iter().enumerate() {
                if i == j {
                    continue;
                }
                for (a, b) in vs[i].trajectory.iter().zip(&other.trajectory) {
                    best = best.min((a.x_m - b.x_m).hypot(a.y_m - b.y_m));
                }
            }
            best
        })
        .collect()
}

/// A run's reductions against the human and non-adaptive runs of the same
/// config and lane, in percent.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reductions {
    pub vs_human_window_pct: Option<f64>,
    pub vs_human_run_pct: Option<f64>,
    pub vs_nonadaptive_cruise_pct: Option<f64>,
}

/// Reductions of `run` against the others of `all`.
#[must_use]
pub fn reductions(run: &Run, all: &[Run]) -> Option<Reductions> {
    let find = |k: DriverKind| {
        all.iter().find(|r| {
            r.driver == k
                && r.config == run.config
                && r.lane == run.lane
                && r.light_offset_s.to_bits() == run.light_offset_s.to_bits()
        })
    };
    let human = find(DriverKind::Human)?;
    let na = find(DriverKind::NonAdaptive)?;
    Some(Reductions {
        vs_human_window_pct: reduction_pct(
            human.figures.abs_accel_window,
            run.figures.abs_accel_window,
        ),
        vs_human_run_pct: reduction_pct(human.figures.abs_accel_run, run.figures.abs_accel_run),
        vs_nonadaptive_cruise_pct: reduction_pct(
            na.figures.abs_accel_cruise,
            run.figures.abs_accel_cruise,
        ),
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
