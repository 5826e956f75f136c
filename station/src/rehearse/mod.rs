//! `station rehearse`: the lot day of the book's page, run on one machine
//! the evening before (and in the gate). Each machine of the day's launch
//! file gets a network namespace on one bridge, the lot's Wi-Fi: the
//! laptop, the RSU's Pi (its light board on a pty, answered by the board
//! emulator), each car's computer (an sshd, its clock offset by
//! libfaketime), and the world the cars drive in (the simulator, with the
//! GPS car's receiver on a pty). Then every command of the page is run on
//! the laptop as written, every console in tmux with the page's keys, and
//! each session's bag is judged: red crossings, collisions, the all-stop.
//! The page's commands are the script, so the page cannot drift from what
//! works.
//!
//! The parts: [`page`] (the page's steps), `lot` (the machines), `steps`
//! (the steps in order), `day` (the commands), `console` (a console and
//! its world), `record` (a lane recorded), [`screen`] (the cars table
//! read off the screen), `checks` and `bag_verdict` (a bag judged).

mod bag_verdict;
mod checks;
mod console;
pub mod day;
mod lot;
pub use lot::sweep_stale_faketime;
pub mod page;
mod record;
pub mod screen;
mod steps;

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};

use crate::cli::RehearseArgs as Args;
use crate::launch::file::LaunchFile;
use checks::Check;
use day::Day;
use lot::Lot;

/// What marks a folder as a rehearsal's (so it may be emptied again).
const MARK: &str = ".station-rehearsal";

/// Each car's clock less the laptop's, in turn (within the go/no-go's
/// 0.1 s, as chrony keeps them); the Pi's is 10 ms ahead.
const CAR_CLOCKS_S: [f64; 4] = [0.03, -0.04, 0.06, -0.02];

/// Run the page's day; the verdict, and whether every check held.
///
/// # Errors
/// The machine cannot hold a lot, or the page or its launch cannot be read.
pub fn run(a: &Args) -> Result<(String, bool)> {
    lot::preflight()?;
    let page_path = a
        .page
        .clone()
        .unwrap_or_else(|| lessons::checkout().join("book/src/lot-day.md"));
    let page = std::fs::read_to_string(&page_path)
        .with_context(|| format!("reading the page {}", page_path.display()))?;
    let steps = script(&page).with_context(|| format!("{}", page_path.display()))?;
    let launch_path = included_launch(&page, &page_path)?;
    let launch_text = std::fs::read_to_string(&launch_path)
        .with_context(|| format!("reading {}", launch_path.display()))?;
    let file: LaunchFile =
        waypoints::yaml::from_str(&launch_text, &launch_path.display().to_string())?;
    let dir = fresh_dir(a.dir.clone())?;
    eprintln!("rehearsal: the day's folder is {}", dir.display());
    let lot = Lot::build(&dir, a.net, &plan(&file)?)?;
    let mut script = steps::Script {
        day: setup(lot, &dir, file, &launch_text, &launch_path)?,
        session: None,
    };
    for s in &steps {
        if let Err(e) = script.step(s) {
            script
                .day
                .check(Check::new("the page's day", false, format!("{e:#}")));
            break;
        }
    }
    script.finish();
    let mut day = script.day;
    day.check(board_followed(&day));
    let commands = steps
        .iter()
        .filter(|s| matches!(s, page::Step::Command(_)))
        .count();
    day.check(Check::new(
        "every command of the page ran",
        day.ran.len() == commands,
        format!("{} of {commands}", day.ran.len()),
    ));
    Ok(report(&day, &page_path))
}

/// The keys the rehearsal knows when to press (`console::Session::press`).
pub const KEYS: [&str; 8] = ["r", "Enter", "b", "e", "s", "space", "G", "q"];

