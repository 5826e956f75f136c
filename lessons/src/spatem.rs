//! The lesson on reading a SPATEM: the message's types (`c-its-parser`'s,
//! as the standard's ASN.1 names them) and a capture of the lot's
//! broadcast, made by the RSU's own code, with the light it showed.

pub use c_its_parser::standards::dsrc_2_2_1::etsi_its_dsrc::{
    MovementEvent, MovementPhaseState, MovementState, TimeChangeDetails,
};
pub use c_its_parser::standards::spatem_2_2_1::spatem_pdu_descriptions::SPATEM;
pub use rasn::types::FixedOctetString;
pub use rasn_its::ieee1609dot2::base_types::{HashedId8, Opaque, Psid, Time64};
pub use rasn_its::ieee1609dot2::{
    Certificate, HeaderInfo, Ieee1609Dot2Content, Ieee1609Dot2Data, SequenceOfCertificate,
    SignedData, SignerIdentifier, ToBeSignedData,
};

use std::time::Duration;

/// One SPATEM of the capture, with what the light was when it was made.
#[derive(Debug, Clone)]
pub struct Frame {
    pub msg: SPATEM,
    /// Per approach: green or not, and the time left, s.
    pub light: Vec<(String, bool, f64)>,
}

/// 2026-12-18 14:59:52.35 UTC: the capture starts 7.65 s before the top of
/// the hour, so it crosses it (time marks wrap there).
pub const START_S: f64 = 1_797_605_992.35;

/// The capture: a pcap file of the lot's broadcast (the four-way light,
/// 25 s green, 5 s clearance), one SPATEM every 1.3 s for a minute and a
/// MAPEM, as `station v2x capture` writes them.
#[must_use]
pub fn capture_file() -> Vec<u8> {
    let (course, layout, station) = lot();
    let route = waypoints::Route::new(&course).ok();
    let mut light = controller(&layout);
    let mut file = v2x::pcap::file_header().to_vec();
    for k in 0..46 {
        let t = f64::from(k) * 1.3;
        let spat = light.snapshot(Duration::from_secs_f64(t));
        let Ok(m) = v2x::spatem::from_snapshot(&spat.v2x(), START_S + t, &layout) else {
            continue;
        };
        if let Ok(p) = v2x::wire::packet(&v2x::Message::Spatem(Box::new(m)), &station, START_S + t)
        {
            file.extend(v2x::pcap::record(START_S + t, station.mac(), &p));
        }
        if k == 3 {
            let maps = route
                .as_ref()
                .and_then(|r| v2x::mapem::from_course(&course, r, &layout, 1).ok());
            for m in maps.unwrap_or_default() {
                if let Ok(p) =
                    v2x::wire::packet(&v2x::Message::Mapem(Box::new(m)), &station, START_S + t)
                {
                    file.extend(v2x::pcap::record(START_S + t, station.mac(), &p));
                }
            }
        }
    }
    file
}

fn lot() -> (waypoints::Course, v2x::spatem::Layout, v2x::Station) {
    let course = waypoints::builtin::campus_lot();
    let layout = v2x::spatem::Layout::of(&course, 1);
    let station = v2x::Station {
        station_id: 1,
        position: course.origin_deg,
    };
    (course, layout, station)
}

fn controller(layout: &v2x::spatem::Layout) -> rsu::Controller {
    let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
    let plan = rsu::SignalPlan::fixed(&names, rsu::Mode::FourWay, 25.0, 5.0)
        .unwrap_or_else(|e| unreachable!("the lesson's plan: {e}"));
    rsu::Controller::new(plan, Duration::ZERO)
}

/// The capture's SPATEMs, decoded (MAPEMs skipped), each with the light
/// the RSU showed when it made it.
#[must_use]
pub fn spatems() -> Vec<Frame> {
    let (_, layout, _) = lot();
    let mut light = controller(&layout);
    let file = capture_file();
    let Ok(frames) = v2x::pcap::frames(&file) else {
        return Vec::new();
    };
    frames
        .iter()
        .filter_map(|f| match v2x::wire::open(f.payload).ok()?.message {
            v2x::Message::Spatem(m) => {
                // The capture keeps microseconds (cut down): not before the start.
                let spat = light.snapshot(Duration::from_secs_f64((f.t_s - START_S).max(0.0)));
                let light = spat
                    .groups
                    .iter()
                    .map(|g| {
                        let left = g.time_left.map_or(f64::NAN, |d| d.as_secs_f64());
                        (g.name.clone(), g.state.is_green(), left)
                    })
                    .collect();
                Some(Frame { msg: *m, light })
            }
            v2x::Message::Mapem(_) => None,
        })
        .collect()
}

/// A SPATEM's UPER bytes (as the judge sends one to a lesson).
#[must_use]
pub fn encode(msg: &SPATEM) -> Option<Vec<u8>> {
    c_its_parser::en::encode_to_uper(msg).ok()
}

/// The SPATEM of these UPER bytes, if they are one.
#[must_use]
pub fn decode(bytes: &[u8]) -> Option<SPATEM> {
    c_its_parser::de::decode_from_uper(bytes).ok()
}

/// The IEEE 1609.2 data of a secured GeoNetworking packet (what follows
/// its 4-byte basic header), decoded (COER); `None` for anything else.
#[must_use]
pub fn secured(datagram: &[u8]) -> Option<Ieee1609Dot2Data> {
    if !v2x::security::unseal::is_secured(datagram) || datagram.len() < 4 {
        return None;
    }
    rasn::coer::decode(&datagram[4..]).ok()
}

/// `data` as the datagram of a secured packet with `datagram`'s basic
/// header (for the judge's cases).
#[must_use]
pub fn with_security(datagram: &[u8], data: &Ieee1609Dot2Data) -> Option<Vec<u8>> {
    let mut out = datagram.get(..4)?.to_vec();
    out.extend(rasn::coer::encode(data).ok()?);
    Some(out)
}

/// A certificate's digest (`HashedId8`): the last 8 bytes of the SHA-256
/// of its COER, as a signer's `digest` names it.
#[must_use]
pub fn digest(cert: &Certificate) -> Option<[u8; 8]> {
    v2x::security::cert::encode(cert)
        .ok()
        .map(|c| v2x::security::hashed_id8(&c))
}

/// The capture's SPATEMs secured as the RSU sends them (the examples'
/// lot: [`v2x::security::cert::example_lot`]): the whole ticket in the
/// first, its digest in the others; each generated at its own instant.
#[must_use]
pub fn secured_spatems() -> Vec<Vec<u8>> {
    let (_, ticket) = v2x::security::cert::example_lot();
    let (_, layout, station) = lot();
    let mut light = controller(&layout);
    (0..46)
        .filter_map(|k| {
            let t = f64::from(k) * 1.3;
            let spat = light.snapshot(Duration::from_secs_f64(t));
            let m = v2x::spatem::from_snapshot(&spat.v2x(), START_S + t, &layout).ok()?;
            let naming = if k == 0 {
                v2x::security::seal::Naming::Certificate
            } else {
                v2x::security::seal::Naming::Digest
            };
            let g = v2x::security::time64(START_S + t);
            let msg = v2x::Message::Spatem(Box::new(m));
            v2x::wire::secured(&msg, &station, START_S + t, g, &ticket, naming).ok()
        })
        .collect()
}

/// The digest of the examples' lot's ticket (the one the RSU signs with).
#[must_use]
pub fn ticket_digest() -> [u8; 8] {
    v2x::security::cert::example_lot().1.facts().id
}
