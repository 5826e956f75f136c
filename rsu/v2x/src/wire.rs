//! What goes on the air: a message in a GeoNetworking single-hop
//! broadcast (ETSI EN 302 636-4-1: basic, common and SHB headers) with a
//! BTP-B header (EN 302 636-5-1; destination port 2004 for SPATEM, 2003
//! for MAPEM, TS 103 248), then, when the RSU signs, the project's
//! envelope.
//!
//! **The envelope is this project's, not the standard's.** The standard
//! signs with IEEE 1609.2 / TS 103 097 (ECDSA P-256 under a certificate
//! chain) in a secured GeoNetworking packet; no maintained crate here
//! builds one (`geonetworking` decodes them only), so the RSU signs with
//! the ed25519 key it signs `/spat` with (`rsu::auth`) and appends:
//!
//! ```text
//! "ISE1" | key id (8 bytes) | sequence (u64, big-endian) |
//! stamp (i64 ns of the RSU's clock, big-endian) | ed25519 signature (64)
//! ```
//!
//! The signature covers a domain tag, the whole GeoNetworking packet and
//! the envelope up to the signature. A GeoNetworking receiver that knows
//! nothing of it reads the packet as usual: the packet's own length field
//! ends it (Wireshark shows the 92 bytes as the frame's trailer).

use c_its_parser::gn::en302636_4_1 as gn;
use c_its_parser::gn::Decode as _;
use c_its_parser::standards::mapem_2_2_1::mapem_pdu_descriptions::MAPEM;
use c_its_parser::standards::spatem_2_2_1::spatem_pdu_descriptions::SPATEM;
use c_its_parser::transport::{BasicTransportBHeader, TransportHeader};
use c_its_parser::{EncodingRules, Headers, ItsMessage};

use crate::V2xError;

/// BTP-B destination ports (ETSI TS 103 248).
pub const BTP_PORT_MAPEM: u16 = 2003;
pub const BTP_PORT_SPATEM: u16 = 2004;
/// The largest datagram sent or read: one Ethernet frame's payload.
pub const MAX_DATAGRAM: usize = 1500;
/// The envelope's first bytes.
pub const ENVELOPE_MAGIC: [u8; 4] = *b"ISE1";
/// The envelope's length.
pub const ENVELOPE_LEN: usize = 4 + 8 + 8 + 8 + 64;
/// Signed before the packet, so an envelope's signature is never taken
/// for one over anything else the key signs.
pub const ENVELOPE_DOMAIN: &[u8] = b"intersection-station/v2x-envelope/v1\0";
/// Milliseconds from the Unix epoch to the ITS epoch (2004-01-01 UTC),
/// and the leap seconds TAI has gained on UTC since (the GeoNetworking
/// timestamp counts TAI).
const ITS_EPOCH_UNIX_MS: u64 = 1_072_915_200_000;
const LEAP_SINCE_2004_MS: u64 = 5_000;

/// A message the RSU sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    Spatem(Box<SPATEM>),
    Mapem(Box<MAPEM>),
}

impl Message {
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Spatem(_) => "SPATEM",
            Self::Mapem(_) => "MAPEM",
        }
    }

    fn port(&self) -> u16 {
        match self {
            Self::Spatem(_) => BTP_PORT_SPATEM,
            Self::Mapem(_) => BTP_PORT_MAPEM,
        }
    }

    /// The message alone, UPER.
    pub fn uper(&self) -> Result<Vec<u8>, V2xError> {
        let r = match self {
            Self::Spatem(m) => c_its_parser::en::encode_to_uper(m.as_ref()),
            Self::Mapem(m) => c_its_parser::en::encode_to_uper(m.as_ref()),
        };
        r.map_err(|why| V2xError::Asn {
            what: self.kind(),
            why,
        })
    }
}

/// The sender, as its GeoNetworking header names it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub station_id: u32,
    /// Where the RSU stands.
    pub position: waypoints::LatLon,
}

