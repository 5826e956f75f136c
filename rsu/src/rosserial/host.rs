//! The host side of a rosserial link, as the RSU runs it: negotiate the
//! board's topics, answer its time requests, serve its `/light/<group>/state`
//! subscriptions from the light, show its log lines, and notice when it is
//! gone. Pure: bytes and time in, bytes and [`Event`]s out; the I/O shell
//! (the rsu node's serial or TCP link) moves the bytes.

use std::collections::BTreeMap;
use std::time::Duration;

use super::frame::{encode_into, Decoder, Reject};
use super::msg::{self, id, md5, Log, MsgError, TopicInfo};

/// While no board has answered, ask for its topics this often (it may boot
/// after the host, or have missed the first request).
pub const REQUEST_EVERY: Duration = Duration::from_secs(1);
/// Send every served state again this often, change or not: the board's
/// sign of a live link (it falls back within its link timeout without one).
pub const REFRESH_EVERY: Duration = Duration::from_millis(200);
/// With no frame from the board for this long, it is lost: the host asks
/// for its topics again. Stock `ros_lib` asks for the time every 2.5 s, ours
/// every second.
pub const DEVICE_TIMEOUT: Duration = Duration::from_secs(6);
/// The board's own published topics are remembered up to this many (a
/// board has a handful; a misbehaving one cannot grow the host's memory).
pub const MAX_BOARD_TOPICS: usize = 64;

/// What the host knows of the link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkState {
    /// No transport: no board connected (TCP) or the port is not open.
    Waiting,
    /// Asked for the board's topics; no subscription served yet.
    Negotiating,
    /// Serving at least one subscription, frames arriving.
    Connected,
}

impl LinkState {
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Waiting => "waiting",
            Self::Negotiating => "negotiating",
            Self::Connected => "connected",
        }
    }
}

/// Something the shell should show or log.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// The board subscribed to this group's state; it is served from now on.
    Serving { group: String },
    /// The board publishes this topic (its messages are counted, not forwarded).
    Publishes { topic: String, message_type: String },
    /// A subscription the host cannot serve, and why.
    Refused { topic: String, why: String },
    /// A line the board logged.
    Log(Log),
    /// Bytes that were not a frame.
    Rejected(Reject),
    /// A frame whose payload was not the message its topic carries.
    Malformed { topic: u16, why: MsgError },
    /// The board went quiet for [`DEVICE_TIMEOUT`] or said goodbye.
    Lost,
}

/// The status the RSU reports of its light link.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    pub state: LinkState,
    /// Since the last valid frame from the board.
    pub last_frame_age: Option<Duration>,
    /// Groups whose state the board is served.
    pub serving: Vec<String>,
    /// Frames rejected (bad checksum, oversized, malformed) since start.
    pub rejected: u64,
    pub last_log: Option<String>,
}

impl Status {
    /// True when the board has no live link, so (by its fail-safe) its
    /// heads flash yellow.
    #[must_use]
    pub fn fallback(&self) -> bool {
        self.state != LinkState::Connected
    }
}

/// The topic a board subscribes to for `group`'s state.
#[must_use]
pub fn state_topic(group: &str) -> String {
    format!("/light/{group}/state")
}

/// The host's side of one rosserial link.
#[derive(Debug)]
pub struct Host {
    groups: Vec<String>,
    decoder: Decoder,
    state: LinkState,
    /// The light as last set: group → green.
    lights: BTreeMap<String, bool>,
    /// Served subscriptions: the board's topic id → group.
    served: BTreeMap<u16, String>,
    /// What each served topic was last sent.
    sent: BTreeMap<u16, bool>,
    publishes: BTreeMap<u16, String>,
    last_rx: Option<Duration>,
    last_request: Option<Duration>,
    last_refresh: Duration,
    rejected: u64,
    last_log: Option<String>,
    out: Vec<u8>,
}

impl Host {
    /// A host serving the states of `groups` (the light's signal groups).
    #[must_use]
    pub fn new(groups: &[String]) -> Self {
        Self {
            groups: groups.to_vec(),
            decoder: Decoder::new(),
            state: LinkState::Waiting,
            lights: BTreeMap::new(),
            served: BTreeMap::new(),
            sent: BTreeMap::new(),
            publishes: BTreeMap::new(),
            last_rx: None,
            last_request: None,
            last_refresh: Duration::ZERO,
            rejected: 0,
            last_log: None,
            out: Vec::new(),
        }
    }

    fn send(&mut self, topic: u16, payload: &[u8]) {
        // Every payload the host makes is a few bytes: never over the limit.
        let _ = encode_into(&mut self.out, topic, payload);
    }

    fn forget_board(&mut self) {
        self.decoder.reset();
        self.served.clear();
        self.sent.clear();
        self.publishes.clear();
        self.last_rx = None;
    }

    fn request_topics(&mut self, now: Duration) {
        self.send(id::PUBLISHER, &[]);
        self.last_request = Some(now);
    }

    /// A transport opened (a board connected, the port opened): start over
    /// with a topic request.
    pub fn connected(&mut self, now: Duration) {
        self.forget_board();
        self.out.clear();
        self.state = LinkState::Negotiating;
        self.request_topics(now);
    }

    /// The transport closed.
    pub fn disconnected(&mut self) {
        self.forget_board();
        self.out.clear();
        self.state = LinkState::Waiting;
    }

