//! The RSU's broadcast in the standard's words, as pure logic: nothing
//! here opens a socket or reads a clock (times are parameters).
//!
//! - [`time`]: the standard's time marks (tenths of a second within the
//!   hour), minute of the year and `DSecond`.
//! - [`spatem`]: a SPATEM from the light's snapshot, and what a car reads
//!   from one (each group's state, time left, next state and cycle).
//! - [`mapem`]: a MAPEM from the course: the intersection's reference
//!   point, each approach as an ingress lane (nodes from its stop line
//!   back along its waypoints) and an egress lane, signal groups and
//!   connections.
//! - [`wire`]: the GeoNetworking single-hop broadcast and BTP-B headers
//!   around a message, secured or not.
//! - [`security`]: IEEE 1609.2 / ETSI TS 103 097: the lot's PKI (a root
//!   and RSU tickets), signed packets, and what a car trusts.
//! - [`pcap`]: capture files of Ethernet frames (GeoNetworking ethertype)
//!   that Wireshark opens as they are.
//! - [`describe`]: a decoded message, field by field, for people.
//! - `net` (feature `net`): the multicast sockets, the crate's one piece
//!   of I/O.
//!
//! Encoding and decoding are `c-its-parser`'s (UPER on `rasn`); this crate
//! decides what goes in the fields and checks what comes out.

pub mod describe;
pub mod mapem;
#[cfg(feature = "net")]
pub mod net;
pub mod pcap;
pub mod security;
pub mod spatem;
pub mod time;
pub mod wire;

pub use wire::{Message, Received, Station};

/// The largest datagram sent or read: one Ethernet frame's payload (here,
/// not in [`wire`], so that sealing a packet does not reach back into the
/// wire that calls it).
pub const MAX_DATAGRAM: usize = 1500;

/// Why bytes or content were refused, or a message could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum V2xError {
    /// Fewer bytes than a header or length field says.
    #[error("truncated: {0}")]
    Truncated(String),
    /// A version, type or port this crate does not speak.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// The ASN.1 did not decode (or encode) as the message's type.
    #[error("not a valid {what}: {why}")]
    Asn { what: &'static str, why: String },
    /// The message decoded but says something a car cannot use.
    #[error("{0}")]
    Content(String),
    /// More than a datagram or a capture may hold.
    #[error("too large: {0}")]
    TooLarge(String),
}

/// Refuse a header of another protocol version or message type.
pub(crate) fn check_header(
    h: &c_its_parser::standards::cdd_2_2_1::etsi_its_cdd::ItsPduHeader,
    message_id: u8,
) -> Result<(), V2xError> {
    if h.protocol_version.0 != spatem::PROTOCOL_VERSION {
        return Err(V2xError::Unsupported(format!(
            "ITS PDU protocol version {} (this reads version {})",
            h.protocol_version.0,
            spatem::PROTOCOL_VERSION
        )));
    }
    if h.message_id.0 != message_id {
        return Err(V2xError::Unsupported(format!(
            "message id {} where {message_id} was expected",
            h.message_id.0
        )));
    }
    Ok(())
}
