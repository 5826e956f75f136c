//! What goes on the air: a message in a GeoNetworking single-hop
//! broadcast (ETSI EN 302 636-4-1: basic, common and SHB headers) with a
//! BTP-B header (EN 302 636-5-1; destination port 2004 for SPATEM, 2003
//! for MAPEM, TS 103 248); when the RSU signs, the same packet secured
//! ([`crate::security`]): the basic header, then IEEE 1609.2 signed data
//! whose payload is the rest of the packet.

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
pub use crate::MAX_DATAGRAM;
/// Room kept in a datagram for the security around a packet: the signed
/// data's header, the signature and a whole certificate (about 230 bytes
/// for the lot's tickets).
pub const SECURITY_ROOM: usize = 320;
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
    if bytes.len() + SECURITY_ROOM > MAX_DATAGRAM {
        return Err(V2xError::TooLarge(format!(
            "a {} of {} bytes (a datagram holds {MAX_DATAGRAM} with {SECURITY_ROOM} for its security)",
            msg.kind(),
            bytes.len()
        )));
    }
    Ok(bytes)
}

/// The secured packet of `msg` sent at `at_s`: [`packet`], signed by
/// `ticket` under the message's PSID, generated at `generation_us`
/// (`Time64`; strictly after the signer's last), the signer named as
/// `naming` says.
pub fn secured(
    msg: &Message,
    station: &Station,
    at_s: f64,
    generation_us: u64,
    ticket: &crate::security::Credential,
    naming: crate::security::seal::Naming,
) -> Result<Vec<u8>, V2xError> {
    let p = packet(msg, station, at_s)?;
    let psid = crate::security::psid_of(msg.kind()).unwrap_or(0);
    crate::security::seal::seal(&p, psid, generation_us, ticket, naming)
}

/// A datagram taken apart: the GeoNetworking packet (unsecured), the
/// security around it if it was secured, and the message.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    pub packet: Vec<u8>,
    pub security: Option<crate::security::Sealed>,
    pub message: Message,
    /// The sender's station id and GeoNetworking timestamp.
    pub source: (u32, u32),
}

impl Received {
    /// The station ids the message says it is from (GeoNetworking's and
    /// the message's own, which a ticket must both match) and its
    /// intersections.
    #[must_use]
    pub fn speaks_as(&self) -> (Vec<u32>, Vec<u16>) {
        let (station, ids) = match &self.message {
            Message::Spatem(m) => (
                m.header.station_id.0,
                m.spat.intersections.0.iter().map(|i| i.id.id.0).collect(),
            ),
            Message::Mapem(m) => (
                m.header.station_id.0,
                m.map
                    .intersections
                    .as_ref()
                    .map(|l| l.0.iter().map(|i| i.id.id.0).collect())
                    .unwrap_or_default(),
            ),
        };
        (vec![self.source.0, station], ids)
    }
}

fn asn(what: &'static str) -> impl Fn(String) -> V2xError {
    move |why| V2xError::Asn { what, why }
}

/// A datagram's GeoNetworking packet (as an unsecured one) and, if it was
/// secured, what its security says, without decoding the message: what a
/// receiver checks first. Refused with a reason as [`open`].
pub fn split(
    datagram: &[u8],
) -> Result<(std::borrow::Cow<'_, [u8]>, Option<crate::security::Sealed>), V2xError> {
    if datagram.len() > MAX_DATAGRAM {
        return Err(V2xError::TooLarge(format!(
            "{} bytes (at most {MAX_DATAGRAM})",
            datagram.len()
        )));
    }
    if crate::security::unseal::is_secured(datagram) {
        let sealed = crate::security::unseal::unseal(datagram)?;
        check_gn(&sealed.packet)?;
        return Ok((sealed.packet.clone().into(), Some(sealed)));
    }
    check_gn(datagram)?;
    let d = c_its_parser::gn::Packet::decode(datagram)
        .map_err(|e| V2xError::Truncated(format!("GeoNetworking packet: {e:?}")))?;
    let (packet, rest) = datagram.split_at(d.bytes_consumed.min(datagram.len()));
    if !rest.is_empty() {
        return Err(V2xError::Unsupported(format!(
            "{} bytes after the GeoNetworking packet",
            rest.len()
        )));
    }
    Ok((packet.into(), None))
}

/// The message of an unsecured GeoNetworking packet (a datagram's, or the
/// one a secured packet carries), and its sender's station id and
/// timestamp.
pub fn read(packet: &[u8]) -> Result<(Message, (u32, u32)), V2xError> {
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
    Ok((message, source))
}

/// Take a datagram apart. Refused with a reason: too large, truncated, a
/// GeoNetworking version or header type other than a version 1 single-hop
/// broadcast with BTP-B (secured or not), security that is not IEEE
/// 1609.2 signed data, a message that is neither SPATEM nor MAPEM or not
/// on its port, bytes after the packet. Nothing here is believed: a
/// receiver judges the security with [`crate::security::Trust`].
pub fn open(datagram: &[u8]) -> Result<Received, V2xError> {
    let (packet, security) = split(datagram)?;
    let (message, source) = read(&packet)?;
    Ok(Received {
        packet: packet.into_owned(),
        security,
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
            "basic header's next header {} (this reads 1, the common header, or 2, a secured packet)",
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
