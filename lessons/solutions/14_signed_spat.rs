//! Lesson 14: a signed SPaT, and when to believe it.
//!
//! Anyone on the lot's Wi-Fi can publish a SPaT: "green, 20 s left" sent
//! to a car that faces a red is the attack that matters. The RSU signs each
//! message (its sequence number, its stamp and its content) with its
//! private key; a car that knows the public key checks the signature. A
//! valid signature is not enough: an attacker can record a real message
//! and send it again later (a replay), or the RSU's clock can be wrong. A
//! car believes a message only if it is signed, new (its sequence number
//! after the last one believed), and stamped neither too long ago nor in
//! the future; how old the news is comes from the stamp, not from when the
//! message arrived.
//!
//! Fill in `Trust::check`, then `station lesson run 14`.

use lessons::signing::{verifies, PublicKey};

/// Older than this is stale, s (the project's RSU: `rsu::auth::MAX_AGE_S`).
pub const MAX_AGE_S: f64 = 2.0;
/// Further ahead of the car's clock than this is from the future, s.
pub const MAX_AHEAD_S: f64 = 0.25;

/// A signed SPaT as it reaches the car.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    pub seq: u64,
    /// When the RSU sent it, s (the lot's clock).
    pub stamp_s: f64,
    /// The light's content (states and times).
    pub body: Vec<u8>,
    pub signature: [u8; 64],
}

impl Received {
    /// The bytes the RSU signs: sequence number, stamp and body.
    #[must_use]
    pub fn signed_bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(16 + self.body.len());
        b.extend_from_slice(&self.seq.to_be_bytes());
        b.extend_from_slice(&self.stamp_s.to_be_bytes());
        b.extend_from_slice(&self.body);
        b
    }
}

/// Why a message is not believed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refused {
    /// The signature is not the RSU's over these bytes.
    Forged,
    /// Its sequence number is not after the last message believed.
    Replayed,
    /// Stamped more than `MAX_AGE_S` before the car's clock.
    Stale,
    /// Stamped more than `MAX_AHEAD_S` after it (or not a time at all).
    Future,
}

// ANCHOR: exercise
/// What a car remembers to tell new messages from old ones.
#[derive(Debug, Clone, Default)]
pub struct Trust {
    /// The sequence number of the last message believed.
    pub last_seq: Option<u64>,
}

