//! The nodes on ROS1: with the embedded master (no ROS installed needed),
//! and against Debian's real ROS (roscore, rostopic, rospy).

use std::process::{Command, Stdio};
use std::time::Duration;

use system_tests::{bin, free_port, ros_tests_enabled, Child};
use vehicle::experiment::{self, LightConfig};
use vehicle::plant::RunSummary;
use vehicle::{DriverKind, SimConfig};

/// The ROS tests run one at a time: each starts several nodes whose timing
/// (a 300 ms loss deadline, a ×10 simulation) should not compete with
/// another test's nodes for two cores.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub(crate) fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Start `cmd` with its output thrown away (killed when dropped).
pub(crate) fn quiet(cmd: &mut Command) -> Child {
    Child::spawn(cmd.stdout(Stdio::null()).stderr(Stdio::null()))
}

pub(crate) fn ros_env(cmd: &mut Command, port: u16) -> &mut Command {
    cmd.env("ROS_MASTER_URI", format!("http://127.0.0.1:{port}/"))
        .env("ROS_IP", "127.0.0.1")
        .env(
            "ROS_HOME",
            std::env::temp_dir().join(format!("ros-home-{port}")),
        )
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
}

/// Which node of the README's ×10 recipe starts when.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Order {
    /// The sim (which may host the master), then the rsu, then the cars.
    SimFirst,
    /// The rsu, a second later the sim and the cars.
    RsuFirst,
    /// The sim and the cars, and two seconds later the rsu.
    RsuLast,
}

/// The README's recipe: rsu + sim + two glide cars at ×10 on the built-in
/// lot, against the master on `port` (hosted by the sim when `embedded`);
/// the sim's summary.
fn run_recipe(port: u16, embedded: bool, order: Order, light: (&str, f64, f64)) -> RunSummary {
    run_cars(
        port,
        (embedded, order),
        light,
        &["car1:northbound", "car2:southbound"],
    )
}

/// The recipe with the cars `NAME:LANE[:START_M]` (the sim's `--cars`).
fn run_cars(
    port: u16,
    (embedded, order): (bool, Order),
    light: (&str, f64, f64),
    cars: &[&str],
) -> RunSummary {
    let (mode, green, red) = light;
    let rsu = || {
        quiet(
            ros_env(&mut Command::new(bin("rsu")), port)
                .args(["--epoch-s", "1", "--sim-time", "--mode", mode])
                .args(["--green-s", &green.to_string(), "--red-s", &red.to_string()]),
        )
    };
    let sim = || {
        let mut cmd = Command::new(bin("sim"));
        ros_env(&mut cmd, port)
            .args([
                "--speed-factor",
                "10",
                "--cars",
                &cars.join(","),
                "--mode",
                mode,
            ])
            .args(["--green-s", &green.to_string(), "--red-s", &red.to_string()])
            .stdout(Stdio::piped())
            .stderr(Stdio::null());
        if embedded {
            cmd.arg("--embedded-master");
        }
        Child::spawn(&mut cmd)
    };
    let cars = || -> Vec<Child> {
        cars.iter()
            .map(|spec| {
                let mut parts = spec.split(':');
                let (name, lane) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
                quiet(ros_env(&mut Command::new(bin("vehicle")), port).args([
                    "--name",
                    name,
                    "--lane",
                    lane,
                    "--driver",
                    "glide",
                    "--sim-time",
                ]))
            })
            .collect()
    };
    let (sim, _rsu, _cars) = match order {
        Order::SimFirst => {
            let s = sim();
            // The sim hosts the master (if asked) before the others look for it.
            std::thread::sleep(Duration::from_millis(800));
            (s, rsu(), cars())
        }
        Order::RsuFirst => {
            let r = rsu();
            std::thread::sleep(Duration::from_secs(1));
            (sim(), r, cars())
        }
        Order::RsuLast => {
            let (s, c) = (sim(), cars());
            std::thread::sleep(Duration::from_secs(2));
            (s, rsu(), c)
        }
    };
    let out = sim
        .wait_timeout(Duration::from_secs(120))
        .expect("the simulation ends within 120 s");
    assert!(out.status.success(), "sim failed ({order:?})");
    serde_json::from_slice(&out.stdout).expect("the sim prints its summary as JSON")
}

fn run_system(mode: &str, green: f64, red: f64) -> RunSummary {
    run_recipe(free_port(), true, Order::SimFirst, (mode, green, red))
}

#[test]
fn roscore_readme_recipe_finishes_its_laps_in_any_start_order() {
    let _serial = serial();
    if !ros_tests_enabled() {
        return;
    }
    for order in [Order::RsuLast, Order::RsuFirst] {
        let (port, _core) = roscore();
        let summary = run_recipe(port, false, order, ("crosswalk", 25.0, 25.0));
        assert_eq!(summary.cars.len(), 2);
        for car in &summary.cars {
            assert!(car.finished, "{order:?}: {car:?}");
            assert_eq!(car.red_light_violations, 0, "{order:?}: {car:?}");
            // Two laps of 75.7 or 102 m at ×10 in lock step with the light:
            // a light on wall time (10× too slow) would hold them at red.
            let f = car.finished_s.expect("finished");
            assert!(f < 200.0, "{order:?}: {car:?}");
        }
    }
}

#[test]
fn embedded_master_crosswalk_two_laps_match_the_in_process_run() {
    let _serial = serial();
    let summary = run_system("crosswalk", 25.0, 25.0);
    let reference = experiment::run(
        &waypoints::builtin::campus_lot(),
        LightConfig {
            green_s: 25.0,
            red_s: 25.0,
        },
        DriverKind::Glide,
        &SimConfig::default(),
    )
    .expect("in-process run");
    assert_eq!(summary.cars.len(), 2);
    for car in &summary.cars {
        let lane = car.lane.as_str();
        assert!(car.finished, "{car:?}");
        assert_eq!(car.red_light_violations, 0, "{car:?}");
        let ours = reference.iter().find(|r| r.lane == lane).unwrap();
        let v = car.avg_velocity_mps;
        let want = ours.figures.avg_velocity_mps;
        assert!(
            (v - want).abs() / want < 0.1,
            "{lane}: {v} m/s on ROS against {want} in process"
        );
    }
}

