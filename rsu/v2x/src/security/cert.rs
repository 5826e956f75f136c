//! The lot's PKI: a root that signs itself, and the authorization tickets
//! it issues to RSUs. Both are explicit IEEE 1609.2 certificates as ETSI
//! TS 103 097 profiles them (version 3, P-256 verification key in
//! compressed form, SHA-256 digests, `cracaId` 000000 and CRL series 0).
//!
//! **One choice of this lot, not the standard's:** an EU authorization
//! ticket names nobody (`id: none`: it is a pseudonym). An RSU is no
//! pseudonym, and a car here must know which station and intersections a
//! ticket may speak for, so the lot's tickets carry them in the
//! certificate's `name`: `station-4242.intersection-1` (one
//! `intersection-N` label per intersection). A ticket without them is not
//! a lot ticket, and is refused.

use std::fmt::Write as _;

use p256::ecdsa::{SigningKey, VerifyingKey};
use rasn::types::FixedOctetString;
use rasn_its::ieee1609dot2 as d2;
use rasn_its::ieee1609dot2::base_types as bt;

use crate::V2xError;

/// What a ticket lets an RSU say: as which station, for which
/// intersections, under which PSIDs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subject {
    pub station_id: u32,
    pub intersections: Vec<u16>,
    pub psids: Vec<u64>,
}

impl Subject {
    /// The certificate name of the subject (see the module's notes).
    #[must_use]
    pub fn name(&self) -> String {
        let mut n = format!("station-{}", self.station_id);
        for i in &self.intersections {
            let _ = write!(n, ".intersection-{i}");
        }
        n
    }

    /// The station and intersections of a ticket's name; `None` if the
    /// name is not a lot ticket's.
    #[must_use]
    pub fn parse_name(name: &str) -> Option<(u32, Vec<u16>)> {
        let mut labels = name.split('.');
        let station = labels.next()?.strip_prefix("station-")?.parse().ok()?;
        let intersections = labels
            .map(|l| l.strip_prefix("intersection-")?.parse().ok())
            .collect::<Option<Vec<u16>>>()?;
        Some((station, intersections))
    }
}

/// A certificate's facts, read and checked for form (not yet for trust).
#[derive(Debug, Clone, PartialEq)]
pub struct Ticket {
    /// Its `HashedId8`.
    pub id: [u8; 8],
    /// The digest of its issuer; `None` if it signs itself.
    pub issuer: Option<[u8; 8]>,
    pub name: String,
    /// Its validity, Unix seconds.
    pub start_s: f64,
    pub end_s: f64,
    /// Its application permissions (empty for a root).
    pub psids: Vec<u64>,
    /// Whether it may issue certificates.
    pub issues: bool,
    pub key: VerifyingKey,
}

impl Ticket {
    /// The station and intersections it speaks for (lot tickets only).
    #[must_use]
    pub fn speaks_for(&self) -> Option<(u32, Vec<u16>)> {
        Subject::parse_name(&self.name)
    }

    /// Whether it is valid at `t_s` (Unix seconds).
    #[must_use]
    pub fn valid_at(&self, t_s: f64) -> bool {
        self.start_s <= t_s && t_s <= self.end_s
    }

    /// One line for people: its digest, name, validity and PSIDs.
    #[must_use]
    pub fn summary(&self) -> String {
        let psids: Vec<String> = self
            .psids
            .iter()
            .map(|p| format!("{p} ({})", super::psid_name(*p)))
            .collect();
        format!(
            "{} \"{}\" issued by {}, valid {} to {}{}{}",
            super::hex(&self.id),
            self.name,
            self.issuer
                .map_or_else(|| "itself".to_owned(), |i| super::hex(&i)),
            crate::time::utc(self.start_s),
            crate::time::utc(self.end_s),
            if psids.is_empty() {
                String::new()
            } else {
                format!(", may sign {}", psids.join(", "))
            },
            if self.issues {
                ", may issue certificates"
            } else {
                ""
            },
        )
    }
}

/// A key and its certificate: the root (which issues tickets) or an RSU's
/// ticket (which signs the broadcast).
#[derive(Clone)]
pub struct Credential {
    key: super::Key,
    cert: d2::Certificate,
    coer: Vec<u8>,
    facts: Ticket,
}

impl std::fmt::Debug for Credential {
    /// The certificate only: a credential is never printed with its key.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Credential")
            .field("certificate", &self.facts.summary())
            .finish_non_exhaustive()
    }
}

fn asn(what: &'static str) -> impl Fn(String) -> V2xError {
    move |why| V2xError::Asn { what, why }
}