/// The page as a script the rehearsal can run: every command one of the
/// kinds a lot day runs, every key one it knows when to press, keys only
/// while a console is open, and every console quit (`q`, `y`) before the
/// next one opens and before the page ends.
///
/// # Errors
/// The first step that could not be run, named.
pub fn script(page: &str) -> Result<Vec<page::Step>> {
    use page::{Key, Step};
    let steps = page::steps(page).map_err(anyhow::Error::msg)?;
    let mut open = false;
    for s in &steps {
        match s {
            Step::Command(c) => match day::kind(c)? {
                day::Kind::Console if open => {
                    bail!("{c:?}: a console is still open (quit it first: q, y)")
                }
                day::Kind::Console => open = true,
                day::Kind::AllStop { .. } if !open => {
                    bail!("{c:?}: the all-stop from a second terminal needs a console open")
                }
                _ => {}
            },
            Step::Keys(keys) => {
                if !open {
                    bail!("keys {keys:?} with no console open");
                }
                for (k, key) in keys.iter().enumerate() {
                    match key {
                        Key::Press(n) if n == "y" => {
                            if k == 0 || keys[k - 1] != Key::Press("q".into()) {
                                bail!("y only answers q's question");
                            }
                            open = false;
                        }
                        Key::Press(n) if !KEYS.contains(&n.as_str()) => {
                            bail!("the key {n:?}: the rehearsal knows {KEYS:?} and y");
                        }
                        _ => {}
                    }
                }
            }
        }
    }
    if open {
        bail!("the page ends with a console open (q, y)");
    }
    Ok(steps)
}

/// The launch file the page includes (`{{#include lot-day.yaml}}`).
fn included_launch(page: &str, page_path: &Path) -> Result<PathBuf> {
    let name = page
        .lines()
        .find_map(|l| l.trim().strip_prefix("{{#include ")?.strip_suffix("}}"))
        .filter(|n| {
            Path::new(n.trim())
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("yaml"))
        })
        .ok_or_else(|| {
            anyhow!(
                "{}: includes no launch file ({{{{#include NAME.yaml}}}})",
                page_path.display()
            )
        })?;
    Ok(page_path.with_file_name(name.trim()))
}

