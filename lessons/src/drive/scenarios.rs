//! The driving lessons' scenarios: the ones a student sees and the
//! grader's hidden ones, drawn from a seed.

#[allow(clippy::wildcard_imports)]
use super::*;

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
pub(super) fn advisor_set(hidden: Option<u64>) -> Vec<Scenario> {
    hidden.map_or_else(advisor_scenarios, hidden_advisor_scenarios)
}

pub(super) fn outage_set(hidden: Option<u64>) -> Vec<Scenario> {
    hidden.map_or_else(outage_scenarios, hidden_outage_scenarios)
}
