//! The driving lessons' harness. A student's code becomes a car's driver
//! (a [`vehicle::DriverLogic`]), drives seeded scenarios of the simulator
//! beside the paper rule and glide, and is scored: red-light crossings,
//! stops, ∫|a|dt, average speed and time lost. It runs in the station's
//! process: the student's part is a proxy that calls across to the
//! student's program ([`crate::subject`]), so every figure is the
//! station's; `station lesson run` draws the plots.
//!
//! The same scenario always gives the same numbers (fixed step, seeded).

use std::fmt;
use std::sync::Arc;

use rsu::{LightState, Mode, PlanConfig, SignalPlan};
use serde::{Deserialize, Serialize};
use vehicle::driver::NonAdaptive;
use vehicle::paper::PaperRule;
use vehicle::params::Limits;
use vehicle::perception::{hold_and_guard, lost_light, Advisory, Command, Perception};
use vehicle::signal::Signal;
use vehicle::{Custom, Driver, DriverKind, DriverLogic, SimConfig, VehicleSpec, World};

mod adapters;
mod scenarios;
mod scorers;
pub use adapters::*;
pub use scenarios::*;
pub use scorers::*;

/// The paper's target speed (5 mph), m/s.
pub const TARGET_MPS: f64 = vehicle::driver::PAPER_TARGET_MPS;

/// A student's `v = Δx/Δt` as the harness calls it (Δx m, v m/s, target
/// m/s, the light): in the station, a call across to the student's program.
pub type SpeedFn = Arc<dyn Fn(f64, f64, f64, &Signal) -> f64 + Send + Sync>;

/// A student's trust in the last SPaT (prediction, its age s, the timeout
/// s) as the harness calls it.
pub type TrustFn = Arc<dyn Fn(Option<Signal>, Option<f64>, f64) -> Option<Signal> + Send + Sync>;

/// A trajectory sample for the plots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub t_s: f64,
    /// To the next stop point, m (`None` past the last one).
    pub to_stop_m: Option<f64>,
    pub v_mps: f64,
    pub target_mps: f64,
    /// The lamp of the next stop's approach is green.
    pub green: bool,
}

/// One driver's figures on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunScore {
    pub driver: String,
    pub red_light_crossings: u32,
    pub stops: u32,
    /// ∫|a|dt over the run, m/s.
    pub abs_accel: f64,
    pub avg_velocity_mps: f64,
    /// EV battery energy over the run (VT-CPEM form), Wh.
    #[serde(default)]
    pub energy_wh: f64,
    /// Collisions with the car ahead.
    #[serde(default)]
    pub collisions: u32,
    /// Finish time beyond two laps at the course's speed limit, s
    /// (`None`: it did not finish within the scenario's time).
    pub time_lost_s: Option<f64>,
    /// Every half second.
    pub trajectory: Vec<Point>,
}

/// One scenario: the student's run first, then the paper rule and glide.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioScore {
    pub scenario: Scenario,
    pub runs: Vec<RunScore>,
}

/// The capstone's composite scores over its scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Composite {
    pub yours: Option<f64>,
    pub paper: Option<f64>,
    pub glide: Option<f64>,
}

/// What `station lesson run` reads from a driving exercise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LessonScore {
    pub lesson: u8,
    pub passed: bool,
    /// Why it did not pass (empty when it did), each naming the scenario
    /// and the figure.
    pub findings: Vec<String>,
    pub scenarios: Vec<ScenarioScore>,
    /// The capstone's composite scores (lower is better; `None` where a
    /// run failed): the student's, the paper rule's and glide's.
    #[serde(default)]
    pub composite: Option<Composite>,
}

/// Laps each scenario drives.
const LAPS: f64 = 2.0;
/// Longest a scenario runs, s.
const MAX_S: f64 = 400.0;
/// Plot samples every this many steps (0.5 s at the 50 ms step).
const PLOT_EVERY: usize = 10;

/// A driver as the harness names it and builds it.
pub type MakeDriver<'a> = &'a dyn Fn() -> Driver;

