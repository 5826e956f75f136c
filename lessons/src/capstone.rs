//! The capstone's harness: the student's own localisation, light timing,
//! trust in the light, advisor and car following, each behind its trait,
//! composed into one car and scored on scenarios that mix what the course
//! taught one at a time: crosswalk and four-way lights, radio outages, GPS
//! noise on every distance the car measures, a car ahead. Beside the
//! student's car the same scenarios are driven by the ladder of baselines
//! (the paper's rule, then glide); the composite score puts ∫|a|dt, energy
//! and time lost in one number, lower is better, and a red-light crossing
//! or a collision fails the run whatever its score.

use std::fmt;

use vehicle::params::Limits;
use vehicle::perception::{hold_and_guard, lost_light, Advisory, Command, Perception, StopAhead};
use vehicle::signal::Signal;
use vehicle::{Custom, Driver, DriverKind, DriverLogic};

use crate::drive::{drive, Advisor, Draw, LessonScore, RunScore, Scenario, ScenarioScore};

/// Where the car is: the distance to the stop line from what the car
/// measured (`measured_m`, GPS noise and all) at `t_s`.
pub trait Localise: Clone + Send + fmt::Debug + 'static {
    fn distance_m(&mut self, measured_m: f64, t_s: f64) -> f64;
}

/// Which light to plan by: from the last SPaT's prediction and its age (s;
/// `None`: never heard), the light to believe, or `None` (plan as at red).
pub trait Trust: Clone + Send + fmt::Debug + 'static {
    fn trusted(&mut self, predicted: Option<Signal>, age_s: Option<f64>) -> Option<Signal>;
}

/// The car ahead: the acceleration the student's following allows at
/// speed `v_mps`, `gap_m` behind a car at `leader_mps`.
pub trait Follow: Clone + Send + fmt::Debug + 'static {
    fn accel(&mut self, v_mps: f64, gap_m: f64, leader_mps: f64) -> f64;
}

/// The student's car: one of each.
#[derive(Debug, Clone)]
pub struct Parts<L, T, A, F> {
    pub localise: L,
    pub trust: T,
    pub advisor: A,
    pub follow: F,
}

/// The parts as a car's driver, measuring distances with `noise_m` of
/// error (a seeded sequence: the same run twice is the same run).
#[derive(Debug, Clone)]
struct Composed<L, T, A, F> {
    parts: Parts<L, T, A, F>,
    noise_m: f64,
    draw: Draw,
}

