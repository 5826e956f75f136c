//! The light board's side of the link, as the paper's Wemos D1 runs it and
//! as `station light emulate` plays it: answer the host's topic request
//! with one subscription per head, follow the states it is sent, and fail
//! safe. The firmware's C++ header (`rsu/firmware/light-board/`) is the
//! same logic; the tests hold both to the same behaviour.
//!
//! Fail-safe: with no valid frame from the host for [`LINK_TIMEOUT`] (the
//! host refreshes every 200 ms), or at once on a closed link or a TX stop,
//! every head forgets its state and flashes yellow (on for half of each
//! [`FLASH_PERIOD`]), so a head never shows a stale green. A head shows a
//! colour again only when the host has sent its state on the new link.

use std::time::Duration;

use super::frame::{encode_into, Decoder};
use super::host::state_topic;
use super::msg::{self, id, md5, Log, TopicInfo};
use crate::plan::LightState;

/// No valid frame from the host for this long: the link is lost.
pub const LINK_TIMEOUT: Duration = Duration::from_millis(600);
/// One flash of yellow: on for the first half, off for the second (60 a
/// minute, the MUTCD's flashing rate).
pub const FLASH_PERIOD: Duration = Duration::from_secs(1);
/// The board asks the host for the time this often: its sign of life.
pub const TIME_EVERY: Duration = Duration::from_secs(1);
/// The buffer size a board declares per topic (`ros_lib`'s ESP8266 default).
pub const BUFFER_SIZE: i32 = 512;

/// The board: one head per signal group.
#[derive(Debug)]
pub struct Board {
    groups: Vec<String>,
    decoder: Decoder,
    /// Each head's last state from the host on this link (`true`: green).
    heads: Vec<Option<bool>>,
    last_rx: Option<Duration>,
    /// When the link was last lost (or the board booted): the flash phase.
    lost_at: Duration,
    negotiated: bool,
    last_time_request: Duration,
    rejected: u64,
    out: Vec<u8>,
}

impl Board {
    /// A board with heads for `groups`, booted at `now`.
    #[must_use]
    pub fn new(groups: &[String], now: Duration) -> Self {
        Self {
            groups: groups.to_vec(),
            decoder: Decoder::new(),
            heads: vec![None; groups.len()],
            last_rx: None,
            lost_at: now,
            negotiated: false,
            last_time_request: now,
            rejected: 0,
            out: Vec::new(),
        }
    }

    fn topic_id(i: usize) -> u16 {
        id::FIRST_USER + i as u16
    }

    fn send(&mut self, topic: u16, payload: &[u8]) {
        let _ = encode_into(&mut self.out, topic, payload);
    }

    fn linked(&self, now: Duration) -> bool {
        self.last_rx
            .is_some_and(|t| now.saturating_sub(t) < LINK_TIMEOUT)
    }

    fn lose(&mut self, at: Duration) {
        if self.negotiated || self.heads.iter().any(Option::is_some) {
            self.lost_at = at;
        }
        self.heads.iter_mut().for_each(|h| *h = None);
        self.negotiated = false;
        self.last_rx = None;
    }

    /// The transport closed (TCP reset, cable out): fail safe now.
    pub fn disconnected(&mut self, now: Duration) {
        self.decoder.reset();
        self.lose(now);
    }

    /// Bytes from the host.
    /// A link silent for [`LINK_TIMEOUT`] was lost when the timeout ran out.
    fn expire(&mut self, now: Duration) {
        if let Some(t) = self.last_rx.filter(|_| !self.linked(now)) {
            self.lose(t + LINK_TIMEOUT);
        }
    }

    pub fn receive(&mut self, bytes: &[u8], now: Duration) {
        self.expire(now);
        self.decoder.push(bytes);
        while let Some(frame) = self.decoder.next_frame() {
            let Ok(f) = frame else {
                self.rejected += 1;
                continue;
            };
            match f.topic {
                id::PUBLISHER => {
                    self.last_rx = Some(now);
                    self.negotiate(now);
                }
                id::TIME => self.last_rx = Some(now),
                id::TX_STOP => self.lose(now),
                t if t >= id::FIRST_USER && usize::from(t - id::FIRST_USER) < self.heads.len() => {
                    if let Ok(green) = msg::decode_bool(&f.payload) {
                        self.last_rx = Some(now);
                        self.heads[usize::from(t - id::FIRST_USER)] = Some(green);
                    } else {
                        self.rejected += 1;
                    }
                }
                _ => {}
            }
        }
    }

    fn negotiate(&mut self, now: Duration) {
        for i in 0..self.groups.len() {
            let info = TopicInfo {
                topic_id: Self::topic_id(i),
                topic_name: state_topic(&self.groups[i]),
                message_type: "std_msgs/Bool".into(),
                md5sum: md5::BOOL.into(),
                buffer_size: BUFFER_SIZE,
            };
            self.send(id::SUBSCRIBER, &info.encode());
        }
        if !self.negotiated {
            let line = Log {
                level: 1,
                msg: format!("light board: {} heads, link up", self.groups.len()),
            };
            self.send(id::LOG, &line.encode());
        }
        self.negotiated = true;
        self.send(id::TIME, &[]);
        self.last_time_request = now;
    }

    /// Time passes: the time request (sign of life) and the link timeout.
    pub fn tick(&mut self, now: Duration) {
        self.expire(now);
        if self.negotiated && now.saturating_sub(self.last_time_request) >= TIME_EVERY {
            self.send(id::TIME, &[]);
            self.last_time_request = now;
        }
    }

    /// What each head shows at `now`.
    #[must_use]
    pub fn lamps(&self, now: Duration) -> Vec<LightState> {
        let linked = self.linked(now);
        let flash_on = now.saturating_sub(self.lost_at).as_millis() % FLASH_PERIOD.as_millis()
            < FLASH_PERIOD.as_millis() / 2;
        self.heads
            .iter()
            .map(|h| match h.filter(|_| linked) {
                Some(true) => LightState::Green,
                Some(false) => LightState::Red,
                None if flash_on => LightState::Yellow,
                None => LightState::Dark,
            })
            .collect()
    }

    /// True while a head flashes (no live link, or its state not yet sent).
    #[must_use]
    pub fn fallback(&self, now: Duration) -> bool {
        !self.linked(now) || self.heads.iter().any(Option::is_none)
    }

    #[must_use]
    pub fn groups(&self) -> &[String] {
        &self.groups
    }

    #[must_use]
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    pub fn take_output(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.out)
    }
}
