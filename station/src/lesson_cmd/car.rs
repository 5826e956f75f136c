//! A launch's `driver: lesson-N` in a car: the car's node is the
//! station's own (`station node vehicle`); the student's program runs
//! beside it as a subject, in its limits (and sandbox where the machine
//! has one), and is asked at every control step with a deadline
//! ([`STEP_DEADLINE`]). A late, crashed or non-finite answer hands the car
//! to the node's own safe driver (the non-adaptive car: the paper's
//! 5 mph, a stop at every red it would reach) for the rest of the run,
//! and the node says why on its log, which the console shows.

use std::path::PathBuf;
use std::time::Duration;

use lessons::catalogue::{Kind, Lesson};
use vehicle::params::Limits;
use vehicle::perception::{Command, Perception};
use vehicle::{Custom, Driver, DriverKind, DriverLogic};

use super::jail::Jail;
use super::remote::{self, Remote, RemoteAdvisor};
use super::subject::Subject;

/// How long the student's code may take to answer one control step.
pub const STEP_DEADLINE: Duration = Duration::from_millis(20);

/// `station node vehicle`'s own arguments beyond the car's.
#[derive(Debug, Clone, clap::Args)]
pub struct LessonDriver {
    /// The driving lesson whose program drives this car (a launch's
    /// `driver: lesson-N`).
    #[arg(long = "lesson", value_name = "N", requires = "subject")]
    pub lesson: Option<u8>,
    /// That lesson's program (`station lesson run N` built it).
    #[arg(long = "subject", value_name = "EXE", requires = "lesson")]
    pub subject: Option<PathBuf>,
}

/// The student's part as a driver, with the node's own safe driver to
/// hand over to.
struct InCar {
    remote: Remote,
    student: Driver,
    safe: Driver,
    lesson: u8,
    handed_over: bool,
}

impl std::fmt::Debug for InCar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InCar")
            .field("lesson", &self.lesson)
            .field("handed_over", &self.handed_over)
            .finish_non_exhaustive()
    }
}

impl DriverLogic for InCar {
    fn command(&mut self, p: &Perception, dt_s: f64, lim: &Limits) -> Command {
        if !self.handed_over {
            let c = self.student.command(p, dt_s, lim);
            let finite = c.a_mps2.is_finite() && c.target_mps.is_finite();
            match self.remote.failure() {
                None if finite => return c,
                why => {
                    self.handed_over = true;
                    tracing::warn!(
                        "lesson {}'s driver failed ({}): the car's own safe driver (non-adaptive) drives the rest of the run",
                        self.lesson,
                        why.unwrap_or_else(|| "a command that is not a number".into())
                    );
                }
            }
        }
        self.safe.command(p, dt_s, lim)
    }

    fn clone_box(&self) -> Box<dyn DriverLogic> {
        // A car's node drives one car: a clone starts on the safe driver.
        Box::new(InCar {
            remote: self.remote.clone(),
            student: self.safe.clone(),
            safe: self.safe.clone(),
            lesson: self.lesson,
            handed_over: true,
        })
    }
}

/// The driver of lesson `l` from its program `exe`, asked across the
/// process boundary with [`STEP_DEADLINE`].
///
/// # Errors
/// Not a driving lesson, or its program cannot start.
pub fn driver(l: &Lesson, exe: &std::path::Path) -> anyhow::Result<Driver> {
    if l.kind != Kind::Driving {
        anyhow::bail!("lesson {} is not a driving lesson", l.number);
    }
    let jail = if Jail::available() {
        Jail::sandbox(&[], &[])?
    } else {
        Jail::none()
    };
    let remote = Remote::new(Subject::start(&jail, exe)?, STEP_DEADLINE);
    let student = match l.number {
        10 => lessons::drive::paper_lesson(remote::speed_rule(&remote)),
        12 => lessons::drive::fallback_lesson(remote::trust_rule(&remote)),
        16 => lessons::capstone::driver(remote::capstone_parts(&remote)),
        _ => lessons::drive::advised(RemoteAdvisor {
            remote: remote.clone(),
            handle: remote.make(),
        }),
    };
    Ok(Driver::Custom(Custom(Box::new(InCar {
        remote,
        student,
        safe: Driver::new(DriverKind::NonAdaptive, 1),
        lesson: l.number,
        handed_over: false,
    }))))
}

/// `station node vehicle`: the car's node, with the lesson's driver if
/// one is given.
///
/// # Errors
/// The node's, or the lesson driver's.
pub fn run(a: &vehicle::node::car::Args, lesson: &LessonDriver) -> anyhow::Result<()> {
    match (lesson.lesson, &lesson.subject) {
        (Some(n), Some(exe)) => {
            let l = lessons::catalogue::lesson_by_number(n)
                .ok_or_else(|| anyhow::anyhow!("--lesson {n}: there is no lesson {n}"))?;
            vehicle::node::car::run_with(a, driver(l, exe)?)
        }
        _ => vehicle::node::car::run(a),
    }
}
