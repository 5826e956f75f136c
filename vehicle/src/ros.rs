//! The vehicle side on ROS1: messages to and from the onboard logic, and
//! what the two node binaries share.

use ros_glue::msg::{geometry_msgs, intersection_msgs, nav_msgs, sensor_msgs, std_msgs};
use rsu::LightState;
use waypoints::{LatLon, LocalFrame};

use crate::dynamics::Pose;
use crate::onboard::{HeardSlot, HeardSpat};
use crate::signal::Signal;

/// A light state from its `intersection_msgs/SignalGroup` code.
#[must_use]
pub fn state_of(code: u8) -> LightState {
    match code {
        intersection_msgs::SignalGroup::GREEN => LightState::Green,
        intersection_msgs::SignalGroup::YELLOW => LightState::Yellow,
        intersection_msgs::SignalGroup::DARK => LightState::Dark,
        _ => LightState::Red,
    }
}

fn known(x: f64) -> Option<f64> {
    (x >= 0.0 && x.is_finite()).then_some(x)
}

/// When a SPaT was sent, on the receiver's clock: its stamp, or its
/// arrival if the stamp is (by at most [`rsu::auth::MAX_AHEAD_S`]) after
/// it. A message stamped outside [`rsu::auth::timely`]'s window never gets
/// here: the car's gate refuses it (it says nothing about now: before,
/// such a message was taken at its arrival, and a restarted RSU's first
/// SPaT, the light at its t = 0 sent before it knew the time, read as the
/// light now).
#[must_use]
pub fn sent_at(msg: &intersection_msgs::Spat, arrived_s: f64) -> f64 {
    msg.header.stamp.seconds().min(arrived_s)
}

/// A SPaT message as the car `name` on lane `lane` keeps it, arrived at
/// `t_s`: with its place in a group's queue, if the RSU has it there
/// ([`slot_of`]).
#[must_use]
pub fn heard(msg: &intersection_msgs::Spat, t_s: f64, (name, lane): (&str, &str)) -> HeardSpat {
    HeardSpat {
        slot: slot_of(msg, name, lane),
        groups: msg
            .groups
            .iter()
            .map(|g| {
                (
                    g.name.clone(),
                    Signal {
                        state: state_of(g.state),
                        time_left_s: known(g.time_left_s),
                        next_duration_s: known(g.next_duration_s),
                        cycle_s: known(msg.cycle_s),
                    },
                )
            })
            .collect(),
        stamp_s: sent_at(msg, t_s),
        phase_count: msg.phase_count,
        plan_pending: msg.plan_pending,
    }
}

/// Car `name`'s place in the SPaT's queues: the group whose queue has it
/// on lane `lane`, its slot, and the cars about it there. `None`: the RSU
/// sends no queue or does not see the car.
#[must_use]
pub fn slot_of(msg: &intersection_msgs::Spat, name: &str, lane: &str) -> Option<HeardSlot> {
    if name.is_empty() {
        return None;
    }
    let known = |x: f64| x.is_finite().then_some(x);
    let seen = |q: &intersection_msgs::QueuedVehicle| {
        Some((known(q.distance_m)?, known(q.speed_mps)?.max(0.0)))
    };
    msg.groups.iter().find_map(|g| {
        let mine: Vec<&intersection_msgs::QueuedVehicle> =
            g.queue.iter().filter(|q| q.lane == lane).collect();
        let k = mine.iter().position(|q| q.vehicle == name)?;
        let q = mine[k];
        let at_s = q.at.seconds();
        let speed = q.min_speed_mps;
        let slot = (at_s > 0.0 && at_s.is_finite() && speed.is_finite()).then(|| {
            crate::perception::LineSlot {
                at_s,
                min_speed_mps: speed.max(0.0),
                ahead: u32::try_from(k).unwrap_or(u32::MAX),
                behind: u32::try_from(mine.len() - 1 - k).unwrap_or(u32::MAX),
            }
        });
        Some(HeardSlot {
            group: g.name.clone(),
            distance_m: known(q.distance_m)?,
            slot,
            ahead: k.checked_sub(1).and_then(|a| seen(mine[a])),
            last: (k == 0 && mine.len() > 1)
                .then(|| mine.last().and_then(|l| seen(l)))
                .flatten(),
        })
    })
}