#[test]
fn on_ros_a_platoon_keeps_to_the_rsus_queue_without_a_stop_or_a_collision() {
    let _serial = serial();
    // Three glide cars a lane on the lot's short loop, a 10 s green in
    // 50: the nodes know one another only from the queue the RSU builds
    // from their odometry, and the cars that miss the first green wait
    // for the next where they stand.
    let cars = [
        "car1:northbound:60",
        "car2:northbound:53",
        "car3:northbound:46",
        "car4:southbound:85",
        "car5:southbound:78",
    ];
    for light in [("crosswalk", 10.0, 40.0), ("four-way", 25.0, 5.0)] {
        let summary = run_cars(free_port(), (true, Order::SimFirst), light, &cars);
        assert_eq!(summary.cars.len(), cars.len());
        for car in &summary.cars {
            assert!(car.finished, "{light:?}: {car:?}");
            assert_eq!(car.red_light_violations, 0, "{light:?}: {car:?}");
            assert_eq!(car.collisions, 0, "{light:?}: {car:?}");
            assert_eq!(car.stops, 0, "{light:?}: {car:?}");
        }
    }
}

#[test]
fn embedded_master_four_way_two_laps_without_a_red_crossing() {
    let _serial = serial();
    for car in run_system("four-way", 25.0, 5.0).cars {
        assert!(car.finished, "{car:?}");
        assert_eq!(car.red_light_violations, 0, "{car:?}");
    }
}

/// Generate rospy classes for our messages, as catkin would.
pub(crate) fn python_msgs(dir: &std::path::Path) -> std::path::PathBuf {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rsu/ros-glue/msg/intersection_msgs");
    let out = dir.join("py");
    let pkg = out.join("intersection_msgs");
    std::fs::create_dir_all(&pkg).expect("generating rospy classes");
    std::fs::write(pkg.join("__init__.py"), "").expect("generating rospy classes");
    // Messages and services alike, each with its genpy tool.
    for (tool, kind) in [("genmsg_py.py", "msg"), ("gensrv_py.py", "srv")] {
        std::fs::create_dir_all(pkg.join(kind)).expect("generating rospy classes");
        for entry in std::fs::read_dir(src.join(kind)).expect("generating rospy classes") {
            let path = entry.expect("generating rospy classes").path();
            let ok = Command::new("/usr/bin/python3")
                .arg(format!("/usr/lib/genpy/{tool}"))
                .args(["-p", "intersection_msgs"])
                .arg(format!("-Iintersection_msgs:{}", src.join("msg").display()))
                .arg("-Istd_msgs:/usr/share/std_msgs/msg")
                .arg("-o")
                .arg(pkg.join(kind))
                .arg(&path)
                .status()
                .expect("generating rospy classes");
            assert!(ok.success(), "{tool} {}", path.display());
        }
    }
    for (tool, dir) in [("genmsg_py.py", "msg"), ("gensrv_py.py", "srv")] {
        let ok = Command::new("/usr/bin/python3")
            .arg(format!("/usr/lib/genpy/{tool}"))
            .args(["--initpy", "-p", "intersection_msgs", "-o"])
            .arg(pkg.join(dir))
            .status()
            .expect("generating rospy classes");
        assert!(ok.success());
    }
    out
}

