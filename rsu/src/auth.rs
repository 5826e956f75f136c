//! Signed SPaT: the RSU signs every broadcast with an ed25519 key (RFC
//! 8032, `ed25519-dalek`), and a vehicle that holds the public key accepts
//! only what verifies, is newer than the last it accepted, and is stamped
//! within a window of its own clock.
//!
//! What is signed is bytes: a domain tag, then the message as it travels
//! with its signature field empty (the message carries the key id, the
//! sequence number and the stamp, so they are signed with the rest). The
//! ROS shells turn a message into those bytes; this module never sees ROS.
//!
//! [`keyfile`] reads and writes the key files (the one piece of I/O here):
//! the secret key must be readable by its owner only, and no error or log
//! line ever prints it.

use std::fmt;

use ed25519_dalek::{Signature, Signer as _, SigningKey, VerifyingKey};

pub mod keyfile;
pub mod pki;

/// Prefixed to every signed message, so a signature over a SPaT can never
/// be taken for a signature over anything else made with the same key.
pub const DOMAIN: &[u8] = b"intersection-station/spat/v1\0";

/// A message stamped more than this before the receiver's clock is
/// refused as stale (a replay from the past, or a link so slow its news is
/// no longer news), s.
pub const MAX_AGE_S: f64 = 2.0;

/// A message stamped more than this after the receiver's clock is refused
/// as future-dated (clocks on the lot's machines agree to tens of ms), s.
pub const MAX_AHEAD_S: f64 = 0.25;

/// With nothing accepted for this long, the sequence is forgotten and the
/// next message that verifies and is fresh starts it again (an RSU that
/// restarted with a lower sequence, a simulation that began again), s.
pub const RESYNC_AFTER_S: f64 = 2.0 * MAX_AGE_S;

/// The short name of a public key: its first 8 bytes in hex.
#[must_use]
pub fn key_id(key: &VerifyingKey) -> String {
    hex(&key.as_bytes()[..8])
}

/// Lowercase hex of `bytes`.
#[must_use]
pub fn hex(bytes: &[u8]) -> String {
    use fmt::Write as _;
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// Bytes from hex (either case); `None` if it is not hex of whole bytes.
#[must_use]
pub fn unhex(text: &str) -> Option<Vec<u8>> {
    let t = text.as_bytes();
    if !t.len().is_multiple_of(2) {
        return None;
    }
    t.chunks(2)
        .map(|p| {
            let d = |c: u8| (c as char).to_digit(16);
            Some((d(p[0])? * 16 + d(p[1])?) as u8)
        })
        .collect()
}

fn signed_bytes(domain: &[u8], unsigned: &[u8]) -> Vec<u8> {
    let mut m = Vec::with_capacity(domain.len() + unsigned.len());
    m.extend_from_slice(domain);
    m.extend_from_slice(unsigned);
    m
}

/// The RSU's side: its key and the sequence of what it sent.
pub struct Signer {
    key: SigningKey,
    id: String,
    next_seq: u64,
    /// What kind of message it signs ([`DOMAIN`] for SPaT).
    domain: &'static [u8],
}

impl fmt::Debug for Signer {
    /// The key id only: a signer is never printed with its secret.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Signer")
            .field("key_id", &self.id)
            .field("next_seq", &self.next_seq)
            .finish_non_exhaustive()
    }
}

impl Signer {
    /// A signer whose first message carries `first_seq`. The node starts
    /// it at its start time in microseconds, so a restarted RSU continues
    /// above the sequence it used before.
    #[must_use]
    pub fn new(key: SigningKey, first_seq: u64) -> Self {
        let id = key_id(&key.verifying_key());
        Self {
            key,
            id,
            next_seq: first_seq,
            domain: DOMAIN,
        }
    }

    /// The same key signing another kind of message, whose tag is
    /// `domain` (the operator's all-stop, [`crate::all_stop::DOMAIN`]):
    /// a signature over one kind never verifies as the other.
    #[must_use]
    pub fn for_domain(mut self, domain: &'static [u8]) -> Self {
        self.domain = domain;
        self
    }

