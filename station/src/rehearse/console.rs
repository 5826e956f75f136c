//! One console of the day, in tmux on the laptop, with the world its cars
//! drive in (the simulator, in its own namespace, started once the RSU's
//! master answers). Keys are pressed as the page says, each when the lot
//! is ready for it: `b` when the recording car is in the crossing zone,
//! `space` after the go/no-go, `q` when the student's car has crossed.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use anyhow::{anyhow, bail, Context, Result};
use clap::Parser as _;

use super::checks::Check;
use super::day::{tail, Day};
use super::lot::Lot;
use super::page::Key;
use super::screen;
use crate::launch::{DriverChoice, Launch};
use waypoints::{LaneRoute, LocalFrame};

/// What a console is for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Purpose {
    /// Recording `car`'s lane with its GPS.
    Record { car: String },
    /// The day's drives, all-stop and restart.
    Drive,
    /// A student's lesson driving `car`.
    Student { car: String },
}

/// The recording car's lane, where its fixes are matched.
pub(super) struct Recorder {
    pub(super) lane: LaneRoute,
    pub(super) frame: LocalFrame,
    pub(super) journal: PathBuf,
}

/// One open console.
pub struct Session {
    pub(super) tmux: String,
    pub(super) launch: Launch,
    pub(super) world: Option<Child>,
    pub(super) purpose: Purpose,
    pub(super) recorder: Option<Recorder>,
    pub(super) bags_before: std::collections::BTreeSet<PathBuf>,
    pub(super) open: bool,
    pub(super) restarted_rsu: bool,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("tmux", &self.tmux)
            .field("purpose", &self.purpose)
            .finish_non_exhaustive()
    }
}

