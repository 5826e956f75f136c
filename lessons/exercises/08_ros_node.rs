//! Lesson 8: a ROS1 node that listens to the light and advises a speed.
//!
//! The RSU publishes `/spat` (`intersection_msgs/Spat`) ten times a second
//! and at every change. A node joins the ROS graph (a master at
//! `ROS_MASTER_URI`), subscribes to the topic with a callback, and keeps
//! running (`rosrust::spin`) while the callback prints each message's
//! countdown and publishes, on `/advised_speed` (`std_msgs/Float64`), the
//! speed it advises a car `~distance_m` from the line with a limit of
//! `~limit_mps` (the node's private parameters, given on its command line
//! as `_distance_m:=40.0 _limit_mps:=5.0`). `station lesson run 8` starts
//! an RSU with an embedded master (no ROS install needed), runs your node
//! against it with a distance and a limit of its choosing, reads what it
//! prints and, with a node of its own, hears what it publishes.

use ros_glue::msg::intersection_msgs::{SignalGroup, Spat};
use ros_glue::msg::std_msgs::Float64;

// ANCHOR: exercise
/// The countdown line for approach `group`: `northbound green 12.3 s`
/// (state in lower case, time left to a tenth); `None` if the message
/// does not name the approach.
pub fn countdown(spat: &Spat, group: &str) -> Option<String> {
    // TODO: find the group by name; its `state` is SignalGroup::RED, GREEN, YELLOW
    //   or DARK; its `time_left_s` is the countdown.
    todo!()
}

/// The speed (m/s) advised to a car `distance_m` before approach `group`'s
/// line: the limit on a green; on a red, the speed that reaches the line
/// as it turns green (distance over the time left), never above the limit
/// (and the limit when no time is left); 0 on a yellow or a dark light
/// (nothing to plan on). `None` if the message does not name the approach.
pub fn advised_speed(spat: &Spat, group: &str, distance_m: f64, limit_mps: f64) -> Option<f64> {
    // TODO: find the group as in `countdown`, then match on its state.
    todo!()
}

fn main() {
    ros_glue::master::default_to_loopback();
    // TODO: join ROS as node "countdown" (rosrust::init); read the private
    //   parameters "~distance_m" and "~limit_mps" (rosrust::param(..)?.get()),
    //   40.0 and 5.0 when they are not given; advertise "/advised_speed"
    //   (rosrust::publish); subscribe to "/spat" with a callback that prints
    //   `countdown(&msg, "northbound")` when there is one and sends a Float64
    //   of `advised_speed(&msg, "northbound", ..)` when there is one; then
    //   rosrust::spin().
    todo!()
}
// ANCHOR_END: exercise

#[cfg(test)]
mod tests {
    use super::*;

    fn spat(state: u8, left: f64) -> Spat {
        Spat {
            groups: vec![SignalGroup {
                name: "northbound".into(),
                state,
                time_left_s: left,
                ..SignalGroup::default()
            }],
            ..Spat::default()
        }
    }

    #[test]
    fn a_green_counts_down() {
        assert_eq!(
            countdown(&spat(SignalGroup::GREEN, 12.34), "northbound").as_deref(),
            Some("northbound green 12.3 s")
        );
        assert_eq!(
            countdown(&spat(SignalGroup::RED, 3.0), "northbound").as_deref(),
            Some("northbound red 3.0 s"),
            "the state's name in lower case, the time to a tenth"
        );
    }

    #[test]
    fn yellow_and_dark_are_named_not_shown_as_red() {
        for (state, name) in [(SignalGroup::YELLOW, "yellow"), (SignalGroup::DARK, "dark")] {
            let got = countdown(&spat(state, 2.0), "northbound");
            assert_eq!(
                got.as_deref(),
                Some(format!("northbound {name} 2.0 s").as_str()),
                "state code {state} is {name}: got {got:?}; a match that sends every other code to red shows a dark light as red"
            );
        }
    }

    #[test]
    fn another_approach_is_not_this_one() {
        assert_eq!(countdown(&spat(SignalGroup::GREEN, 1.0), "eastbound"), None);
        assert_eq!(
            advised_speed(&spat(SignalGroup::GREEN, 1.0), "eastbound", 40.0, 5.0),
            None,
            "the message names northbound only: no advice for eastbound"
        );
    }

    #[test]
    fn on_red_the_speed_reaches_the_line_as_it_turns_green() {
        let got = advised_speed(&spat(SignalGroup::RED, 20.0), "northbound", 40.0, 5.0);
        assert_eq!(
            got,
            Some(2.0),
            "40 m with 20 s of red left: 2 m/s arrives as it turns green; got {got:?} (distance over the time left)"
        );
        let got = advised_speed(&spat(SignalGroup::RED, 4.0), "northbound", 40.0, 5.0);
        assert_eq!(
            got,
            Some(5.0),
            "40 m with 4 s left would need 10 m/s: never above the 5 m/s limit; got {got:?}"
        );
        let got = advised_speed(&spat(SignalGroup::RED, 0.0), "northbound", 40.0, 5.0);
        assert_eq!(
            got,
            Some(5.0),
            "no red left: the limit (not a division by zero); got {got:?}"
        );
    }

    #[test]
    fn a_green_is_the_limit_and_yellow_or_dark_is_nothing_to_plan_on() {
        for (state, want, why) in [
            (SignalGroup::GREEN, 5.0, "green: the limit"),
            (SignalGroup::YELLOW, 0.0, "yellow: 0, nothing to plan on"),
            (SignalGroup::DARK, 0.0, "dark: 0, a dark light is no plan"),
        ] {
            let got = advised_speed(&spat(state, 10.0), "northbound", 40.0, 5.0);
            assert_eq!(got, Some(want), "{why}; got {got:?}");
        }
    }
}
