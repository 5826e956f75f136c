//! Round trips through `c-its-parser` for every message the RSU sends, the
//! envelope's verification, and bad datagrams refused with a reason.

mod common;

use c_its_parser::{Headers, ItsMessage};
use common::{Lot, AT};
use rsu::auth::{Claim, Rejection, Verifier};
use rsu::Mode;
use v2x::wire::{open, signed_bytes, Envelope, ENVELOPE_LEN};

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
        assert_eq!(r.envelope, None);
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

fn check(v: &mut Verifier, packet: &[u8], env: &Envelope) -> Result<(), Rejection> {
    let id = env.key_id_hex();
    v.check(
        &Claim {
            key_id: &id,
            seq: env.seq,
            stamp_s: env.stamp_s(),
            signature: &env.signature,
        },
        &signed_bytes(packet, env),
        AT + 0.05,
    )
}

#[test]
fn a_sealed_packet_verifies_and_a_changed_or_replayed_one_does_not() {
    let mut lot = Lot::new(Mode::Crosswalk, 25.0, 25.0);
    let mut v = Verifier::new(lot.key.verifying_key());
    let (_, p) = lot.spatem(0.0);
    let sealed = lot.seal(p.clone(), AT);
    assert_eq!(sealed.len(), p.len() + ENVELOPE_LEN);
    let r = open(&sealed).expect("open");
    assert_eq!(r.packet, &p[..]);
    let env = r.envelope.expect("an envelope");
    assert_eq!(env.key_id_hex(), lot.signer.key_id());
    assert_eq!(check(&mut v, r.packet, &env), Ok(()));
    assert_eq!(check(&mut v, r.packet, &env), Err(Rejection::Replayed));
    let mut forged = p.clone();
    let last = forged.len() - 1;
    forged[last] ^= 1;
    let mut later = env;
    later.seq += 1;
    assert_eq!(check(&mut v, &forged, &later), Err(Rejection::Forged));
    assert_eq!(v.counts().accepted, 1);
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
    assert!(why(&secured).contains("secured or unknown"));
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
