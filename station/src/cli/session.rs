//! How a session starts: the options `console` and `run` share.

use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct SessionArgs {
    /// Start the nodes from the `rsu`, `sim` and `vehicle` binaries in this
    /// folder (default: as `station node ...` of this executable).
    #[arg(long)]
    pub bin_dir: Option<PathBuf>,
    /// Keep the session in this rosbag (default:
    /// sessions/<scenario>-<UTC date-time>.bag).
    #[arg(long, value_name = "FILE", conflicts_with = "no_bag")]
    pub bag: Option<PathBuf>,
    /// Record no rosbag of the session.
    #[arg(long)]
    pub no_bag: bool,
    /// Before starting a node over ssh, copy the files it reads (the
    /// course, the lot's key) to the same paths on its machine where they
    /// are missing (they are always checked, with the remote version).
    #[arg(long)]
    pub copy_to_remotes: bool,
    /// Change the launch file for this start, `KEY=VALUE` (repeatable):
    /// `course=FILE`, `CAR.lane=LANE`, `CAR.driver=DRIVER`, or
    /// `sim=SPEED_FACTOR` (the same day simulated here: every node on this
    /// machine, no board or receiver). The file itself is not touched.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Start only these cars of the launch file, comma separated.
    #[arg(long, value_name = "CAR,...", value_delimiter = ',')]
    pub cars: Vec<String>,
}
/// How a session starts, beside its launch file: the command line's
/// changes to it, and whether remote machines get missing files copied.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Start {
    pub changes: crate::launch::changes::Changes,
    pub copy_to_remotes: bool,
}
impl Start {
    /// A start that simulates the day here (`--set sim=...`) runs its own
    /// master on this machine, whatever `ROS_MASTER_URI` names (the lot's
    /// Pi, on the day): set before any thread starts.
    pub fn use_a_master_here(&self) {
        if self.changes.simulated_here() {
            let here = "http://127.0.0.1:11311/";
            if std::env::var("ROS_MASTER_URI").is_ok_and(|u| u != here) {
                eprintln!("simulated here (--set sim): the session's master is {here}, not ROS_MASTER_URI's");
            }
            std::env::set_var("ROS_MASTER_URI", here);
        }
    }
}
impl SessionArgs {
    /// The start's options.
    #[must_use]
    pub fn start(&self) -> Start {
        Start {
            changes: crate::launch::changes::Changes {
                set: self.set.clone(),
                cars: self.cars.clone(),
            },
            copy_to_remotes: self.copy_to_remotes,
        }
    }

    #[must_use]
    pub fn bag(&self) -> crate::session_bag::BagTo {
        use crate::session_bag::BagTo;
        match (&self.bag, self.no_bag) {
            (_, true) => BagTo::Off,
            (Some(f), false) => BagTo::File(f.clone()),
            (None, false) => BagTo::Folder(PathBuf::from("sessions")),
        }
    }
}
