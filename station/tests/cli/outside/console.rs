//! The console in a real terminal (tmux): start it on the simulated
//! crosswalk, wait for both cars to move, change the green duration, see
//! the RSU accept it and its SPaT carry it, quit, and find nothing left.

use std::process::Command;
use std::time::{Duration, Instant};

use crate::left_behind;

/// The console tests run one at a time: each drives a whole simulated lot.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn tmux(args: &[&str]) -> String {
    let out = Command::new("tmux").args(args).output().expect("tmux runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn wait_for(session: &str, what: &str, limit: Duration, pred: impl Fn(&str) -> bool) -> String {
    let start = Instant::now();
    loop {
        let screen = tmux(&["capture-pane", "-p", "-t", session]);
        if pred(&screen) {
            return screen;
        }
        assert!(
            start.elapsed() < limit,
            "{what} did not happen within {limit:?}; the screen:\n{screen}"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Press `q` and wait for the console (and its tmux session) to end.
fn quit_and_wait(session: &str) {
    tmux(&["send-keys", "-t", session, "q"]);
    // With real cars on the lot, `q` asks first and says what stops.
    std::thread::sleep(Duration::from_millis(300));
    let screen = tmux(&["capture-pane", "-p", "-t", session]);
    if screen.contains("quit the console?") {
        assert!(screen.contains("quitting stops"), "{screen}");
        tmux(&["send-keys", "-t", session, "y"]);
    }
    let start = Instant::now();
    while Command::new("tmux")
        .args(["has-session", "-t", session])
        .status()
        .is_ok_and(|s| s.success())
    {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "the console did not quit"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// A console on the simulated crosswalk, started in `dir` (where its
/// journals go) against the master at `uri`, as a detached tmux session.
/// `None` when tmux is missing (which CI does not allow).
fn start_console(session: &str, uri: &str, dir: &std::path::Path, size: (u16, u16)) -> Option<()> {
    let scenario =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sim-crosswalk.yaml");
    start_station(
        session,
        uri,
        dir,
        size,
        &format!("console {}", scenario.display()),
    )
}

/// `station ARGS` in `dir` under tmux, as [`start_console`].
fn start_station(
    session: &str,
    uri: &str,
    dir: &std::path::Path,
    size: (u16, u16),
    args: &str,
) -> Option<()> {
    if Command::new("tmux").arg("-V").output().is_err() {
        assert!(std::env::var("CI").is_err(), "tmux is required in CI");
        eprintln!("skipped: tmux is not installed");
        return None;
    }
    let cmd = format!(
        "cd {d} && exec env ROS_MASTER_URI={uri} ROS_IP=127.0.0.1 ROS_HOME={d} {} {args}",
        env!("CARGO_BIN_EXE_station"),
        d = dir.display(),
    );
    let (w, h) = (size.0.to_string(), size.1.to_string());
    tmux(&["new-session", "-d", "-s", session, "-x", &w, "-y", &h, &cmd]);
    Some(())
}

/// The one session bag a console left in `dir/sessions`.
fn session_bag(dir: &std::path::Path) -> std::path::PathBuf {
    let bags: Vec<_> = std::fs::read_dir(dir.join("sessions"))
        .map(|d| d.filter_map(Result::ok).map(|e| e.path()).collect())
        .unwrap_or_default();
    assert_eq!(bags.len(), 1, "{bags:?}");
    bags[0].clone()
}

fn speed_of(screen: &str, car: &str) -> Option<f64> {
    screen
        .lines()
        .find(|l| l.trim_start_matches('│').starts_with(&format!("{car} ")))
        .and_then(|l| l.trim_start_matches('│').split_whitespace().nth(2))
        .and_then(|v| v.parse().ok())
}

/// Record car1's lane for 8 s (80 s of the lot's time) in the console of
/// `session`, journaled in `lanes`: the waypoints keep their ~3 m.
fn record_at_ten_times(session: &str, lanes: &std::path::Path) {
    tmux(&["send-keys", "-t", session, "r"]);
    wait_for(
        session,
        "the lane name asked",
        Duration::from_secs(10),
        |s| s.contains("lane name for car1: northbound_"),
    );
    tmux(&["send-keys", "-t", session, "Enter"]);
    std::thread::sleep(Duration::from_secs(8));
    tmux(&["send-keys", "-t", session, "r"]);
    let journal = std::fs::read_to_string(lanes.join("northbound.journal"))
        .expect("the recording's journal, in --journal-dir");
    let fixes: Vec<waypoints::LatLon> = journal
        .lines()
        .filter_map(|l| {
            let mut w = l.strip_prefix("P ")?.split_whitespace();
            Some(waypoints::LatLon::new(
                w.next()?.parse().ok()?,
                w.next()?.parse().ok()?,
            ))
        })
        .collect();
    let mut gaps: Vec<f64> = fixes
        .windows(2)
        .map(|w| waypoints::haversine_m(w[0], w[1]))
        .collect();
    gaps.sort_by(f64::total_cmp);
    assert!(
        gaps.len() >= 10,
        "{} waypoints in 40 s of driving",
        fixes.len()
    );
    let (median, max) = (gaps[gaps.len() / 2], gaps[gaps.len() - 1]);
    eprintln!(
        "recorded at 10×: {} waypoints, spacing median {median:.2} m, max {max:.2} m",
        fixes.len()
    );
    assert!(
        // A fix every 0.1 s of the lot's time at under 2.3 m/s: a waypoint
        // at most 3.23 m after the last, unless fixes are lost or refused.
        (2.9..=3.25).contains(&median) && max <= 3.5,
        "spacing at 10×: median {median:.2} m, max {max:.2} m (want ~3 m): {gaps:?}"
    );
}

/// A new user's first command: `station`, from a folder that is not the
/// checkout (the scenario and the nodes are inside the binary), with one
/// of the console's options. The demo runs on past its old two laps (70 s
/// at 10×), its header shows the simulated clock, and a lane recorded at
/// 10× keeps its ~3 m spacing.
#[test]
fn station_with_no_arguments_opens_the_simulated_lot_from_anywhere() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("bare{port}");
    let dir = crate::scratch("console-bare");
    assert!(!dir.starts_with(env!("CARGO_MANIFEST_DIR")));
    std::fs::create_dir_all(dir.join("lanes")).unwrap();
    let started = Instant::now();
    if start_station(&session, &uri, &dir, (120, 40), "--journal-dir lanes").is_none() {
        return;
    }
    let screen = wait_for(&session, "both cars moving", Duration::from_secs(40), |s| {
        speed_of(s, "car1").is_some_and(|v| v > 0.3) && speed_of(s, "car2").is_some_and(|v| v > 0.3)
    });
    assert!(screen.contains("sim-crosswalk (campus-lot)"), "{screen}");
    wait_for(
        &session,
        "the simulated clock",
        Duration::from_secs(10),
        |s| s.lines().next().is_some_and(|h| h.contains(" s at 10×")),
    );
    // Its children are `station node ...` of the same binary.
    let children = crate::left_behind(&uri);
    assert!(
        children.iter().any(|c| c.contains("node rsu")),
        "{children:?}"
    );
    record_at_ten_times(&session, &dir.join("lanes"));
    // Past the two laps the old demo stopped after: still moving, nothing
    // ended.
    while started.elapsed() < Duration::from_secs(70) {
        std::thread::sleep(Duration::from_millis(500));
    }
    let screen = wait_for(
        &session,
        "the cars still moving after 70 s",
        Duration::from_secs(20),
        |s| {
            speed_of(s, "car1").is_some_and(|v| v > 0.3)
                || speed_of(s, "car2").is_some_and(|v| v > 0.3)
        },
    );
    assert!(
        !screen.lines().next().unwrap_or_default().contains("exited"),
        "{screen}"
    );
    // SIGTERM quits as q does: children stopped, the bag finished.
    let pid = tmux(&["display-message", "-p", "-t", &session, "#{pane_pid}"])
        .trim()
        .to_owned();
    Command::new("kill").args(["-TERM", &pid]).status().unwrap();
    let start = std::time::Instant::now();
    while Command::new("tmux")
        .args(["has-session", "-t", &session])
        .status()
        .is_ok_and(|s| s.success())
    {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "SIGTERM did not end the console"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let left = left_behind(&uri);
    assert!(left.is_empty(), "left running: {left:?}");
    let bag = session_bag(&dir);
    let read = station::bag::read(&std::fs::read(&bag).unwrap()).expect("the bag");
    assert!(!read.cut_short);
    let crate_bag = rosbag::RosBag::new(&bag).expect("the rosbag crate opens it");
    let indexed = crate_bag
        .index_records()
        .filter(|r| matches!(r, Ok(rosbag::IndexRecord::ChunkInfo(_))))
        .count();
    assert_eq!(indexed, read.chunks, "every chunk indexed");
}

#[test]
fn the_console_runs_the_simulated_lot_and_edits_the_light_under_tmux() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("station{port}");
    if start_console(&session, &uri, &crate::scratch("console-edit"), (100, 32)).is_none() {
        return;
    }
    let moving = |s: &str| {
        speed_of(s, "car1").is_some_and(|v| v > 0.3) && speed_of(s, "car2").is_some_and(|v| v > 0.3)
    };
    wait_for(
        &session,
        "both cars moving",
        Duration::from_secs(40),
        moving,
    );
    // Green is the selected field: type 30 and send it.
    tmux(&["send-keys", "-t", &session, "3", "0", "Enter"]);
    wait_for(
        &session,
        "the RSU accepting the edit",
        Duration::from_secs(15),
        |s| s.contains("accepted: takes effect at the next"),
    );
    // After the boundary the SPaT counts down from the new 30 s green.
    let new_green = |s: &str| {
        s.lines().any(|l| {
            l.split_once("northbound green")
                .and_then(|(_, rest)| rest.split_whitespace().next())
                // "28.3s→red"
                .and_then(|v| v.split('s').next())
                .and_then(|v| v.parse::<f64>().ok())
                .is_some_and(|t| t > 25.0)
        })
    };
    wait_for(
        &session,
        "a 30 s green in the SPaT",
        Duration::from_secs(30),
        new_green,
    );
    quit_and_wait(&session);
    let left = left_behind(&uri);
    assert!(left.is_empty(), "left running: {left:?}");
}

/// A session's bag cut short by a kill reads up to its last complete
/// chunk (by our reader and by the rosbag crate's chunk scan).
fn a_cut_bag_reads_to_its_last_chunk(bag: &std::path::Path) {
    let bytes = std::fs::read(bag).expect("the bag");
    let read = station::bag::read(&bytes).expect("a killed console's bag");
    let s = station::session::Session::from_bag(&read, "killed").expect("a session");
    assert!(
        s.cars.iter().all(|c| c.samples.len() > 20),
        "{} messages",
        read.messages.len()
    );
    let crate_bag = rosbag::RosBag::new(bag).expect("the rosbag crate opens it");
    let chunks = crate_bag
        .chunk_records()
        .filter(|r| matches!(r, Ok(rosbag::ChunkRecord::Chunk(_))))
        .count();
    assert!(
        chunks >= 1 && chunks <= read.chunks,
        "{chunks} of {}",
        read.chunks
    );
}

/// Kill the console with -9 in the middle of a recording: the journal is
/// on disk; the next console offers it, and resuming keeps every waypoint.
#[test]
fn a_console_killed_during_a_recording_offers_its_journal_next_time() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = crate::scratch("console-kill");
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let points = |s: &str| -> Option<usize> {
        let rest = &s[s.find("REC car1")?..];
        rest.split_whitespace().nth(3)?.parse().ok()
    };
    let session = format!("kill{port}");
    if start_console(&session, &uri, &dir, (120, 40)).is_none() {
        return;
    }
    wait_for(&session, "cars moving", Duration::from_secs(40), |s| {
        speed_of(s, "car1").is_some_and(|v| v > 0.3)
    });
    // `r` asks for the lane's name (the car's lane): enter takes it.
    tmux(&["send-keys", "-t", &session, "r"]);
    wait_for(
        &session,
        "the lane name asked",
        Duration::from_secs(10),
        |s| s.contains("lane name for car1: northbound_"),
    );
    tmux(&["send-keys", "-t", &session, "Enter"]);
    let screen = wait_for(&session, "a few waypoints", Duration::from_secs(20), |s| {
        points(s).is_some_and(|n| n >= 5)
    });
    let before = points(&screen).unwrap();
    let pid = tmux(&["display-message", "-p", "-t", &session, "#{pane_pid}"])
        .trim()
        .to_owned();
    Command::new("kill").args(["-9", &pid]).status().unwrap();
    let _ = Command::new("tmux")
        .args(["kill-session", "-t", &session])
        .status();
    // A kill -9 leaves the console no time to stop its children.
    // (By pid: another test may run the same command lines.)
    for (pid, _) in crate::left_behind_pids(&uri) {
        let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
    }
    a_cut_bag_reads_to_its_last_chunk(&session_bag(&dir));
    let journal = dir.join("northbound.journal");
    let recovered =
        station::journal::recover(&journal, waypoints::record::RecorderConfig::default()).unwrap();
    assert!(
        recovered.recorder.points().len() >= before,
        "{} of {before} waypoints on disk",
        recovered.recorder.points().len()
    );
    let session = format!("again{port}");
    start_console(&session, &uri, &dir, (120, 40));
    wait_for(
        &session,
        "the journal offered",
        Duration::from_secs(20),
        |s| s.contains("press R to"),
    );
    tmux(&["send-keys", "-t", &session, "R"]);
    wait_for(
        &session,
        "the recording resumed",
        Duration::from_secs(20),
        |s| points(s).is_some_and(|n| n >= before),
    );
    quit_and_wait(&session);
    assert!(left_behind(&uri).is_empty());
}

#[test]
fn the_console_without_a_terminal_says_so_and_starts_nothing() {
    let (ok, _, err) = crate::station(&["console"]);
    assert!(!ok);
    assert!(
        err.contains("the console needs a terminal") && err.contains("station run"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn the_light_emulator_draws_its_heads_in_a_real_terminal() {
    let session = format!("emu-{}", std::process::id());
    let dir = crate::scratch("emu-tmux");
    let board = format!("127.0.0.1:{}", system_tests::free_port());
    let uri = format!("http://127.0.0.1:{}", system_tests::free_port());
    if start_station(
        &session,
        &uri,
        &dir,
        (80, 24),
        &format!("light emulate --tcp {board}"),
    )
    .is_none()
    {
        return;
    }
    let screen = wait_for(
        &session,
        "the heads without a link",
        Duration::from_secs(10),
        |s| s.contains("no link: flashing yellow"),
    );
    assert!(
        screen.contains("northbound") && screen.contains("southbound"),
        "{screen}"
    );
    let _rsu = system_tests::Child::spawn(
        Command::new(env!("CARGO_BIN_EXE_station"))
            .args([
                "node",
                "rsu",
                "--embedded-master",
                "--rosserial-tcp",
                &board,
            ])
            .env("ROS_MASTER_URI", &uri)
            .env("ROS_IP", "127.0.0.1")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null()),
    );
    let screen = wait_for(&session, "the heads linked", Duration::from_secs(10), |s| {
        s.contains(&format!("tcp {board}  linked"))
    });
    // Both heads green at the start of the crosswalk cycle: two lit lamps.
    assert_eq!(screen.matches('●').count(), 2, "{screen}");
    quit_and_wait(&session);
}

#[test]
fn a_usb_gps_appears_among_the_cars_with_its_fix() {
    use serialport::SerialPort as _;
    use std::io::Write as _;
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (opened, slave) = serialport::TTYPort::pair().expect("a pty pair");
    let path = slave.name().expect("pty name");
    let mut gps = opened.try_clone_native().expect("clone");
    drop((opened, slave));
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("gps{port}");
    let scenario =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sim-crosswalk.yaml");
    let args = format!("console {} --gps-serial {path}", scenario.display());
    if start_station(
        &session,
        &uri,
        &crate::scratch("console-gps"),
        (120, 40),
        &args,
    )
    .is_none()
    {
        return;
    }
    // A receiver at the lot's first waypoint, walking north, 5 Hz.
    let p0 = waypoints::builtin::campus_lot().lanes[0].points_deg[0];
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let stop = std::sync::Arc::clone(&done);
    let writer = std::thread::spawn(move || {
        for k in 0..300 {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                break;
            }
            let lat = p0.lat_deg + f64::from(k) * 2e-6;
            let (deg, min) = (lat.trunc(), (lat - lat.trunc()) * 60.0);
            let lon = -p0.lon_deg;
            let (ldeg, lmin) = (lon.trunc(), (lon - lon.trunc()) * 60.0);
            let body = format!(
                "GPGGA,1200{:02}.{:01}0,{:02}{:08.5},N,{:03}{:08.5},W,1,9,0.9,190.0,M,,M,,",
                k / 5,
                (k % 5) * 2,
                deg as u32,
                min,
                ldeg as u32,
                lmin
            );
            let line = waypoints::nmea::sentence(&body) + "\r\n";
            // Until the console opens the port, a write fails (EIO), as a
            // receiver talks to no one: keep sending, keep the port open.
            let _ = gps.write_all(line.as_bytes());
            std::thread::sleep(Duration::from_millis(200));
        }
        gps
    });
    let screen = wait_for(
        &session,
        "the GPS among the cars",
        Duration::from_secs(30),
        |s| {
            s.lines()
                .any(|l| l.contains("usb-gps") && l.contains("usb gps") && l.contains("fix ("))
        },
    );
    assert!(!screen.contains("no fix"), "{screen}");
    quit_and_wait(&session);
    done.store(true, std::sync::atomic::Ordering::Relaxed);
    let _ = writer.join();
}

/// At 80×24 the four-way lot's every child shows in the process table, and
/// `p`, `↓`, `enter` open the second one's log (the RSU's lines).
#[test]
fn at_80x24_every_child_shows_and_a_process_log_opens() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("procs{port}");
    let dir = crate::scratch("console-procs");
    let scenario =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sim-four-way.yaml");
    let args = format!("console {} --no-bag", scenario.display());
    if start_station(&session, &uri, &dir, (80, 24), &args).is_none() {
        return;
    }
    let screen = wait_for(
        &session,
        "every child running",
        Duration::from_secs(40),
        |s| {
            let procs = &s[s.find("processes").unwrap_or(0)..];
            ["sim running", "rsu running", "car1 running", "car2 running"]
                .iter()
                .all(|p| procs.contains(p))
                && speed_of(s, "car1").is_some()
        },
    );
    // The paper's car's advice is in words, not its driver's name.
    assert!(
        ["cruise", "slow to arrive on green", "stop at red"]
            .iter()
            .any(|w| screen.contains(w)),
        "{screen}"
    );
    assert!(!dir.join("sessions").exists(), "--no-bag records nothing");
    tmux(&["send-keys", "-t", &session, "p"]);
    tmux(&["send-keys", "-t", &session, "Down"]);
    tmux(&["send-keys", "-t", &session, "Enter"]);
    wait_for(&session, "the RSU's log", Duration::from_secs(10), |s| {
        s.contains("log of rsu") && s.contains("INFO")
    });
    tmux(&["send-keys", "-t", &session, "Escape"]);
    wait_for(&session, "the log closed", Duration::from_secs(10), |s| {
        !s.contains("log of rsu")
    });
    tmux(&["send-keys", "-t", &session, "Escape"]);
    // Esc on the main screen, and over the help, never ends the console.
    for keys in [&["Escape"][..], &["?", "Escape", "Escape"]] {
        for k in keys {
            tmux(&["send-keys", "-t", &session, k]);
        }
        std::thread::sleep(Duration::from_millis(500));
        wait_for(
            &session,
            "still running after Esc",
            Duration::from_secs(10),
            |s| s.contains("car1 running") && !s.contains("┌ help"),
        );
    }
    // The all-stop: space holds both cars (each says so); G releases.
    tmux(&["send-keys", "-t", &session, "Space"]);
    let held = wait_for(&session, "every car held", Duration::from_secs(20), |s| {
        s.contains("ALL-STOP: every car holds") && s.matches("held").count() >= 2
    });
    assert!(!held.contains("NO ACK"), "{held}");
    tmux(&["send-keys", "-t", &session, "G"]);
    wait_for(&session, "released", Duration::from_secs(20), |s| {
        !s.contains("ALL-STOP: every car") && !s.contains("held")
    });
    quit_and_wait(&session);
    let left = left_behind(&uri);
    assert!(left.is_empty(), "left running: {left:?}");
}

/// However the console ends (q, SIGTERM, its terminal closed, kill -9),
/// and even after the simulator (the embedded master's host) has ended,
/// every process it started is gone within 2 s.
#[test]
fn every_process_ends_with_the_console_however_it_ends_after_the_sim_has() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = crate::scratch("console-ends");
    let scenario = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sim-crosswalk.yaml"),
    )
    .unwrap()
    .replace("laps: 2", "laps: 0.2");
    let launch = dir.join("short.yaml");
    std::fs::write(&launch, scenario).unwrap();
    for how in ["q", "TERM", "HUP", "KILL"] {
        let port = system_tests::free_port();
        let uri = format!("http://127.0.0.1:{port}/");
        let session = format!("end{how}{port}");
        let args = format!("console {} --no-bag", launch.display());
        if start_station(&session, &uri, &dir, (160, 40), &args).is_none() {
            return;
        }
        wait_for(
            &session,
            "the simulator's end said",
            Duration::from_secs(60),
            |s| {
                s.lines()
                    .next()
                    .is_some_and(|h| h.contains("sim exited 0: the run is over"))
            },
        );
        assert!(
            !left_behind(&uri).is_empty(),
            "{how}: the rsu and the cars still run after the sim"
        );
        let pid = tmux(&["display-message", "-p", "-t", &session, "#{pane_pid}"])
            .trim()
            .to_owned();
        match how {
            "q" => tmux(&["send-keys", "-t", &session, "q"]),
            // Closing the terminal: the pane's pty goes, the console gets SIGHUP.
            "HUP" => tmux(&["kill-session", "-t", &session]),
            signal => {
                Command::new("kill")
                    .args([format!("-{signal}"), pid.clone()])
                    .status()
                    .unwrap();
                String::new()
            }
        };
        // The console itself ends...
        let start = Instant::now();
        while std::path::Path::new(&format!("/proc/{pid}/stat")).exists()
            && !std::fs::read_to_string(format!("/proc/{pid}/stat"))
                .unwrap_or_default()
                .rsplit_once(')')
                .is_some_and(|(_, r)| r.trim_start().starts_with('Z'))
        {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "{how}: the console did not end"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        // ...and within 2 s nothing it started is left.
        let ended = Instant::now();
        let mut left = left_behind(&uri);
        while !left.is_empty() && ended.elapsed() < Duration::from_secs(2) {
            std::thread::sleep(Duration::from_millis(100));
            left = left_behind(&uri);
        }
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &session])
            .status();
        assert!(
            left.is_empty(),
            "{how}: left running 2 s after the console ended: {left:?}"
        );
    }
}

