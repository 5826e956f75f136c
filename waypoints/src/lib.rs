//! GPS waypoint courses for infrastructure-assisted intersection control.
//!
//! - [`geodesy`]: haversine distance, bearing, and a local east/north plane.
//! - [`course`]: the course model (lanes, intersections), also the file schema.
//! - [`validate`]: every problem in a course, each naming where it is.
//! - [`polyline`]: a lane's geometry: length, projection, poses along it.
//! - [`route`]: progress along a lane, a forward-only tracker, next stop point.
//! - [`yaml`]: the one module that reads and writes YAML (our format and the
//!   paper's two-key waypoint files); the only file I/O in this crate.
//! - [`builtin`]: a course of our own modelled on the paper's test lot.
//! - [`record`]: recording a lane from GPS fixes while a student drives.
//! - [`nmea`]: NMEA 0183 sentences from a USB GPS, and which fixes to record.
//! - [`merge`]: the lanes recorded in a session as one course.
//! - [`source`]: a course by what a user typed (the built-in's name or a file).
//!
//! Everything but [`yaml`] is pure logic: no clock, no files.

pub mod builtin;
pub mod course;
pub mod geodesy;
pub mod kalman;
pub mod merge;
pub mod nmea;
pub mod polyline;
pub mod record;
pub mod route;
pub mod source;
pub mod validate;
pub mod yaml;

pub use course::{Approach, Course, Intersection, Lane};
pub use geodesy::{haversine_m, initial_bearing_deg, Enu, LatLon, LocalFrame, EARTH_RADIUS_M};
pub use route::{LaneRoute, NextStop, Polyline, Route, Stop, Tracker};
pub use source::load_course_or_builtin;
pub use validate::{validate, Problem};
