//! Signing and verifying a SPaT (target: signing and verifying at 10 Hz
//! for 1,000 vehicles under 5 % of one core on the RSU). The RSU signs one
//! message per broadcast whoever listens: 10 signatures a second. Each car
//! verifies the 10 it receives. A simulator host running all 1,000 cars'
//! nodes verifies 10,000 a second. A signed SPaT of the lot (two groups)
//! is about 250 bytes.
//!
//! `cargo bench -p rsu --bench auth`

use divan::Bencher;
use rsu::auth::{Claim, Signer, Verifier};

fn main() {
    divan::main();
}

fn body() -> Vec<u8> {
    (0..250u32).map(|i| (i * 31 % 251) as u8).collect()
}

fn key() -> ed25519_dalek::SigningKey {
    ed25519_dalek::SigningKey::from_bytes(&[42; 32])
}

#[divan::bench]
fn sign(b: Bencher) {
    let signer = Signer::new(key(), 1);
    let body = body();
    b.bench(|| signer.sign(divan::black_box(&body)));
}

#[divan::bench]
fn verify(b: Bencher) {
    let signer = Signer::new(key(), 1);
    let body = body();
    let sig = signer.sign(&body);
    let mut seq = 0u64;
    let mut v = Verifier::new(key().verifying_key());
    b.bench_local(|| {
        seq += 1;
        let claim = Claim {
            key_id: signer.key_id(),
            seq,
            stamp_s: 100.0,
            signature: &sig,
        };
        v.check(&claim, divan::black_box(&body), 100.0)
    });
}

/// A forgery with a flipped bit in R: refused when R does not decompress,
/// before the curve arithmetic (a flood of junk costs a car little).
#[divan::bench]
fn refuse_forged(b: Bencher) {
    let signer = Signer::new(key(), 1);
    let body = body();
    let mut sig = signer.sign(&body);
    sig[10] ^= 1;
    let mut v = Verifier::new(key().verifying_key());
    b.bench_local(|| {
        let claim = Claim {
            key_id: signer.key_id(),
            seq: 1,
            stamp_s: 100.0,
            signature: &sig,
        };
        v.check(&claim, divan::black_box(&body), 100.0)
    });
}
