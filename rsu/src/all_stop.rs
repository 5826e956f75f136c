//! The operator's all-stop: an order, signed like SPaT, that every car
//! brakes to rest and holds and the light shows all-red, until the
//! operator releases it.
//!
//! The console sends the order on [`TOPIC`] every [`PERIOD_S`], set or
//! not, straight to every car (not through the RSU: it works with the RSU
//! down). A car acknowledges it in its status: whether it holds, and the
//! sequence number of the last order it accepted. A car keeps the last
//! order it accepted for as long as it hears nothing newer: one that loses
//! the operator while the order is set stays stopped, and only a release
//! that verifies moves it again.
//!
//! The signature is the lot key's (the one that signs SPaT) over
//! [`Order::bytes`] under its own domain tag ([`DOMAIN`]): a signed SPaT
//! is never an order, nor an order a SPaT. Without a key (a simulated lot
//! that signs nothing) an order is checked for its time and sequence only.

use ed25519_dalek::VerifyingKey;

use crate::auth::{timely, Claim, Counts, Rejection, Verifier};

/// The tag an order's signature is made under.
pub const DOMAIN: &[u8] = b"intersection-station/all-stop/v1\0";

/// The topic the console sends the order on.
pub const TOPIC: &str = "/all_stop";

/// How often the console sends the order, s.
pub const PERIOD_S: f64 = 0.2;

/// One order as the console sends it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Order {
    /// Hold (`true`) or drive on.
    pub set: bool,
    /// Rises with every order sent (started at the console's start time in
    /// microseconds, so a restarted console continues above).
    pub seq: u64,
    /// When it was sent, ns since the epoch of the sender's clock (ROS
    /// time).
    pub stamp_ns: i64,
    /// Who sent it (the console's operator, for the logs).
    pub operator: String,
}

impl Order {
    /// The bytes signed: a version byte, the flag, the sequence, the
    /// stamp, then the operator's name.
    #[must_use]
    pub fn bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(18 + self.operator.len());
        b.push(1);
        b.push(u8::from(self.set));
        b.extend_from_slice(&self.seq.to_le_bytes());
        b.extend_from_slice(&self.stamp_ns.to_le_bytes());
        b.extend_from_slice(self.operator.as_bytes());
        b
    }

    /// The stamp in seconds.
    #[must_use]
    pub fn stamp_s(&self) -> f64 {
        self.stamp_ns as f64 * 1e-9
    }
}

/// A receiver's all-stop: the last order it accepted, and what it refused.
#[derive(Debug, Clone)]
pub struct Hold {
    verifier: Option<Verifier>,
    /// Kept without a key (a verifier counts its own).
    counts: Counts,
    holding: bool,
    /// The last order accepted: its sequence number and arrival (the
    /// receiver's clock, s).
    last: Option<(u64, f64)>,
}

impl Hold {
    /// A receiver that checks orders against the lot's public `key`, or,
    /// without one, only their time and sequence.
    #[must_use]
    pub fn new(key: Option<VerifyingKey>) -> Self {
        Self {
            verifier: key.map(|k| Verifier::new(k).for_domain(DOMAIN)),
            counts: Counts::default(),
            holding: false,
            last: None,
        }
    }

    /// An order heard at `now_s` (the receiver's clock), signed by
    /// `key_id` with `signature`: taken if it verifies, is timely and is
    /// newer than the last one taken; refused (and counted) otherwise.
    pub fn hear(
        &mut self,
        order: &Order,
        key_id: &str,
        signature: &[u8],
        now_s: f64,
    ) -> Result<(), Rejection> {
        let verdict = if let Some(v) = &mut self.verifier {
            v.check(
                &Claim {
                    key_id,
                    seq: order.seq,
                    stamp_s: order.stamp_s(),
                    signature,
                },
                &order.bytes(),
                now_s,
            )
        } else {
            let replayed = self.last.is_some_and(|(seq, _)| order.seq <= seq);
            let v = match timely(order.stamp_s(), now_s) {
                Ok(()) if replayed => Err(Rejection::Replayed),
                other => other,
            };
            self.counts.count(v);
            v
        };
        if verdict.is_ok() {
            self.holding = order.set;
            self.last = Some((order.seq, now_s));
        }
        verdict
    }

    /// The order it holds to: stop and stay stopped.
    #[must_use]
    pub fn holding(&self) -> bool {
        self.holding
    }

