//! Lesson 6: four-way, with an all-red clearance and never two greens.
//!
//! In four-way mode the approaches take turns: one green, then all red
//! (the clearance, so the last car out of the zone is gone before the next
//! approach starts), then the next one green. Conflicting approaches must
//! never be green together, at any moment: a property test checks it over
//! thousands of random plans and times.
//!
//! Fill in `four_way`, then `station lesson run 6`.

use rsu::LightState;

// ANCHOR: exercise
/// Each of `groups` approaches' state at `t_s` after the cycle began with
/// approach 0 green: green `green_s`, all red `clearance_s`, approach 1
/// green, all red, and so on.
pub fn four_way(groups: usize, green_s: f64, clearance_s: f64, t_s: f64) -> Vec<LightState> {
    // TODO: the cycle is groups × (green + clearance); find whose turn it is and
    //   whether it is in its green or its clearance.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "four_way" => call.answer(|(groups, green_s, clearance_s, t_s)| {
            four_way(groups, green_s, clearance_s, t_s)
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::time::Duration;

    proptest! {
        #[test]
        fn never_two_greens(groups in 2usize..5, green in 1.0f64..60.0, clear in 0.5f64..10.0, t in 0.0f64..10_000.0) {
            let states = four_way(groups, green, clear, t);
            prop_assert_eq!(states.len(), groups, "one state per approach");
            let greens = states.iter().filter(|s| **s == LightState::Green).count();
            prop_assert!(greens <= 1, "{} approaches green together at {} s: conflicting approaches must never be", greens, t);
        }
    }

    #[test]
    fn it_runs_as_the_rsus_controller() {
        let names = ["north", "east", "south", "west"];
        let plan = rsu::SignalPlan::fixed(&names, rsu::Mode::FourWay, 20.0, 4.0).unwrap();
        let mut c = rsu::Controller::new(plan, Duration::ZERO);
        for k in 0..2000 {
            let t = f64::from(k) * 0.3;
            let spat = c.snapshot(Duration::from_secs_f64(t));
            let want: Vec<LightState> = spat.groups.iter().map(|g| g.state).collect();
            assert_eq!(four_way(4, 20.0, 4.0, t), want, "at {t} s (after each green comes an all-red clearance)");
        }
    }

    #[test]
    fn every_approach_gets_its_green() {
        let mut green_s = [0.0_f64; 3];
        for k in 0..(3 * 30 * 10) {
            let t = f64::from(k) / 10.0;
            for (g, s) in four_way(3, 25.0, 5.0, t).iter().enumerate() {
                if *s == LightState::Green {
                    green_s[g] += 0.1;
                }
            }
        }
        for (g, s) in green_s.iter().enumerate() {
            assert!((s - 25.0).abs() < 0.2, "approach {g} was green {s:.1} s of the cycle, expected 25");
        }
    }

    #[test]
    fn a_green_ends_at_its_end() {
        let at = |t: f64| four_way(4, 20.0, 4.0, t);
        assert_eq!(at(0.0)[0], LightState::Green, "approach 0 is green as the cycle begins");
        let all_red = vec![LightState::Red; 4];
        assert_eq!(
            at(20.0),
            all_red,
            "at 20 s exactly the 20 s green is over and the clearance begins: expected all red, got {:?}: a green lasts [0, 20) s, compare with `<`",
            at(20.0)
        );
        assert_eq!(at(24.0)[1], LightState::Green, "approach 1's green begins at 24 s exactly");
    }
}
