//! A session kept as a rosbag: every console and `station run` session
//! records the light's topics, `/spat`, the light board's link and each
//! car's status, odometry and GPS into a bag (format 2.0, [`crate::bag`]),
//! with or without ROS installed. The bag opens with `/station/course`, the
//! course as YAML, so `station analyze` needs nothing but the bag.
//!
//! The subscriptions take the messages as bytes (no decoding, one listener
//! thread: [`crate::tcpros`]); a writer
//! thread stamps nothing itself (the receipt time, ROS wall time as
//! `rosbag record` without `use_sim_time`, comes with each message) and
//! closes a chunk every second, so a kill loses at most the last second.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use ros_glue::msg::intersection_msgs::{AllStop, LightLink, Spat, VehicleStatus};
use ros_glue::msg::nav_msgs::Odometry;
use ros_glue::msg::sensor_msgs::NavSatFix;
use ros_glue::msg::std_msgs;

use crate::bag::{Connection, Time, Writer};

/// The course, as YAML, at the start of every session's bag.
pub const COURSE_TOPIC: &str = "/station/course";
/// A chunk is closed at least this often.
const FLUSH_EVERY: Duration = Duration::from_secs(1);
/// The writer takes what arrived, then rests this long.
const BATCH: Duration = Duration::from_millis(50);

/// Every topic a session records, with its type.
#[must_use]
pub fn topics(groups: &[String], cars: &[String]) -> Vec<Connection> {
    let mut t = vec![
        Connection::of::<std_msgs::String>(COURSE_TOPIC, true),
        Connection::of::<Spat>("/spat", true),
        Connection::of::<LightLink>("/rsu/light_link", false),
        // Who ordered the all-stop, when (the console's own and others').
        Connection::of::<AllStop>(rsu::all_stop::TOPIC, false),
    ];
    for g in groups {
        t.push(Connection::of::<std_msgs::Bool>(
            &format!("/light/{g}/state"),
            true,
        ));
        t.push(Connection::of::<std_msgs::Time>(
            &format!("/light/{g}/time_to_next_state"),
            true,
        ));
        t.push(Connection::of::<std_msgs::Int32>(
            &format!("/light/{g}/duration_of_next_state"),
            true,
        ));
    }
    for c in cars {
        t.push(Connection::of::<VehicleStatus>(
            &format!("/{c}/status"),
            false,
        ));
        t.push(Connection::of::<Odometry>(&format!("/{c}/odom"), false));
        t.push(Connection::of::<NavSatFix>(&format!("/{c}/gps"), false));
    }
    t
}

/// What the writer thread is sent.
enum Item {
    Message(u32, Time, Vec<u8>),
    /// Finish the file (the subscriptions may still hold senders).
    Close,
}

/// What a closed bag held.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    pub path: PathBuf,
    pub messages: u64,
}

/// Feeds the bag messages another subscriber already has (the console's
/// link): one subscription per topic, not two.
#[derive(Clone)]
pub struct Tap {
    tx: mpsc::Sender<Item>,
    ids: std::sync::Arc<std::collections::HashMap<String, u32>>,
}

impl std::fmt::Debug for Tap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Tap({} topics)", self.ids.len())
    }
}

impl Tap {
    /// The recorder of `topic`'s messages, if the bag records it.
    #[must_use]
    pub fn on(&self, topic: &str) -> Option<TapOn> {
        self.ids.get(topic).map(|&id| TapOn {
            tx: self.tx.clone(),
            id,
        })
    }
}

/// One topic's way into the bag.
#[derive(Debug, Clone)]
pub struct TapOn {
    tx: mpsc::Sender<Item>,
    id: u32,
}

impl TapOn {
    /// Record a message as it arrived (its serialisation).
    pub fn record(&self, bytes: Vec<u8>) {
        let _ = self.tx.send(Item::Message(self.id, now(), bytes));
    }
}

/// A bag being recorded; [`SessionBag::close`] finishes it (dropping it
/// does too, without the answer).
pub struct SessionBag {
    path: PathBuf,
    tap: Tap,
    /// The bag's own subscriptions (the topics nobody taps).
    listener: Option<crate::tcpros::Listener>,
    tx: Option<mpsc::Sender<Item>>,
    writer: Option<std::thread::JoinHandle<std::io::Result<u64>>>,
}

impl std::fmt::Debug for SessionBag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SessionBag({})", self.path.display())
    }
}

/// Where a session's bag goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BagTo {
    /// `--no-bag`.
    Off,
    /// [`default_path`] in this folder.
    Folder(PathBuf),
    File(PathBuf),
}

impl BagTo {
    /// The file for a session of the launch named `name`, if any.
    #[must_use]
    pub fn resolve(&self, name: &str) -> Option<PathBuf> {
        match self {
            Self::Off => None,
            Self::Folder(d) => Some(default_path(d, name)),
            Self::File(f) => Some(f.clone()),
        }
    }
}

/// The default file of a session: `DIR/<scenario>-<UTC date and time>.bag`.
#[must_use]
pub fn default_path(dir: &Path, scenario: &str) -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let name: String = scenario
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{name}-{}.bag", utc_stamp(secs)))
}

/// `YYYYmmdd-HHMMSS` of a UNIX time (UTC).
#[must_use]
pub fn utc_stamp(secs: u64) -> String {
    let (y, m, d, h, mi, s) = v2x::time::civil(i64::try_from(secs).unwrap_or(i64::MAX / 2));
    format!("{y:04}{m:02}{d:02}-{h:02}{mi:02}{s:02}")
}

