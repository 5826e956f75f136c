//! Lesson 12: a lost or stale SPaT, and a safe fallback.
//!
//! Wi-Fi drops out. The last SPaT message can still predict the light (a
//! fixed-time light repeats), but only as long as nobody changes the plan;
//! the paper's code keeps its target speed when it loses the RSU. A message
//! older than the timeout (300 ms), or one stamped in the future, is not
//! evidence of a green: plan as if the light were red (stop at the line)
//! until a fresh SPaT arrives.
//!
//! Fill in `trusted_light`; `station lesson run 12` drives a car that
//! plans with it through radio outages, one of them while the operator
//! changes the plan.

use vehicle::signal::Signal;

// ANCHOR: exercise
/// The light the car may plan with: `predicted` is the last message's
/// light aged to now (`None` if none came), `age_s` how old that message
/// is. `None`: no light to trust (the car treats it as red).
pub fn trusted_light(predicted: Option<Signal>, age_s: Option<f64>, timeout_s: f64) -> Option<Signal> {
    // TODO: trust the prediction only while the message is fresh: at least 0 s and
    //   at most `timeout_s` old.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this, and drives its scenarios with it.
    lessons::subject::serve(|name, call| match name {
        "trusted_light" => call.answer(|(predicted, age_s, timeout_s)| {
            trusted_light(predicted, age_s, timeout_s)
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use rsu::LightState;

    fn green() -> Option<Signal> {
        Some(Signal {
            state: LightState::Green,
            time_left_s: Some(10.0),
            next_duration_s: Some(25.0),
            cycle_s: Some(50.0),
        })
    }

    #[test]
    fn a_fresh_message_is_trusted() {
        assert_eq!(trusted_light(green(), Some(0.1), 0.3), green());
    }

    #[test]
    fn a_stale_green_is_not_a_green() {
        assert_eq!(
            trusted_light(green(), Some(5.0), 0.3),
            None,
            "a message 5 s old predicts a green, but the plan may have changed since: not to be trusted"
        );
    }

    #[test]
    fn an_age_that_is_no_number_is_not_trusted_and_the_timeout_itself_is() {
        let got = trusted_light(green(), Some(f64::NAN), 0.3);
        assert_eq!(got, None, "an age of NaN is no age at all: expected None, got {got:?}");
        let got = trusted_light(green(), Some(0.3), 0.3);
        assert_eq!(
            got,
            green(),
            "a message exactly as old as the timeout is still within it: expected the light, got {got:?}"
        );
    }

    #[test]
    fn no_message_and_future_messages_are_not_trusted() {
        assert_eq!(trusted_light(None, None, 0.3), None);
        assert_eq!(
            trusted_light(green(), Some(-2.0), 0.3),
            None,
            "a message from 2 s in the future: a clock is wrong or someone replays it"
        );
    }
}
