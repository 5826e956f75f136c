//! The broadcast secured as C-ITS stations secure it: IEEE 1609.2 signed
//! data, profiled by ETSI TS 103 097, inside a GeoNetworking secured
//! packet (EN 302 636-4-1 §9.6: the basic header says "secured", and the
//! common header, the single-hop broadcast header, BTP and the message are
//! the signed data's payload).
//!
//! - [`cert`]: the lot's small PKI: a self-signed root, and authorization
//!   tickets it issues to RSUs (P-256 keys, PSIDs, a validity period, and
//!   the station and intersections the RSU speaks as).
//! - [`seal`]: a GeoNetworking packet signed with a ticket.
//! - [`unseal`]: what a secured datagram says of itself, taken apart but
//!   not yet believed.
//! - [`trust`]: what a car believes, checked in the standard's order,
//!   cheap checks first; each refusal counted by kind.
//!
//! Types and COER are `rasn-its`'s; keys, points and signatures' form are
//! `RustCrypto`'s `p256`, and the ECDSA arithmetic (P-256, SHA-256) is
//! `ring`'s, several times faster. Pure logic: keys, certificates and times are
//! parameters; the files are read and written by the nodes.

pub mod cert;
pub mod seal;
pub mod trust;
pub mod unseal;

use std::sync::Arc;

use p256::ecdsa::signature::Signer as _;
use p256::ecdsa::{Signature, SigningKey, VerifyingKey};
use rasn_its::ieee1609dot2::base_types as bt;
use ring::signature::{EcdsaKeyPair, UnparsedPublicKey, ECDSA_P256_SHA256_FIXED};
use sha2::{Digest as _, Sha256};

pub use cert::{Credential, Subject, Ticket};
pub use trust::{Counts, Freshness, Refusal, Trust};
pub use unseal::{Sealed, SignerId};

/// The ITS-AIDs (PSIDs, ETSI TS 102 965) of the two messages.
pub const PSID_SPATEM: u64 = 137;
pub const PSID_MAPEM: u64 = 138;

/// Unix seconds at the ITS epoch, 2004-01-01 00:00:00 UTC.
pub const ITS_EPOCH_UNIX_S: f64 = 1_072_915_200.0;
/// The leap seconds TAI has gained on UTC since 2004 (`Time32` and `Time64`
/// count TAI).
pub const LEAP_SINCE_2004_S: f64 = 5.0;

/// The PSID a message travels under.
#[must_use]
pub fn psid_of(kind: &str) -> Option<u64> {
    match kind {
        "SPATEM" => Some(PSID_SPATEM),
        "MAPEM" => Some(PSID_MAPEM),
        _ => None,
    }
}

/// The message a PSID names, for people.
#[must_use]
pub fn psid_name(psid: u64) -> &'static str {
    match psid {
        PSID_SPATEM => "SPATEM",
        PSID_MAPEM => "MAPEM",
        _ => "another application",
    }
}

/// A 1609.2 `Time64` (TAI microseconds since 2004) from Unix seconds.
#[must_use]
pub fn time64(unix_s: f64) -> u64 {
    ((unix_s - ITS_EPOCH_UNIX_S + LEAP_SINCE_2004_S).max(0.0) * 1e6).round() as u64
}

/// Unix seconds from a `Time64`.
#[must_use]
pub fn unix_s_of_time64(us: u64) -> f64 {
    us as f64 / 1e6 + ITS_EPOCH_UNIX_S - LEAP_SINCE_2004_S
}

/// A 1609.2 `Time32` (TAI seconds since 2004) from Unix seconds.
#[must_use]
pub fn time32(unix_s: f64) -> u32 {
    (unix_s - ITS_EPOCH_UNIX_S + LEAP_SINCE_2004_S)
        .floor()
        .clamp(0.0, f64::from(u32::MAX)) as u32
}

/// Unix seconds from a `Time32`.
#[must_use]
pub fn unix_s_of_time32(s: u32) -> f64 {
    f64::from(s) + ITS_EPOCH_UNIX_S - LEAP_SINCE_2004_S
}

