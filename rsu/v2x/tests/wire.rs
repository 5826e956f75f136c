//! Round trips through `c-its-parser` for every message the RSU sends, the
//! security's verification (IEEE 1609.2), and bad datagrams refused
//! with a reason.

mod common;

use c_its_parser::{Headers, ItsMessage};
use common::{Lot, AT};
use rsu::Mode;
use v2x::security::seal::Naming;
use v2x::security::{Freshness, Refusal, Trust, PSID_SPATEM};
use v2x::wire::open;

#[test]
fn every_message_we_send_round_trips_through_the_parser() {
    let mut lot = Lot::new(Mode::FourWay, 25.0, 5.0);
    let mut msgs: Vec<_> = [0.0, 3.0, 27.5, 31.0]
        .iter()
        .map(|t| lot.spatem(*t))
        .collect();
    msgs.extend(lot.mapems());
    for (m, bytes) in msgs {
        let r = open(&bytes).expect("open");
        assert_eq!(r.message, m, "{}", m.kind());
        assert_eq!(r.security, None);
        assert_eq!(r.source.0, 1);
        let uper = m.uper().expect("uper");
        let again = c_its_parser::de::decode(&uper, Headers::None).expect("decode");
        let same = match (again, &m) {
            (ItsMessage::Spatem { etsi, .. }, v2x::Message::Spatem(ours)) => etsi == *ours,
            (ItsMessage::Mapem { etsi, .. }, v2x::Message::Mapem(ours)) => etsi == *ours,
            _ => false,
        };
        assert!(same, "{} alone", m.kind());
    }
}

const WINDOW: Freshness = Freshness {
    max_age_s: 2.0,
    max_ahead_s: 0.25,
};

/// The verdict of `trust` on `datagram` at `now_s`: the SPATEM's station
/// id, or why not.
fn verdict(trust: &mut Trust, datagram: &[u8], now_s: f64) -> Result<Option<u32>, Refusal> {
    let (_, sealed) = v2x::wire::split(datagram).expect("splits");
    let Some(sealed) = sealed else {
        return Err(trust.refuse_unsecured());
    };
    trust
        .admit(&sealed, now_s, |p| {
            let r = v2x::wire::open(p)?;
            let (stations, ids) = r.speaks_as();
            Ok((r.source.0, stations, ids))
        })
        .map(|a| a.map(|a| a.message))
}

fn trust_in(lot: &Lot) -> Trust {
    Trust::new(lot.root.coer(), &[PSID_SPATEM], WINDOW).expect("a root")
}

#[test]
fn a_secured_packet_carries_the_packet_and_is_trusted_once() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let mut trust = trust_in(&lot);
    let (m, p) = lot.spatem(0.0);
    let first = lot.seal(&p, "SPATEM", AT, Naming::Certificate);
    let r = open(&first).expect("open");
    assert_eq!(r.packet, p);
    assert_eq!(r.message, m);
    let sec = r.security.as_ref().expect("secured");
    assert_eq!(sec.psid, Some(PSID_SPATEM));
    assert_eq!(sec.signer.id(), Some(lot.ticket.facts().id));
    assert_eq!(verdict(&mut trust, &first, AT + 0.05), Ok(Some(1)));
    // The same packet again is a replay; the next one, named by its
    // digest only, is known now.
    assert_eq!(
        verdict(&mut trust, &first, AT + 0.06),
        Err(Refusal::Replayed)
    );
    let (_, p) = lot.spatem(0.1);
    let next = lot.seal(&p, "SPATEM", AT + 0.1, Naming::Digest);
    assert!(next.len() < first.len());
    assert_eq!(verdict(&mut trust, &next, AT + 0.12), Ok(Some(1)));
    assert_eq!(trust.counts().accepted, 2);
    assert_eq!(trust.counts().refused(Refusal::Replayed), 1);
}