/// A certificate's COER.
pub fn encode(cert: &d2::Certificate) -> Result<Vec<u8>, V2xError> {
    rasn::coer::encode(cert).map_err(|e| asn("IEEE 1609.2 certificate")(e.to_string()))
}

/// A certificate from its COER.
pub fn decode(coer: &[u8]) -> Result<d2::Certificate, V2xError> {
    rasn::coer::decode(coer).map_err(|e| asn("IEEE 1609.2 certificate")(e.to_string()))
}

fn validity(start_s: f64, hours: u16) -> bt::ValidityPeriod {
    bt::ValidityPeriod {
        start: bt::Time32(super::time32(start_s)),
        duration: bt::Duration::Hours(hours),
    }
}

fn duration_s(d: &bt::Duration) -> f64 {
    match *d {
        bt::Duration::Microseconds(n) => f64::from(n) / 1e6,
        bt::Duration::Milliseconds(n) => f64::from(n) / 1e3,
        bt::Duration::Seconds(n) => f64::from(n),
        bt::Duration::Minutes(n) => f64::from(n) * 60.0,
        bt::Duration::Hours(n) => f64::from(n) * 3600.0,
        bt::Duration::SixtyHours(n) => f64::from(n) * 216_000.0,
        bt::Duration::Years(n) => f64::from(n) * 31_556_952.0,
    }
}

fn bad(why: impl Into<String>) -> V2xError {
    V2xError::Content(why.into())
}

/// The unsigned part of a certificate.
fn to_be_signed(
    name: &str,
    period: bt::ValidityPeriod,
    psids: &[u64],
    issues: bool,
    key: &VerifyingKey,
) -> Result<d2::ToBeSignedCertificate, V2xError> {
    let app = (!psids.is_empty()).then(|| {
        bt::SequenceOfPsidSsp(
            psids
                .iter()
                .map(|p| bt::PsidSsp {
                    psid: bt::Psid((*p).into()),
                    ssp: None,
                })
                .collect(),
        )
    });
    let issue = issues.then(|| {
        d2::SequenceOfPsidGroupPermissions(vec![d2::PsidGroupPermissions::builder()
            .subject_permissions(d2::SubjectPermissions::All(()))
            .build()])
    });
    d2::ToBeSignedCertificate::builder()
        .id(d2::CertificateId::Name(bt::Hostname(name.to_owned())))
        .craca_id(bt::HashedId3(FixedOctetString::new([0; 3])))
        .crl_series(bt::CrlSeries(0))
        .validity_period(period)
        .maybe_app_permissions(app)
        .maybe_cert_issue_permissions(issue)
        .verify_key_indicator(d2::VerificationKeyIndicator::VerificationKey(
            bt::PublicVerificationKey::EcdsaNistP256(super::curve_point(key)),
        ))
        .build()
        .map_err(|e| bad(format!("a certificate's content: {e}")))
}

fn sign_certificate(
    tbs: d2::ToBeSignedCertificate,
    issuer: d2::IssuerIdentifier,
    issuer_key: &super::Key,
    issuer_coer: &[u8],
) -> Result<d2::Certificate, V2xError> {
    let tbs_coer =
        rasn::coer::encode(&tbs).map_err(|e| asn("IEEE 1609.2 certificate")(e.to_string()))?;
    let signature = issuer_key.sign_deterministic(&tbs_coer, issuer_coer);
    let base = d2::CertificateBase::builder()
        .r#type(d2::CertificateType::Explicit)
        .issuer(issuer)
        .to_be_signed(tbs)
        .signature(signature)
        .build();
    d2::ExplicitCertificate::new(base)
        .map(Into::into)
        .map_err(|e| bad(format!("an explicit certificate: {e}")))
}

impl Credential {
    /// A lot's root: `key`'s self-signed certificate named `name`, valid
    /// `hours` from `start_s` (Unix seconds), that may issue tickets.
    pub fn root(name: &str, key: SigningKey, start_s: f64, hours: u16) -> Result<Self, V2xError> {
        let key = super::Key::new(key)?;
        let tbs = to_be_signed(
            name,
            validity(start_s, hours),
            &[],
            true,
            key.verifying_key(),
        )?;
        let cert = sign_certificate(
            tbs,
            d2::IssuerIdentifier::VSelf(bt::HashAlgorithm::Sha256),
            &key,
            &[],
        )?;
        Self::with_key(key, cert)
    }

