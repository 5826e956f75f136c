//! Restarts on the real node path and a control plane only the operator
//! drives: the rsu's process ended at random phases of both modes (the
//! simulator's own light judging every crossing), a restarted rsu that
//! says nothing before it knows the time and goes on with the operator's
//! edit, and `rosnode kill` and `set_plan` from another host refused.

use std::process::{Command, Stdio};
use std::time::Duration;

use system_tests::{bin, free_port, ros_tests_enabled, Child};

use crate::ros::{echo_once, python_msgs, quiet, ros_env, scratch, serial, RealRos};

/// `station faults restarts` against the master at `port`; its table.
fn restart_sweep(port: u16, restarts: u32, cars: bool) -> String {
    let mut cmd = Command::new(bin("station"));
    ros_env(&mut cmd, port).args([
        "faults",
        "restarts",
        "--restarts",
        &restarts.to_string(),
        "builtin:sim-four-way",
        "builtin:sim-crosswalk",
    ]);
    if cars {
        cmd.arg("--cars");
    }
    let out = Child::spawn(cmd.stdout(Stdio::piped()).stderr(Stdio::piped()))
        .wait_timeout(Duration::from_secs(900))
        .expect("the sweep ends");
    let table = String::from_utf8_lossy(&out.stdout).into_owned();
    eprintln!("{table}");
    assert!(
        out.status.success(),
        "the sweep failed: {table}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    table
}

/// Each row's restarts (the rsu's + the cars') and red crossings.
fn rows(table: &str) -> Vec<(String, u32, u32)> {
    table
        .lines()
        .filter(|l| l.starts_with("node restarts ("))
        .map(|l| {
            let (name, rest) = l.split_at(29);
            let cols: Vec<&str> = rest.split_whitespace().collect();
            let total = cols[0]
                .split('+')
                .map(|n| n.parse::<u32>().expect("a count"))
                .sum();
            (
                name.trim().to_owned(),
                total,
                cols[1].parse().expect("a count"),
            )
        })
        .collect()
}

fn check(table: &str, restarts: u32) {
    let rows = rows(table);
    assert_eq!(rows.len(), 2, "a row per mode:\n{table}");
    for (name, total, crossings) in rows {
        assert_eq!(total, restarts, "{name}: every restart made:\n{table}");
        assert_eq!(crossings, 0, "{name}: red crossings:\n{table}");
    }
}

/// 50 restarts per mode at random phases (the rsu, and every fifth a
/// car's node), on the embedded master: 0 red crossings by the simulator.
#[test]
fn real_path_restarts_at_random_phases_cross_no_red_on_the_embedded_master() {
    let _serial = serial();
    let table = restart_sweep(free_port(), 50, true);
    check(&table, 50);
}

/// The same on Debian's roscore (fewer: the embedded run has the 50).
#[test]
fn real_path_restarts_cross_no_red_on_roscore() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let table = restart_sweep(port, 12, false);
    check(&table, 12);
}

/// Under `/clock` no time is known until its first tick: the rsu sends
/// nothing until then (it once sent the light at its t = 0, stamped at the
/// epoch, which a car took for the light now), and its first SPaT is
/// stamped at the clock.
#[test]
fn an_rsu_publishes_nothing_before_it_knows_the_time() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let py = ros.python();
    let _rsu =
        quiet(ros_env(&mut Command::new(bin("rsu")), port).args(["--sim-time", "--epoch-s", "1"]));
    let echo = || echo_once(port, &py, "/spat/header/stamp", 4);
    // The rsu is up (its service is there) long before this ends.
    std::thread::sleep(Duration::from_secs(2));
    let before = echo();
    assert!(
        !before.contains("secs"),
        "a SPaT before ROS time was known: {before}"
    );
    let _clock = quiet(ros_env(&mut Command::new("rostopic"), port).args([
        "pub",
        "-r",
        "20",
        "/clock",
        "rosgraph_msgs/Clock",
        "clock: {secs: 100}",
    ]));
    let after = (0..5)
        .map(|_| echo())
        .find(|t| t.contains("secs"))
        .expect("a SPaT once the clock ticks");
    assert!(after.contains("secs: 100"), "stamped at the clock: {after}");
}

fn rosparam_get(port: u16, name: &str) -> String {
    let out = ros_env(&mut Command::new("rosparam"), port)
        .args(["get", name])
        .output()
        .expect("rosparam runs");
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}

/// The operator sets green to 12 s, then the rsu is killed with -9 and
/// started again as the supervisor would (the same arguments): the edit is
/// in force, the parameters show it, the status says it resumed.
#[test]
fn an_edit_survives_a_kill_9_of_the_rsu() {
    let Some(ros) = RealRos::start() else {
        return;
    };
    let port = ros.port;
    let dir = scratch(port);
    let py = python_msgs(&dir);
    let state = dir.join("rsu-state.yaml");
    let _ = std::fs::remove_file(&state);
    let rsu = || {
        quiet(
            ros_env(&mut Command::new(bin("rsu")), port)
                .args(["--green-s", "25", "--red-s", "25", "--state"])
                .arg(&state),
        )
    };
    let mut first = rsu();
    let until = |what: &dyn Fn() -> bool| {
        (0..100).any(|_| {
            let ok = what();
            if !ok {
                std::thread::sleep(Duration::from_millis(100));
            }
            ok
        })
    };
    assert!(
        until(&|| rosparam_get(port, "/rsu/green_s") == "25.0"),
        "the rsu shows its plan"
    );
    let ok = ros_env(&mut Command::new("rosparam"), port)
        .args(["set", "/rsu/green_s", "12"])
        .status()
        .expect("rosparam runs");
    assert!(ok.success());
    assert!(
        until(&|| std::fs::read_to_string(&state).is_ok_and(|t| t.contains("green_s: 12.0"))),
        "the accepted edit is kept in the state file"
    );
    let _ = first.0.kill();
    let _ = first.0.wait();
    let _second = rsu();
    let status = (0..10)
        .map(|_| echo_once(port, &py, "/rsu/status", 4))
        .find(|t| t.contains("resumed: True"))
        .expect("the restarted rsu says it resumed");
    assert!(
        status.contains("green_s: 12.0") || status.contains("pending_green_s: 12.0"),
        "the edit is in force or waits for its boundary: {status}"
    );
    assert_eq!(
        rosparam_get(port, "/rsu/green_s"),
        "12.0",
        "the parameters show the edited plan, not the arguments'"
    );
}

