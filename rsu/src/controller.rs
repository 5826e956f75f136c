//! The fixed-time controller: which phase is on at time `t`.
//!
//! Time is a [`Duration`] since any epoch the caller picks (the simulator's
//! start, or the Unix epoch on a real RSU); integer nanoseconds, so phase
//! boundaries never drift however long the light runs.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::plan::{Phase, PlanConfig, PlanError, SignalPlan};
use crate::spat::{GroupTiming, Spat};

/// An accepted edit, with the phases it will run and where it enters them.
#[derive(Debug, Clone)]
struct Pending {
    plan: SignalPlan,
    phases: Vec<Phase>,
    first: usize,
}

/// Runs a [`SignalPlan`] from a start time. Queries move it forward; a time
/// earlier than the last one asked is read as the last one (it never runs
/// backwards).
#[derive(Debug, Clone)]
pub struct Controller {
    plan: SignalPlan,
    phases: Vec<Phase>,
    /// The plan that takes over at the next phase boundary.
    pending: Option<Pending>,
    index: usize,
    phase_start: Duration,
    /// Phases begun since the start: the SPaT's sequence number.
    count: u64,
}

fn cycle_of(phases: &[Phase]) -> Option<Duration> {
    phases.iter().map(|p| p.duration).sum()
}

/// Everything a [`Controller`] needs to go on where it was: the plan in
/// force, the phase it is in and since when, the phases begun, and an
/// accepted edit still waiting for its boundary. What a restarted RSU
/// reads back, so its cycle and the operator's edit survive the restart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    pub plan: PlanConfig,
    pub phase_index: usize,
    /// Start of that phase, ns on the controller's time line.
    pub phase_start_ns: u64,
    pub phase_count: u64,
    #[serde(default)]
    pub pending: Option<PendingCheckpoint>,
}

/// An accepted edit in a [`Checkpoint`]: its plan and the phase it enters at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PendingCheckpoint {
    pub plan: PlanConfig,
    pub first_phase: usize,
}

/// Why a [`Checkpoint`] cannot be resumed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResumeError {
    #[error("{field}: {source}")]
    Plan {
        field: &'static str,
        source: PlanError,
    },
    #[error("{field}: {value} is not a phase of the plan (it has {phases})")]
    Phase {
        field: &'static str,
        value: usize,
        phases: usize,
    },
    #[error("pending.plan.groups: {asked:?} are not the groups in force {have:?}")]
    Groups {
        have: Vec<String>,
        asked: Vec<String>,
    },
}

/// A checkpoint's plan validated, with its phases, and a phase index
/// within them; errors name the fields.
fn checked(
    cfg: PlanConfig,
    plan_field: &'static str,
    index: usize,
    index_field: &'static str,
) -> Result<(SignalPlan, Vec<Phase>), ResumeError> {
    let plan = SignalPlan::new(cfg).map_err(|source| ResumeError::Plan {
        field: plan_field,
        source,
    })?;
    let phases = plan.phases();
    if index >= phases.len() {
        return Err(ResumeError::Phase {
            field: index_field,
            value: index,
            phases: phases.len(),
        });
    }
    Ok((plan, phases))
}

impl Controller {
    #[must_use]
    pub fn new(plan: SignalPlan, start: Duration) -> Self {
        Self {
            phases: plan.phases(),
            plan,
            pending: None,
            index: 0,
            phase_start: start,
            count: 0,
        }
    }

    /// The plan in force now.
    #[must_use]
    pub fn plan(&self) -> &SignalPlan {
        &self.plan
    }

    /// An accepted edit not yet in force.
    #[must_use]
    pub fn pending(&self) -> Option<&SignalPlan> {
        self.pending.as_ref().map(|p| &p.plan)
    }

    #[must_use]
    pub fn phase(&self) -> &Phase {
        &self.phases[self.index]
    }

    #[must_use]
    pub fn phase_index(&self) -> usize {
        self.index
    }

    #[must_use]
    pub fn phase_start(&self) -> Duration {
        self.phase_start
    }

    /// When the current phase ends; `None` while manual mode holds.
    #[must_use]
    pub fn phase_end(&self) -> Option<Duration> {
        self.phase().duration.map(|d| self.phase_start + d)
    }

    /// Phases begun since the start.
    #[must_use]
    pub fn phase_count(&self) -> u64 {
        self.count
    }

    /// The cycle length of the plan in force; `None` in manual mode.
    #[must_use]
    pub fn cycle(&self) -> Option<Duration> {
        cycle_of(&self.phases)
    }