/// The simulator (the car's wheels and GPS) and car1's node under
/// `faketime` 3 s behind, against the master at `uri`, in `dir`.
fn sim_and_a_car_3_s_behind(
    dir: &std::path::Path,
    uri: &str,
) -> (std::process::Child, std::process::Child) {
    let env = |c: &mut Command| {
        c.current_dir(dir)
            .env("ROS_MASTER_URI", uri)
            .env("ROS_IP", "127.0.0.1")
            .env("ROS_HOME", dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
    };
    // The simulator stands in for the car's wheels and GPS.
    let mut sim = Command::new(env!("CARGO_BIN_EXE_station"));
    sim.args([
        "node",
        "sim",
        "--course",
        "builtin:campus-lot",
        "--cars",
        "car1:northbound",
        "--laps",
        "0",
        "--max-s=inf",
    ]);
    env(&mut sim);
    let sim = sim.spawn().expect("the simulator");
    // A killed faketime leaves its semaphore behind, named by its pid: a
    // new one given that pid again could not start.
    station::rehearse::sweep_stale_faketime(std::path::Path::new("/dev/shm"));
    let mut car = Command::new("faketime");
    car.args(["-f", "-3s"])
        .arg(env!("CARGO_BIN_EXE_station"))
        .args([
            "node",
            "vehicle",
            "--name",
            "car1",
            "--lane",
            "northbound",
            "--course",
            "builtin:campus-lot",
            "--driver",
            "glide",
            "--spat-pubkey",
            "lot-keys/spat.pub",
        ]);
    env(&mut car);
    let car = car.spawn().expect("car1 under faketime");
    (sim, car)
}

/// A car whose clock is 3 s behind (its node under `faketime`) on the real
/// lot: the console shows its offset, the SPaT it refuses, and the cause.
#[test]
fn a_car_whose_clock_is_behind_is_shown_with_its_refusals_and_the_cause() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if Command::new("faketime").arg("--version").output().is_err() {
        assert!(std::env::var("CI").is_err(), "faketime is required in CI");
        eprintln!("skipped: faketime is not installed");
        return;
    }
    let dir = crate::scratch("console-clock");
    // The lot: the RSU (signing, with a pair made on this first start) and
    // car1, whose node runs on "its own computer" (here, by hand).
    let launch = dir.join("lot.yaml");
    std::fs::write(
        &launch,
        "name: lot\ncourse: builtin:campus-lot\nlight: { mode: crosswalk, green_s: 25, red_s: 25 }\nvehicles:\n  - { name: car1, lane: northbound, driver: glide, start: false }\n",
    )
    .unwrap();
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("clock{port}");
    let args = format!("console {} --no-bag", launch.display());
    if start_station(&session, &uri, &dir, (160, 40), &args).is_none() {
        return;
    }
    wait_for(
        &session,
        "the key pair made",
        Duration::from_secs(30),
        |s| s.contains("made the lot's SPaT key pair"),
    );
    let (mut sim, mut car) = sim_and_a_car_3_s_behind(&dir, &uri);
    let screen = wait_for(
        &session,
        "car1's clock and refusals shown",
        Duration::from_secs(60),
        |s| {
            s.contains("car1's clock is 3.0 s behind this laptop's: it refused")
                && s.contains("stamped in its future")
        },
    );
    assert!(
        screen.contains("clock"),
        "the cars table's clock column: {screen}"
    );
    assert!(
        screen
            .lines()
            .any(|l| l.contains("car1") && l.contains("-3.0")),
        "car1's offset in its row: {screen}"
    );
    // faketime runs the node as its child: end the group it leads.
    for p in [&mut car, &mut sim] {
        let _ = Command::new("pkill")
            .args(["-KILL", "-P", &p.id().to_string()])
            .status();
        let _ = p.kill();
        let _ = p.wait();
    }
    // A real car was heard: `q` asks, any other key keeps the console.
    tmux(&["send-keys", "-t", &session, "q"]);
    wait_for(
        &session,
        "the quit question",
        Duration::from_secs(10),
        |s| s.contains("quit the console?") && s.contains("quitting stops rsu"),
    );
    tmux(&["send-keys", "-t", &session, "n"]);
    wait_for(&session, "the console kept", Duration::from_secs(10), |s| {
        s.contains("not quitting") && !s.contains("quit the console?")
    });
    quit_and_wait(&session);
    let start = Instant::now();
    while !left_behind(&uri).is_empty() && start.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(left_behind(&uri), Vec::<String>::new());
}

