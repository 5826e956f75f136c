//! Signal plans: groups, states, modes and their phases.

use std::time::Duration;

use serde::{Deserialize, Serialize};

/// Longest phase a plan may configure, seconds. SPaT timing (SAE J2735
/// TimeMark) cannot say "ends in more than an hour", so neither do we.
pub const MAX_PHASE_S: f64 = 3600.0;

// ANCHOR: floors
/// Shortest green a plan may configure, seconds. Signal timing practice
/// (ITE Traffic Signal Timing Manual, FHWA 2008, §5.3.2; MUTCD 2009
/// §4D.26) gives vehicles a minimum green of 4–7 s so that a driver who
/// sees the green start can react and move off; we take the low end, for a
/// parking lot at walking speeds. A green as short as 1e-9 s would be a
/// green no car can use, and one a car told "green" could not react to.
pub const MIN_GREEN_S: f64 = 4.0;

/// Shortest red (the all-red clearance in four-way mode), seconds. The
/// same practice gives a red clearance interval of 1–2 s between
/// conflicting greens (MUTCD 2009 §4D.26: "should not exceed 6 s"), so a
/// car that entered on the last of a green leaves the zone before the
/// crossing approach goes; four-way mode can never run without it.
pub const MIN_CLEARANCE_S: f64 = 1.0;
// ANCHOR_END: floors

/// What one signal group shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightState {
    Red,
    Green,
    /// Flashing yellow: the fault display (and the lamp board's link-lost).
    Yellow,
    /// Lamps off.
    Dark,
}

impl LightState {
    #[must_use]
    pub fn is_green(self) -> bool {
        self == Self::Green
    }
}

/// How the groups take turns. Its names (`crosswalk`, `four-way`,
/// `manual`) are one table, [`Mode::ALL`] with [`Mode::name`]: `Display`,
/// `FromStr`, serde, the nodes' arguments and parameters, the console and
/// the launch files all read it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "&'static str")]
pub enum Mode {
    /// All groups green together, then all red while pedestrians cross.
    Crosswalk,
    /// Groups green one at a time, each green followed by an all-red
    /// clearance (its length is the red setting, as in the paper's code).
    FourWay,
    /// The operator holds a display until told otherwise.
    Manual,
}

impl Mode {
    /// Every mode, in the order the console cycles through them.
    pub const ALL: [Self; 3] = [Self::Crosswalk, Self::FourWay, Self::Manual];