    /// Move to time `now`.
    pub fn advance(&mut self, now: Duration) {
        // Skip whole cycles at once when nothing is pending, so a query an
        // hour later costs the same as one a second later.
        if let (None, Some(cycle)) = (&self.pending, self.cycle()) {
            let elapsed = now.saturating_sub(self.phase_start).as_nanos();
            let cycles = (elapsed / cycle.as_nanos()).saturating_sub(1);
            if cycles > 0 {
                let skip = cycle.as_nanos() * cycles;
                self.phase_start += Duration::from_nanos(u64::try_from(skip).unwrap_or(u64::MAX));
                self.count += self.phases.len() as u64 * u64::try_from(cycles).unwrap_or(u64::MAX);
            }
        }
        while let Some(end) = self.phase_end() {
            if now < end {
                break;
            }
            self.phase_start = end;
            self.count += 1;
            self.index = match self.pending.take() {
                Some(next) => {
                    self.plan = next.plan;
                    self.phases = next.phases;
                    next.first
                }
                None => (self.index + 1) % self.phases.len(),
            };
        }
    }

    /// Ask for a new plan (mode or durations). It takes effect at the next
    /// phase boundary, returned; a change of mode enters through all red. In
    /// manual mode there is no boundary: it takes effect at `now`. A refused
    /// edit changes nothing.
    pub fn edit(&mut self, next: SignalPlan, now: Duration) -> Result<Duration, PlanError> {
        if next.groups() != self.plan.groups() {
            return Err(PlanError::GroupsChanged {
                have: self.plan.groups().to_vec(),
                asked: next.groups().to_vec(),
            });
        }
        self.advance(now);
        let phases = next.phases();
        let mode_changed = next.mode() != self.plan.mode();
        if let Some(end) = self.phase_end() {
            let first = if mode_changed {
                next.entry_phase()
            } else {
                (self.index + 1) % phases.len()
            };
            self.pending = Some(Pending {
                plan: next,
                phases,
                first,
            });
            Ok(end)
        } else {
            self.phase_start = self.phase_start.max(now);
            self.count += 1;
            self.index = if mode_changed { next.entry_phase() } else { 0 };
            self.phases = phases;
            self.plan = next;
            Ok(self.phase_start)
        }
    }