#[test]
fn what_a_car_must_not_believe_is_refused_and_counted() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let (_, p) = lot.spatem(0.0);
    let now = AT + 0.05;
    // Never seen the ticket: its digest alone says nothing.
    let mut trust = trust_in(&lot);
    let by_digest = lot.seal(&p, "SPATEM", AT, Naming::Digest);
    assert_eq!(
        verdict(&mut trust, &by_digest, now),
        Err(Refusal::UnknownSigner)
    );
    // A rogue RSU with its own root and a ticket of its own.
    let rogue_root = common::root("lot-root.test", 9);
    let mut rogue = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    rogue.ticket = common::ticket(&rogue_root, 10, &[137, 138], AT - 60.0, 24);
    let forged = rogue.seal(&p, "SPATEM", AT, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &forged, now), Err(Refusal::Untrusted));
    // A ticket of the lot's root without PSID 137.
    let mut maps_only = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    maps_only.ticket = common::ticket(&lot.root, 11, &[138], AT - 60.0, 24);
    let d = maps_only.seal(&p, "SPATEM", AT, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, now), Err(Refusal::NotPermitted));
    // An expired ticket: valid for an hour, a day ago.
    let mut old = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    old.ticket = common::ticket(&lot.root, 12, &[137], AT - 86_000.0, 1);
    let d = old.seal(&p, "SPATEM", AT, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, now), Err(Refusal::Expired));
    // Generated in the future, or long ago.
    let mut lot2 = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let d = lot2.seal(&p, "SPATEM", AT + 5.0, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, now), Err(Refusal::Future));
    let mut lot3 = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let d = lot3.seal(&p, "SPATEM", AT - 5.0, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, now), Err(Refusal::Stale));
    // A bit of the SPATEM flipped under the signature.
    let mut flipped = lot.seal(&p, "SPATEM", AT, Naming::Certificate);
    let start = flipped
        .windows(p.len() - 4)
        .position(|w| w == &p[4..])
        .expect("the packet inside");
    flipped[start + p.len() - 5] ^= 0x04;
    assert_eq!(verdict(&mut trust, &flipped, now), Err(Refusal::Forged));
    // Unsecured: an all-green light from anyone.
    assert_eq!(verdict(&mut trust, &p, now), Err(Refusal::Unsecured));
    // The genuine packet still goes through after all that.
    let good = lot.seal(&p, "SPATEM", AT + 0.01, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &good, now), Ok(Some(1)));
    let c = trust.counts();
    assert_eq!((c.accepted, c.refused_total()), (1, 8), "{c}");
}

#[test]
fn a_ticket_speaks_for_its_own_station_only() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let mut trust = trust_in(&lot);
    // The lot's ticket is station 1's; a SPATEM sent as station 2.
    lot.station.station_id = 2;
    let (_, p) = lot.spatem(0.0);
    let d = lot.seal(&p, "SPATEM", AT, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, AT), Err(Refusal::Mismatch));
}

#[test]
fn the_replay_state_survives_a_restart() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let (_, p) = lot.spatem(0.0);
    let d = lot.seal(&p, "SPATEM", AT, Naming::Certificate);
    let mut before = trust_in(&lot);
    assert_eq!(verdict(&mut before, &d, AT), Ok(Some(1)));
    let mut after = trust_in(&lot);
    after.restore(&before.replay_state());
    assert_eq!(verdict(&mut after, &d, AT + 0.1), Err(Refusal::Replayed));
}

#[test]
fn a_mapem_is_passed_over_by_a_car_before_any_signature_work() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let mut trust = trust_in(&lot);
    let (_, p) = lot.mapems().remove(0);
    let d = lot.seal(&p, "MAPEM", AT, Naming::Certificate);
    assert_eq!(verdict(&mut trust, &d, AT), Ok(None));
    assert_eq!(trust.counts().passed_over, 1);
}

