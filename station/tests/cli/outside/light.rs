//! `station light emulate` against the real rsu node, over a pty pair and
//! over TCP: the heads follow the controller through whole cycles, fall
//! back to flashing yellow within 1 s of a closed link, and show the right
//! state within 2 s of a reconnect.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use rsu::{LightState, Mode, PlanConfig, SignalPlan};
use system_tests::{free_port, Child};

const GREEN_S: f64 = 4.0;
const RED_S: f64 = 1.0;

/// The built-in lot's heads.
fn groups() -> Vec<String> {
    waypoints::load_course_or_builtin("builtin:campus-lot")
        .expect("built-in lot")
        .1
        .signal_groups()
}

/// One `--plain` line: when it was read, and each head's lamp.
#[derive(Debug, Clone)]
struct Seen {
    at: Instant,
    lamps: Vec<String>,
}

impl Seen {
    fn all(&self, lamp: &str) -> bool {
        self.lamps.iter().all(|l| l == lamp)
    }
    fn steady(&self) -> bool {
        self.lamps.iter().all(|l| l == "green" || l == "red")
    }
}

struct Emulator {
    _child: Child,
    lines: Receiver<Seen>,
    pty: Option<String>,
}

impl Emulator {
    fn start(via: &[&str]) -> Self {
        let mut child = Child::spawn(
            Command::new(env!("CARGO_BIN_EXE_station"))
                .args(["light", "emulate", "--plain", "--for-s", "60"])
                .args(via)
                .stdout(Stdio::piped())
                .stderr(Stdio::inherit()),
        );
        let out = child.0.stdout.take().expect("stdout");
        let (tx, lines) = channel();
        let (pty_tx, pty_rx) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                if let Some(p) = line.strip_prefix("pty ") {
                    let _ = pty_tx.send(p.to_owned());
                    continue;
                }
                let lamps = line
                    .split(' ')
                    .skip(1)
                    .filter_map(|h| h.split_once('=').map(|(_, l)| l.to_owned()))
                    .collect();
                let _ = tx.send(Seen {
                    at: Instant::now(),
                    lamps,
                });
            }
        });
        let pty = via.contains(&"--pty").then(|| {
            pty_rx
                .recv_timeout(Duration::from_secs(10))
                .expect("the emulator prints its pty")
        });
        Self {
            _child: child,
            lines,
            pty,
        }
    }

    /// Lines until `until` holds (returned with it) or `within` passes.
    fn until(&self, within: Duration, until: impl Fn(&Seen) -> bool) -> (Vec<Seen>, Option<Seen>) {
        let end = Instant::now() + within;
        let mut seen = Vec::new();
        while let Some(left) = end.checked_duration_since(Instant::now()) {
            match self.lines.recv_timeout(left) {
                Ok(s) if until(&s) => return (seen, Some(s)),
                Ok(s) => seen.push(s),
                Err(_) => break,
            }
        }
        (seen, None)
    }
}

fn rsu(uri: &str, mode: Mode, link: &[&str]) -> Child {
    Child::spawn(
        Command::new(env!("CARGO_BIN_EXE_station"))
            .args(["node", "rsu", "--embedded-master", "--mode", mode.name()])
            .args([
                "--green-s",
                &GREEN_S.to_string(),
                "--red-s",
                &RED_S.to_string(),
            ])
            .args(link)
            .env("ROS_MASTER_URI", uri)
            .env("ROS_IP", "127.0.0.1")
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::inherit()),
    )
}

/// The plan's phases as the board shows them (green, else red).
fn expected_phases(mode: Mode) -> Vec<(Vec<String>, f64)> {
    let plan = SignalPlan::new(PlanConfig::fixed(groups(), mode, GREEN_S, RED_S)).expect("plan");
    plan.phases()
        .into_iter()
        .map(|p| {
            let lamps = p
                .states
                .iter()
                .map(|s| {
                    if *s == LightState::Green {
                        "green"
                    } else {
                        "red"
                    }
                    .to_owned()
                })
                .collect();
            (lamps, p.duration.expect("timed").as_secs_f64())
        })
        .collect()
}

