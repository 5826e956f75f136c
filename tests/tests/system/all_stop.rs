//! The operator's all-stop on real ROS: three cars on glide brake to rest
//! within their braking distance and hold, with the RSU killed and with
//! the operator gone; a forged release moves nobody; a signed release
//! (the RSU started again) moves them all; no red crossing, no collision.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use system_tests::{bin, Child};
use vehicle::plant::RunSummary;

use crate::ros::{keygen, quiet, ros_env, scratch, RealRos};

/// Three cars on the lot's two lanes: car3 shares the northbound loop
/// with car1, half a lap (38 m) behind it.
const CARS: [(&str, &str, &str); 3] = [
    ("car1", "northbound", ""),
    ("car2", "southbound", ""),
    ("car3", "northbound", ":28"),
];

/// Prints every car's status as `S car wall_s speed all_stop seq stamp_s`
/// (the stamp on the simulated clock, which the car moves by).
const WATCH_PY: &str = r#"
import time, rospy
from intersection_msgs.msg import VehicleStatus
rospy.init_node("watcher", anonymous=True)
def on(m):
    print("S %s %.3f %.3f %d %d %.3f" % (m.vehicle, time.time(), m.speed_mps, m.all_stop, m.all_stop_seq, m.header.stamp.to_sec()), flush=True)
for c in ("car1", "car2", "car3"):
    rospy.Subscriber("/%s/status" % c, VehicleStatus, on)
rospy.spin()
"#;

/// One status line: (car, wall s, speed, holds, simulated s).
type Sample = (String, f64, f64, bool, f64);

fn samples(out: &str) -> Vec<Sample> {
    out.lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.strip_prefix("S ")?.split(' ').collect();
            Some((
                f.first()?.to_string(),
                f.get(1)?.parse().ok()?,
                f.get(2)?.parse().ok()?,
                *f.get(3)? == "1",
                f.get(5)?.parse().ok()?,
            ))
        })
        .collect()
}

fn all_stop(port: u16, order: &str, key: &std::path::Path) -> Output {
    let mut c = Command::new(bin("station"));
    ros_env(&mut c, port)
        .args(["all-stop", order, "--for-s", "1", "--key"])
        .arg(key);
    for (car, _, _) in CARS {
        c.args(["--car", car]);
    }
    c.output().expect("station all-stop")
}

