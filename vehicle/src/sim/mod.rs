//! The simulator, in the role the paper gave GazelleSim: many vehicles on a
//! course with the RSU's controller in the loop, a deterministic fixed
//! step, simulated GPS and odometry, and seeded randomness. The same inputs
//! give bit-identical outputs.
//!
//! - [`config`]: how a world runs, the vehicles to put in it, its errors;
//! - [`progress`]: the judging rule (red-light entries, laps, the fair end
//!   of run), shared with the simulator node and the station's sessions;
//! - [`car`]: a car: motion, driver, car following, GPS and its estimate;
//! - [`radio`]: the SPaT on the air, through the link's faults;
//! - [`traffic`]: leaders, car following, conflicts, collisions;
//! - [`world`]: the world and its step in five phases (broadcast,
//!   perceive, decide, integrate, judge).

pub mod car;
pub mod config;
pub mod progress;
mod queue;
pub mod radio;
pub mod traffic;
pub mod world;

pub(crate) use car::lane_of;
pub use car::{Estimate, GpsFix, Sample, Vehicle};
pub use config::{GpsConfig, LinkFaults, SimConfig, SimError, VehicleSpec, PARALLEL_MIN_CARS};
pub use progress::{Progress, Stepped, FAIR_END_REACH_M};
pub use world::World;
