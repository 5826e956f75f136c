//! Each generated type's md5sum is the one ROS computes: the values below
//! come from `rosmsg md5` (Debian's ROS 1.16) for the standard packages and
//! from genmsg's `compute_md5` on our `intersection_msgs` files (the same
//! function rosmsg calls; it gives `std_msgs/Header` as rosmsg does). With
//! only `ROS_PACKAGE_PATH` set, rosrust would build empty types whose
//! md5sums would differ.

use ros_glue::msg;
use rosrust::Message;

fn md5<T: Message>() -> String {
    T::md5sum()
}

/// A message type's name, its md5sum as generated here, and ROS's.
type Row = (&'static str, fn() -> String, &'static str);

/// Each type we use.
const TABLE: [Row; 19] = [
    (
        "rosgraph_msgs/Clock",
        md5::<msg::rosgraph_msgs::Clock>,
        "a9c97c1d230cfc112e270351a944ee47",
    ),
    (
        "std_msgs/Bool",
        md5::<msg::std_msgs::Bool>,
        "8b94c1b53db61fb6aed406028ad6332a",
    ),
    (
        "std_msgs/Time",
        md5::<msg::std_msgs::Time>,
        "cd7166c74c552c311fbcc2fe5a7bc289",
    ),
    (
        "std_msgs/Int32",
        md5::<msg::std_msgs::Int32>,
        "da5909fbe378aeaf85e547e830cc1bb7",
    ),
    (
        "std_msgs/Float64",
        md5::<msg::std_msgs::Float64>,
        "fdb28210bfa9d7c91146260178d9a584",
    ),
    (
        "std_msgs/String",
        md5::<msg::std_msgs::String>,
        "992ce8a1687cec8c8bd883ec73ca41d1",
    ),
    (
        "std_msgs/Header",
        md5::<msg::std_msgs::Header>,
        "2176decaecbce78abc3b96ef049fabed",
    ),
    (
        "geometry_msgs/Twist",
        md5::<msg::geometry_msgs::Twist>,
        "9f195f881246fdfa2798d1d3eebca84a",
    ),
    (
        "geometry_msgs/Vector3",
        md5::<msg::geometry_msgs::Vector3>,
        "4a842b65f413084dc2b10fb484ea7f17",
    ),
    (
        "sensor_msgs/NavSatFix",
        md5::<msg::sensor_msgs::NavSatFix>,
        "2d3a8cd499b9b4a0249fb98fd05cfa48",
    ),
    (
        "sensor_msgs/NavSatStatus",
        md5::<msg::sensor_msgs::NavSatStatus>,
        "331cdbddfa4bc96ffc3b9ad98900a54c",
    ),
    (
        "nav_msgs/Odometry",
        md5::<msg::nav_msgs::Odometry>,
        "cd5e73d190d741a2f92e81eda573aca7",
    ),
    (
        "intersection_msgs/QueuedVehicle",
        md5::<msg::intersection_msgs::QueuedVehicle>,
        "44fa850552767bbefe5b2103c21585ab",
    ),
    (
        "intersection_msgs/SignalGroup",
        md5::<msg::intersection_msgs::SignalGroup>,
        "9ba3c2334ac4673d81f4f2b26108f32b",
    ),
    (
        "intersection_msgs/Spat",
        md5::<msg::intersection_msgs::Spat>,
        "d65c96b8b8987e5bdeabc5e84ea55560",
    ),
    (
        "intersection_msgs/VehicleStatus",
        md5::<msg::intersection_msgs::VehicleStatus>,
        "ce552170f1ab0285580c4fee43ec4cc9",
    ),
    (
        "intersection_msgs/AllStop",
        md5::<msg::intersection_msgs::AllStop>,
        "fd9e331736bfa6d73d477c974051e7c7",
    ),
    (
        "intersection_msgs/RsuStatus",
        md5::<msg::intersection_msgs::RsuStatus>,
        "99ed96e77085f2c0ddca94803c982869",
    ),
    (
        "intersection_msgs/SetPlan",
        md5::<msg::intersection_msgs::SetPlan>,
        "fede893f82c0fa61611748577b4c0ff1",
    ),
];

#[test]
fn md5sums_match_ros() {
    for (name, ours, ros) in TABLE {
        assert_eq!(ours(), ros, "{name}");
    }
}