/// A secured packet whose signer claims 2^62 certificates is refused with
/// a reason: the COER decoder once reserved room for them all, and the
/// allocator ended the process (found by the `v2x_datagram` fuzz target;
/// fixed in the vendored rasn, rsu/v2x/vendor/rasn/PATCHED.md).
#[test]
fn a_crafted_count_of_certificates_is_refused_not_an_abort() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let (_, p) = lot.spatem(0.0);
    let d = lot.seal(&p, "SPATEM", AT, Naming::Certificate);
    // The signer: the `certificate` choice (0x81), a quantity of one
    // (length 1, value 1), then a certificate (signature present, v3).
    let at = d
        .windows(5)
        .position(|w| w == [0x81, 0x01, 0x01, 0x80, 0x03])
        .expect("the signer's certificate");
    let mut crafted = d[..=at].to_vec();
    crafted.extend([0x08, 0x40, 0, 0, 0, 0, 0, 0, 0]);
    crafted.extend(&d[at + 3..]);
    let why = open(&crafted).expect_err("refused").to_string();
    assert!(why.contains("IEEE 1609.2"), "{why}");
}

/// The `geonetworking` crate (c-its-parser's decoder, written by others)
/// reads our secured packets as secured packets that carry the message.
#[test]
fn the_geonetworking_crate_decodes_the_secured_packets() {
    use c_its_parser::gn::Decode as _;
    let mut lot = Lot::new(Mode::FourWay, 25.0, 5.0);
    let (m, p) = lot.spatem(3.0);
    for naming in [Naming::Certificate, Naming::Digest] {
        let d = lot.seal(&p, "SPATEM", AT + 3.0, naming);
        let g = c_its_parser::gn::Packet::decode(&d[..]).expect("decodes");
        assert_eq!(g.bytes_consumed, d.len());
        assert!(matches!(
            g.decoded,
            c_its_parser::gn::Packet::Secured { .. }
        ));
        let its = c_its_parser::de::decode(&d, Headers::GnBtp).expect("the message");
        let ItsMessage::Spatem { etsi, .. } = its else {
            panic!("not a SPATEM");
        };
        assert_eq!(v2x::Message::Spatem(etsi), m);
    }
}

/// Every secured packet round-trips through `rasn-its`: decoded and
/// encoded again, byte for byte.
#[test]
fn secured_packets_round_trip_through_rasn_its() {
    let mut lot = Lot::new(Mode::FourWay, 25.0, 5.0);
    let mut all = vec![];
    for t in [0.0, 3.0, 27.5] {
        let (_, p) = lot.spatem(t);
        all.push(lot.seal(&p, "SPATEM", AT + t, Naming::Digest));
    }
    for (_, p) in lot.mapems() {
        all.push(lot.seal(&p, "MAPEM", AT + 28.0, Naming::Certificate));
    }
    for d in all {
        let data: rasn_its::ieee1609dot2::Ieee1609Dot2Data =
            rasn::coer::decode(&d[4..]).expect("COER");
        assert_eq!(rasn::coer::encode(&data).expect("encodes"), &d[4..]);
    }
}

#[test]
fn bad_datagrams_are_refused_with_a_reason() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let (_, p) = lot.spatem(1.0);
    let why = |b: &[u8]| open(b).expect_err("refused").to_string();
    assert!(why(&p[..10]).contains("truncated: 10 bytes"));
    assert!(why(&p[..p.len() - 3]).contains("the common header says"));
    let mut v2 = p.clone();
    v2[0] = (v2[0] & 0x0f) | 0x20;
    assert!(why(&v2).contains("GeoNetworking version 2"));
    let mut secured = p.clone();
    secured[0] = (secured[0] & 0xf0) | 2;
    assert!(why(&secured).contains("IEEE 1609.2"), "{}", why(&secured));
    let mut tail = p.clone();
    tail.extend_from_slice(b"junk");
    assert!(why(&tail).contains("4 bytes after the GeoNetworking packet"));
    assert!(why(&[0x11; 2000]).contains("too large"));
    let mut port = p.clone();
    port[40..42].copy_from_slice(&2003u16.to_be_bytes());
    assert!(why(&port).contains("on BTP port 2003"), "{}", why(&port));
    // A negative source speed: the GeoNetworking decoder would panic on it
    // (found by the fuzz target).
    let mut backwards = p.clone();
    backwards[32] = 0x7f;
    assert!(
        why(&backwards).contains("moving backwards"),
        "{}",
        why(&backwards)
    );
    let mut junk = p.clone();
    for b in &mut junk[44..] {
        *b = 0xff;
    }
    assert!(why(&junk).contains("not a valid"), "{}", why(&junk));
}
