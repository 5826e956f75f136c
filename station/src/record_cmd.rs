//! `station record`: record a lane from GPS fixes with a journal, headless
//! (the console's recorder does the same from a car's live GPS topic).
//! `replay` feeds fixes from a CSV (`t_s,lat,lon`) at a chosen rate, as a
//! drive would; `serial` reads a USB GPS receiver's NMEA sentences (no
//! fix, a poor HDOP and bad sentences are shown and not recorded);
//! `resume` recovers a journal after a crash and saves it.

use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};
use waypoints::record::{Mark, Outcome, Recorder, RecorderConfig};
use waypoints::LatLon;

use crate::journal::{recover, Journal};

/// Options of a replay.
#[derive(Debug, Clone)]
pub struct Replay<'a> {
    pub lane: &'a str,
    pub fixes: &'a Path,
    pub journal: &'a Path,
    pub out: &'a Path,
    /// Fixes fed per second of wall time (0: as fast as possible).
    pub rate_hz: f64,
    pub begin_at_s: Option<f64>,
    pub end_at_s: Option<f64>,
    pub closed: bool,
    pub spacing_m: f64,
}

fn read_fixes(path: &Path) -> Result<Vec<(f64, LatLon)>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if i == 0 && line.starts_with("t_s") || line.trim().is_empty() {
            continue;
        }
        let bad = || {
            anyhow!(
                "{}:{}: {line:?} is not `t_s,lat,lon`",
                path.display(),
                i + 1
            )
        };
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        let [t, lat, lon] = f[..] else {
            return Err(bad());
        };
        // NaN and infinities are read, then skipped and counted by the
        // recording, which says so.
        out.push((t, LatLon::new(lat, lon)));
    }
    Ok(out)
}

fn save(rec: &Recorder, out: &Path, closed: bool) -> Result<String> {
    let name = out.file_stem().map_or_else(
        || "recorded".to_owned(),
        |s| s.to_string_lossy().into_owned(),
    );
    let course = rec
        .to_course(&name, waypoints::course::DEFAULT_SPEED_LIMIT_MPS, closed)
        .map_err(|p| {
            anyhow!(
                "the recording is not a usable course yet: {}",
                waypoints::validate::describe(&p)
            )
        })?;
    waypoints::yaml::save_course(&course, out)?;
    let s = rec.spacing();
    Ok(format!(
        "saved {} waypoints of lane {:?} to {} (spacing min/median/max {})\n",
        rec.points().len(),
        rec.lane,
        out.display(),
        s.map_or_else(
            || "-".into(),
            |s| format!("{:.2}/{:.2}/{:.2} m", s.min_m, s.median_m, s.max_m)
        )
    ))
}

/// A journaled recording as the headless recorders run it: fixes in,
/// each accepted waypoint journaled before it is printed, the zone's marks
/// at given times or when asked.
struct Session {
    rec: Recorder,
    journal: Journal,
    path: std::path::PathBuf,
    begin_at_s: Option<f64>,
    end_at_s: Option<f64>,
    begun: bool,
    ended: bool,
    skipped: Skipped,
    last_t: Option<f64>,
}

/// Fixes a recording left out, and why (said at the end, never silent).
#[derive(Debug, Default)]
struct Skipped {
    not_a_number: usize,
    not_after: usize,
    jumps: usize,
    outliers: usize,
}

impl Skipped {
    fn note(&self) -> Option<String> {
        let mut why = Vec::new();
        for (n, what) in [
            (self.not_a_number, "not a time and coordinate"),
            (self.not_after, "not after the fix before"),
            (self.jumps, "a jump no car can make"),
            (self.outliers, "an outlier the GPS filter refused"),
        ] {
            if n > 0 {
                why.push(format!("{n} {what}"));
            }
        }
        (!why.is_empty()).then(|| format!("skipped fixes: {}\n", why.join(", ")))
    }
}

impl Session {
    fn new(
        lane: &str,
        journal: &Path,
        spacing_m: f64,
        begin_at_s: Option<f64>,
        end_at_s: Option<f64>,
    ) -> Result<Self> {
        let config = RecorderConfig {
            spacing_m,
            ..RecorderConfig::default()
        };
        Ok(Self {
            rec: Recorder::new(lane, config),
            journal: Journal::create(journal, lane)?,
            path: journal.to_owned(),
            begin_at_s,
            end_at_s,
            begun: false,
            ended: false,
            skipped: Skipped::default(),
            last_t: None,
        })
    }

