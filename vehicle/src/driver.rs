//! The drivers of the paper's experiment and ours (human, non-adaptive,
//! paper: the published adaptive rule, and glide), by kind: [`DriverKind`]
//! names them (one table for the command line, launch files and the
//! console), [`Driver`] holds one with its state. The non-adaptive car is
//! here; the others have their own modules. What they all see and answer
//! is in [`crate::perception`].

use std::fmt;
use std::str::FromStr;

use crate::dynamics::speed_keeping;
use crate::glide::Glide;
use crate::human::Human;
use crate::paper::PaperRule;
use crate::params::Limits;
use crate::perception::{hold_and_guard, lost_light, Advisory, Command, Perception, CLEARING_MPS};

/// The paper's target speed: 5 mph.
pub const PAPER_TARGET_MPS: f64 = 2.24;

/// The drivers of the experiment. Serde reads and writes the names of
/// [`DriverKind::name`], so a launch file's `driver: robot` fails at load
/// with the same message as `--driver robot`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(try_from = "String", into = "&'static str")]
pub enum DriverKind {
    Human,
    NonAdaptive,
    Paper,
    Glide,
}

impl DriverKind {
    pub const ALL: [Self; 4] = [Self::Human, Self::NonAdaptive, Self::Paper, Self::Glide];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Human => "human",
            Self::NonAdaptive => "non-adaptive",
            Self::Paper => "paper",
            Self::Glide => "glide",
        }
    }
}

impl fmt::Display for DriverKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown driver name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown driver {0:?}: expected one of human, non-adaptive, paper, glide")]
pub struct UnknownDriver(pub String);

impl FromStr for DriverKind {
    type Err = UnknownDriver;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownDriver(s.to_owned()))
    }
}

/// Stops at red, goes on green, holds the paper's target speed.
#[derive(Debug, Clone, PartialEq)]
pub struct NonAdaptive {
    pub target_mps: f64,
}

impl NonAdaptive {
    #[must_use]
    pub fn command(&self, p: &Perception, lim: &Limits) -> Command {
        // A lost light is treated as red: it cannot know it is green.
        match p.signal {
            Some(sig) => hold_and_guard(p, &sig, self.target_mps, Advisory::Cruise, false, lim),
            None => lost_light(p, self.target_mps, lim),
        }
    }
}

impl TryFrom<String> for DriverKind {
    type Error = UnknownDriver;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<DriverKind> for &'static str {
    fn from(k: DriverKind) -> Self {
        k.name()
    }
}

/// A driver written outside this crate (a lesson's advisor): anything
/// that turns a perception into a command, step by step.
pub trait DriverLogic: Send + fmt::Debug {
    fn command(&mut self, p: &Perception, dt_s: f64, lim: &Limits) -> Command;
    /// A copy with the same state (a world can be cloned).
    fn clone_box(&self) -> Box<dyn DriverLogic>;
}

/// A [`DriverLogic`] as a [`Driver`].
#[derive(Debug)]
pub struct Custom(pub Box<dyn DriverLogic>);

impl Clone for Custom {
    fn clone(&self) -> Self {
        Self(self.0.clone_box())
    }
}

impl PartialEq for Custom {
    /// Two drivers of unknown logic are never known to be equal.
    fn eq(&self, _: &Self) -> bool {
        false
    }
}

/// One car's driver, with its state.
#[derive(Debug, Clone, PartialEq)]
pub enum Driver {
    Human(Human),
    NonAdaptive(NonAdaptive),
    Paper(PaperRule),
    Glide(Glide),
    Custom(Custom),
}

impl Driver {
    /// A driver of this kind with its default parameters; `seed` gives a
    /// human its own speed-keeping noise.
    #[must_use]
    pub fn new(kind: DriverKind, seed: u64) -> Self {
        match kind {
            DriverKind::Human => Self::Human(Human::new(crate::human::FITTED, seed)),
            DriverKind::NonAdaptive => Self::NonAdaptive(NonAdaptive {
                target_mps: PAPER_TARGET_MPS,
            }),
            DriverKind::Paper => Self::Paper(PaperRule::new(PAPER_TARGET_MPS)),
            DriverKind::Glide => Self::Glide(Glide::default()),
        }
    }

    /// A driver of this kind whose speed never exceeds `cap_mps` (one cap
    /// for every driver of a comparison): the human's desired speed and
    /// its wobble clipped to it, the non-adaptive car's and the paper
    /// rule's target, glide's maximum.
    #[must_use]
    pub fn capped(kind: DriverKind, seed: u64, cap_mps: f64) -> Self {
        match Self::new(kind, seed) {
            Self::Human(h) => Self::Human(h.capped(cap_mps)),
            Self::NonAdaptive(_) => Self::NonAdaptive(NonAdaptive {
                target_mps: cap_mps,
            }),
            Self::Paper(_) => Self::Paper(PaperRule::new(cap_mps)),
            Self::Glide(mut g) => {
                g.params.max_mps = Some(cap_mps);
                Self::Glide(g)
            }
            other @ Self::Custom(_) => other,
        }
    }

    /// Its kind; `None` for a custom driver.
    #[must_use]
    pub fn kind(&self) -> Option<DriverKind> {
        match self {
            Self::Human(_) => Some(DriverKind::Human),
            Self::NonAdaptive(_) => Some(DriverKind::NonAdaptive),
            Self::Paper(_) => Some(DriverKind::Paper),
            Self::Glide(_) => Some(DriverKind::Glide),
            Self::Custom(_) => None,
        }
    }

    /// The command for this step. Whatever the driver, a car inside a
    /// crossing zone does not slow down until it is out, and speeds up to
    /// [`CLEARING_MPS`] if it is slower.
    pub fn command(&mut self, p: &Perception, dt_s: f64, lim: &Limits) -> Command {
        let mut c = match self {
            Self::Human(h) => h.command(p, dt_s, lim),
            Self::NonAdaptive(n) => n.command(p, lim),
            Self::Paper(r) => r.command(p, lim),
            Self::Glide(g) => g.command(p, lim),
            Self::Custom(c) => c.0.command(p, dt_s, lim),
        };
        let clear = CLEARING_MPS.min(p.speed_limit_mps);
        if p.clearing {
            // Out at the speed it came in (the stop-line rule let it in on
            // that speed), and no slower than the clearing speed.
            let floor = if p.v_mps < clear {
                speed_keeping(p.v_mps, clear, lim)
            } else {
                0.0
            };
            c.a_mps2 = c.a_mps2.max(floor);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn driver_names_round_trip_and_unknown_is_named() {
        for k in DriverKind::ALL {
            assert_eq!(k.name().parse::<DriverKind>(), Ok(k));
        }
        let err = "robot".parse::<DriverKind>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown driver \"robot\": expected one of human, non-adaptive, paper, glide"
        );
    }
}