    /// An authorization ticket for `subject`, held by `key`, issued by
    /// this root, valid `hours` from `start_s`. Refused if this is no
    /// root, or if the ticket would outlive it.
    pub fn issue(
        &self,
        subject: &Subject,
        key: SigningKey,
        start_s: f64,
        hours: u16,
    ) -> Result<Self, V2xError> {
        if !self.facts.issues {
            return Err(bad(format!(
                "{} may not issue certificates",
                self.facts.name
            )));
        }
        let period = validity(start_s, hours);
        let end_s = super::unix_s_of_time32(period.start.0) + duration_s(&period.duration);
        if start_s < self.facts.start_s || end_s > self.facts.end_s {
            return Err(bad(format!(
                "a ticket valid {} to {} outside its root's {} to {}",
                crate::time::utc(start_s),
                crate::time::utc(end_s),
                crate::time::utc(self.facts.start_s),
                crate::time::utc(self.facts.end_s)
            )));
        }
        let tbs = to_be_signed(
            &subject.name(),
            period,
            &subject.psids,
            false,
            key.verifying_key(),
        )?;
        let issuer = d2::IssuerIdentifier::Sha256AndDigest(bt::HashedId8(FixedOctetString::new(
            self.facts.id,
        )));
        let cert = sign_certificate(tbs, issuer, &self.key, &self.coer)?;
        Self::new(key, cert)
    }

    /// A key and the certificate it belongs to (as read from files):
    /// refused if the certificate's key is another.
    pub fn new(key: SigningKey, cert: d2::Certificate) -> Result<Self, V2xError> {
        Self::with_key(super::Key::new(key)?, cert)
    }

    fn with_key(key: super::Key, cert: d2::Certificate) -> Result<Self, V2xError> {
        let coer = encode(&cert)?;
        let facts = read(&cert, &coer)?;
        if facts.key != *key.verifying_key() {
            return Err(bad(format!(
                "the key is not the one certificate {} certifies",
                super::hex(&facts.id)
            )));
        }
        Ok(Self {
            key,
            cert,
            coer,
            facts,
        })
    }

    #[must_use]
    pub fn certificate(&self) -> &d2::Certificate {
        &self.cert
    }

    /// The certificate's COER (what its digest is of, and what a file holds).
    #[must_use]
    pub fn coer(&self) -> &[u8] {
        &self.coer
    }

    #[must_use]
    pub fn facts(&self) -> &Ticket {
        &self.facts
    }

    /// Its secret scalar, for its key file only.
    #[must_use]
    pub fn secret_bytes(&self) -> [u8; 32] {
        self.key.secret_bytes()
    }

    pub(super) fn key(&self) -> &super::Key {
        &self.key
    }
}

/// A certificate's facts; refused if it is not an explicit P-256
/// certificate with SHA-256 digests.
pub fn read(cert: &d2::Certificate, coer: &[u8]) -> Result<Ticket, V2xError> {
    if !cert.is_explicit() {
        return Err(bad("an implicit certificate (this lot uses explicit ones)"));
    }
    let issuer = match &cert.issuer {
        d2::IssuerIdentifier::VSelf(bt::HashAlgorithm::Sha256) => None,
        d2::IssuerIdentifier::Sha256AndDigest(id) => Some(***id),
        other => return Err(bad(format!("an issuer of another hash: {other:?}"))),
    };
    let tbs = &cert.to_be_signed;
    let key = match &tbs.verify_key_indicator {
        d2::VerificationKeyIndicator::VerificationKey(
            bt::PublicVerificationKey::EcdsaNistP256(p),
        ) => super::public_key(p).ok_or_else(|| bad("a verification key off the curve"))?,
        _ => return Err(bad("a verification key that is not NIST P-256")),
    };
    let name = match &tbs.id {
        d2::CertificateId::Name(n) => n.0.clone(),
        _ => String::new(),
    };
    let psids = tbs
        .app_permissions
        .as_ref()
        .map(|a| {
            a.0.iter()
                .filter_map(|p| u64::try_from(&p.psid.0).ok())
                .collect()
        })
        .unwrap_or_default();
    let start_s = super::unix_s_of_time32(tbs.validity_period.start.0);
    Ok(Ticket {
        id: super::hashed_id8(coer),
        issuer,
        name,
        start_s,
        end_s: start_s + duration_s(&tbs.validity_period.duration),
        psids,
        issues: tbs.cert_issue_permissions.is_some(),
        key,
    })
}

