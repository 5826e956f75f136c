//! Lesson 17: reading a SPATEM, the standard's SPaT.
//!
//! A real roadside unit does not speak ROS: it broadcasts SPATEM (ETSI TS
//! 103 301; the same SPAT as SAE J2735), one radio frame for every car.
//! `station v2x capture` records our RSU's (`rsu --v2x`), and `tshark -r
//! FILE -V` shows one as this tree:
//!
//! ```text
//! SPATEM
//!   header: protocolVersion 2, messageID spatem (4), stationID 1
//!   spat.intersections[0]
//!     moy: 505019          minute of the year (UTC)
//!     timeStamp: 52350     milliseconds within that minute
//!     states[i]                       one per signal group (approach)
//!       movementName: "northbound"
//!       signalGroup: 1
//!       state-time-speed[0]           the state now
//!         eventState: protected-Movement-Allowed (6)
//!         timing.minEndTime: 3  (00:00.3)   earliest end, a time mark
//!         timing.maxEndTime: 4  (00:00.4)   latest end
//!       state-time-speed[1], [2]      the states after it
//! ```
//!
//! A **time mark** is tenths of a second within the hour (0 to 35999):
//! not "in 5 s" but "at 42 min 7.3 s past the hour", so the time a message
//! spends on the way does not shift it. The time left is the mark minus
//! the time the message was made, within the hour: it wraps at the top of
//! the hour (a mark of 3 seen at 59 min 58 s is 5.3 s away, not −3595 s).
//!
//! A car reads the safe side: a green ends at its earliest (`minEndTime`),
//! a red at its latest (`maxEndTime`, or `minEndTime` where it is absent).
//!
//! In Rust (`c-its-parser`'s types): lists are `.0` of their wrapper
//! (`msg.spat.intersections.0`, `i.states.0`, `m.state_time_speed.0`),
//! numbers too (`i.moy` is `Option<MinuteOfTheYear>`, its value `.0`), and
//! a name is `m.movement_name` (`Option<DescriptiveName>`, its text
//! `n.0.to_string()`).
//!
//! **Secured.** A car believes a SPATEM only when its RSU signed it:
//! IEEE 1609.2 signed data (ETSI TS 103 097) inside a secured
//! GeoNetworking packet. `tshark -V` shows the layer above the SPATEM:
//!
//! ```text
//! Ieee1609Dot2Data
//!   content: signedData
//!     hashId: sha256
//!     tbsData                       what the signature covers
//!       payload.data: unsecuredData the SPATEM (and its GN and BTP headers)
//!       headerInfo
//!         psid: 137                 the SPATEM's application (MAPEM: 138)
//!         generationTime: ...       µs since 2004 (TAI), the RSU's clock
//!     signer: digest 9cd48ab00499e320   its ticket, by HashedId8
//!             (or certificate: the whole ticket, once a second)
//!     signature: ecdsaNistP256Signature
//! ```
//!
//! Checking a signature costs a car hundreds of microseconds; a forger
//! can send thousands a second. So a car reads the header first and
//! refuses what it can for free: not signed, not a SPATEM, too old or
//! from the future, a replay, a signer it cannot know. `first_check`
//! decides what comes next.
//!
//! Fill in `made_at_ms`, `read_approach` and `first_check`, then `station
//! lesson run 17`.

use lessons::spatem::{Ieee1609Dot2Content, Ieee1609Dot2Data, MovementPhaseState, SPATEM};

/// A light as a car must treat it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Light {
    /// A movement allowed (protected or permissive).
    Green,
    /// Anything else: stop.
    Red,
}

/// Milliseconds in an hour.
pub const HOUR_MS: u64 = 3_600_000;

/// PSIDs (ITS-AIDs): the SPATEM's, which a car reads, and the MAPEM's.
pub const PSID_SPATEM: u64 = 137;
pub const PSID_MAPEM: u64 = 138;
/// Generated longer ago than this is stale, µs (as `rsu::auth::MAX_AGE_S`).
pub const MAX_AGE_US: u64 = 2_000_000;
/// Generated further ahead of the car's clock than this is from the
/// future, µs.
pub const MAX_AHEAD_US: u64 = 250_000;