/// Drive `scenario` with `driver`; `name` is how the score calls it.
///
/// # Panics
/// Only if the built-in course or the scenario's plan is broken (a test
/// holds them valid).
#[must_use]
pub fn drive(scenario: &Scenario, name: &str, driver: Driver) -> RunScore {
    let course = waypoints::builtin::campus_lot();
    let groups = course.signal_groups();
    let plan = |green_s, red_s| {
        SignalPlan::new(PlanConfig::fixed(
            groups.clone(),
            scenario.mode,
            green_s,
            red_s,
        ))
        .expect("a scenario's plan is valid")
    };
    let route = waypoints::Route::new(&course).expect("the built-in course is valid");
    let lane = route
        .lane("northbound")
        .expect("the built-in lot has northbound");
    let stop_m = lane.stops()[0].stop_m;
    let spec = |name: &str, driver, start_m| VehicleSpec {
        name: name.to_owned(),
        lane: "northbound".into(),
        driver,
        start_m,
        start_speed_mps: 0.0,
        laps: LAPS,
    };
    // With a leader, the scored car starts 12 m behind it.
    let mut specs = Vec::new();
    if scenario.leader {
        specs.push(spec("leader", DriverKind::Human, stop_m - 1.0));
    }
    let me = specs.len();
    let behind = if scenario.leader { 12.0 } else { 0.0 };
    specs.push(spec(name, DriverKind::NonAdaptive, stop_m - 1.0 - behind));
    let cfg = SimConfig {
        light_offset_s: scenario.light_offset_s,
        link_outages_s: scenario.outages_s.clone(),
        t_max_s: MAX_S,
        ..SimConfig::default()
    };
    let mut world = World::new(&course, plan(scenario.green_s, scenario.red_s), &specs, cfg)
        .expect("a scenario's world is valid");
    world.set_driver(me, driver);
    let mut edits = scenario.edits.clone();
    while !world.done() && world.t_s() < MAX_S {
        if let Some(i) = edits.iter().position(|e| e.at_s <= world.t_s()) {
            let e = edits.remove(i);
            // A refused edit (bad durations in a scenario) is a bug there.
            world
                .edit_plan(plan(e.green_s, e.red_s))
                .expect("a scenario's edit is valid");
        }
        world.step();
    }
    let v = &world.vehicles[me];
    let t: Vec<f64> = v.trajectory.iter().map(|s| s.t_s).collect();
    let speed: Vec<f64> = v.trajectory.iter().map(|s| s.v_mps).collect();
    let f = vehicle::metrics::figures(&t, &speed).unwrap_or_default();
    let free_s = LAPS * lane.length_m() / course.speed_limit_mps;
    RunScore {
        driver: name.to_owned(),
        red_light_crossings: v.red_light_violations(),
        stops: f.stops,
        abs_accel: f.abs_accel_run,
        avg_velocity_mps: f.avg_velocity_mps,
        energy_wh: f.energy_wh,
        collisions: v.collisions,
        time_lost_s: v
            .finished_at_s()
            .map(|end| end - free_s + behind / course.speed_limit_mps),
        trajectory: plotted(&v.trajectory),
    }
}

/// A run's samples as its plots take them: every [`PLOT_EVERY`]th.
fn plotted(trajectory: &[vehicle::sim::Sample]) -> Vec<Point> {
    trajectory
        .iter()
        .step_by(PLOT_EVERY)
        .map(|s| Point {
            t_s: s.t_s,
            to_stop_m: s.to_stop_m.is_finite().then_some(s.to_stop_m),
            v_mps: s.v_mps,
            target_mps: s.target_mps,
            green: s.lamp == LightState::Green,
        })
        .collect()
}