    /// The mode's name in files, on the command line and on the wire.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Crosswalk => "crosswalk",
            Self::FourWay => "four-way",
            Self::Manual => "manual",
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A mode name that is not one of [`Mode::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown mode {0:?}: expected crosswalk, four-way or manual")]
pub struct UnknownMode(pub String);

impl std::str::FromStr for Mode {
    type Err = UnknownMode;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMode(s.to_owned()))
    }
}

impl TryFrom<String> for Mode {
    type Error = UnknownMode;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<Mode> for &'static str {
    fn from(m: Mode) -> Self {
        m.name()
    }
}

/// What manual mode holds.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Hold {
    #[default]
    AllRed,
    /// One group green, the others red.
    Green(String),
    /// All groups flashing yellow.
    Flashing,
    Dark,
}

/// A plan as written in a file or sent by the operator, before validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanConfig {
    /// Signal group names, one per approach, in four-way order.
    pub groups: Vec<String>,
    pub mode: Mode,
    pub green_s: f64,
    pub red_s: f64,
    /// Pairs of groups whose movements cross: never green together.
    #[serde(default)]
    pub conflicts: Vec<[String; 2]>,
    /// What manual mode shows.
    #[serde(default)]
    pub hold: Hold,
}

/// Why a plan was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("{field}: {value} s is not a duration in (0, {MAX_PHASE_S}] s")]
    Duration { field: &'static str, value: f64 },
    /// A duration under a safety floor ([`MIN_GREEN_S`], [`MIN_CLEARANCE_S`]).
    #[error("{field}: {value} s is under the {floor} of {min} s")]
    Floor {
        field: &'static str,
        value: f64,
        floor: &'static str,
        min: f64,
    },
    #[error("groups: a plan needs at least one signal group")]
    NoGroups,
    #[error("groups: {0:?} is empty or appears twice")]
    BadGroup(String),
    #[error("{field}: {name:?} is not one of the plan's groups")]
    UnknownGroup { field: &'static str, name: String },
    #[error("mode: crosswalk turns every group green together, but {0:?} and {1:?} conflict")]
    ConflictingCrosswalk(String, String),
    #[error("groups: an edit may not change the signal groups (have {have:?}, asked {asked:?})")]
    GroupsChanged {
        have: Vec<String>,
        asked: Vec<String>,
    },
}

/// A validated plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalPlan {
    config: PlanConfig,
    green: Duration,
    red: Duration,
    conflicts: Vec<(usize, usize)>,
}

/// One step of the cycle: what every group shows and for how long
/// (`None`: until the operator changes it).
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub states: Vec<LightState>,
    pub duration: Option<Duration>,
}

/// A phase duration: finite, in (0, [`MAX_PHASE_S`]], and at least its
/// safety floor (`floor` names it in the refusal).
fn duration(
    field: &'static str,
    value: f64,
    floor: &'static str,
    min: f64,
) -> Result<Duration, PlanError> {
    if !(value.is_finite() && value > 0.0 && value <= MAX_PHASE_S) {
        Err(PlanError::Duration { field, value })
    } else if value < min {
        Err(PlanError::Floor {
            field,
            value,
            floor,
            min,
        })
    } else {
        Ok(Duration::from_secs_f64(value))
    }
}

impl PlanConfig {
    /// The fixed-time plan of the paper's lot: these groups, a mode, green
    /// and red durations, no conflicts declared, manual mode holding all
    /// red. Every part of the project that builds a plan from a mode and
    /// two durations builds it here.
    #[must_use]
    pub fn fixed<S: Into<String>>(
        groups: impl IntoIterator<Item = S>,
        mode: Mode,
        green_s: f64,
        red_s: f64,
    ) -> Self {
        Self {
            groups: groups.into_iter().map(Into::into).collect(),
            mode,
            green_s,
            red_s,
            conflicts: Vec::new(),
            hold: Hold::AllRed,
        }
    }
}

impl SignalPlan {
    /// [`PlanConfig::fixed`], validated.
    pub fn fixed(groups: &[&str], mode: Mode, green_s: f64, red_s: f64) -> Result<Self, PlanError> {
        Self::new(PlanConfig::fixed(
            groups.iter().copied(),
            mode,
            green_s,
            red_s,
        ))
    }

    pub fn new(config: PlanConfig) -> Result<Self, PlanError> {
        let green = duration("green_s", config.green_s, "minimum green", MIN_GREEN_S)?;
        let red = duration(
            "red_s",
            config.red_s,
            if config.mode == Mode::FourWay {
                "minimum all-red clearance"
            } else {
                "minimum red"
            },
            MIN_CLEARANCE_S,
        )?;
        if config.groups.is_empty() {
            return Err(PlanError::NoGroups);
        }
        for (i, g) in config.groups.iter().enumerate() {
            if g.trim().is_empty() || config.groups[..i].contains(g) {
                return Err(PlanError::BadGroup(g.clone()));
            }
        }
        let index =
            |field, name: &String| {
                config.groups.iter().position(|g| g == name).ok_or_else(|| {
                    PlanError::UnknownGroup {
                        field,
                        name: name.clone(),
                    }
                })
            };
        let mut conflicts = Vec::new();
        for [a, b] in &config.conflicts {
            conflicts.push((index("conflicts", a)?, index("conflicts", b)?));
        }
        if let Hold::Green(g) = &config.hold {
            index("hold", g)?;
        }
        if config.mode == Mode::Crosswalk {
            if let Some([a, b]) = config.conflicts.iter().find(|[a, b]| a != b) {
                return Err(PlanError::ConflictingCrosswalk(a.clone(), b.clone()));
            }
        }
        Ok(Self {
            config,
            green,
            red,
            conflicts,
        })
    }

    #[must_use]
    pub fn config(&self) -> &PlanConfig {
        &self.config
    }

    #[must_use]
    pub fn groups(&self) -> &[String] {
        &self.config.groups
    }

    #[must_use]
    pub fn mode(&self) -> Mode {
        self.config.mode
    }

    #[must_use]
    pub fn green(&self) -> Duration {
        self.green
    }

    #[must_use]
    pub fn red(&self) -> Duration {
        self.red
    }

    /// Whether groups `a` and `b` (indices) may never be green together.
    #[must_use]
    pub fn conflict(&self, a: usize, b: usize) -> bool {
        self.conflicts
            .iter()
            .any(|&(x, y)| (x, y) == (a, b) || (x, y) == (b, a))
    }

    /// The cycle's phases, in order.
    #[must_use]
    pub fn phases(&self) -> Vec<Phase> {
        let n = self.config.groups.len();
        let all = |s| vec![s; n];
        let timed = |states, d| Phase {
            states,
            duration: Some(d),
        };
        match self.config.mode {
            Mode::Crosswalk => vec![
                timed(all(LightState::Green), self.green),
                timed(all(LightState::Red), self.red),
            ],
            Mode::FourWay => (0..n)
                .flat_map(|g| {
                    let mut states = all(LightState::Red);
                    states[g] = LightState::Green;
                    [
                        timed(states, self.green),
                        timed(all(LightState::Red), self.red),
                    ]
                })
                .collect(),
            Mode::Manual => {
                let states = match &self.config.hold {
                    Hold::AllRed => all(LightState::Red),
                    Hold::Flashing => all(LightState::Yellow),
                    Hold::Dark => all(LightState::Dark),
                    Hold::Green(g) => self
                        .config
                        .groups
                        .iter()
                        .map(|x| {
                            if x == g {
                                LightState::Green
                            } else {
                                LightState::Red
                            }
                        })
                        .collect(),
                };
                vec![Phase {
                    states,
                    duration: None,
                }]
            }
        }
    }

    /// The index of the all-red phase a plan starts with after a mode change,
    /// so a change of mode always passes through a clearance.
    #[must_use]
    pub fn entry_phase(&self) -> usize {
        match self.config.mode {
            Mode::Crosswalk => 1,
            Mode::FourWay => 2 * self.config.groups.len() - 1,
            Mode::Manual => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_are_refused_with_field_and_value() {
        for bad in [0.0, -5.0, f64::NAN, f64::INFINITY, 3600.5] {
            let err = SignalPlan::fixed(&["a"], Mode::Crosswalk, bad, 10.0).unwrap_err();
            assert!(
                matches!(err, PlanError::Duration { field: "green_s", value } if value.to_bits() == bad.to_bits()),
                "{err}"
            );
        }
        let err = SignalPlan::fixed(&["a"], Mode::Crosswalk, 10.0, 0.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "red_s: 0 s is not a duration in (0, 3600] s"
        );
    }

    #[test]
    fn safety_floors_are_named_in_the_refusal() {
        let err = SignalPlan::fixed(&["a"], Mode::Crosswalk, 1e-9, 10.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "green_s: 0.000000001 s is under the minimum green of 4 s"
        );
        let err = SignalPlan::fixed(&["a", "b"], Mode::FourWay, 10.0, 1e-9).unwrap_err();
        assert_eq!(
            err.to_string(),
            "red_s: 0.000000001 s is under the minimum all-red clearance of 1 s"
        );
        let err = SignalPlan::fixed(&["a"], Mode::Crosswalk, 10.0, 0.5).unwrap_err();
        assert!(err.to_string().contains("minimum red of 1 s"), "{err}");
        SignalPlan::fixed(&["a", "b"], Mode::FourWay, MIN_GREEN_S, MIN_CLEARANCE_S).unwrap();
    }

    proptest::proptest! {
        /// Whatever durations an edit asks for, an accepted four-way plan
        /// puts an all-red of at least the floor between any two greens.
        #[test]
        fn four_way_never_drops_the_clearance(green in 0.0f64..30.0, red in 0.0f64..5.0, n in 2usize..5) {
            let names: Vec<String> = (0..n).map(|i| format!("g{i}")).collect();
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            if let Ok(plan) = SignalPlan::fixed(&names, Mode::FourWay, green, red) {
                let phases = plan.phases();
                for (i, p) in phases.iter().enumerate() {
                    if p.states.contains(&LightState::Green) {
                        let next = &phases[(i + 1) % phases.len()];
                        proptest::prop_assert!(next.states.iter().all(|s| *s == LightState::Red));
                        proptest::prop_assert!(next.duration.unwrap().as_secs_f64() >= MIN_CLEARANCE_S);
                    }
                }
            }
        }
    }

    #[test]
    fn crosswalk_with_conflicting_groups_is_refused() {
        let err = SignalPlan::new(PlanConfig {
            groups: vec!["n".into(), "e".into()],
            mode: Mode::Crosswalk,
            green_s: 10.0,
            red_s: 10.0,
            conflicts: vec![["n".into(), "e".into()]],
            hold: Hold::AllRed,
        })
        .unwrap_err();
        assert!(err.to_string().contains("conflict"), "{err}");
    }

    #[test]
    fn four_way_alternates_with_all_red() {
        use LightState::{Green as G, Red as R};
        let plan = SignalPlan::fixed(&["n", "e"], Mode::FourWay, 25.0, 5.0).unwrap();
        let phases = plan.phases();
        let states: Vec<_> = phases.iter().map(|p| p.states.clone()).collect();
        assert_eq!(states, vec![vec![G, R], vec![R, R], vec![R, G], vec![R, R]]);
        assert_eq!(phases[plan.entry_phase()].states, vec![R, R]);
    }

    #[test]
    fn mode_names_are_one_table() {
        for m in Mode::ALL {
            assert_eq!(m.to_string().parse::<Mode>(), Ok(m));
            let yaml = format!("{:?}", m.name());
            let back: Mode = serde_json::from_str(&yaml).unwrap();
            assert_eq!(back, m);
            assert_eq!(serde_json::to_string(&m).unwrap(), yaml);
        }
        assert_eq!(
            "flying".parse::<Mode>().unwrap_err().to_string(),
            "unknown mode \"flying\": expected crosswalk, four-way or manual"
        );
        let err = serde_json::from_str::<Mode>("\"Four-Way\"").unwrap_err();
        assert!(
            err.to_string().contains("unknown mode \"Four-Way\""),
            "{err}"
        );
    }

    #[test]
    fn unknown_hold_group_is_named() {
        let mut c = SignalPlan::fixed(&["n"], Mode::Manual, 5.0, 5.0)
            .unwrap()
            .config()
            .clone();
        c.hold = Hold::Green("x".into());
        assert_eq!(
            SignalPlan::new(c).unwrap_err().to_string(),
            "hold: \"x\" is not one of the plan's groups"
        );
    }
}
