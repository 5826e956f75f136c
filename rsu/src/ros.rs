//! The RSU on ROS1: SPaT and the paper's three topics as messages.

use ros_glue::msg::intersection_msgs::{QueuedVehicle, SignalGroup, Spat as SpatMsg};
use ros_glue::msg::std_msgs;

use crate::plan::LightState;
use crate::spat::Spat;

/// `intersection_msgs/SignalGroup` state code.
#[must_use]
pub fn state_code(s: LightState) -> u8 {
    match s {
        LightState::Red => SignalGroup::RED,
        LightState::Green => SignalGroup::GREEN,
        LightState::Yellow => SignalGroup::YELLOW,
        LightState::Dark => SignalGroup::DARK,
    }
}

fn ros_time(base: rosrust::Time, d: std::time::Duration) -> rosrust::Time {
    rosrust::Time::from_nanos(base.nanos() + i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}

/// A time in seconds of ROS time as a `time` (zero for none).
fn ros_time_s(s: f64) -> rosrust::Time {
    if s.is_finite() && s > 0.0 {
        rosrust::Time::from_nanos((s * 1e9).round() as i64)
    } else {
        rosrust::Time::new()
    }
}

/// One group's queue as the message carries it (slots in ROS seconds).
#[must_use]
pub fn queue_msg(q: &crate::sightings::Queue) -> Vec<QueuedVehicle> {
    q.cars
        .iter()
        .map(|c| QueuedVehicle {
            vehicle: c.vehicle.clone(),
            lane: c.lane.clone(),
            distance_m: c.distance_m,
            speed_mps: c.v_mps,
            at: c
                .slot
                .map_or_else(rosrust::Time::new, |(at, _)| ros_time_s(at)),
            min_speed_mps: c.slot.map_or(0.0, |(_, v)| v),
        })
        .collect()
}

/// The SPaT message; controller times are offsets from `epoch` (ROS time
/// of the controller's start). `queues`: each group's queue, where the RSU
/// sees cars ([`crate::sightings`]).
#[must_use]
pub fn spat_msg(
    spat: &Spat,
    intersection: &str,
    epoch: rosrust::Time,
    queues: &[crate::sightings::Queue],
) -> SpatMsg {
    SpatMsg {
        header: std_msgs::Header {
            stamp: ros_time(epoch, spat.timestamp),
            ..Default::default()
        },
        intersection: intersection.to_owned(),
        phase_count: spat.seq,
        mode: spat.mode.name().to_owned(),
        cycle_s: spat.cycle.map_or(-1.0, |c| c.as_secs_f64()),
        groups: spat
            .groups
            .iter()
            .map(|g| SignalGroup {
                name: g.name.clone(),
                state: state_code(g.state),
                time_left_s: g.time_left.map_or(-1.0, |d| d.as_secs_f64()),
                next_state: state_code(g.next_state.unwrap_or(g.state)),
                next_duration_s: g.next_duration.map_or(-1.0, |d| d.as_secs_f64()),
                min_end: g
                    .min_end
                    .map_or_else(rosrust::Time::new, |d| ros_time(epoch, d)),
                max_end: g
                    .max_end
                    .map_or_else(rosrust::Time::new, |d| ros_time(epoch, d)),
                queue: queues
                    .iter()
                    .find(|q| q.group == g.name)
                    .map(queue_msg)
                    .unwrap_or_default(),
            })
            .collect(),
        plan_pending: spat.plan_pending,
        key_id: String::new(),
        auth_seq: 0,
        signature: Vec::new(),
    }
}

/// Sign `msg` (key id, the next sequence number, and the signature over
/// its bytes with the stamp it carries): [`crate::auth`].
pub fn sign(msg: &mut SpatMsg, signer: &mut crate::auth::Signer) {
    signer.key_id().clone_into(&mut msg.key_id);
    msg.auth_seq = signer.next_seq();
    msg.signature = signer.sign(&ros_glue::spat_unsigned_bytes(msg)).to_vec();
}

/// The paper's three values of one group: `state`, `time_to_next_state`
/// (a duration carried in a `std_msgs/Time`, as the paper's code does) and
/// `duration_of_next_state` (whole seconds). `None` while a state holds.
#[must_use]
pub fn paper_msgs(
    g: &crate::spat::GroupTiming,
) -> Option<(std_msgs::Bool, std_msgs::Time, std_msgs::Int32)> {
    let p = g.paper()?;
    Some((
        std_msgs::Bool { data: p.green },
        std_msgs::Time {
            data: rosrust::Time::from_nanos(
                i64::try_from(p.time_to_next_state.as_nanos()).unwrap_or(i64::MAX),
            ),
        },
        std_msgs::Int32 {
            data: p.duration_of_next_state_s,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::auth::{Claim, Rejection, Signer, Verifier};
    use crate::{Controller, Mode, SignalPlan};

    #[test]
    fn a_signed_spat_verifies_after_the_publisher_numbers_it_and_not_after_an_edit() {
        let key = ed25519_dalek::SigningKey::from_bytes(&[7; 32]);
        let mut signer = Signer::new(key.clone(), 1000);
        let mut verifier = Verifier::new(key.verifying_key());
        let plan =
            SignalPlan::fixed(&["northbound", "southbound"], Mode::Crosswalk, 25.0, 25.0).unwrap();
        let spat = Controller::new(plan, std::time::Duration::ZERO)
            .snapshot(std::time::Duration::from_secs(3));
        let epoch = rosrust::Time::from_nanos(1_000_000_000);
        let mut msg = spat_msg(&spat, "intersection", epoch, &[]);
        sign(&mut msg, &mut signer);
        // rosrust (and rospy) write their own header.seq as they send.
        msg.header.seq = 41;
        let now = msg.header.stamp.seconds();
        let check = |v: &mut Verifier, m: &SpatMsg| {
            let claim = Claim {
                key_id: &m.key_id,
                seq: m.auth_seq,
                stamp_s: m.header.stamp.seconds(),
                signature: &m.signature,
            };
            v.check(&claim, &ros_glue::spat_unsigned_bytes(m), now)
        };
        assert_eq!(check(&mut verifier, &msg), Ok(()));
        // The queue is signed too: a car added to it is a forgery.
        let mut queued = msg.clone();
        queued.auth_seq += 1;
        queued.groups[0].queue.push(QueuedVehicle::default());
        assert_eq!(check(&mut verifier, &queued), Err(Rejection::Forged));
        let mut green = msg.clone();
        green.auth_seq += 1;
        green.groups[0].state = SignalGroup::GREEN;
        green.groups[0].time_left_s = 99.0;
        assert_eq!(check(&mut verifier, &green), Err(Rejection::Forged));
        assert_eq!(check(&mut verifier, &msg), Err(Rejection::Replayed));
    }

    #[test]
    fn each_group_carries_its_queue_with_slots_as_ros_times() {
        let plan =
            SignalPlan::fixed(&["northbound", "southbound"], Mode::Crosswalk, 25.0, 25.0).unwrap();
        let spat = Controller::new(plan, std::time::Duration::ZERO)
            .snapshot(std::time::Duration::from_secs(3));
        let car = |vehicle: &str, slot| crate::sightings::Queued {
            vehicle: vehicle.into(),
            lane: "northbound".into(),
            distance_m: 12.5,
            v_mps: 1.5,
            slot,
        };
        let queues = [crate::sightings::Queue {
            group: "southbound".into(),
            cars: vec![car("car1", Some((1003.25, 2.1))), car("car2", None)],
        }];
        let msg = spat_msg(
            &spat,
            "i",
            rosrust::Time::from_nanos(1_000_000_000),
            &queues,
        );
        assert!(msg.groups[0].queue.is_empty());
        let q = &msg.groups[1].queue;
        assert_eq!(q.len(), 2);
        assert_eq!(
            (q[0].vehicle.as_str(), q[0].lane.as_str()),
            ("car1", "northbound")
        );
        assert_eq!(q[0].at.nanos(), 1_003_250_000_000);
        assert!((q[0].min_speed_mps - 2.1).abs() < 1e-12);
        assert!((q[0].distance_m - 12.5).abs() < 1e-12 && (q[0].speed_mps - 1.5).abs() < 1e-12);
        assert_eq!((q[1].at.nanos(), q[1].min_speed_mps), (0, 0.0), "no slot");
    }
}
