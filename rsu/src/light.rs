//! The running light as the RSU node serves it: a [`Controller`] and the
//! edits an operator may ask for, through the `~set_plan` service or the
//! `~green_s`, `~red_s` and `~mode` parameters. Validation, the answer and
//! what the parameters must be put back to all live here, without ROS; the
//! node only moves values between this and the wire.

use std::time::Duration;

use crate::controller::{Checkpoint, Controller, ResumeError};
use crate::plan::{Mode, PlanConfig, PlanError, SignalPlan, UnknownMode};
use crate::spat::Spat;

/// What an operator asks for: a mode and the two durations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edit {
    pub mode: Mode,
    pub green_s: f64,
    pub red_s: f64,
}

impl Edit {
    /// An edit as the `SetPlan` service carries it (the mode by name).
    pub fn from_request(mode: &str, green_s: f64, red_s: f64) -> Result<Self, EditRefused> {
        Ok(Self {
            mode: mode.parse()?,
            green_s,
            red_s,
        })
    }
}

/// An accepted edit.
#[derive(Debug, Clone, PartialEq)]
pub struct Accepted {
    /// When it takes effect (the next phase boundary; at once in manual).
    pub at: Duration,
    /// How long from the edit until then.
    pub takes_effect_in: Duration,
    /// The plan the light runs from then on.
    pub plan: PlanConfig,
}

impl Accepted {
    /// The answer the operator reads.
    #[must_use]
    pub fn message(&self) -> String {
        format!(
            "accepted: takes effect at the next phase boundary, in {:.1} s",
            self.takes_effect_in.as_secs_f64()
        )
    }
}

/// Why an edit was refused; a refused edit changes nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditRefused {
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error("mode: {0}")]
    Mode(#[from] UnknownMode),
    #[error("the parameters only show the plan on a real lot (anyone on the network can set them): edit it from the station (`~set_plan`)")]
    ShowOnly,
    #[error("{param}: {value} is not {expected}")]
    Param {
        param: &'static str,
        /// What the parameter server holds, described (`"abc" (a string)`).
        value: String,
        expected: &'static str,
    },
}

/// A parameter's value as the parameter server holds it, whatever its type.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// An integer or a double.
    Number(f64),
    Text(String),
    /// Any other type (bool, list, dict, ...), described.
    Other(String),
    /// Not set (deleted).
    Missing,
}

impl ParamValue {
    fn describe(&self) -> String {
        match self {
            Self::Number(x) => format!("{x}"),
            Self::Text(s) => format!("{s:?} (a string)"),
            Self::Other(what) => what.clone(),
            Self::Missing => "nothing (the parameter is not set)".to_owned(),
        }
    }

    fn number(&self, param: &'static str) -> Result<f64, EditRefused> {
        match self {
            Self::Number(x) => Ok(*x),
            other => Err(EditRefused::Param {
                param,
                value: other.describe(),
                expected: "a number of seconds",
            }),
        }
    }

    fn mode(&self, param: &'static str) -> Result<Mode, EditRefused> {
        match self {
            Self::Text(s) => Ok(s.parse()?),
            other => Err(EditRefused::Param {
                param,
                value: other.describe(),
                expected: "a mode name (crosswalk, four-way or manual)",
            }),
        }
    }
}

/// The node's three parameters as read from the server.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub green_s: ParamValue,
    pub red_s: ParamValue,
    pub mode: ParamValue,
}

impl Params {
    /// The parameters that show `plan`.
    #[must_use]
    pub fn of(plan: &PlanConfig) -> Self {
        Self {
            green_s: ParamValue::Number(plan.green_s),
            red_s: ParamValue::Number(plan.red_s),
            mode: ParamValue::Text(plan.mode.name().to_owned()),
        }
    }
}

/// The parameter names, as the node registers them (private to the node).
pub const GREEN_PARAM: &str = "~green_s";
pub const RED_PARAM: &str = "~red_s";
pub const MODE_PARAM: &str = "~mode";

/// What reading the parameters led to.
#[derive(Debug, Clone, PartialEq)]
pub enum Reconciled {
    /// They show the plan already.
    Unchanged,
    /// They asked for an edit, which was accepted; the parameters already
    /// show it.
    Accepted(Accepted),
    /// They asked for something refused: put them back to `restore`.
    Refused {
        why: EditRefused,
        restore: PlanConfig,
    },
}

/// The RSU's light with its edits.
#[derive(Debug, Clone)]
pub struct Light {
    controller: Controller,
}

impl Light {
    /// Run `plan` from `start`.
    #[must_use]
    pub fn new(plan: SignalPlan, start: Duration) -> Self {
        Self {
            controller: Controller::new(plan, start),
        }
    }