    /// A fix: recorded if the recorder takes it, counted if it is skipped.
    fn fix(&mut self, t: f64, fix: LatLon, out: &mut impl Write) -> Result<()> {
        if !t.is_finite() {
            self.skipped.not_a_number += 1;
            return Ok(());
        }
        if self.last_t.is_some_and(|l| t <= l) {
            self.skipped.not_after += 1;
            return Ok(());
        }
        let outcome = self.rec.push(t, fix);
        match &outcome {
            Outcome::Invalid(_) => self.skipped.not_a_number += 1,
            Outcome::Jump { .. } => self.skipped.jumps += 1,
            Outcome::Outlier { .. } => self.skipped.outliers += 1,
            _ => self.last_t = Some(t),
        }
        if let Outcome::Added(i) = outcome {
            self.journal.point(fix)?;
            // Printed after the journal has it on disk.
            let _ = writeln!(out, "waypoint {i}");
            let _ = out.flush();
        }
        for which in [Mark::Begin, Mark::End] {
            let (at, done) = match which {
                Mark::Begin => (self.begin_at_s, self.begun),
                Mark::End => (self.end_at_s, self.ended),
            };
            if !done && at.is_some_and(|a| t >= a) && self.rec.position().is_some() {
                self.mark(which, out)?;
            }
        }
        Ok(())
    }

    /// Mark the zone's begin or end at the car's position.
    fn mark(&mut self, which: Mark, out: &mut impl Write) -> Result<()> {
        let Some(p) = self.rec.position() else {
            let _ = writeln!(out, "no position yet: nothing marked");
            return Ok(());
        };
        self.rec.mark(which, p);
        self.journal.mark(which, p)?;
        match which {
            Mark::Begin => self.begun = true,
            Mark::End => self.ended = true,
        }
        let _ = writeln!(
            out,
            "marked the zone's {} at {:.6}, {:.6}",
            if which == Mark::Begin { "begin" } else { "end" },
            p.lat_deg,
            p.lon_deg
        );
        let _ = out.flush();
        Ok(())
    }

    /// Save the course and remove the journal.
    fn finish(self, out: &Path, closed: bool) -> Result<String> {
        let mut text = self.skipped.note().unwrap_or_default();
        text += &save(&self.rec, out, closed).with_context(|| {
            format!(
                "nothing is lost: the journal {} keeps every waypoint (station record resume)",
                self.path.display()
            )
        })?;
        std::fs::remove_file(&self.path)
            .with_context(|| format!("{}: removing the finished journal", self.path.display()))?;
        Ok(text)
    }
}

/// Replay fixes into a journaled recording; save the course at the end
/// and remove the journal.
pub fn replay(r: &Replay<'_>) -> Result<String> {
    let fixes = read_fixes(r.fixes)?;
    // The rule `analyze` keeps for a drive: fixes mostly out of order (or
    // without a time), or too few seconds of them, make no lane; nothing
    // is journaled then.
    let mut kept: Vec<f64> = Vec::with_capacity(fixes.len());
    for &(t, _) in &fixes {
        if t.is_finite() && kept.last().is_none_or(|last| t > *last) {
            kept.push(t);
        }
    }
    if let Some(why) = vehicle::drives::unusable(&kept, fixes.len() - kept.len()) {
        bail!("{}: no lane from these fixes: {why}", r.fixes.display());
    }
    let mut session = Session::new(r.lane, r.journal, r.spacing_m, r.begin_at_s, r.end_at_s)?;
    let start = Instant::now();
    let mut stdout = std::io::stdout().lock();
    for (k, &(t, fix)) in fixes.iter().enumerate() {
        if r.rate_hz > 0.0 {
            let due = start + Duration::from_secs_f64(k as f64 / r.rate_hz);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
        session.fix(t, fix, &mut stdout)?;
    }
    session.finish(r.out, r.closed)
}

/// Options of a recording from a USB GPS receiver.
#[derive(Debug, Clone)]
pub struct SerialRecording<'a> {
    pub lane: &'a str,
    pub port: &'a str,
    pub baud: u32,
    pub journal: &'a Path,
    pub out: &'a Path,
    pub begin_at_s: Option<f64>,
    pub end_at_s: Option<f64>,
    pub closed: bool,
    pub spacing_m: f64,
    pub gate: waypoints::nmea::GateConfig,
    /// Stop after this many seconds of fixes.
    pub for_s: Option<f64>,
}

/// What the GPS gate let through and held back, for the closing summary.
#[derive(Debug, Default)]
struct Tally {
    fixes: usize,
    no_fix: usize,
    poor_hdop: usize,
    few_satellites: usize,
    bad: usize,
}

