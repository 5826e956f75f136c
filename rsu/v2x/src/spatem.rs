//! SPATEM (ETSI TS 103 301; its SPAT is ISO TS 19091's, SAE J2735's) from
//! the light's snapshot, and what a car reads back from one.
//!
//! One `IntersectionState` per intersection of the course, one
//! `MovementState` per signal group there: its number (1-based, in the
//! course's order), its name (`movementName`), and three events, the
//! state now and the two after it. Each event's end is a time mark:
//! `minEndTime` rounded down, `maxEndTime` rounded up, `likelyTime` to the
//! nearest tenth. A car reads the safe side: a green ends at its earliest,
//! a red at its latest. The third event's end minus the first's is the
//! group's cycle.
//!
//! `revision` is the light's phase count modulo 128 (it changes exactly
//! when the lights do), and the status says fixed-time operation while the
//! plan repeats (an edit waiting for the boundary clears it) and manual
//! control in manual mode.

use c_its_parser::standards::cdd_2_2_1::etsi_its_cdd as cdd;
use c_its_parser::standards::dsrc_2_2_1::etsi_its_dsrc as dsrc;
use c_its_parser::standards::spatem_2_2_1::spatem_pdu_descriptions::SPATEM;
use rasn::types::{FixedBitString, Ia5String};

use crate::time::{self, Round};
use crate::V2xError;

/// `ItsPduHeader.protocolVersion` of TS 103 301 v2.
pub const PROTOCOL_VERSION: u8 = 2;
/// `ItsPduHeader.messageId` of a SPATEM.
pub const MESSAGE_ID: u8 = 4;
/// `IntersectionStatusObject` bits.
pub const STATUS_MANUAL: usize = 0;
pub const STATUS_FIXED_TIME: usize = 5;

/// A light's state, as the RSU's controller has them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightState {
    Red,
    Green,
    /// Flashing yellow: the fault display.
    Yellow,
    /// Lamps off.
    Dark,
}

/// One signal group's light at the snapshot's time, as the RSU's
/// controller says it.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupLight {
    pub name: String,
    pub state: LightState,
    /// `None` when the state holds (manual mode).
    pub time_left_s: Option<f64>,
    pub next_state: Option<LightState>,
    pub next_duration_s: Option<f64>,
}

/// The light at one instant (the RSU turns its SPaT snapshot into this).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Phases begun since the controller started.
    pub phase_count: u64,
    pub manual: bool,
    /// An edit waits for the next phase boundary.
    pub plan_pending: bool,
    /// The plan's cycle; `None` in manual mode.
    pub cycle_s: Option<f64>,
    pub groups: Vec<GroupLight>,
}

impl Snapshot {
    #[must_use]
    pub fn group(&self, name: &str) -> Option<&GroupLight> {
        self.groups.iter().find(|g| g.name == name)
    }
}

/// Who sends, and which intersections and signal groups are whose.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// `stationId` of the RSU.
    pub station_id: u32,
    /// Per intersection of the course: its id in the standard's messages
    /// (1, 2, ... in the course's order), its name and its signal groups'
    /// names.
    pub intersections: Vec<(u16, String, Vec<String>)>,
    /// Every signal group of the course, in order: its number is its
    /// index plus one.
    pub groups: Vec<String>,
}

impl Layout {
    /// The layout of `course`, sent as station `station_id`.
    #[must_use]
    pub fn of(course: &waypoints::Course, station_id: u32) -> Self {
        let groups = course.signal_groups();
        let intersections = course
            .intersections
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let mut names: Vec<String> = Vec::new();
                for a in &x.approaches {
                    if !names.contains(&a.signal_group) {
                        names.push(a.signal_group.clone());
                    }
                }
                (
                    u16::try_from(i + 1).unwrap_or(u16::MAX),
                    x.id.clone(),
                    names,
                )
            })
            .collect();
        Self {
            station_id,
            intersections,
            groups,
        }
    }

    /// The number of a signal group (1-based); `None` if it is not one.
    #[must_use]
    pub fn group_number(&self, name: &str) -> Option<u8> {
        let i = self.groups.iter().position(|g| g == name)?;
        u8::try_from(i + 1).ok()
    }
}