    /// The sequence number of the last order it took (its acknowledgement).
    #[must_use]
    pub fn acknowledged(&self) -> Option<u64> {
        self.last.map(|(seq, _)| seq)
    }

    /// How long since it last took an order, at `now_s`, s.
    #[must_use]
    pub fn silent_s(&self, now_s: f64) -> Option<f64> {
        self.last.map(|(_, at)| (now_s - at).max(0.0))
    }

    /// What it accepted and refused.
    #[must_use]
    pub fn counts(&self) -> Counts {
        self.verifier.as_ref().map_or(self.counts, Verifier::counts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::auth::Signer;
    use ed25519_dalek::SigningKey;

    fn order(set: bool, seq: u64, t_s: f64) -> Order {
        Order {
            set,
            seq,
            stamp_ns: (t_s * 1e9) as i64,
            operator: "instructor".to_owned(),
        }
    }

    fn signer() -> Signer {
        Signer::new(SigningKey::from_bytes(&[7; 32]), 0).for_domain(DOMAIN)
    }

    #[test]
    fn a_signed_order_holds_until_a_signed_release() {
        let s = signer();
        let mut h = Hold::new(Some(SigningKey::from_bytes(&[7; 32]).verifying_key()));
        assert!(!h.holding());
        let stop = order(true, 10, 100.0);
        assert_eq!(
            h.hear(&stop, s.key_id(), &s.sign(&stop.bytes()), 100.0),
            Ok(())
        );
        assert!(h.holding());
        assert_eq!(h.acknowledged(), Some(10));
        // The operator is lost for a minute: the car still holds.
        assert_eq!(h.silent_s(160.0), Some(60.0));
        assert!(h.holding());
        let go = order(false, 11, 160.0);
        assert_eq!(h.hear(&go, s.key_id(), &s.sign(&go.bytes()), 160.0), Ok(()));
        assert!(!h.holding());
    }

    #[test]
    fn a_forged_replayed_or_spat_signed_release_is_refused_and_the_car_holds() {
        let s = signer();
        let key = SigningKey::from_bytes(&[7; 32]);
        let mut h = Hold::new(Some(key.verifying_key()));
        let stop = order(true, 10, 100.0);
        h.hear(&stop, s.key_id(), &s.sign(&stop.bytes()), 100.0)
            .unwrap();
        let go = order(false, 11, 100.5);
        // Signed by another key under our id.
        let other = Signer::new(SigningKey::from_bytes(&[8; 32]), 0).for_domain(DOMAIN);
        assert_eq!(
            h.hear(&go, s.key_id(), &other.sign(&go.bytes()), 100.5),
            Err(Rejection::Forged)
        );
        // Signed by the lot key as a SPaT: not an order.
        let spat = Signer::new(key, 0);
        assert_eq!(
            h.hear(&go, s.key_id(), &spat.sign(&go.bytes()), 100.5),
            Err(Rejection::Forged)
        );
        // A release with the stop's sequence number, and an unsigned one.
        let old = order(false, 10, 100.5);
        assert_eq!(
            h.hear(&old, s.key_id(), &s.sign(&old.bytes()), 100.5),
            Err(Rejection::Replayed)
        );
        assert_eq!(h.hear(&go, "", &[], 100.5), Err(Rejection::Unsigned));
        // The stop itself, flipped to a release after signing.
        let flipped = Order {
            set: false,
            ..stop.clone()
        };
        assert_eq!(
            h.hear(&flipped, s.key_id(), &s.sign(&stop.bytes()), 100.2),
            Err(Rejection::Forged)
        );
        assert!(h.holding());
        assert_eq!(h.counts().refused_total(), 5);
    }

    #[test]
    fn without_a_key_an_order_is_checked_for_time_and_sequence() {
        let mut h = Hold::new(None);
        assert_eq!(h.hear(&order(true, 5, 10.0), "", &[], 10.0), Ok(()));
        assert_eq!(
            h.hear(&order(false, 5, 10.1), "", &[], 10.1),
            Err(Rejection::Replayed)
        );
        assert_eq!(
            h.hear(&order(false, 6, 2.0), "", &[], 10.1),
            Err(Rejection::Stale)
        );
        assert!(h.holding());
        assert_eq!(h.hear(&order(false, 6, 10.2), "", &[], 10.2), Ok(()));
        assert!(!h.holding());
        assert_eq!(h.counts().accepted, 2);
    }
}
