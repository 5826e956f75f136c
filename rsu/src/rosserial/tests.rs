//! Host and board together, over an in-memory link, in controller time.

use std::time::Duration;

use proptest::prelude::*;

use super::board::{Board, LINK_TIMEOUT};
use super::frame::{encode, Decoder, Frame};
use super::host::{Event, Host, LinkState, DEVICE_TIMEOUT};
use super::msg::{self, id, TopicInfo};
use crate::plan::LightState;

const TICK: Duration = Duration::from_millis(10);

fn groups() -> Vec<String> {
    vec!["northbound".into(), "eastbound".into()]
}

/// A host and a board joined by a link that can be cut.
struct Pair {
    host: Host,
    board: Board,
    now: Duration,
    cut: bool,
    events: Vec<Event>,
}

impl Pair {
    fn new() -> Self {
        let mut host = Host::new(&groups());
        host.connected(Duration::ZERO);
        Self {
            host,
            board: Board::new(&groups(), Duration::ZERO),
            now: Duration::ZERO,
            cut: false,
            events: Vec::new(),
        }
    }

    /// Move the bytes both ways, then let time pass by one tick.
    fn step(&mut self) {
        let to_board = self.host.take_output();
        let to_host = self.board.take_output();
        if !self.cut {
            self.board.receive(&to_board, self.now);
            let ev = self.host.receive(&to_host, self.now, self.now);
            self.events.extend(ev);
        }
        self.now += TICK;
        self.events.extend(self.host.tick(self.now));
        self.board.tick(self.now);
    }

    fn run_for(&mut self, d: Duration) {
        let end = self.now + d;
        while self.now < end {
            self.step();
        }
    }

    fn lamps(&self) -> Vec<LightState> {
        self.board.lamps(self.now)
    }
}

#[test]
fn the_board_negotiates_and_its_heads_follow_the_light() {
    let mut p = Pair::new();
    p.host
        .set_lights([("northbound", true), ("eastbound", false)]);
    p.run_for(Duration::from_millis(100));
    assert_eq!(p.host.status(p.now).state, LinkState::Connected);
    assert_eq!(p.host.status(p.now).serving, ["northbound", "eastbound"]);
    assert_eq!(p.lamps(), [LightState::Green, LightState::Red]);
    assert!(p
        .events
        .iter()
        .any(|e| matches!(e, Event::Log(l) if l.msg.contains("2 heads"))));
    // A change reaches the heads on the next exchange, not at the refresh.
    p.host
        .set_lights([("northbound", false), ("eastbound", true)]);
    p.step();
    assert_eq!(p.lamps(), [LightState::Red, LightState::Green]);
    // Quiet light, live link: the refresh keeps the board linked.
    p.run_for(Duration::from_secs(5));
    assert_eq!(p.lamps(), [LightState::Red, LightState::Green]);
    assert!(!p.board.fallback(p.now));
}

#[test]
fn a_cut_link_flashes_yellow_within_a_second_and_a_reconnect_shows_the_current_state() {
    let mut p = Pair::new();
    p.host
        .set_lights([("northbound", true), ("eastbound", false)]);
    p.run_for(Duration::from_millis(500));
    p.cut = true;
    let cut_at = p.now;
    // While cut, the light moves on.
    p.host
        .set_lights([("northbound", false), ("eastbound", true)]);
    let mut first_yellow = None;
    let mut seen = Vec::new();
    while p.now < cut_at + Duration::from_secs(3) {
        p.step();
        let l = p.lamps();
        if first_yellow.is_none() && l.iter().all(|s| *s == LightState::Yellow) {
            first_yellow = Some(p.now.saturating_sub(cut_at));
        }
        if first_yellow.is_some() {
            seen.push(l[0]);
        }
        // Never a colour the light no longer shows.
        assert!(l[0] != LightState::Green || p.now.saturating_sub(cut_at) < LINK_TIMEOUT);
    }
    let first = first_yellow.expect("the heads fell back");
    assert!(first <= Duration::from_secs(1), "yellow after {first:?}");
    // Flashing, not steady: yellow and dark both seen, in about equal parts.
    let on = seen.iter().filter(|s| **s == LightState::Yellow).count();
    let off = seen.iter().filter(|s| **s == LightState::Dark).count();
    assert!(
        on > 0 && off > 0 && on.abs_diff(off) <= seen.len() / 5,
        "{on} on, {off} off"
    );
    // The host noticed too (no frame for its timeout) and asks again.
    p.run_for(DEVICE_TIMEOUT);
    assert!(p.events.contains(&Event::Lost));
    assert_eq!(p.host.status(p.now).state, LinkState::Negotiating);
    // Reconnected: the current state (not the one before the cut) within 2 s.
    p.cut = false;
    let back = p.now;
    while p.lamps() != [LightState::Red, LightState::Green] {
        p.step();
        assert!(
            p.now.saturating_sub(back) <= Duration::from_secs(2),
            "not restored"
        );
    }
}

