//! Any bytes as a secured broadcast datagram, through a car's whole trust
//! (the example lot's root): refused with a counted reason or accepted, never
//! a panic; and what is accepted was signed by the example lot's ticket, so
//! the fuzzer finds a forgery only by breaking ECDSA. Seeds:
//! `cargo run -p v2x --example fuzz_seeds -- DIR`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use v2x::security::{Trust, Freshness, PSID_SPATEM};

/// The example lot, made once (its root's COER and its ticket's digest).
fn lot() -> &'static (Vec<u8>, [u8; 8]) {
    static LOT: std::sync::OnceLock<(Vec<u8>, [u8; 8])> = std::sync::OnceLock::new();
    LOT.get_or_init(|| {
        let (root, ticket) = v2x::security::cert::example_lot();
        (root.coer().to_vec(), ticket.facts().id)
    })
}

fuzz_target!(|data: &[u8]| {
    let (root, ticket) = lot();
    let window = Freshness {
        max_age_s: 1e9,
        max_ahead_s: 1e9,
    };
    let mut trust = Trust::new(root, &[PSID_SPATEM], window).expect("the fuzz root");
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
    if let Ok(Some(a)) = &verdict {
        assert_eq!(a.ticket.id, *ticket);
    }
});
