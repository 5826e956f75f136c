//! Lesson 7: SPaT, the time left and the next state's duration.
//!
//! Each second the RSU tells every approach its state, the time left in it,
//! the next state and how long that one will last (SAE J2735 SPaT; the
//! paper sends the same three values on three topics). A state may run
//! over several phases of the plan: in four-way mode an approach is red
//! through the clearance, the others' greens and their clearances.
//!
//! Fill in `timing`, then `station lesson run 7`.

use rsu::{LightState, SignalPlan};

// ANCHOR: exercise
/// What the RSU says about one approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub state: LightState,
    /// Until the state changes, s.
    pub time_left_s: f64,
    pub next_state: LightState,
    /// How long the next state lasts once it begins, s.
    pub next_duration_s: f64,
}

/// Approach `group`'s timing `t_s` after the plan's cycle began (a
/// fixed-time plan: every phase has a duration).
pub fn timing(plan: &SignalPlan, t_s: f64, group: usize) -> Timing {
    let phases = plan.phases();
    let secs: Vec<f64> = phases
        .iter()
        .map(|p| p.duration.map_or(f64::INFINITY, |d| d.as_secs_f64()))
        .collect();
    let state_in = |i: usize| phases[i % phases.len()].states[group];
    let n = phases.len();
    let cycle: f64 = secs.iter().sum();
    let mut at = t_s.rem_euclid(cycle);
    let mut i = 0;
    while i + 1 < n && at >= secs[i] {
        at -= secs[i];
        i += 1;
    }
    let state = state_in(i);
    let mut left = secs[i] - at;
    let mut j = i + 1;
    // mutants: equivalent (replace < with <=): every approach of a fixed
    // plan changes state within a cycle, so the bound never decides.
    while state_in(j) == state && j < i + n {
        left += secs[j % n];
        j += 1;
    }
    let next_state = state_in(j);
    let mut next = 0.0;
    let mut k = j;
    // mutants: equivalent (replace < with <=; replace + with *): the next
    // state gives way to this one within a cycle, so the bound never decides.
    while state_in(k) == next_state && k < j + n {
        next += secs[k % n];
        k += 1;
    }
    Timing {
        state,
        time_left_s: left,
        next_state,
        next_duration_s: next,
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this; nothing else of the program is read.
    // The plan travels as its groups, mode and durations.
    lessons::subject::serve(|name, call| match name {
        "timing" => call.answer(
            |((groups, mode, green_s, red_s), t_s, group): ((Vec<String>, rsu::Mode, f64, f64), f64, usize)| {
                let names: Vec<&str> = groups.iter().map(String::as_str).collect();
                SignalPlan::fixed(&names, mode, green_s, red_s).ok().map(|plan| {
                    let t = timing(&plan, t_s, group);
                    (t.state, t.time_left_s, t.next_state, t.next_duration_s)
                })
            },
        ),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use rsu::Mode;
    use std::time::Duration;

    fn against_the_rsu(plan: &SignalPlan) {
        let mut c = rsu::Controller::new(plan.clone(), Duration::ZERO);
        for k in 0..3000 {
            let t = f64::from(k) * 0.2 + 0.05;
            let spat = c.snapshot(Duration::from_secs_f64(t));
            for (g, want) in spat.groups.iter().enumerate() {
                let got = timing(plan, t, g);
                let secs = |d: Option<Duration>| d.unwrap().as_secs_f64();
                assert_eq!(got.state, want.state, "{} at {t} s", want.name);
                assert!(
                    (got.time_left_s - secs(want.time_left)).abs() < 1e-6,
                    "{} at {t} s: {} s left, the RSU says {}: a state runs on through every phase that shows it",
                    want.name, got.time_left_s, secs(want.time_left)
                );
                assert_eq!(Some(got.next_state), want.next_state, "{} at {t} s", want.name);
                assert!(
                    (got.next_duration_s - secs(want.next_duration)).abs() < 1e-6,
                    "{} at {t} s: next state {} s, the RSU says {}",
                    want.name, got.next_duration_s, secs(want.next_duration)
                );
            }
        }
    }

    #[test]
    fn crosswalk_timing_is_the_rsus() {
        against_the_rsu(&SignalPlan::fixed(&["north", "south"], Mode::Crosswalk, 25.0, 25.0).unwrap());
    }

    #[test]
    fn four_way_red_runs_through_the_others_turns() {
        let plan = SignalPlan::fixed(&["north", "east", "south"], Mode::FourWay, 20.0, 5.0).unwrap();
        let t = timing(&plan, 21.0, 0);
        assert_eq!(t.state, LightState::Red);
        assert!(
            (t.time_left_s - 54.0).abs() < 1e-9,
            "north is red from 20 s to 75 s: 54 s left at 21 s, got {}",
            t.time_left_s
        );
        against_the_rsu(&plan);
    }

    #[test]
    fn at_a_phase_boundary_the_new_phase_counts() {
        let plan = SignalPlan::fixed(&["north", "south"], Mode::Crosswalk, 25.0, 25.0).unwrap();
        let t = timing(&plan, 25.0, 0);
        assert!(
            t.state == LightState::Red && (t.time_left_s - 25.0).abs() < 1e-9,
            "at 25 s exactly north's 25 s green is over: expected red with 25 s left, got {:?} with {} s: a phase lasts [start, end), so `at >= duration` moves on",
            t.state,
            t.time_left_s
        );
    }

    #[test]
    fn a_time_just_before_the_cycle_began_is_the_cycle_s_end() {
        // A clock a hair behind the RSU's (a negative time) is the end of
        // the previous cycle: 25 s green then 25 s red for north.
        let plan = SignalPlan::fixed(&["north", "south"], Mode::Crosswalk, 25.0, 25.0).unwrap();
        for t_s in [-0.5, -1e-17] {
            let t = timing(&plan, t_s, 0);
            assert!(
                t.state == LightState::Red && t.time_left_s >= 0.0 && t.time_left_s < 0.5 + 1e-9,
                "at {t_s} s north is at the end of the previous cycle's red: expected red, {} s left; got {:?} with {} s: `rem_euclid` can give the cycle's length itself for a time just below 0, stay within the plan's phases",
                -t_s,
                t.state,
                t.time_left_s
            );
        }
    }
}