#[test]
fn after_negotiation_the_state_goes_out_before_anything_else() {
    let mut host = Host::new(&groups());
    host.set_lights([("northbound", true), ("eastbound", false)]);
    host.connected(Duration::ZERO);
    assert_eq!(host.take_output(), encode(id::PUBLISHER, &[]).unwrap());
    let info = TopicInfo {
        topic_id: 105,
        topic_name: "light/eastbound/state".into(),
        message_type: "std_msgs/Bool".into(),
        md5sum: msg::md5::BOOL.into(),
        buffer_size: 512,
    };
    let mut bytes = encode(id::SUBSCRIBER, &info.encode()).unwrap();
    bytes.extend(encode(id::TIME, &[]).unwrap());
    let ev = host.receive(&bytes, Duration::ZERO, Duration::from_secs(42));
    assert_eq!(
        ev,
        [Event::Serving {
            group: "eastbound".into()
        }]
    );
    let mut d = Decoder::new();
    d.push(&host.take_output());
    let first = d.next_frame().unwrap().unwrap();
    assert_eq!(
        first,
        Frame {
            topic: 105,
            payload: vec![0]
        }
    );
    let second = d.next_frame().unwrap().unwrap();
    assert_eq!(second.topic, id::TIME);
    assert_eq!(msg::decode_time(&second.payload), Ok((42, 0)));
}

#[test]
fn a_subscription_the_rsu_cannot_serve_is_refused_with_the_reason() {
    let mut host = Host::new(&groups());
    host.connected(Duration::ZERO);
    let wrong_type = TopicInfo {
        topic_id: 100,
        topic_name: "/light/northbound/state".into(),
        message_type: "std_msgs/String".into(),
        md5sum: "992ce8a1687cec8c8bd883ec73ca41d1".into(),
        buffer_size: 512,
    };
    let unknown = TopicInfo {
        topic_name: "/light/southbound/state".into(),
        message_type: "std_msgs/Bool".into(),
        md5sum: msg::md5::BOOL.into(),
        ..wrong_type.clone()
    };
    let mut bytes = encode(id::SUBSCRIBER, &wrong_type.encode()).unwrap();
    bytes.extend(encode(id::SUBSCRIBER, &unknown.encode()).unwrap());
    bytes.extend(encode(id::SUBSCRIBER, &[1, 2, 3]).unwrap());
    let ev = host.receive(&bytes, Duration::ZERO, Duration::ZERO);
    let whys: Vec<String> = ev
        .iter()
        .map(|e| match e {
            Event::Refused { topic, why } => format!("{topic}: {why}"),
            Event::Malformed { why, .. } => why.to_string(),
            other => format!("{other:?}"),
        })
        .collect();
    assert!(
        whys[0].contains("std_msgs/Bool") && whys[0].contains("std_msgs/String"),
        "{whys:?}"
    );
    assert!(
        whys[1].contains("southbound") && whys[1].contains("/light/northbound/state"),
        "{whys:?}"
    );
    assert!(whys[2].contains("TopicInfo"), "{whys:?}");
    assert_eq!(host.status(Duration::ZERO).state, LinkState::Negotiating);
    assert_eq!(host.status(Duration::ZERO).rejected, 1);
}

