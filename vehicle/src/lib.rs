//! The vehicle side of the system, as pure logic: time is a parameter.
//!
//! - [`params`]: limits fit for a Polaris GEM e2.
//! - [`dynamics`]: jerk-limited longitudinal motion, the kinematic bicycle,
//!   pure-pursuit path following.
//! - [`signal`]: the light as a car knows it (with the age of its last
//!   message) and the green windows that follow.
//! - [`perception`]: what every driver sees ([`Perception`]) and answers
//!   ([`Command`], [`Advisory`]), and the stop-line rule they share.
//! - [`driver`]: the drivers by kind ([`DriverKind`], one table of names)
//!   and the non-adaptive car; [`human`] (fitted model), [`paper`] (the
//!   published rule) and [`glide`] (our planner) are the others.
//! - [`following`]: car following (the Intelligent Driver Model) and the
//!   start-up delay of a queue.
//! - [`onboard`]: one car's logic as the vehicle node runs it (localisation,
//!   the SPaT with its age, the driver, pure pursuit).
//! - [`sim`]: the deterministic multi-vehicle simulator ([`World`]) and
//!   [`sim::Progress`], the one rule for red-light crossings and laps.
//! - [`plant`]: the simulator node's world: car bodies that follow velocity
//!   commands ([`plant::Fleet`]) and the end-of-run [`plant::RunSummary`].
//! - [`experiment`]: the paper's matrix of light configs × drivers, with
//!   platoons; [`arterial`]: the benchmark scenario written for SUMO too.
//! - [`metrics`], [`energy`]: figures of a run; [`drives`]: the paper's
//!   real drives (cleaning, figures, the fit of the human model).
//! - `ros` and `node` (feature `ros`): messages, and the `vehicle` and
//!   `sim` nodes as library code (thin shells around [`onboard`] and
//!   [`plant`]).

use std::time::Duration;

pub mod arterial;
pub mod driver;
pub mod drives;
pub mod dynamics;
pub mod energy;
pub mod experiment;
pub mod faults;
pub mod following;
pub mod glide;
pub mod human;
pub mod metrics;
pub mod onboard;
pub mod paper;
pub mod params;
pub mod perception;
pub mod plant;
pub mod report;
pub mod signal;
pub mod sim;

pub use driver::{Custom, Driver, DriverKind, DriverLogic};
pub use perception::{Advisory, Command, Perception};
pub use sim::{SimConfig, VehicleSpec, World};

/// A SPaT older than this is treated as lost: glide predicts the light
/// from it for a while ([`signal::PREDICT_FOR_S`]), the other automated
/// drivers stop at the line as for a red ([`perception::lost_light`]).
pub const DEFAULT_SPAT_TIMEOUT: Duration = Duration::from_millis(300);

#[cfg(feature = "ros")]
pub mod node;
#[cfg(feature = "ros")]
pub mod ros;
