//! The radio between the RSU and the cars: broadcasts go on the air
//! through the link's faults (loss, latency and jitter, duplicates,
//! reordering) and arrive in order of arrival; the cars keep the newest,
//! dropping one not sent after the last they kept, as a car's node drops a
//! duplicate or an overtaken SPaT. Every draw is the radio's own, from the
//! world's seed.

use std::collections::VecDeque;
use std::sync::Arc;

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::config::LinkFaults;
use crate::perception::LineSlot;
use crate::signal::{LightInput, LightView, Signal};

/// A SPaT on the air: sent at `sent_s` (its stamp), arriving at
/// `arrive_s`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Message {
    pub(super) sent_s: f64,
    pub(super) arrive_s: f64,
    pub(super) signals: Vec<Signal>,
    /// Phase count, plan revision and RSU restarts at sending.
    pub(super) key: (u64, u64, u64),
    pub(super) plan_pending: bool,
    /// Each car's slot at its next stop line, s on the light's clock
    /// (`None`: the RSU sends no queue).
    pub(super) slots: Option<Arc<[Option<LineSlot>]>>,
}

/// What the cars last heard from the RSU.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LastMessage {
    /// The message's stamp.
    pub(super) t_s: f64,
    pub(super) signals: Vec<Signal>,
    pub(super) plan_pending: bool,
    pub(super) slots: Option<Arc<[Option<LineSlot>]>>,
}

/// The air between the RSU and the cars, and what the cars last heard.
#[derive(Debug)]
pub(super) struct Radio {
    heard: Option<LastMessage>,
    /// The heard message changed content (phase or plan), not just time,
    /// at the last delivery.
    changed: bool,
    /// Key of the last heard message.
    key: Option<(u64, u64, u64)>,
    /// Messages on their way, earliest arrival first.
    in_flight: VecDeque<Message>,
    /// Draws for the link's faults, apart from the GPS's.
    rng: Xoshiro256PlusPlus,
}

impl Radio {
    /// A silent radio whose faults draw from `seed`.
    pub(super) fn new(seed: u64) -> Self {
        Self {
            heard: None,
            changed: false,
            key: None,
            in_flight: VecDeque::new(),
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
        }
    }

    /// Put a broadcast on the air through the faults `f`; `period_s` is the
    /// broadcast period (a held or duplicated message is late by periods).
    pub(super) fn transmit(&mut self, mut msg: Message, f: &LinkFaults, period_s: f64) {
        if !f.any() {
            self.in_flight.push_back(msg);
            return;
        }
        let rng = &mut self.rng;
        let (lost, jitter, held, dup, dup_delay): (f64, f64, f64, f64, f64) = (
            rng.random(),
            rng.random(),
            rng.random(),
            rng.random(),
            rng.random(),
        );
        if lost < f.loss {
            return;
        }
        msg.arrive_s = msg.sent_s + f.latency_s + jitter * f.jitter_s;
        if held < f.reorder {
            msg.arrive_s += period_s * (1.0 + (held / f.reorder * 3.0).floor());
        }
        let copy = (dup < f.duplicate).then(|| {
            let mut c = msg.clone();
            c.arrive_s += dup_delay * period_s;
            c
        });
        for m in std::iter::once(msg).chain(copy) {
            let at = self
                .in_flight
                .iter()
                .position(|x| x.arrive_s > m.arrive_s)
                .unwrap_or(self.in_flight.len());
            self.in_flight.insert(at, m);
        }
    }

    /// Hand the cars every message arrived by `t`, keeping the newest.
    pub(super) fn deliver(&mut self, t: f64) {
        self.changed = false;
        while self
            .in_flight
            .front()
            .is_some_and(|m| m.arrive_s <= t + 1e-9)
        {
            let Some(m) = self.in_flight.pop_front() else {
                break;
            };
            // What a car's node does with every SPaT: one not sent after
            // the last it kept (a duplicate, an overtaken one) is dropped.
            // (An edit re-sends at the same instant with new content.)
            let stale = self.heard.as_ref().is_some_and(|h| {
                m.sent_s < h.t_s || (m.sent_s == h.t_s && self.key == Some(m.key))
            });
            if stale {
                continue;
            }
            self.changed |= self.key != Some(m.key);
            self.key = Some(m.key);
            self.heard = Some(LastMessage {
                t_s: m.sent_s,
                signals: m.signals,
                plan_pending: m.plan_pending,
                slots: m.slots,
            });
        }
    }

    /// What the radio says at `t`, per group, a message older than
    /// `timeout` read as no longer fresh: read once for every car.
    pub(super) fn views(&self, t: f64, timeout: f64) -> Vec<LightView> {
        self.heard.as_ref().map_or_else(Vec::new, |h| {
            h.signals
                .iter()
                .map(|&signal| {
                    LightInput {
                        signal,
                        received_at_s: h.t_s,
                        plan_pending: h.plan_pending,
                    }
                    .view(t, timeout)
                })
                .collect()
        })
    }

    /// The queue's slots the cars heard last, if the RSU sent any.
    pub(super) fn slots(&self) -> Option<Arc<[Option<LineSlot>]>> {
        self.heard.as_ref().and_then(|h| h.slots.clone())
    }

    /// The age at `t` of what the cars heard last, s.
    pub(super) fn age_s(&self, t: f64) -> Option<f64> {
        self.heard.as_ref().map(|h| t - h.t_s)
    }

    /// The last delivery changed what the light says (not just its time).
    pub(super) fn changed(&self) -> bool {
        self.changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(sent_s: f64, key: u64) -> Message {
        Message {
            sent_s,
            arrive_s: sent_s,
            signals: Vec::new(),
            key: (key, 0, 0),
            plan_pending: false,
            slots: None,
        }
    }

    #[test]
    fn the_cars_keep_the_newest_and_drop_a_duplicate_or_an_overtaken_message() {
        let clean = LinkFaults::default();
        let mut r = Radio::new(1);
        r.transmit(msg(1.0, 1), &clean, 0.1);
        r.deliver(1.0);
        assert!(r.changed(), "first news");
        assert_eq!(r.age_s(1.5), Some(0.5));
        // The same message again, and an older one arriving late.
        r.transmit(msg(1.0, 1), &clean, 0.1);
        let mut late = msg(0.9, 0);
        late.arrive_s = 1.1;
        r.transmit(late, &clean, 0.1);
        r.deliver(1.1);
        assert!(!r.changed(), "nothing new");
        assert_eq!(
            r.age_s(1.1).map(|a| (a * 10.0).round()),
            Some(1.0),
            "still 1.0 s's"
        );
        // Nothing arrives before its time.
        let mut slow = msg(1.2, 2);
        slow.arrive_s = 2.0;
        r.transmit(slow, &clean, 0.1);
        r.deliver(1.5);
        assert!(!r.changed());
        r.deliver(2.0);
        assert!(r.changed(), "the phase changed");
    }

    #[test]
    fn a_lossy_link_loses_about_its_share_and_repeats_from_its_seed() {
        let lossy = LinkFaults {
            loss: 0.3,
            ..LinkFaults::default()
        };
        let heard = |seed: u64| {
            let mut r = Radio::new(seed);
            (0..1000)
                .filter(|&k| {
                    let t = f64::from(k) * 0.1;
                    r.transmit(msg(t, u64::from(k as u32)), &lossy, 0.1);
                    r.deliver(t);
                    r.changed()
                })
                .count()
        };
        let n = heard(7);
        assert!((640..=760).contains(&n), "{n} of 1000 heard at 30 % loss");
        assert_eq!(heard(7), n, "the same seed, the same losses");
    }
}
