//! `station record`: recording from GPS fixes, and recovering the journal
//! after a kill -9.

use std::fmt::Write as _;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::{scratch, station};
use vehicle::sim::{GpsConfig, VehicleSpec};
use vehicle::{DriverKind, SimConfig, World};

/// Two laps of the built-in inner lane, as the simulated GPS saw them
/// (5 cm noise), as `t_s,lat,lon`.
fn fixes_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let course = waypoints::builtin::campus_lot();
    let plan = rsu::SignalPlan::fixed(
        &["northbound", "southbound"],
        rsu::Mode::Crosswalk,
        25.0,
        25.0,
    )
    .expect("fixture");
    let spec = VehicleSpec {
        name: "car".into(),
        lane: "northbound".into(),
        driver: DriverKind::NonAdaptive,
        start_m: 0.0,
        start_speed_mps: 0.0,
        laps: 1.0,
    };
    let cfg = SimConfig {
        gps: GpsConfig {
            noise_sd_m: 0.05,
            ..GpsConfig::default()
        },
        ..SimConfig::default()
    };
    let mut world = World::new(&course, plan, &[spec], cfg).expect("fixture");
    world.run();
    let mut text = String::from("t_s,lat,lon\n");
    for f in &world.vehicles[0].gps {
        let _ = writeln!(
            text,
            "{},{},{}",
            f.t_s, f.position.lat_deg, f.position.lon_deg
        );
    }
    let path = dir.join("fixes.csv");
    std::fs::write(&path, text).expect("fixture");
    path
}

fn points(course: &std::path::Path) -> Vec<waypoints::LatLon> {
    let (_, c) = waypoints::yaml::load_course(course).expect("fixture");
    c.lanes[0].points_deg.clone()
}

