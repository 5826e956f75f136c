//! The SPaT (signal phase and timing) snapshot the RSU broadcasts.

use std::time::Duration;

use crate::plan::{LightState, Mode};

/// One signal group's state and timing at the snapshot's time.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupTiming {
    pub name: String,
    pub state: LightState,
    /// Time until the state changes; `None` if it holds (manual mode).
    pub time_left: Option<Duration>,
    pub next_state: Option<LightState>,
    /// How long the next state lasts once it begins.
    pub next_duration: Option<Duration>,
    /// Earliest and latest time the state can end (J2735 minEndTime and
    /// maxEndTime); equal for fixed-time control.
    pub min_end: Option<Duration>,
    pub max_end: Option<Duration>,
}

/// The paper's three values per approach, as its topics carry them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperLight {
    /// `state` (`std_msgs/Bool`): true when green.
    pub green: bool,
    /// `time_to_next_state` (sent as `std_msgs/Time`).
    pub time_to_next_state: Duration,
    /// `duration_of_next_state` (`std_msgs/Int32`), whole seconds.
    pub duration_of_next_state_s: i32,
}

impl GroupTiming {
    /// The paper's values; `None` when the state holds with no timing.
    #[must_use]
    pub fn paper(&self) -> Option<PaperLight> {
        let next = self.next_duration?;
        Some(PaperLight {
            green: self.state.is_green(),
            time_to_next_state: self.time_left?,
            duration_of_next_state_s: i32::try_from(next.as_secs_f64().round() as i64)
                .unwrap_or(i32::MAX),
        })
    }
}

/// What the RSU broadcasts, ten times a second.
#[derive(Debug, Clone, PartialEq)]
pub struct Spat {
    /// Phases begun since the controller started: changes exactly when the
    /// lights do, so a receiver can tell a new phase from a repeat.
    pub seq: u64,
    /// The controller time of the snapshot.
    pub timestamp: Duration,
    pub mode: Mode,
    /// Cycle length of the plan in force; `None` in manual mode.
    pub cycle: Option<Duration>,
    pub groups: Vec<GroupTiming>,
    /// An accepted edit waits for the next phase boundary (the timing
    /// after it, in `groups`, is already the new plan's): a car that loses
    /// the light with this set cannot keep predicting it.
    pub plan_pending: bool,
}

impl Spat {
    /// The snapshot with every group red and holding (no timing): what the
    /// RSU sends and its lamps show while the operator's all-stop is set.
    /// The plan runs on underneath and is sent again on release.
    #[must_use]
    pub fn all_red(mut self) -> Self {
        for g in &mut self.groups {
            g.state = LightState::Red;
            g.time_left = None;
            g.next_state = None;
            g.next_duration = None;
            g.min_end = None;
            g.max_end = None;
        }
        self.plan_pending = false;
        self
    }

    #[must_use]
    pub fn group(&self, name: &str) -> Option<&GroupTiming> {
        self.groups.iter().find(|g| g.name == name)
    }
}

fn v2x_light(s: LightState) -> v2x::spatem::LightState {
    match s {
        LightState::Red => v2x::spatem::LightState::Red,
        LightState::Green => v2x::spatem::LightState::Green,
        LightState::Yellow => v2x::spatem::LightState::Yellow,
        LightState::Dark => v2x::spatem::LightState::Dark,
    }
}

impl Spat {
    /// The snapshot as the broadcast's SPATEM takes it ([`v2x::spatem`]).
    #[must_use]
    pub fn v2x(&self) -> v2x::spatem::Snapshot {
        v2x::spatem::Snapshot {
            phase_count: self.seq,
            manual: self.mode == Mode::Manual,
            plan_pending: self.plan_pending,
            cycle_s: self.cycle.map(|c| c.as_secs_f64()),
            groups: self
                .groups
                .iter()
                .map(|g| v2x::spatem::GroupLight {
                    name: g.name.clone(),
                    state: v2x_light(g.state),
                    time_left_s: g.time_left.map(|d| d.as_secs_f64()),
                    next_state: g.next_state.map(v2x_light),
                    next_duration_s: g.next_duration.map(|d| d.as_secs_f64()),
                })
                .collect(),
        }
    }
}