fn sha256(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

/// A `HashedId8`: the low-order 8 bytes of the SHA-256 of `coer`.
#[must_use]
pub fn hashed_id8(coer: &[u8]) -> [u8; 8] {
    let h = sha256(coer);
    let mut id = [0; 8];
    id.copy_from_slice(&h[24..]);
    id
}

/// Lowercase hex, as the tools print digests.
#[must_use]
pub fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// What an ECDSA signature of 1609.2 (§5.3.1.2.2) is made over:
/// `H(data) || H(signer)`, where `signer` is the COER of the signing
/// certificate, or nothing for a self-signed one.
fn signed_input(data: &[u8], signer: &[u8]) -> [u8; 64] {
    let mut m = [0; 64];
    m[..32].copy_from_slice(&sha256(data));
    m[32..].copy_from_slice(&sha256(signer));
    m
}

/// A P-256 key that signs: `RustCrypto`'s key (its public half, its bytes
/// for the key file) and `ring`'s key pair made from it once.
#[derive(Clone)]
pub struct Key {
    key: SigningKey,
    pair: Arc<EcdsaKeyPair>,
}

impl std::fmt::Debug for Key {
    /// Its public half only: a key is never printed with its secret.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = self.key.verifying_key().to_encoded_point(true);
        f.debug_struct("Key")
            .field("public", &hex(p.as_bytes()))
            .finish_non_exhaustive()
    }
}

impl Key {
    /// `key`, ready to sign.
    pub fn new(key: SigningKey) -> Result<Self, crate::V2xError> {
        let public = key.verifying_key().to_encoded_point(false);
        let pair = EcdsaKeyPair::from_private_key_and_public_key(
            &ring::signature::ECDSA_P256_SHA256_FIXED_SIGNING,
            &key.to_bytes(),
            public.as_bytes(),
            &ring::rand::SystemRandom::new(),
        )
        .map_err(|e| crate::V2xError::Content(format!("a P-256 key: {e}")))?;
        Ok(Self {
            key,
            pair: Arc::new(pair),
        })
    }

    #[must_use]
    pub fn verifying_key(&self) -> &VerifyingKey {
        self.key.verifying_key()
    }

    /// Its secret scalar, for its key file only.
    #[must_use]
    pub fn secret_bytes(&self) -> [u8; 32] {
        self.key.to_bytes().into()
    }

    /// The 1609.2 signature of `data` by this key, whose certificate's
    /// COER is `signer` (empty for a self-signed certificate): r as
    /// x-only. `ring`'s: the nonce is random (the OS's), hedged with the
    /// message. For packets, many a second.
    pub fn sign(&self, data: &[u8], signer: &[u8]) -> Result<bt::Signature, crate::V2xError> {
        let sig = self
            .pair
            .sign(
                &ring::rand::SystemRandom::new(),
                &signed_input(data, signer),
            )
            .map_err(|e| crate::V2xError::Content(format!("signing: {e}")))?;
        let rs = sig.as_ref();
        let mut r = [0; 32];
        let mut s = [0; 32];
        r.copy_from_slice(&rs[..32]);
        s.copy_from_slice(&rs[32..64]);
        Ok(signature_of(r, s))
    }

    /// The same signature made deterministically (RFC 6979, `p256`): for
    /// certificates, so the same keys and content make the same
    /// certificate (and digest) every time.
    #[must_use]
    pub fn sign_deterministic(&self, data: &[u8], signer: &[u8]) -> bt::Signature {
        let sig: Signature = self.key.sign(&signed_input(data, signer));
        let (r, s) = sig.split_bytes();
        signature_of(r.into(), s.into())
    }
}

fn signature_of(r: [u8; 32], s: [u8; 32]) -> bt::Signature {
    bt::Signature::EcdsaNistP256(bt::EcdsaP256Signature {
        r_sig: bt::EccP256CurvePoint::XOnly(rasn::types::FixedOctetString::new(r)),
        s_sig: rasn::types::FixedOctetString::new(s),
    })
}

/// The ECDSA signature in a 1609.2 one over NIST P-256; `None` for another
/// curve or a value that is not a signature.
fn p256_signature(sig: &bt::Signature) -> Option<Signature> {
    let bt::Signature::EcdsaNistP256(s) = sig else {
        return None;
    };
    let r: [u8; 32] = match &s.r_sig {
        bt::EccP256CurvePoint::XOnly(x)
        | bt::EccP256CurvePoint::CompressedY0(x)
        | bt::EccP256CurvePoint::CompressedY1(x) => **x,
        bt::EccP256CurvePoint::Uncompressed(p) => *p.x,
        bt::EccP256CurvePoint::Fill(()) => return None,
    };
    Signature::from_scalars(r, *s.s_sig).ok()
}

