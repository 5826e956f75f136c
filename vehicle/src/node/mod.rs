//! The vehicle crate's ROS1 nodes, as library code so that the `vehicle`
//! and `sim` binaries and `station node` run the same thing:
//! - [`car`]: one connected car (the `vehicle` binary), around
//!   [`crate::onboard`];
//! - [`sim`]: the simulator (the `sim` binary), around [`crate::plant`].

pub mod car;
mod car_args;
pub mod gps;
mod hearing;
pub mod nmea_pty;
pub mod sim;
