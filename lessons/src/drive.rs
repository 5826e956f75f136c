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

/// The paper's target speed (5 mph), m/s.
pub const TARGET_MPS: f64 = vehicle::driver::PAPER_TARGET_MPS;

/// A plan edit during a scenario: at `at_s` the operator asks for these
/// durations (it takes effect at the next phase boundary).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanEdit {
    pub at_s: f64,
    pub green_s: f64,
    pub red_s: f64,
}

/// One seeded drive: the built-in lot, one car on the northbound loop at
/// rest 1 m before its stop line, two laps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    pub name: String,
    pub mode: Mode,
    pub green_s: f64,
    pub red_s: f64,
    /// Where the light is in its cycle at the start, s.
    pub light_offset_s: f64,
    /// Radio outages (start, end), s: no SPaT reaches the car.
    pub outages_s: Vec<(f64, f64)>,
    pub edits: Vec<PlanEdit>,
    /// The error of each distance the car measures, m (standard deviation;
    /// the capstone's localisation must cope with it).
    #[serde(default)]
    pub gps_noise_m: f64,
    /// A human-driven car starts 12 m ahead on the same lane.
    #[serde(default)]
    pub leader: bool,
}

impl Scenario {
    pub(crate) fn crosswalk(name: &str, green_s: f64, red_s: f64, light_offset_s: f64) -> Self {
        Self {
            name: name.to_owned(),
            mode: Mode::Crosswalk,
            green_s,
            red_s,
            light_offset_s,
            outages_s: Vec::new(),
            edits: Vec::new(),
            gps_noise_m: 0.0,
            leader: false,
        }
    }
}

/// The scenarios of the advisor lessons: the paper's three light configs,
/// started at different points of the cycle.
#[must_use]
pub fn advisor_scenarios() -> Vec<Scenario> {
    vec![
        Scenario::crosswalk("25/25 from green", 25.0, 25.0, 0.0),
        Scenario::crosswalk("25/25 from mid-red", 25.0, 25.0, 37.0),
        Scenario::crosswalk("40/10 late green", 40.0, 10.0, 30.0),
        Scenario::crosswalk("10/40 from red", 10.0, 40.0, 12.0),
    ]
}

/// The scenarios of the lost-SPaT lesson: the radio drops out, and while
/// it is out the operator changes the plan, so the last message's
/// prediction is wrong.
#[must_use]
pub fn outage_scenarios() -> Vec<Scenario> {
    let mut edited = Scenario::crosswalk("outage, plan edited meanwhile", 25.0, 25.0, 0.0);
    edited.outages_s = vec![(20.0, 90.0)];
    edited.edits = vec![PlanEdit {
        at_s: 22.0,
        green_s: 10.0,
        red_s: 40.0,
    }];
    let mut plain = Scenario::crosswalk("outage, plan unchanged", 25.0, 25.0, 10.0);
    plain.outages_s = vec![(30.0, 60.0)];
    vec![edited, plain]
}

/// The light plans the hidden scenarios draw from (green, red), s: the
/// paper's three and two between them.
const HIDDEN_PLANS: [(f64, f64); 5] = [
    (25.0, 25.0),
    (40.0, 10.0),
    (10.0, 40.0),
    (30.0, 20.0),
    (20.0, 30.0),
];

/// The hidden scenarios' numbers, the same for the same seed on every
/// machine (`SplitMix64`, seeded with the seed itself).
#[derive(Debug, Clone)]
pub(crate) struct Draw(rand_xoshiro::SplitMix64);

impl Draw {
    pub(crate) fn new(seed: u64) -> Self {
        use rand_xoshiro::rand_core::SeedableRng as _;
        Self(rand_xoshiro::SplitMix64::seed_from_u64(seed))
    }

    pub(crate) fn next(&mut self) -> u64 {
        rand_xoshiro::rand_core::Rng::next_u64(&mut self.0)
    }

    /// In [lo, hi), in half seconds.
    pub(crate) fn half_s(&mut self, lo: f64, hi: f64) -> f64 {
        let steps = ((hi - lo) * 2.0).max(1.0) as u64;
        lo + (self.next() % steps) as f64 / 2.0
    }

    pub(crate) fn plan(&mut self) -> (f64, f64) {
        HIDDEN_PLANS[(self.next() % HIDDEN_PLANS.len() as u64) as usize]
    }
}

