//! A GeoNetworking packet made a secured one (EN 302 636-4-1 §9.6): the
//! basic header's next header says "secured", and what followed it (the
//! common header, the single-hop broadcast header, BTP and the message)
//! becomes the unsecured data inside an IEEE 1609.2 signed data, with the
//! PSID and the generation time in its header info, signed by the RSU's
//! ticket: its digest, or the whole certificate.

use rasn::types::FixedOctetString;
use rasn_its::ieee1609dot2 as d2;
use rasn_its::ieee1609dot2::base_types as bt;

use super::Credential;
use crate::V2xError;

/// The basic header's "next header" for a secured packet.
pub const NEXT_SECURED: u8 = 2;
/// The basic header's "next header" for the common header (unsecured).
pub const NEXT_COMMON: u8 = 1;

/// How the signer is named in a signed packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// Its `HashedId8` only (8 bytes): a receiver that has its certificate.
    Digest,
    /// The whole certificate, for a receiver that has not seen it yet.
    Certificate,
}

fn asn(e: impl std::fmt::Display) -> V2xError {
    V2xError::Asn {
        what: "IEEE 1609.2 signed data",
        why: e.to_string(),
    }
}

/// The signed data's `tbsData`: the payload as unsecured data, and the
/// header info (PSID, generation time).
fn to_be_signed(
    payload: &[u8],
    psid: u64,
    generation_us: u64,
) -> Result<d2::ToBeSignedData, V2xError> {
    let inner = d2::Ieee1609Dot2Data::builder()
        .content(d2::Ieee1609Dot2Content::UnsecuredData(bt::Opaque(
            payload.to_vec().into(),
        )))
        .build();
    let payload = d2::SignedDataPayload::builder()
        .data(inner)
        .build()
        .map_err(asn)?;
    let header_info = d2::HeaderInfo::builder()
        .psid(bt::Psid(psid.into()))
        .generation_time(bt::Time64(generation_us))
        .build();
    Ok(d2::ToBeSignedData {
        payload,
        header_info,
    })
}

/// `packet` (an unsecured GeoNetworking packet, as [`crate::wire::packet`]
/// makes it) secured under `psid`, generated at `generation_us` (`Time64`),
/// signed by `ticket`, named as `naming` says. Refused if the packet is no
/// GeoNetworking packet or the result is more than a datagram holds.
pub fn seal(
    packet: &[u8],
    psid: u64,
    generation_us: u64,
    ticket: &Credential,
    naming: Naming,
) -> Result<Vec<u8>, V2xError> {
    if packet.len() < 4 || packet[0] & 0x0f != NEXT_COMMON {
        return Err(V2xError::Unsupported(
            "sealing what is not an unsecured GeoNetworking packet".into(),
        ));
    }
    let tbs = to_be_signed(&packet[4..], psid, generation_us)?;
    let tbs_coer = rasn::coer::encode(&tbs).map_err(asn)?;
    let signature = ticket.key().sign(&tbs_coer, ticket.coer())?;
    let signer = match naming {
        Naming::Digest => {
            d2::SignerIdentifier::Digest(bt::HashedId8(FixedOctetString::new(ticket.facts().id)))
        }
        Naming::Certificate => {
            d2::SignerIdentifier::Certificate(d2::SequenceOfCertificate(vec![ticket
                .certificate()
                .clone()]))
        }
    };
    let signed = d2::SignedData::builder()
        .hash_id(bt::HashAlgorithm::Sha256)
        .tbs_data(tbs)
        .signer(signer)
        .signature(signature)
        .build();
    let data = d2::Ieee1609Dot2Data::builder()
        .content(d2::Ieee1609Dot2Content::SignedData(Box::new(signed)))
        .build();
    let mut out = packet[..4].to_vec();
    out[0] = (out[0] & 0xf0) | NEXT_SECURED;
    out.extend(rasn::coer::encode(&data).map_err(asn)?);
    if out.len() > crate::MAX_DATAGRAM {
        return Err(V2xError::TooLarge(format!(
            "a secured packet of {} bytes (a datagram holds {})",
            out.len(),
            crate::MAX_DATAGRAM
        )));
    }
    Ok(out)
}