    /// Where the controller is, to [`resume`](Self::resume) from.
    #[must_use]
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            plan: self.plan.config().clone(),
            phase_index: self.index,
            phase_start_ns: u64::try_from(self.phase_start.as_nanos()).unwrap_or(u64::MAX),
            phase_count: self.count,
            pending: self.pending.as_ref().map(|p| PendingCheckpoint {
                plan: p.plan.config().clone(),
                first_phase: p.first,
            }),
        }
    }

    /// A controller exactly where `cp` left one: every plan validated again
    /// (the safety floors too), every phase index within its plan.
    pub fn resume(cp: Checkpoint) -> Result<Self, ResumeError> {
        let (plan, phases) = checked(cp.plan, "plan", cp.phase_index, "phase_index")?;
        let pending = cp
            .pending
            .map(|p| {
                let (next, next_phases) =
                    checked(p.plan, "pending.plan", p.first_phase, "pending.first_phase")?;
                if next.groups() != plan.groups() {
                    return Err(ResumeError::Groups {
                        have: plan.groups().to_vec(),
                        asked: next.groups().to_vec(),
                    });
                }
                Ok(Pending {
                    plan: next,
                    phases: next_phases,
                    first: p.first_phase,
                })
            })
            .transpose()?;
        Ok(Self {
            plan,
            phases,
            pending,
            index: cp.phase_index,
            phase_start: Duration::from_nanos(cp.phase_start_ns),
            count: cp.phase_count,
        })
    }

    /// The phases after the current one, with a pending edit applied at the
    /// next boundary exactly as [`advance`](Self::advance) applies it.
    fn upcoming(&self) -> impl Iterator<Item = &Phase> + '_ {
        let (phases, first) = match &self.pending {
            Some(p) => (&p.phases, p.first),
            None => (&self.phases, (self.index + 1) % self.phases.len()),
        };
        (0..).map(move |k| &phases[(first + k) % phases.len()])
    }

    /// The SPaT at `now` (moves the controller to `now` first).
    pub fn snapshot(&mut self, now: Duration) -> Spat {
        self.advance(now);
        let now = now.max(self.phase_start);
        // Enough phases to see every group change state twice.
        let horizon = 2 * self
            .phases
            .len()
            .max(self.pending.as_ref().map_or(0, |p| p.phases.len()))
            + 2;
        let groups = self
            .plan
            .groups()
            .iter()
            .enumerate()
            .map(|(g, name)| self.timing(g, name, now, horizon))
            .collect();
        Spat {
            seq: self.count,
            timestamp: now,
            mode: self.plan.mode(),
            cycle: self.cycle(),
            groups,
            plan_pending: self.pending.is_some(),
        }
    }

    fn timing(&self, g: usize, name: &str, now: Duration, horizon: usize) -> GroupTiming {
        let state = self.phase().states[g];
        // End of the current state's run (`None`: it holds forever), then
        // the next state and the length of its run.
        let mut end = self.phase_end();
        let mut next_state = None;
        let mut next_duration = Some(Duration::ZERO);
        for p in self.upcoming().take(horizon) {
            let Some(e) = end else { break };
            let s = p.states[g];
            if next_state.is_none() {
                if s == state {
                    end = p.duration.map(|d| e + d);
                    continue;
                }
                next_state = Some(s);
            } else if next_state != Some(s) {
                break;
            }
            next_duration = next_duration.zip(p.duration).map(|(a, d)| a + d);
            if p.duration.is_none() {
                break;
            }
        }
        if next_state.is_none() {
            end = None;
        }
        GroupTiming {
            name: name.to_owned(),
            state,
            time_left: end.map(|e| e.saturating_sub(now)),
            next_state,
            next_duration: next_state.and(next_duration),
            min_end: end,
            max_end: end,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Hold, LightState, Mode, PlanConfig};
    use proptest::prelude::*;

    const G: LightState = LightState::Green;
    const R: LightState = LightState::Red;

    fn s(x: f64) -> Duration {
        Duration::from_secs_f64(x)
    }

    fn plan(mode: Mode, green: f64, red: f64) -> SignalPlan {
        SignalPlan::fixed(&["northbound", "eastbound"], mode, green, red).unwrap()
    }

    #[test]
    fn crosswalk_timing_matches_the_paper_values() {
        let mut c = Controller::new(plan(Mode::Crosswalk, 25.0, 10.0), s(100.0));
        let spat = c.snapshot(s(110.0));
        let nb = spat.group("northbound").unwrap();
        assert_eq!(nb.state, G);
        assert_eq!(nb.time_left, Some(s(15.0)));
        assert_eq!((nb.next_state, nb.next_duration), (Some(R), Some(s(10.0))));
        assert_eq!(nb.min_end, Some(s(125.0)));
        assert_eq!(spat.cycle, Some(s(35.0)));
        let paper = nb.paper().unwrap();
        assert!(paper.green);
        assert_eq!(paper.duration_of_next_state_s, 10);
        // In red, the next state is green for 25 s.
        let spat = c.snapshot(s(130.0));
        let nb = spat.group("northbound").unwrap();
        assert_eq!(
            (nb.state, nb.time_left, nb.next_duration),
            (R, Some(s(5.0)), Some(s(25.0)))
        );
        assert_eq!(spat.seq, 1);
    }

    /// A controller resumed from its checkpoint, at any moment and with an
    /// edit pending or not, shows what the original shows from then on.
    #[test]
    fn a_resumed_controller_goes_on_exactly_where_it_was() {
        for mode in [Mode::Crosswalk, Mode::FourWay] {
            for (t_cp, edit) in [(3.0, None), (37.0, Some(s(31.0))), (90.5, Some(s(90.0)))] {
                let mut a = Controller::new(plan(mode, 25.0, 5.0), s(1.0));
                if let Some(at) = edit {
                    a.edit(plan(mode, 12.0, 6.0), at).unwrap();
                }
                a.advance(s(t_cp));
                let cp = a.checkpoint();
                assert_eq!(cp.pending.is_some(), a.pending().is_some());
                let text = serde_json::to_string(&cp).unwrap();
                let mut b = Controller::resume(serde_json::from_str(&text).unwrap()).unwrap();
                for k in 0..400 {
                    let t = s(t_cp + f64::from(k) * 0.7);
                    assert_eq!(
                        a.snapshot(t),
                        b.snapshot(t),
                        "{mode:?}, checkpoint at {t_cp} s, edit {edit:?}: differs at {t:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_checkpoint_that_does_not_fit_its_plan_is_refused_by_field() {
        let c = Controller::new(plan(Mode::FourWay, 25.0, 5.0), Duration::ZERO);
        let mut cp = c.checkpoint();
        cp.phase_index = 9;
        assert_eq!(
            Controller::resume(cp.clone()).unwrap_err().to_string(),
            "phase_index: 9 is not a phase of the plan (it has 4)"
        );
        cp.phase_index = 0;
        cp.plan.green_s = 0.5;
        let e = Controller::resume(cp.clone()).unwrap_err().to_string();
        assert!(e.starts_with("plan: green_s: 0.5 s is under"), "{e}");
        cp.plan.green_s = 25.0;
        let mut other = cp.plan.clone();
        other.groups = vec!["a".into(), "b".into()];
        cp.pending = Some(PendingCheckpoint {
            plan: other,
            first_phase: 0,
        });
        let e = Controller::resume(cp).unwrap_err().to_string();
        assert!(e.starts_with("pending.plan.groups:"), "{e}");
    }

    #[test]
    fn four_way_red_lasts_red_green_red() {
        let mut c = Controller::new(plan(Mode::FourWay, 40.0, 10.0), Duration::ZERO);
        let spat = c.snapshot(s(1.0));
        let (nb, eb) = (&spat.groups[0], &spat.groups[1]);
        assert_eq!((nb.state, eb.state), (G, R));
        assert_eq!(nb.next_duration, Some(s(60.0)), "red + green + red");
        assert_eq!(
            eb.time_left,
            Some(s(49.0)),
            "until its green after the clearance"
        );
        assert_eq!(eb.next_duration, Some(s(40.0)));
        assert_eq!(spat.cycle, Some(s(100.0)));
    }

    #[test]
    fn edit_takes_effect_at_the_next_boundary_and_shows_in_the_spat() {
        let mut c = Controller::new(plan(Mode::Crosswalk, 25.0, 25.0), Duration::ZERO);
        let at = c.edit(plan(Mode::Crosswalk, 10.0, 40.0), s(5.0)).unwrap();
        assert_eq!(at, s(25.0));
        // Still in the old green; the next red already has the new length.
        let nb = c.snapshot(s(6.0)).groups[0].clone();
        assert_eq!(
            (nb.state, nb.time_left, nb.next_duration),
            (G, Some(s(19.0)), Some(s(40.0)))
        );
        let nb = c.snapshot(s(70.0)).groups[0].clone();
        assert_eq!(
            (nb.state, nb.time_left),
            (G, Some(s(5.0))),
            "25 + 40 = 65: new green until 75"
        );
    }

    #[test]
    fn mode_change_enters_through_all_red() {
        let mut c = Controller::new(plan(Mode::Crosswalk, 20.0, 10.0), Duration::ZERO);
        c.edit(plan(Mode::FourWay, 20.0, 3.0), s(1.0)).unwrap();
        c.advance(s(20.0));
        assert_eq!(c.phase().states, vec![R, R]);
        assert_eq!(c.phase_end(), Some(s(23.0)));
        c.advance(s(23.0));
        assert_eq!(c.phase().states, vec![G, R]);
    }

    #[test]
    fn manual_holds_and_edits_apply_at_once() {
        let mut cfg = plan(Mode::Manual, 5.0, 5.0).config().clone();
        cfg.hold = Hold::Green("eastbound".into());
        let mut c = Controller::new(SignalPlan::new(cfg).unwrap(), Duration::ZERO);
        let spat = c.snapshot(s(5000.0));
        assert_eq!(spat.groups[1].state, G);
        assert_eq!(spat.groups[1].time_left, None);
        assert_eq!(spat.cycle, None);
        assert!(spat.groups[1].paper().is_none());
        assert_eq!(
            c.edit(plan(Mode::Crosswalk, 10.0, 10.0), s(6000.0)),
            Ok(s(6000.0))
        );
        assert_eq!(
            c.snapshot(s(6000.0)).groups[0].state,
            R,
            "enters through all red"
        );
        assert_eq!(c.phase_end(), Some(s(6010.0)));
    }

    #[test]
    fn edits_that_change_groups_are_refused_and_change_nothing() {
        let mut c = Controller::new(plan(Mode::Crosswalk, 10.0, 10.0), Duration::ZERO);
        let other = SignalPlan::fixed(&["a"], Mode::Crosswalk, 5.0, 5.0).unwrap();
        assert!(matches!(
            c.edit(other, s(1.0)),
            Err(PlanError::GroupsChanged { .. })
        ));
        assert!(c.pending().is_none());
    }

    #[test]
    fn a_day_later_costs_no_more_and_agrees_with_stepping() {
        let p = plan(Mode::FourWay, 7.3, 2.1);
        let mut jump = Controller::new(p.clone(), s(3.0));
        let mut step = Controller::new(p, s(3.0));
        let mut t = s(3.0);
        while t < s(3600.0) {
            step.advance(t);
            t += s(0.7);
        }
        jump.advance(t);
        step.advance(t);
        assert_eq!(jump.phase_start(), step.phase_start());
        assert_eq!(jump.phase_count(), step.phase_count());
        assert_eq!(jump.snapshot(t), step.snapshot(t));
    }

    #[derive(Debug, Clone)]
    enum Edit {
        Durations(f64, f64),
        Mode(Mode),
    }

    fn edit_strategy() -> impl Strategy<Value = (f64, Edit)> {
        let mode = prop_oneof![
            Just(Mode::Crosswalk),
            Just(Mode::FourWay),
            Just(Mode::Manual)
        ];
        (
            0.0f64..60.0,
            prop_oneof![
                (0.1f64..50.0, 0.1f64..50.0).prop_map(|(g, r)| Edit::Durations(g, r)),
                mode.prop_map(Edit::Mode),
            ],
        )
    }

    proptest! {
        /// Over long random edit sequences: conflicting groups are never green
        /// together, and every phase lasts exactly a duration that was
        /// configured when it began.
        #[test]
        fn phases_are_safe_and_last_what_was_configured(
            groups in 2usize..5,
            conflict_all in any::<bool>(),
            edits in proptest::collection::vec(edit_strategy(), 1..60),
        ) {
            let names: Vec<String> = (0..groups).map(|i| format!("g{i}")).collect();
            let conflicts: Vec<[String; 2]> = if conflict_all {
                (0..groups).flat_map(|a| ((a + 1)..groups).map(move |b| (a, b)))
                    .map(|(a, b)| [names[a].clone(), names[b].clone()]).collect()
            } else { Vec::new() };
            let mut config = PlanConfig {
                groups: names.clone(), mode: Mode::FourWay, green_s: 20.0, red_s: 5.0,
                conflicts, hold: Hold::AllRed,
            };
            let mut c = Controller::new(SignalPlan::new(config.clone()).unwrap(), Duration::ZERO);
            // The model: what was accepted, and when.
            let mut accepted: Vec<(Duration, PlanConfig)> = vec![(Duration::ZERO, config.clone())];
            let mut now = Duration::ZERO;
            let mut seen = 0u64;
            let mut check = |c: &Controller, accepted: &[(Duration, PlanConfig)]| -> Result<(), TestCaseError> {
                let plan = c.plan();
                let states = &c.phase().states;
                for a in 0..states.len() {
                    for b in (a + 1)..states.len() {
                        prop_assert!(!(plan.conflict(a, b) && states[a] == G && states[b] == G),
                            "conflicting groups {a} and {b} green together");
                    }
                }
                if c.phase_count() != seen {
                    seen = c.phase_count();
                    // The plan in force must be the last one accepted before
                    // this phase began (edits in manual apply at once).
                    let begun = c.phase_start();
                    let cfg = &accepted.iter().rev().find(|(t, _)| *t <= begun).unwrap().1;
                    prop_assert_eq!(plan.config(), cfg);
                    if let Some(d) = c.phase().duration {
                        let any_green = states.iter().any(|s| s.is_green());
                        let want = if any_green { cfg.green_s } else { cfg.red_s };
                        prop_assert_eq!(d, Duration::from_secs_f64(want));
                        let floor = if any_green { crate::MIN_GREEN_S } else { crate::MIN_CLEARANCE_S };
                        prop_assert!(d.as_secs_f64() >= floor, "{d:?} under the floor");
                    }
                }
                Ok(())
            };
            for (gap, edit) in edits {
                let target = now + Duration::from_secs_f64(gap);
                // Visit every boundary up to the edit.
                while let Some(end) = c.phase_end() {
                    if end > target { break; }
                    c.advance(end);
                    check(&c, &accepted)?;
                }
                now = target;
                c.advance(now);
                check(&c, &accepted)?;
                let mut next = config.clone();
                match edit {
                    Edit::Durations(g, r) => { next.green_s = g; next.red_s = r; }
                    Edit::Mode(m) => next.mode = m,
                }
                match SignalPlan::new(next.clone()) {
                    Ok(p) => {
                        let at = c.edit(p, now).unwrap();
                        prop_assert!(at >= now);
                        // A later edit before the same boundary replaces it.
                        accepted.retain(|(t, _)| *t <= now || *t < at);
                        accepted.push((at, next.clone()));
                        config = next;
                        check(&c, &accepted)?;
                    }
                    Err(e) => {
                        // Refused only for a conflict or under a safety floor.
                        prop_assert!(
                            (conflict_all && next.mode == Mode::Crosswalk)
                                || matches!(e, PlanError::Floor { .. }),
                            "refused: {e}"
                        );
                    }
                }
            }
        }
    }
}