const SET_PLAN_PY: &str = r#"
import rospy
from intersection_msgs.srv import SetPlan
rospy.wait_for_service("/rsu/set_plan", timeout=10)
try:
    r = rospy.ServiceProxy("/rsu/set_plan", SetPlan)(mode="crosswalk", green_s=12.0, red_s=25.0)
    print("ANSWER ok=%s %s" % (r.ok, r.message), flush=True)
except rospy.ServiceException as e:
    print("REFUSED %s" % e, flush=True)
"#;

/// The rsu's status counts the refused `set_plan` (rospy's
/// `wait_for_service` probes the service first: that connection is refused
/// and counted too) and names the host a shutdown was refused from.
fn refusals_counted(status: &str, from: &str) {
    assert!(
        status.contains("refused_set_plan: ") && !status.contains("refused_set_plan: 0"),
        "{status}"
    );
    assert!(
        status.contains(&format!("refused shutdown from {from}")),
        "{status}"
    );
}

/// Two hosts: the rsu on the station's (A), a student's machine (B) on the
/// same network. From B, `rosnode kill /rsu` and a rospy `set_plan` are
/// refused and counted; from A both work.
#[test]
fn only_the_operators_host_may_stop_the_rsu_or_edit_its_plan() {
    let _serial = serial();
    if !system_tests::netns_tests_enabled() || !ros_tests_enabled() {
        return;
    }
    let n = free_port() % 200 + 20;
    let hosts = system_tests::TwoHosts::new(n);
    let master = format!("http://{}:11311/", hosts.a_ip);
    let dir = scratch(n + 40000);
    let py = python_msgs(&dir);
    let script = dir.join("set_plan.py");
    std::fs::write(&script, SET_PLAN_PY).expect("script");
    let on = |ns: &str, ip: &str, program: &std::path::Path| {
        let mut c = system_tests::TwoHosts::command(ns, program);
        c.env("ROS_MASTER_URI", &master)
            .env("ROS_IP", ip)
            .env("PYTHONPATH", &py)
            .env(
                "ROS_HOME",
                std::env::temp_dir().join(format!("ros-home-ns{n}")),
            )
            .stdin(Stdio::null());
        c
    };
    let mut rsu_cmd = on(&hosts.a, &hosts.a_ip, &bin("rsu"));
    let mut rsu = Child::spawn(
        rsu_cmd
            .arg("--embedded-master")
            .stdout(Stdio::null())
            .stderr(Stdio::piped()),
    );
    let run = |ns: &str, ip: &str, program: &str, args: &[&str]| {
        let out = on(ns, ip, std::path::Path::new("/usr/bin/timeout"))
            .arg("20")
            .arg(program)
            .args(args)
            .output()
            .expect("runs");
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    };
    let script = script.display().to_string();
    let (a, b) = ((&hosts.a, &hosts.a_ip), (&hosts.b, &hosts.b_ip));
    // Up: a set_plan from the station's host is answered.
    let mut from_a = String::new();
    system_tests::wait_until(
        Duration::from_secs(60),
        "set_plan from the station's host",
        || {
            from_a = run(a.0, a.1, "/usr/bin/python3", &[&script]);
            from_a.contains("ANSWER")
        },
    );
    assert!(from_a.contains("ANSWER ok=True"), "{from_a}");
    let from_b = run(b.0, b.1, "/usr/bin/python3", &[&script]);
    assert!(
        from_b.contains("REFUSED") && from_b.contains("not an operator host"),
        "set_plan from another host: {from_b}"
    );
    let kill_b = run(b.0, b.1, "rosnode", &["kill", "/rsu"]);
    // The refusal is counted (so the call was answered), and the rsu runs.
    let status = run(a.0, a.1, "rostopic", &["echo", "-n", "1", "/rsu/status"]);
    assert!(status.contains("refused_shutdown: 1"), "{status}");
    assert!(
        rsu.0.try_wait().expect("rsu").is_none(),
        "rosnode kill from another host stopped the rsu: {kill_b}"
    );
    refusals_counted(&status, &hosts.b_ip);
    let kill_a = run(a.0, a.1, "rosnode", &["kill", "/rsu"]);
    let why = format!("the rsu to end on rosnode kill from the station's host: {kill_a}");
    system_tests::wait_until(Duration::from_secs(5), &why, || {
        rsu.0.try_wait().ok().flatten().is_some()
    });
    let out = rsu.kill_and_output();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        log.contains("refused shutdown from") && log.contains("refused /rsu/set_plan from"),
        "each refusal logged with its reason: {log}"
    );
}