/// The heads through two whole cycles: each phase in the plan's order,
/// for the plan's duration (within 150 ms), never two conflicting greens.
fn follows_the_controller(emu: &Emulator, mode: Mode) {
    let phases = expected_phases(mode);
    let cycle: f64 = phases.iter().map(|p| p.1).sum();
    let (_, first) = emu.until(Duration::from_secs(15), Seen::steady);
    let first = first.expect("the heads show the light");
    let (rest, _) = emu.until(Duration::from_secs_f64(2.0 * cycle + 1.0), |_| false);
    let changes: Vec<Seen> = std::iter::once(first).chain(rest).collect();
    assert!(
        changes.iter().all(Seen::steady),
        "no flashing on a live link: {changes:?}"
    );
    if mode == Mode::FourWay {
        assert!(changes
            .iter()
            .all(|s| s.lamps.iter().filter(|l| *l == "green").count() <= 1));
    }
    let start = phases
        .iter()
        .position(|p| p.0 == changes[1].lamps)
        .expect("a phase of the plan");
    // Every full phase seen (the first line's phase may be cut short).
    for (k, pair) in changes[1..].windows(2).enumerate() {
        let (lamps, d) = &phases[(start + k) % phases.len()];
        assert_eq!(&pair[0].lamps, lamps, "phase {k} of {changes:?}");
        let took = (pair[1].at - pair[0].at).as_secs_f64();
        assert!(
            (took - d).abs() < 0.15,
            "phase {k} lasted {took:.3} s, plan {d} s"
        );
    }
    assert!(changes.len() > 2 * phases.len(), "two cycles: {changes:?}");
}

fn falls_back_and_recovers(emu: &Emulator, uri: &str, mode: Mode, link: &[&str], rsu_node: Child) {
    let cut = Instant::now();
    drop(rsu_node);
    let (_, yellow) = emu.until(Duration::from_secs(3), |s| s.all("yellow"));
    let yellow = yellow.expect("the heads fall back to yellow");
    assert!(
        yellow.at - cut <= Duration::from_secs(1),
        "yellow after {:?}",
        yellow.at - cut
    );
    // Flashing, not steady.
    let (_, dark) = emu.until(Duration::from_secs(2), |s| s.all("dark"));
    let dark = dark.expect("the yellow flashes");
    let (_, again) = emu.until(Duration::from_secs(2), |s| s.all("yellow"));
    let again = again.expect("and flashes on");
    let half = (again.at - dark.at).as_secs_f64();
    assert!(
        (0.35..0.65).contains(&half),
        "half a flash took {half:.3} s"
    );
    // The RSU back: its first phase, within 2 s.
    let back = Instant::now();
    let _rsu = rsu(uri, mode, link);
    let (_, shown) = emu.until(Duration::from_secs(5), Seen::steady);
    let shown = shown.expect("the heads show the light again");
    assert!(
        shown.at - back <= Duration::from_secs(2),
        "restored after {:?}",
        shown.at - back
    );
    assert_eq!(
        shown.lamps,
        expected_phases(mode)[0].0,
        "the new light's first phase"
    );
}

fn over_a_pty(mode: Mode) {
    let emu = Emulator::start(&["--pty"]);
    let pty = emu.pty.clone().expect("pty");
    let uri = format!("http://127.0.0.1:{}", free_port());
    let link = ["--rosserial-serial", pty.as_str()];
    let node = rsu(&uri, mode, &link);
    follows_the_controller(&emu, mode);
    falls_back_and_recovers(&emu, &uri, mode, &link, node);
}

#[test]
fn crosswalk_heads_follow_the_rsu_over_a_pty_and_fail_safe() {
    over_a_pty(Mode::Crosswalk);
}

#[test]
fn four_way_heads_follow_the_rsu_over_a_pty_and_fail_safe() {
    over_a_pty(Mode::FourWay);
}

#[test]
fn a_board_over_tcp_reconnects_to_a_restarted_rsu() {
    let addr = format!("127.0.0.1:{}", free_port());
    let uri = format!("http://127.0.0.1:{}", free_port());
    let link = ["--rosserial-tcp", addr.as_str()];
    let node = rsu(&uri, Mode::Crosswalk, &link);
    let emu = Emulator::start(&["--tcp", addr.as_str()]);
    follows_the_controller(&emu, Mode::Crosswalk);
    falls_back_and_recovers(&emu, &uri, Mode::Crosswalk, &link, node);
}

#[test]
fn the_emulator_says_how_to_reach_the_rsu() {
    let (ok, _, err) = crate::station(&["light", "emulate", "--plain"]);
    assert!(!ok);
    assert!(err.contains("--tcp") && err.contains("--pty"), "{err}");
    let (ok, _, err) = crate::station(&["light", "emulate", "--serial", "/dev/ttyUSB9:fast"]);
    assert!(!ok && err.contains("\"fast\""), "{err}");
}
