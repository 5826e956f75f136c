//! The `rsu` node: a thin shell that serves a [`Light`] on ROS1. It runs
//! the light in ROS time (so `/clock` drives it under `use_sim_time`) and
//! publishes, per approach, the paper's three topics under
//! `/light/<approach>/` (latched, and again every second), and the full
//! `intersection_msgs/Spat` on `/spat` (latched, at 10 Hz and at every
//! phase boundary). Edits arrive through the `~set_plan` service or the
//! `~green_s`, `~red_s`, `~mode` parameters; [`Light`] decides, and a
//! refusal puts the parameters back.
//!
//! Nothing is published before the node knows the time (under `/clock`,
//! ROS time reads 0 until the first tick: a SPaT sent then would be the
//! light at t = 0, not now). With `--state` a restarted node goes on with
//! the cycle and the plan it was running ([`crate::state_file`]). Orders
//! (`~set_plan`, `shutdown`) are taken only from `--operator` hosts and
//! this machine ([`ros_glue::access`]); `~status` shows the plan and what
//! was refused.

mod all_stop;
mod args;
mod boards;
mod clock;
mod params;
mod topics;

use boards::Boards;
use clock::{known_now, wait_for};
use params::{read_params, write_params};
use topics::PaperTopics;

use args::{keygen, signer, ticket};
pub use args::{Args, Command};

use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use anyhow::{anyhow, Context, Result};
use ros_glue::msg::intersection_msgs::{
    RsuStatus, SetPlan, SetPlanReq, SetPlanRes, Spat as SpatMsg,
};
use ros_glue::msg::std_msgs;
use ros_glue::node::publish_latched;

use crate::light::{Edit, Light, Reconciled};
use crate::ros::{sign, spat_msg};
use crate::timing::{Timing, SPAT_PERIOD};
use crate::{PlanConfig, SignalPlan};

/// The plan the arguments ask for, checked before any ROS traffic.
pub fn plan_config(a: &Args) -> Result<PlanConfig> {
    if let Some(path) = &a.plan {
        let text = waypoints::yaml::read(path)?;
        return Ok(waypoints::yaml::from_str(
            &text,
            &path.display().to_string(),
        )?);
    }
    let (_, course) = waypoints::load_course_or_builtin(&a.course)?;
    Ok(PlanConfig::fixed(
        course.signal_groups(),
        a.mode,
        a.green_s,
        a.red_s,
    ))
}

/// The shared state of the node's threads.
struct Node {
    light: Light,
    /// ROS time of the light's t = 0.
    epoch: rosrust::Time,
    /// Where the light's state is kept (`--state`).
    state_file: Option<PathBuf>,
    resumed: bool,
    params_put_back: u32,
}

impl Node {
    fn now(&self) -> Duration {
        let ns = rosrust::now().nanos() - self.epoch.nanos();
        Duration::from_nanos(u64::try_from(ns).unwrap_or(0))
    }

    /// Keep the light's state (a failure is logged: the light runs on).
    fn save(&self) {
        if let Some(path) = &self.state_file {
            if let Err(e) = crate::state_file::save(path, self.epoch.nanos(), &self.light) {
                tracing::warn!("keeping the light's state: {e:#}");
            }
        }
    }

    /// Act on what the parameters say now: an edit, or put them back.
    fn reconcile_params(&mut self, now: Duration, show_only: bool) {
        match self.light.reconcile(&read_params(), now, show_only) {
            Reconciled::Unchanged => {}
            Reconciled::Accepted(acc) => {
                log_accepted(&acc, "parameters");
                self.save();
            }
            Reconciled::Refused { why, restore } => {
                tracing::warn!(%why, "parameter change refused; parameters restored");
                self.params_put_back = self.params_put_back.saturating_add(1);
                write_params(&restore);
            }
        }
    }

