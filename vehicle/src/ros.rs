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

/// A SPaT message as a car keeps it, arrived at `t_s`.
#[must_use]
pub fn heard(msg: &intersection_msgs::Spat, t_s: f64) -> HeardSpat {
    heard_by(msg, t_s, ("", ""))
}

/// The same, heard by the car `name` on lane `lane`: with its slot, if
/// the RSU has it in a group's queue ([`slot_of`]).
#[must_use]
pub fn heard_by(msg: &intersection_msgs::Spat, t_s: f64, (name, lane): (&str, &str)) -> HeardSpat {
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