    #[must_use]
    pub fn key_id(&self) -> &str {
        &self.id
    }

    /// Its public key (what a receiver checks it with).
    #[must_use]
    pub fn verifying_key(&self) -> VerifyingKey {
        self.key.verifying_key()
    }

    /// The sequence number for the next message (each call a new one).
    pub fn next_seq(&mut self) -> u64 {
        let s = self.next_seq;
        self.next_seq = self.next_seq.saturating_add(1);
        s
    }

    /// The signature of a message whose bytes, signature left empty, are
    /// `unsigned`.
    #[must_use]
    pub fn sign(&self, unsigned: &[u8]) -> [u8; 64] {
        self.key
            .sign(&signed_bytes(self.domain, unsigned))
            .to_bytes()
    }
}

/// What a received message claims about itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Claim<'a> {
    pub key_id: &'a str,
    pub seq: u64,
    /// The message's stamp on the receiver's clock (ROS time), s.
    pub stamp_s: f64,
    pub signature: &'a [u8],
}

/// Why a message was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, thiserror::Error)]
pub enum Rejection {
    #[error("unsigned")]
    Unsigned,
    #[error("signed with another key")]
    UnknownKey,
    #[error("signature is not 64 bytes")]
    Malformed,
    #[error("stamped in the future")]
    Future,
    #[error("stamped too long ago")]
    Stale,
    #[error("signature does not verify")]
    Forged,
    #[error("sequence number not after the last accepted")]
    Replayed,
}

impl Rejection {
    pub const ALL: [Self; 7] = [
        Self::Unsigned,
        Self::UnknownKey,
        Self::Malformed,
        Self::Future,
        Self::Stale,
        Self::Forged,
        Self::Replayed,
    ];

    /// One word, for counts in a status line.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::Unsigned => "unsigned",
            Self::UnknownKey => "other-key",
            Self::Malformed => "malformed",
            Self::Future => "future",
            Self::Stale => "stale",
            Self::Forged => "forged",
            Self::Replayed => "replayed",
        }
    }
}

/// How many messages were accepted, and refused for each reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    pub accepted: u64,
    refused: [u64; Rejection::ALL.len()],
}

impl Counts {
    #[must_use]
    pub fn refused(&self, why: Rejection) -> u64 {
        self.refused[why as usize]
    }

    #[must_use]
    pub fn refused_total(&self) -> u64 {
        self.refused.iter().sum()
    }
}

impl fmt::Display for Counts {
    /// `verified 120, refused 5 (forged 2, replayed 3)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "verified {}", self.accepted)?;
        if self.refused_total() > 0 {
            write!(f, ", {}", self.refusals())?;
        }
        Ok(())
    }
}

/// The vehicle's side: the RSU's public key, the last accepted message,
/// and the counts.
#[derive(Debug, Clone)]
pub struct Verifier {
    key: VerifyingKey,
    id: String,
    /// Sequence number and arrival (receiver's clock) of the last accepted.
    last: Option<(u64, f64)>,
    counts: Counts,
    domain: &'static [u8],
}

impl Verifier {
    #[must_use]
    pub fn new(key: VerifyingKey) -> Self {
        Self {
            id: key_id(&key),
            key,
            last: None,
            counts: Counts::default(),
            domain: DOMAIN,
        }
    }

    /// The same key checking another kind of message (see
    /// [`Signer::for_domain`]).
    #[must_use]
    pub fn for_domain(mut self, domain: &'static [u8]) -> Self {
        self.domain = domain;
        self
    }

    #[must_use]
    pub fn key_id(&self) -> &str {
        &self.id
    }