impl<L: Localise, T: Trust, A: Advisor, F: Follow> Composed<L, T, A, F> {
    /// A normal draw (Box–Muller on two uniform ones).
    fn gauss(&mut self) -> f64 {
        let u = |x: u64| (f64::from(u32::try_from(x >> 32).unwrap_or(0)) + 0.5) / 4_294_967_296.0;
        let (a, b) = (u(self.draw.next()), u(self.draw.next()));
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

impl<L: Localise, T: Trust, A: Advisor, F: Follow> DriverLogic for Composed<L, T, A, F> {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        let noise = self.noise_m * self.gauss();
        let stop = p.stop.map(|s| StopAhead {
            distance_m: self.parts.localise.distance_m(s.distance_m + noise, p.t_s),
            ..s
        });
        let seen = Perception {
            stop,
            signal: self.parts.trust.trusted(p.predicted, p.heard_age_s),
            ..*p
        };
        let target = self.parts.advisor.advise(&seen);
        let target = if target.is_finite() {
            target.clamp(0.0, p.speed_limit_mps)
        } else {
            0.0
        };
        let mut c = match seen.signal {
            Some(sig) => hold_and_guard(&seen, &sig, target, Advisory::Glide, true, lim),
            None => lost_light(&seen, target, lim),
        };
        if let Some(l) = p.leader {
            let follow = self.parts.follow.accel(p.v_mps, l.gap_m, l.v_mps);
            if follow.is_finite() {
                c.a_mps2 = c.a_mps2.min(follow.max(-lim.max_brake_mps2));
            }
        }
        c
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The student's parts as a car's driver (for a launch file's
/// `driver: lesson-16`): distances as the car measures them, no noise
/// added.
#[must_use]
pub fn driver<L: Localise, T: Trust, A: Advisor, F: Follow>(parts: Parts<L, T, A, F>) -> Driver {
    Driver::Custom(Custom(Box::new(Composed {
        parts,
        noise_m: 0.0,
        draw: Draw::new(1),
    })))
}

/// The published scenarios: one of each thing the car must cope with.
#[must_use]
pub fn scenarios() -> Vec<Scenario> {
    let mut four_way = Scenario::crosswalk("four-way 25/5 from red", 25.0, 5.0, 27.0);
    four_way.mode = rsu::Mode::FourWay;
    let mut noisy = Scenario::crosswalk("crosswalk 25/25, GPS noise 0.5 m", 25.0, 25.0, 30.0);
    noisy.gps_noise_m = 0.5;
    let mut outage = Scenario::crosswalk("crosswalk 40/10, outage 20-70 s", 40.0, 10.0, 10.0);
    outage.outages_s = vec![(20.0, 70.0)];
    let mut leader = Scenario::crosswalk("crosswalk 10/40 behind a car", 10.0, 40.0, 5.0);
    leader.leader = true;
    vec![four_way, noisy, outage, leader]
}

/// The grader's scenarios, drawn from `seed`: six, each mixing a light
/// (either mode), its phase, GPS noise, maybe an outage, maybe a leader.
#[must_use]
pub fn hidden_scenarios(seed: u64) -> Vec<Scenario> {
    let mut d = Draw::new(seed ^ 0xca95_7011e);
    (1..=6)
        .map(|k| {
            let four_way = d.next().is_multiple_of(2);
            let (g, r) = if four_way {
                (d.half_s(15.0, 30.0), d.half_s(4.0, 8.0))
            } else {
                d.plan()
            };
            let cycle = if four_way { 2.0 * (g + r) } else { g + r };
            let mut s = Scenario::crosswalk(
                &format!(
                    "hidden {k}: {} {g}/{r}",
                    if four_way { "four-way" } else { "crosswalk" }
                ),
                g,
                r,
                d.half_s(0.0, cycle),
            );
            if four_way {
                s.mode = rsu::Mode::FourWay;
            }
            s.gps_noise_m = d.half_s(0.0, 1.5) / 2.0;
            if d.next().is_multiple_of(3) {
                let start = d.half_s(15.0, 60.0);
                s.outages_s = vec![(start, start + d.half_s(10.0, 40.0))];
            }
            s.leader = d.next().is_multiple_of(3);
            s
        })
        .collect()
}

/// The composite score of a run, lower is better: ∫|a|dt (m/s), plus the
/// energy (Wh) and a tenth of the time lost (s); `None` for a run that
/// crossed on red, collided or did not finish.
#[must_use]
pub fn composite(r: &RunScore) -> Option<f64> {
    let lost = r.time_lost_s?;
    (r.red_light_crossings == 0 && r.collisions == 0)
        .then_some(r.abs_accel + r.energy_wh + 0.1 * lost.max(0.0))
}

/// The composite over a set's runs of one driver (`index`: 0 the
/// student's, 1 the paper rule, 2 glide); `None` if any run fails.
#[must_use]
pub fn total(scores: &[ScenarioScore], index: usize) -> Option<f64> {
    scores.iter().map(|s| composite(&s.runs[index])).sum()
}

/// How far above the paper rule's composite a pass may be: the hidden
/// scenarios are drawn, and one draw can favour the paper's rule by a
/// point or two where a careful car waits.
pub const PAPER_SLACK: f64 = 0.05;

/// Score the capstone: every scenario (the hidden ones when the grader
/// gave a seed) with the student's car, the paper rule and glide. Passed:
/// no red crossing, no collision, every run finished, and a composite no
/// more than [`PAPER_SLACK`] above the paper rule's (the ladder's first
/// rung).
#[must_use]
pub fn score<L: Localise, T: Trust, A: Advisor, F: Follow>(
    parts: &Parts<L, T, A, F>,
    hidden: Option<u64>,
) -> LessonScore {
    let set = hidden.map_or_else(scenarios, hidden_scenarios);
    let scores: Vec<ScenarioScore> = set
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let yours = Driver::Custom(Custom(Box::new(Composed {
                parts: parts.clone(),
                noise_m: s.gps_noise_m,
                draw: Draw::new(0x5eed + k as u64),
            })));
            ScenarioScore {
                scenario: s.clone(),
                runs: vec![
                    drive(s, "yours", yours),
                    drive(s, "paper", Driver::new(DriverKind::Paper, 1)),
                    drive(s, "glide", Driver::new(DriverKind::Glide, 1)),
                ],
            }
        })
        .collect();
    let mut findings = Vec::new();
    for s in &scores {
        let y = &s.runs[0];
        crate::drive::crossed_or_unfinished(s, "", " (two each)", &mut findings);
        if y.collisions > 0 {
            findings.push(format!(
                "{}: your car collided {} time(s)",
                s.scenario.name, y.collisions
            ));
        }
    }
    let (yours, paper, glide) = (total(&scores, 0), total(&scores, 1), total(&scores, 2));
    if let (Some(y), Some(p)) = (yours, paper) {
        if y > p * (1.0 + PAPER_SLACK) {
            findings.push(format!(
                "composite {y:.1}, the paper rule's {p:.1}: the first rung of the ladder is to drive about as well as the paper's rule (within {:.0} %)",
                PAPER_SLACK * 100.0
            ));
        }
    }
    LessonScore {
        lesson: 16,
        passed: findings.is_empty(),
        findings,
        scenarios: scores,
        composite: Some(crate::drive::Composite {
            yours,
            paper,
            glide,
        }),
    }
}

/// What a car perceives `dx_m` before a stop line (an 8.3 m zone) at
/// 2 m/s with a 3 m/s limit, its light `state` with `left_s` to go and
/// `next_s` of the next state, freshly heard: for the capstone's tests.
#[must_use]
pub fn sample_perception(
    dx_m: f64,
    state: rsu::LightState,
    left_s: f64,
    next_s: f64,
) -> Perception {
    let sig = Signal {
        state,
        time_left_s: Some(left_s),
        next_duration_s: Some(next_s),
        cycle_s: Some(left_s + next_s),
    };
    Perception {
        t_s: 0.0,
        v_mps: 2.0,
        stop: Some(StopAhead {
            distance_m: dx_m,
            zone_m: 8.3,
        }),
        clearing: false,
        position_sd_m: 0.0,
        signal: Some(sig),
        light_mode: vehicle::signal::LightMode::Fresh,
        predicted: Some(sig),
        heard_age_s: Some(0.05),
        updated: false,
        lap_m: Some(75.7),
        lamp: sig,
        speed_limit_mps: 3.0,
        leader: None,
        route_left_m: None,
        conflict_green_s: None,
        line_slot: None,
    }
}