impl Station {
    /// Its GeoNetworking address: a locally administered MAC from the
    /// station id.
    #[must_use]
    pub fn mac(&self) -> [u8; 6] {
        let id = self.station_id.to_be_bytes();
        [0x02, 0x00, id[0], id[1], id[2], id[3]]
    }

    fn headers(
        &self,
        at_s: f64,
    ) -> Result<(gn::BasicHeader, gn::CommonHeader, gn::ExtendedHeader), V2xError> {
        let bad =
            |e: &dyn std::fmt::Debug| V2xError::Content(format!("GeoNetworking header: {e:?}"));
        let basic = gn::BasicHeader::try_new(
            1,
            gn::NextAfterBasic::CommonHeader,
            gn::Lifetime::from_milliseconds(1_000),
            1,
        )
        .map_err(|e| bad(&e))?;
        let common = gn::CommonHeader::from_values(
            gn::NextAfterCommon::BTPB,
            gn::HeaderType::TopologicallyScopedBroadcast(gn::BroadcastType::SingleHop),
            gn::TrafficClass::try_new(false, false, 2).map_err(|e| bad(&e))?,
            false,
            0,
            1,
        );
        let ms = (at_s.max(0.0) * 1000.0) as u64;
        let mut spv = gn::LongPositionVector {
            gn_address: gn::Address::new(false, gn::StationType::RoadSideUnit, self.mac()),
            timestamp: gn::Timestamp::from_its_timestamp(
                ms.saturating_sub(ITS_EPOCH_UNIX_MS) + LEAP_SINCE_2004_MS,
            ),
            ..Default::default()
        };
        spv.latitude = (self.position.lat_deg * 1e7).round() as i32;
        spv.longitude = (self.position.lon_deg * 1e7).round() as i32;
        Ok((
            basic,
            common,
            gn::ExtendedHeader::SHB(gn::SingleHopBroadcast {
                source_position_vector: spv,
                media_dependent_data: [0; 4],
            }),
        ))
    }
}

/// The packet of `msg` sent at `at_s` (Unix seconds on the RSU's clock):
/// GeoNetworking, BTP-B and the message in UPER.
pub fn packet(msg: &Message, station: &Station, at_s: f64) -> Result<Vec<u8>, V2xError> {
    let (basic, common, extended) = station.headers(at_s)?;
    let geonetworking = Some(c_its_parser::gn::Packet::Unsecured {
        basic,
        common,
        extended: Some(extended),
        payload: &[],
    });
    let transport = Some(Box::new(TransportHeader::BtpB(BasicTransportBHeader {
        destination_port: msg.port(),
        destination_port_info: 0,
    })));
    let its = match msg.clone() {
        Message::Spatem(etsi) => ItsMessage::Spatem {
            geonetworking,
            transport,
            etsi,
        },
        Message::Mapem(etsi) => ItsMessage::Mapem {
            geonetworking,
            transport,
            etsi,
        },
    };
    let bytes = its
        .encode(EncodingRules::UPER)
        .map_err(|why| V2xError::Asn {
            what: msg.kind(),
            why,
        })?;
    if bytes.len() + ENVELOPE_LEN > MAX_DATAGRAM {
        return Err(V2xError::TooLarge(format!(
            "a {} of {} bytes (a datagram holds {MAX_DATAGRAM} with the envelope's {ENVELOPE_LEN})",
            msg.kind(),
            bytes.len()
        )));
    }
    Ok(bytes)
}

/// The project's signed envelope (see the module's notes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Envelope {
    pub key_id: [u8; 8],
    pub seq: u64,
    /// The RSU's clock when it sent the packet, ns.
    pub stamp_ns: i64,
    pub signature: [u8; 64],
}

impl Envelope {
    #[must_use]
    pub fn stamp_s(&self) -> f64 {
        self.stamp_ns as f64 / 1e9
    }