/// What a car does with a secured SPATEM once it has read its header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Next {
    /// Check the signature, with the ticket it knows by the signer's digest.
    VerifySignature,
    /// Check the certificate the packet carries against the root first.
    CheckCertificate,
    /// Not a SPATEM (a MAPEM): not for a car's light, no work at all.
    PassOver,
    /// Refused before any signature work.
    Refuse(Cheap),
}

/// The refusals that cost no curve arithmetic, in the order a car checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cheap {
    /// Its content is not signed data.
    NotSigned,
    /// A PSID that is neither the SPATEM's nor the MAPEM's.
    OtherPsid,
    /// No generation time in its header.
    NoTime,
    /// Generated more than `MAX_AGE_US` before the car's clock.
    Stale,
    /// Generated more than `MAX_AHEAD_US` after it.
    Future,
    /// Generated no later than the last the car took from this signer.
    Replayed,
    /// Signed by a digest it does not know, or by no certificate ("self").
    UnknownSigner,
}

// ANCHOR: exercise
/// When `msg` was made, in milliseconds within the hour: from its first
/// intersection's `moy` (minute of the year) and `timeStamp`
/// (milliseconds within that minute). `None` without either.
#[must_use]
pub fn made_at_ms(msg: &SPATEM) -> Option<u64> {
    let i = msg.spat.intersections.0.first()?;
    let minute = u64::from(i.moy.as_ref()?.0);
    let ms = u64::from(i.time_stamp.as_ref()?.0);
    Some((minute % 60) * 60_000 + ms)
}

