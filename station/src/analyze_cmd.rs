//! `station analyze FILE...`: the paper's real drives, cleaned (the rule
//! is documented in `vehicle::drives`), with the same figures as the
//! simulator's runs, and the paper's reduction where a human drive of the
//! same config is among the files; and the station's own sessions, read
//! from their rosbags ([`crate::session`]), with plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use vehicle::drives::{clean, drive_name, parse_csv, CleanDrive};
use vehicle::metrics::reduction_pct;

/// Analyze the files (drive CSVs and session bags); returns the tables.
/// With `plots`, each bag's speed plot and time-space diagram go there.
pub fn analyze(files: &[PathBuf], plots: Option<&Path>) -> Result<String> {
    if files.is_empty() {
        bail!("analyze needs at least one drive CSV or session bag");
    }
    let (bags, csvs): (Vec<&PathBuf>, Vec<&PathBuf>) = files
        .iter()
        .partition(|f| f.extension().is_some_and(|e| e == "bag"));
    let mut out = String::new();
    for b in bags {
        out.push_str(&analyze_bag(b, plots)?);
    }
    if !csvs.is_empty() {
        out.push_str(&analyze_csvs(&csvs)?);
    }
    Ok(out)
}

/// One session's bag: a row per car, and its plots.
pub fn analyze_bag(file: &Path, plots: Option<&Path>) -> Result<String> {
    let shown = file.display().to_string();
    let bytes = std::fs::read(file).with_context(|| format!("{shown}: cannot read"))?;
    let bag = crate::bag::read(&bytes).with_context(|| format!("{shown}: not a readable bag"))?;
    let session = crate::session::Session::from_bag(&bag, &shown)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "session {shown}: course {}, {} messages in {} chunks{}",
        session.course.name,
        bag.messages.len(),
        bag.chunks,
        if session.cut_short {
            " (cut short: read up to its last complete chunk)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "{:<10} {:<12} {:>6} {:>6} {:>6} {:>6} {:>5} {:>5} {:>5}",
        "car", "lane", "samples", "start", "window", "run", "v", "stops", "red"
    );
    for c in &session.cars {
        match c.figures() {
            Some(f) => {
                let _ = writeln!(
                    s,
                    "{:<10} {:<12} {:>7} {:>6.1} {:>6.2} {:>6.2} {:>5.2} {:>5} {:>5}",
                    c.name,
                    c.lane,
                    c.samples.len(),
                    f.start_s,
                    f.abs_accel_window,
                    f.abs_accel_run,
                    f.avg_velocity_mps,
                    f.stops,
                    c.red_crossings
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "{:<10} {:<12} {:>7}  (the car never leaves)",
                    c.name,
                    c.lane,
                    c.samples.len()
                );
            }
        }
    }
    let _ = writeln!(
        s,
        "Speeds from each car's odometry; times from the messages' stamps; window and run ∫|a|dt (m/s) \
         as the simulator's summary; red: zone entries while /spat showed the car's group not green."
    );
    if let Some(dir) = plots {
        let stem = file.file_stem().map_or_else(
            || "session".to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        let written = crate::plot::session(dir, &stem, &session)?;
        for p in written {
            let _ = writeln!(s, "wrote {}", p.display());
        }
    }
    s.push('\n');
    Ok(s)
}

fn analyze_csvs(files: &[&PathBuf]) -> Result<String> {
    let mut rows: Vec<(String, Option<vehicle::drives::DriveName>, CleanDrive)> = Vec::new();
    let mut notes = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(f).with_context(|| format!("{}: cannot read", f.display()))?;
        let raw = parse_csv(&text, &f.display().to_string(), 1)?;
        if let Some(why) = raw.unusable() {
            bail!("{}: no figures from this drive: {why}", f.display());
        }
        if let Some(note) = raw.dropped_note() {
            notes.push(format!("{}: {note}", f.display()));
        }
        let stem = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        rows.push((stem.clone(), drive_name(&stem), clean(&raw)));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<26} {:>6} {:>5} {:>6} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6} {:>8}",
        "drive", "kept", "drop", "start", "window", "run", "cruise", "v", "stops", "Wh", "-human.w"
    );
    for (stem, name, d) in &rows {
        let Some(f) = d.figures() else {
            let _ = writeln!(
                s,
                "{stem:<26} {:>6} {:>5}  (the car never leaves)",
                d.t_s.len(),
                d.dropped
            );
            continue;
        };
        let human = name.as_ref().and_then(|n| {
            rows.iter()
                .find(|(_, m, _)| {
                    m.as_ref()
                        .is_some_and(|m| m.driver == "human" && m.config == n.config)
                })
                .and_then(|(_, _, h)| h.figures())
        });
        let red = human.and_then(|h| reduction_pct(h.abs_accel_window, f.abs_accel_window));
        let _ = writeln!(
            s,
            "{stem:<26} {:>6} {:>5} {:>6.1} {:>6.2} {:>6.2} {:>6.2} {:>5.2} {:>5} {:>6.2} {:>8}",
            d.t_s.len(),
            d.dropped,
            f.start_s,
            f.abs_accel_window,
            f.abs_accel_run,
            f.abs_accel_cruise,
            f.avg_velocity_mps,
            f.stops,
            f.energy_wh,
            red.map_or_else(|| "-".into(), |r| format!("{r:.1}"))
        );
    }
    for n in &notes {
        let _ = writeln!(s, "{n}");
    }
    let _ = writeln!(
        s,
        "\nSpeeds smoothed over 1 s after dropping impossible samples; times from each file's first sample; \
         the window is 35–65 s after the car starts rolling."
    );
    Ok(s)
}