/// An empty folder for the day (an earlier rehearsal's is emptied).
fn fresh_dir(given: Option<PathBuf>) -> Result<PathBuf> {
    let dir = given.unwrap_or_else(|| {
        std::env::temp_dir().join(format!("station-rehearsal-{}", std::process::id()))
    });
    if dir.exists() {
        let empty = std::fs::read_dir(&dir).is_ok_and(|mut d| d.next().is_none());
        if !empty && !dir.join(MARK).exists() {
            bail!(
                "{}: not empty, and not a rehearsal's folder (it would be emptied)",
                dir.display()
            );
        }
        std::fs::remove_dir_all(&dir).with_context(|| format!("emptying {}", dir.display()))?;
    }
    for d in ["", "logs", "bin", "laptop/ros", "world"] {
        std::fs::create_dir_all(dir.join(d))
            .with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(dir.join(MARK), "").context("marking the day's folder")?;
    std::fs::canonicalize(&dir).context("the day's folder")
}

/// The host part of `user@host`.
fn host_of(destination: &str) -> &str {
    destination.rsplit_once('@').map_or(destination, |(_, h)| h)
}

/// The machines of the launch: the laptop, the world, the RSU's host and
/// every car's computer.
fn plan(file: &LaunchFile) -> Result<Vec<lot::Plan>> {
    let Some(pi) = &file.light.host else {
        bail!("the rehearsal runs the page's day: its launch file starts the RSU on its own machine (light.host)");
    };
    let mut out = vec![
        ("laptop".to_owned(), "laptop.local".to_owned(), 0.0, false),
        ("world".to_owned(), "world.local".to_owned(), 0.0, false),
        ("rsu".to_owned(), host_of(pi).to_owned(), 0.01, true),
    ];
    for (k, v) in file.vehicles.iter().enumerate() {
        if let Some(h) = &v.host {
            out.push((
                v.name.clone(),
                host_of(h).to_owned(),
                CAR_CLOCKS_S[k % 4],
                true,
            ));
        }
    }
    Ok(out)
}

/// The laptop's folder made ready: the build each machine runs, the
/// board emulator on the Pi, the launch file with the lot's own hosts,
/// devices, keys and user.
fn setup(lot: Lot, dir: &Path, file: LaunchFile, text: &str, source: &Path) -> Result<Day> {
    let station = std::env::current_exe().context("this station's own path")?;
    let bin = write_bin(dir, &station)?;
    let (board, board_log, pty) = start_board(&lot, &station, dir)?;
    let gps = file
        .vehicles
        .iter()
        .find(|v| v.gps.is_some())
        .map(|v| (v.name.clone(), dir.join(format!("{}-gps", v.name))));
    let laptop = lot.machine("laptop")?.ip.clone();
    let lot_text = for_the_lot(
        text,
        &file,
        &lot,
        &pty,
        gps.as_ref().map(|g| g.1.as_path()),
        &bin,
        &laptop,
    )
    .with_context(|| format!("{}", source.display()))?;
    let name = source
        .file_name()
        .map_or_else(|| "lot-day.yaml".into(), ToOwned::to_owned);
    std::fs::write(dir.join(name), lot_text).context("the day's launch file")?;
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    // The laptop hosts the master (the launch's station does).
    let master = format!("http://{}:11311/", lot.machine("laptop")?.host);
    let env = vec![
        ("PATH".to_owned(), path),
        ("ROS_MASTER_URI".to_owned(), master),
        ("ROS_IP".to_owned(), laptop),
        (
            "ROS_HOME".to_owned(),
            dir.join("laptop/ros").display().to_string(),
        ),
        // The lot has no internet: the lessons build from what the
        // checkout's build fetched (the page says so).
        ("CARGO_NET_OFFLINE".to_owned(), "true".to_owned()),
    ];
    Ok(Day {
        lot,
        dir: dir.to_path_buf(),
        station,
        env,
        page_file: file,
        gps,
        checks: Vec::new(),
        ran: Vec::new(),
        n: 0,
        started: Instant::now(),
        board,
        board_log,
    })
}

/// The build each machine runs: `station`, and `rsu`, `sim`, `vehicle` as
/// `station node ...` (what `remote_bin_dir` names).
fn write_bin(dir: &Path, station: &Path) -> Result<PathBuf> {
    let bin = dir.join("bin");
    std::os::unix::fs::symlink(station, bin.join("station")).context("the lot's bin folder")?;
    for node in ["rsu", "sim", "vehicle"] {
        let wrapper = bin.join(node);
        std::fs::write(
            &wrapper,
            format!("#!/bin/sh\nexec {} node {node} \"$@\"\n", station.display()),
        )?;
        std::fs::set_permissions(
            &wrapper,
            std::os::unix::fs::PermissionsExt::from_mode(0o755),
        )?;
    }
    Ok(bin)
}

/// The board emulator on the Pi, its log and the pty the RSU opens.
fn start_board(
    lot: &Lot,
    station: &Path,
    dir: &Path,
) -> Result<(std::process::Child, PathBuf, String)> {
    let pi = lot.machine("rsu")?;
    let board_log = dir.join("logs/board.log");
    let board = Lot::command(pi, station)
        .args(["light", "emulate", "--pty", "--plain"])
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&board_log)?)
        .stderr(Stdio::null())
        .spawn()
        .context("starting the board emulator on the Pi")?;
    let started = Instant::now();
    loop {
        let said = std::fs::read_to_string(&board_log).unwrap_or_default();
        if let Some(p) = said.lines().find_map(|l| l.strip_prefix("pty ")) {
            return Ok((board, board_log, p.trim().to_owned()));
        }
        if started.elapsed() > Duration::from_secs(10) {
            bail!("the board emulator said no pty");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The page's launch file with the lot's own: the user that logs in, the
/// board's pty, the GPS car's receiver, the ssh key, the build's folder,
/// the laptop's address. Every value replaced must be in the text.
fn for_the_lot(
    text: &str,
    file: &LaunchFile,
    lot: &Lot,
    board_pty: &str,
    gps: Option<&Path>,
    bin: &Path,
    laptop_ip: &str,
) -> Result<String> {
    let mut out = text.to_owned();
    let mut swap = |old: &str, new: &str, what: &str| -> Result<()> {
        if !out.contains(old) {
            bail!("{what}: {old:?} is not in the file as written");
        }
        out = out.replace(old, new);
        Ok(())
    };
    let hosts = file
        .light
        .host
        .iter()
        .chain(file.vehicles.iter().filter_map(|v| v.host.as_ref()));
    for h in hosts {
        swap(h, &format!("{}@{}", lot.user, host_of(h)), "a host")?;
    }
    if let Some(serial) = file.light.board.as_ref().and_then(|b| b.serial.as_deref()) {
        let dev = serial.split(':').next().unwrap_or(serial);
        swap(dev, board_pty, "light.board.serial")?;
    }
    if let (Some(g), Some(link)) = (file.vehicles.iter().find_map(|v| v.gps.as_deref()), gps) {
        swap(
            &format!("gps: \"{g}\""),
            &format!("gps: \"{}\"", link.display()),
            "a car's gps",
        )?;
    }
    let lines: Vec<String> = out
        .lines()
        .map(|l| {
            let quoted = |v: &[String]| {
                let items: Vec<String> = v.iter().map(|s| format!("{s:?}")).collect();
                format!("[{}]", items.join(", "))
            };
            if l.starts_with("ssh_options:") {
                format!("ssh_options: {}", quoted(&lot.ssh_options()))
            } else if l.starts_with("remote_bin_dir:") {
                format!("remote_bin_dir: {}", bin.display())
            } else if l.starts_with("operators:") {
                format!("operators: [{laptop_ip:?}]")
            } else {
                l.to_owned()
            }
        })
        .collect();
    Ok(lines.join("\n") + "\n")
}

/// The board showed the light: its lamps changed while the day ran.
fn board_followed(day: &Day) -> Check {
    let said = std::fs::read_to_string(&day.board_log).unwrap_or_default();
    let changes = said.lines().filter(|l| !l.starts_with("pty ")).count();
    Check::new(
        "the light board on the Pi showed the light",
        changes >= 4,
        format!("{changes} changes of its lamps"),
    )
}

/// The verdict: a line per check, and whether all held.
fn report(day: &Day, page: &Path) -> (String, bool) {
    use std::fmt::Write as _;
    let mut s = format!(
        "the rehearsal of {} in {}: {} checks\n",
        page.display(),
        day.dir.display(),
        day.checks.len()
    );
    for c in &day.checks {
        let _ = writeln!(
            s,
            "{:<7} {}: {}",
            if c.ok { "ok" } else { "FAILED" },
            c.what,
            c.detail
        );
    }
    let failed = day.checks.iter().filter(|c| !c.ok).count();
    let _ = writeln!(
        s,
        "{} ({} of the page's commands run, {:.0} s)",
        if failed == 0 {
            "the day works".to_owned()
        } else {
            format!("{failed} checks FAILED")
        },
        day.ran.len(),
        day.started.elapsed().as_secs_f64()
    );
    (s, failed == 0)
}

impl Drop for Day {
    fn drop(&mut self) {
        let _ = self.board.kill();
        let _ = self.board.wait();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_books_page_is_a_script_the_rehearsal_runs_whole() {
        let page = include_str!("../../../book/src/lot-day.md");
        let steps = script(page).unwrap();
        let commands = steps
            .iter()
            .filter(|s| matches!(s, page::Step::Command(_)))
            .count();
        assert!(commands >= 10, "{commands} commands");
    }

    #[test]
    fn a_page_that_cannot_be_run_says_where() {
        let console = "```console\n$ station console lot-day.yaml\n```\n\n";
        let err = |p: &str| script(p).unwrap_err().to_string();
        assert!(err(&format!("{console}Keys: <kbd>x</kbd>\n")).contains("the key \"x\""));
        assert!(err(console).contains("ends with a console open"));
        assert!(err("Keys: <kbd>q</kbd>\n").contains("no console open"));
        assert!(err(&format!("{console}{console}")).contains("still open"));
        assert!(
            err("```console\n$ station all-stop set --car car1\n```\n").contains("needs a console")
        );
        assert!(err(&format!("{console}Keys: <kbd>y</kbd>\n")).contains("y only answers"));
    }
}