    #[must_use]
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// Accept or refuse a message whose bytes, signature left empty, are
    /// `unsigned`, received at `now_s` (the stamp's clock). Counted either
    /// way. Cheap checks come first: a flood of junk costs no curve
    /// arithmetic.
    pub fn check(
        &mut self,
        claim: &Claim<'_>,
        unsigned: &[u8],
        now_s: f64,
    ) -> Result<(), Rejection> {
        let verdict = self.verdict(claim, unsigned, now_s);
        if verdict.is_ok() {
            self.last = Some((claim.seq, now_s));
        }
        self.counts.count(verdict);
        verdict
    }

    fn verdict(&self, claim: &Claim<'_>, unsigned: &[u8], now_s: f64) -> Result<(), Rejection> {
        if claim.signature.is_empty() && claim.key_id.is_empty() {
            return Err(Rejection::Unsigned);
        }
        if claim.key_id != self.id {
            return Err(Rejection::UnknownKey);
        }
        let sig = <[u8; 64]>::try_from(claim.signature).map_err(|_| Rejection::Malformed)?;
        timely(claim.stamp_s, now_s)?;
        self.key
            .verify_strict(
                &signed_bytes(self.domain, unsigned),
                &Signature::from_bytes(&sig),
            )
            .map_err(|_| Rejection::Forged)?;
        if let Some((seq, at)) = self.last {
            if claim.seq <= seq && now_s - at < RESYNC_AFTER_S {
                return Err(Rejection::Replayed);
            }
        }
        Ok(())
    }
}

/// Whether a message stamped `stamp_s` is news at `now_s` (the receiver's
/// clock): not more than [`MAX_AGE_S`] old, nor more than [`MAX_AHEAD_S`]
/// ahead. A stamp that is not a number is no time at all (future); a
/// missing stamp (0) is stale. Signed or not, a SPaT that fails this says
/// nothing about now: an RSU that published before it knew the time, a
/// replay, a sender whose clock is wrong.
pub fn timely(stamp_s: f64, now_s: f64) -> Result<(), Rejection> {
    let ahead = stamp_s - now_s;
    if ahead.is_nan() || ahead > MAX_AHEAD_S {
        return Err(Rejection::Future);
    }
    if -ahead > MAX_AGE_S {
        return Err(Rejection::Stale);
    }
    Ok(())
}

/// Counts a receiver keeps without a key: only [`timely`] is checked.
impl Counts {
    /// Count `verdict`.
    pub fn count(&mut self, verdict: Result<(), Rejection>) {
        match verdict {
            Ok(()) => self.accepted += 1,
            Err(why) => self.refused[why as usize] += 1,
        }
    }

    /// `refused 3 (stale 3)`, or "" when nothing was refused.
    #[must_use]
    pub fn refusals(&self) -> String {
        if self.refused_total() == 0 {
            return String::new();
        }
        let parts: Vec<String> = Rejection::ALL
            .iter()
            .filter(|r| self.refused(**r) > 0)
            .map(|r| format!("{} {}", r.word(), self.refused(*r)))
            .collect();
        format!("refused {} ({})", self.refused_total(), parts.join(", "))
    }
}