/// The console on the simulated lot with the secured broadcast: `v`
/// opens the V2X screen, and the SPATEM and MAPEM it shows are secured
/// (IEEE 1609.2: PSID, generation time, signer) and verified against the
/// sim's root; quitting leaves nothing behind.
#[test]
fn the_v2x_screen_shows_the_broadcast_secured_and_verified() {
    let _serial = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let session = format!("station{port}");
    let dir = crate::scratch("console-v2x");
    if start_station(&session, &uri, &dir, (180, 60), "console builtin:sim-v2x").is_none() {
        return;
    }
    wait_for(&session, "car1 moving", Duration::from_secs(60), |s| {
        speed_of(s, "car1").is_some_and(|v| v > 0.3)
    });
    tmux(&["send-keys", "-t", &session, "v"]);
    let screen = wait_for(
        &session,
        "a verified SPATEM and MAPEM on the V2X screen",
        Duration::from_secs(20),
        |s| {
            s.contains("secured: IEEE 1609.2 signed data, PSID 137 (SPATEM)")
                && s.contains("PSID 138 (MAPEM)")
                && s.matches("verdict: verified: signed by").count() >= 2
        },
    );
    assert!(!screen.contains("verdict: refused"), "{screen}");
    tmux(&["send-keys", "-t", &session, "v"]);
    quit_and_wait(&session);
    let left = left_behind(&uri);
    assert!(left.is_empty(), "left running: {left:?}");
}
