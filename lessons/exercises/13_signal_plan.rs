//! Lesson 13: a signal plan the lot can run safely.
//!
//! An operator types durations into the console; the RSU must refuse a plan
//! that is unsafe before it reaches the lamps. Two floors hold for every
//! plan: a minimum green (a driver who starts on green must not meet red at
//! once) and a minimum red. In four-way mode the red between two greens is
//! the all-red clearance, and it has a floor of its own that follows from
//! the intersection: a car that crosses the stop line as its green ends
//! must be out of the crossing zone, its whole length, before the next
//! approach turns green.
//!
//! Fill in `clearance_s` and `check_plan`, then `station lesson run 13`.

use rsu::plan::{MIN_CLEARANCE_S, MIN_GREEN_S};
use rsu::Mode;

/// What is wrong with a plan, each naming its field and value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem {
    /// `field` is not a duration: not a number, infinite or negative.
    NotADuration { field: &'static str, value: f64 },
    /// The green is under `MIN_GREEN_S`.
    ShortGreen { green_s: f64 },
    /// The red is under `floor_s` (`MIN_CLEARANCE_S`, or in four-way mode
    /// the clearance the zone needs if that is longer).
    ShortRed { red_s: f64, floor_s: f64 },
}

// ANCHOR: exercise
/// The all-red clearance, s, that lets a car of `car_length_m` that crosses
/// the stop line at `speed_mps` as its green ends clear a crossing zone
/// `zone_m` long before the next approach turns green; never under
/// `MIN_CLEARANCE_S`. A car that is not moving never clears it: infinite.
pub fn clearance_s(zone_m: f64, car_length_m: f64, speed_mps: f64) -> f64 {
    // TODO: the time to cover the zone and the car's own length at
    //   `speed_mps`, never under MIN_CLEARANCE_S; infinite if it does not move.
    todo!()
}

