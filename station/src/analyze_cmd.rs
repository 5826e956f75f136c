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
use vehicle::report::{Column, Table};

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
    // A car's odometry mostly out of order, or too short: no figures.
    for c in &session.cars {
        let t: Vec<f64> = c.samples.iter().map(|s| s.t_s).collect();
        if let Some(why) = vehicle::drives::unusable(&t, c.dropped) {
            bail!("{shown}: car {}: no figures from it: {why}", c.name);
        }
    }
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
    s.push_str(&car_table(&session.cars));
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

/// A session's cars, a row each: its figures, or that it never leaves.
fn car_table(cars: &[crate::session::CarTrack]) -> String {
    let mut t = Table::new(&[
        Column::left("car", 10).gap(0),
        Column::left("lane", 12),
        Column::right("samples", 7),
        Column::right("start", 6),
        Column::right("window", 6),
        Column::right("run", 6),
        Column::right("v", 5),
        Column::right("stops", 5),
        Column::right("red", 5),
    ]);
    for c in cars {
        let (name, lane, samples) = (c.name.clone(), c.lane.clone(), c.samples.len().to_string());
        let Some(f) = c.figures() else {
            t.row_ending(&[name, lane, samples], "  (the car never leaves)");
            continue;
        };
        t.row(&[
            name,
            lane,
            samples,
            format!("{:.1}", f.start_s),
            format!("{:.2}", f.abs_accel_window),
            format!("{:.2}", f.abs_accel_run),
            format!("{:.2}", f.avg_velocity_mps),
            f.stops.to_string(),
            c.red_crossings.to_string(),
        ]);
    }
    t.finish()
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
    let mut t = Table::new(&[
        Column::left("drive", 26).gap(0),
        Column::right("kept", 6),
        Column::right("drop", 5),
        Column::right("start", 6),
        Column::right("window", 6),
        Column::right("run", 6),
        Column::right("cruise", 6),
        Column::right("v", 5),
        Column::right("stops", 5),
        Column::right("Wh", 6),
        Column::right("-human.w", 8),
    ]);
    for (stem, name, d) in &rows {
        let Some(f) = d.figures() else {
            t.row_ending(
                &[stem.clone(), d.t_s.len().to_string(), d.dropped.to_string()],
                "  (the car never leaves)",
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
        t.row(&[
            stem.clone(),
            d.t_s.len().to_string(),
            d.dropped.to_string(),
            format!("{:.1}", f.start_s),
            format!("{:.2}", f.abs_accel_window),
            format!("{:.2}", f.abs_accel_run),
            format!("{:.2}", f.abs_accel_cruise),
            format!("{:.2}", f.avg_velocity_mps),
            f.stops.to_string(),
            format!("{:.2}", f.energy_wh),
            red.map_or_else(|| "-".into(), |r| format!("{r:.1}")),
        ]);
    }
    let mut s = t.finish();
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

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use ros_glue::msg::nav_msgs::Odometry;
    use ros_glue::msg::std_msgs;
    use rosrust::RosMsg as _;

    use crate::bag::{Connection, Time, Writer};

    /// A session's bag: the lot's course and car1's odometry at 10 Hz for
    /// `seconds`, driving its lane at 2 m/s, stamped in the order `order`
    /// gives (`k` → the stamp's index).
    fn bag(seconds: u32, order: impl Fn(u32) -> u32) -> std::path::PathBuf {
        let lot = waypoints::builtin::campus_lot();
        let route = waypoints::Route::new(&lot).unwrap();
        let lane = route.lane("northbound").unwrap();
        let mut w = Writer::new(Cursor::new(Vec::new())).unwrap();
        let course = w.connect(Connection::of::<std_msgs::String>(
            crate::session_bag::COURSE_TOPIC,
            true,
        ));
        let odom = w.connect(Connection::of::<Odometry>("/car1/odom", false));
        let mut b = Vec::new();
        std_msgs::String {
            data: waypoints::yaml::course_to_string(&lot).unwrap(),
        }
        .encode(&mut b)
        .unwrap();
        w.write(course, Time::from_secs_f64(1.0), &b).unwrap();
        let n = seconds * 10;
        for k in 0..n {
            let i = order(k) % n;
            let t = 1.0 + f64::from(i) / 10.0;
            let (p, _) = lane.line.pose_at(2.0 * f64::from(i) / 10.0);
            let mut o = Odometry::default();
            o.header.stamp = rosrust::Time::from_nanos((t * 1e9) as i64);
            o.pose.pose.position.x = p.east_m;
            o.pose.pose.position.y = p.north_m;
            o.twist.twist.linear.x = 2.0;
            let mut bytes = Vec::new();
            o.encode(&mut bytes).unwrap();
            w.write(odom, Time::from_secs_f64(1.0 + f64::from(k) / 10.0), &bytes)
                .unwrap();
        }
        let path = std::env::temp_dir().join(format!(
            "analyze-{}-{seconds}-{}.bag",
            std::process::id(),
            order(1)
        ));
        std::fs::write(&path, w.finish().unwrap().into_inner()).unwrap();
        path
    }

    #[test]
    fn a_bag_mostly_out_of_order_or_too_short_gives_no_figures() {
        let good = bag(30, |k| k);
        let table = super::analyze_bag(&good, None).expect("an ordered 30 s bag");
        assert!(table.contains("car1"), "{table}");
        // Stamps shuffled (a stride through them): most go backwards.
        let shuffled = bag(30, |k| k * 7);
        let err = super::analyze_bag(&shuffled, None).unwrap_err().to_string();
        assert!(
            err.contains("car car1: no figures from it:")
                && err.contains("were dropped (more than a fifth"),
            "{err}"
        );
        assert!(
            err.contains(&shuffled.display().to_string()),
            "names the file: {err}"
        );
        let short = bag(5, |k| k);
        let err = super::analyze_bag(&short, None).unwrap_err().to_string();
        assert!(
            err.contains("under the 10 s a drive's figures need"),
            "{err}"
        );
        for p in [good, shuffled, short] {
            let _ = std::fs::remove_file(p);
        }
    }
}