    /// The light now: the time, its snapshot, the time to its next
    /// boundary, and the status to report.
    fn look(&mut self) -> (Duration, crate::Spat, Duration, RsuStatus) {
        let now = self.now();
        let spat = self.light.snapshot(now);
        let to_boundary = self
            .light
            .controller()
            .phase_end()
            .map_or(SPAT_PERIOD, |end| end.saturating_sub(now));
        (now, spat, to_boundary, self.status())
    }

    fn status(&self) -> RsuStatus {
        let (cur, pending) = (self.light.current(), self.light.pending());
        let r = ros_glue::access::refusals();
        RsuStatus {
            header: std_msgs::Header {
                stamp: rosrust::now(),
                ..Default::default()
            },
            mode: cur.mode.name().to_owned(),
            green_s: cur.green_s,
            red_s: cur.red_s,
            plan_pending: pending.is_some(),
            pending_green_s: pending.map_or(-1.0, |p| p.green_s),
            pending_red_s: pending.map_or(-1.0, |p| p.red_s),
            resumed: self.resumed,
            refused_shutdown: u32::try_from(r.shutdown()).unwrap_or(u32::MAX),
            refused_set_plan: u32::try_from(r.service()).unwrap_or(u32::MAX),
            params_put_back: self.params_put_back,
            last_refusal: r.last(),
        }
    }
}

fn lock(s: &Mutex<Node>) -> Result<MutexGuard<'_, Node>> {
    s.lock()
        .map_err(|_| anyhow!("the RSU state lock is poisoned"))
}

fn log_accepted(a: &crate::light::Accepted, via: &str) {
    tracing::info!(
        via,
        mode = %a.plan.mode,
        green_s = a.plan.green_s,
        red_s = a.plan.red_s,
        takes_effect_in_s = a.takes_effect_in.as_secs_f64(),
        "plan edit accepted"
    );
}

/// Send `status` if [`Timing::status_due`] says so; `last` is the last
/// sent.
fn publish_status(
    publisher: &rosrust::Publisher<RsuStatus>,
    timing: &mut Timing,
    last: &mut Option<RsuStatus>,
    now: Duration,
    status: RsuStatus,
) {
    let bare = |s: &RsuStatus| RsuStatus {
        header: std_msgs::Header::default(),
        ..s.clone()
    };
    let changed = last.as_ref().is_none_or(|l| bare(l) != bare(&status));
    if !timing.status_due(now, changed) {
        return;
    }
    if publisher.send(status.clone()).is_err() {
        tracing::warn!("could not publish ~status");
    }
    timing.status_sent(now);
    *last = Some(status);
}

/// The `~set_plan` service's answer to `req`.
fn answer(state: &Mutex<Node>, req: &SetPlanReq) -> Result<SetPlanRes, String> {
    let mut s = state
        .lock()
        .map_err(|_| "the RSU state lock is poisoned".to_owned())?;
    let now = s.now();
    let result =
        Edit::from_request(&req.mode, req.green_s, req.red_s).and_then(|e| s.light.edit(e, now));
    Ok(match result {
        Ok(a) => {
            log_accepted(&a, "~set_plan");
            s.save();
            write_params(&a.plan);
            SetPlanRes {
                ok: true,
                message: a.message(),
                takes_effect_in_s: a.takes_effect_in.as_secs_f64(),
            }
        }
        Err(why) => {
            tracing::warn!(%why, "plan edit refused");
            SetPlanRes {
                ok: false,
                message: why.to_string(),
                takes_effect_in_s: -1.0,
            }
        }
    })
}

