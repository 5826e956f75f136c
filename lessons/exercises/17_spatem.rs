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
//! Fill in `made_at_ms` and `read_approach`, then `station lesson run 17`.

use lessons::spatem::{MovementPhaseState, SPATEM};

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

// ANCHOR: exercise
/// When `msg` was made, in milliseconds within the hour: from its first
/// intersection's `moy` (minute of the year) and `timeStamp`
/// (milliseconds within that minute). `None` without either.
#[must_use]
pub fn made_at_ms(msg: &SPATEM) -> Option<u64> {
    // TODO: the first of msg.spat.intersections.0; its moy and time_stamp
    //   (each an Option of a wrapper: `.as_ref()?.0`). The minute within the
    //   hour is moy % 60.
    todo!()
}

/// `approach`'s light in `msg`, and how long it lasts from when the
/// message was made, s (the safe side). `None` if no signal group of
/// `msg` is named `approach`, or its state has no timing or an end that is
/// not a time (a mark of 36000 or more).
#[must_use]
pub fn read_approach(msg: &SPATEM, approach: &str) -> Option<(Light, f64)> {
    // TODO: find the movement state named `approach` in any intersection;
    //   its first event is the state now. Green (protected or permissive
    //   movement allowed) ends at minEndTime, anything else at maxEndTime
    //   (or minEndTime). A mark is tenths: mark · 100 ms within the hour;
    //   the time left wraps at the hour.
    let _ = (msg, approach, MovementPhaseState::dark, HOUR_MS);
    todo!()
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
}
