//! The recording journal: every accepted waypoint and mark is appended and
//! synced to disk as it happens, so a crash or `kill -9` loses at most the
//! line being written. A torn last line is ignored when recovering.
//!
//! Format (text, one event per line):
//! `# intersection-station recording journal v1`, `lane <name>`, then
//! `P <lat> <lon>` (a waypoint), `B <lat> <lon>` / `E <lat> <lon>` (the
//! crossing zone's begin / end).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use waypoints::record::{Mark, Recorder, RecorderConfig};
use waypoints::LatLon;

use waypoints::record::{journal_line, JOURNAL_MAGIC as MAGIC};

/// An open journal.
#[derive(Debug)]
pub struct Journal {
    file: File,
    path: PathBuf,
}

impl Journal {
    /// Start a new journal for `lane` (refuses to overwrite one).
    pub fn create(path: &Path, lane: &str) -> Result<Self> {
        if lane.trim().is_empty() || lane.contains('\n') {
            bail!("lane name {lane:?} must be one non-empty line");
        }
        let mut file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .with_context(|| {
                format!(
                    "{}: cannot create the journal (is a recording to resume there?)",
                    path.display()
                )
            })?;
        writeln!(file, "{MAGIC}\nlane {lane}")
            .and_then(|()| file.sync_all())
            .with_context(|| format!("{}: writing", path.display()))?;
        Ok(Self {
            file,
            path: path.to_owned(),
        })
    }

    fn line(&mut self, tag: char, p: LatLon) -> Result<()> {
        writeln!(self.file, "{}", journal_line(tag, p))
            .and_then(|()| self.file.sync_data())
            .with_context(|| format!("{}: writing", self.path.display()))
    }

    /// A waypoint was recorded.
    pub fn point(&mut self, p: LatLon) -> Result<()> {
        self.line('P', p)
    }

    /// A mark was set.
    pub fn mark(&mut self, which: Mark, p: LatLon) -> Result<()> {
        self.line(if which == Mark::Begin { 'B' } else { 'E' }, p)
    }

    /// Reopen a journal to go on appending after [`recover`].
    pub fn reopen(path: &Path) -> Result<Self> {
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("{}: cannot reopen the journal", path.display()))?;
        Ok(Self {
            file,
            path: path.to_owned(),
        })
    }

    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// What a journal held.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    pub recorder: Recorder,
    /// A torn last line (the write a crash interrupted), if any.
    pub torn: Option<String>,
}

/// Read a journal back into a recorder.
pub fn recover(path: &Path, config: RecorderConfig) -> Result<Recovered> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the journal", path.display()))?;
    let (recorder, torn) =
        waypoints::record::parse_journal(&text, &path.display().to_string(), config)?;
    Ok(Recovered { recorder, torn })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_last_line_is_dropped_and_the_rest_recovered() {
        let dir = std::env::temp_dir().join(format!("journal-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rec.journal");
        let mut j = Journal::create(&path, "north").unwrap();
        for k in 0..10 {
            j.point(LatLon::new(42.472 + f64::from(k) * 3e-5, -83.25))
                .unwrap();
        }
        j.mark(Mark::Begin, LatLon::new(42.47201, -83.25)).unwrap();
        drop(j);
        // The write a kill -9 cut short.
        std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap()
            .write_all(b"P 42.4725")
            .unwrap();
        let r = recover(&path, RecorderConfig::default()).unwrap();
        assert_eq!(r.recorder.points().len(), 10);
        assert_eq!(r.recorder.lane, "north");
        assert_eq!(r.recorder.marks().0, Some(LatLon::new(42.47201, -83.25)));
        assert_eq!(r.torn.as_deref(), Some("P 42.4725"));
        assert!(
            Journal::create(&path, "north").is_err(),
            "an existing journal is never overwritten"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_resumed_journal_keeps_the_operators_spacing() {
        let dir = std::env::temp_dir().join(format!("journal-sp-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rec.journal");
        let mut j = Journal::create(&path, "north").unwrap();
        // 1e-5 degrees of latitude is 1.11 m.
        j.point(LatLon::new(42.472, -83.25)).unwrap();
        drop(j);
        let config = RecorderConfig {
            spacing_m: 6.0,
            ..RecorderConfig::default()
        };
        let mut r = recover(&path, config).unwrap().recorder;
        // Drive on north at 2 m/s, a fix every 0.5 s (1 m apart).
        for k in 1..=40 {
            let fix = LatLon::new(42.472 + f64::from(k) * 0.9e-5, -83.25);
            r.push(f64::from(k) * 0.5, fix);
        }
        let s = r.spacing().unwrap();
        assert!(s.min_m >= 6.0 && s.max_m < 7.1, "{s:?}");
        assert_eq!(r.points().len(), 1 + 40 / 6);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
