//! `station run SCENARIO`: the shipped simulated scenarios headless, and
//! nothing left running afterwards.

use std::process::Command;

use crate::left_behind;

fn run_scenario(file: &str, bag: Option<&std::path::Path>) -> String {
    let port = system_tests::free_port();
    let uri = format!("http://127.0.0.1:{port}/");
    let scenario = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(file);
    // The node binaries are built beside station by `cargo test --workspace`.
    let _ = system_tests::bin("sim");
    let out = Command::new(env!("CARGO_BIN_EXE_station"))
        .arg("run")
        .arg(&scenario)
        .args(bag.map_or_else(
            || vec!["--no-bag".to_owned()],
            |b| vec!["--bag".to_owned(), b.display().to_string()],
        ))
        .env("ROS_MASTER_URI", &uri)
        .env("ROS_IP", "127.0.0.1")
        .env(
            "ROS_HOME",
            std::env::temp_dir().join(format!("ros-home-run-{port}")),
        )
        .output()
        .expect("station runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let left = left_behind(&uri);
    assert!(left.is_empty(), "left running: {left:?}");
    stdout
}

fn car_rows(stdout: &str) -> Vec<Vec<String>> {
    stdout
        .lines()
        .filter(|l| l.starts_with("car1 ") || l.starts_with("car2 "))
        .map(|l| l.split_whitespace().map(str::to_owned).collect::<Vec<_>>())
        // The summary's rows, not the process table's.
        .filter(|cols| cols.len() == 9)
        .collect()
}

#[test]
fn the_simulated_crosswalk_runs_to_the_end_and_leaves_nothing_running() {
    let dir = crate::scratch("run-bag");
    let bag = dir.join("session.bag");
    let stdout = run_scenario("sim-crosswalk.yaml", Some(&bag));
    let rows = car_rows(&stdout);
    assert_eq!(rows.len(), 2, "{stdout}");
    for r in &rows {
        // car, lane, finished, time, stops, violations, v, |a| run, |a| window
        assert_eq!((r[2].as_str(), r[5].as_str()), ("true", "0"), "{stdout}");
    }
    assert!(stdout.contains("sim        exited 0"), "{stdout}");
    assert!(stdout.contains("session kept in"), "{stdout}");
    // The bag tells the same story as the simulator's own summary.
    let out = Command::new(env!("CARGO_BIN_EXE_station"))
        .arg("analyze")
        .arg(&bag)
        .arg("--plots")
        .arg(dir.join("plots"))
        .output()
        .expect("station analyze runs");
    let analyzed = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{analyzed}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for r in &rows {
        let a = analyzed
            .lines()
            .find(|l| l.starts_with(&format!("{} ", r[0])))
            .map_or_else(
                || panic!("{} not in\n{analyzed}", r[0]),
                |l| l.split_whitespace().collect::<Vec<_>>(),
            );
        // car, lane, samples, start, window, run, v, stops, red
        let (sim_run, bag_run): (f64, f64) = (r[7].parse().unwrap(), a[5].parse().unwrap());
        assert!(
            (bag_run - sim_run).abs() <= 0.02 * sim_run.max(0.05),
            "{}: ∫|a|dt {bag_run} from the bag, {sim_run} by the simulator\n{stdout}\n{analyzed}",
            r[0]
        );
        assert_eq!(
            (a[7], a[8]),
            (r[4].as_str(), r[5].as_str()),
            "stops, red: {analyzed}"
        );
    }
    for ext in ["png", "svg"] {
        assert!(
            dir.join(format!("plots/session.{ext}")).is_file(),
            "{analyzed}"
        );
    }
    // And the Rust rosbag crate reads it.
    let b = rosbag::RosBag::new(&bag).expect("the rosbag crate opens it");
    assert!(b.get_chunk_count() > 0 && b.get_conn_count() >= 7);
}

#[test]
fn the_simulated_four_way_runs_to_the_end() {
    let stdout = run_scenario("sim-four-way.yaml", None);
    let rows = car_rows(&stdout);
    assert_eq!(rows.len(), 2, "{stdout}");
    for r in rows {
        assert_eq!((r[2].as_str(), r[5].as_str()), ("true", "0"), "{stdout}");
    }
}

/// However the station ends, the nodes it started end within 2 s: here
/// SIGKILL, which the station cannot answer (and SIGHUP, a terminal
/// closed, and SIGTERM). An orphaned RSU would keep driving the light.
#[test]
fn the_nodes_end_with_the_station_however_it_ends() {
    let _ = system_tests::bin("sim");
    for signal in ["KILL", "HUP", "TERM"] {
        let port = system_tests::free_port();
        let uri = format!("http://127.0.0.1:{port}/");
        let mut station = Command::new(env!("CARGO_BIN_EXE_station"))
            .args(["run", "builtin:sim-crosswalk", "--no-bag"])
            .env("ROS_MASTER_URI", &uri)
            .env("ROS_IP", "127.0.0.1")
            .env(
                "ROS_HOME",
                std::env::temp_dir().join(format!("ros-home-orphans-{port}")),
            )
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("station runs");
        // The rsu, the simulator and both cars up.
        let up = std::time::Instant::now();
        while left_behind(&uri).len() < 5 && up.elapsed() < std::time::Duration::from_secs(30) {
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        let running = left_behind(&uri);
        assert!(running.len() >= 5, "the session did not start: {running:?}");
        let pid = station.id().to_string();
        assert!(Command::new("kill")
            .args([&format!("-{signal}"), &pid])
            .status()
            .unwrap()
            .success());
        let _ = station.wait();
        let gone = std::time::Instant::now();
        while !left_behind(&uri).is_empty() && gone.elapsed() < std::time::Duration::from_secs(5) {
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        let took = gone.elapsed();
        let left = left_behind(&uri);
        assert!(
            left.is_empty(),
            "SIG{signal}: left running 5 s after the station ended: {left:?}"
        );
        assert!(
            took < std::time::Duration::from_secs(2),
            "SIG{signal}: the nodes took {took:?} to end (within 2 s is the rule)"
        );
    }
}
