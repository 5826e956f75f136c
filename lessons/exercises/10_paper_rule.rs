//! Lesson 10: the paper's adaptive rule, `v = Δx / Δt`.
//!
//! At each change of the light the car checks whether it can cross the
//! intersection (the stop point and the 8.3 m crossing zone) at its speed
//! before the light changes again. If it can, it keeps its target speed.
//! If not, it drives the average speed that brings it to the stop point as
//! the light turns green: Δx the distance along the waypoints, Δt the time
//! until green plus the paper code's 1.5 s tolerance; never faster than its
//! target. The harness calls your function at each light change, and the
//! car still stops at a red it would reach.
//!
//! Fill in `paper_speed`, then `station lesson run 10` drives it in the
//! simulator beside the published rule and glide.

use rsu::LightState;
use vehicle::signal::Signal;

/// Added to Δt by the paper's code, s.
pub const TOLERANCE_S: f64 = 1.5;
/// The paper's crossing zone after the stop point, m.
pub const ZONE_M: f64 = 8.3;

// ANCHOR: exercise
/// The speed to drive, m/s, `dx_m` before the stop point at `v_mps`, with
/// the paper's `target_mps`, when the light has just become `light`.
pub fn paper_speed(dx_m: f64, v_mps: f64, target_mps: f64, light: &Signal) -> f64 {
    // TODO: green with time to cross the stop point and the zone at v: the target.
    //   Otherwise Δt is the time until the next green (after this green: its time
    //   left and the red after it), and v = Δx / (Δt + TOLERANCE_S), at most the
    //   target.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this, and drives its scenarios with it.
    lessons::subject::serve(|name, call| match name {
        "paper_speed" => call.answer(|(dx_m, v_mps, target_mps, light): (_, _, _, Signal)| {
            paper_speed(dx_m, v_mps, target_mps, &light)
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(state: LightState, left: f64, next: f64) -> Signal {
        Signal {
            state,
            time_left_s: Some(left),
            next_duration_s: Some(next),
            cycle_s: Some(left + next),
        }
    }

    #[test]
    fn green_with_time_to_cross_keeps_the_target() {
        let v = paper_speed(20.0, 2.24, 2.24, &light(LightState::Green, 20.0, 25.0));
        assert!((v - 2.24).abs() < 1e-9, "28.3 m at 2.24 m/s takes 12.6 s < 20 s: keep 2.24, got {v}");
    }

    #[test]
    fn at_red_it_arrives_as_the_light_turns_green() {
        let v = paper_speed(20.0, 2.24, 2.24, &light(LightState::Red, 10.0, 25.0));
        assert!(
            (v - 20.0 / 11.5).abs() < 1e-9,
            "red for 10 s, 20 m to go: 20 / (10 + 1.5) = 1.739 m/s, got {v}: Δt includes the code's 1.5 s tolerance (TOLERANCE_S)"
        );
    }

    #[test]
    fn a_green_it_cannot_make_waits_for_the_next_one() {
        // 5 s of green left and 40 m (+ 8.3 m zone) to go at 2 m/s: no.
        let v = paper_speed(40.0, 2.0, 2.24, &light(LightState::Green, 5.0, 25.0));
        assert!(
            (v - 40.0 / 31.5).abs() < 1e-9,
            "the next green opens in 5 + 25 s: 40 / (30 + 1.5) = 1.27 m/s, got {v}: count the zone (ZONE_M) when checking the green"
        );
    }

    #[test]
    fn the_green_must_last_until_the_car_has_cleared_the_zone() {
        // 20 m to the stop point at 2 m/s: 10 s to the line, but 14.15 s
        // until the car has crossed the 8.3 m zone; 12 s of green left.
        let v = paper_speed(20.0, 2.0, 2.24, &light(LightState::Green, 12.0, 25.0));
        assert!(
            (v - 20.0 / 38.5).abs() < 1e-9,
            "(20 + 8.3) m at 2 m/s needs 14.15 s > 12 s of green: wait for the next green, 20 / (12 + 25 + 1.5) = 0.52 m/s; got {v}: the check is (dx + ZONE_M) / v, not dx / v"
        );
    }

    #[test]
    fn never_faster_than_the_target() {
        let v = paper_speed(60.0, 2.24, 2.24, &light(LightState::Red, 1.0, 25.0));
        assert!((v - 2.24).abs() < 1e-9, "the rule only lowers the speed: got {v}");
    }

    #[test]
    fn clearing_the_zone_just_as_the_green_ends_makes_it() {
        // 11.7 m + the 8.3 m zone at 2 m/s: 10 s, and 10 s of green left.
        let left = (11.7 + ZONE_M) / 2.0;
        let v = paper_speed(11.7, 2.0, 2.24, &light(LightState::Green, left, 25.0));
        assert!(
            (v - 2.24).abs() < 1e-9,
            "the car clears the zone exactly as the green ends ({left} s): the rule keeps the target, got {v}: the check is time to clear <= time left"
        );
    }
}