    /// Go on from a checkpoint (a restarted RSU).
    pub fn resume(cp: Checkpoint) -> Result<Self, ResumeError> {
        Ok(Self {
            controller: Controller::resume(cp)?,
        })
    }

    /// Where the light is, for [`resume`](Self::resume).
    #[must_use]
    pub fn checkpoint(&self) -> Checkpoint {
        self.controller.checkpoint()
    }

    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The SPaT at `now`.
    pub fn snapshot(&mut self, now: Duration) -> Spat {
        self.controller.snapshot(now)
    }

    /// The plan in force now.
    #[must_use]
    pub fn current(&self) -> &PlanConfig {
        self.controller.plan().config()
    }

    /// An accepted edit not yet in force.
    #[must_use]
    pub fn pending(&self) -> Option<&PlanConfig> {
        self.controller.pending().map(SignalPlan::config)
    }

    /// The last accepted plan (pending, else current): what the
    /// parameters show, and what a refusal restores.
    #[must_use]
    pub fn latest(&self) -> &PlanConfig {
        self.pending().unwrap_or_else(|| self.current())
    }

    /// Ask for `edit` at `now`: the latest plan with its mode and
    /// durations replaced, validated, at the next phase boundary.
    pub fn edit(&mut self, edit: Edit, now: Duration) -> Result<Accepted, EditRefused> {
        let mut cfg = self.latest().clone();
        cfg.mode = edit.mode;
        cfg.green_s = edit.green_s;
        cfg.red_s = edit.red_s;
        let plan = SignalPlan::new(cfg.clone())?;
        let at = self.controller.edit(plan, now)?;
        Ok(Accepted {
            at,
            takes_effect_in: at.saturating_sub(now),
            plan: cfg,
        })
    }

