//! The restart rule as a pure type: fed each exit of a child and how long
//! its run lasted, it says what to do. No processes, no clock.

use std::time::Duration;

/// First back-off after a failure: a child killed with -9 is back within
/// a second.
pub const FIRST_BACKOFF: Duration = Duration::from_millis(200);
/// The back-off doubles up to this.
pub const MAX_BACKOFF: Duration = Duration::from_secs(10);
/// A child that ran this long before it failed was not crash-looping: the
/// count of restarts in a row starts again (a node that fails once an hour
/// is restarted for ever, one that fails at once is given up).
pub const STABLE_RUN: Duration = Duration::from_secs(60);

/// When and how often to restart a child.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restart {
    /// Restart after a failure (non-zero exit or a signal).
    pub on_failure: bool,
    /// At most this many restarts in a row.
    pub max_restarts: u32,
    /// First back-off; it doubles after each restart.
    pub backoff: Duration,
    pub backoff_max: Duration,
    /// A run at least this long resets the count and the back-off.
    pub stable_after: Duration,
}

impl Default for Restart {
    fn default() -> Self {
        Self {
            on_failure: true,
            max_restarts: 5,
            backoff: FIRST_BACKOFF,
            backoff_max: MAX_BACKOFF,
            stable_after: STABLE_RUN,
        }
    }
}

/// What to do after a child ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// Leave it ended (it succeeded, or restarts are off).
    Done,
    /// It failed too often in a row.
    GiveUp,
    /// Start it again after `after`; this is restart number `attempt` in
    /// a row.
    RestartAfter { attempt: u32, after: Duration },
}

/// The restart rule as a pure type: fed each exit and how long the run
/// lasted, it says what to do. No processes, no clock.
#[derive(Debug, Clone, PartialEq)]
pub struct RestartPolicy {
    rule: Restart,
    in_a_row: u32,
    backoff: Duration,
}

impl RestartPolicy {
    #[must_use]
    pub fn new(rule: Restart) -> Self {
        Self {
            rule,
            in_a_row: 0,
            backoff: rule.backoff,
        }
    }

    /// A run of `ran_for` ended; `failed`: a non-zero exit or a signal.
    pub fn on_exit(&mut self, failed: bool, ran_for: Duration) -> Decision {
        if !(failed && self.rule.on_failure) {
            return Decision::Done;
        }
        if ran_for >= self.rule.stable_after {
            self.in_a_row = 0;
            self.backoff = self.rule.backoff;
        }
        if self.in_a_row >= self.rule.max_restarts {
            return Decision::GiveUp;
        }
        self.in_a_row += 1;
        let after = self.backoff;
        self.backoff = (self.backoff * 2).min(self.rule.backoff_max);
        Decision::RestartAfter {
            attempt: self.in_a_row,
            after,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: Duration = Duration::from_secs(60);

    #[test]
    fn a_crash_loop_backs_off_doubling_and_is_given_up() {
        let mut p = RestartPolicy::new(Restart {
            max_restarts: 3,
            ..Restart::default()
        });
        let quick = Duration::from_millis(50);
        let decisions: Vec<Decision> = (0..5).map(|_| p.on_exit(true, quick)).collect();
        let ms = Duration::from_millis;
        assert_eq!(
            decisions,
            [
                Decision::RestartAfter {
                    attempt: 1,
                    after: ms(200)
                },
                Decision::RestartAfter {
                    attempt: 2,
                    after: ms(400)
                },
                Decision::RestartAfter {
                    attempt: 3,
                    after: ms(800)
                },
                Decision::GiveUp,
                Decision::GiveUp,
            ]
        );
    }

    #[test]
    fn a_node_that_fails_once_an_hour_is_restarted_for_ever() {
        let mut p = RestartPolicy::new(Restart::default());
        for _ in 0..24 {
            assert_eq!(
                p.on_exit(true, 60 * MIN),
                Decision::RestartAfter {
                    attempt: 1,
                    after: FIRST_BACKOFF
                }
            );
        }
    }

    #[test]
    fn the_back_off_is_capped_and_a_stable_run_resets_it() {
        let mut p = RestartPolicy::new(Restart {
            max_restarts: 100,
            ..Restart::default()
        });
        let mut last = Duration::ZERO;
        for _ in 0..20 {
            if let Decision::RestartAfter { after, .. } = p.on_exit(true, Duration::ZERO) {
                last = after;
            }
        }
        assert_eq!(last, MAX_BACKOFF);
        // Just short of stable: still counting.
        assert!(matches!(
            p.on_exit(true, STABLE_RUN.saturating_sub(Duration::from_millis(1))),
            Decision::RestartAfter { attempt: 21, .. }
        ));
        assert_eq!(
            p.on_exit(true, STABLE_RUN),
            Decision::RestartAfter {
                attempt: 1,
                after: FIRST_BACKOFF
            }
        );
    }

    #[test]
    fn success_or_restarts_off_ends_it() {
        let mut p = RestartPolicy::new(Restart::default());
        assert_eq!(p.on_exit(false, Duration::ZERO), Decision::Done);
        let mut off = RestartPolicy::new(Restart {
            on_failure: false,
            ..Restart::default()
        });
        assert_eq!(off.on_exit(true, Duration::ZERO), Decision::Done);
    }
}
