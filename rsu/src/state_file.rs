//! The RSU's state file: where the light is (the plan in force, an edit
//! waiting for its boundary, the phase and since when) and the ROS time of
//! its t = 0. The node writes it when it starts, at every phase change and
//! at every accepted edit (atomically: a `kill -9` leaves the old file or
//! the new, never half of one); a restarted node goes on from it, so the
//! cycle it was running and the operator's edits survive the restart.

use std::path::Path;

use anyhow::{anyhow, Result};
use serde::{Deserialize, Serialize};

use crate::controller::Checkpoint;
use crate::light::Light;

/// What the file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saved {
    /// ROS time of the light's t = 0, ns.
    pub epoch_ns: i64,
    pub light: Checkpoint,
}

/// The state in `path`, resumed: `None` when there is no file (a first
/// start). A file that cannot be read, or whose light does not fit
/// `groups` (the course's signal groups), is an error naming the file and
/// the field: the node does not start on a light it cannot trust, nor
/// silently drop an operator's edit.
pub fn load(path: &Path, groups: &[String]) -> Result<Option<(i64, Light)>> {
    if !path.exists() {
        return Ok(None);
    }
    let text = waypoints::yaml::read(path)?;
    let shown = path.display().to_string();
    let saved: Saved = waypoints::yaml::from_str(&text, &shown)?;
    if saved.light.plan.groups != groups {
        return Err(anyhow!(
            "{shown}: light.plan.groups: {:?} are not the course's signal groups {groups:?} (a state file of another course: remove it to start afresh)",
            saved.light.plan.groups
        ));
    }
    if saved.epoch_ns < 0 {
        return Err(anyhow!(
            "{shown}: epoch_ns: {} is before ROS time 0",
            saved.epoch_ns
        ));
    }
    let light = Light::resume(saved.light).map_err(|e| anyhow!("{shown}: light.{e}"))?;
    Ok(Some((saved.epoch_ns, light)))
}

/// Write `light`'s state, with its epoch, to `path`.
pub fn save(path: &Path, epoch_ns: i64, light: &Light) -> Result<()> {
    let saved = Saved {
        epoch_ns,
        light: light.checkpoint(),
    };
    let text = format!(
        "# The rsu node's state: a restarted rsu goes on from it.\n{}",
        waypoints::yaml::to_string(&saved)?
    );
    waypoints::yaml::write_atomic(path, &text)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Edit, Mode, SignalPlan};
    use std::time::Duration;

    fn groups() -> Vec<String> {
        vec!["northbound".into(), "southbound".into()]
    }

    fn dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("rsu-state-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_saved_light_with_a_pending_edit_loads_as_it_was() {
        let path = dir("round").join("rsu.yaml");
        assert!(load(&path, &groups()).unwrap().is_none());
        let plan =
            SignalPlan::fixed(&["northbound", "southbound"], Mode::FourWay, 25.0, 5.0).unwrap();
        let mut light = Light::new(plan, Duration::ZERO);
        let edit = Edit {
            mode: Mode::FourWay,
            green_s: 12.0,
            red_s: 5.0,
        };
        light.edit(edit, Duration::from_secs(7)).unwrap();
        save(&path, 1_000_000_000, &light).unwrap();
        let (epoch, mut back) = load(&path, &groups()).unwrap().unwrap();
        assert_eq!(epoch, 1_000_000_000);
        assert_eq!(back.pending().map(|p| p.green_s), Some(12.0));
        let t = Duration::from_secs(100);
        assert_eq!(back.snapshot(t), light.snapshot(t));
    }

    #[test]
    fn a_file_of_another_course_or_a_broken_one_is_refused_by_name() {
        let d = dir("bad");
        let path = d.join("rsu.yaml");
        let plan = SignalPlan::fixed(&["a", "b"], Mode::Crosswalk, 25.0, 25.0).unwrap();
        save(&path, 0, &Light::new(plan, Duration::ZERO)).unwrap();
        let e = format!("{:#}", load(&path, &groups()).unwrap_err());
        assert!(
            e.contains("rsu.yaml: light.plan.groups: [\"a\", \"b\"]"),
            "{e}"
        );
        std::fs::write(&path, "epoch_ns: 1\nlight: {plan: 3}\n").unwrap();
        let e = format!("{:#}", load(&path, &groups()).unwrap_err());
        assert!(e.contains("rsu.yaml"), "{e}");
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "epoch_ns: 1\nlight: {plan: 3}\n", "nothing lost");
    }
}