/// Record a lane from NMEA sentences on a serial port until the port
/// closes, `q` is typed (`b`/`e` mark the zone), or `for_s` passes.
pub fn serial(r: &SerialRecording<'_>) -> Result<String> {
    use waypoints::nmea::{Gate, LineRead};
    let port = crate::gps::open(r.port, r.baud, "--port")?;
    let mut session = Session::new(r.lane, r.journal, r.spacing_m, r.begin_at_s, r.end_at_s)?;
    let keys = keys_from_stdin();
    let mut gate = Gate::new(r.gate);
    let mut tally = Tally::default();
    let mut shown: Option<String> = None;
    let mut stdout = std::io::stdout().lock();
    let _ = writeln!(
        stdout,
        "recording lane {:?} from {} at {} baud: b marks the zone's begin, e its end, q stops",
        r.lane, r.port, r.baud
    );
    let mut lines = crate::gps::Lines::new(port);
    let mut last_t = 0.0;
    loop {
        let line = match lines.next_line() {
            crate::gps::Got::Closed => break,
            crate::gps::Got::Idle => None,
            crate::gps::Got::Line(l) => Some(l),
        };
        match keys.try_recv() {
            Ok('b') => session.mark(Mark::Begin, &mut stdout)?,
            Ok('e') => session.mark(Mark::End, &mut stdout)?,
            Ok('q') => break,
            _ => {}
        }
        let Some(line) = line else { continue };
        let verdict = gate.line(&line);
        let now = crate::gps::condition(&verdict, &r.gate);
        if now.is_some() && now != shown {
            let _ = writeln!(stdout, "{}", now.as_deref().unwrap_or_default());
            shown = now;
        }
        match verdict {
            LineRead::Fix { t_s, fix, .. } => {
                tally.fixes += 1;
                last_t = t_s;
                session.fix(t_s, fix, &mut stdout)?;
            }
            LineRead::NoFix => tally.no_fix += 1,
            LineRead::PoorHdop(_) => tally.poor_hdop += 1,
            LineRead::FewSatellites(_) => tally.few_satellites += 1,
            LineRead::Bad(e) => {
                tally.bad += 1;
                let _ = writeln!(stdout, "gps: skipped: {e}");
            }
            LineRead::OutOfOrder { t_s, last_s } => {
                tally.bad += 1;
                let _ = writeln!(
                    stdout,
                    "gps: skipped: a fix at {t_s:.2} s is not after the last one ({last_s:.2} s)"
                );
            }
            LineRead::Ignored => {}
        }
        if r.for_s.is_some_and(|s| last_t >= s) {
            break;
        }
    }
    let mut text = format!(
        "{} fixes used; skipped {} without a fix, {} with a poor HDOP, {} with few satellites, {} bad sentences\n",
        tally.fixes, tally.no_fix, tally.poor_hdop, tally.few_satellites, tally.bad
    );
    text.push_str(&session.finish(r.out, r.closed)?);
    Ok(text)
}

/// Keys typed on stdin (one per line), read on a thread.
fn keys_from_stdin() -> std::sync::mpsc::Receiver<char> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::stdin().lines().map_while(Result::ok) {
            if let Some(c) = line.trim().chars().next() {
                if tx.send(c).is_err() {
                    return;
                }
            }
        }
    });
    rx
}

/// Recover a journal (after a crash) and save what it holds.
pub fn resume(journal: &Path, out: &Path, closed: bool) -> Result<String> {
    let r = recover(journal, RecorderConfig::default())?;
    let mut text = String::new();
    if let Some(torn) = &r.torn {
        text = format!(
            "dropped a torn last line {torn:?} (the write the crash interrupted)
"
        );
    }
    text.push_str(&save(&r.recorder, out, closed)?);
    Ok(text)
}

/// `station record ...`: the command line's subcommand, its text printed.
///
/// # Errors
/// The recording's.
pub fn from_cli(cmd: crate::cli::RecordCmd) -> anyhow::Result<bool> {
    use crate::cli::RecordCmd;
    let print = |s: String| {
        crate::emit(&s);
        true
    };
    match cmd {
        RecordCmd::Replay {
            lane,
            fixes,
            journal,
            out,
            rate_hz,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
        } => replay(&Replay {
            lane: &lane,
            fixes: &fixes,
            journal: &journal,
            out: &out,
            rate_hz,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
        })
        .map(print),
        RecordCmd::Serial {
            port,
            baud,
            lane,
            out,
            journal,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
            max_hdop,
            for_s,
        } => {
            let journal = journal.unwrap_or_else(|| out.with_extension("journal"));
            serial(&SerialRecording {
                lane: &lane,
                port: &port,
                baud,
                journal: &journal,
                out: &out,
                begin_at_s,
                end_at_s,
                closed,
                spacing_m,
                gate: waypoints::nmea::GateConfig {
                    max_hdop,
                    ..waypoints::nmea::GateConfig::default()
                },
                for_s,
            })
            .map(print)
        }
        RecordCmd::Resume {
            journal,
            out,
            closed,
        } => resume(&journal, &out, closed).map(print),
    }
}