/// A name as the standard's `DescriptiveName` (IA5, 1 to 63 characters):
/// other characters become `?`, longer names are cut.
pub(crate) fn descriptive(name: &str) -> Option<dsrc::DescriptiveName> {
    let bytes: Vec<u8> = name
        .bytes()
        .take(63)
        .map(|b| {
            if b.is_ascii() && !b.is_ascii_control() {
                b
            } else {
                b'?'
            }
        })
        .collect();
    if bytes.is_empty() {
        return None;
    }
    Ia5String::from_iso646_bytes(&bytes)
        .ok()
        .map(dsrc::DescriptiveName)
}

pub(crate) fn header(message_id: u8, station_id: u32) -> cdd::ItsPduHeader {
    cdd::ItsPduHeader::new(
        cdd::OrdinalNumber1B(PROTOCOL_VERSION),
        cdd::MessageId(message_id),
        cdd::StationId(station_id),
    )
}

/// The standard's movement state for a light.
#[must_use]
pub fn event_state(s: LightState) -> dsrc::MovementPhaseState {
    match s {
        LightState::Green => dsrc::MovementPhaseState::protected_Movement_Allowed,
        LightState::Red => dsrc::MovementPhaseState::stop_And_Remain,
        // The fault display: flashing yellow.
        LightState::Yellow => dsrc::MovementPhaseState::caution_Conflicting_Traffic,
        LightState::Dark => dsrc::MovementPhaseState::dark,
    }
}

/// A light state for the standard's movement state, as a car must treat
/// it: any movement allowed is green, a clearance or a stop is red.
#[must_use]
pub fn light_of(s: dsrc::MovementPhaseState) -> LightState {
    use dsrc::MovementPhaseState as P;
    match s {
        P::permissive_Movement_Allowed | P::protected_Movement_Allowed => LightState::Green,
        P::caution_Conflicting_Traffic => LightState::Yellow,
        P::dark | P::unavailable => LightState::Dark,
        P::stop_Then_Proceed
        | P::stop_And_Remain
        | P::pre_Movement
        | P::permissive_clearance
        | P::protected_clearance => LightState::Red,
    }
}

fn timing(start_s: Option<f64>, end_s: f64) -> dsrc::TimeChangeDetails {
    dsrc::TimeChangeDetails::new(
        start_s.map(|s| dsrc::TimeMark(time::mark(s, Round::Nearest))),
        dsrc::TimeMark(time::mark(end_s, Round::Down)),
        Some(dsrc::TimeMark(time::mark(end_s, Round::Up))),
        Some(dsrc::TimeMark(time::mark(end_s, Round::Nearest))),
        None,
        None,
    )
}

fn event(state: LightState, timing: Option<dsrc::TimeChangeDetails>) -> dsrc::MovementEvent {
    dsrc::MovementEvent::new(event_state(state), timing, None, None)
}

/// The state now and, for a timed light, the two after it (a group's
/// lights alternate, its next-but-one state begins a cycle after this one).
fn events(g: &GroupLight, at_s: f64, cycle_s: Option<f64>) -> Vec<dsrc::MovementEvent> {
    let Some(left) = g.time_left_s else {
        return vec![event(g.state, None)];
    };
    let end0 = at_s + left;
    let mut out = vec![event(g.state, Some(timing(None, end0)))];
    if let (Some(next), Some(run)) = (g.next_state, g.next_duration_s) {
        let end1 = end0 + run;
        out.push(event(next, Some(timing(Some(end0), end1))));
        if let Some(cycle) = cycle_s.filter(|c| *c > run) {
            out.push(event(g.state, Some(timing(Some(end1), end0 + cycle))));
        }
    }
    out
}