impl Trust {
    /// Believe `m` at `now_s` (the car's clock) or refuse it; believed, the
    /// message's age, s (0 if it is stamped a little ahead). A refused
    /// message changes nothing.
    pub fn check(&mut self, key: &PublicKey, m: &Received, now_s: f64) -> Result<f64, Refused> {
        let age = now_s - m.stamp_s;
        if age.is_nan() || -age > MAX_AHEAD_S {
            return Err(Refused::Future);
        }
        if age > MAX_AGE_S {
            return Err(Refused::Stale);
        }
        if !verifies(key, &m.signed_bytes(), &m.signature) {
            return Err(Refused::Forged);
        }
        if self.last_seq.is_some_and(|last| m.seq <= last) {
            return Err(Refused::Replayed);
        }
        self.last_seq = Some(m.seq);
        Ok(age.max(0.0))
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge makes trusts and hands each its messages in turn.
    // A message travels as (seq, stamp_s, body, signature), the key as its
    // 32 bytes, a refusal as its variant's name.
    type Message = (u64, f64, Vec<u8>, Vec<u8>);
    let mut trusts = lessons::subject::Objects::<Trust>::default();
    lessons::subject::serve(|name, call| match name {
        "new" => call.answer(|()| trusts.add(Trust::default())),
        "check" => call.answer(
            |(h, key, (seq, stamp_s, body, signature), now_s): (u64, Vec<u8>, Message, f64)| {
                let key = lessons::signing::PublicKey::from_slice(&key)?;
                let signature = <[u8; 64]>::try_from(signature.as_slice()).ok()?;
                let m = Received { seq, stamp_s, body, signature };
                Some(trusts.get(h).check(&key, &m, now_s).map_err(|r| format!("{r:?}")))
            },
        ),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use lessons::signing::KeyPair;

    fn sent(key: &KeyPair, seq: u64, stamp_s: f64, body: &str) -> Received {
        let mut m = Received {
            seq,
            stamp_s,
            body: body.as_bytes().to_vec(),
            signature: [0; 64],
        };
        m.signature = key.sign(&m.signed_bytes());
        m
    }

    #[test]
    fn a_fresh_signed_message_is_believed_with_its_age_from_the_stamp() {
        let rsu = KeyPair::from_seed(7);
        let mut t = Trust::default();
        let got = t.check(&rsu.public(), &sent(&rsu, 1, 100.0, "north green 12.0"), 100.4);
        assert!(
            got.is_ok_and(|age| (age - 0.4).abs() < 1e-9),
            "sent at 100.0 s, read at 100.4 s: expected Ok(0.4 s old), got {got:?}: the age is the car's clock minus the message's stamp"
        );
        let got = t.check(&rsu.public(), &sent(&rsu, 2, 100.6, "north green 11.4"), 100.5);
        assert_eq!(got, Ok(0.0), "stamped 0.1 s ahead (within MAX_AHEAD_S): believed, 0 s old; got {got:?}");
        assert_eq!(t.last_seq, Some(2), "the last message believed was number 2");
    }

    #[test]
    fn a_forged_message_is_refused_and_changes_nothing() {
        let (rsu, mallory) = (KeyPair::from_seed(7), KeyPair::from_seed(9));
        let mut t = Trust::default();
        t.check(&rsu.public(), &sent(&rsu, 5, 10.0, "north red 20.0"), 10.1).unwrap();
        let mut edited = sent(&rsu, 6, 10.5, "north red 19.5");
        edited.body = b"north green 20.0".to_vec();
        let got = t.check(&rsu.public(), &edited, 10.6);
        assert_eq!(got, Err(Refused::Forged), "a body changed after signing: expected Forged, got {got:?}: check the signature over signed_bytes()");
        let got = t.check(&rsu.public(), &sent(&mallory, 1_000, 10.7, "north green 20.0"), 10.7);
        assert_eq!(got, Err(Refused::Forged), "signed with another key: expected Forged, got {got:?}");
        assert_eq!(
            t.last_seq,
            Some(5),
            "forged messages must not move the sequence on (one with number 1000 would lock out the real RSU)"
        );
        let got = t.check(&rsu.public(), &sent(&rsu, 6, 10.8, "north red 19.2"), 10.9);
        assert!(got.is_ok(), "the RSU's next real message is still believed: got {got:?}");
    }

    #[test]
    fn a_replay_is_refused() {
        let rsu = KeyPair::from_seed(7);
        let mut t = Trust::default();
        let green = sent(&rsu, 40, 50.0, "north green 3.0");
        t.check(&rsu.public(), &green, 50.1).unwrap();
        t.check(&rsu.public(), &sent(&rsu, 41, 50.2, "north red 25.0"), 50.3).unwrap();
        let got = t.check(&rsu.public(), &green, 50.4);
        assert_eq!(
            got,
            Err(Refused::Replayed),
            "the green of message 40, sent again after 41 (a red): expected Replayed, got {got:?}: believe only a sequence number after the last believed"
        );
        let got = t.check(&rsu.public(), &sent(&rsu, 41, 50.5, "north red 24.8"), 50.5);
        assert_eq!(got, Err(Refused::Replayed), "the same number again is not new: got {got:?}");
    }

    #[test]
    fn stale_and_future_stamps_are_refused_at_their_limits() {
        let rsu = KeyPair::from_seed(7);
        let check = |seq: u64, stamp_s: f64, now_s: f64| {
            Trust::default().check(&rsu.public(), &sent(&rsu, seq, stamp_s, "north green 5.0"), now_s)
        };
        assert_eq!(check(1, 10.0, 12.5), Err(Refused::Stale), "2.5 s old (over MAX_AGE_S): Stale");
        assert_eq!(check(2, 10.0, 12.0), Ok(2.0), "exactly MAX_AGE_S old is still news");
        assert_eq!(check(3, 10.3, 10.0), Err(Refused::Future), "0.3 s ahead (over MAX_AHEAD_S): Future");
        assert_eq!(check(4, 10.25, 10.0), Ok(0.0), "exactly MAX_AHEAD_S ahead is still believed");
        let got = check(5, f64::NAN, 10.0);
        assert_eq!(got, Err(Refused::Future), "a stamp that is not a number is no time at all: expected Future, got {got:?}");
        let got = check(6, 0.0, 10.0);
        assert_eq!(got, Err(Refused::Stale), "a stamp of 0 (an RSU that did not know the time) is stale: got {got:?}");
    }

    #[test]
    fn a_replay_of_a_real_message_later_is_stale_even_to_a_new_car() {
        // A car that starts late has believed nothing yet: the stamp is
        // what stops a recorded green from being played to it.
        let rsu = KeyPair::from_seed(7);
        let recorded = sent(&rsu, 40, 50.0, "north green 20.0");
        let got = Trust::default().check(&rsu.public(), &recorded, 80.0);
        assert_eq!(got, Err(Refused::Stale), "a real green recorded 30 s ago: expected Stale, got {got:?}");
    }
}