    /// The key id as `rsu::auth` writes it (hex).
    #[must_use]
    pub fn key_id_hex(&self) -> String {
        use std::fmt::Write as _;
        self.key_id.iter().fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
    }

    fn head(&self) -> [u8; ENVELOPE_LEN - 64] {
        let mut h = [0; ENVELOPE_LEN - 64];
        h[..4].copy_from_slice(&ENVELOPE_MAGIC);
        h[4..12].copy_from_slice(&self.key_id);
        h[12..20].copy_from_slice(&self.seq.to_be_bytes());
        h[20..28].copy_from_slice(&self.stamp_ns.to_be_bytes());
        h
    }

    fn parse(b: &[u8]) -> Result<Self, V2xError> {
        if b.len() != ENVELOPE_LEN || b[..4] != ENVELOPE_MAGIC {
            return Err(V2xError::Unsupported(format!(
                "{} bytes after the GeoNetworking packet that are not an envelope (expected {ENVELOPE_LEN} starting \"ISE1\")",
                b.len()
            )));
        }
        let arr = |r: std::ops::Range<usize>| <[u8; 8]>::try_from(&b[r]).unwrap_or_default();
        let mut signature = [0; 64];
        signature.copy_from_slice(&b[28..]);
        Ok(Self {
            key_id: arr(4..12),
            seq: u64::from_be_bytes(arr(12..20)),
            stamp_ns: i64::from_be_bytes(arr(20..28)),
            signature,
        })
    }
}

/// What the signature covers: the domain tag, the packet, the envelope's
/// head.
#[must_use]
pub fn signed_bytes(packet: &[u8], envelope: &Envelope) -> Vec<u8> {
    let mut m = Vec::with_capacity(ENVELOPE_DOMAIN.len() + packet.len() + ENVELOPE_LEN);
    m.extend_from_slice(ENVELOPE_DOMAIN);
    m.extend_from_slice(packet);
    m.extend_from_slice(&envelope.head());
    m
}

/// `packet` with a signed envelope after it: the signer's key id, the
/// sequence number `seq`, the stamp `stamp_s` and `sign`'s signature over
/// [`signed_bytes`].
#[must_use]
pub fn seal(
    mut packet: Vec<u8>,
    key_id: [u8; 8],
    seq: u64,
    stamp_s: f64,
    sign: impl FnOnce(&[u8]) -> [u8; 64],
) -> Vec<u8> {
    let mut env = Envelope {
        key_id,
        seq,
        stamp_ns: (stamp_s * 1e9).round() as i64,
        signature: [0; 64],
    };
    env.signature = sign(&signed_bytes(&packet, &env));
    packet.extend_from_slice(&env.head());
    packet.extend_from_slice(&env.signature);
    packet
}

/// A datagram taken apart: the GeoNetworking packet, its envelope if it
/// has one, and the message.
#[derive(Debug, Clone, PartialEq)]
pub struct Received<'a> {
    pub packet: &'a [u8],
    pub envelope: Option<Envelope>,
    pub message: Message,
    /// The sender's station id and GeoNetworking timestamp.
    pub source: (u32, u32),
}

fn asn(what: &'static str) -> impl Fn(String) -> V2xError {
    move |why| V2xError::Asn { what, why }
}

/// A datagram's GeoNetworking packet and its envelope, without decoding
/// the message: what a receiver checks first (an envelope that does not
/// verify costs no ASN.1 decoding). Refused with a reason as [`open`].
pub fn split(datagram: &[u8]) -> Result<(&[u8], Option<Envelope>), V2xError> {
    if datagram.len() > MAX_DATAGRAM {
        return Err(V2xError::TooLarge(format!(
            "{} bytes (at most {MAX_DATAGRAM})",
            datagram.len()
        )));
    }
    check_gn(datagram)?;
    let d = c_its_parser::gn::Packet::decode(datagram)
        .map_err(|e| V2xError::Truncated(format!("GeoNetworking packet: {e:?}")))?;
    let (packet, rest) = datagram.split_at(d.bytes_consumed.min(datagram.len()));
    let envelope = (!rest.is_empty())
        .then(|| Envelope::parse(rest))
        .transpose()?;
    Ok((packet, envelope))
}

