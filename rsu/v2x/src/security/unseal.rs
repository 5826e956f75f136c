//! A secured GeoNetworking packet taken apart: what it says of itself (its
//! PSID, its generation time, its signer) and the packet it carries.
//! Nothing here is believed yet: that is [`super::trust`]'s work.

use p256::ecdsa::Signature;
use rasn_its::ieee1609dot2 as d2;
use rasn_its::ieee1609dot2::base_types as bt;

use super::seal::{NEXT_COMMON, NEXT_SECURED};
use crate::V2xError;

/// Who a signed packet says signed it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SignerId {
    /// A certificate's `HashedId8`.
    Digest([u8; 8]),
    /// A whole certificate (the first of the sequence), its COER and its
    /// `HashedId8`.
    Certificate {
        cert: Box<d2::Certificate>,
        coer: Vec<u8>,
        id: [u8; 8],
    },
    /// "self": no certificate at all (never trusted for a broadcast).
    SelfSigned,
}

impl SignerId {
    /// The signer's digest, whichever way it is named.
    #[must_use]
    pub fn id(&self) -> Option<[u8; 8]> {
        match self {
            Self::Digest(id) | Self::Certificate { id, .. } => Some(*id),
            Self::SelfSigned => None,
        }
    }
}

/// A secured packet's claims, and the bytes its signature is over.
#[derive(Debug, Clone, PartialEq)]
pub struct Sealed {
    pub psid: Option<u64>,
    /// `Time64` (TAI µs since 2004).
    pub generation_us: Option<u64>,
    pub signer: SignerId,
    /// The GeoNetworking packet it carries, as an unsecured one: the basic
    /// header (saying "common header" next) and the signed payload.
    pub packet: Vec<u8>,
    /// Whether it says SHA-256 (the only hash of this profile).
    pub sha256: bool,
    pub(super) tbs_coer: Vec<u8>,
    /// `None` when it is not an ECDSA NIST P-256 signature.
    pub(super) signature: Option<Signature>,
}

impl Sealed {
    /// Its generation time, Unix seconds.
    #[must_use]
    pub fn generation_s(&self) -> Option<f64> {
        self.generation_us.map(super::unix_s_of_time64)
    }

    /// One line for people: PSID, generation time and signer.
    #[must_use]
    pub fn summary(&self) -> String {
        let psid = self.psid.map_or_else(
            || "no PSID".to_owned(),
            |p| format!("PSID {p} ({})", super::psid_name(p)),
        );
        let time = self.generation_s().map_or_else(
            || "no generation time".to_owned(),
            |t| {
                format!(
                    "generated {} ({:.3} s)",
                    crate::time::utc(t),
                    t.rem_euclid(60.0)
                )
            },
        );
        let signer = match &self.signer {
            SignerId::Digest(id) => format!("signer digest {}", super::hex(id)),
            SignerId::Certificate { id, .. } => format!("signer certificate {}", super::hex(id)),
            SignerId::SelfSigned => "signer self".to_owned(),
        };
        format!("IEEE 1609.2 signed data, {psid}, {time}, {signer}")
    }
}

fn malformed(why: impl Into<String>) -> V2xError {
    V2xError::Content(format!("IEEE 1609.2: {}", why.into()))
}

/// Whether a datagram is a secured GeoNetworking packet (its basic
/// header's next header says so).
#[must_use]
pub fn is_secured(datagram: &[u8]) -> bool {
    datagram.first().is_some_and(|b| b & 0x0f == NEXT_SECURED)
}

/// The signer a signed data names.
fn signer_of(s: &d2::SignerIdentifier) -> Result<SignerId, V2xError> {
    Ok(match s {
        d2::SignerIdentifier::Digest(id) => SignerId::Digest(***id),
        d2::SignerIdentifier::Certificate(certs) => {
            let cert = certs
                .0
                .first()
                .ok_or_else(|| malformed("a signer of no certificate"))?
                .clone();
            let coer = super::cert::encode(&cert)?;
            SignerId::Certificate {
                id: super::hashed_id8(&coer),
                cert: Box::new(cert),
                coer,
            }
        }
        d2::SignerIdentifier::SelfSigned(()) => SignerId::SelfSigned,
        _ => return Err(malformed("a signer of a kind this reads not")),
    })
}

/// A secured datagram taken apart. Refused with a reason: not a secured
/// GeoNetworking packet, not COER of an `Ieee1609Dot2Data` (version 3)
/// with signed data whose payload is unsecured data, bytes after it.
pub fn unseal(datagram: &[u8]) -> Result<Sealed, V2xError> {
    if datagram.len() < 4 || !is_secured(datagram) || datagram[0] >> 4 != 1 {
        return Err(V2xError::Unsupported(
            "not a secured GeoNetworking version 1 packet".into(),
        ));
    }
    let (data, rest): (d2::Ieee1609Dot2Data, _) = rasn::coer::decode_with_remainder(&datagram[4..])
        .map_err(|e| V2xError::Asn {
            what: "IEEE 1609.2 data",
            why: e.to_string(),
        })?;
    if !rest.is_empty() {
        return Err(malformed(format!(
            "{} bytes after the signed data",
            rest.len()
        )));
    }
    if data.protocol_version != d2::Ieee1609Dot2Data::VERSION {
        return Err(malformed(format!(
            "protocol version {}",
            data.protocol_version
        )));
    }
    let d2::Ieee1609Dot2Content::SignedData(signed) = data.content else {
        return Err(malformed("content that is not signed data"));
    };
    let payload = match signed.tbs_data.payload.data.as_ref().map(|d| &d.content) {
        Some(d2::Ieee1609Dot2Content::UnsecuredData(bt::Opaque(p))) => p.clone(),
        _ => return Err(malformed("a payload that is not unsecured data")),
    };
    let mut packet = datagram[..4].to_vec();
    packet[0] = (packet[0] & 0xf0) | NEXT_COMMON;
    packet.extend_from_slice(&payload);
    let h = &signed.tbs_data.header_info;
    Ok(Sealed {
        psid: u64::try_from(&h.psid.0).ok(),
        generation_us: h.generation_time.as_ref().map(|t| t.0),
        signer: signer_of(&signed.signer)?,
        packet,
        sha256: signed.hash_id == bt::HashAlgorithm::Sha256,
        tbs_coer: rasn::coer::encode(&signed.tbs_data).map_err(|e| V2xError::Asn {
            what: "IEEE 1609.2 tbsData",
            why: e.to_string(),
        })?,
        signature: super::p256_signature(&signed.signature),
    })
}