/// The light to run and its epoch: the state file's, or a fresh one from
/// the arguments (ROS time must be known first).
fn start_light(a: &Args, plan: SignalPlan) -> Result<Option<Node>> {
    let groups = plan.groups().to_vec();
    let resumed = a
        .state
        .as_deref()
        .map(|p| crate::state_file::load(p, &groups))
        .transpose()?
        .flatten();
    let node = |light, epoch, resumed| Node {
        light,
        epoch,
        state_file: a.state.clone(),
        resumed,
        params_put_back: 0,
    };
    let node = if let Some((epoch_ns, light)) = resumed {
        tracing::info!(state = %a.state.as_deref().map(|p| p.display().to_string()).unwrap_or_default(),
            mode = %light.current().mode, green_s = light.current().green_s, red_s = light.current().red_s,
            pending = light.pending().is_some(), "resuming the light from its state file");
        node(light, rosrust::Time::from_nanos(epoch_ns), true)
    } else {
        let epoch = match a.epoch_s {
            Some(t) => rosrust::Time::from_nanos((t * 1e9).round() as i64),
            None => match known_now() {
                Some(t) => t,
                None => return Ok(None),
            },
        };
        node(Light::new(plan, Duration::ZERO), epoch, false)
    };
    if known_now().is_none() || !wait_for(node.epoch) {
        return Ok(None);
    }
    node.save();
    Ok(Some(node))
}

/// A phase change in the log: its number and each group's state.
fn log_phase(spat: &crate::Spat) {
    let states: Vec<String> = spat
        .groups
        .iter()
        .map(|g| format!("{}={:?}", g.name, g.state))
        .collect();
    tracing::info!(phase = spat.seq, states = %states.join(" "), "phase change");
}

/// The plan the arguments give, and the epoch checked.
fn checked_plan(a: &Args) -> Result<SignalPlan> {
    let plan = SignalPlan::new(plan_config(a)?).context("the signal plan")?;
    if let Some(t) = a.epoch_s.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(anyhow!("--epoch-s {t}: expected seconds, at least 0"));
    }
    Ok(plan)
}

/// Where each SPaT goes: `/spat` (signed when the RSU signs) and the
/// standard's broadcast when `--v2x` asks for it.
struct SpatOut {
    ros: rosrust::Publisher<SpatMsg>,
    signer: Option<crate::auth::Signer>,
    v2x: Option<crate::broadcast::Broadcast>,
    /// ROS time of the controller's start.
    epoch: rosrust::Time,
}

impl SpatOut {
    /// The ways out the arguments ask for (`--v2x` starts the broadcast).
    fn new(
        a: &Args,
        ros: rosrust::Publisher<SpatMsg>,
        signer: Option<crate::auth::Signer>,
        epoch: rosrust::Time,
    ) -> Result<Self> {
        let v2x = a
            .v2x
            .map(|g| {
                crate::broadcast::Broadcast::start(
                    &a.course,
                    g,
                    a.v2x_interface,
                    a.v2x_station_id,
                    ticket(a)?,
                )
            })
            .transpose()?;
        Ok(Self {
            ros,
            signer,
            v2x,
            epoch,
        })
    }

    fn send(&mut self, spat: &crate::Spat, now: Duration, queues: &[crate::sightings::Queue]) {
        let mut msg = spat_msg(spat, "intersection", self.epoch, queues);
        if let Some(s) = &mut self.signer {
            sign(&mut msg, s);
        }
        if self.ros.send(msg).is_err() {
            tracing::warn!("could not publish /spat");
        }
        if let Some(b) = &mut self.v2x {
            let at_s = self.epoch.seconds() + spat.timestamp.as_secs_f64();
            b.tick(spat, at_s, now);
        }
    }
}