    /// Compare the parameters with the latest plan and act on a
    /// difference: an edit, or a refusal that says what to restore. With
    /// `show_only` the parameters only show the plan: any change is put
    /// back (the parameter server cannot say who made it, so on a real lot
    /// only the `~set_plan` service, which can, edits the light).
    pub fn reconcile(&mut self, params: &Params, now: Duration, show_only: bool) -> Reconciled {
        if *params == Params::of(self.latest()) {
            return Reconciled::Unchanged;
        }
        if show_only {
            return Reconciled::Refused {
                why: EditRefused::ShowOnly,
                restore: self.latest().clone(),
            };
        }
        let edit = (|| {
            Ok(Edit {
                green_s: params.green_s.number(GREEN_PARAM)?,
                red_s: params.red_s.number(RED_PARAM)?,
                mode: params.mode.mode(MODE_PARAM)?,
            })
        })();
        match edit.and_then(|e| self.edit(e, now)) {
            Ok(a) => Reconciled::Accepted(a),
            Err(why) => Reconciled::Refused {
                why,
                restore: self.latest().clone(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::LightState;

    const S: Duration = Duration::from_secs(1);

    fn light() -> Light {
        Light::new(
            SignalPlan::fixed(&["north", "east"], Mode::Crosswalk, 25.0, 25.0).unwrap(),
            Duration::ZERO,
        )
    }

    fn params(green: ParamValue, red: ParamValue, mode: &str) -> Params {
        Params {
            green_s: green,
            red_s: red,
            mode: ParamValue::Text(mode.into()),
        }
    }

    #[test]
    fn an_edit_is_pending_until_the_boundary_then_current() {
        let mut l = light();
        let a = l
            .edit(
                Edit {
                    mode: Mode::Crosswalk,
                    green_s: 30.0,
                    red_s: 25.0,
                },
                10 * S,
            )
            .unwrap();
        assert_eq!(a.at, 25 * S);
        assert_eq!(a.takes_effect_in, 15 * S);
        assert_eq!(
            a.message(),
            "accepted: takes effect at the next phase boundary, in 15.0 s"
        );
        assert_eq!(l.current().green_s, 25.0);
        assert_eq!(l.pending().map(|p| p.green_s), Some(30.0));
        assert_eq!(l.latest().green_s, 30.0);
        // The red after it still runs the old plan's phase order; the next
        // green is the new one.
        let spat = l.snapshot(50 * S);
        assert_eq!(spat.groups[0].state, LightState::Green);
        assert_eq!(l.current().green_s, 30.0);
        assert_eq!(l.pending(), None);
    }

    #[test]
    fn a_refused_edit_changes_nothing() {
        let mut l = light();
        let before = (l.current().clone(), l.pending().cloned());
        let err = l
            .edit(
                Edit {
                    mode: Mode::Crosswalk,
                    green_s: -1.0,
                    red_s: 25.0,
                },
                S,
            )
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "green_s: -1 s is not a duration in (0, 3600] s"
        );
        assert_eq!((l.current().clone(), l.pending().cloned()), before);
        let err = Edit::from_request("flying", 10.0, 10.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "mode: unknown mode \"flying\": expected crosswalk, four-way or manual"
        );
    }

    #[test]
    fn parameters_that_show_the_plan_change_nothing() {
        let mut l = light();
        let p = Params::of(l.latest());
        assert_eq!(l.reconcile(&p, S, false), Reconciled::Unchanged);
        // An integer parameter (`rosparam set /rsu/green_s 25`) is a number.
        let p = params(
            ParamValue::Number(25.0),
            ParamValue::Number(25.0),
            "crosswalk",
        );
        assert_eq!(l.reconcile(&p, S, false), Reconciled::Unchanged);
    }

    #[test]
    fn a_parameter_edit_is_applied_and_later_parameters_match_it() {
        let mut l = light();
        let p = params(
            ParamValue::Number(40.0),
            ParamValue::Number(10.0),
            "four-way",
        );
        let Reconciled::Accepted(a) = l.reconcile(&p, S, false) else {
            panic!("accepted")
        };
        assert_eq!(a.plan.mode, Mode::FourWay);
        assert_eq!(
            l.pending().map(|c| (c.green_s, c.red_s)),
            Some((40.0, 10.0))
        );
        // The same parameters, read again, are the pending plan: no edit.
        assert_eq!(l.reconcile(&p, 2 * S, false), Reconciled::Unchanged);
    }

    #[test]
    fn out_of_range_and_wrong_typed_parameters_are_refused_and_restored() {
        let mut l = light();
        let accepted = params(
            ParamValue::Number(30.0),
            ParamValue::Number(25.0),
            "crosswalk",
        );
        assert!(matches!(
            l.reconcile(&accepted, S, false),
            Reconciled::Accepted(_)
        ));
        let cases = [
            (
                params(
                    ParamValue::Number(0.0),
                    ParamValue::Number(25.0),
                    "crosswalk",
                ),
                "green_s: 0 s is not a duration in (0, 3600] s",
            ),
            (
                params(
                    ParamValue::Text("abc".into()),
                    ParamValue::Number(25.0),
                    "crosswalk",
                ),
                "~green_s: \"abc\" (a string) is not a number of seconds",
            ),
            (
                params(ParamValue::Number(30.0), ParamValue::Missing, "crosswalk"),
                "~red_s: nothing (the parameter is not set) is not a number of seconds",
            ),
            (
                params(ParamValue::Number(30.0), ParamValue::Number(25.0), "flying"),
                "mode: unknown mode \"flying\": expected crosswalk, four-way or manual",
            ),
            (
                Params {
                    mode: ParamValue::Other("true (a bool)".into()),
                    ..accepted.clone()
                },
                "~mode: true (a bool) is not a mode name (crosswalk, four-way or manual)",
            ),
        ];
        for (p, want) in cases {
            let Reconciled::Refused { why, restore } = l.reconcile(&p, 2 * S, false) else {
                panic!("refused: {p:?}")
            };
            assert_eq!(why.to_string(), want);
            // What is restored is the accepted (pending) plan, not the one
            // in force and not the refused values.
            assert_eq!(Params::of(&restore), accepted);
            assert_eq!(l.pending().map(|c| c.green_s), Some(30.0));
            assert_eq!(l.current().green_s, 25.0);
        }
    }

    #[test]
    fn parameters_that_only_show_the_plan_put_any_change_back() {
        let mut l = light();
        let valid = params(
            ParamValue::Number(12.0),
            ParamValue::Number(25.0),
            "crosswalk",
        );
        let Reconciled::Refused { why, restore } = l.reconcile(&valid, S, true) else {
            panic!("a valid change is put back too")
        };
        assert_eq!(why, EditRefused::ShowOnly);
        assert_eq!(restore.green_s, 25.0);
        assert_eq!((l.current().green_s, l.pending()), (25.0, None));
        assert_eq!(
            l.reconcile(&Params::of(l.latest()), S, true),
            Reconciled::Unchanged
        );
    }

    #[test]
    fn a_resumed_light_keeps_the_pending_edit_and_the_plan_in_force() {
        let mut l = light();
        l.edit(
            Edit {
                mode: Mode::Crosswalk,
                green_s: 12.0,
                red_s: 25.0,
            },
            10 * S,
        )
        .unwrap();
        let mut r = Light::resume(l.checkpoint()).unwrap();
        assert_eq!(r.current().green_s, 25.0);
        assert_eq!(r.pending().map(|p| p.green_s), Some(12.0));
        assert_eq!(r.snapshot(60 * S), l.snapshot(60 * S));
        assert_eq!(r.current().green_s, 12.0);
    }
}
