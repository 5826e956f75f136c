//! The roadside unit's traffic light, as pure logic: time is a parameter.
//!
//! - [`plan`]: signal groups (one per approach), light states, modes
//!   (crosswalk, four-way, manual; one table of their names) and validated
//!   durations; [`PlanConfig::fixed`] builds the paper's fixed-time plan.
//! - [`controller`]: which phase is on at any time `t`, deterministic from
//!   (plan, start, t); edits take effect at the next phase boundary.
//! - [`spat`]: the snapshot the RSU broadcasts (per group: state, time left,
//!   next state and its duration), from which the paper's three values follow.
//! - [`light`]: the light as the node serves it: edits from the service or
//!   the parameters, their validation, and what a refusal restores.
//! - [`timing`]: when the node sends what, told the time.
//! - [`auth`]: signed SPaT; [`all_stop`]: the operator's order that every
//!   car holds and the light shows all-red, signed the same way.
//! - [`queue`]: each approach's cars in arrival order and the slot each is
//!   given at the line ([`queue::schedule_approaches`], the one rule the
//!   rsu node and the simulator's RSU follow); [`sightings`]: the cars as the
//!   RSU hears them (odometry placed on its lane) and their queues.
//! - [`rosserial`]: the light board's protocol (frames, the board's
//!   messages, the host's link state), with no ROS needed.
//! - Feature `ros`: `ros`, SPaT and the paper's topics as ROS messages;
//!   `node`, the `rsu` node, a thin shell around [`light`]; `cars`, its
//!   subscriptions to every car's odometry; `light_link`, its link to a
//!   board over TCP or serial; `state_file`, where the light is across a
//!   restart; `broadcast`, its SPATEM and MAPEM on a multicast group.

pub mod all_stop;
pub mod auth;
pub mod controller;
pub mod light;
pub mod plan;
pub mod queue;
pub mod rosserial;
pub mod sightings;
pub mod spat;
pub mod timing;

pub use controller::Controller;
pub use light::{Edit, EditRefused, Light, ParamValue, Params, Reconciled};
pub use plan::{
    Hold, LightState, Mode, Phase, PlanConfig, PlanError, SignalPlan, UnknownMode, MAX_PHASE_S,
    MIN_CLEARANCE_S, MIN_GREEN_S,
};
pub use spat::{GroupTiming, PaperLight, Spat};

#[cfg(feature = "ros")]
pub mod broadcast;
#[cfg(feature = "ros")]
pub mod cars;
#[cfg(feature = "ros")]
pub mod light_link;
#[cfg(feature = "ros")]
pub mod node;
#[cfg(feature = "ros")]
pub mod ros;
#[cfg(feature = "ros")]
pub mod state_file;
