//! Lesson 11: your own advisor, scored against the paper's rule.
//!
//! The paper's rule decides once per light change and never speeds up. You
//! see everything the car knows at every step (50 ms): the distance to the
//! stop point and the zone after it, your speed, the light as the last SPaT
//! said it (its state, time left and the next state's duration), the
//! course's speed limit. Say the speed to drive. The project's stop-line
//! rule still brakes for a red you would meet (a stop, which costs you).
//!
//! To pass, in every scenario of `station lesson run 11`: no red-light
//! crossing, no stop, every lap driven, and ∫|a|dt over all scenarios no
//! more than the paper rule's.

use lessons::drive::Advisor;
use rsu::LightState;
use vehicle::Perception;

// ANCHOR: exercise
/// Your advisor; keep whatever settings and state you need in it.
#[derive(Debug, Clone)]
pub struct MyAdvisor {
    /// Arrive this long after a green opens, s (a margin for the
    /// countdown's rounding and the car's response).
    pub after_open_s: f64,
}

impl Default for MyAdvisor {
    fn default() -> Self {
        Self { after_open_s: 1.0 }
    }
}

impl Advisor for MyAdvisor {
    fn advise(&mut self, p: &Perception) -> f64 {
        // TODO: no stop ahead or no light: the speed limit. Otherwise pick a speed
        //   that reaches the stop point inside a green: now if this green lasts, else
        //   just after the next one opens.
        todo!()
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's simulator makes advisors and asks them at every step.
    let mut advisors = lessons::subject::Objects::<MyAdvisor>::default();
    lessons::subject::serve(|name, call| match name {
        "new" => call.answer(|()| advisors.add(MyAdvisor::default())),
        "clone" => call.answer(|(h,)| advisors.clone_of(h)),
        "drop" => call.answer(|(h,)| advisors.drop_handle(h)),
        "advise" => call.answer(|(h, p): (u64, Perception)| advisors.get(h).advise(&p)),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehicle::perception::StopAhead;
    use vehicle::signal::{LightMode, Signal};

    fn seen(dx: f64, state: LightState, left: f64, next: f64) -> Perception {
        let sig = Signal {
            state,
            time_left_s: Some(left),
            next_duration_s: Some(next),
            cycle_s: Some(left + next),
        };
        Perception {
            t_s: 0.0,
            v_mps: 2.0,
            stop: Some(StopAhead { distance_m: dx, zone_m: 8.3 }),
            clearing: false,
            position_sd_m: 0.0,
            signal: Some(sig),
            light_mode: LightMode::Fresh,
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

    #[test]
    fn speeds_are_within_the_limit_and_never_negative() {
        let mut a = MyAdvisor::default();
        for dx in [0.0, 1.0, 10.0, 40.0, 70.0] {
            for state in [LightState::Green, LightState::Red] {
                for left in [0.0, 1.0, 12.0, 40.0] {
                    let v = a.advise(&seen(dx, state, left, 25.0));
                    assert!((0.0..=3.0).contains(&v), "{dx} m, {state:?} {left} s: {v} m/s");
                }
            }
        }
    }

    #[test]
    fn a_red_far_ahead_is_met_slowly_not_stopped_at() {
        let mut a = MyAdvisor::default();
        let v = a.advise(&seen(40.0, LightState::Red, 20.0, 25.0));
        assert!(v > 0.5 && v < 2.5, "40 m to a red that turns green in 20 s: {v} m/s");
        // Arriving then, not long before: it reaches the line after it opens.
        assert!(40.0 / v >= 20.0, "at {v} m/s it arrives in {} s, before the green", 40.0 / v);
    }

    #[test]
    fn a_green_is_driven_through_only_if_the_zone_is_cleared_before_it_ends() {
        let mut a = MyAdvisor::default();
        for dx in [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0] {
            for k in 0..=300 {
                let left = f64::from(k) / 10.0;
                let v = a.advise(&seen(dx, LightState::Green, left, 25.0));
                let clears_in = (dx + 8.3) / 3.0;
                assert!(
                    v < 3.0 - 1e-9 || clears_in <= left,
                    "{dx} m before the line, {left} s of green left: advised the limit 3 m/s, but the car clears the 8.3 m zone only in {clears_in:.2} s, after the green: count the zone when checking a green"
                );
            }
        }
    }

    #[test]
    fn on_red_it_arrives_a_little_after_the_green_opens() {
        let mut a = MyAdvisor::default();
        for (dx, left) in [(40.0, 20.0), (20.0, 8.0), (10.0, 30.0)] {
            let v = a.advise(&seen(dx, LightState::Red, left, 25.0));
            assert!(
                v > 0.0 && dx / v >= left + 0.5,
                "{dx} m to a red that turns green in {left} s: at {v:.3} m/s the car arrives in {:.2} s; expected at least half a second after it opens: the countdown is rounded and the car answers late",
                dx / v
            );
        }
    }
}
