//! When the rsu node sends what, as a pure type told the time: the node's
//! loop asks [`Timing::tick`] at every wake-up and does what the answer
//! says. A SPaT goes out at every wake-up (10 Hz, and at every phase
//! boundary, which the loop wakes for); the paper's three topics at every
//! phase change and again every second; the light's state is kept after a
//! phase change's messages are out; the parameters are read back every
//! second; the status at every change of content and every second.

use std::time::Duration;

/// Re-publish the paper's topics this often even without a change, so a
/// subscriber that missed the latch is never blind long.
pub const REPUBLISH: Duration = Duration::from_secs(1);
/// The SPaT rate.
pub const SPAT_PERIOD: Duration = Duration::from_millis(100);
/// How often the parameters are read back: an operator's `rosparam set`
/// takes effect within this.
pub const PARAM_CHECK: Duration = Duration::from_secs(1);
/// The shortest sleep of the loop, so a boundary that is due now does not
/// spin it.
pub const MIN_SLEEP: Duration = Duration::from_micros(200);
/// The status goes out this often, and at every change.
pub const STATUS_EVERY: Duration = Duration::from_secs(1);

/// The light's phase at a wake-up, against the last.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The first wake-up: the phase the light was started or resumed in.
    First,
    /// The same phase as at the last wake-up.
    Same,
    /// A new phase since the last wake-up.
    Changed,
}

/// What is due at one wake-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Due {
    pub phase: Phase,
    /// Send the paper's three topics.
    pub paper: bool,
    /// Read the parameters back and reconcile them with the plan.
    pub params: bool,
    /// Sleep this long before the next wake-up.
    pub sleep: Duration,
}

impl Due {
    /// The phase is new to the board and the log (the first one too): the
    /// board's heads change before anything else, and the change is logged.
    #[must_use]
    pub fn phase_news(&self) -> bool {
        self.phase != Phase::Same
    }

    /// Keep the light's state (after this wake-up's messages are out): at
    /// a phase change, not at the first wake-up, whose state is the one
    /// just loaded or started.
    #[must_use]
    pub fn save_state(&self) -> bool {
        self.phase == Phase::Changed
    }
}

/// The node's clock of what it last sent.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Timing {
    /// The phase number at the last wake-up.
    seq: Option<u64>,
    /// When the paper's topics, the parameters and the status were last
    /// sent or read.
    paper_at: Duration,
    params_at: Duration,
    status_at: Option<Duration>,
}

impl Timing {
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// At `now` (the light's time), with the light in phase number `seq`
    /// and `to_boundary` before its phase ends: what to do.
    pub fn tick(&mut self, now: Duration, seq: u64, to_boundary: Duration) -> Due {
        let phase = match self.seq {
            None => Phase::First,
            Some(q) if q == seq => Phase::Same,
            Some(_) => Phase::Changed,
        };
        let paper = phase != Phase::Same || now.saturating_sub(self.paper_at) >= REPUBLISH;
        if paper {
            self.seq = Some(seq);
            self.paper_at = now;
        }
        let params = now.saturating_sub(self.params_at) >= PARAM_CHECK;
        if params {
            self.params_at = now;
        }
        Due {
            phase,
            paper,
            params,
            // Wake at the next 10 Hz tick, or at the phase boundary if that
            // comes first: a change goes out the moment it happens.
            sleep: SPAT_PERIOD.min(to_boundary).max(MIN_SLEEP),
        }
    }

    /// Whether the status is due at `now`: its content `changed` since the
    /// last sent, or [`STATUS_EVERY`] passed. Say [`Timing::status_sent`]
    /// when it went out.
    #[must_use]
    pub fn status_due(&self, now: Duration, changed: bool) -> bool {
        changed
            || self
                .status_at
                .is_none_or(|t| now.saturating_sub(t) >= STATUS_EVERY)
    }

    /// The status went out at `now`.
    pub fn status_sent(&mut self, now: Duration) {
        self.status_at = Some(now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: fn(u64) -> Duration = Duration::from_millis;

    #[test]
    fn the_first_wake_up_sends_everything_but_keeps_no_state() {
        let mut t = Timing::new();
        let due = t.tick(MS(0), 0, MS(25_000));
        assert!(due.phase_news() && due.paper);
        assert!(
            !due.save_state(),
            "the state just loaded is not written back"
        );
        assert!(
            !due.params,
            "the parameters were just written from the plan"
        );
        assert_eq!(due.sleep, SPAT_PERIOD);
    }

    #[test]
    fn the_paper_topics_go_out_at_a_change_and_every_second_between() {
        let mut t = Timing::new();
        t.tick(MS(0), 0, MS(25_000));
        let papers: Vec<u64> = (1..=25)
            .map(|k| k * 100)
            .filter(|&ms| t.tick(MS(ms), 0, MS(25_000 - ms)).paper)
            .collect();
        assert_eq!(papers, [1000, 2000]);
        let due = t.tick(MS(2550), 1, MS(25_000));
        assert!(due.phase_news() && due.paper && due.save_state(), "{due:?}");
        let due = t.tick(MS(2650), 1, MS(24_900));
        assert!(!due.phase_news() && !due.paper && !due.save_state());
    }

    #[test]
    fn the_loop_wakes_for_a_boundary_sooner_than_the_next_tick_but_never_spins() {
        let mut t = Timing::new();
        assert_eq!(t.tick(MS(0), 0, MS(30)).sleep, MS(30));
        assert_eq!(t.tick(MS(30), 0, Duration::ZERO).sleep, MIN_SLEEP);
        assert_eq!(t.tick(MS(31), 1, MS(5_000)).sleep, SPAT_PERIOD);
    }

    #[test]
    fn parameters_are_read_back_once_a_second() {
        let mut t = Timing::new();
        let reads: Vec<u64> = (0..=30)
            .map(|k| k * 100)
            .filter(|&ms| t.tick(MS(ms), 0, MS(60_000)).params)
            .collect();
        assert_eq!(reads, [1000, 2000, 3000]);
    }

    #[test]
    fn the_status_goes_out_at_a_change_and_every_second() {
        let mut t = Timing::new();
        assert!(t.status_due(MS(0), false), "the first always");
        t.status_sent(MS(0));
        assert!(!t.status_due(MS(500), false));
        assert!(t.status_due(MS(500), true), "a change at once");
        assert!(t.status_due(MS(1000), false), "a second on");
    }
}
