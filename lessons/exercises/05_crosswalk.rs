//! Lesson 5: the crosswalk light as a state machine.
//!
//! In crosswalk mode every approach changes together: green for `green_s`,
//! then red for `red_s` while pedestrians cross, and again. The RSU tells
//! the cars the state and the time left in it; both follow from the time
//! since the cycle began.
//!
//! Fill in `crosswalk`, then `station lesson run 5`.

use rsu::LightState;

// ANCHOR: exercise
/// The state at `t_s` seconds after a cycle began with green, and the
/// time left in it, s. At a boundary the new state has begun.
pub fn crosswalk(green_s: f64, red_s: f64, t_s: f64) -> (LightState, f64) {
    // TODO: where is `t_s` in the cycle (green_s + red_s long)? Green first, then
    //   red.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "crosswalk" => call.answer(|(green_s, red_s, t_s)| crosswalk(green_s, red_s, t_s)),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn it_runs_as_the_rsus_controller() {
        for (green, red) in [(25.0, 25.0), (40.0, 10.0), (10.0, 40.0)] {
            let plan = rsu::SignalPlan::fixed(&["north"], rsu::Mode::Crosswalk, green, red).unwrap();
            let mut c = rsu::Controller::new(plan, Duration::ZERO);
            for k in 0..4000 {
                let t = f64::from(k) * 0.25;
                let spat = c.snapshot(Duration::from_secs_f64(t));
                let g = &spat.groups[0];
                let (state, left) = crosswalk(green, red, t);
                let want = g.time_left.unwrap().as_secs_f64();
                assert_eq!(state, g.state, "{green}/{red} at {t} s");
                assert!(
                    (left - want).abs() < 1e-6,
                    "{green}/{red} at {t} s: {left} s left, expected {want} (the cycle repeats every green + red)"
                );
            }
        }
    }

    #[test]
    fn at_the_boundary_the_new_state_has_begun() {
        assert_eq!(crosswalk(25.0, 25.0, 25.0), (LightState::Red, 25.0));
        assert_eq!(crosswalk(25.0, 25.0, 50.0), (LightState::Green, 25.0));
    }
}