/// Every problem of a plan of `mode` with `green_s` and `red_s`, for an
/// intersection that needs `clearance_needed_s` of all red (from
/// `clearance_s`); none: the plan is safe. A duration that is not one is
/// reported alone (nothing else can be judged).
pub fn check_plan(mode: Mode, green_s: f64, red_s: f64, clearance_needed_s: f64) -> Vec<Problem> {
    // TODO: first every field that is not a duration (NaN, infinite, negative),
    //   and only those; else the green against MIN_GREEN_S, then the red against
    //   its floor: MIN_CLEARANCE_S, or in four-way mode the zone's clearance if
    //   that is longer.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these; nothing else of the program is read.
    // A problem travels as its variant's name, its field and its numbers.
    let problem = |p: Problem| match p {
        Problem::NotADuration { field, value } => ("NotADuration", Some(field), vec![value]),
        Problem::ShortGreen { green_s } => ("ShortGreen", None, vec![green_s]),
        Problem::ShortRed { red_s, floor_s } => ("ShortRed", None, vec![red_s, floor_s]),
    };
    lessons::subject::serve(|name, call| match name {
        "clearance_s" => call.answer(|(zone_m, car_length_m, speed_mps)| {
            clearance_s(zone_m, car_length_m, speed_mps)
        }),
        "check_plan" => call.answer(|(mode, green_s, red_s, needed_s)| {
            check_plan(mode, green_s, red_s, needed_s).into_iter().map(problem).collect::<Vec<_>>()
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The lot's crossing zone and the paper's car (a GEM e2, 2.63 m
    /// bumper to bumper: `vehicle::params::GEM_E2`) at its 5 mph.
    const ZONE_M: f64 = 8.3;
    const CAR_M: f64 = 2.63;
    const SPEED: f64 = 2.24;

    #[test]
    fn the_clearance_follows_from_the_zone_the_car_and_its_speed() {
        let c = clearance_s(ZONE_M, CAR_M, SPEED);
        assert!(
            (c - 10.93 / 2.24).abs() < 1e-9,
            "(8.3 m zone + 2.63 m car) at 2.24 m/s: expected 4.879 s, got {c}: the car's back must leave the zone, so count its length"
        );
        let slow = clearance_s(ZONE_M, 4.5, 1.0);
        assert!((slow - 12.8).abs() < 1e-9, "a 4.5 m car at 1 m/s: expected 12.8 s, got {slow}");
        let fast = clearance_s(1.0, 0.5, 10.0);
        assert!(
            (fast - MIN_CLEARANCE_S).abs() < 1e-12,
            "1.5 m at 10 m/s takes 0.15 s, but the clearance never goes under MIN_CLEARANCE_S ({MIN_CLEARANCE_S} s): got {fast}"
        );
        let stopped = clearance_s(ZONE_M, CAR_M, 0.0);
        assert!(
            stopped.is_infinite() && stopped > 0.0,
            "a car that does not move never clears the zone: expected infinity, got {stopped} (and no division by zero's NaN)"
        );
        assert!(clearance_s(ZONE_M, CAR_M, -1.0).is_infinite(), "a negative speed never clears it either");
    }

    #[test]
    fn the_papers_plans_are_safe_and_short_ones_are_not() {
        let need = clearance_s(ZONE_M, CAR_M, SPEED);
        for (green, red) in [(25.0, 25.0), (40.0, 10.0), (10.0, 40.0)] {
            let p = check_plan(Mode::Crosswalk, green, red, need);
            assert!(p.is_empty(), "the paper's {green}/{red} crosswalk plan is safe: expected no problem, got {p:?}");
        }
        let p = check_plan(Mode::FourWay, 25.0, 3.0, need);
        assert_eq!(
            p,
            [Problem::ShortRed { red_s: 3.0, floor_s: need }],
            "four-way 25/3 where the zone needs {need:.2} s of all red: in four-way mode the red is the clearance, and its floor is the zone's clearance"
        );
        let p = check_plan(Mode::Crosswalk, 25.0, 3.0, need);
        assert!(p.is_empty(), "a crosswalk's red is not a clearance between conflicting greens: 3 s is fine, got {p:?}");
        let p = check_plan(Mode::Crosswalk, 3.0, 0.5, need);
        assert_eq!(
            p,
            [
                Problem::ShortGreen { green_s: 3.0 },
                Problem::ShortRed { red_s: 0.5, floor_s: MIN_CLEARANCE_S }
            ],
            "a 3 s green and a 0.5 s red: both floors are broken, report both"
        );
    }

    #[test]
    fn exactly_at_a_floor_is_safe() {
        let p = check_plan(Mode::FourWay, MIN_GREEN_S, 5.0, 5.0);
        assert!(p.is_empty(), "a green of exactly MIN_GREEN_S and a clearance of exactly the need are at the floors, not under: got {p:?}");
    }

    #[test]
    fn what_is_not_a_duration_is_said_so_alone() {
        let p = check_plan(Mode::FourWay, f64::NAN, 5.0, 4.0);
        assert!(
            matches!(p[..], [Problem::NotADuration { field: "green_s", value }] if value.is_nan()),
            "a green of NaN: expected only NotADuration for green_s, got {p:?}"
        );
        let p = check_plan(Mode::Crosswalk, 25.0, -5.0, 4.0);
        assert_eq!(p, [Problem::NotADuration { field: "red_s", value: -5.0 }], "a negative red is no duration");
        let p = check_plan(Mode::Crosswalk, 0.0, 5.0, 4.0);
        assert_eq!(
            p,
            [Problem::ShortGreen { green_s: 0.0 }],
            "a green of 0 s is a duration, a short one: expected ShortGreen, got {p:?}: only a negative value is no duration"
        );
        let p = check_plan(Mode::Crosswalk, f64::INFINITY, 5.0, 4.0);
        assert_eq!(p.len(), 1, "an infinite green is no duration: {p:?}");
        let p = check_plan(Mode::FourWay, 25.0, 5.0, f64::INFINITY);
        assert_eq!(
            p,
            [Problem::ShortRed { red_s: 5.0, floor_s: f64::INFINITY }],
            "a zone no car clears (speed 0) makes every four-way clearance too short: got {p:?}"
        );
    }

    proptest! {
        /// Where the RSU's own floors are the only ones (a zone that needs
        /// no more than MIN_CLEARANCE_S), your check and the RSU agree.
        #[test]
        fn agrees_with_the_rsu(green in -5.0f64..40.0, red in -5.0f64..40.0, four_way: bool) {
            let mode = if four_way { Mode::FourWay } else { Mode::Crosswalk };
            let yours = check_plan(mode, green, red, MIN_CLEARANCE_S);
            let rsu = rsu::SignalPlan::fixed(&["a", "b"], mode, green, red);
            prop_assert_eq!(
                yours.is_empty(),
                rsu.is_ok(),
                "{:?} {}/{}: your problems {:?}, the RSU says {:?}",
                mode, green, red, yours, rsu.err().map(|e| e.to_string())
            );
        }
    }
}