/// One message of `topic` as `rostopic echo -n 1` prints it (our messages
/// from `py`, [`python_msgs`]), or "" after `timeout_s`.
pub(crate) fn echo_once(port: u16, py: &std::path::Path, topic: &str, timeout_s: u32) -> String {
    let out = ros_env(&mut Command::new("timeout"), port)
        .arg(timeout_s.to_string())
        .args(["rostopic", "echo", "-n", "1", topic])
        .env("PYTHONPATH", py)
        .output()
        .expect("rostopic runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A real-ROS test's world: the ROS tests' turn (one at a time), and a
/// roscore of its own on a free port, up and answering; `None` when ROS is
/// not installed (and not required), and the test skips.
pub(crate) struct RealRos {
    pub port: u16,
    _core: Roscore,
    _serial: std::sync::MutexGuard<'static, ()>,
}

impl RealRos {
    pub(crate) fn start() -> Option<Self> {
        let serial = serial();
        if !ros_tests_enabled() {
            return None;
        }
        let (port, core) = roscore();
        Some(Self {
            port,
            _core: core,
            _serial: serial,
        })
    }

    /// The rospy classes of our messages, generated for this test.
    pub(crate) fn python(&self) -> std::path::PathBuf {
        python_msgs(&scratch(self.port))
    }
}

/// A roscore with its rosmaster and rosout, all ended when it is dropped.
/// roslaunch starts them in sessions of their own, so killing roscore left
/// them running: it is asked to stop (SIGINT, as at a terminal) and stops
/// them itself.
pub(crate) struct Roscore(Child);

impl Drop for Roscore {
    fn drop(&mut self) {
        let Ok(pid) = i32::try_from(self.0 .0.id()) else {
            return;
        };
        let pid = nix::unistd::Pid::from_raw(pid);
        if nix::sys::signal::kill(pid, nix::sys::signal::Signal::SIGINT).is_ok() {
            let ended = |c: &mut std::process::Child| c.try_wait().ok().flatten().is_some();
            let until = std::time::Instant::now() + Duration::from_secs(10);
            while !ended(&mut self.0 .0) && std::time::Instant::now() < until {
                std::thread::sleep(Duration::from_millis(50));
            }
        }
    }
}

/// A real roscore on a free port, up and answering.
pub(crate) fn roscore() -> (u16, Roscore) {
    let port = free_port();
    let core = Roscore(quiet(
        ros_env(&mut Command::new("roscore"), port).args(["-p", &port.to_string()]),
    ));
    for _ in 0..100 {
        if ros_env(&mut Command::new("rostopic"), port)
            .arg("list")
            .output()
            .is_ok_and(|o| o.status.success())
        {
            return (port, core);
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    panic!("roscore did not come up on port {port}");
}

pub(crate) fn scratch(port: u16) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ros-real-{port}"));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn real_ros_tools_decode_the_rsu_topics() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let py = ros.python();
    let rostopic = |args: &[&str]| {
        let out = ros_env(&mut Command::new("timeout"), port)
            .arg("20")
            .arg("rostopic")
            .args(args)
            .env("PYTHONPATH", &py)
            .output()
            .expect("rostopic runs");
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let _rsu = quiet(ros_env(&mut Command::new(bin("rsu")), port).args([
        "--green-s",
        "30",
        "--red-s",
        "30",
    ]));
    let state = rostopic(&["echo", "-n", "1", "/light/northbound/state"]);
    assert!(state.contains("data: True"), "{state}");
    let next = rostopic(&[
        "echo",
        "-n",
        "1",
        "/light/southbound/duration_of_next_state",
    ]);
    assert!(next.contains("data: 30"), "{next}");
    let spat = rostopic(&["echo", "-n", "1", "/spat"]);
    assert!(
        spat.contains("mode: \"crosswalk\"") && spat.contains("name: \"northbound\""),
        "{spat}"
    );
    // A car rospy drives (its odometry from `rostopic pub`) is in the
    // queue of its approach: the RSU follows any `/<car>/odom`.
    let route = waypoints::Route::new(&waypoints::builtin::campus_lot()).expect("the lot");
    let lane = route.lane("northbound").expect("the lane");
    let (p, d) = lane.line.pose_at(lane.stops()[0].stop_m - 12.0);
    let yaw = d.north_m.atan2(d.east_m);
    let odom = format!(
        "{{pose: {{pose: {{position: {{x: {}, y: {}}}, orientation: {{z: {}, w: {}}}}}}}, twist: {{twist: {{linear: {{x: 1.5}}}}}}}}",
        p.east_m,
        p.north_m,
        (yaw / 2.0).sin(),
        (yaw / 2.0).cos()
    );
    let _pub = quiet(
        ros_env(&mut Command::new("rostopic"), port)
            .args(["pub", "-r", "10", "/rospy_car/odom", "nav_msgs/Odometry"])
            .arg(odom),
    );
    let queued = (0..20).find_map(|_| {
        let spat = rostopic(&["echo", "-n", "1", "/spat"]);
        spat.contains("vehicle: \"rospy_car\"").then_some(spat)
    });
    let spat = queued.expect("the RSU queues the car rospy drives");
    assert!(spat.contains("lane: \"northbound\""), "{spat}");
    // A wrongly typed or deleted parameter is refused and put back.
    let rosparam = |args: &[&str]| {
        let out = ros_env(&mut Command::new("rosparam"), port)
            .args(args)
            .output()
            .expect("rosparam runs");
        String::from_utf8_lossy(&out.stdout).trim().to_owned()
    };
    for change in [
        &["set", "/rsu/green_s", "abc"][..],
        &["delete", "/rsu/red_s"][..],
    ] {
        rosparam(change);
        let restored = (0..40).any(|_| {
            std::thread::sleep(Duration::from_millis(100));
            rosparam(&["get", "/rsu/green_s"]) == "30.0"
                && rosparam(&["get", "/rsu/red_s"]) == "30.0"
        });
        assert!(
            restored,
            "after rosparam {change:?} the RSU puts its plan back"
        );
    }
}

#[test]
fn rostopic_reads_the_light_boards_link_from_the_rsu() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let py = ros.python();
    let board = format!("127.0.0.1:{}", free_port());
    let _rsu = quiet(ros_env(&mut Command::new(bin("rsu")), port).args([
        "--green-s",
        "30",
        "--red-s",
        "30",
        "--rosserial-tcp",
        &board,
    ]));
    let _emulator = quiet(Command::new(bin("station")).args([
        "light", "emulate", "--plain", "--for-s", "60", "--tcp", &board,
    ]));
    // The status goes out every second: wait for the board to be served.
    let connected = (0..15).find_map(|_| {
        let text = echo_once(port, &py, "/rsu/light_link", 10);
        text.contains("state: \"connected\"").then_some(text)
    });
    let text = connected.expect("the RSU reports a connected board on /rsu/light_link");
    assert!(
        text.contains("serving: \"northbound,southbound\""),
        "{text}"
    );
    assert!(text.contains("fallback: False"), "{text}");
    assert!(text.contains("light board: 2 heads, link up"), "{text}");
}

/// ROS time stands still at 1 s (a simulator holding its clock while the
/// nodes connect): the rsu sends its SPaT and sleeps in ROS time. A node
/// that subscribes seconds later must still hear the light at once: no node
/// may wait on a message sent before it connected.
#[test]
fn a_late_subscriber_hears_the_light_while_ros_time_stands_still() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let py = ros.python();
    let _clock = quiet(ros_env(&mut Command::new("rostopic"), port).args([
        "pub",
        "-r",
        "10",
        "/clock",
        "rosgraph_msgs/Clock",
        "clock: {secs: 1}",
    ]));
    let log = scratch(port).join("rsu-late.log");
    let _rsu = Child::spawn(
        ros_env(&mut Command::new(bin("rsu")), port)
            .args(["--sim-time", "--epoch-s", "1"])
            .env("RUST_LOG", "info")
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&log).expect("log file")),
    );
    // The rsu has published its light (it logs its first phase change
    // after sending it) and sleeps until ROS time moves, which it does not.
    let read = || std::fs::read_to_string(&log).unwrap_or_default();
    system_tests::wait_until(Duration::from_secs(20), "the rsu's first SPaT", || {
        read().contains("phase change")
    });
    let spat = echo_once(port, &py, "/spat", 15);
    assert!(
        spat.contains("name: \"northbound\""),
        "no SPaT for a late subscriber while ROS time stands still: {spat:?}"
    );
}

