//! Any bytes as a secured broadcast datagram, through a car's whole trust
//! (the fuzz lot's root): refused with a counted reason or accepted, never
//! a panic; and what is accepted was signed by the fuzz lot's ticket, so
//! the fuzzer finds a forgery only by breaking ECDSA. Seeds:
//! `cargo run -p v2x --example fuzz_seeds -- DIR`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use v2x::security::{Refusal, Trust, Window, PSID_SPATEM};

fuzz_target!(|data: &[u8]| {
    let (root, ticket) = v2x::security::cert::fuzz_lot();
    let window = Window {
        max_age_s: 1e9,
        max_ahead_s: 1e9,
    };
    let mut trust = Trust::new(root.coer(), &[PSID_SPATEM], window).expect("the fuzz root");
    let now = 1_797_604_927.0;
    let verdict = match v2x::wire::split(data) {
        Ok((_, Some(sealed))) => trust.admit(&sealed, now, |p| {
            let r = v2x::wire::open(p)?;
            let (stations, ids) = r.speaks_as();
            Ok(((), stations, ids))
        }),
        Ok((_, None)) => Err(trust.refuse_unsecured()),
        Err(_) => return,
    };
    let c = trust.counts();
    assert_eq!(c.accepted + c.passed_over + c.refused_total(), 1);
    if let Ok(Some(a)) = verdict {
        assert_eq!(a.ticket.id, ticket.facts().id);
    }
    let _: Option<Refusal> = verdict.err();
});