#[test]
fn replay_records_a_lane_with_its_crossing_zone() {
    let dir = scratch("record");
    let fixes = fixes_csv(&dir);
    let (journal, out) = (dir.join("j"), dir.join("north.yaml"));
    let (ok, stdout, err) = station(&[
        "record",
        "replay",
        "--lane",
        "northbound",
        "--fixes",
        fixes.to_str().unwrap(),
        "--journal",
        journal.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--closed",
        "--begin-at-s",
        "30",
        "--end-at-s",
        "34",
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("saved"), "{stdout}");
    assert!(!journal.exists(), "a finished recording leaves no journal");
    let (_, course) = waypoints::yaml::load_course(&out).unwrap();
    assert_eq!(course.intersections.len(), 1);
    let gaps = waypoints::validate::gaps_m(&course.lanes[0].points_deg, false);
    let med = waypoints::validate::median(&gaps).unwrap();
    assert!((3.0..3.5).contains(&med), "median spacing {med}");
    // One lap of ~76 m at ~3 m spacing.
    assert!(
        (20..=27).contains(&course.lanes[0].points_deg.len()),
        "{}",
        course.lanes[0].points_deg.len()
    );
}

#[test]
fn a_recording_killed_with_9_is_recovered_from_its_journal() {
    let dir = scratch("kill9");
    let fixes = fixes_csv(&dir);
    let full_out = dir.join("full.yaml");
    let (ok, _, err) = station(&[
        "record",
        "replay",
        "--lane",
        "northbound",
        "--fixes",
        fixes.to_str().unwrap(),
        "--journal",
        dir.join("jfull").to_str().unwrap(),
        "--out",
        full_out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let full = points(&full_out);
    let journal = dir.join("j");
    let mut child = Command::new(env!("CARGO_BIN_EXE_station"))
        .args([
            "record",
            "replay",
            "--lane",
            "northbound",
            "--rate-hz",
            "300",
            "--fixes",
        ])
        .arg(&fixes)
        .arg("--journal")
        .arg(&journal)
        .arg("--out")
        .arg(dir.join("never.yaml"))
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    // Killed mid-recording: as soon as it has reported four waypoints.
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let is_point = |l: &str| l.starts_with("waypoint ");
    let mut printed = 0;
    let mut line = String::new();
    while printed < 4 {
        line.clear();
        if std::io::BufRead::read_line(&mut out, &mut line).unwrap() == 0 {
            break;
        }
        printed += usize::from(is_point(&line));
    }
    child.kill().unwrap(); // SIGKILL
    let _ = child.wait();
    let mut rest = String::new();
    out.read_to_string(&mut rest).unwrap();
    let printed = printed + rest.lines().filter(|l| is_point(l)).count();
    assert!(
        printed > 3 && printed < full.len(),
        "killed mid-recording: {printed} of {}",
        full.len()
    );
    let out = dir.join("recovered.yaml");
    let (ok, stdout, err) = station(&[
        "record",
        "resume",
        "--journal",
        journal.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("saved"), "{stdout}");
    let got = points(&out);
    // Every waypoint it reported is on disk, and they are the run's own.
    assert!(
        got.len() >= printed,
        "recovered {} of {printed} reported",
        got.len()
    );
    assert_eq!(got[..], full[..got.len()]);
}

/// One lap of a paper's real drive (human, 25/25; its car 1 drove the
/// outer, eastbound lane: distances up to its ~100 m), placed on the
/// paper's own recorded lane by its distance to the stop: (unix time,
/// position).
fn real_lap() -> Vec<(f64, waypoints::LatLon)> {
    let path = system_tests::paper_drive("human_25green_25red");
    let text = std::fs::read_to_string(&path).expect("the paper's drive");
    let drive = vehicle::drives::parse_csv(&text, &path.display().to_string(), 1).expect("parses");
    let (_, course) = waypoints::yaml::load_course(&system_tests::paper_waypoints("eastbound"))
        .expect("the paper's lane");
    let route = waypoints::Route::new(&course).expect("a route");
    let lane = &route.lanes()[0];
    let stop_s = lane.stops()[0].stop_m;
    // From just past the stop line to the next time the car is there.
    let d = &drive.distance_m;
    let wraps: Vec<usize> = (1..d.len()).filter(|&i| d[i] - d[i - 1] > 40.0).collect();
    let (a, b) = (wraps[0], wraps[1]);
    (a..b)
        .map(|i| {
            let s = lane.line.wrap_s(stop_s - d[i]);
            let (p, _) = lane.line.pose_at(s);
            (drive.t_s[i], route.frame().to_geo(p))
        })
        .collect()
}

fn nmea_angle(deg: f64, digits: usize, pos: char, neg: char) -> String {
    let a = deg.abs();
    let whole = a.trunc();
    let minutes = (a - whole) * 60.0;
    format!(
        "{:0digits$}{:08.5},{}",
        whole as u32,
        minutes,
        if deg >= 0.0 { pos } else { neg }
    )
}

fn gga(unix_s: f64, p: waypoints::LatLon, quality: u8) -> String {
    let tod = unix_s.rem_euclid(86_400.0);
    let (h, m, s) = (
        (tod / 3600.0) as u32,
        ((tod % 3600.0) / 60.0) as u32,
        tod % 60.0,
    );
    waypoints::nmea::sentence(&format!(
        "GPGGA,{h:02}{m:02}{s:05.2},{},{},{quality},{},0.9,190.0,M,-34.0,M,,",
        nmea_angle(p.lat_deg, 2, 'N', 'S'),
        nmea_angle(p.lon_deg, 3, 'E', 'W'),
        if quality > 0 { 9 } else { 0 },
    ))
}

/// The drive `lap` as GGA sentences: 30 fixes in the middle without a fix
/// (and `far` from the lot), and every 40th followed by a corrupted one.
fn write_the_drive(
    master: &mut impl std::io::Write,
    lap: &[(f64, waypoints::LatLon)],
    far: waypoints::LatLon,
) {
    let no_fix = (lap.len() / 2)..(lap.len() / 2 + 30);
    for (k, (t, p)) in lap.iter().enumerate() {
        let mut lines = String::new();
        if no_fix.contains(&k) {
            lines.push_str(&gga(*t, far, 0));
        } else {
            lines.push_str(&gga(*t, *p, 1));
        }
        lines.push_str("\r\n");
        if k % 40 == 7 {
            // A corrupted sentence: one digit changed after the checksum was made.
            let bad = gga(*t, far, 1).replacen("GPGGA,", "GPGGA,1", 1);
            lines.push_str(&bad);
            lines.push_str("\r\n");
        }
        master.write_all(lines.as_bytes()).expect("write");
    }
}

/// `station record serial` on `port`, its output read as it comes (so a
/// full pipe never stops it reading the port).
struct SerialRecorder {
    child: system_tests::Child,
    lines: std::sync::mpsc::Receiver<String>,
    stdout: String,
}

impl SerialRecorder {
    fn start(port: &str, out: &std::path::Path) -> Self {
        let mut child = system_tests::Child::spawn(
            Command::new(env!("CARGO_BIN_EXE_station"))
                .args(["record", "serial", "--port", port, "--baud", "9600"])
                .args(["--lane", "eastbound", "--out"])
                .arg(out)
                .args(["--closed", "--begin-at-s", "0", "--end-at-s", "1.5"])
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped()),
        );
        let stdout = child.0.stdout.take().expect("piped");
        let (tx, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            use std::io::BufRead;
            for line in std::io::BufReader::new(stdout)
                .lines()
                .map_while(Result::ok)
            {
                if tx.send(line + "\n").is_err() {
                    break;
                }
            }
        });
        Self {
            child,
            lines,
            stdout: String::new(),
        }
    }

    /// Wait up to `within` until what it said satisfies `done`.
    fn until(&mut self, within: Duration, done: impl Fn(&str) -> bool) -> bool {
        let deadline = std::time::Instant::now() + within;
        while !done(&self.stdout) {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            match self
                .lines
                .recv_timeout(left.min(Duration::from_millis(200)))
            {
                Ok(line) => self.stdout.push_str(&line),
                Err(_) if left.is_zero() => return false,
                Err(_) => {}
            }
        }
        true
    }

    /// Its end, and all it said.
    fn end(self) -> (std::process::Output, String) {
        let output = self
            .child
            .wait_timeout(Duration::from_secs(30))
            .expect("the recorder ends");
        let mut stdout = self.stdout;
        stdout.extend(self.lines.iter());
        (output, stdout)
    }
}

#[test]
fn a_usb_gps_on_a_pty_replaying_a_real_drive_records_a_lane_course_check_accepts() {
    use serialport::SerialPort as _;
    use std::io::Write;
    if system_tests::skip_without_reference() {
        return;
    }
    let dir = scratch("usb-gps");
    let lap = real_lap();
    let (opened, slave) = serialport::TTYPort::pair().expect("a pty pair");
    // posix_openpt's descriptor is inherited by children: keep a close-on-
    // exec clone, so the recorder sees the end when this test closes it.
    let mut master = opened.try_clone_native().expect("clone");
    drop(opened);
    let out = dir.join("east.yaml");
    let mut recorder = SerialRecorder::start(&slave.name().expect("pty name"), &out);
    drop(slave);
    // The drive starts once the recorder has the port open.
    let opened = recorder.until(Duration::from_secs(30), |s| s.contains("recording lane"));
    assert!(
        opened,
        "the recorder never opened the port: {}",
        recorder.stdout
    );
    // A loaded machine may leave the port unread for a while: wait, never fail.
    master
        .set_timeout(Duration::from_secs(60))
        .expect("a write timeout");
    // Far from the lot: recorded, it would wreck the lane.
    let far = waypoints::LatLon::new(lap[0].1.lat_deg + 0.01, lap[0].1.lon_deg);
    write_the_drive(&mut master, &lap, far);
    master.flush().expect("flush");
    // The last corrupted sentence read, the receiver is unplugged: it saves.
    let skips = lap.len().div_ceil(40);
    recorder.until(Duration::from_secs(60), |s| {
        s.matches("gps: skipped:").count() >= skips
    });
    std::thread::sleep(Duration::from_millis(300));
    drop(master);
    let (output, stdout) = recorder.end();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("gps: no fix: not recording"), "{stdout}");
    assert!(
        stdout.contains("gps: skipped:") && stdout.contains("checksum"),
        "{stdout}"
    );
    assert!(
        stdout.contains("marked the zone's begin") && stdout.contains("marked the zone's end"),
        "{stdout}"
    );
    let skipped = stdout
        .lines()
        .filter(|l| l.starts_with("gps: skipped:"))
        .count();
    assert_eq!(skipped, lap.len().div_ceil(40), "{stdout}");
    // The lane: ~3 m apart, the far fixes nowhere in it, and course check accepts it.
    let (_, course) = waypoints::yaml::load_course(&out).expect("saved");
    let pts = &course.lanes[0].points_deg;
    let gaps = waypoints::validate::gaps_m(pts, true);
    let med = waypoints::validate::median(&gaps).expect("gaps");
    assert!((3.0..3.6).contains(&med), "median spacing {med}");
    eprintln!(
        "usb gps: {} waypoints, median spacing {med:.2} m",
        pts.len()
    );
    assert!(pts.iter().all(|p| waypoints::haversine_m(*p, far) > 500.0));
    let (ok, check, err) = station(&["course", "check", out.to_str().unwrap()]);
    assert!(ok, "{check}{err}");
}

#[test]
fn replay_says_which_fixes_it_skipped_and_why() {
    let dir = scratch("replay-bad");
    let fixes = fixes_csv(&dir);
    let text = std::fs::read_to_string(&fixes).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    // A NaN latitude, two rows swapped, and one fix 1 km away.
    let field = |l: &str, i: usize| l.split(',').nth(i).unwrap().to_owned();
    lines[100] = format!("{},NaN,{}", field(&lines[100], 0), field(&lines[100], 2));
    lines.swap(200, 201);
    let lat: f64 = field(&lines[300], 1).parse().unwrap();
    lines[300] = format!(
        "{},{},{}",
        field(&lines[300], 0),
        lat + 0.01,
        field(&lines[300], 2)
    );
    std::fs::write(&fixes, lines.join("\n") + "\n").unwrap();
    let (journal, out) = (dir.join("j"), dir.join("north.yaml"));
    let (ok, stdout, err) = station(&[
        "record",
        "replay",
        "--lane",
        "northbound",
        "--fixes",
        fixes.to_str().unwrap(),
        "--journal",
        journal.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--closed",
    ]);
    assert!(ok, "{err}");
    assert!(
        // The 1 km fix is refused by the GPS filter before the speed gate
        // sees it; no good fix of the real drive is refused.
        stdout.contains("skipped fixes: 1 not a time and coordinate, 1 not after the fix before, 1 an outlier the GPS filter refused"),
        "{stdout}"
    );
}

/// The rule `analyze` keeps: fixes mostly out of order, or under 10 s of
/// them, make no lane; the command says why, naming the file and the
/// counts, and journals nothing.
#[test]
fn replay_refuses_fixes_mostly_out_of_order_or_too_short() {
    let dir = scratch("replay-refused");
    let frame = waypoints::LocalFrame::new(waypoints::LatLon::new(42.472, -83.25));
    let write = |name: &str, times: &[f64]| {
        let mut text = String::from("t_s,lat,lon\n");
        for (k, t) in times.iter().enumerate() {
            let p = frame.to_geo(waypoints::Enu::new(f64::from(k as u32) * 0.5, 0.0));
            let _ = writeln!(text, "{t},{},{}", p.lat_deg, p.lon_deg);
        }
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    // 300 fixes over 30 s with their times in a stride order.
    let shuffled: Vec<f64> = (0..300u32)
        .map(|k| f64::from((k * 7) % 300) / 10.0)
        .collect();
    let short: Vec<f64> = (0..50u32).map(|k| f64::from(k) / 10.0).collect();
    for (name, times, says) in [
        (
            "shuffled.csv",
            shuffled,
            "timed rows were dropped (more than a fifth",
        ),
        ("short.csv", short, "under the 10 s"),
    ] {
        let fixes = write(name, &times);
        let journal = dir.join(format!("{name}.journal"));
        let (ok, _, err) = station(&[
            "record",
            "replay",
            "--lane",
            "north",
            "--fixes",
            fixes.to_str().unwrap(),
            "--journal",
            journal.to_str().unwrap(),
            "--out",
            dir.join(format!("{name}.yaml")).to_str().unwrap(),
        ]);
        assert!(!ok, "{name}: refused");
        assert!(
            err.contains(&format!("{}: no lane from these fixes", fixes.display()))
                && err.contains(says),
            "{name}: {err}"
        );
        assert!(!journal.exists(), "{name}: nothing journaled");
    }
}