/// rospy plays the RSU: red for the next 60 s. A non-adaptive car 20 m
/// before the stop line must stop short of it.
const RED_LIGHT_PY: &str = r#"
import rospy
from intersection_msgs.msg import Spat, SignalGroup
rospy.init_node("rospy_light")
pub = rospy.Publisher("/spat", Spat, queue_size=1)
rate = rospy.Rate(10)
start = rospy.get_time()
while not rospy.is_shutdown():
    s = Spat(intersection="intersection", phase_count=1, mode="crosswalk", cycle_s=120.0)
    s.header.stamp = rospy.Time.now()
    left = 60.0 - (rospy.get_time() - start)
    for name in ["northbound", "southbound"]:
        s.groups.append(SignalGroup(name=name, state=SignalGroup.RED, time_left_s=left,
                                    next_state=SignalGroup.GREEN, next_duration_s=60.0))
    pub.publish(s)
    rate.sleep()
"#;

#[test]
fn a_car_stops_at_a_red_light_published_from_rospy() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = python_msgs(&dir);
    let script = dir.join("red.py");
    std::fs::write(&script, RED_LIGHT_PY).expect("script");
    let _light = quiet(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .arg(&script)
            .env("PYTHONPATH", &py),
    );
    let route = waypoints::Route::new(&waypoints::builtin::campus_lot()).expect("course");
    let stop = route.lane("northbound").expect("lane").stops()[0].stop_m;
    let sim = Child::spawn(
        ros_env(&mut Command::new(bin("sim")), port)
            .args([
                "--cars",
                &format!("car1:northbound:{}", stop - 20.0),
                "--max-s",
                "25",
                "--laps",
                "1",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    let _car = quiet(ros_env(&mut Command::new(bin("vehicle")), port).args([
        "--name",
        "car1",
        "--lane",
        "northbound",
        "--driver",
        "non-adaptive",
    ]));
    let out = sim
        .wait_timeout(Duration::from_secs(90))
        .expect("the sim ends");
    let summary: RunSummary = serde_json::from_slice(&out.stdout).expect("summary");
    let car = &summary.cars[0];
    assert_eq!(car.red_light_violations, 0, "{car:?}");
    let driven = car.distance_m;
    assert!(
        driven > 10.0 && driven < 20.0,
        "stopped short of the line: drove {driven} m of 20"
    );
    assert!(car.speed_mps < 0.05, "{car:?}");
}

/// The first `advisory=lost` the vehicle logs after `after_s` (Unix s):
/// its ROS (wall) time and the SPaT age it saw.
fn first_after(log: &str, after_s: f64, what: &str) -> Option<(f64, f64)> {
    let field = |line: &str, key: &str| -> Option<f64> {
        let rest = &line[line.find(key)? + key.len()..];
        rest.split_whitespace().next()?.parse().ok()
    };
    log.lines()
        .filter(|l| l.contains(what))
        .filter_map(|l| Some((field(l, "ros_time_s=")?, field(l, "spat_age_s=")?)))
        .find(|(t, _)| *t > after_s)
}

/// The RSU (and master) on one host, a car with its simulator on another,
/// joined by a veth pair; cut the link and the car reads the light as
/// predicted within 300 ms (plus one 50 ms control tick), and falls back to
/// stopping at the line once the prediction's bound is reached.
#[test]
fn two_hosts_the_car_notices_a_cut_link_within_the_timeout() {
    let _serial = serial();
    if !system_tests::netns_tests_enabled() {
        return;
    }
    let n = free_port() % 200 + 20;
    let hosts = system_tests::TwoHosts::new(n);
    let master = format!("http://{}:11311/", hosts.a_ip);
    let env = |cmd: &mut Command, ip: &str| {
        cmd.env("ROS_MASTER_URI", &master)
            .env("ROS_IP", ip)
            .env(
                "ROS_HOME",
                std::env::temp_dir().join(format!("ros-home-ns{n}")),
            )
            .stdin(Stdio::null());
    };
    let log = std::env::temp_dir().join(format!("vehicle-ns{n}.log"));
    let mut rsu = system_tests::TwoHosts::command(&hosts.a, &bin("rsu"));
    env(&mut rsu, &hosts.a_ip);
    let _rsu = quiet(rsu.args(["--embedded-master"]));
    std::thread::sleep(Duration::from_millis(800));
    let mut sim = system_tests::TwoHosts::command(&hosts.b, &bin("sim"));
    env(&mut sim, &hosts.b_ip);
    let _sim = quiet(sim.args([
        "--cars",
        "car1:northbound:10",
        "--laps",
        "0",
        "--max-s",
        "60",
    ]));
    let mut car = system_tests::TwoHosts::command(&hosts.b, &bin("vehicle"));
    env(&mut car, &hosts.b_ip);
    let file = std::fs::File::create(&log).expect("log file");
    let _car = Child::spawn(
        car.args(["--name", "car1", "--lane", "northbound"])
            .env("RUST_LOG", "info")
            .stdout(Stdio::null())
            .stderr(file),
    );
    // SPaT flows across the link: the car leaves the "lost" advisory.
    let read = || std::fs::read_to_string(&log).unwrap_or_default();
    system_tests::wait_until(Duration::from_secs(15), "SPaT across the link", || {
        ["advisory=glide", "advisory=cruise", "advisory=stop"]
            .iter()
            .any(|a| read().contains(a))
    });
    std::thread::sleep(Duration::from_secs(1));
    let cut_at = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("clock")
        .as_secs_f64();
    hosts.cut();
    system_tests::wait_until(
        Duration::from_secs(15),
        "the fallback after the cut",
        || first_after(&read(), cut_at, "light=fallback").is_some(),
    );
    let text = read();
    let (lost_at, age) = first_after(&text, cut_at, "light=predicted")
        .unwrap_or_else(|| panic!("no loss reported after the cut:\n{text}"));
    let after = lost_at - cut_at;
    eprintln!("loss noticed {after:.3} s after the cut, at a SPaT age of {age:.3} s");
    assert!(after <= 0.35, "noticed {after:.3} s after the cut");
    assert!(
        (0.3..=0.45).contains(&age),
        "declared lost at a SPaT age of {age:.3} s"
    );
    let (_, age) = first_after(&text, cut_at, "light=fallback")
        .unwrap_or_else(|| panic!("no fallback after the cut:\n{text}"));
    let bound = vehicle::signal::PREDICT_FOR_S;
    assert!(
        (bound..=bound + 0.15).contains(&age),
        "fell back at a SPaT age of {age:.3} s"
    );
}

/// The attacker: forges all-green SPaT (unsigned, and with a made-up
/// signature under the RSU's key id), and replays real SPaT, 1 s old (in
/// the stamp window: a replay) and 10 s old (stale). Prints what car1 says
/// of its SPaT each second.
const ROGUE_PY: &str = r#"
import collections, os, rospy
from intersection_msgs.msg import Spat, SignalGroup, VehicleStatus
rospy.init_node("rogue", anonymous=True)
pub = rospy.Publisher("/spat", Spat, queue_size=10)
heard = collections.deque(maxlen=400)
def real(m):
    if m._connection_header.get("callerid", "") != rospy.get_name():
        heard.append((rospy.get_time(), m))
rospy.Subscriber("/spat", Spat, real)
def status(m):
    print("AUTH %s|%d|%s" % (m.spat_auth, m.spat_refused, m.light_mode), flush=True)
rospy.Subscriber("/car1/status", VehicleStatus, status)
key_id = os.environ["KEY_ID"]
rate = rospy.Rate(20)
k = 0
while not rospy.is_shutdown():
    k += 1
    s = Spat(intersection="intersection", phase_count=10**6 + k, mode="crosswalk", cycle_s=50.0)
    s.header.stamp = rospy.Time.now()
    for name in ["northbound", "southbound"]:
        s.groups.append(SignalGroup(name=name, state=SignalGroup.GREEN, time_left_s=20.0,
                                    next_state=SignalGroup.RED, next_duration_s=30.0))
    if k % 2 == 0:
        s.key_id = key_id
        s.auth_seq = 2**63 + k
        s.signature = os.urandom(64)
    pub.publish(s)
    now = rospy.get_time()
    for age in (1.0, 10.0):
        old = [m for (t, m) in heard if now - t >= age]
        if old and k % 4 == 0:
            pub.publish(old[-1])
    rate.sleep()
"#;

/// A car given the RSU's public key, under a rogue publisher forging and
/// replaying `/spat` on real ROS: no red-light crossing (judged by the
/// simulator's own light), every kind of attack refused and counted in
/// the car's status.
#[test]
fn forged_and_replayed_spat_are_refused_by_a_car_with_the_key() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = python_msgs(&dir);
    let keys = dir.join("keys");
    let key_id = keygen(&keys);
    let sim = Child::spawn(
        ros_env(&mut Command::new(bin("sim")), port)
            .args([
                "--speed-factor",
                "5",
                "--cars",
                "car1:northbound,car2:southbound",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    let _rsu = quiet(
        ros_env(&mut Command::new(bin("rsu")), port)
            .args(["--sim-time", "--epoch-s", "1", "--spat-key"])
            .arg(keys.join("spat.key")),
    );
    let cars: Vec<Child> = [("car1", "northbound"), ("car2", "southbound")]
        .iter()
        .map(|(name, lane)| {
            quiet(
                ros_env(&mut Command::new(bin("vehicle")), port)
                    .args([
                        "--sim-time",
                        "--name",
                        name,
                        "--lane",
                        lane,
                        "--spat-pubkey",
                    ])
                    .arg(keys.join("spat.pub")),
            )
        })
        .collect();
    let script = dir.join("rogue.py");
    std::fs::write(&script, ROGUE_PY).expect("script");
    let rogue = Child::spawn(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .arg(&script)
            .env("PYTHONPATH", &py)
            .env("KEY_ID", &key_id)
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    let out = sim
        .wait_timeout(Duration::from_secs(120))
        .expect("the sim ends");
    let summary: RunSummary = serde_json::from_slice(&out.stdout).expect("summary");
    drop(cars);
    let said = rogue.kill_and_output();
    let said = String::from_utf8_lossy(&said.stdout);
    let last = said
        .lines()
        .filter_map(|l| l.strip_prefix("AUTH "))
        .next_back()
        .unwrap_or_else(|| panic!("car1 said nothing of its SPaT:\n{said}"));
    for car in &summary.cars {
        assert!(car.finished, "{car:?}");
        assert_eq!(car.red_light_violations, 0, "{car:?}\ncar1: {last}");
    }
    for kind in ["unsigned", "forged", "replayed", "stale"] {
        assert!(last.contains(kind), "no {kind} refusal counted: {last}");
    }
    let refused: u64 = last
        .split('|')
        .nth(1)
        .and_then(|n| n.parse().ok())
        .expect("spat_refused");
    assert!(refused > 50, "{last}");
}

/// A key pair made by `rsu keygen` in `keys`; its key id (and the secret
/// was not printed).
pub(crate) fn keygen(keys: &std::path::Path) -> String {
    let _ = std::fs::remove_dir_all(keys);
    let made = Command::new(bin("rsu"))
        .args(["keygen"])
        .arg(keys)
        .output()
        .expect("rsu keygen");
    assert!(made.status.success(), "{made:?}");
    let said = String::from_utf8_lossy(&made.stdout);
    let key_id = said
        .split_whitespace()
        .nth(2)
        .expect("the key id is printed")
        .to_owned();
    let secret = std::fs::read_to_string(keys.join("spat.key")).expect("key");
    assert!(!said.contains(secret.trim()), "keygen printed the secret");
    key_id
}

/// The attacker's other weapon: four bytes. A `/spat` whose signature
/// says it is 4 GB long (rosrust reserves a byte array's room before
/// reading it), and a `/rsu/set_plan` request over raw TCPROS whose mode
/// string says the same. Then what car1 says of its light, two seconds
/// later.
const CRAFTED_PY: &str = r#"
import io, os, socket, struct, time, genpy, rospy, rosgraph
from intersection_msgs.msg import Spat, VehicleStatus
rospy.init_node("crafter", anonymous=True)
real = io.BytesIO()
Spat(intersection="intersection", mode="crosswalk").serialize(real)
# The empty signature is the last field: its count, 0, the last 4 bytes.
evil = real.getvalue()[:-4] + struct.pack("<I", 0xFFFFFFFF) + b"abcd"
class Crafted(genpy.Message):
    _type = Spat._type
    _md5sum = Spat._md5sum
    _full_text = Spat._full_text
    _has_header = False
    __slots__ = []
    _slot_types = []
    def serialize(self, buff):
        buff.write(evil)
pub = rospy.Publisher("/spat", Crafted, queue_size=10)
last = {}
def status(m):
    last["mode"] = m.light_mode
    last["at"] = time.time()
rospy.Subscriber("/car1/status", VehicleStatus, status)
def call_crafted():
    uri = rosgraph.Master(rospy.get_name()).lookupService("/rsu/set_plan")
    host, port = uri[len("rosrpc://"):].rstrip("/").split(":")
    fields = ["callerid=" + rospy.get_name(), "service=/rsu/set_plan",
              "md5sum=" + os.environ["SET_PLAN_MD5"], "persistent=0"]
    head = b"".join(struct.pack("<I", len(f)) + f.encode() for f in fields)
    s = socket.create_connection((host, int(port)), timeout=5)
    s.sendall(struct.pack("<I", len(head)) + head)
    s.recv(4096)
    body = struct.pack("<I", 0xFFFFFFFF) + b"four-way" + struct.pack("<dd", 25.0, 5.0)
    s.sendall(struct.pack("<I", len(body)) + body)
    try:
        s.recv(4096)
    except OSError:
        pass
    s.close()
end = time.time() + 4
while time.time() < end and not rospy.is_shutdown():
    pub.publish(Crafted())
    time.sleep(0.05)
for _ in range(3):
    call_crafted()
print("ATTACKED", flush=True)
time.sleep(2)
age = time.time() - last.get("at", 0)
print("AFTER %s %.2f" % (last.get("mode", "none"), age), flush=True)
"#;

/// Crafted lengths from a rogue publisher and a rogue service caller, with
/// the nodes held to 3.5 GB of address space (as a small computer would
/// hold them, where a 4 GB reservation fails and aborts): the car, the sim
/// and the RSU keep running, the car keeps a fresh light.
#[test]
fn crafted_lengths_do_not_abort_the_nodes() {
    use rosrust::Message as _;
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = python_msgs(&dir);
    let limited = |node: &str| {
        let mut c = Command::new("prlimit");
        c.arg("--as=3500000000").arg("--").arg(bin(node));
        c
    };
    let mut sim = quiet(ros_env(&mut limited("sim"), port).args(["--cars", "car1:northbound"]));
    let mut rsu = quiet(ros_env(&mut limited("rsu"), port).args(["--epoch-s", "1"]));
    let mut car = quiet(ros_env(&mut limited("vehicle"), port).args([
        "--name",
        "car1",
        "--lane",
        "northbound",
    ]));
    std::thread::sleep(Duration::from_secs(3));
    let script = dir.join("crafted.py");
    std::fs::write(&script, CRAFTED_PY).expect("script");
    let crafter = Child::spawn(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .arg(&script)
            .env("PYTHONPATH", &py)
            .env(
                "SET_PLAN_MD5",
                ros_glue::msg::intersection_msgs::SetPlan::md5sum(),
            )
            .stdout(Stdio::piped())
            .stderr(Stdio::piped()),
    );
    let out = crafter
        .wait_timeout(Duration::from_secs(60))
        .expect("the crafter ends");
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains("ATTACKED"),
        "the attack did not run:\n{said}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (name, node) in [("car", &mut car), ("sim", &mut sim), ("rsu", &mut rsu)] {
        assert!(
            matches!(node.0.try_wait(), Ok(None)),
            "the {name} node died: {:?}\n{said}",
            node.0.try_wait()
        );
    }
    let after = said
        .lines()
        .find_map(|l| l.strip_prefix("AFTER "))
        .expect("car1's light after the attack");
    let (mode, age) = after.split_once(' ').expect("mode and age");
    let age: f64 = age.parse().expect("age");
    assert!(
        mode == "fresh" && age < 1.0,
        "car1 after the attack: {after}"
    );
}

/// The RSU (hosting the master) on host `a`, advertising `proxy_ip`, and
/// `station faults proxy` on host `b` mirroring its ports there; the
/// proxy's stdin switches its mode.
fn proxied_rsu(
    hosts: &system_tests::TwoHosts,
    proxy_ip: &str,
    master: &str,
    home: &std::path::Path,
) -> (Child, Child, std::process::ChildStdin) {
    let mut rsu = system_tests::TwoHosts::command(&hosts.a, &bin("rsu"));
    let rsu = quiet(
        rsu.args(["--embedded-master", "--sim-time", "--epoch-s", "1"])
            .env("ROS_MASTER_URI", master)
            .env("ROS_HOSTNAME", proxy_ip)
            .env_remove("ROS_IP")
            .env("ROS_HOME", home)
            .stdin(Stdio::null()),
    );
    let mut proxy = system_tests::TwoHosts::command(&hosts.b, &bin("station"));
    let mut proxy = quiet(
        proxy
            .args(["faults", "proxy", "--mirror-pid", &rsu.0.id().to_string()])
            .args(["--listen-ip", proxy_ip, "--to-ip", &hosts.a_ip])
            .stdin(Stdio::piped()),
    );
    let control = proxy.0.stdin.take().expect("proxy stdin");
    (rsu, proxy, control)
}

/// Give network namespace `ns` a second address `ip` on `link`.
fn add_address(ns: &str, link: &str, ip: &str) {
    let ok = Command::new("ip")
        .args(["-n", ns, "addr", "add", &format!("{ip}/24"), "dev", link])
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "adding the address {ip} in {ns}");
}

/// Whether `log` says `what` after its first `from` bytes.
fn logged_after(log: &str, from: usize, what: &str) -> bool {
    log.get(from..).is_some_and(|rest| rest.contains(what))
}

/// The RSU (and master) on one host, a car and its simulator on another.
/// The RSU advertises a second address of the car's host (`ROS_HOSTNAME`),
/// where `station faults proxy` mirrors its ports, so every connection to
/// it (its XML-RPC, `/spat`, its service) runs through the proxy. At ×2:
/// stalled, the car predicts the light; passed, it reads it fresh; cut, it
/// falls back to stopping at the line; passed again, fresh again. No
/// red-light crossing (judged by the simulator's own light, which starts
/// with the RSU's), and it finishes its lap.
#[test]
fn through_the_tcp_proxy_a_stalled_and_cut_rsu_leaves_the_car_safe() {
    use std::io::Write as _;
    let _serial = serial();
    if !system_tests::netns_tests_enabled() {
        return;
    }
    let n = free_port() % 200 + 20;
    let hosts = system_tests::TwoHosts::new(n);
    let proxy_ip = format!("10.231.{n}.3");
    add_address(&hosts.b, &hosts.b_link, &proxy_ip);
    let master = format!("http://{}:11311/", hosts.a_ip);
    let home = std::env::temp_dir().join(format!("ros-home-px{n}"));
    let (rsu, _proxy, mut control) = proxied_rsu(&hosts, &proxy_ip, &master, &home);
    let mut say = |mode: &str| {
        writeln!(control, "{mode}").expect("proxy control");
        control.flush().expect("proxy control");
    };
    std::thread::sleep(Duration::from_millis(1500));
    let env = |cmd: &mut Command| {
        cmd.env("ROS_MASTER_URI", &master)
            .env("ROS_IP", &hosts.b_ip)
            .env("ROS_HOME", &home)
            .stdin(Stdio::null());
    };
    let mut sim = system_tests::TwoHosts::command(&hosts.b, &bin("sim"));
    env(&mut sim);
    let sim = Child::spawn(
        sim.args(["--cars", "car1:northbound", "--laps", "1", "--max-s", "200"])
            .args(["--speed-factor", "2"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    let log = std::env::temp_dir().join(format!("vehicle-px{n}.log"));
    let mut car = system_tests::TwoHosts::command(&hosts.b, &bin("vehicle"));
    env(&mut car);
    let _car = Child::spawn(
        car.args(["--sim-time", "--name", "car1", "--lane", "northbound"])
            .env("RUST_LOG", "info")
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&log).expect("log file")),
    );
    let read = || std::fs::read_to_string(&log).unwrap_or_default();
    let now = || read().len();
    let until = |from: usize, what: &str, why: &str| {
        let deadline = Duration::from_secs(20);
        system_tests::wait_until(deadline, why, || logged_after(&read(), from, what));
    };
    // The light reaches the car through the proxy. Then each switch holds
    // until the car shows it: predicted while stalled, fresh once passed,
    // fallback while cut, fresh again after.
    until(0, "light=fresh", "SPaT through the proxy");
    let stalled_at = now();
    say("stall");
    until(stalled_at, "light=predicted", "a prediction while stalled");
    let passed_at = now();
    say("pass");
    until(passed_at, "light=fresh", "the light fresh once passed");
    let cut_at = now();
    say("cut");
    until(cut_at, "light=fallback", "the fallback while cut");
    let passed_at = now();
    say("pass");
    until(passed_at, "light=fresh", "the light fresh after the cut");
    let out = sim
        .wait_timeout(Duration::from_secs(150))
        .expect("the sim ends");
    let summary: RunSummary = serde_json::from_slice(&out.stdout).expect("summary");
    let car = &summary.cars[0];
    assert_eq!(car.red_light_violations, 0, "{car:?}");
    assert!(car.finished, "{car:?}");
    drop(rsu);
}

/// A second node named `/rsu` would make the master shut the real one
/// down. A second `rsu` refuses to start, naming the one that runs; a
/// foreign node (rospy) that takes the name anyway makes the real one exit
/// with an error that says so, for the station's process table.
#[test]
fn a_second_node_named_rsu_is_refused_or_reported() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let mut first = Child::spawn(
        ros_env(&mut Command::new(bin("rsu")), port)
            .stdout(Stdio::null())
            .stderr(Stdio::piped()),
    );
    std::thread::sleep(Duration::from_secs(2));
    let second = ros_env(&mut Command::new(bin("rsu")), port)
        .output()
        .expect("a second rsu");
    let said = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success(), "{said}");
    assert!(
        said.contains("another node is already running as /rsu"),
        "{said}"
    );
    assert!(
        first.0.try_wait().expect("wait").is_none(),
        "the first rsu was stopped"
    );
    let taker = quiet(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .args(["-c", "import rospy; rospy.init_node('rsu'); rospy.spin()"]),
    );
    let out = first
        .wait_timeout(Duration::from_secs(20))
        .expect("the real rsu is shut down");
    drop(taker);
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{said}");
    assert!(
        said.contains("the ROS master shut this node down: another node registered as /rsu"),
        "{said}"
    );
}

/// rospy hears `/spat` from `rosbag play` and decodes it.
const SPAT_LISTENER_PY: &str = r#"
import sys, time, rospy
from intersection_msgs.msg import Spat
rospy.init_node("spat_listener")
heard = []
rospy.Subscriber("/spat", Spat, lambda m: heard.append(m))
print("ready")
sys.stdout.flush()
# Wall time: the replayed clock runs ten times faster than a loaded
# machine's connections are made.
deadline = time.time() + 60
while not rospy.is_shutdown() and len(heard) < 30 and time.time() < deadline:
    time.sleep(0.1)
names = sorted({g.name for m in heard for g in m.groups})
print("heard %d %s %s" % (len(heard), ",".join(names), heard[-1].mode if heard else "-"))
sys.stdout.flush()
"#;

/// A session recorded on a real roscore: `rosbag info` lists every topic
/// with its type and count, and `rosbag play` replays `/spat` to rospy.
#[test]
fn a_sessions_bag_is_read_by_rosbag_info_and_replayed_to_rospy() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = python_msgs(&dir);
    let bag = dir.join("session.bag");
    let out = ros_env(&mut Command::new(bin("station")), port)
        .args(["run", "builtin:sim-crosswalk", "--bag"])
        .arg(&bag)
        .output()
        .expect("station run");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let ours = station::bag::read(&std::fs::read(&bag).expect("the bag")).expect("our reader");
    let info = ros_env(&mut Command::new("rosbag"), port)
        .arg("info")
        .arg(&bag)
        .output()
        .expect("rosbag info");
    let info = String::from_utf8_lossy(&info.stdout).into_owned();
    for c in &ours.connections {
        let n = ours.on(&c.topic).count();
        let line = info
            .lines()
            .find(|l| l.split_whitespace().any(|w| w == c.topic))
            .unwrap_or_else(|| panic!("{} not listed:\n{info}", c.topic));
        let unit = if n == 1 { "msg" } else { "msgs" };
        assert!(
            line.contains(&format!(" {n} {unit}")) && line.trim_end().ends_with(&c.msg_type),
            "{}: {n} {} expected in {line:?}",
            c.topic,
            c.msg_type
        );
    }
    for topic in [
        "/spat",
        "/car1/status",
        "/car1/odom",
        "/car1/gps",
        "/light/northbound/state",
    ] {
        assert!(ours.on(topic).count() > 10, "{topic}: {info}");
    }
    let script = dir.join("listen.py");
    std::fs::write(&script, SPAT_LISTENER_PY).expect("script");
    let mut listener = Child::spawn(
        ros_env(&mut Command::new("/usr/bin/python3"), port)
            .arg(&script)
            .env("PYTHONPATH", &py)
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    // The replay starts once the listener has subscribed.
    let mut said = std::io::BufReader::new(listener.0.stdout.take().expect("piped"));
    let mut ready = String::new();
    std::io::BufRead::read_line(&mut said, &mut ready).expect("the listener's first line");
    assert_eq!(ready.trim(), "ready");
    let _play = quiet(
        ros_env(&mut Command::new("rosbag"), port)
            // The session ran on simulated time (the sim set /use_sim_time):
            // the replay gives the clock too.
            .args([
                "play", "--clock", "-d", "3", "-r", "10", "--topics", "/spat", "/clock", "--bags",
            ])
            .arg(&bag)
            .env("PYTHONPATH", &py),
    );
    let mut heard = String::new();
    std::io::Read::read_to_string(&mut said, &mut heard).expect("the listener's verdict");
    let _ = listener.wait_timeout(Duration::from_secs(10));
    // At least 30, of both groups, in crosswalk mode (a replay at ten
    // times may bring a few more before the listener looks again).
    let words: Vec<&str> = heard.split_whitespace().collect();
    assert!(
        matches!(words.as_slice(), ["heard", n, "northbound,southbound", "crosswalk"]
            if n.parse::<u32>().is_ok_and(|n| n >= 30)),
        "{heard}"
    );
}

/// The processes whose environment points at master `port` and whose
/// command line contains `what`.
fn pids_of(port: u16, what: &str) -> Vec<u32> {
    let uri = format!("ROS_MASTER_URI=http://127.0.0.1:{port}/");
    std::fs::read_dir("/proc")
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| e.file_name().to_str()?.parse::<u32>().ok())
        .filter(|pid| {
            let cmd = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
            let env = std::fs::read(format!("/proc/{pid}/environ")).unwrap_or_default();
            String::from_utf8_lossy(&cmd)
                .replace('\0', " ")
                .contains(what)
                && env.split(|&b| b == 0).any(|v| v == uri.as_bytes())
        })
        .collect()
}

/// The session's listener on a real roscore: the master lists the station
/// as a subscriber, and when the RSU is killed and restarted the bag goes
/// on receiving `/spat` from the new one.
#[test]
fn a_sessions_listener_is_a_subscriber_and_reconnects_to_a_restarted_rsu() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let bag = dir.join("restart.bag");
    let run = Child::spawn(
        ros_env(&mut Command::new(bin("station")), port)
            .args(["run", "builtin:real-lot", "--duration-s", "16", "--bag"])
            .arg(&bag)
            // The lot signs: its key pair is made in the session's folder.
            .current_dir(&dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped()),
    );
    let listed = (0..40).any(|_| {
        std::thread::sleep(Duration::from_millis(250));
        let out = ros_env(&mut Command::new("rostopic"), port)
            .args(["info", "/spat"])
            .output()
            .expect("rostopic info");
        String::from_utf8_lossy(&out.stdout).contains("/station")
    });
    assert!(listed, "the station is a subscriber of /spat");
    std::thread::sleep(Duration::from_secs(2));
    let rsu = pids_of(port, "node rsu");
    assert_eq!(rsu.len(), 1, "{rsu:?}");
    let killed_at = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("clock")
        .as_secs_f64();
    Command::new("kill")
        .args(["-9", &rsu[0].to_string()])
        .status()
        .expect("kill");
    let out = run
        .wait_timeout(Duration::from_secs(60))
        .expect("the session ends");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let read = station::bag::read(&std::fs::read(&bag).expect("the bag")).expect("reads");
    let after: Vec<f64> = read
        .on("/spat")
        .map(|m| m.time.as_secs_f64())
        .filter(|&t| t > killed_at + 3.0)
        .collect();
    assert!(
        after.len() > 20,
        "{} /spat messages after the restart",
        after.len()
    );
}