    /// The light's states (group, green). Served topics whose value changed
    /// are sent at once.
    pub fn set_lights<'a>(&mut self, lights: impl IntoIterator<Item = (&'a str, bool)>) {
        for (g, green) in lights {
            self.lights.insert(g.to_owned(), green);
        }
        self.send_states(false);
    }

    fn send_states(&mut self, all: bool) {
        let due: Vec<(u16, bool)> = self
            .served
            .iter()
            .filter_map(|(&topic, g)| Some((topic, *self.lights.get(g)?)))
            .filter(|(topic, green)| all || self.sent.get(topic) != Some(green))
            .collect();
        for (topic, green) in due {
            self.send(topic, &msg::encode_bool(green));
            self.sent.insert(topic, green);
        }
    }

    /// Bytes from the board. `ros_now` is the time a time request is
    /// answered with (ROS time: wall clock, or `/clock` in simulation).
    pub fn receive(&mut self, bytes: &[u8], now: Duration, ros_now: Duration) -> Vec<Event> {
        let mut events = Vec::new();
        if self.state == LinkState::Waiting {
            return events;
        }
        self.decoder.push(bytes);
        while let Some(frame) = self.decoder.next_frame() {
            let f = match frame {
                Ok(f) => f,
                Err(r) => {
                    self.rejected += 1;
                    events.push(Event::Rejected(r));
                    continue;
                }
            };
            self.last_rx = Some(now);
            let result = match f.topic {
                id::PUBLISHER | id::SUBSCRIBER => TopicInfo::decode(&f.payload)
                    .map(|info| self.topic_info(f.topic == id::SUBSCRIBER, info, &mut events)),
                id::TIME => {
                    let secs = u32::try_from(ros_now.as_secs()).unwrap_or(u32::MAX);
                    self.send(id::TIME, &msg::encode_time(secs, ros_now.subsec_nanos()));
                    Ok(())
                }
                id::LOG => Log::decode(&f.payload).map(|l| {
                    self.last_log = Some(format!("{}: {}", l.level_name(), l.msg));
                    events.push(Event::Log(l));
                }),
                id::TX_STOP => {
                    self.lost(now, &mut events);
                    Ok(())
                }
                // The board's own topics, and the services and parameters
                // the RSU does not offer: counted as traffic, nothing more.
                _ => Ok(()),
            };
            if let Err(why) = result {
                self.rejected += 1;
                events.push(Event::Malformed {
                    topic: f.topic,
                    why,
                });
            }
        }
        events
    }

    fn topic_info(&mut self, subscriber: bool, info: TopicInfo, events: &mut Vec<Event>) {
        if !subscriber {
            if self.publishes.len() >= MAX_BOARD_TOPICS
                && !self.publishes.contains_key(&info.topic_id)
            {
                events.push(Event::Refused {
                    topic: info.topic_name,
                    why: format!("the board already declared {MAX_BOARD_TOPICS} topics"),
                });
                return;
            }
            if self
                .publishes
                .insert(info.topic_id, info.topic_name.clone())
                .is_none()
            {
                events.push(Event::Publishes {
                    topic: info.topic_name,
                    message_type: info.message_type,
                });
            }
            return;
        }
        let name = format!("/{}", info.topic_name.trim_start_matches('/'));
        let group = self.groups.iter().find(|g| state_topic(g) == name).cloned();
        let why = match &group {
            None => Some(format!(
                "the RSU serves only {}",
                self.groups
                    .iter()
                    .map(|g| state_topic(g))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            Some(_) if info.message_type != "std_msgs/Bool" || info.md5sum != md5::BOOL => {
                Some(format!(
                    "it is std_msgs/Bool (md5 {}), not {} (md5 {})",
                    md5::BOOL,
                    info.message_type,
                    info.md5sum
                ))
            }
            Some(_) if info.topic_id < id::FIRST_USER => Some(format!(
                "topic id {} is reserved (ids from {} are the board's)",
                info.topic_id,
                id::FIRST_USER
            )),
            Some(_) => None,
        };
        if let Some(why) = why {
            events.push(Event::Refused {
                topic: info.topic_name,
                why,
            });
            return;
        }
        let Some(group) = group else { return };
        if self.served.insert(info.topic_id, group.clone()).as_ref() != Some(&group) {
            events.push(Event::Serving { group });
        }
        self.state = LinkState::Connected;
        // The full current state first, before anything else: the heads
        // never show what they held before the link was lost.
        self.sent.remove(&info.topic_id);
        self.send_states(false);
    }

    fn lost(&mut self, now: Duration, events: &mut Vec<Event>) {
        events.push(Event::Lost);
        self.forget_board();
        self.state = LinkState::Negotiating;
        self.request_topics(now);
    }

    /// Time passes: topic requests while negotiating, the state refresh,
    /// and the device timeout.
    pub fn tick(&mut self, now: Duration) -> Vec<Event> {
        let mut events = Vec::new();
        match self.state {
            LinkState::Waiting => {}
            LinkState::Negotiating => {
                if self
                    .last_request
                    .is_none_or(|t| now.saturating_sub(t) >= REQUEST_EVERY)
                {
                    self.request_topics(now);
                }
            }
            LinkState::Connected => {
                if self
                    .last_rx
                    .is_none_or(|t| now.saturating_sub(t) >= DEVICE_TIMEOUT)
                {
                    self.lost(now, &mut events);
                } else if now.saturating_sub(self.last_refresh) >= REFRESH_EVERY {
                    self.last_refresh = now;
                    self.send_states(true);
                }
            }
        }
        events
    }

    /// The bytes to write to the board, taken.
    pub fn take_output(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.out)
    }

    #[must_use]
    pub fn status(&self, now: Duration) -> Status {
        Status {
            state: self.state,
            last_frame_age: self.last_rx.map(|t| now.saturating_sub(t)),
            serving: self.served.values().cloned().collect(),
            rejected: self.rejected,
            last_log: self.last_log.clone(),
        }
    }
}