/// `approach`'s light in `msg`, and how long it lasts from when the
/// message was made, s (the safe side). `None` if no signal group of
/// `msg` is named `approach`, or its state has no timing or an end that is
/// not a time (a mark of 36000 or more).
#[must_use]
pub fn read_approach(msg: &SPATEM, approach: &str) -> Option<(Light, f64)> {
    let made = made_at_ms(msg)?;
    let group = msg
        .spat
        .intersections
        .0
        .iter()
        .flat_map(|i| &i.states.0)
        .find(|m| m.movement_name.as_ref().is_some_and(|n| n.0.to_string() == approach))?;
    let now = group.state_time_speed.0.first()?;
    let timing = now.timing.as_ref()?;
    let light = match now.event_state {
        MovementPhaseState::protected_Movement_Allowed
        | MovementPhaseState::permissive_Movement_Allowed => Light::Green,
        _ => Light::Red,
    };
    let end = match light {
        Light::Green => timing.min_end_time.0,
        Light::Red => timing.max_end_time.as_ref().map_or(timing.min_end_time.0, |m| m.0),
    };
    if end >= 36_000 {
        return None;
    }
    let left_ms = (u64::from(end) * 100 + HOUR_MS - made) % HOUR_MS;
    Some((light, left_ms as f64 / 1000.0))
}
/// What a car does next with the secured SPATEM `data` (its IEEE 1609.2
/// data), at `now_us` on its clock (Time64: µs), knowing the tickets
/// `known` (their digests) and the last generation time it took from this
/// signer, `last_us`. In order: signed data at all, its PSID, its
/// generation time (present, not stale, not future), not a replay, then
/// its signer: a known digest, or a certificate (known or to be checked).
#[must_use]
pub fn first_check(
    data: &Ieee1609Dot2Data,
    now_us: u64,
    known: &[[u8; 8]],
    last_us: Option<u64>,
) -> Next {
    let Ieee1609Dot2Content::SignedData(signed) = &data.content else {
        return Next::Refuse(Cheap::NotSigned);
    };
    let h = &signed.tbs_data.header_info;
    match u64::try_from(&h.psid.0) {
        Ok(PSID_SPATEM) => {}
        Ok(PSID_MAPEM) => return Next::PassOver,
        _ => return Next::Refuse(Cheap::OtherPsid),
    }
    let Some(g) = h.generation_time.as_ref().map(|t| t.0) else {
        return Next::Refuse(Cheap::NoTime);
    };
    if now_us.saturating_sub(g) > MAX_AGE_US {
        return Next::Refuse(Cheap::Stale);
    }
    if g.saturating_sub(now_us) > MAX_AHEAD_US {
        return Next::Refuse(Cheap::Future);
    }
    if last_us.is_some_and(|last| g <= last) {
        return Next::Refuse(Cheap::Replayed);
    }
    use lessons::spatem::SignerIdentifier;
    match &signed.signer {
        SignerIdentifier::Digest(d) if known.contains(&*d.0) => Next::VerifySignature,
        SignerIdentifier::Certificate(certs) => match certs.0.first().and_then(lessons::spatem::digest) {
            Some(id) if known.contains(&id) => Next::VerifySignature,
            Some(_) => Next::CheckCertificate,
            None => Next::Refuse(Cheap::UnknownSigner),
        },
        _ => Next::Refuse(Cheap::UnknownSigner),
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these with a SPATEM's UPER bytes.
    lessons::subject::serve(|name, call| match name {
        "made_at_ms" => call.answer(|(msg,): (Vec<u8>,)| {
            lessons::spatem::decode(&msg).map(|m| made_at_ms(&m))
        }),
        "read_approach" => call.answer(|(msg, approach): (Vec<u8>, String)| {
            lessons::spatem::decode(&msg)
                .map(|m| read_approach(&m, &approach).map(|(l, s)| (format!("{l:?}"), s)))
        }),
        "first_check" => call.answer(
            |(d, now_us, known, last): (Vec<u8>, u64, Vec<Vec<u8>>, Option<u64>)| {
                let known: Vec<[u8; 8]> = known
                    .iter()
                    .filter_map(|k| <[u8; 8]>::try_from(k.as_slice()).ok())
                    .collect();
                lessons::spatem::secured(&d)
                    .map(|data| format!("{:?}", first_check(&data, now_us, &known, last)))
            },
        ),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use lessons::spatem::{spatems, START_S};

    #[test]
    fn a_message_is_made_at_its_minute_and_millisecond() {
        let frames = spatems();
        let first = &frames[0].msg;
        let want = ((START_S % 3600.0) * 1000.0).floor() as u64;
        let got = made_at_ms(first);
        assert_eq!(
            got,
            Some(want),
            "the first SPATEM was made at 59 min 52.350 s past the hour ({want} ms); got {got:?}: (moy % 60) minutes of 60 000 ms, plus timeStamp"
        );
        let mut none = first.clone();
        none.spat.intersections.0[0].moy = None;
        assert_eq!(made_at_ms(&none), None, "without moy there is no time: None");
    }

    #[test]
    fn every_approach_reads_as_the_light_was_on_the_safe_side() {
        let frames = spatems();
        assert!(frames.len() > 40, "the capture holds {} SPATEMs", frames.len());
        for (k, f) in frames.iter().enumerate() {
            for (name, green, left) in &f.light {
                let got = read_approach(&f.msg, name);
                let Some((light, read_left)) = got else {
                    panic!("SPATEM {k}: {name} not read (got None): find the movement state whose movementName is {name:?}");
                };
                let want = if *green { Light::Green } else { Light::Red };
                assert_eq!(light, want, "SPATEM {k}: {name} was {want:?}, read {light:?}: look at its first event's eventState");
                let ok = if *green {
                    read_left <= left + 1e-3 && read_left > left - 0.101
                } else {
                    read_left >= left - 1e-3 && read_left < left + 0.101
                };
                assert!(
                    ok,
                    "SPATEM {k}: {name} ({want:?}) had {left:.3} s left, read {read_left:.3} s: a green ends at minEndTime, a red at maxEndTime, counted from made_at_ms within the hour"
                );
            }
        }
    }

    #[test]
    fn time_left_wraps_at_the_top_of_the_hour() {
        // The capture starts 7.65 s before the hour: its first green ends
        // after it, at a small mark.
        let f = &spatems()[0];
        let (name, _, left) = f.light.iter().find(|(_, g, _)| *g).expect("a green approach");
        let got = read_approach(&f.msg, name).map(|(_, s)| s);
        assert!(
            got.is_some_and(|s| s > 0.0 && (s - left).abs() < 0.11),
            "{name}'s green ends {left:.2} s later, past the top of the hour; read {got:?}: add an hour before taking the remainder"
        );
    }

    #[test]
    fn an_approach_that_is_not_there_is_none() {
        let f = &spatems()[0];
        assert_eq!(read_approach(&f.msg, "westbound"), None, "no signal group is named westbound");
        let mut untimed = f.msg.clone();
        for m in &mut untimed.spat.intersections.0[0].states.0 {
            for e in &mut m.state_time_speed.0 {
                e.timing = None;
            }
        }
        let (name, _, _) = &f.light[0];
        assert_eq!(read_approach(&untimed, name), None, "a state with no timing holds: None");
        // A leap second (36000) or an unknown end (36001) is no time.
        for mark in [36_000, 36_001] {
            let mut leap = f.msg.clone();
            for m in &mut leap.spat.intersections.0[0].states.0 {
                if let Some(t) = &mut m.state_time_speed.0[0].timing {
                    t.min_end_time.0 = mark;
                    if let Some(max) = &mut t.max_end_time {
                        max.0 = mark;
                    }
                }
            }
            for (name, _, _) in &f.light {
                let got = read_approach(&leap, name);
                assert_eq!(got, None, "{name} ends at mark {mark}, which is not a time: expected None, got {got:?}");
            }
        }
    }
    /// The capture, secured: its first SPATEM carries the ticket, the
    /// others its digest. `t` µs after the first was generated.
    fn secured_at(k: usize) -> (Ieee1609Dot2Data, u64) {
        let d = &lessons::spatem::secured_spatems()[k];
        let data = lessons::spatem::secured(d).expect("a secured SPATEM");
        let g = ((START_S + 1.3 * k as f64 + 5.0 - 1_072_915_200.0) * 1e6).round() as u64;
        (data, g)
    }

    #[test]
    fn a_fresh_spatem_from_a_known_ticket_goes_on_to_its_signature() {
        let ticket = lessons::spatem::ticket_digest();
        let (first, g) = secured_at(0);
        let got = first_check(&first, g + 40_000, &[], None);
        assert_eq!(got, Next::CheckCertificate, "the first carries the ticket itself, not known yet: check it against the root");
        let got = first_check(&first, g + 40_000, &[ticket], None);
        assert_eq!(got, Next::VerifySignature, "a carried certificate whose digest it knows: straight to the signature");
        let (next, g) = secured_at(1);
        let got = first_check(&next, g + 40_000, &[ticket], Some(g - 1_300_000));
        assert_eq!(got, Next::VerifySignature, "a known digest, fresh, after the last: its signature next");
        let got = first_check(&next, g + 40_000, &[], None);
        assert_eq!(got, Next::Refuse(Cheap::UnknownSigner), "a digest it has never seen names nobody it can check");
    }

    #[test]
    fn old_future_and_replayed_ones_are_refused_before_any_signature() {
        let ticket = [lessons::spatem::ticket_digest()];
        let (data, g) = secured_at(1);
        let cases = [
            (g + MAX_AGE_US, None, Next::VerifySignature, "exactly MAX_AGE_US old is still news"),
            (g + MAX_AGE_US + 1, None, Next::Refuse(Cheap::Stale), "a microsecond older is stale"),
            (g - MAX_AHEAD_US, None, Next::VerifySignature, "exactly MAX_AHEAD_US ahead is still taken"),
            (g - MAX_AHEAD_US - 1, None, Next::Refuse(Cheap::Future), "further ahead is from the future"),
            (g, Some(g), Next::Refuse(Cheap::Replayed), "the same generation time again is a replay"),
            (g, Some(g - 1), Next::VerifySignature, "a microsecond after the last is new"),
        ];
        for (now, last, want, why) in cases {
            let got = first_check(&data, now, &ticket, last);
            assert_eq!(got, want, "now {now}, last {last:?}: {why}");
        }
    }

    #[test]
    fn a_mapem_is_passed_over_and_unsigned_data_refused() {
        let (mut data, g) = secured_at(1);
        if let Ieee1609Dot2Content::SignedData(s) = &mut data.content {
            s.tbs_data.header_info.psid = lessons::spatem::Psid(PSID_MAPEM.into());
        }
        let got = first_check(&data, g, &[lessons::spatem::ticket_digest()], None);
        assert_eq!(got, Next::PassOver, "PSID 138 is a MAPEM: not a car's light");
        let unsigned = Ieee1609Dot2Data {
            protocol_version: 3,
            content: Ieee1609Dot2Content::UnsecuredData(lessons::spatem::Opaque(vec![1, 2].into())),
        };
        let got = first_check(&unsigned, g, &[], None);
        assert_eq!(got, Next::Refuse(Cheap::NotSigned), "unsecured data is nobody's word");
    }
}
