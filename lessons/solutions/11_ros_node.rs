//! Lesson 11: a ROS1 node that listens to the light.
//!
//! The RSU publishes `/spat` (`intersection_msgs/Spat`) ten times a second
//! and at every change. A node joins the ROS graph (a master at
//! `ROS_MASTER_URI`), subscribes to the topic with a callback, and keeps
//! running (`rosrust::spin`) while the callback prints each message's
//! countdown. `station lesson run 11` starts an RSU with an embedded master
//! (no ROS install needed), runs your node against it and reads what it
//! prints.

use ros_glue::msg::intersection_msgs::{SignalGroup, Spat};

// ANCHOR: exercise
/// The countdown line for approach `group`: `northbound green 12.3 s`
/// (state in lower case, time left to a tenth); `None` if the message
/// does not name the approach.
pub fn countdown(spat: &Spat, group: &str) -> Option<String> {
    let g = spat.groups.iter().find(|g| g.name == group)?;
    let state = match g.state {
        SignalGroup::GREEN => "green",
        SignalGroup::YELLOW => "yellow",
        SignalGroup::DARK => "dark",
        _ => "red",
    };
    Some(format!("{} {state} {:.1} s", g.name, g.time_left_s))
}

fn main() {
    ros_glue::master::default_to_loopback();
    rosrust::init("countdown");
    let _sub = rosrust::subscribe("/spat", 10, |msg: Spat| {
        if let Some(line) = countdown(&msg, "northbound") {
            println!("{line}");
        }
    })
    .expect("subscribing /spat");
    rosrust::spin();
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
    }
}