fn status(spat: &Snapshot) -> dsrc::IntersectionStatusObject {
    let mut bits = FixedBitString::<16>::ZERO;
    if spat.manual {
        bits.set(STATUS_MANUAL, true);
    } else if !spat.plan_pending {
        bits.set(STATUS_FIXED_TIME, true);
    }
    dsrc::IntersectionStatusObject(bits)
}

/// The SPATEM of `spat`, the light taken at `at_s` on the RSU's clock
/// (Unix seconds).
pub fn from_snapshot(spat: &Snapshot, at_s: f64, layout: &Layout) -> Result<SPATEM, V2xError> {
    let (moy, dsecond) = time::moy_dsecond(at_s);
    let cycle_s = spat.cycle_s;
    let mut intersections = Vec::new();
    for (id, name, groups) in &layout.intersections {
        let states: Vec<dsrc::MovementState> = groups
            .iter()
            .filter_map(|n| Some((spat.group(n)?, layout.group_number(n)?)))
            .map(|(g, number)| {
                dsrc::MovementState::new(
                    descriptive(&g.name),
                    dsrc::SignalGroupID(number),
                    dsrc::MovementEventList(events(g, at_s, cycle_s)),
                    None,
                    None,
                )
            })
            .collect();
        if states.is_empty() {
            continue;
        }
        intersections.push(dsrc::IntersectionState::new(
            descriptive(name),
            dsrc::IntersectionReferenceID::new(None, dsrc::IntersectionID(*id)),
            dsrc::MsgCount((spat.phase_count % 128) as u8),
            status(spat),
            Some(dsrc::MinuteOfTheYear(moy)),
            Some(dsrc::DSecond(dsecond)),
            None,
            dsrc::MovementList(states),
            None,
            None,
        ));
    }
    if intersections.is_empty() {
        return Err(V2xError::Content(
            "no signal group of the light is at an intersection of the course".into(),
        ));
    }
    Ok(SPATEM {
        header: header(MESSAGE_ID, layout.station_id),
        spat: dsrc::SPAT::new(
            Some(dsrc::MinuteOfTheYear(moy)),
            None,
            dsrc::IntersectionStateList(intersections),
            None,
        ),
    })
}

/// One signal group as a car reads it, times in seconds from the
/// message's stamp.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupReading {
    pub number: u8,
    /// `movementName`, or `group N` without one.
    pub name: String,
    pub state: LightState,
    /// Until the state ends (the safe side of its window); `None` when it
    /// holds.
    pub time_left_s: Option<f64>,
    pub next_state: Option<LightState>,
    /// How long the next state runs (the safe side).
    pub next_duration_s: Option<f64>,
    pub cycle_s: Option<f64>,
}

/// One intersection of a SPATEM as a car reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct IntersectionReading {
    pub id: u16,
    pub revision: u8,
    pub manual: bool,
    pub fixed_time: bool,
    pub groups: Vec<GroupReading>,
}

/// A SPATEM as a car reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    pub station_id: u32,
    /// When its content was true (Unix seconds on the RSU's clock), from
    /// the first intersection's `moy` and `timeStamp`, taken in the year
    /// nearest the receiver's clock.
    pub stamp_s: f64,
    pub intersections: Vec<IntersectionReading>,
}

impl Reading {
    /// The named group's reading, from whichever intersection has it.
    #[must_use]
    pub fn group(&self, name: &str) -> Option<&GroupReading> {
        self.intersections
            .iter()
            .flat_map(|i| &i.groups)
            .find(|g| g.name == name)
    }
}

/// The end of an event, on the safe side for a car: a green's earliest, a
/// red's latest; `None` when the event has no timing.
fn safe_end(e: &dsrc::MovementEvent, state: LightState) -> Option<u16> {
    let t = e.timing.as_ref()?;
    let end = match state {
        LightState::Green => t.min_end_time.0,
        _ => t.max_end_time.as_ref().map_or(t.min_end_time.0, |m| m.0),
    };
    (end < time::MARKS_PER_HOUR).then_some(end)
}