/// The grader's scenarios for the advisor lessons, drawn from `seed`: no
/// student sees them before grading (`station lesson grade`).
#[must_use]
pub fn hidden_advisor_scenarios(seed: u64) -> Vec<Scenario> {
    let mut d = Draw::new(seed);
    (1..=4)
        .map(|k| {
            let (g, r) = d.plan();
            let at = d.half_s(0.0, g + r);
            Scenario::crosswalk(&format!("hidden {k}: {g}/{r} at {at} s"), g, r, at)
        })
        .collect()
}

/// The grader's scenarios for the lost-SPaT lesson, drawn from `seed`.
#[must_use]
pub fn hidden_outage_scenarios(seed: u64) -> Vec<Scenario> {
    let mut d = Draw::new(seed ^ 0x5eed);
    let (g, r) = d.plan();
    let mut edited = Scenario::crosswalk(
        &format!("hidden outage, plan edited, {g}/{r}"),
        g,
        r,
        d.half_s(0.0, g + r),
    );
    let start = d.half_s(15.0, 40.0);
    edited.outages_s = vec![(start, start + d.half_s(30.0, 70.0))];
    let (eg, er) = d.plan();
    edited.edits = vec![PlanEdit {
        at_s: start + 2.0,
        green_s: eg,
        red_s: er,
    }];
    let (g, r) = d.plan();
    let mut plain = Scenario::crosswalk(
        &format!("hidden outage, plan unchanged, {g}/{r}"),
        g,
        r,
        d.half_s(0.0, g + r),
    );
    let start = d.half_s(20.0, 50.0);
    plain.outages_s = vec![(start, start + d.half_s(20.0, 40.0))];
    vec![edited, plain]
}

/// The advisor lessons' scenarios: the published ones, or the hidden ones
/// of the grader's seed.
fn advisor_set(hidden: Option<u64>) -> Vec<Scenario> {
    hidden.map_or_else(advisor_scenarios, hidden_advisor_scenarios)
}

fn outage_set(hidden: Option<u64>) -> Vec<Scenario> {
    hidden.map_or_else(outage_scenarios, hidden_outage_scenarios)
}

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

// ANCHOR: paper_driver
/// The paper's rule with a student's `v = Δx/Δt`: everything around it
/// (when it is asked, the stop-line rule) is the published car's.
#[derive(Clone)]
pub struct PaperLesson {
    rule: PaperRule,
    speed: SpeedFn,
}
// ANCHOR_END: paper_driver

impl fmt::Debug for PaperLesson {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PaperLesson").finish_non_exhaustive()
    }
}

impl DriverLogic for PaperLesson {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        self.rule.command_with(p, lim, &*self.speed)
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 10 from the student's speed function.
#[must_use]
pub fn paper_lesson(speed: SpeedFn) -> Driver {
    Driver::Custom(Custom(Box::new(PaperLesson {
        rule: PaperRule::new(TARGET_MPS),
        speed,
    })))
}

// ANCHOR: advisor
/// A speed advisor of your own: at every step (50 ms) it sees what the car
/// perceives and says the speed to drive. The car keeps that speed within
/// its limits, and the project's stop-line rule still stops it at a red
/// it would reach (a stop your score counts).
pub trait Advisor: Clone + Send + fmt::Debug + 'static {
    fn advise(&mut self, p: &Perception) -> f64;
}
// ANCHOR_END: advisor

#[derive(Debug, Clone)]
struct Advised<A>(A);

impl<A: Advisor> DriverLogic for Advised<A> {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        let target = self.0.advise(p);
        let target = if target.is_finite() {
            target.clamp(0.0, p.speed_limit_mps)
        } else {
            0.0
        };
        let advisory = if target < TARGET_MPS - 0.05 {
            Advisory::Glide
        } else {
            Advisory::Cruise
        };
        match p.signal {
            Some(sig) => hold_and_guard(p, &sig, target, advisory, true, lim),
            None => lost_light(p, target, lim),
        }
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 11 from the student's advisor.
#[must_use]
pub fn advised<A: Advisor>(a: A) -> Driver {
    Driver::Custom(Custom(Box::new(Advised(a))))
}

// ANCHOR: fallback_driver
/// The non-adaptive car (it holds the paper's 5 mph and stops at a red it
/// would reach), planning with the light a student's function says it can
/// trust. No light to trust means red: it cannot know the light is green.
#[derive(Clone)]
pub struct FallbackLesson {
    trusted: TrustFn,
}
// ANCHOR_END: fallback_driver

impl fmt::Debug for FallbackLesson {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FallbackLesson").finish_non_exhaustive()
    }
}