/// The simulator (piped summary), the RSU and the three cars.
fn fleet(port: u16, keys: &std::path::Path) -> (Child, Child, Vec<Child>) {
    let sim = Child::spawn(
        ros_env(&mut Command::new(bin("sim")), port)
            .args(["--speed-factor", "4", "--laps", "2", "--max-s", "400"])
            .arg("--cars")
            .arg(CARS.map(|(c, l, at)| format!("{c}:{l}{at}")).join(","))
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    let the_rsu = rsu(port, &keys.join("spat.key"));
    let cars = CARS
        .iter()
        .map(|(name, lane, _)| {
            quiet(
                ros_env(&mut Command::new(bin("vehicle")), port)
                    .args(["--sim-time", "--name", name, "--lane", lane])
                    .arg("--spat-pubkey")
                    .arg(keys.join("spat.pub")),
            )
        })
        .collect();
    (sim, the_rsu, cars)
}

fn rsu(port: u16, key: &std::path::Path) -> Child {
    quiet(
        ros_env(&mut Command::new(bin("rsu")), port)
            .args(["--sim-time", "--epoch-s", "1", "--spat-key"])
            .arg(key),
    )
}

/// One car's statuses `mine` (in arrival order), the order set at wall
/// time `t_order` and released after `t_held`: it came to rest within its
/// braking distance, stayed there, and moved again after the release.
fn held_and_released(car: &str, mine: &[&Sample], t_order: f64, t_held: f64) {
    let max_brake = vehicle::params::Limits::default().max_brake_mps2;
    let first_hold = mine
        .iter()
        .position(|x| x.3)
        .unwrap_or_else(|| panic!("{car} never held"));
    let v0 = mine[first_hold.saturating_sub(1)].2;
    // From the first status that holds to rest: the distance it went.
    let mut went = 0.0;
    let mut rest = None;
    for w in mine[first_hold..].windows(2) {
        went += w[0].2 * (w[1].4 - w[0].4).max(0.0);
        if w[1].2 < 1e-3 {
            rest = Some(w[1].1);
            break;
        }
    }
    let rest = rest.unwrap_or_else(|| panic!("{car} never came to rest"));
    // Its braking distance at its hardest from v0, with the drive's
    // response and a control period of slack.
    let braking = v0 * v0 / (2.0 * max_brake) + v0 * 0.5 + 0.2;
    assert!(
        went <= braking,
        "{car}: {went:.2} m from {v0:.2} m/s > {braking:.2} m"
    );
    // At rest from then until the release, through the RSU's restart and
    // the forged release.
    for x in mine
        .iter()
        .filter(|x| x.1 > rest + 0.5 && x.1 < t_held + 2.0)
    {
        assert!(x.2 < 1e-3 && x.3, "{car} moved while held: {x:?}");
    }
    assert!(rest < t_order + 5.0, "{car} took too long to stop");
    assert!(
        mine.iter().any(|x| x.1 > t_held + 2.0 && x.2 > 0.3 && !x.3),
        "{car} never moved after the release (released at {t_held:.1}):\n{:?}",
        mine.iter().rev().take(20).collect::<Vec<_>>()
    );
}

#[test]
fn all_stop_holds_every_car_with_the_rsu_down_until_a_signed_release() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = ros.python();
    let keys = dir.join("all-stop-keys");
    keygen(&keys);
    let (sim, rsu0, _cars) = fleet(port, &keys);
    let mut the_rsu = Some(rsu0);
    let script = dir.join("watch_all_stop.py");
    std::fs::write(&script, WATCH_PY).expect("script");
    // To a file: a pipe read only at the end would fill and stall it.
    let log = dir.join("all-stop-statuses.txt");
    let watcher = Child::spawn(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .arg(&script)
            .env("PYTHONPATH", &py)
            .stdout(std::fs::File::create(&log).expect("the watcher's log"))
            .stderr(Stdio::null()),
    );
    // The cars under way.
    std::thread::sleep(Duration::from_secs(8));
    let set = all_stop(port, "set", &keys.join("spat.key"));
    let said = String::from_utf8_lossy(&set.stdout).into_owned();
    assert!(
        set.status.success(),
        "{said}\n{}",
        String::from_utf8_lossy(&set.stderr)
    );
    let ordered = Instant::now();
    // The RSU goes down, and the operator goes quiet: the cars hold.
    drop(the_rsu.take());
    std::thread::sleep(Duration::from_secs(6));
    // A release signed by another key moves nobody.
    let rogue = dir.join("rogue-keys");
    keygen(&rogue);
    let forged = all_stop(port, "release", &rogue.join("spat.key"));
    assert!(!forged.status.success(), "a forged release was taken");
    std::thread::sleep(Duration::from_secs(2));
    let held_until = Instant::now();
    // The RSU again, then the operator's release.
    the_rsu = Some(rsu(port, &keys.join("spat.key")));
    std::thread::sleep(Duration::from_secs(2));
    let release = all_stop(port, "release", &keys.join("spat.key"));
    assert!(release.status.success(), "{release:?}");
    let out = sim
        .wait_timeout(Duration::from_secs(300))
        .expect("the sim ends");
    drop(the_rsu);
    drop(watcher);
    let watched = std::fs::read_to_string(&log).expect("the watcher's log");
    let s = samples(&watched);
    let summary: RunSummary = serde_json::from_slice(&out.stdout).expect("summary");
    let since = |t: Instant| -> f64 { t.elapsed().as_secs_f64() };
    let now_wall = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("clock")
        .as_secs_f64();
    let (t_order, t_held) = (now_wall - since(ordered), now_wall - since(held_until));
    for (car, _, _) in CARS {
        let mine: Vec<_> = s.iter().filter(|x| x.0 == car).collect();
        held_and_released(car, &mine, t_order, t_held);
    }
    for car in &summary.cars {
        assert_eq!(car.red_light_violations, 0, "{car:?}");
        assert_eq!(car.collisions, 0, "{car:?}");
    }
}
