//! Every field of a launch file checked before any process starts; each
//! error names the file, the field's path and the value.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use rsu::{PlanConfig, SignalPlan};

use super::keys::security;
use super::{DriverChoice, Launch, LaunchFile};

/// Most laps a simulated session may ask for (a lap of the lot is a
/// minute; this is more than a day).
const MAX_LAPS: f64 = 2000.0;
/// Most restarts a launch file may allow a child in a row.
const MAX_RESTARTS: u32 = 1000;

/// A ROS graph name's base: a letter, then letters, digits or `_`.
fn ros_name_ok(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// Every vehicle entry: a ROS name used once, a lane of the course, an
/// ssh destination that is one, a lesson driver that may drive.
fn check_vehicles(file: &LaunchFile, course: &waypoints::Course, source: &str) -> Result<()> {
    for (i, v) in file.vehicles.iter().enumerate() {
        let at = format!("{source}: vehicles[{i}]");
        if !ros_name_ok(&v.name) {
            bail!(
                "{at}.name: {:?} is not a ROS name (a letter, then letters, digits or _)",
                v.name
            );
        }
        if file.vehicles[..i].iter().any(|o| o.name == v.name) {
            bail!("{at}.name: {:?} is used twice", v.name);
        }
        if ["rsu", "sim"].contains(&v.name.as_str()) {
            bail!(
                "{at}.name: {:?} is the name of the session's {} node (two nodes of one name: the master would shut one down)",
                v.name,
                v.name
            );
        }
        if course.lane(&v.lane).is_none() {
            let lanes: Vec<&str> = course.lanes.iter().map(|l| l.name.as_str()).collect();
            bail!(
                "{at}.lane: {:?} is not a lane of course {:?} (it has {})",
                v.lane,
                course.name,
                lanes.join(", ")
            );
        }
        if let DriverChoice::Lesson(n) = v.driver {
            check_lesson_driver(&at, n, file.sim.is_some())?;
        }
        if v.host.is_some() && !v.start {
            bail!("{at}: host: and start: false disagree (who starts the car's node?)");
        }
        if let Some(h) = &v.host {
            ssh_destination(&format!("{at}.host"), h)?;
        }
        if let Some(g) = &v.gps {
            rsu::light_link::serial_spec(g, 9600, &format!("{at}.gps"))?;
        }
    }
    if let Some(h) = &file.light.host {
        ssh_destination(&format!("{source}: light.host"), h)?;
    }
    Ok(())
}

/// `h` as ssh takes a destination (a leading '-' would be an option).
fn ssh_destination(at: &str, h: &str) -> Result<()> {
    if h.is_empty() || h.starts_with('-') || h.chars().any(char::is_whitespace) {
        bail!("{at}: {h:?} is not an ssh destination (user@host)");
    }
    Ok(())
}

/// A lesson's driver runs from the student's built copy, on this machine,
/// and drives a real car (a launch with no simulator) only once the lesson
/// has passed its simulator scenarios.
fn check_lesson_driver(at: &str, n: u8, simulated: bool) -> Result<()> {
    // On a car's own computer (`host:`) too: the student's program is
    // checked there against this one (SHA-256) before the node starts.
    let exe = crate::lesson_cmd::lesson_exe(n);
    if !exe.is_file() {
        bail!(
            "{at}.driver: lesson-{n}: {} is not built yet: `station lesson run {n}` builds it",
            exe.display()
        );
    }
    if !simulated {
        // A real car: the station judges the copy again, now, with its own
        // tests and scenarios; progress.json is the student's file and
        // decides nothing here.
        let (passed, report) = crate::lesson_cmd::lesson_verdict(n)?;
        if !passed {
            bail!(
                "{at}.driver: lesson-{n} does not pass the station's verdict now, so it drives no real car:\n{}",
                report.trim_end()
            );
        }
    }
    Ok(())
}

impl Launch {
    pub(super) fn check(file: LaunchFile, source: &str, dir: Option<&Path>) -> Result<Self> {
        if file.name.trim().is_empty() {
            bail!("{source}: name: {:?} is empty", file.name);
        }
        let course_arg = match dir {
            Some(d)
                if !file.course.starts_with("builtin:")
                    && Path::new(&file.course).is_relative() =>
            {
                d.join(&file.course).display().to_string()
            }
            _ => file.course.clone(),
        };
        let (_, course) = waypoints::load_course_or_builtin(&course_arg)
            .with_context(|| format!("{source}: course: {:?}", file.course))?;
        let route = waypoints::Route::new(&course).map_err(|p| {
            anyhow!(
                "{source}: course: {:?}: {}",
                file.course,
                waypoints::validate::describe(&p)
            )
        })?;
        let plan = PlanConfig::fixed(
            course.signal_groups(),
            file.light.mode,
            file.light.green_s,
            file.light.red_s,
        );
        SignalPlan::new(plan.clone()).map_err(|e| anyhow!("{source}: light.{e}"))?;
        if let Some(b) = &file.light.board {
            b.args().map_err(|e| anyhow!("{source}: {e:#}"))?;
        }
        file.light
            .v2x_group()
            .map_err(|e| anyhow!("{source}: {e:#}"))?;
        for v in &file.vehicles {
            v.spat_source(&file.light)
                .map_err(|e| anyhow!("{source}: {e:#}"))?;
        }
        check_vehicles(&file, &course, source)?;
        let (keys, keys_to_make) = security(&file, dir, source)?;
        check_processes(&file, source)?;
        let pki = super::keys::pki_folder(&file, keys.as_ref(), keys_to_make.as_deref());
        Ok(Self {
            file,
            source: source.to_owned(),
            course_arg,
            course,
            route,
            plan,
            keys,
            keys_to_make,
            pki,
        })
    }
}

/// The fields of how the processes run: ssh options, the remote binaries'
/// folder, the simulator's speed and laps, the operators' hosts, restarts.
fn check_processes(file: &LaunchFile, source: &str) -> Result<()> {
    for (i, o) in file.ssh_options.iter().enumerate() {
        if o.is_empty() || o.contains(['\n', '\r', '\0']) {
            bail!("{source}: ssh_options[{i}]: {o:?} is not an ssh argument");
        }
    }
    if let Some(d) = &file.remote_bin_dir {
        if !d.is_absolute() {
            bail!(
                "{source}: remote_bin_dir: {:?} must be an absolute path",
                d.display().to_string()
            );
        }
    }
    if let Some(sim) = &file.sim {
        if !(sim.speed_factor.is_finite() && sim.speed_factor > 0.0 && sim.speed_factor <= 1000.0) {
            bail!(
                "{source}: sim.speed_factor: {} is not in (0, 1000]",
                sim.speed_factor
            );
        }
        if !(sim.laps.is_finite() && sim.laps >= 0.0 && sim.laps <= MAX_LAPS) {
            bail!(
                "{source}: sim.laps: {} is not in [0, {MAX_LAPS}] (0: until stopped)",
                sim.laps
            );
        }
        if file.vehicles.is_empty() {
            bail!("{source}: vehicles: a simulated lot needs at least one vehicle");
        }
    }
    for (i, h) in file.operators.iter().enumerate() {
        if h.is_empty() || h.starts_with('-') || h.chars().any(char::is_whitespace) {
            bail!("{source}: operators[{i}]: {h:?} is not a host name or address");
        }
        ros_glue::access::Operators::with(std::slice::from_ref(h))
            .map_err(|e| anyhow!("{source}: operators[{i}]: {e}"))?;
    }
    if file.restart.max_restarts > MAX_RESTARTS {
        bail!(
            "{source}: restart.max_restarts: {} is more than {MAX_RESTARTS}",
            file.restart.max_restarts
        );
    }
    Ok(())
}
