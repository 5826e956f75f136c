//! The ROS lesson's run: the student's node against an RSU on an embedded
//! master, its countdown checked and its advice heard by the judge.

use super::exec::{indent, nonce};
use super::exec::{read_lines, Killed};
use super::jail::Jail;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long the ROS lesson's node is listened to beyond the light's
/// longer phase (so a change of state is always heard).
pub const NODE_LISTEN_EXTRA: Duration = Duration::from_secs(2);
/// How long the ROS lesson waits for its node's first line.
pub const NODE_FIRST_LINE: Duration = Duration::from_secs(30);
/// Countdown lines the ROS lesson wants to see.
pub(super) const NODE_LINES: usize = 5;

/// One countdown line of the northbound approach as heard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Countdown {
    /// Its arrival, s after the first line.
    pub(super) at_s: f64,
    pub(super) green: bool,
    pub(super) left_s: f64,
}

/// Whether countdown lines follow a crosswalk light of `green_s`/`red_s`
/// (durations drawn for the run): each within its state's duration,
/// counting down within a state, two changes heard, each with the new
/// state's full duration, and the phase between them as long on the clock
/// as it is. What a node that prints without listening cannot fake.
pub(super) fn follows_light(
    lines: &[Countdown],
    green_s: f64,
    red_s: f64,
) -> std::result::Result<(), String> {
    let name = |h: &Countdown| if h.green { "green" } else { "red" };
    let dur = |h: &Countdown| if h.green { green_s } else { red_s };
    for h in lines {
        if !(0.0..=dur(h) + 0.3).contains(&h.left_s) {
            return Err(format!(
                "`{} {} s` is outside the {}'s {} s",
                name(h),
                h.left_s,
                name(h),
                dur(h)
            ));
        }
    }
    let mut changes = Vec::new();
    for w in lines.windows(2) {
        if w[0].green == w[1].green {
            if w[1].left_s > w[0].left_s + 0.15 {
                return Err(format!(
                    "{} s then {} s within one {}: a countdown goes down",
                    w[0].left_s,
                    w[1].left_s,
                    name(&w[0])
                ));
            }
        } else {
            let new = w[1];
            if !(dur(&new) - 0.4..=dur(&new) + 0.2).contains(&new.left_s) {
                return Err(format!(
                    "after the change to {} the first line says {} s; that phase lasts {} s",
                    name(&new),
                    new.left_s,
                    dur(&new)
                ));
            }
            changes.push(new);
        }
    }
    let [a, b, ..] = changes[..] else {
        return Err(format!(
            "{} change(s) of state heard, expected two",
            changes.len()
        ));
    };
    let lasted = b.at_s - a.at_s;
    if (lasted - dur(&a)).abs() > 0.5 {
        return Err(format!(
            "the {} printed lasted {lasted:.1} s, the light's lasts {} s",
            name(&a),
            dur(&a)
        ));
    }
    Ok(())
}

/// What the ROS lesson's run starts: the RSU, the station's judge (its
/// own processes, or both inside the node's sandbox) and the student's
/// node.
pub(super) struct NodeRun {
    /// Held to be killed with the run.
    pub(super) _rsu: Option<Killed>,
    /// The judge's lines: its stdout, or (in a sandbox) the shell's stderr.
    pub(super) judge: Option<Killed>,
    pub(super) node: Killed,
}