/// Whether `sig` is `key`'s over `data`, signed by the holder of the
/// certificate whose COER is `signer`.
fn verify(key: &VerifyingKey, sig: &Signature, data: &[u8], signer: &[u8]) -> bool {
    let public = key.to_encoded_point(false);
    let (r, s) = sig.split_bytes();
    let mut rs = [0; 64];
    rs[..32].copy_from_slice(&r);
    rs[32..].copy_from_slice(&s);
    UnparsedPublicKey::new(&ECDSA_P256_SHA256_FIXED, public.as_bytes())
        .verify(&signed_input(data, signer), &rs)
        .is_ok()
}

/// A public key as a certificate carries it: compressed.
fn curve_point(key: &VerifyingKey) -> bt::EccP256CurvePoint {
    let p = key.to_encoded_point(true);
    let b = p.as_bytes();
    let mut x = [0; 32];
    x.copy_from_slice(&b[1..33]);
    let x = rasn::types::FixedOctetString::new(x);
    if b[0] == 0x02 {
        bt::EccP256CurvePoint::CompressedY0(x)
    } else {
        bt::EccP256CurvePoint::CompressedY1(x)
    }
}

/// A public key from a certificate's point; `None` if it is not one.
fn public_key(point: &bt::EccP256CurvePoint) -> Option<VerifyingKey> {
    let sec1: Vec<u8> = match point {
        bt::EccP256CurvePoint::CompressedY0(x) => [&[0x02][..], &x[..]].concat(),
        bt::EccP256CurvePoint::CompressedY1(x) => [&[0x03][..], &x[..]].concat(),
        bt::EccP256CurvePoint::Uncompressed(p) => [&[0x04][..], &p.x[..], &p.y[..]].concat(),
        bt::EccP256CurvePoint::XOnly(_) | bt::EccP256CurvePoint::Fill(()) => return None,
    };
    VerifyingKey::from_sec1_bytes(&sec1).ok()
}

/// A new P-256 key from 32 random bytes (the caller's: this crate reads
/// no random source); `None` for the one in 2^128 that is not a key.
#[must_use]
pub fn key_from_bytes(bytes: &[u8; 32]) -> Option<SigningKey> {
    SigningKey::from_bytes(bytes.into()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_tai_since_2004() {
        // 2004-01-01 00:00:00 UTC was TAI 32 s ahead; 1609.2 counts from
        // that instant, so the epoch itself is 0 (+5 leap seconds since).
        assert_eq!(time64(ITS_EPOCH_UNIX_S), 5_000_000);
        let t = 1_797_604_927.25;
        assert!((unix_s_of_time64(time64(t)) - t).abs() < 1e-6);
        assert_eq!(unix_s_of_time32(time32(t)), t.floor());
    }

    #[test]
    fn hashed_id8_is_the_low_order_bytes_of_sha256() {
        // The standard's own example (IEEE 1609.2 §6.3.8): SHA-256 of
        // nothing ends a495991b7852b855.
        assert_eq!(hex(&hashed_id8(b"")), "a495991b7852b855");
    }

    #[test]
    fn a_signature_verifies_and_nothing_else_does() {
        let key = Key::new(key_from_bytes(&[7; 32]).unwrap()).unwrap();
        let fast = key.sign(b"tbs", b"cert").unwrap();
        let once = key.sign_deterministic(b"tbs", b"cert");
        assert_eq!(once, key.sign_deterministic(b"tbs", b"cert"));
        assert!(verify(
            key.verifying_key(),
            &p256_signature(&once).unwrap(),
            b"tbs",
            b"cert"
        ));
        let sig = p256_signature(&fast).unwrap();
        assert!(verify(key.verifying_key(), &sig, b"tbs", b"cert"));
        assert!(!verify(key.verifying_key(), &sig, b"tbs!", b"cert"));
        assert!(!verify(key.verifying_key(), &sig, b"tbs", b""));
        let point = curve_point(key.verifying_key());
        assert_eq!(public_key(&point).as_ref(), Some(key.verifying_key()));
    }
}