/// xorshift64*: a fixed stream of bytes with no dependency.
fn random_bytes(n: usize, mut seed: u64) -> Vec<u8> {
    (0..n)
        .map(|_| {
            seed ^= seed >> 12;
            seed ^= seed << 25;
            seed ^= seed >> 27;
            (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 56) as u8
        })
        .collect()
}

#[test]
fn a_megabyte_of_random_bytes_then_valid_frames_decode() {
    let mut d = Decoder::new();
    let noise = random_bytes(1 << 20, 0x9e37_79b9_7f4a_7c15);
    for chunk in noise.chunks(997) {
        d.push(chunk);
        while d.next_frame().is_some() {}
    }
    // A header in the noise's tail may be waiting for its length: the
    // frames after it are found once it fails its checksum.
    let frames: Vec<Frame> = (0..20u16)
        .map(|i| Frame {
            topic: 100 + i,
            payload: vec![u8::from(i % 2 == 0); 1],
        })
        .collect();
    for f in &frames {
        d.push(&encode(f.topic, &f.payload).unwrap());
    }
    d.push(&[0; super::frame::MAX_PAYLOAD + 8]);
    let mut got = Vec::new();
    while let Some(r) = d.next_frame() {
        if let Ok(f) = r {
            got.push(f);
        }
    }
    let tail: Vec<&Frame> = got
        .iter()
        .filter(|f| f.topic >= 100 && f.topic < 120)
        .collect();
    assert_eq!(tail, frames.iter().collect::<Vec<_>>());
    assert!(d.pending() <= super::frame::MAX_PAYLOAD + 8);
}

proptest! {
    #[test]
    fn the_decoder_never_panics_and_keeps_frames_between_garbage(
        before in proptest::collection::vec(any::<u8>(), 0..600),
        chunks in proptest::collection::vec(1usize..64, 1..40),
        payload in proptest::collection::vec(any::<u8>(), 0..64),
        topic in 100u16..200,
    ) {
        let mut bytes = before.clone();
        let frame = encode(topic, &payload).unwrap();
        bytes.extend(&frame);
        // Enough trailing zeros to fail any header the garbage left open.
        bytes.extend(std::iter::repeat_n(0u8, 600));
        let mut d = Decoder::new();
        let mut got = Vec::new();
        let mut rest = &bytes[..];
        for n in chunks.iter().cycle() {
            if rest.is_empty() { break; }
            let (a, b) = rest.split_at((*n).min(rest.len()));
            d.push(a);
            rest = b;
            while let Some(r) = d.next_frame() {
                if let Ok(f) = r { got.push(f); }
            }
        }
        // The frame is found unless the garbage itself forged a valid one
        // over it (two checksums to match by chance: about 1 in 65,536).
        let forged = got.iter().any(|f| f.topic != topic || f.payload != payload);
        let want = vec![Frame { topic, payload: payload.clone() }];
        prop_assert!(forged || got == want, "got {:?}", got);
    }
}

#[test]
fn a_board_declaring_thousands_of_topics_cannot_grow_the_host() {
    let mut host = Host::new(&groups());
    host.connected(Duration::ZERO);
    let mut refused = 0;
    for i in 0..1000u16 {
        let info = TopicInfo {
            topic_id: 100 + i,
            topic_name: format!("/board/topic_{i}"),
            message_type: "std_msgs/Bool".into(),
            md5sum: msg::md5::BOOL.into(),
            buffer_size: 512,
        };
        let ev = host.receive(
            &encode(id::PUBLISHER, &info.encode()).unwrap(),
            Duration::ZERO,
            Duration::ZERO,
        );
        refused += ev
            .iter()
            .filter(|e| matches!(e, Event::Refused { .. }))
            .count();
    }
    assert_eq!(refused, 1000 - super::host::MAX_BOARD_TOPICS);
}