/// The bag at `path` created (its folder made), with a connection for
/// each of `conns` and the course (`conns[0]`) written first; the
/// connections' ids.
fn create(
    path: &Path,
    course_yaml: &str,
    conns: &[Connection],
) -> Result<(Writer<BufWriter<File>>, Vec<u32>)> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("making the bag's folder {}", dir.display()))?;
    }
    let file = File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let mut writer =
        Writer::new(BufWriter::new(file)).with_context(|| format!("writing {}", path.display()))?;
    let ids: Vec<u32> = conns.iter().map(|c| writer.connect(c.clone())).collect();
    let course = std_msgs::String {
        data: course_yaml.to_owned(),
    };
    let mut bytes = Vec::new();
    rosrust::RosMsg::encode(&course, &mut bytes).context("encoding the course")?;
    writer
        .write(ids[0], now(), &bytes)
        .with_context(|| format!("writing {}", path.display()))?;
    Ok((writer, ids))
}

/// The topics the bag's own listener subscribes, with their connections'
/// ids: all of `conns` (with `ids`) but the course and those `tapped`.
fn listened(
    conns: &[Connection],
    ids: &[u32],
    tapped: &[String],
) -> (Vec<crate::tcpros::Topic>, Vec<u32>) {
    conns
        .iter()
        .zip(ids)
        .skip(1)
        .filter(|(c, _)| !tapped.contains(&c.topic))
        .map(|(c, &id)| {
            (
                crate::tcpros::Topic {
                    name: c.topic.clone(),
                    msg_type: c.msg_type.clone(),
                    md5sum: c.md5sum.clone(),
                    definition: c.definition.clone(),
                },
                id,
            )
        })
        .unzip()
}

impl SessionBag {
    /// Start recording into `path` (its folder is made): the node must
    /// have joined ROS already. The topics in `tapped` are not subscribed:
    /// their subscriber feeds them through [`SessionBag::tap`].
    pub fn start(
        path: &Path,
        course_yaml: &str,
        groups: &[String],
        cars: &[String],
        tapped: &[String],
    ) -> Result<Self> {
        let conns = topics(groups, cars);
        let (writer, ids) = create(path, course_yaml, &conns)?;
        let (tx, rx) = mpsc::channel::<Item>();
        let writer = std::thread::Builder::new()
            .name("bag".into())
            .spawn(move || write_loop(writer, &rx))
            .context("starting the bag's writer")?;
        let tap = Tap {
            tx: tx.clone(),
            ids: std::sync::Arc::new(
                conns
                    .iter()
                    .zip(&ids)
                    .map(|(c, &id)| (c.topic.clone(), id))
                    .collect(),
            ),
        };
        // The rest, on one listener thread.
        let (topics, ids) = listened(&conns, &ids, tapped);
        let to_writer = tx.clone();
        let listener = crate::tcpros::listen(
            topics,
            Box::new(move |i, bytes| {
                if let Some(&id) = ids.get(i) {
                    let _ = to_writer.send(Item::Message(id, now(), bytes.to_vec()));
                }
            }),
        )?;
        Ok(Self {
            path: path.to_owned(),
            tap,
            listener: Some(listener),
            tx: Some(tx),
            writer: Some(writer),
        })
    }

    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The way in for the tapped topics.
    #[must_use]
    pub fn tap(&self) -> Tap {
        self.tap.clone()
    }

    /// Stop recording and finish the file (its index written, synced).
    pub fn close(mut self) -> Result<Written> {
        self.finish()
    }

    fn finish(&mut self) -> Result<Written> {
        // The subscriptions end here.
        drop(self.listener.take());
        if let Some(tx) = self.tx.take() {
            let _ = tx.send(Item::Close);
        }
        let messages = match self.writer.take() {
            Some(w) => w
                .join()
                .map_err(|_| anyhow::anyhow!("the bag's writer panicked"))?
                .with_context(|| format!("writing {}", self.path.display()))?,
            None => 0,
        };
        Ok(Written {
            path: self.path.clone(),
            messages,
        })
    }
}

impl Drop for SessionBag {
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = self.finish();
        }
    }
}

/// ROS time now (the console's node runs on wall time).
fn now() -> Time {
    let t = rosrust::now();
    Time {
        sec: t.sec,
        nsec: t.nsec,
    }
}

fn write_loop(mut w: Writer<BufWriter<File>>, rx: &mpsc::Receiver<Item>) -> std::io::Result<u64> {
    let mut flushed = Instant::now();
    'run: loop {
        // In batches: a wake-up per message would cost more than writing it.
        let first = match rx.recv_timeout(FLUSH_EVERY) {
            Ok(item) => Some(item),
            Err(mpsc::RecvTimeoutError::Timeout) => None,
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        };
        for item in first.into_iter().chain(rx.try_iter()) {
            match item {
                Item::Message(id, t, bytes) => w.write(id, t, &bytes)?,
                Item::Close => break 'run,
            }
        }
        if flushed.elapsed() >= FLUSH_EVERY {
            w.flush_chunk()?;
            flushed = Instant::now();
        }
        std::thread::sleep(BATCH);
    }
    let n = w.messages();
    let out = w.finish()?;
    let file = out
        .into_inner()
        .map_err(std::io::IntoInnerError::into_error)?;
    file.sync_all()?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_are_utc_civil_dates() {
        assert_eq!(utc_stamp(0), "19700101-000000");
        // 2026-12-15 07:37:22 UTC.
        assert_eq!(utc_stamp(1_797_320_242), "20261215-073722");
        assert_eq!(utc_stamp(951_825_600), "20000229-120000");
    }

    #[test]
    fn a_scenario_name_becomes_a_file_name() {
        let p = default_path(Path::new("sessions"), "builtin:sim-crosswalk (lot)");
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        assert!(name.starts_with("builtin_sim-crosswalk__lot_-"), "{name}");
        assert_eq!(p.extension().and_then(|e| e.to_str()), Some("bag"));
    }
}
