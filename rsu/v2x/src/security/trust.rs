//! What a car believes of a secured packet, checked in this order, the
//! cheap checks first so that a flood of forgeries costs no curve
//! arithmetic:
//!
//! 1. the header: SHA-256 and an ECDSA P-256 signature, a PSID the car
//!    takes, a generation time within its window, a signer it knows (by
//!    digest) or a certificate it carries, and a generation time after the
//!    last it took from that signer (replay);
//! 2. the signer's certificate: issued by the car's root, and the root's
//!    signature on it (once per certificate: then it is known by digest);
//! 3. the ticket: valid at the generation time, and holding the PSID;
//! 4. the signature;
//! 5. the message itself: the station and intersections it speaks as must
//!    be the ticket's.
//!
//! Each refusal is counted by kind. The last generation time of each
//! signer is state the car keeps across its own restarts
//! ([`Trust::replay_state`], [`Trust::restore`]).

use std::collections::HashMap;
use std::fmt;

use super::cert::{self, Ticket};
use super::{Sealed, SignerId};
use crate::V2xError;

/// How far a generation time may lie from the receiver's clock, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freshness {
    /// Older than this is stale.
    pub max_age_s: f64,
    /// Further ahead than this is future-dated.
    pub max_ahead_s: f64,
}

/// Why a secured packet was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, thiserror::Error)]
pub enum Refusal {
    #[error("not secured")]
    Unsecured,
    #[error("not IEEE 1609.2 signed data of this profile")]
    Malformed,
    #[error("a PSID this receiver does not take")]
    Psid,
    #[error("no generation time")]
    NoTime,
    #[error("generated too long ago")]
    Stale,
    #[error("generated in the future")]
    Future,
    #[error("generation time not after the signer's last")]
    Replayed,
    #[error("signed by a certificate digest it has not seen")]
    UnknownSigner,
    #[error("a certificate not issued by its root")]
    Untrusted,
    #[error("a ticket not valid at the generation time")]
    Expired,
    #[error("a ticket without the PSID")]
    NotPermitted,
    #[error("signature does not verify")]
    Forged,
    #[error("a signed message that does not read")]
    Unreadable,
    #[error("a station or intersection that is not the ticket's")]
    Mismatch,
}

impl Refusal {
    pub const ALL: [Self; 14] = [
        Self::Unsecured,
        Self::Malformed,
        Self::Psid,
        Self::NoTime,
        Self::Stale,
        Self::Future,
        Self::Replayed,
        Self::UnknownSigner,
        Self::Untrusted,
        Self::Expired,
        Self::NotPermitted,
        Self::Forged,
        Self::Unreadable,
        Self::Mismatch,
    ];

    /// One word, for counts in a status line.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::Unsecured => "unsecured",
            Self::Malformed => "malformed",
            Self::Psid => "psid",
            Self::NoTime => "no-time",
            Self::Stale => "stale",
            Self::Future => "future",
            Self::Replayed => "replayed",
            Self::UnknownSigner => "unknown-signer",
            Self::Untrusted => "untrusted",
            Self::Expired => "expired",
            Self::NotPermitted => "not-permitted",
            Self::Forged => "forged",
            Self::Unreadable => "unreadable",
            Self::Mismatch => "mismatch",
        }
    }
}

/// What was accepted, passed over (a PSID the car does not read, such as
/// a MAPEM) and refused for each reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    pub accepted: u64,
    pub passed_over: u64,
    refused: [u64; Refusal::ALL.len()],
}

impl Counts {
    #[must_use]
    pub fn refused(&self, why: Refusal) -> u64 {
        self.refused[why as usize]
    }

    #[must_use]
    pub fn refused_total(&self) -> u64 {
        self.refused.iter().sum()
    }

    fn refuse(&mut self, why: Refusal) -> Refusal {
        self.refused[why as usize] += 1;
        why
    }

