//! Lesson 17's secured part: `first_check` on the capture's SPATEMs,
//! secured as the RSU sends them, and on what a forger could send in
//! their place (another PSID, no generation time, unsigned data, no
//! certificate), at each edge of the time window, knowing the ticket or
//! not, after each last generation time.

use lessons::spatem::{Ieee1609Dot2Content, Ieee1609Dot2Data, SignerIdentifier};

use super::{v, Draw};
use crate::lesson_cmd::differential::Case;

/// The lesson's window, µs (the exercise's `MAX_AGE_US`, `MAX_AHEAD_US`).
const MAX_AGE_US: u64 = 2_000_000;
const MAX_AHEAD_US: u64 = 250_000;

fn generation(d: &Ieee1609Dot2Data) -> Option<u64> {
    match &d.content {
        Ieee1609Dot2Content::SignedData(s) => {
            s.tbs_data.header_info.generation_time.as_ref().map(|t| t.0)
        }
        _ => None,
    }
}

/// `datagram` with its signed data changed by `f`.
fn changed(
    datagram: &[u8],
    what: &str,
    f: impl FnOnce(&mut Ieee1609Dot2Data),
) -> Option<(String, Vec<u8>)> {
    let mut d = lessons::spatem::secured(datagram)?;
    f(&mut d);
    Some((
        what.to_owned(),
        lessons::spatem::with_security(datagram, &d)?,
    ))
}

fn signed(d: &mut Ieee1609Dot2Data, f: impl FnOnce(&mut lessons::spatem::SignedData)) {
    if let Ieee1609Dot2Content::SignedData(s) = &mut d.content {
        f(s);
    }
}

/// What a forger could send instead of `datagram`.
fn forgeries(datagram: &[u8], d: &mut Draw) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for psid in [138u64, 36, 0, 136, 139, u64::MAX, d.below(1 << 20) as u64] {
        out.extend(changed(
            datagram,
            &format!("a packet under PSID {psid}"),
            |x| {
                signed(x, |s| {
                    s.tbs_data.header_info.psid = lessons::spatem::Psid(psid.into());
                });
            },
        ));
    }
    out.extend(changed(datagram, "a packet with no generation time", |x| {
        signed(x, |s| s.tbs_data.header_info.generation_time = None);
    }));
    out.extend(changed(datagram, "unsecured data", |x| {
        x.content =
            Ieee1609Dot2Content::UnsecuredData(lessons::spatem::Opaque(vec![0x20, 0x50].into()));
    }));
    out.extend(changed(datagram, "a packet signed by \"self\"", |x| {
        signed(x, |s| s.signer = SignerIdentifier::SelfSigned(()));
    }));
    out.extend(changed(
        datagram,
        "a packet signed by no certificate",
        |x| {
            signed(x, |s| {
                s.signer =
                    SignerIdentifier::Certificate(lessons::spatem::SequenceOfCertificate(vec![]));
            });
        },
    ));
    let other: [u8; 8] = std::array::from_fn(|_| d.below(256) as u8);
    out.extend(changed(
        datagram,
        "a packet signed by another digest",
        |x| {
            signed(x, |s| {
                s.signer = SignerIdentifier::Digest(lessons::spatem::HashedId8(
                    lessons::spatem::FixedOctetString::new(other),
                ));
            });
        },
    ));
    out
}

/// `first_check` on `datagram` (`what`) at each edge of the window, with
/// each kind of knowledge and last generation time.
fn calls(datagram: &[u8], what: &str, d: &mut Draw) -> Vec<Case> {
    let ticket = lessons::spatem::ticket_digest().to_vec();
    let other = vec![9u8; 8];
    let g = lessons::spatem::secured(datagram)
        .and_then(|x| generation(&x))
        .unwrap_or(1);
    let nows = [
        g,
        g + 1,
        g + MAX_AGE_US,
        g + MAX_AGE_US + 1,
        g.saturating_sub(MAX_AHEAD_US),
        g.saturating_sub(MAX_AHEAD_US + 1),
        0,
        u64::MAX,
        g + d.below(4_000_000) as u64,
    ];
    let knowns = [
        vec![],
        vec![ticket.clone()],
        vec![other.clone()],
        vec![other, ticket],
    ];
    let lasts = [
        None,
        Some(g - 1),
        Some(g),
        Some(g + 1),
        Some(0),
        Some(u64::MAX),
    ];
    let mut out = Vec::new();
    for now in nows {
        for known in &knowns {
            let last = lasts[d.below(lasts.len())];
            out.push(call(datagram, what, now, known, last));
        }
    }
    for last in lasts {
        out.push(call(datagram, what, g + 40_000, &knowns[1], last));
    }
    out
}

fn call(datagram: &[u8], what: &str, now: u64, known: &[Vec<u8>], last: Option<u64>) -> Case {
    Case::call(
        "first_check",
        vec![v(&datagram.to_vec()), v(&now), v(&known.to_vec()), v(&last)],
        format!(
            "first_check(&{what}, now {now}, {} known, last {last:?})",
            known.len()
        ),
    )
}

pub fn first_check(d: &mut Draw) -> Vec<Case> {
    let all = lessons::spatem::secured_spatems();
    let mut cases = Vec::new();
    for k in [0, 1, d.below(all.len())] {
        let Some(datagram) = all.get(k) else { continue };
        let naming = if k == 0 {
            "its ticket"
        } else {
            "its ticket's digest"
        };
        cases.extend(calls(
            datagram,
            &format!("secured SPATEM {k} (signed with {naming})"),
            d,
        ));
        for (what, f) in forgeries(datagram, d) {
            cases.extend(calls(&f, &format!("{what} (from SPATEM {k})"), d));
        }
    }
    cases
}
