//! A student's part as a car's driver: the paper rule's speed, an
//! advisor, a fallback's trust, each wrapped as a [`DriverLogic`].

#[allow(clippy::wildcard_imports)]
use super::*;

// ANCHOR: paper_driver
/// The paper's rule with a student's `v = Δx/Δt`: everything around it
/// (when it is asked, the stop-line rule) is the published car's.
#[derive(Clone)]
pub struct PaperLesson {
    rule: PaperRule,
    speed: SpeedFn,
}
// ANCHOR_END: paper_driver

impl fmt::Debug for PaperLesson {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PaperLesson").finish_non_exhaustive()
    }
}

impl DriverLogic for PaperLesson {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        self.rule.command_with(p, lim, &*self.speed)
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 10 from the student's speed function.
#[must_use]
pub fn paper_lesson(speed: SpeedFn) -> Driver {
    Driver::Custom(Custom(Box::new(PaperLesson {
        rule: PaperRule::new(TARGET_MPS),
        speed,
    })))
}

// ANCHOR: advisor
/// A speed advisor of your own: at every step (50 ms) it sees what the car
/// perceives and says the speed to drive. The car keeps that speed within
/// its limits, and the project's stop-line rule still stops it at a red
/// it would reach (a stop your score counts).
pub trait Advisor: Clone + Send + fmt::Debug + 'static {
    fn advise(&mut self, p: &Perception) -> f64;
}
// ANCHOR_END: advisor

#[derive(Debug, Clone)]
struct Advised<A>(A);

impl<A: Advisor> DriverLogic for Advised<A> {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        let target = self.0.advise(p);
        let target = if target.is_finite() {
            target.clamp(0.0, p.speed_limit_mps)
        } else {
            0.0
        };
        let advisory = if target < TARGET_MPS - 0.05 {
            Advisory::Glide
        } else {
            Advisory::Cruise
        };
        match p.signal {
            Some(sig) => hold_and_guard(p, &sig, target, advisory, true, lim),
            None => lost_light(p, target, lim),
        }
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 11 from the student's advisor.
#[must_use]
pub fn advised<A: Advisor>(a: A) -> Driver {
    Driver::Custom(Custom(Box::new(Advised(a))))
}

// ANCHOR: fallback_driver
/// The non-adaptive car (it holds the paper's 5 mph and stops at a red it
/// would reach), planning with the light a student's function says it can
/// trust. No light to trust means red: it cannot know the light is green.
#[derive(Clone)]
pub struct FallbackLesson {
    trusted: TrustFn,
}
// ANCHOR_END: fallback_driver

impl fmt::Debug for FallbackLesson {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FallbackLesson").finish_non_exhaustive()
    }
}

/// A SPaT older than this is lost, s (the vehicle node's timeout).
pub const TIMEOUT_S: f64 = 0.3;

impl DriverLogic for FallbackLesson {
    fn command(&mut self, p: &Perception, _dt_s: f64, lim: &Limits) -> Command {
        // The non-adaptive car, seeing only the light the student trusts.
        let seen = Perception {
            signal: (self.trusted)(p.predicted, p.heard_age_s, TIMEOUT_S),
            ..*p
        };
        NonAdaptive {
            target_mps: TARGET_MPS,
        }
        .command(&seen, lim)
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        Box::new(self.clone())
    }
}

/// The driver of lesson 12 from the student's trust function.
#[must_use]
pub fn fallback_lesson(trusted: TrustFn) -> Driver {
    Driver::Custom(Custom(Box::new(FallbackLesson { trusted })))
}
