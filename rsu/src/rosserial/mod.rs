//! rosserial, as the paper's light board speaks it (Wemos D1 over Wi-Fi TCP
//! to port 11411, or any board over USB serial), with no ROS needed:
//!
//! - [`frame`]: the wire format (Hydro and later) and a decoder that
//!   resynchronises after garbage and never panics;
//! - [`msg`]: the messages exchanged (`TopicInfo`, `Log`, `Time`, `Bool`);
//! - [`host`]: the RSU's side: negotiation, time sync, the board's
//!   `/light/<group>/state` subscriptions served from the light;
//! - [`board`]: the board's side, with its fail-safe (flashing yellow).
//!
//! Pure logic: bytes and time in, bytes out. The rsu node moves the bytes
//! over serial or TCP; `station light emulate` plays the board.

pub mod board;
pub mod frame;
pub mod host;
pub mod msg;

pub use board::Board;
pub use frame::{Decoder, Frame, Reject};
pub use host::{Event, Host, LinkState, Status};

/// The usual serial speed of a rosserial link.
pub const DEFAULT_BAUD: u32 = 57_600;

#[cfg(test)]
mod tests;
