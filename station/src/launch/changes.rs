//! A launch file changed for one start, from the command line: the lot
//! day's one file serves the lanes' recording (`--set
//! course=builtin:campus-lot --cars car1`), a student's turn (`--set
//! car3.driver=lesson-11`) and the dry run in the simulator (`--set
//! sim=10`), so the instructor never keeps copies that drift apart.
//!
//! The changes are applied to the file as written, before any field is
//! checked: a changed value is checked as if it had been in the file.

use anyhow::{anyhow, bail, Result};

use super::file::{DriverChoice, LaunchFile, Sim};

/// The changes of one start (`--set KEY=VALUE`, `--cars NAME,...`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Changes {
    /// `KEY=VALUE` pairs, in the order given.
    pub set: Vec<String>,
    /// Only these cars start (and are shown); empty: all of them.
    pub cars: Vec<String>,
}

/// What `--set` takes, for its help and its errors.
pub const KEYS: &str = "course=FILE, CAR.lane=LANE, CAR.driver=DRIVER, sim=SPEED_FACTOR";

impl Changes {
    /// Whether the start simulates the day here (`--set sim=...`): then its
    /// master is this machine's too, whatever `ROS_MASTER_URI` names.
    #[must_use]
    pub fn simulated_here(&self) -> bool {
        self.set
            .iter()
            .any(|p| p.split_once('=').is_some_and(|(k, _)| k.trim() == "sim"))
    }

    /// Whether there is nothing to change.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.set.is_empty() && self.cars.is_empty()
    }

    /// `file` (read from `source`) changed; an error names the option and
    /// its value.
    ///
    /// # Errors
    /// A change that is not `KEY=VALUE` of a known key, a car that is not
    /// in the file, a driver or speed factor that is not one.
    pub fn apply(&self, mut file: LaunchFile, source: &str) -> Result<LaunchFile> {
        for pair in &self.set {
            let (key, value) = pair.split_once('=').ok_or_else(|| {
                anyhow!("--set {pair:?}: expected KEY=VALUE, with KEY one of {KEYS}")
            })?;
            set(&mut file, key.trim(), value.trim(), source)
                .map_err(|e| anyhow!("--set {pair:?}: {e}"))?;
        }
        if !self.cars.is_empty() {
            for name in &self.cars {
                car_index(&file, name, source).map_err(|e| anyhow!("--cars {name:?}: {e}"))?;
            }
            file.vehicles.retain(|v| self.cars.contains(&v.name));
        }
        Ok(file)
    }
}

fn car_index(file: &LaunchFile, name: &str, source: &str) -> Result<usize> {
    file.vehicles
        .iter()
        .position(|v| v.name == name)
        .ok_or_else(|| {
            let names: Vec<&str> = file.vehicles.iter().map(|v| v.name.as_str()).collect();
            anyhow!("{source} has no car {name:?} (it has {})", names.join(", "))
        })
}

fn set(file: &mut LaunchFile, key: &str, value: &str, source: &str) -> Result<()> {
    if value.is_empty() {
        bail!("{key} is given no value");
    }
    match key {
        "course" => value.clone_into(&mut file.course),
        "sim" => simulated_here(file, value)?,
        _ => {
            let (car, field) = key
                .split_once('.')
                .ok_or_else(|| anyhow!("{key:?} is not a key: expected one of {KEYS}"))?;
            let i = car_index(file, car, source)?;
            let v = &mut file.vehicles[i];
            match field {
                "lane" => value.clone_into(&mut v.lane),
                "driver" => v.driver = DriverChoice::try_from(value.to_owned())?,
                _ => bail!("{field:?} is not a car's key: expected lane or driver"),
            }
        }
    }
    Ok(())
}

/// The lot's day simulated on this machine at `factor`: the simulator
/// stands in for the cars and the lot, every node runs here, and no board
/// or receiver is opened (the dry run).
fn simulated_here(file: &mut LaunchFile, factor: &str) -> Result<()> {
    let speed_factor: f64 = factor.parse().map_err(|_| {
        anyhow!("{factor:?} is not a speed factor (simulated seconds per second, e.g. 10)")
    })?;
    file.sim = Some(Sim {
        speed_factor,
        laps: 2.0,
    });
    file.light.host = None;
    file.light.board = None;
    file.ssh_options.clear();
    file.remote_bin_dir = None;
    for v in &mut file.vehicles {
        v.host = None;
        v.gps = None;
        v.start = true;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn day() -> LaunchFile {
        waypoints::yaml::from_str(
            include_str!("../../../book/src/lot-day.yaml"),
            "lot-day.yaml",
        )
        .unwrap()
    }

    fn changes(set: &[&str], cars: &[&str]) -> Changes {
        Changes {
            set: set.iter().map(|s| (*s).to_owned()).collect(),
            cars: cars.iter().map(|s| (*s).to_owned()).collect(),
        }
    }

    #[test]
    fn the_recording_start_keeps_one_car_on_the_built_in_lot() {
        let f = changes(
            &["course=builtin:campus-lot", "car1.lane=southbound"],
            &["car1"],
        )
        .apply(day(), "lot-day.yaml")
        .unwrap();
        assert_eq!(f.course, "builtin:campus-lot");
        assert_eq!(f.vehicles.len(), 1);
        assert_eq!(f.vehicles[0].lane, "southbound");
        assert_eq!(f.vehicles[0].gps.as_deref(), Some("/dev/ttyACM0"));
        assert!(f.light.host.is_some(), "the RSU stays on the Pi");
    }

    #[test]
    fn a_students_turn_changes_one_driver() {
        let f = changes(&["car3.driver=lesson-11"], &[])
            .apply(day(), "lot-day.yaml")
            .unwrap();
        assert_eq!(f.vehicles[2].driver, DriverChoice::Lesson(11));
        assert_eq!(f.vehicles.len(), 3);
    }

    #[test]
    fn the_dry_run_runs_every_node_here_with_no_devices() {
        let f = changes(&["sim=10"], &[])
            .apply(day(), "lot-day.yaml")
            .unwrap();
        assert_eq!(f.sim.as_ref().map(|s| s.speed_factor), Some(10.0));
        assert!(f.light.host.is_none() && f.light.board.is_none());
        assert!(f
            .vehicles
            .iter()
            .all(|v| v.host.is_none() && v.gps.is_none()));
    }

    #[test]
    fn a_bad_change_names_the_option_and_what_is_there() {
        let err = |set: &[&str], cars: &[&str]| {
            changes(set, cars)
                .apply(day(), "lot-day.yaml")
                .unwrap_err()
                .to_string()
        };
        assert!(err(&["car9.lane=x"], &[]).contains(
            "--set \"car9.lane=x\": lot-day.yaml has no car \"car9\" (it has car1, car2, car3)"
        ));
        assert!(err(&["speed"], &[]).contains("expected KEY=VALUE"));
        assert!(err(&["car1.colour=red"], &[]).contains("\"colour\" is not a car's key"));
        assert!(err(&["car1.driver=robot"], &[]).contains("unknown driver \"robot\""));
        assert!(err(&["sim=fast"], &[]).contains("\"fast\" is not a speed factor"));
        assert!(err(&["course="], &[]).contains("course is given no value"));
        assert!(err(&[], &["car7"]).contains("--cars \"car7\""));
    }
}