/// An RSU on an embedded master at `uri`, the judge and node `exe` against
/// it (in one sandbox when jailed: its own loopback is where they meet);
/// the node is told its car's distance and limit as private parameters.
/// The node's stdout is piped; the judge's lines come on the judge's
/// stdout, or in a sandbox on the shell's stderr (the node's own stderr
/// goes to its stdout there).
pub(super) fn start_with_rsu(
    jail: &Jail,
    dir: &Path,
    exe: &Path,
    uri: &str,
    (green_s, red_s): (f64, f64),
    (distance_m, limit_mps): (f64, f64),
) -> Result<NodeRun> {
    let station = std::env::current_exe().context("finding the station executable")?;
    // In a sandbox nothing but its /tmp is writable.
    let ros_home = if jail.is_sandbox() {
        PathBuf::from("/tmp/ros-home")
    } else {
        dir.join("ros-home")
    };
    // The judge creates it once it hears the RSU: then the node starts.
    let ready = ros_home.join("judge-ready");
    let env = |c: &mut Command| {
        c.env("ROS_MASTER_URI", uri)
            .env(super::judge::READY_FILE, &ready)
            .env("ROS_IP", "127.0.0.1")
            .env("ROS_HOME", &ros_home)
            .env("RUST_LOG", "warn")
            .stdin(Stdio::null());
    };
    let (green, red) = (green_s.to_string(), red_s.to_string());
    let rsu_args = [
        "node",
        "rsu",
        "--embedded-master",
        "--green-s",
        &green,
        "--red-s",
        &red,
    ];
    let params = [
        format!("_distance_m:={distance_m:.1}"),
        format!("_limit_mps:={limit_mps:.1}"),
    ];
    let (rsu, judge, mut node_cmd) = if jail.is_sandbox() {
        // One sandbox for all three: its own loopback, where the RSU's
        // master and the nodes meet (and nothing else is).
        let mut c = jail.command("/bin/sh");
        c.arg("-c")
            .arg(format!(
                "\"$1\" {} >/dev/null 2>&1 & \"$1\" node judge >&2 2>/dev/null & \
                 i=0; while [ ! -e \"$5\" ] && [ $i -lt {} ]; do sleep 0.05; i=$((i+1)); done; \
                 exec \"$2\" \"$3\" \"$4\" 2>&1",
                rsu_args.join(" "),
                READY_POLLS,
            ))
            .arg("sh")
            .arg(&station)
            .arg(exe)
            .args(&params)
            .arg(&ready);
        (None, None, c)
    } else {
        start_here(&station, exe, &rsu_args, &params, (&env, &ready))?
    };
    env(&mut node_cmd);
    let node = Killed(
        std::os::unix::process::CommandExt::process_group(&mut node_cmd, 0)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .with_context(|| format!("starting {}", exe.display()))?,
    );
    Ok(NodeRun {
        _rsu: rsu,
        judge,
        node,
    })
}

/// How many times (50 ms apart) the node's start looks whether the judge
/// is ready: 15 s. Past that the node starts anyway, and a judge that
/// heard nothing fails the run with its reason.
const READY_POLLS: u32 = 300;

/// Outside a sandbox: the RSU (which hosts the master), then the judge,
/// each a process of its own; and the student's node's command.
fn start_here(
    station: &Path,
    exe: &Path,
    rsu_args: &[&str],
    params: &[String],
    (env, ready): (&dyn Fn(&mut Command), &Path),
) -> Result<(Option<Killed>, Option<Killed>, Command)> {
    let _ = std::fs::remove_file(ready);
    let mut rsu_cmd = Command::new(station);
    rsu_cmd.args(rsu_args);
    env(&mut rsu_cmd);
    let rsu = Killed(
        rsu_cmd
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .context("starting the RSU")?,
    );
    let mut judge_cmd = Command::new(station);
    judge_cmd.args(["node", "judge"]);
    env(&mut judge_cmd);
    let judge = Killed(
        judge_cmd
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .context("starting the lesson's judge")?,
    );
    for _ in 0..READY_POLLS {
        if ready.exists() {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let mut c = Command::new(exe);
    c.args(params);
    Ok((Some(rsu), Some(judge), c))
}

/// The lines of `out` as they arrive, read on a thread.
pub(super) fn collect_lines(
    out: Option<impl std::io::Read + Send + 'static>,
) -> std::sync::mpsc::Receiver<String> {
    let (tx, rx) = std::sync::mpsc::channel();
    if let Some(o) = out {
        std::thread::spawn(move || {
            for line in BufReader::new(o).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    return;
                }
            }
        });
    }
    rx
}

