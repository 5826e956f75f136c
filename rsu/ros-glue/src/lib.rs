//! ROS1 glue: message types and the embedded master.
//!
//! - [`msg`]: rosrust types generated from the `.msg`/`.srv` files vendored
//!   in `msg/` (so it builds with no ROS installed; a test pins each md5sum
//!   to the value ROS computes).
//! - [`master`]: use the master at `ROS_MASTER_URI` if one answers, or host
//!   one in process (ros-core-rs) on that address.
//! - [`node`]: what every node does alike: logging and exit status, joining
//!   ROS (with `/use_sim_time` set first when asked), advertising and
//!   subscribing with errors that name the topic, service or parameter, and
//!   loading its course.
//! - [`access`] and [`service`]: who may drive a node: `shutdown` and
//!   services only from the operators' hosts (ROS1 takes them from anyone).
//! - [`msg_check`]: a message's lengths walked against its type's own
//!   definition before rosrust decodes it, for every subscription and
//!   service of the nodes and for the station's readers.

pub mod access;
pub mod master;
pub mod msg_check;
pub mod node;
pub mod service;

/// The bytes a SPaT's signature covers: the message as it travels, with
/// its `signature` field empty (so its key id, sequence number and stamp
/// are covered with the rest) and `header.seq` zero (every ROS publisher,
/// rosrust's and rospy's, writes its own count there as it sends). The RSU
/// signs them, a car verifies them (`rsu::auth`); both re-encode the
/// message the same way, ROS's serialization being canonical.
#[must_use]
pub fn spat_unsigned_bytes(msg: &msg::intersection_msgs::Spat) -> Vec<u8> {
    use rosrust::RosMsg as _;
    let mut unsigned = msg::intersection_msgs::Spat {
        signature: Vec::new(),
        ..msg.clone()
    };
    unsigned.header.seq = 0;
    // Writing into a Vec cannot fail.
    unsigned.encode_vec().unwrap_or_default()
}

/// The XML-RPC values parameters arrive as (rosrust's own version).
pub use xml_rpc;

/// Generated message types: `msg::std_msgs::Bool`, `msg::intersection_msgs::Spat`, ...
pub mod msg {
    rosrust::rosmsg_include!(
        std_msgs / Bool,
        std_msgs / Time,
        std_msgs / Int32,
        std_msgs / Float64,
        std_msgs / String,
        std_msgs / Header,
        rosgraph_msgs / Clock,
        geometry_msgs / Twist,
        geometry_msgs / Vector3,
        sensor_msgs / NavSatFix,
        sensor_msgs / NavSatStatus,
        nav_msgs / Odometry,
        intersection_msgs / AllStop,
        intersection_msgs / QueuedVehicle,
        intersection_msgs / SignalGroup,
        intersection_msgs / Spat,
        intersection_msgs / VehicleStatus,
        intersection_msgs / LightLink,
        intersection_msgs / RsuStatus,
        intersection_msgs / SetPlan
    );
}