/// Run the node until ROS shuts down (or `--run-for-s`).
pub fn run(a: &Args) -> Result<()> {
    if let Some(Command::Keygen { dir }) = &a.command {
        return keygen(dir);
    }
    let signer = signer(a)?;
    let plan = checked_plan(a)?;
    let transports = Boards::transports(a)?;
    let operators = ros_glue::access::Operators::with(&a.operators).context("--operator")?;
    // Kept for the node's life: the master's thread runs until the process ends.
    let _master = ros_glue::master::start(a.embedded_master)?;
    ros_glue::node::init_with(&a.name, a.sim_time, operators.clone())?;
    let groups = plan.groups().to_vec();
    // Advertised at once (subscribers connect now, as they always did),
    // sent to only once the time is known.
    let paper = PaperTopics::advertise(&groups)?;
    // Latched: a simulator that holds /clock until it hears the light gets
    // the last SPaT when it connects, however late that is.
    let spat_pub = publish_latched::<SpatMsg>("/spat", 10)?;
    let status_pub = publish_latched::<RsuStatus>("~status", 2)?;
    let Some(node) = start_light(a, plan)? else {
        return ros_glue::node::check_not_displaced();
    };
    let cfg = node.light.latest().clone();
    let state = Arc::new(Mutex::new(node));
    let boards = Boards::start(transports, &groups)?;
    write_params(&cfg);
    let service_state = Arc::clone(&state);
    let _service =
        ros_glue::node::service::<SetPlan, _>("~set_plan", operators.clone(), move |req| {
            answer(&service_state, &req)
        })?;

    tracing::info!(groups = ?groups, mode = %cfg.mode, green_s = cfg.green_s, red_s = cfg.red_s,
        spat = signer.as_ref().map_or("unsigned", |_| "signed"),
        key_id = signer.as_ref().map_or("", |s| s.key_id()),
        operators = %operators.describe(), "RSU running");
    let hold = Arc::new(Mutex::new(crate::all_stop::Hold::new(
        signer.as_ref().map(crate::auth::Signer::verifying_key),
    )));
    let _all_stop = all_stop::listen_to_all_stop(&hold)?;
    let out = SpatOut::new(a, spat_pub, signer, lock(&state)?.epoch)?;
    let cars = crate::cars::Cars::follow(&a.course, &a.cars)?;
    serve(
        a,
        &state,
        Outputs {
            out,
            paper,
            status_pub,
            boards,
        },
        (&hold, &cars),
    )?;
    ros_glue::node::check_not_displaced()
}

/// Where the node's loop sends: the SPaT, the paper's topics, its status
/// and the light boards.
struct Outputs {
    out: SpatOut,
    paper: PaperTopics,
    status_pub: rosrust::Publisher<RsuStatus>,
    boards: Boards,
}

/// The node's loop, until ROS shuts down (or `--run-for-s`): at each tick
/// the light looked at, the all-stop `hold` applied, the SPaT sent (with
/// the `cars`' queues), and at each boundary the boards, the paper's
/// topics, the saved state and the parameters.
fn serve(
    a: &Args,
    state: &Arc<Mutex<Node>>,
    mut o: Outputs,
    (hold, cars): (&Arc<Mutex<crate::all_stop::Hold>>, &crate::cars::Cars),
) -> Result<()> {
    let mut held = false;
    let mut timing = Timing::new();
    let mut last_status = None;
    while rosrust::is_ok() {
        let (now, spat, to_boundary, status) = lock(state)?.look();
        if a.run_for_s > 0.0 && now.as_secs_f64() >= a.run_for_s {
            break;
        }
        let due = timing.tick(now, spat.seq, to_boundary);
        publish_status(&o.status_pub, &mut timing, &mut last_status, now, status);
        let spat = all_stop::all_stop_applied(spat, hold, &mut held, &mut o.boards);
        o.out
            .send(&spat, now, &cars.queues(&spat, rosrust::now().seconds()));
        if due.phase_news() {
            // The board first: its heads change with the phase.
            o.boards.set_lights(&spat);
            log_phase(&spat);
        }
        o.boards.report(now);
        if due.paper {
            o.paper.send(&spat);
        }
        if due.save_state() {
            // After the boundary's messages went out: a slow disk must not
            // delay them.
            lock(state)?.save();
        }
        if due.params {
            // Read, decide and put back under the lock: a service edit in
            // between would otherwise be undone by parameters read before it.
            lock(state)?.reconcile_params(now, a.params_show_only);
        }
        rosrust::sleep(rosrust::Duration::from_nanos(
            i64::try_from(due.sleep.as_nanos()).unwrap_or(i64::MAX),
        ));
    }
    Ok(())
}