    /// `refused 5 (forged 2, replayed 3)`.
    #[must_use]
    pub fn refusals(&self) -> String {
        let parts: Vec<String> = Refusal::ALL
            .iter()
            .filter(|w| self.refused(**w) > 0)
            .map(|w| format!("{} {}", w.word(), self.refused(*w)))
            .collect();
        format!("refused {} ({})", self.refused_total(), parts.join(", "))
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

/// A car's trust: its root, the tickets it has checked, the last
/// generation time of each signer, and the counts.
#[derive(Debug, Clone)]
pub struct Trust {
    root: Ticket,
    root_coer: Vec<u8>,
    wanted: Vec<u64>,
    window: Freshness,
    /// Checked tickets by digest, with their COER.
    tickets: HashMap<[u8; 8], (Ticket, Vec<u8>)>,
    last: HashMap<[u8; 8], u64>,
    counts: Counts,
}

/// At most this many tickets are remembered (an RSU or two on a lot).
const MAX_TICKETS: usize = 64;

/// What a car took from a packet: the message it read, and the ticket that
/// signed it.
#[derive(Debug, Clone)]
pub struct Accepted<T> {
    pub message: T,
    pub ticket: Ticket,
    pub generation_s: f64,
}

impl Trust {
    /// Trust in `root_coer` (a root certificate's COER), for packets under
    /// the PSIDs `wanted`, generated within `window`. Refused if it is not
    /// a self-signed root that may issue certificates.
    pub fn new(root_coer: &[u8], wanted: &[u64], window: Freshness) -> Result<Self, V2xError> {
        let c = cert::decode(root_coer)?;
        let root = cert::read(&c, root_coer)?;
        if root.issuer.is_some() || !root.issues || !cert::signed_by(&c, &root.key, &[]) {
            return Err(V2xError::Content(format!(
                "certificate {} is not a root (self-signed, may issue certificates)",
                super::hex(&root.id)
            )));
        }
        Ok(Self {
            root,
            root_coer: root_coer.to_vec(),
            wanted: wanted.to_vec(),
            window,
            tickets: HashMap::new(),
            last: HashMap::new(),
            counts: Counts::default(),
        })
    }

    #[must_use]
    pub fn root(&self) -> &Ticket {
        &self.root
    }

    #[must_use]
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// The last generation time (`Time64`) taken from each signer.
    #[must_use]
    pub fn replay_state(&self) -> Vec<([u8; 8], u64)> {
        let mut v: Vec<_> = self.last.iter().map(|(k, t)| (*k, *t)).collect();
        v.sort_unstable();
        v
    }

    /// The state [`Self::replay_state`] gave before a restart.
    pub fn restore(&mut self, state: &[([u8; 8], u64)]) {
        for (k, t) in state {
            let e = self.last.entry(*k).or_insert(0);
            *e = (*e).max(*t);
        }
    }

    /// A datagram that is not secured, refused and counted.
    pub fn refuse_unsecured(&mut self) -> Refusal {
        self.counts.refuse(Refusal::Unsecured)
    }

    /// The verdict on `sealed`, received at `now_s` (Unix seconds on the
    /// car's clock): `Ok(None)` for a PSID the car does not read; else the
    /// message `read` makes of its packet, with every station id and the
    /// intersections it speaks as, if they are the ticket's. Counted
    /// either way.
    pub fn admit<T>(
        &mut self,
        sealed: &Sealed,
        now_s: f64,
        read: impl FnOnce(&[u8]) -> Result<(T, Vec<u32>, Vec<u16>), V2xError>,
    ) -> Result<Option<Accepted<T>>, Refusal> {
        let r = self.examine(sealed, now_s, read);
        match &r {
            Ok(Some(_)) => self.counts.accepted += 1,
            Ok(None) => self.counts.passed_over += 1,
            Err(why) => {
                self.counts.refuse(*why);
            }
        }
        r
    }

    fn examine<T>(
        &mut self,
        s: &Sealed,
        now_s: f64,
        read: impl FnOnce(&[u8]) -> Result<(T, Vec<u32>, Vec<u16>), V2xError>,
    ) -> Result<Option<Accepted<T>>, Refusal> {
        let (Some(psid), Some(signature), true) = (s.psid, s.signature.as_ref(), s.sha256) else {
            return Err(Refusal::Malformed);
        };
        if !self.wanted.contains(&psid) {
            return if psid == super::PSID_SPATEM || psid == super::PSID_MAPEM {
                Ok(None)
            } else {
                Err(Refusal::Psid)
            };
        }
        let generation_us = s.generation_us.ok_or(Refusal::NoTime)?;
        let generation_s = super::unix_s_of_time64(generation_us);
        self.timely(generation_s, now_s)?;
        let id = s.signer.id().ok_or(Refusal::Untrusted)?;
        if self
            .last
            .get(&id)
            .is_some_and(|last| generation_us <= *last)
        {
            return Err(Refusal::Replayed);
        }
        let (ticket, signer_coer) = self.ticket(&s.signer)?;
        if !ticket.valid_at(generation_s) || !self.root.valid_at(generation_s) {
            return Err(Refusal::Expired);
        }
        if !ticket.psids.contains(&psid) {
            return Err(Refusal::NotPermitted);
        }
        if !super::verify(&ticket.key, signature, &s.tbs_coer, &signer_coer) {
            return Err(Refusal::Forged);
        }
        // Genuine from here on: the signer's clock moves on even if what it
        // said is refused below.
        self.last.insert(id, generation_us);
        let (message, stations, intersections) =
            read(&s.packet).map_err(|_| Refusal::Unreadable)?;
        let Some((own_station, own)) = ticket.speaks_for() else {
            return Err(Refusal::Mismatch);
        };
        if stations.iter().any(|s| *s != own_station)
            || intersections.iter().any(|i| !own.contains(i))
        {
            return Err(Refusal::Mismatch);
        }
        Ok(Some(Accepted {
            message,
            ticket,
            generation_s,
        }))
    }

    fn timely(&self, generation_s: f64, now_s: f64) -> Result<(), Refusal> {
        let age = now_s - generation_s;
        if age.is_nan() || -age > self.window.max_ahead_s {
            Err(Refusal::Future)
        } else if age > self.window.max_age_s {
            Err(Refusal::Stale)
        } else {
            Ok(())
        }
    }

    /// The ticket a signer names: one checked before, or a certificate the
    /// packet carries, checked now against the root (and remembered).
    fn ticket(&mut self, signer: &SignerId) -> Result<(Ticket, Vec<u8>), Refusal> {
        match signer {
            SignerId::Digest(id) => self.tickets.get(id).cloned().ok_or(Refusal::UnknownSigner),
            SignerId::SelfSigned => Err(Refusal::Untrusted),
            SignerId::Certificate { cert, coer, id } => {
                if let Some(t) = self.tickets.get(id) {
                    return Ok(t.clone());
                }
                let t = cert::read(cert, coer).map_err(|_| Refusal::Untrusted)?;
                if t.issuer != Some(self.root.id)
                    || t.issues
                    || !cert::signed_by(cert, &self.root.key, &self.root_coer)
                {
                    return Err(Refusal::Untrusted);
                }
                if self.tickets.len() >= MAX_TICKETS {
                    self.tickets.clear();
                }
                self.tickets.insert(*id, (t.clone(), coer.clone()));
                Ok((t, coer.clone()))
            }
        }
    }
}