/// What `rx` has, and what arrives within `wait` (its writer ended).
pub(super) fn drain(rx: &std::sync::mpsc::Receiver<String>, wait: Duration) -> Vec<String> {
    let end = Instant::now() + wait;
    let mut out = Vec::new();
    while let Some(left) = end.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) => out.push(line),
            Err(_) => break,
        }
    }
    out
}

/// The ROS lesson: an RSU on an embedded master, the student's node
/// against it; its countdown lines must arrive and count down, and what it
/// publishes on `/advised_speed` (heard by the station's judge) must be
/// the lesson's advice for each SPaT. `exe` is the built program, `dir`
/// where its ROS home goes.
pub(super) fn node(jail: &Jail, dir: &Path, exe: &Path, report: &mut String) -> Result<bool> {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .context("finding a free port for the master")?;
    let uri = format!("http://127.0.0.1:{port}/");
    // What the node cannot know unless it listens and reads its
    // parameters: the light's durations, 4.0 s (the minimum green) to
    // 9.0 s in tenths; the car's limit, 4 to 8 m/s, and its distance, one
    // that the limit covers in 30 to 60 % of the red (so part of each red
    // advises less than the limit).
    let draw = u64::from_str_radix(&nonce(), 16).unwrap_or(0);
    let pick = |k: u64, n: u64| f64::from(u32::try_from(k % n).unwrap_or(0)) / 10.0;
    let (green_s, red_s) = (4.0 + pick(draw, 51), 4.0 + pick(draw / 51, 51));
    let limit_mps = 4.0 + pick(draw / 2601, 41);
    let share = 0.3 + pick(draw / 2601 / 41, 4);
    let distance_m = (limit_mps * red_s * share * 10.0).round() / 10.0;
    let mut run = start_with_rsu(
        jail,
        dir,
        exe,
        &uri,
        (green_s, red_s),
        (distance_m, limit_mps),
    )?;
    let judge_out = match run.judge.as_mut() {
        Some(j) => collect_lines(j.0.stdout.take()),
        None => collect_lines(run.node.0.stderr.take()),
    };
    // Long enough for two changes from anywhere in the cycle.
    let listen = Duration::from_secs_f64(green_s + red_s) + NODE_LISTEN_EXTRA;
    let lines = read_lines(&mut run.node.0, NODE_FIRST_LINE, listen);
    let stderr = run.node.0.stderr.take();
    drop(run);
    let heard: Vec<super::judge::JudgeLine> = drain(&judge_out, Duration::from_millis(500))
        .iter()
        .filter_map(|l| super::judge::JudgeLine::parse(l))
        .collect();
    Ok(node_verdict(
        &lines,
        stderr,
        &heard,
        (green_s, red_s),
        (distance_m, limit_mps),
        report,
    ))
}

/// A line `northbound green|red <s> s` the node printed at `at_s`.
fn countdown(at_s: f64, line: &str) -> Option<Countdown> {
    let mut w = line.split_whitespace();
    let (g, state, t, unit) = (w.next()?, w.next()?, w.next()?, w.next()?);
    if g != "northbound" || !matches!(state, "green" | "red") || unit != "s" {
        return None;
    }
    Some(Countdown {
        at_s,
        green: state == "green",
        left_s: t.parse().ok()?,
    })
}