/// Every scenario with the student's driver, the paper rule and glide.
/// The runs are independent: they go on as many threads as there are
/// runs (a one-line edit's verdict waits for the slowest, not the sum),
/// and each is the same as it would be alone.
#[must_use]
pub fn compare(scenarios: &[Scenario], student: MakeDriver<'_>) -> Vec<ScenarioScore> {
    let jobs: Vec<Vec<(&'static str, Driver)>> = scenarios
        .iter()
        .map(|_| {
            vec![
                ("yours", student()),
                ("paper", Driver::new(DriverKind::Paper, 1)),
                ("glide", Driver::new(DriverKind::Glide, 1)),
            ]
        })
        .collect();
    std::thread::scope(|scope| {
        let running: Vec<Vec<_>> = scenarios
            .iter()
            .zip(jobs)
            .map(|(s, drivers)| {
                drivers
                    .into_iter()
                    .map(|(name, d)| scope.spawn(move || drive(s, name, d)))
                    .collect()
            })
            .collect();
        scenarios
            .iter()
            .zip(running)
            .map(|(s, runs)| ScenarioScore {
                scenario: s.clone(),
                runs: runs
                    .into_iter()
                    .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                    .collect(),
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hidden scenarios stay the ones every seed always drew: the
    /// draw is `SplitMix64` seeded with the seed itself (its published
    /// first outputs for seed 0).
    #[test]
    fn the_draw_is_splitmix64_from_the_seed() {
        let mut d = Draw::new(0);
        assert_eq!(
            [d.next(), d.next(), d.next()],
            [
                0xe220_a839_7b1d_cdaf,
                0x6e78_9e6a_a1b9_65f4,
                0x06c4_5d18_8009_454f
            ]
        );
    }

    #[test]
    fn the_published_rule_through_the_lesson_harness_is_the_paper_driver() {
        let score = score_paper(&(Arc::new(PaperRule::speed) as SpeedFn), None);
        assert!(score.passed, "{:?}", score.findings);
        for s in &score.scenarios {
            assert_eq!(
                s.runs[0].abs_accel, s.runs[1].abs_accel,
                "{}",
                s.scenario.name
            );
        }
    }

    #[test]
    fn keeping_a_stale_green_crosses_on_red_and_fails() {
        let stale: TrustFn = Arc::new(|predicted, _age, _timeout| predicted);
        let score = score_fallback(&stale, None);
        assert!(!score.passed);
        assert!(
            score.findings[0].contains("outage, plan edited meanwhile"),
            "{:?}",
            score.findings
        );
        let fresh_only: TrustFn = Arc::new(|predicted, age, timeout| {
            predicted.filter(|_| age.is_some_and(|a| (0.0..=timeout).contains(&a)))
        });
        let score = score_fallback(&fresh_only, None);
        assert!(score.passed, "{:?}", score.findings);
    }

    #[test]
    fn hidden_scenarios_are_the_seeds_and_differ_between_seeds() {
        assert_eq!(hidden_advisor_scenarios(7), hidden_advisor_scenarios(7));
        assert_ne!(hidden_advisor_scenarios(7), hidden_advisor_scenarios(8));
        for seed in 0..50 {
            for s in hidden_advisor_scenarios(seed)
                .iter()
                .chain(&hidden_outage_scenarios(seed))
            {
                assert!(
                    (0.0..s.green_s + s.red_s).contains(&s.light_offset_s),
                    "{s:?}"
                );
                for &(a, b) in &s.outages_s {
                    assert!(a >= 15.0 && b > a && b - a <= 70.0, "{s:?}");
                }
            }
        }
    }

    #[test]
    fn scores_read_back_as_written() {
        let score = score_fallback(&(Arc::new(|p, _, _| p) as TrustFn), None);
        let json = serde_json::to_string(&score).unwrap();
        let back: LessonScore = serde_json::from_str(&json).unwrap();
        assert_eq!((back.lesson, back.passed), (12, false));
        assert_eq!(back.findings, score.findings);
        assert_eq!(back.scenarios.len(), score.scenarios.len());
        for (b, s) in back.scenarios.iter().zip(&score.scenarios) {
            assert_eq!(b.scenario, s.scenario);
            assert_eq!(b.runs[0].trajectory.len(), s.runs[0].trajectory.len());
            assert!((b.runs[0].abs_accel - s.runs[0].abs_accel).abs() < 1e-12);
        }
    }
}