/// Odometry of a pose (local east/north plane, frame "map") and speed.
#[must_use]
pub fn odometry(
    name: &str,
    pose: &Pose,
    speed_mps: f64,
    yaw_rate: f64,
    stamp: rosrust::Time,
) -> nav_msgs::Odometry {
    let yaw = pose.sin.atan2(pose.cos);
    let mut o = nav_msgs::Odometry {
        child_frame_id: name.to_owned(),
        ..Default::default()
    };
    o.header.stamp = stamp;
    "map".clone_into(&mut o.header.frame_id);
    o.pose.pose.position.x = pose.x_m;
    o.pose.pose.position.y = pose.y_m;
    o.pose.pose.orientation.z = (yaw / 2.0).sin();
    o.pose.pose.orientation.w = (yaw / 2.0).cos();
    o.twist.twist.linear.x = speed_mps;
    o.twist.twist.angular.z = yaw_rate;
    o
}

/// The pose and speed an odometry message carries.
#[must_use]
pub fn from_odometry(o: &nav_msgs::Odometry) -> (Pose, f64) {
    let q = &o.pose.pose.orientation;
    let yaw = 2.0 * q.z.atan2(q.w);
    (
        crate::onboard::pose(
            o.pose.pose.position.x,
            o.pose.pose.position.y,
            yaw.cos(),
            yaw.sin(),
        ),
        o.twist.twist.linear.x,
    )
}

/// A GPS fix of a position in the course's plane.
#[must_use]
pub fn nav_sat_fix(
    frame: &LocalFrame,
    p: waypoints::Enu,
    stamp: rosrust::Time,
    name: &str,
) -> sensor_msgs::NavSatFix {
    let LatLon { lat_deg, lon_deg } = frame.to_geo(p);
    let mut f = sensor_msgs::NavSatFix {
        latitude: lat_deg,
        longitude: lon_deg,
        ..Default::default()
    };
    f.header.stamp = stamp;
    name.clone_into(&mut f.header.frame_id);
    f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
    f.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
    f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
    f
}

/// A velocity command.
#[must_use]
pub fn twist(speed_mps: f64, yaw_rate: f64) -> geometry_msgs::Twist {
    let mut t = geometry_msgs::Twist::default();
    t.linear.x = speed_mps;
    t.angular.z = yaw_rate;
    t
}

/// Status message fields.
#[must_use]
pub fn header(stamp: rosrust::Time) -> std_msgs::Header {
    std_msgs::Header {
        stamp,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use intersection_msgs::{QueuedVehicle, SignalGroup, Spat};

    fn queued(vehicle: &str, lane: &str, d: f64, at_s: f64) -> QueuedVehicle {
        QueuedVehicle {
            vehicle: vehicle.into(),
            lane: lane.into(),
            distance_m: d,
            speed_mps: 1.0,
            at: if at_s > 0.0 {
                rosrust::Time::from_nanos((at_s * 1e9) as i64)
            } else {
                rosrust::Time::new()
            },
            min_speed_mps: 0.0,
        }
    }

    #[test]
    fn a_car_finds_its_place_among_its_lanes_cars_in_the_queue() {
        let spat = Spat {
            groups: vec![
                SignalGroup {
                    name: "other".into(),
                    ..SignalGroup::default()
                },
                SignalGroup {
                    name: "north".into(),
                    queue: vec![
                        queued("a", "n1", 3.0, 20.0),
                        queued("b", "n1", 9.0, 22.0),
                        queued("c", "n1", 15.0, 0.0),
                        // Another lane of the same group: not in n1's line.
                        queued("x", "n2", 5.0, 21.0),
                    ],
                    ..SignalGroup::default()
                },
            ],
            ..Spat::default()
        };
        let b = slot_of(&spat, "b", "n1").expect("b is queued");
        assert_eq!(b.group, "north");
        let s = b.slot.expect("a slot");
        assert!((s.at_s - 22.0).abs() < 1e-6);
        assert_eq!((s.ahead, s.behind), (1, 1));
        assert_eq!(b.ahead, Some((3.0, 1.0)));
        assert_eq!(b.last, None);
        let a = slot_of(&spat, "a", "n1").expect("a is queued");
        assert_eq!((a.ahead, a.last), (None, Some((15.0, 1.0))));
        // No green takes c: no slot, but its place and the car ahead.
        let c = slot_of(&spat, "c", "n1").expect("c is queued");
        assert_eq!((c.slot, c.ahead), (None, Some((9.0, 1.0))));
        assert_eq!(
            slot_of(&spat, "x", "n2")
                .and_then(|x| x.slot)
                .map(|s| s.ahead),
            Some(0)
        );
        // Not queued, on another lane, or unnamed: nothing.
        assert_eq!(slot_of(&spat, "z", "n1"), None);
        assert_eq!(slot_of(&spat, "a", "n2"), None);
        assert_eq!(heard(&spat, 1.0, ("", "n1")).slot, None);
        let mut bad = spat.clone();
        bad.groups[1].queue[1].distance_m = f64::NAN;
        assert_eq!(
            slot_of(&bad, "b", "n1"),
            None,
            "a distance that is no number"
        );
    }
}