/// The ROS lesson's verdict on what the node printed (`lines`, its
/// `stderr`) and what the judge heard, for the light and the car drawn.
pub(super) fn node_verdict(
    lines: &[(f64, String)],
    stderr: Option<std::process::ChildStderr>,
    heard: &[super::judge::JudgeLine],
    (green_s, red_s): (f64, f64),
    (distance_m, limit_mps): (f64, f64),
    report: &mut String,
) -> bool {
    let good: Vec<Countdown> = lines
        .iter()
        .filter_map(|(at_s, line)| countdown(*at_s, line))
        .collect();
    let _ = writeln!(
        report,
        "your node printed {} lines; the last ones:",
        lines.len()
    );
    for (_, line) in lines.iter().rev().take(3).rev() {
        let _ = writeln!(report, "  {line}");
    }
    let follows = follows_light(&good, green_s, red_s);
    if good.len() >= NODE_LINES && follows.is_ok() {
        let _ = writeln!(
            report,
            "the countdown arrives, counts down and follows the light ({green_s} s green, {red_s} s red this run)"
        );
        return match super::judge::advice_follows(heard, distance_m, limit_mps) {
            Ok(n) => {
                let _ = writeln!(
                    report,
                    "and the station heard {n} messages on {} that follow the rule ({distance_m} m away, limit {limit_mps} m/s this run)",
                    super::judge::TOPIC
                );
                true
            }
            Err(why) => {
                let _ = writeln!(
                    report,
                    "but its advice on {} does not follow the rule: {why}",
                    super::judge::TOPIC
                );
                false
            }
        };
    }
    if let (true, Err(why)) = (good.len() >= NODE_LINES, &follows) {
        let _ = writeln!(
            report,
            "the lines do not follow the light ({green_s} s green, {red_s} s red this run): {why}: print each message's own countdown"
        );
        return false;
    }
    if lines.is_empty() {
        let mut err = String::new();
        if let Some(mut s) = stderr {
            let _ = std::io::Read::read_to_string(&mut s, &mut err);
        }
        let _ = writeln!(
            report,
            "no line within {} s: does it subscribe to /spat and print each countdown?\n{}",
            NODE_FIRST_LINE.as_secs(),
            indent(err.trim_end(), "  ")
        );
    } else {
        let _ = writeln!(
            report,
            "expected at least {NODE_LINES} lines `northbound green|red <s> s` counting down"
        );
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_countdown_must_follow_the_light_it_heard() {
        // 10 lines a second of a light 5 s green, 7 s red, heard from 1.2 s
        // before a change to red.
        let light = |at_s: f64| {
            let t = (at_s + 3.8) % 12.0;
            if t < 5.0 {
                (true, 5.0 - t)
            } else {
                (false, 12.0 - t)
            }
        };
        let heard: Vec<Countdown> = (0..100)
            .map(|k| {
                let at_s = f64::from(k) / 10.0 + 0.05;
                let (green, left_s) = light(at_s);
                Countdown {
                    at_s,
                    green,
                    left_s,
                }
            })
            .collect();
        assert_eq!(follows_light(&heard, 5.0, 7.0), Ok(()));
        assert!(follows_light(&heard, 5.0, 7.5)
            .unwrap_err()
            .contains("that phase lasts 7.5 s"));
        assert!(follows_light(&heard[..60], 5.0, 7.0)
            .unwrap_err()
            .contains("1 change(s)"));
        // Printed without listening: 6 s phases, guessed.
        let guessed: Vec<Countdown> = (0..150)
            .map(|k| Countdown {
                at_s: f64::from(k) / 10.0,
                green: (k / 60) % 2 == 0,
                left_s: 6.0 - f64::from(k % 60) / 10.0,
            })
            .collect();
        assert!(
            follows_light(&guessed, 6.0, 6.8).is_err(),
            "a red guessed 0.8 s short fails"
        );
        assert!(follows_light(&guessed, 5.5, 7.0)
            .unwrap_err()
            .contains("outside the green's 5.5 s"));
        let up = [
            Countdown {
                at_s: 0.0,
                green: false,
                left_s: 3.0,
            },
            Countdown {
                at_s: 0.1,
                green: false,
                left_s: 4.0,
            },
        ];
        assert!(follows_light(&up, 5.0, 7.0)
            .unwrap_err()
            .contains("goes down"));
    }
}