/// Take a datagram apart. Refused with a reason: too large, truncated, a
/// GeoNetworking version or header type other than a version 1 single-hop
/// broadcast with BTP-B, a message that is neither SPATEM nor MAPEM or not
/// on its port, bytes after the packet that are not an envelope.
pub fn open(datagram: &[u8]) -> Result<Received<'_>, V2xError> {
    let (packet, envelope) = split(datagram)?;
    let its = c_its_parser::de::decode(packet, Headers::GnBtp)
        .map_err(asn("GeoNetworking/BTP payload"))?;
    let source = its
        .get_geonetworking()
        .and_then(|g| g.source_position_vector())
        .map_or((0, 0), |p| {
            let a = p.gn_address.address;
            (u32::from_be_bytes([a[2], a[3], a[4], a[5]]), p.timestamp.0)
        });
    let port = match its.get_transport().as_deref() {
        Some(TransportHeader::BtpB(b)) => b.destination_port,
        _ => return Err(V2xError::Unsupported("a transport other than BTP-B".into())),
    };
    let message = match its {
        ItsMessage::Spatem { etsi, .. } => Message::Spatem(etsi),
        ItsMessage::Mapem { etsi, .. } => Message::Mapem(etsi),
    };
    if message.port() != port {
        return Err(V2xError::Unsupported(format!(
            "a {} on BTP port {port} (its port is {})",
            message.kind(),
            message.port()
        )));
    }
    Ok(Received {
        packet,
        envelope,
        message,
        source,
    })
}

/// The fixed part of the headers, checked before any decoder sees them.
fn check_gn(b: &[u8]) -> Result<(), V2xError> {
    const FIXED: usize = 4 + 8 + 28 + 4;
    if b.len() < FIXED {
        return Err(V2xError::Truncated(format!(
            "{} bytes; a GeoNetworking single-hop broadcast with BTP-B takes at least {FIXED}",
            b.len()
        )));
    }
    let version = b[0] >> 4;
    if version != 1 {
        return Err(V2xError::Unsupported(format!(
            "GeoNetworking version {version} (this reads 1)"
        )));
    }
    if b[0] & 0x0f != 1 {
        return Err(V2xError::Unsupported(format!(
            "basic header's next header {} (a secured or unknown packet; this reads 1, the common header)",
            b[0] & 0x0f
        )));
    }
    if b[4] >> 4 != 2 || b[5] != 0x50 {
        return Err(V2xError::Unsupported(format!(
            "common header next {} type 0x{:02x} (this reads 2, BTP-B, in a single-hop broadcast, 0x50)",
            b[4] >> 4,
            b[5]
        )));
    }
    // The source's speed, 15 bits of two's complement (0.01 m/s): the
    // `geonetworking` decoder (0.4.2) panics on a negative one (it does
    // not sign-extend), so one crafted datagram would end a car's node.
    // An RSU stands still; a negative speed is refused here, with a reason.
    let speed = u16::from_be_bytes([b[32], b[33]]) & 0x7fff;
    if speed & 0x4000 != 0 {
        return Err(V2xError::Unsupported(format!(
            "a source moving backwards (speed field 0x{speed:04x}); an RSU stands still"
        )));
    }
    let payload = usize::from(u16::from_be_bytes([b[8], b[9]]));
    let need = 4 + 8 + 28 + payload;
    if b.len() < need {
        return Err(V2xError::Truncated(format!(
            "the common header says {payload} bytes of payload; {} are there",
            b.len() - 40
        )));
    }
    Ok(())
}