fn likely_end(e: &dsrc::MovementEvent) -> Option<u16> {
    let t = e.timing.as_ref()?;
    let m = t.likely_time.as_ref().map_or(t.min_end_time.0, |m| m.0);
    (m < time::MARKS_PER_HOUR).then_some(m)
}

fn read_group(m: &dsrc::MovementState, stamp_s: f64) -> Result<GroupReading, V2xError> {
    let ev = &m.state_time_speed.0;
    let first = ev
        .first()
        .ok_or_else(|| V2xError::Content(format!("signal group {}: no event", m.signal_group.0)))?;
    let state = light_of(first.event_state);
    let end0 = safe_end(first, state);
    let next = ev.get(1);
    let next_state = next.map(|e| light_of(e.event_state));
    let next_duration_s = match (next, next_state, end0) {
        (Some(e), Some(ns), Some(_)) => {
            // The next state starts at the safe side of this one's end for
            // a green that follows (its latest), the earliest otherwise.
            let start = if ns == LightState::Green {
                safe_end(first, LightState::Red)
            } else {
                safe_end(first, LightState::Green)
            };
            start
                .zip(safe_end(e, ns))
                .and_then(|(a, b)| time::tenths_between(a, b))
                .map(|t| f64::from(t) / 10.0)
        }
        _ => None,
    };
    let cycle_s = ev
        .get(2)
        .and_then(likely_end)
        .zip(likely_end(first))
        .and_then(|(b, a)| time::tenths_between(a, b))
        .map(|t| f64::from(t) / 10.0);
    Ok(GroupReading {
        number: m.signal_group.0,
        name: m.movement_name.as_ref().map_or_else(
            || format!("group {}", m.signal_group.0),
            |n| n.0.to_string(),
        ),
        state,
        time_left_s: end0.and_then(|e| time::until(e, stamp_s)),
        next_state,
        next_duration_s,
        cycle_s,
    })
}