/// A SPaT older than this is lost, s (the vehicle node's timeout).
pub const TIMEOUT_S: f64 = 0.3;

impl DriverLogic for FallbackLesson {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        // The non-adaptive car, seeing only the light the student trusts.
        let seen = Perception {
            signal: (self.trusted)(p.predicted, p.heard_age_s, TIMEOUT_S),
            ..*p
        };
        NonAdaptive {
            target_mps: TARGET_MPS,
        }
        .command(&seen, lim)
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 12 from the student's trust function.
#[must_use]
pub fn fallback_lesson(trusted: TrustFn) -> Driver {
    Driver::Custom(Custom(Box::new(FallbackLesson { trusted })))
}

/// The findings every driving lesson shares about the student's run of a
/// scenario: red-light crossings and unfinished laps, each with the
/// lesson's own explanation appended (`": …"`, or nothing).
pub(crate) fn crossed_or_unfinished(
    s: &ScenarioScore,
    red: &str,
    unfinished: &str,
    out: &mut Vec<String>,
) {
    let y = &s.runs[0];
    if y.red_light_crossings > 0 {
        out.push(format!(
            "{}: your car entered the crossing on red {} time(s){red}",
            s.scenario.name, y.red_light_crossings
        ));
    }
    if y.time_lost_s.is_none() {
        out.push(format!(
            "{}: your car did not finish its laps{unfinished}",
            s.scenario.name
        ));
    }
}

/// How close to the published rule lesson 10 must drive: ∫|a|dt and
/// average speed within this share of the paper rule's.
pub const SAME_AS_PAPER: f64 = 0.02;

/// Score lesson 10: the student's rule must drive as the published one
/// (on the hidden scenarios of seed `hidden`, if given).
#[must_use]
pub fn score_paper(speed: &SpeedFn, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&advisor_set(hidden), &|| paper_lesson(speed.clone()));
    let mut findings = Vec::new();
    for s in &scenarios {
        let (yours, paper) = (&s.runs[0], &s.runs[1]);
        crossed_or_unfinished(s, "", "", &mut findings);
        for (what, y, p) in [
            ("∫|a|dt", yours.abs_accel, paper.abs_accel),
            (
                "average speed",
                yours.avg_velocity_mps,
                paper.avg_velocity_mps,
            ),
        ] {
            if (y - p).abs() > SAME_AS_PAPER * p.abs().max(0.1) {
                findings.push(format!(
                    "{}: your rule's {what} is {y:.2}, the published rule's {p:.2}: it does not drive as the paper's code",
                    s.scenario.name
                ));
            }
        }
    }
    LessonScore {
        lesson: 10,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
}

/// Score lesson 11: no red crossing, no stop, and ∫|a|dt at most the paper
/// rule's over all scenarios.
#[must_use]
pub fn score_advisor<A: Advisor>(a: &A, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&advisor_set(hidden), &|| advised(a.clone()));
    let mut findings = Vec::new();
    let (mut yours, mut paper) = (0.0, 0.0);
    for s in &scenarios {
        let y = &s.runs[0];
        yours += y.abs_accel;
        paper += s.runs[1].abs_accel;
        crossed_or_unfinished(s, "", "", &mut findings);
        if y.stops > 0 {
            findings.push(format!(
                "{}: your car stopped {} time(s) (the stop-line rule braked for a red your speed would meet)",
                s.scenario.name, y.stops
            ));
        }
    }
    if yours > paper {
        findings.push(format!(
            "∫|a|dt over all scenarios: yours {yours:.2} m/s, the paper rule's {paper:.2}: smoother than the paper is the bar"
        ));
    }
    LessonScore {
        lesson: 11,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
}

/// Score lesson 12: no red crossing while the radio is out, and every lap
/// driven.
#[must_use]
pub fn score_fallback(trusted: &TrustFn, hidden: Option<u64>) -> LessonScore {
    let scenarios = compare(&outage_set(hidden), &|| fallback_lesson(trusted.clone()));
    let mut findings = Vec::new();
    for s in &scenarios {
        crossed_or_unfinished(
            s,
            ": during an outage the last message's green is a guess, not a green",
            ": once the SPaT is back it must drive on",
            &mut findings,
        );
    }
    LessonScore {
        lesson: 12,
        passed: findings.is_empty(),
        findings,
        scenarios,
        composite: None,
    }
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