fn tmux(args: &[&str]) -> Result<String> {
    let out = Command::new("tmux")
        .args(args)
        .output()
        .context("running tmux")?;
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

impl Session {
    /// Start the page's console command `cmd` in tmux, and the world.
    ///
    /// # Errors
    /// The console did not come up, or its launch does not load.
    pub fn open(day: &mut Day, cmd: &str) -> Result<Self> {
        let words = super::day::words(cmd);
        let cli = crate::cli::Cli::try_parse_from(&words).map_err(|e| anyhow!("{e}"))?;
        let Some(crate::cli::Command::Console { scenario, options }) = cli.command else {
            bail!("not a console command");
        };
        // The world needs the lanes, not the drivers: a lesson driver is
        // judged by the console itself, in the student's folder its
        // command names (this process has no such folder).
        let (changes, student) = without_drivers(options.session.start().changes);
        let launch = Launch::load_changed(&day.path(&scenario).display().to_string(), &changes)?;
        let purpose = match student {
            Some(car) => Purpose::Student { car },
            None => purpose(&launch)?,
        };
        let name = format!("rehearsal-{}-{}", std::process::id(), day.n);
        let laptop = day.lot.machine("laptop")?;
        let env = day.env.iter().fold(String::new(), |mut all, (k, v)| {
            let _ = write!(all, "{k}={} ", crate::supervisor::shell_quote(v));
            all
        });
        let log = day.path(format!("logs/{:02}-console.log", day.n));
        let line = format!(
            "ip netns exec {} env {env}sh -c {}",
            laptop.ns,
            crate::supervisor::shell_quote(&format!("{cmd} 2>>{}", log.display()))
        );
        let dir = day.dir.display().to_string();
        tmux(&[
            "new-session",
            "-d",
            "-s",
            &name,
            "-x",
            "200",
            "-y",
            "50",
            "-c",
            &dir,
            &line,
        ])?;
        let mut s = Self {
            tmux: name,
            launch,
            world: None,
            purpose,
            recorder: None,
            bags_before: day.bags(),
            open: true,
            restarted_rsu: false,
        };
        // Its cars table, empty until the cars report (their world is not
        // there yet).
        // A lesson driver is judged again as the console starts: the
        // first time, the project's answers are built then (minutes).
        let up = day.wait("the console's cars table", Duration::from_secs(300), || {
            !s.alive() || s.screen().contains("┌ cars (")
        });
        if up.is_err() || !s.alive() {
            let said = std::fs::read_to_string(&log).unwrap_or_default();
            s.open = false;
            bail!(
                "the console did not come up:\n{}\n{}",
                tail(&said, 30),
                s.screen()
            );
        }
        let laptop = day.lot.machine("laptop")?;
        super::lot::wait_listening(laptop, 11311, Duration::from_secs(60))
            .context("the session's ROS master on the laptop")?;
        s.world = Some(s.start_world(day)?);
        day.say(&format!("the world started: {}", s.cars().join(", ")));
        Ok(s)
    }

    fn cars(&self) -> Vec<String> {
        self.launch
            .file
            .vehicles
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The simulator as the cars and the lot: each car where the page
    /// plans it (a second car on a lane half a lap behind the first), the
    /// GPS car's receiver on a pty.
    fn start_world(&self, day: &Day) -> Result<Child> {
        let mut on_lane: std::collections::BTreeMap<&str, usize> =
            std::collections::BTreeMap::default();
        let mut cars = Vec::new();
        for v in &self.launch.file.vehicles {
            let k = on_lane.entry(v.lane.as_str()).or_default();
            let lane = self
                .launch
                .route
                .lane(&v.lane)
                .ok_or_else(|| anyhow!("{}: no lane {}", v.name, v.lane))?;
            let first = lane.stops().first().map_or(0.0, |s| s.stop_m - 1.0);
            let start = (first - lane.length_m() / 2.0 * (*k as f64)).rem_euclid(lane.length_m());
            cars.push(format!("{}:{}:{start:.1}", v.name, v.lane));
            *k += 1;
        }
        let world = day.lot.machine("world")?;
        let light = &self.launch.file.light;
        let mut c = Lot::command(world, &day.station);
        c.args([
            "node",
            "sim",
            "--course",
            &self.launch.course_arg,
            "--cars",
            &cars.join(","),
        ])
        .args(["--laps", "0", "--max-s", "inf", "--wait-s", "120"])
        .args(["--mode", &light.mode.to_string()])
        .arg(format!("--green-s={}", light.green_s))
        .arg(format!("--red-s={}", light.red_s));
        if let Some((car, link)) = &day.gps {
            if self.cars().contains(car) {
                c.arg("--gps-pty").arg(format!("{car}={}", link.display()));
            }
        }
        let log = std::fs::File::create(day.path(format!("logs/{:02}-world.log", day.n)))?;
        c.env("ROS_MASTER_URI", day.env_of("ROS_MASTER_URI"))
            .env("ROS_IP", &world.ip)
            .env("ROS_HOME", day.path("world"))
            .env("RUST_LOG", "info")
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log)
            .spawn()
            .context("starting the world (the simulator)")
    }

    /// Whether its tmux session is still there.
    #[must_use]
    pub fn alive(&self) -> bool {
        Command::new("tmux")
            .args(["has-session", "-t", &self.tmux])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    }

    /// Whether the page has not quit it yet.
    #[must_use]
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// The screen as it is.
    #[must_use]
    pub fn screen(&self) -> String {
        tmux(&["capture-pane", "-p", "-t", &self.tmux]).unwrap_or_default()
    }

    pub(super) fn table(&self) -> screen::Table {
        screen::cars(&self.screen())
    }

    pub(super) fn send(&self, key: &str) -> Result<()> {
        tmux(&["send-keys", "-t", &self.tmux, key]).map(|_| ())
    }

    /// Wait (up to 10 s) until every car's `hold` cell reads `want`; the
    /// check says whether it did.
    pub fn wait_hold(&self, day: &mut Day, want: &str) {
        let cars = self.cars();
        let asked = std::time::Instant::now();
        let r = day.wait(
            &format!("every car's hold to read {want}"),
            Duration::from_secs(10),
            || {
                let t = self.table();
                // Free and never ordered: the column is not shown at all.
                cars.iter().all(|c| match screen::text(&t, c, "hold") {
                    None => want == "free" && t.contains_key(c),
                    Some(h) => h == want,
                })
            },
        );
        let took = asked.elapsed().as_secs_f64();
        if r.is_err() {
            self.keep_screen(day, &format!("hold-{want}"));
        }
        day.check(Check::new(
            format!("every car's hold reads {want}"),
            r.is_ok(),
            format!("{:?} after {took:.1} s", self.column("hold")),
        ));
    }

    /// The screen as it is, kept in the day's `logs/` (what a failed wait
    /// saw).
    fn keep_screen(&self, day: &Day, what: &str) {
        let _ = std::fs::write(
            day.path(format!("logs/{:02}-screen-{what}.txt", day.n)),
            self.screen(),
        );
    }

    fn column(&self, column: &str) -> Vec<(String, String)> {
        let t = self.table();
        self.cars()
            .into_iter()
            .map(|c| {
                let v = screen::text(&t, &c, column).unwrap_or("?").to_owned();
                (c, v)
            })
            .collect()
    }

    /// Press `key` when the lot is ready for it, and wait for what it does.
    ///
    /// # Errors
    /// The lot never got ready, or the key did nothing.
    pub fn press(&mut self, day: &mut Day, key: &Key) -> Result<()> {
        let name = match key {
            Key::Type(text) => {
                return tmux(&["send-keys", "-t", &self.tmux, "-l", text]).map(|_| ());
            }
            Key::Press(n) => n.as_str(),
        };
        day.say(&format!("key {name}"));
        match name {
            "r" => self.start_recording(day),
            "Enter" => self.confirm_lane(day),
            "b" | "e" | "s" => self.mark(day, name),
            "space" => self.all_stop(day),
            "G" => self.release(day),
            "q" => self.ask_quit(day),
            "y" => self.quit(day),
            other => {
                bail!("the page presses {other:?}, a key the rehearsal does not know when to press")
            }
        }
    }
}

/// The changes less any driver's, and the car a lesson driver drives.
fn without_drivers(
    mut changes: crate::launch::changes::Changes,
) -> (crate::launch::changes::Changes, Option<String>) {
    let student = changes.set.iter().find_map(|kv| {
        let (k, v) = kv.split_once('=')?;
        (k.ends_with(".driver") && v.starts_with("lesson-"))
            .then(|| k.trim_end_matches(".driver").to_owned())
    });
    changes.set.retain(|kv| {
        !kv.split_once('=')
            .is_some_and(|(k, _)| k.ends_with(".driver"))
    });
    (changes, student)
}

/// What the console's launch is for: a course from the built-in lot with
/// a GPS car records; a lesson driver is a student's turn; else the day.
fn purpose(launch: &Launch) -> Result<Purpose> {
    let f = &launch.file;
    if let Some(v) = f
        .vehicles
        .iter()
        .find(|v| matches!(v.driver, DriverChoice::Lesson(_)))
    {
        return Ok(Purpose::Student {
            car: v.name.clone(),
        });
    }
    if f.course.starts_with("builtin:") {
        let gps: Vec<&str> = f
            .vehicles
            .iter()
            .filter(|v| v.gps.is_some())
            .map(|v| v.name.as_str())
            .collect();
        return match gps[..] {
            [car] if f.vehicles.len() == 1 => Ok(Purpose::Record {
                car: car.to_owned(),
            }),
            _ => bail!("a recording console runs the one GPS car alone (--cars CAR)"),
        };
    }
    Ok(Purpose::Drive)
}

impl Session {
    /// The go/no-go, read off the screen, then `space`: every car held
    /// and at rest.
    fn all_stop(&mut self, day: &mut Day) -> Result<()> {
        self.go_no_go(day)?;
        self.send("Space")?;
        self.wait_hold(day, "held");
        let cars = self.cars();
        let r = day.wait("every car at rest", Duration::from_secs(15), || {
            let t = self.table();
            cars.iter()
                .all(|c| screen::number(&t, c, "m/s") == Some(0.0))
        });
        day.check(Check::new(
            "every car at rest on the all-stop",
            r.is_ok(),
            format!("{:?}", self.column("m/s")),
        ));
        Ok(())
    }

    fn go_no_go(&self, day: &mut Day) -> Result<()> {
        let cars = self.cars();
        day.wait(
            "every car driving on a fresh light",
            Duration::from_secs(90),
            || {
                let t = self.table();
                cars.iter().all(|c| {
                    screen::number(&t, c, "m/s").is_some_and(|v| v > 0.3)
                        && screen::number(&t, c, "SPaT").is_some_and(|a| a < 300.0)
                })
            },
        )?;
        let t = self.table();
        for c in &cars {
            let spat = screen::number(&t, c, "SPaT").unwrap_or(f64::NAN);
            day.check(Check::new(
                format!("go/no-go: {c}'s SPaT age"),
                spat < 300.0,
                format!("{spat} ms"),
            ));
            if let Some(clock) = screen::text(&t, c, "clock") {
                let off: f64 = clock.parse().unwrap_or(f64::NAN);
                day.check(Check::new(
                    format!("go/no-go: {c}'s clock"),
                    off.abs() <= 0.1,
                    format!("{clock} s"),
                ));
            }
        }
        if let Some((car, _)) = &day.gps {
            let gps = screen::text(&t, car, "GPS").unwrap_or("-").to_owned();
            let ok = gps.split_once('/').is_some_and(|(h, n)| {
                h.parse::<f64>().is_ok_and(|h| h <= 3.0) && n.parse::<u32>().is_ok_and(|n| n >= 4)
            });
            day.check(Check::new(
                format!("go/no-go: {car}'s GPS (HDOP/satellites)"),
                ok,
                gps,
            ));
        }
        Ok(())
    }

    fn release(&mut self, day: &mut Day) -> Result<()> {
        self.send("G")?;
        self.wait_hold(day, "free");
        let cars = self.cars();
        let r = day.wait("every car moving again", Duration::from_secs(40), || {
            let t = self.table();
            cars.iter()
                .all(|c| screen::number(&t, c, "m/s").is_some_and(|v| v > 0.1))
        });
        day.check(Check::new(
            "every car moving after the release",
            r.is_ok(),
            format!("{:?}", self.column("m/s")),
        ));
        if self.purpose == Purpose::Drive && !self.restarted_rsu {
            self.restart_rsu(day)?;
        }
        Ok(())
    }

    /// The contingency "the RSU down": its process on the Pi killed; the
    /// launch starts it again and every car hears the light again.
    fn restart_rsu(&mut self, day: &mut Day) -> Result<()> {
        self.restarted_rsu = true;
        let pi = day.lot.machine("rsu")?.clone();
        let out = Command::new("ip")
            .args(["netns", "pids", &pi.ns])
            .output()?;
        let rsu: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .split_whitespace()
            .filter(|pid| {
                std::fs::read(format!("/proc/{pid}/cmdline"))
                    .is_ok_and(|c| String::from_utf8_lossy(&c).contains("node\0rsu"))
            })
            .map(str::to_owned)
            .collect();
        if rsu.is_empty() {
            bail!("no rsu process on the Pi to kill");
        }
        day.say(&format!(
            "the RSU down: kill -9 {} on the Pi",
            rsu.join(" ")
        ));
        for pid in &rsu {
            let _ = Command::new("kill").args(["-9", pid]).status();
        }
        let cars = self.cars();
        let killed = std::time::Instant::now();
        let _ = day.wait(
            "the cars to lose the light",
            Duration::from_secs(10),
            || {
                let t = self.table();
                cars.iter()
                    .any(|c| screen::number(&t, c, "SPaT").is_none_or(|a| a > 500.0))
            },
        );
        let back = day.wait(
            "every car to hear the restarted RSU",
            Duration::from_secs(45),
            || {
                let t = self.table();
                cars.iter()
                    .all(|c| screen::number(&t, c, "SPaT").is_some_and(|a| a < 300.0))
            },
        );
        day.check(Check::new(
            "the RSU restarted on the Pi",
            back.is_ok(),
            format!(
                "every car heard it again {:.1} s after the kill",
                killed.elapsed().as_secs_f64()
            ),
        ));
        Ok(())
    }

    fn ask_quit(&mut self, day: &mut Day) -> Result<()> {
        if let Purpose::Student { car } = &self.purpose {
            let car = car.clone();
            // Round once: its distance to the next stop jumps back up.
            let mut least = f64::INFINITY;
            day.wait(
                &format!("{car} across the intersection"),
                Duration::from_secs(120),
                || {
                    let d = screen::number(&self.table(), &car, "stop m").unwrap_or(f64::NAN);
                    least = least.min(d);
                    d > least + 15.0
                },
            )?;
            day.check(Check::new(
                format!("{car} drove on the student's advisor"),
                true,
                "crossed the intersection",
            ));
        }
        self.send("q")?;
        day.wait("the quit question", Duration::from_secs(5), || {
            self.screen().contains("y quits")
        })
    }

    fn quit(&mut self, day: &mut Day) -> Result<()> {
        self.send("y")?;
        day.wait("the console to end", Duration::from_secs(40), || {
            !self.alive()
        })?;
        self.open = false;
        Ok(())
    }

    /// After the console ended: the world stopped, the session's bag
    /// judged.
    pub fn close(mut self, day: &mut Day) {
        if let Some(mut w) = self.world.take() {
            let _ = nix::sys::signal::kill(
                nix::unistd::Pid::from_raw(i32::try_from(w.id()).unwrap_or(0)),
                nix::sys::signal::Signal::SIGINT,
            );
            let _ = day.wait("the world to stop", Duration::from_secs(5), || {
                w.try_wait().is_ok_and(|s| s.is_some())
            });
            let _ = w.kill();
            let _ = w.wait();
        }
        let new: Vec<PathBuf> = day.bags().difference(&self.bags_before).cloned().collect();
        let [bag] = &new[..] else {
            day.check(Check::new(
                "the session's bag",
                false,
                format!("{} new bags: {new:?}", new.len()),
            ));
            return;
        };
        let lanes: std::collections::BTreeMap<String, String> = self
            .launch
            .file
            .vehicles
            .iter()
            .map(|v| (v.name.clone(), v.lane.clone()))
            .collect();
        super::bag_verdict::check_bag(day, bag, self.purpose == Purpose::Drive, &lanes);
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        if self.open {
            let _ = tmux(&["kill-session", "-t", &self.tmux]);
        }
        if let Some(w) = &mut self.world {
            let _ = w.kill();
            let _ = w.wait();
        }
    }
}