/// Whether `cert`'s signature is `issuer`'s (whose COER is `issuer_coer`;
/// empty with `issuer_key` its own for a self-signed one).
#[must_use]
pub fn signed_by(cert: &d2::Certificate, issuer_key: &VerifyingKey, issuer_coer: &[u8]) -> bool {
    let Some(sig) = cert.signature.as_ref().and_then(super::p256_signature) else {
        return false;
    };
    rasn::coer::encode(&cert.to_be_signed)
        .is_ok_and(|tbs| super::verify(issuer_key, &sig, &tbs, issuer_coer))
}

/// The examples' lot: a root and a ticket of fixed keys (station 1,
/// intersection 1, SPATEM and MAPEM), valid 2026 to 2027. Its keys are
/// public: it is for lessons, seeds and fuzzing, never for a lot.
#[must_use]
pub fn example_lot() -> (Credential, Credential) {
    const START: f64 = 1_767_225_600.0; // 2026-01-01
    let key = |b| super::key_from_bytes(&[b; 32]).unwrap_or_else(|| unreachable!());
    let root = Credential::root("lot-root.example", key(1), START, 24 * 730)
        .unwrap_or_else(|e| unreachable!("{e}"));
    let subject = Subject {
        station_id: 1,
        intersections: vec![1],
        psids: vec![super::PSID_SPATEM, super::PSID_MAPEM],
    };
    let ticket = root
        .issue(&subject, key(2), START, 24 * 700)
        .unwrap_or_else(|e| unreachable!("{e}"));
    (root, ticket)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const START: f64 = 1_797_604_927.0;

    pub(crate) fn lot() -> (Credential, Credential) {
        let root = Credential::root(
            "lot-root.campus-lot",
            crate::security::key_from_bytes(&[1; 32]).unwrap(),
            START - 3600.0,
            24 * 365,
        )
        .unwrap();
        let subject = Subject {
            station_id: 4242,
            intersections: vec![1],
            psids: vec![137, 138],
        };
        let ticket = root
            .issue(
                &subject,
                crate::security::key_from_bytes(&[2; 32]).unwrap(),
                START - 60.0,
                24,
            )
            .unwrap();
        (root, ticket)
    }

    #[test]
    fn a_root_signs_itself_and_its_ticket() {
        let (root, ticket) = lot();
        let r = root.facts();
        assert_eq!(r.issuer, None);
        assert!(r.issues && r.psids.is_empty());
        assert!(signed_by(root.certificate(), &r.key, &[]));
        let t = ticket.facts();
        assert_eq!(t.issuer, Some(r.id));
        assert_eq!(t.psids, [137, 138]);
        assert_eq!(t.speaks_for(), Some((4242, vec![1])));
        assert!(t.valid_at(START) && !t.valid_at(START + 2.0 * 86_400.0));
        assert!(signed_by(ticket.certificate(), &r.key, root.coer()));
        // Not by itself, nor by the root without its certificate's bytes.
        assert!(!signed_by(ticket.certificate(), &t.key, &[]));
        assert!(!signed_by(ticket.certificate(), &r.key, &[]));
    }

    #[test]
    fn certificates_round_trip_through_coer_byte_for_byte() {
        let (root, ticket) = lot();
        for c in [&root, &ticket] {
            let back = decode(c.coer()).unwrap();
            assert_eq!(&back, c.certificate());
            assert_eq!(encode(&back).unwrap(), c.coer());
        }
    }

    #[test]
    fn a_ticket_never_outlives_its_root_nor_is_issued_by_a_ticket() {
        let (root, ticket) = lot();
        let s = Subject {
            station_id: 1,
            intersections: vec![1],
            psids: vec![137],
        };
        let k = || crate::security::key_from_bytes(&[3; 32]).unwrap();
        let long = root.issue(&s, k(), START, u16::MAX).unwrap_err();
        assert!(long.to_string().contains("outside its root's"), "{long}");
        let by_ticket = ticket.issue(&s, k(), START, 1).unwrap_err();
        assert!(
            by_ticket.to_string().contains("may not issue"),
            "{by_ticket}"
        );
        let wrong_key = Credential::new(k(), ticket.certificate().clone()).unwrap_err();
        assert!(wrong_key.to_string().contains("not the one"), "{wrong_key}");
    }

    #[test]
    fn names_say_station_and_intersections() {
        let s = Subject {
            station_id: 7,
            intersections: vec![1, 2],
            psids: vec![],
        };
        assert_eq!(s.name(), "station-7.intersection-1.intersection-2");
        assert_eq!(Subject::parse_name(&s.name()), Some((7, vec![1, 2])));
        for bad in ["", "lot-root", "station-x", "station-1.crossing-2"] {
            assert_eq!(Subject::parse_name(bad), None, "{bad}");
        }
    }
}
