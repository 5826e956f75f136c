//! The student's driving code as the station's simulator calls it: each
//! proxy here is a driver part (`Advisor`, a speed rule, a trust, the
//! capstone's parts) whose every call crosses to the subject process.
//! A call that fails (a panic, a late or garbled answer, a subject that
//! ended, a number that is not finite) is kept as the run's
//! [`Remote::failure`] and answered with
//! what makes the car safest (NaN: the harness holds the car; no light:
//! red), so the scenario still ends and the verdict names the failure.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use lessons::subject::{Answer, Value};
use serde::de::DeserializeOwned;
use serde::Serialize;
use vehicle::perception::Perception;
use vehicle::signal::Signal;

use super::subject::Subject;

/// A subject shared by every proxy of one run, and the first failure.
#[derive(Clone)]
pub struct Remote {
    subject: Arc<Mutex<Subject>>,
    failure: Arc<Mutex<Option<String>>>,
    deadline: Duration,
}

impl std::fmt::Debug for Remote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Remote").finish_non_exhaustive()
    }
}

fn arg(x: &impl Serialize) -> Value {
    Value::serialized(x).unwrap_or(Value::Null)
}

impl Remote {
    #[must_use]
    pub fn new(subject: Subject, deadline: Duration) -> Self {
        Self {
            subject: Arc::new(Mutex::new(subject)),
            failure: Arc::new(Mutex::new(None)),
            deadline,
        }
    }

    /// The first call that failed, said in the lesson's terms.
    #[must_use]
    pub fn failure(&self) -> Option<String> {
        self.failure.lock().ok().and_then(|f| f.clone())
    }

    fn fail(&self, why: String) {
        if let Ok(mut f) = self.failure.lock() {
            f.get_or_insert(why);
        }
    }

    /// `name(args)` answered as `R`; `None` (and the failure kept) if not.
    #[must_use]
    pub fn call<R: DeserializeOwned>(&self, name: &str, args: Vec<Value>) -> Option<R> {
        // After a failure, nothing more is asked: the run is decided.
        if self.failure().is_some() {
            return None;
        }
        let answer = match self.subject.lock() {
            // No arguments: `()`, as serde reads a unit.
            Ok(mut s) => {
                let args = if args.is_empty() {
                    Value::Null
                } else {
                    Value::Array(args)
                };
                s.call(name, args, self.deadline)
            }
            Err(_) => return None,
        };
        match answer {
            Ok(Answer::Value(v)) => match v.deserialized() {
                Ok(r) => Some(r),
                Err(e) => {
                    self.fail(format!("`{name}` answered {v:?}: {e}"));
                    None
                }
            },
            Ok(Answer::Panicked(m)) => {
                self.fail(format!("`{name}` panicked: {m}"));
                None
            }
            Ok(Answer::Refused(m)) => {
                self.fail(format!("`{name}` could not be called: {m}"));
                None
            }
            Err(f) => {
                self.fail(format!("`{name}`: {f}"));
                None
            }
        }
    }

    /// `name(args)` answered as a finite number; NaN (and the failure
    /// kept) if not: a car cannot drive a speed or an acceleration of NaN.
    #[must_use]
    pub fn number(&self, name: &str, args: Vec<Value>) -> f64 {
        match self.call::<f64>(name, args) {
            Some(x) if x.is_finite() => x,
            Some(x) => {
                self.fail(format!(
                    "`{name}` answered {x}, not a number a car can drive"
                ));
                f64::NAN
            }
            None => f64::NAN,
        }
    }

    /// A new object (an advisor, a car's parts) in the subject: its handle.
    #[must_use]
    pub fn make(&self) -> u64 {
        self.call("new", Vec::new()).unwrap_or(0)
    }

    fn clone_handle(&self, h: u64) -> u64 {
        self.call("clone", vec![arg(&h)]).unwrap_or(0)
    }
}

/// An advisor in the subject (lesson 11; the capstone's part too).
#[derive(Debug)]
pub struct RemoteAdvisor {
    pub remote: Remote,
    pub handle: u64,
}

impl Clone for RemoteAdvisor {
    fn clone(&self) -> Self {
        Self {
            remote: self.remote.clone(),
            handle: self.remote.clone_handle(self.handle),
        }
    }
}

impl lessons::drive::Advisor for RemoteAdvisor {
    fn advise(&mut self, p: &Perception) -> f64 {
        self.remote
            .number("advise", vec![arg(&self.handle), arg(p)])
    }
}

/// Lesson 10's speed rule in the subject.
#[must_use]
pub fn speed_rule(remote: &Remote) -> lessons::drive::SpeedFn {
    let r = remote.clone();
    Arc::new(move |dx, v, target, light: &Signal| {
        r.number(
            "paper_speed",
            vec![arg(&dx), arg(&v), arg(&target), arg(light)],
        )
    })
}

/// Lesson 12's trust in the light, in the subject.
#[must_use]
pub fn trust_rule(remote: &Remote) -> lessons::drive::TrustFn {
    let r = remote.clone();
    Arc::new(move |predicted, age, timeout| {
        r.call::<Option<Signal>>(
            "trusted_light",
            vec![arg(&predicted), arg(&age), arg(&timeout)],
        )
        .flatten()
    })
}

/// The capstone's parts, each in the subject (a handle each: a clone is
/// a copy of the car's parts there).
#[derive(Debug)]
pub struct RemotePart {
    pub remote: Remote,
    pub handle: u64,
}

impl Clone for RemotePart {
    fn clone(&self) -> Self {
        Self {
            remote: self.remote.clone(),
            handle: self.remote.clone_handle(self.handle),
        }
    }
}

impl lessons::capstone::Localise for RemotePart {
    fn distance_m(&mut self, measured_m: f64, t_s: f64) -> f64 {
        self.remote.number(
            "distance_m",
            vec![arg(&self.handle), arg(&measured_m), arg(&t_s)],
        )
    }
}

impl lessons::capstone::Trust for RemotePart {
    fn trusted(&mut self, predicted: Option<Signal>, age_s: Option<f64>) -> Option<Signal> {
        self.remote
            .call::<Option<Signal>>(
                "trusted",
                vec![arg(&self.handle), arg(&predicted), arg(&age_s)],
            )
            .flatten()
    }
}

impl lessons::drive::Advisor for RemotePart {
    fn advise(&mut self, p: &Perception) -> f64 {
        self.remote
            .number("advise", vec![arg(&self.handle), arg(p)])
    }
}

impl lessons::capstone::Follow for RemotePart {
    fn accel(&mut self, v_mps: f64, gap_m: f64, leader_mps: f64) -> f64 {
        self.remote.number(
            "follow",
            vec![
                arg(&self.handle),
                arg(&v_mps),
                arg(&gap_m),
                arg(&leader_mps),
            ],
        )
    }
}

/// The capstone's car of parts in the subject.
#[must_use]
pub fn capstone_parts(
    remote: &Remote,
) -> lessons::capstone::Parts<RemotePart, RemotePart, RemotePart, RemotePart> {
    let part = || RemotePart {
        remote: remote.clone(),
        handle: remote.make(),
    };
    lessons::capstone::Parts {
        localise: part(),
        trust: part(),
        advisor: part(),
        follow: part(),
    }
}
