//! The rsu node's waits on ROS time: until it is known (under `/clock` it
//! reads 0 until the first tick), and until the light's epoch.

use std::time::Duration;

/// ROS time, once it is known: under `/clock` it reads 0 until the first
/// tick. `None` if ROS shut down first.
pub(super) fn known_now() -> Option<rosrust::Time> {
    let mut told = false;
    while rosrust::is_ok() {
        let now = rosrust::now();
        if now.nanos() > 0 {
            return Some(now);
        }
        if !told {
            tracing::info!("waiting for /clock before the first SPaT");
            told = true;
        }
        std::thread::sleep(CLOCK_POLL);
    }
    None
}

/// Wait until ROS time reaches `epoch` (a simulation holds its clock at
/// the light's start while the nodes connect, so this is at once there).
pub(super) fn wait_for(epoch: rosrust::Time) -> bool {
    while rosrust::is_ok() {
        if rosrust::now() >= epoch {
            return true;
        }
        std::thread::sleep(CLOCK_POLL);
    }
    false
}

/// How often the clock is looked at while the node waits for it.
const CLOCK_POLL: Duration = Duration::from_millis(5);
