//! Any bytes as a received SPaT's claims and body, checked by a car that
//! holds the RSU's key: refused or accepted, never a panic; and a body or
//! claim that differs from what the RSU signed is never accepted. Then the
//! same bytes as light timings: the car's reading of a lost light
//! (fresh, predicted with a margin, fallback) never panics and never
//! predicts a green that the last message did not contain.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rsu::auth::{Claim, Signer, Verifier};
use rsu::LightState;
use vehicle::signal::{LightInput, LightMode, Signal};

fn f64_at(d: &[u8], i: usize) -> f64 {
    let mut b = [0u8; 8];
    for (k, x) in b.iter_mut().enumerate() {
        *x = d.get(i + k).copied().unwrap_or(0);
    }
    f64::from_le_bytes(b)
}

fuzz_target!(|data: &[u8]| {
    let key = ed25519_dalek_key();
    let signer = Signer::new(key.clone(), 1);
    let mut v = Verifier::new(key.verifying_key());
    let split = data.first().map_or(0, |b| usize::from(*b)).min(data.len());
    let (head, body) = data.split_at(split);
    let signed: &[u8] = b"the RSU's message";
    let sig = signer.sign(signed);
    // Arbitrary claims over an arbitrary body.
    let claim = Claim {
        key_id: std::str::from_utf8(head.get(..16).unwrap_or(head)).unwrap_or(""),
        seq: u64::from_le_bytes(f64_at(head, 1).to_le_bytes()),
        stamp_s: f64_at(head, 9),
        signature: head.get(17..).unwrap_or(&[]),
    };
    let _ = v.check(&claim, body, f64_at(head, 3));
    // The real signature over another body is never accepted.
    if body != signed {
        let claim = Claim {
            key_id: signer.key_id(),
            seq: 2,
            stamp_s: 10.0,
            signature: &sig,
        };
        assert!(v.check(&claim, body, 10.0).is_err());
    }
    // The same bytes as a light and its age.
    let state = match data.get(2).copied().unwrap_or(0) % 4 {
        0 => LightState::Red,
        1 => LightState::Green,
        2 => LightState::Yellow,
        _ => LightState::Dark,
    };
    let opt = |x: f64| (x.is_finite() && x >= 0.0).then_some(x);
    let input = LightInput {
        signal: Signal {
            state,
            time_left_s: opt(f64_at(data, 3)),
            next_duration_s: opt(f64_at(data, 11)),
            cycle_s: opt(f64_at(data, 19)),
        },
        received_at_s: f64_at(data, 27),
        plan_pending: data.get(35).is_some_and(|b| b % 2 == 1),
    };
    let view = input.view(f64_at(data, 36), 0.3);
    if view.mode == LightMode::Predicted {
        let s = view.signal.expect("a predicted light has a signal");
        // A prediction is green only within a green the message itself was in.
        if s.state == LightState::Green {
            assert_eq!(input.signal.state, LightState::Green);
        }
    }
});

fn ed25519_dalek_key() -> ed25519_dalek::SigningKey {
    ed25519_dalek::SigningKey::from_bytes(&[9; 32])
}
