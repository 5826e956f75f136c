//! How a world runs ([`SimConfig`]: its step, seed, radio, GPS, faults and
//! limits), the vehicles to put in it ([`VehicleSpec`]), and why one could
//! not be built ([`SimError`]).

use std::time::Duration;

use crate::driver::DriverKind;
use crate::params::Limits;

/// Simulated GPS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsConfig {
    /// Fixes per second (0: none).
    pub rate_hz: u32,
    /// Standard deviation of each axis' error, m.
    pub noise_sd_m: f64,
    /// Chance that a fix is an outlier.
    pub outlier_prob: f64,
    /// Size of an outlier's jump, m.
    pub outlier_m: f64,
    /// The cars localise from these fixes (through the Kalman filter of
    /// [`waypoints::kalman`]) instead of knowing where they are; the judge
    /// still uses the true motion.
    pub localise: bool,
}

impl Default for GpsConfig {
    fn default() -> Self {
        Self {
            rate_hz: 10,
            noise_sd_m: 0.0,
            outlier_prob: 0.0,
            outlier_m: 15.0,
            localise: false,
        }
    }
}

/// Faults on the radio between the RSU and the cars (the kernel here has
/// no netem; the simulator injects them itself). Every draw comes from the
/// world's seed, so a faulty run is as repeatable as a clean one.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkFaults {
    /// Chance that a broadcast is lost.
    pub loss: f64,
    /// Delay of every message, s ...
    pub latency_s: f64,
    /// ... plus a uniform extra delay in `[0, jitter_s)`.
    pub jitter_s: f64,
    /// Chance that a message arrives a second time, up to a period later.
    pub duplicate: f64,
    /// Chance that a message is held back one to three broadcast periods,
    /// so newer ones overtake it.
    pub reorder: f64,
    /// RSU restarts as (at, down for), s: no broadcast while it is down;
    /// the light keeps its cycle (a fixed-time controller runs from its
    /// epoch) and the RSU's phase count starts again.
    pub rsu_restarts_s: Vec<(f64, f64)>,
}

impl LinkFaults {
    /// Any fault on the messages themselves (restarts aside).
    pub(super) fn any(&self) -> bool {
        self.loss > 0.0
            || self.latency_s > 0.0
            || self.jitter_s > 0.0
            || self.duplicate > 0.0
            || self.reorder > 0.0
    }
}

/// How the world runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Fixed step.
    pub dt: Duration,
    pub seed: u64,
    /// How often the RSU broadcasts its SPaT.
    pub spat_period: Duration,
    /// A SPaT older than this is lost.
    pub spat_timeout: Duration,
    /// Where the light is in its cycle at t = 0, s.
    pub light_offset_s: f64,
    /// Radio outages (start, end) in seconds: no SPaT reaches any car.
    pub link_outages_s: Vec<(f64, f64)>,
    /// Loss, latency, duplicates, reordering and RSU restarts.
    pub faults: LinkFaults,
    pub gps: GpsConfig,
    /// Keep every vehicle's trajectory (and GPS fixes).
    pub record: bool,
    /// Stop the run here at the latest, s.
    pub t_max_s: f64,
    pub limits: Limits,
    /// One speed cap for every driver of a comparison, m/s: the human's
    /// desired speed (its wobble clipped to it), the non-adaptive car's and
    /// the paper rule's target, glide's maximum. `None`: each driver its
    /// own (the paper's 5 mph, the human's fitted cruise, the course limit).
    pub max_speed_mps: Option<f64>,
    /// Glide's comfort/speed weight ([`crate::glide::GlideParams::weight`]);
    /// `None`: its default.
    pub glide_weight: Option<f64>,
    /// Threads that step the cars (0: one per core). Each car's step reads
    /// only the state at the step's start and draws from its own random
    /// stream, so the result is the same for any count; a world of fewer
    /// than [`PARALLEL_MIN_CARS`] cars steps on one thread.
    pub threads: usize,
}

/// Fewer cars than this step on one thread: handing them out costs more
/// than it saves.
pub const PARALLEL_MIN_CARS: usize = 128;

impl SimConfig {
    /// Refuse a configuration no world can run, naming the field.
    pub(super) fn check(&self) -> Result<(), SimError> {
        let dt_ns = ns(self.dt);
        if dt_ns == 0 || self.dt > Duration::from_secs(1) {
            return Err(SimError::Bad {
                field: "dt",
                value: format!("{:?}", self.dt),
                why: "a step must be in (0, 1] s",
            });
        }
        if !(self.light_offset_s.is_finite() && self.light_offset_s >= 0.0) {
            return Err(SimError::Bad {
                field: "light_offset_s",
                value: self.light_offset_s.to_string(),
                why: "must be a finite number of seconds, at least 0",
            });
        }
        if let Some(w) = self.glide_weight {
            if !(0.0..=1.0).contains(&w) {
                return Err(SimError::Bad {
                    field: "glide_weight",
                    value: w.to_string(),
                    why: "a weight between 0 (speed first) and 1 (comfort first)",
                });
            }
        }
        if let Some(cap) = self.max_speed_mps {
            if !(cap.is_finite() && cap > 0.0) {
                return Err(SimError::Bad {
                    field: "max_speed_mps",
                    value: cap.to_string(),
                    why: "a speed cap must be a finite speed above 0 m/s",
                });
            }
        }
        Ok(())
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: Duration::from_millis(50),
            seed: 1,
            spat_period: Duration::from_millis(100),
            spat_timeout: crate::DEFAULT_SPAT_TIMEOUT,
            light_offset_s: 0.0,
            link_outages_s: Vec::new(),
            faults: LinkFaults::default(),
            gps: GpsConfig::default(),
            record: true,
            t_max_s: 600.0,
            limits: Limits::default(),
            max_speed_mps: None,
            glide_weight: None,
            threads: 0,
        }
    }
}

/// One vehicle to put in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSpec {
    pub name: String,
    pub lane: String,
    pub driver: DriverKind,
    /// Where it starts, metres along its lane.
    pub start_m: f64,
    pub start_speed_mps: f64,
    /// It is done after this many laps (0: never).
    pub laps: f64,
}

/// Why a world could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("course: {0}")]
    Course(String),
    #[error("vehicle {vehicle:?}: lane {lane:?} is not in the course")]
    UnknownLane { vehicle: String, lane: String },
    #[error("vehicle {vehicle:?}: signal group {group:?} of its lane is not in the signal plan")]
    UnknownGroup { vehicle: String, group: String },
    #[error("vehicles {a:?} and {b:?} overlap at the start on lane {lane:?} ({gap_m:.2} m bumper to bumper; a car is {length_m} m long)")]
    Overlap {
        a: String,
        b: String,
        lane: String,
        gap_m: f64,
        length_m: f64,
    },
    #[error("{field}: {value} is not a usable value ({why})")]
    Bad {
        field: &'static str,
        value: String,
        why: &'static str,
    },
}

/// A duration in whole nanoseconds (saturating).
pub(super) fn ns(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}