/// Read `msg`, received when the receiver's clock said `now_s` (to place
/// its minute of the year in a year). Refused: a wrong version or message
/// id, or no time stamp.
pub fn read(msg: &SPATEM, now_s: f64) -> Result<Reading, V2xError> {
    crate::check_header(&msg.header, MESSAGE_ID)?;
    let first = msg
        .spat
        .intersections
        .0
        .first()
        .ok_or_else(|| V2xError::Content("no intersection".into()))?;
    let stamp_s = first
        .moy
        .as_ref()
        .zip(first.time_stamp.as_ref())
        .and_then(|(m, d)| time::instant(m.0, d.0, now_s))
        .ok_or_else(|| V2xError::Content("no time stamp (moy and timeStamp)".into()))?;
    let mut intersections = Vec::new();
    for i in &msg.spat.intersections.0 {
        let groups = i
            .states
            .0
            .iter()
            .map(|m| read_group(m, stamp_s))
            .collect::<Result<Vec<_>, _>>()?;
        intersections.push(IntersectionReading {
            id: i.id.id.0,
            revision: i.revision.0,
            manual: i.status.0[STATUS_MANUAL],
            fixed_time: i.status.0[STATUS_FIXED_TIME],
            groups,
        });
    }
    Ok(Reading {
        station_id: msg.header.station_id.0,
        stamp_s,
        intersections,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout::of(&waypoints::builtin::campus_lot(), 7)
    }

    /// The lot's two groups at `t` s of a crosswalk plan (both together)
    /// or a two-group four-way one (one green, then an all-red, then the
    /// other), each green `green` s, each red or clearance `red` s.
    fn spat(four_way: bool, green: f64, red: f64, t: f64) -> Snapshot {
        let cycle = if four_way {
            2.0 * (green + red)
        } else {
            green + red
        };
        let groups = layout()
            .groups
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let offset = if four_way {
                    i as f64 * (green + red)
                } else {
                    0.0
                };
                let into = (t - offset).rem_euclid(cycle);
                let (state, left, next) = if into < green {
                    (LightState::Green, green - into, cycle - green)
                } else {
                    (LightState::Red, cycle - into, green)
                };
                GroupLight {
                    name: name.clone(),
                    state,
                    time_left_s: Some(left),
                    next_state: Some(if state == LightState::Green {
                        LightState::Red
                    } else {
                        LightState::Green
                    }),
                    next_duration_s: Some(next),
                }
            })
            .collect();
        Snapshot {
            phase_count: (t / green) as u64,
            manual: false,
            plan_pending: false,
            cycle_s: Some(cycle),
            groups,
        }
    }

    /// A snapshot's time on the RSU's clock: 2026-12-18 14:42:07.25 UTC
    /// plus the controller's time.
    const EPOCH: f64 = 1_797_604_927.25;

    #[test]
    fn a_car_reads_back_each_groups_state_and_times_to_the_tenth() {
        for (mode, t) in [(false, 3.3), (true, 31.7), (true, 2.0)] {
            let s = spat(mode, 25.0, 5.0, t);
            let at = EPOCH + t;
            let msg = from_snapshot(&s, at, &layout()).unwrap();
            let r = read(&msg, at + 0.4).unwrap();
            assert_eq!(r.station_id, 7);
            assert!((r.stamp_s - at).abs() < 0.001, "{} vs {at}", r.stamp_s);
            for g in &s.groups {
                let got = r.group(&g.name).unwrap();
                assert_eq!(got.state, g.state, "{mode:?} {}", g.name);
                let left = g.time_left_s.unwrap();
                let read_left = got.time_left_s.unwrap();
                // The safe side, within a tenth.
                if g.state == LightState::Green {
                    assert!(
                        read_left <= left + 1e-3 && read_left > left - 0.101,
                        "{read_left} {left}"
                    );
                } else {
                    assert!(
                        read_left >= left - 1e-3 && read_left < left + 0.101,
                        "{read_left} {left}"
                    );
                }
                let next = g.next_duration_s.unwrap();
                assert!((got.next_duration_s.unwrap() - next).abs() <= 0.2001);
                assert_eq!(got.next_state, g.next_state);
                assert!((got.cycle_s.unwrap() - s.cycle_s.unwrap()).abs() < 0.11);
            }
            let i = &r.intersections[0];
            assert_eq!(i.revision, (s.phase_count % 128) as u8);
            assert!(i.fixed_time && !i.manual);
        }
    }

    #[test]
    fn states_map_both_ways() {
        for s in [
            LightState::Red,
            LightState::Green,
            LightState::Yellow,
            LightState::Dark,
        ] {
            assert_eq!(light_of(event_state(s)), s);
        }
        assert_eq!(
            light_of(dsrc::MovementPhaseState::protected_clearance),
            LightState::Red
        );
    }

    #[test]
    fn a_wrong_message_id_is_refused() {
        let s = spat(false, 25.0, 25.0, 1.0);
        let mut msg = from_snapshot(&s, EPOCH, &layout()).unwrap();
        msg.header.message_id = cdd::MessageId(5);
        assert!(read(&msg, EPOCH)
            .unwrap_err()
            .to_string()
            .contains("message id 5"));
        msg.header.message_id = cdd::MessageId(4);
        msg.header.protocol_version = cdd::OrdinalNumber1B(1);
        assert!(read(&msg, EPOCH)
            .unwrap_err()
            .to_string()
            .contains("version 1"));
    }

    #[test]
    fn names_become_descriptive_names() {
        assert_eq!(
            descriptive("northbound").unwrap().0.to_string(),
            "northbound"
        );
        assert_eq!(descriptive("nörd").unwrap().0.to_string(), "n??rd");
        assert!(descriptive("").is_none());
        assert_eq!(
            descriptive(&"x".repeat(80)).unwrap().0.to_string().len(),
            63
        );
    }
}