/// A fresh key pair from the operating system's random source.
pub fn generate() -> Result<SigningKey, getrandom::Error> {
    let mut seed = [0u8; 32];
    getrandom::getrandom(&mut seed)?;
    let key = SigningKey::from_bytes(&seed);
    seed.fill(0);
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(n: u8) -> SigningKey {
        SigningKey::from_bytes(&[n; 32])
    }

    fn claim<'a>(s: &'a Signer, seq: u64, stamp_s: f64, sig: &'a [u8]) -> Claim<'a> {
        Claim {
            key_id: s.key_id(),
            seq,
            stamp_s,
            signature: sig,
        }
    }

    #[test]
    fn a_signed_message_verifies_once_and_a_replay_is_refused() {
        let mut s = Signer::new(key(1), 100);
        let mut v = Verifier::new(key(1).verifying_key());
        let seq = s.next_seq();
        let body = format!("spat {seq}");
        let sig = s.sign(body.as_bytes());
        assert_eq!(
            v.check(&claim(&s, seq, 10.0, &sig), body.as_bytes(), 10.05),
            Ok(())
        );
        assert_eq!(
            v.check(&claim(&s, seq, 10.0, &sig), body.as_bytes(), 10.2),
            Err(Rejection::Replayed)
        );
        let c = v.counts();
        assert_eq!((c.accepted, c.refused(Rejection::Replayed)), (1, 1));
        assert_eq!(c.to_string(), "verified 1, refused 1 (replayed 1)");
    }

    #[test]
    fn every_kind_of_bad_message_is_refused_and_counted() {
        let s = Signer::new(key(1), 0);
        let mut v = Verifier::new(key(1).verifying_key());
        let body = b"the spat".as_slice();
        let sig = s.sign(body);
        let unsigned = Claim {
            key_id: "",
            seq: 1,
            stamp_s: 5.0,
            signature: &[],
        };
        assert_eq!(v.check(&unsigned, body, 5.0), Err(Rejection::Unsigned));
        let other = Signer::new(key(2), 0);
        let other_sig = other.sign(body);
        assert_eq!(
            v.check(&claim(&other, 1, 5.0, &other_sig), body, 5.0),
            Err(Rejection::UnknownKey)
        );
        assert_eq!(
            v.check(&claim(&s, 1, 5.0, &sig[..10]), body, 5.0),
            Err(Rejection::Malformed)
        );
        assert_eq!(
            v.check(&claim(&s, 1, 6.0, &sig), body, 5.0),
            Err(Rejection::Future)
        );
        assert_eq!(
            v.check(&claim(&s, 1, 2.0, &sig), body, 5.0),
            Err(Rejection::Stale)
        );
        assert_eq!(
            v.check(&claim(&s, 1, f64::NAN, &sig), body, 5.0),
            Err(Rejection::Future)
        );
        // Another key's signature under our key id, and a changed body.
        assert_eq!(
            v.check(&claim(&s, 1, 5.0, &other_sig), body, 5.0),
            Err(Rejection::Forged)
        );
        assert_eq!(
            v.check(&claim(&s, 1, 5.0, &sig), b"all green", 5.0),
            Err(Rejection::Forged)
        );
        let c = v.counts();
        assert_eq!(c.accepted, 0);
        assert_eq!(c.refused_total(), 8);
        assert_eq!(c.refused(Rejection::Forged), 2);
    }

    #[test]
    fn a_restarted_rsu_is_accepted_after_a_quiet_spell() {
        let s = Signer::new(key(3), 0);
        let mut v = Verifier::new(key(3).verifying_key());
        let sig = s.sign(b"a");
        assert_eq!(v.check(&claim(&s, 500, 1.0, &sig), b"a", 1.0), Ok(()));
        let sig2 = s.sign(b"b");
        // A lower sequence right away is a replay; after the quiet spell
        // it starts the sequence again.
        assert_eq!(
            v.check(&claim(&s, 7, 2.0, &sig2), b"b", 2.0),
            Err(Rejection::Replayed)
        );
        let t = 1.0 + RESYNC_AFTER_S + 0.1;
        assert_eq!(v.check(&claim(&s, 7, t, &sig2), b"b", t), Ok(()));
    }

    #[test]
    fn hex_round_trips_and_refuses_junk() {
        assert_eq!(hex(&[0, 1, 0xab, 0xff]), "0001abff");
        assert_eq!(unhex("0001ABff"), Some(vec![0, 1, 0xab, 0xff]));
        assert_eq!(unhex("abc"), None);
        assert_eq!(unhex("zz"), None);
        assert_eq!(unhex("é1"), None);
    }

    #[test]
    fn a_signer_is_printed_without_its_secret() {
        let k = key(9);
        let s = Signer::new(k.clone(), 0);
        let printed = format!("{s:?}");
        assert!(printed.contains(s.key_id()), "{printed}");
        assert!(!printed.contains(&hex(k.as_bytes())), "{printed}");
    }
}
