//! `station console SCENARIO`: launch and supervise the scenario's
//! processes and show them live in the terminal.

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};

use crate::console::{self, Action, App, Process};
use crate::launch::{Launch, Programs};
use crate::session_bag::{BagTo, SessionBag};
use crate::supervisor::{EventKind, Supervisor};

/// How long the console waits for the session's master to answer before
/// it shows "no ROS link" (the embedded master is up in well under 1 s).
pub const MASTER_WAIT: Duration = Duration::from_secs(10);
/// How often the master is probed meanwhile.
const MASTER_POLL: Duration = Duration::from_millis(100);
/// The chart's clock.
const TICK: Duration = Duration::from_millis(100);

/// The launch: a built-in scenario is the demo, which runs until the
/// operator quits (a launch file says for itself how many laps).
/// The real lot signs: its key pair is made on the first start (what was
/// made is said on screen).
fn for_the_console(
    scenario: &str,
    changes: &crate::launch::changes::Changes,
) -> Result<(Launch, Option<String>)> {
    let mut launch = Launch::load_changed(scenario, changes)?;
    if launch.source.starts_with("builtin:") {
        launch.endless();
    }
    let made = launch.ensure_keys()?;
    Ok((launch, made))
}

/// The USB GPS of `--gps-serial DEV[:BAUD]`, opened.
fn open_gps(spec: &str) -> Result<Box<dyn serialport::SerialPort>> {
    let (path, baud) = rsu::light_link::serial_spec(spec, 9600, "--gps-serial")?;
    crate::gps::open(&path, baud, "--gps-serial")
}

/// Wait (up to [`MASTER_WAIT`]) for the master to answer.
fn wait_for_the_master() -> Result<()> {
    let addr = ros_glue::master::socket_addr(&ros_glue::master::master_uri())?;
    let started = Instant::now();
    while !ros_glue::master::answers(&addr) && started.elapsed() < MASTER_WAIT {
        std::thread::sleep(MASTER_POLL);
    }
    Ok(())
}

/// The console's state for a launch: its title, course, plan, recording
/// spacing and (simulated) speed factor.
fn app_for(launch: &Launch, spacing_m: f64) -> App {
    let title = format!("{} ({})", launch.file.name, launch.course.name);
    let mut app = App::new(&title, &launch.route, &launch.plan);
    app.record.config.spacing_m = spacing_m;
    app.speed_factor = launch.file.sim.as_ref().map(|s| s.speed_factor);
    // Checked at load.
    app.v2x = console::V2xView::new(launch.file.light.v2x_group().ok().flatten());
    app
}

/// Each car of a launch: its name, lane and driver.
fn cars_of(launch: &Launch) -> Vec<(String, String, String)> {
    launch
        .file
        .vehicles
        .iter()
        .map(|v| (v.name.clone(), v.lane.clone(), v.driver.to_string()))
        .collect()
}

/// What the console says first: that it has no ROS link, or where it
/// records the session (or why it cannot).
fn first_words<L>(link: &Result<L>, bag: Option<&Result<SessionBag>>) -> Option<String> {
    match (link, bag) {
        (Err(e), _) => Some(format!("no ROS link: {e:#}")),
        (Ok(_), Some(Ok(b))) => Some(format!("recording the session to {}", b.path().display())),
        (Ok(_), Some(Err(e))) => Some(format!("no bag: {e:#}")),
        (Ok(_), None) => None,
    }
}

/// What must hold before anything starts: the spacing, the launch, and
/// a terminal to draw on.
fn check_the_start(
    scenario: &str,
    spacing_m: f64,
    start: &crate::cli::Start,
) -> Result<(Launch, Option<String>)> {
    if !(spacing_m.is_finite() && spacing_m > 0.0 && spacing_m <= 50.0) {
        return Err(anyhow!(
            "--spacing-m {spacing_m}: expected metres in (0, 50]"
        ));
    }
    start.use_a_master_here();
    let launch = for_the_console(scenario, &start.changes)?;
    if !std::io::IsTerminal::is_terminal(&std::io::stdout()) {
        return Err(anyhow!(
            "the console needs a terminal, and stdout is not one (for a session without a screen: station run {scenario})"
        ));
    }
    Ok(launch)
}

/// `station console SCENARIO` with its options.
///
/// # Errors
/// As [`console`].
pub fn from_cli(scenario: &str, options: crate::cli::ConsoleArgs) -> Result<()> {
    let bag = options.session.bag();
    let start = options.session.start();
    let programs = crate::launch::Programs::new(options.session.bin_dir);
    console(
        scenario,
        &programs,
        &options.journal_dir,
        options.spacing_m,
        options.gps_serial.as_deref(),
        &bag,
        &start,
    )
}

/// The supervisor's task, and the sender that tells it to stop.
type Supervised = (
    tokio::sync::oneshot::Sender<()>,
    tokio::task::JoinHandle<()>,
);

/// The session's processes, started: every remote machine made ready
/// first, the real lot's master here (it outlives a restarted RSU), then
/// the nodes under the supervisor. The session's folder (the RSU's state
/// file, so a restarted RSU goes on from it) and the master live as long
/// as what is returned.
fn start_processes(
    rt: &tokio::runtime::Runtime,
    launch: &Launch,
    programs: &Programs,
    start: &crate::cli::Start,
    tx: &mpsc::Sender<Action>,
) -> Result<(
    crate::launch::SessionDir,
    Option<ros_glue::master::EmbeddedMaster>,
    Supervised,
)> {
    let session_dir = crate::launch::SessionDir::new()?;
    let files = crate::launch::SessionFiles {
        summary: None,
        ..session_dir.files()
    };
    let specs = launch.processes(programs, &files);
    crate::launch::ready::ready(&specs, start.copy_to_remotes)?;
    let master = if launch.station_hosts_master() {
        ros_glue::master::start(true)?
    } else {
        None
    };
    Ok((session_dir, master, supervise(rt, specs, tx.clone())))
}

/// The console's inputs beside ROS: a USB GPS, the keyboard, the V2X
/// broadcast (judged against the launch's root), and a recording's journal
/// left from last time.
fn start_inputs(
    tx: &mpsc::Sender<Action>,
    launch: &Launch,
    app: &App,
    gps: Option<Box<dyn serialport::SerialPort>>,
    journal_dir: &Path,
) {
    if let Some(port) = gps {
        crate::gps::feed_console(port, *launch.route.frame(), tx);
    }
    spawn_input(tx);
    if let Some(group) = app.v2x.group {
        let root = launch.pki_files().map(|(_, _, root)| root);
        console::link::listen_to_broadcast(group, root, tx);
    }
    if let Some(found) = find_journal(journal_dir) {
        let found = found.display().to_string();
        let _ = tx.send(console::RecordAction::JournalFound(found).into());
    }
}

/// Run the console until the operator quits; everything started is
/// stopped on the way out.
pub fn console(
    scenario: &str,
    programs: &Programs,
    journal_dir: &Path,
    spacing_m: f64,
    gps_serial: Option<&str>,
    bag_to: &BagTo,
    start: &crate::cli::Start,
) -> Result<()> {
    let (launch, keys_made) = check_the_start(scenario, spacing_m, start)?;
    // Opened before any process starts: a wrong port stops nothing midway.
    let gps = gps_serial.map(open_gps).transpose()?;
    let mut app = app_for(&launch, spacing_m);
    let (tx, rx) = mpsc::channel::<Action>();

    // The supervisor on its own runtime; its events become the process table.
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("starting the runtime")?;
    let (_session_dir, _master, (stop_tx, supervisor)) =
        start_processes(&rt, &launch, programs, start, &tx)?;

    // Join ROS once the master is up.
    let cars = cars_of(&launch);
    wait_for_the_master()?;
    // One node for the link and the bag; the bag takes the link's topics
    // from it.
    let joined = console::link::join();
    let bag = match (&joined, bag_to.resolve(&launch.file.name)) {
        (Ok(()), Some(path)) => Some(start_bag(&path, &launch, &console::link::topics(&cars))),
        _ => None,
    };
    let tap = bag
        .as_ref()
        .and_then(|b| b.as_ref().ok())
        .map(SessionBag::tap);
    let link = joined.and_then(|()| console::link::connect(&tx, &cars, tap.as_ref()));
    let (all_stop, all_stop_said) = match &link {
        Ok(_) => all_stop_sender(&launch, tap.as_ref()),
        Err(_) => (None, None),
    };
    on_sigterm(&rt, &tx);
    start_inputs(&tx, &launch, &app, gps, journal_dir);
    app.message = keys_made
        .or(all_stop_said)
        .or_else(|| first_words(&link, bag.as_ref()));

    let mut terminal = match ratatui::try_init() {
        Ok(t) => t,
        Err(e) => {
            // Stop what was started, then say why.
            let _ = stop_tx.send(());
            let _ = rt.block_on(supervisor);
            return Err(anyhow!("cannot take over the terminal: {e}"));
        }
    };
    let mut requests = Requests::new(&tx, journal_dir);
    requests.all_stop = all_stop;
    let result = console::run::run_loop(&mut terminal, &mut app, &rx, |req| requests.handle(req));
    ratatui::restore();
    let _ = stop_tx.send(());
    let _ = rt.block_on(supervisor);
    if let Some(Ok(b)) = bag {
        close_bag(b);
    }
    drop(link);
    result.context("drawing the console")
}

/// Finish the session's bag and say where it is.
fn close_bag(b: SessionBag) {
    match b.close() {
        Ok(w) => println!(
            "session kept in {} ({} messages)",
            w.path.display(),
            w.messages
        ),
        Err(e) => eprintln!("the session's bag: {e:#}"),
    }
}

/// Record the session (the node has joined ROS); the `tapped` topics come
/// through the bag's tap.
pub(crate) fn start_bag(path: &Path, launch: &Launch, tapped: &[String]) -> Result<SessionBag> {
    let yaml = waypoints::yaml::course_to_string(&launch.course)
        .with_context(|| format!("the course of {}", launch.source))?;
    let cars: Vec<String> = launch
        .file
        .vehicles
        .iter()
        .map(|v| v.name.clone())
        .collect();
    SessionBag::start(path, &yaml, &launch.plan.groups, &cars, tapped)
}

/// SIGTERM quits as `q` does: the processes are stopped and the bag is
/// closed.
fn on_sigterm(rt: &tokio::runtime::Runtime, tx: &mpsc::Sender<Action>) {
    let tx = tx.clone();
    rt.spawn(async move {
        if let Ok(mut term) =
            tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        {
            if term.recv().await.is_some() {
                let _ = tx.send(Action::Quit);
            }
        }
    });
}

/// Start the processes under a supervisor on `rt`, forwarding the process
/// table to the console; send on the returned channel to stop them all.
fn supervise(
    rt: &tokio::runtime::Runtime,
    specs: Vec<crate::supervisor::Spec>,
    tx: mpsc::Sender<Action>,
) -> Supervised {
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let sup_tx = tx;
    let task = rt.spawn(async move {
        let (mut sup, mut events) = Supervisor::new();
        let mut table = crate::supervisor::Table::new(specs.iter().map(|s| s.name.clone()));
        sup.start_in_order(specs).await;
        tokio::pin!(stop_rx);
        loop {
            tokio::select! {
                ev = events.recv() => {
                    let Some(ev) = ev else { break };
                    table.fold(&ev);
                    if let EventKind::Line(line) = ev.kind {
                        let _ = sup_tx.send(Action::from(console::ProcessAction::Line { name: ev.name, line }));
                    }
                    let rows = table.rows().iter().map(Process::from).collect();
                    let _ = sup_tx.send(Action::from(console::ProcessAction::Table(rows)));
                }
                _ = &mut stop_rx => break,
            }
        }
        sup.shutdown().await;
    });

    (stop_tx, task)
}

/// Keys (crossterm) and a 10 Hz clock, as actions.
fn spawn_input(tx: &mpsc::Sender<Action>) {
    let key_tx = tx.clone();
    std::thread::spawn(move || loop {
        match ratatui::crossterm::event::read() {
            Ok(ratatui::crossterm::event::Event::Key(k))
                if k.kind == ratatui::crossterm::event::KeyEventKind::Press =>
            {
                if key_tx.send(Action::Key(k.code)).is_err() {
                    return;
                }
            }
            Ok(_) => {}
            Err(_) => return,
        }
    });
    let tick_tx = tx.clone();
    std::thread::spawn(move || {
        let t0 = Instant::now();
        while tick_tx
            .send(Action::Tick(t0.elapsed().as_secs_f64()))
            .is_ok()
        {
            std::thread::sleep(TICK);
        }
    });
}

/// The first `*.journal` in `dir`: a recording an earlier run left.
fn find_journal(dir: &Path) -> Option<std::path::PathBuf> {
    let mut found: Vec<_> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "journal"))
        .collect();
    found.sort();
    found.into_iter().next()
}

/// The operator's all-stop sender, signing with the lot's key where this
/// machine holds it; what the console says of it when it cannot sign.
fn all_stop_sender(
    launch: &Launch,
    tap: Option<&crate::session_bag::Tap>,
) -> (Option<console::link::AllStopSender>, Option<String>) {
    let operator = std::env::var("USER").unwrap_or_else(|_| "console".to_owned());
    let (signer, said) = match launch.spat_keys() {
        None => (None, None),
        Some((secret, _)) => match rsu::auth::keyfile::load_secret(&secret) {
            Ok(k) => (
                Some(rsu::auth::Signer::new(k, 0).for_domain(rsu::all_stop::DOMAIN)),
                None,
            ),
            Err(e) => (
                None,
                Some(format!(
                    "the all-stop cannot be signed ({e}): the cars will refuse it; run the console where the lot's key is"
                )),
            ),
        },
    };
    // The session's bag keeps every order as it is sent (the link does
    // not hear the console's own).
    let to_bag = tap.and_then(|t| t.on(rsu::all_stop::TOPIC));
    match console::link::AllStopSender::start(signer, &operator, to_bag) {
        Ok(s) => (Some(s), said),
        Err(e) => (None, Some(format!("no all-stop: {e:#}"))),
    }
}

/// Carries the console's requests out: to the RSU, or to the recording's
/// journal and course file (every waypoint synced as it is recorded).
struct Requests {
    tx: mpsc::Sender<Action>,
    dir: std::path::PathBuf,
    journal: Option<crate::journal::Journal>,
    /// The operator's all-stop, when the console has a ROS link.
    all_stop: Option<console::link::AllStopSender>,
}

impl Requests {
    fn new(tx: &mpsc::Sender<Action>, dir: &Path) -> Self {
        Self {
            tx: tx.clone(),
            dir: dir.to_owned(),
            journal: None,
            all_stop: None,
        }
    }

    fn handle(&mut self, req: console::Request) {
        use console::Request as R;
        let result: Result<()> = match req {
            R::SetPlan {
                mode,
                green_s,
                red_s,
            } => {
                console::link::set_plan(&self.tx, mode, green_s, red_s);
                Ok(())
            }
            R::AllStop(set) => match &self.all_stop {
                Some(s) => {
                    s.order(set);
                    Ok(())
                }
                None => Err(anyhow!(
                    "no ROS link: the all-stop cannot reach the cars (stop them by hand)"
                )),
            },
            R::StartJournal { lane } => {
                crate::journal::Journal::create(&self.dir.join(format!("{lane}.journal")), &lane)
                    .map(|j| self.journal = Some(j))
            }
            R::JournalPoint(p) => self.journal.as_mut().map_or(Ok(()), |j| j.point(p)),
            R::JournalMark(m, p) => self.journal.as_mut().map_or(Ok(()), |j| j.mark(m, p)),
            R::Save(course) => {
                let out = self.dir.join(format!("{}.yaml", course.name));
                waypoints::yaml::save_course(&course, &out)
                    .map_err(anyhow::Error::from)
                    .and_then(|()| {
                        if let Some(j) = self.journal.take() {
                            std::fs::remove_file(j.path())
                                .with_context(|| format!("removing {}", j.path().display()))?;
                        }
                        let _ = self
                            .tx
                            .send(Action::Notice(format!("saved {}", out.display())));
                        Ok(())
                    })
            }
            R::LoadLessons => lesson_rows().map(|rows| {
                let _ = self
                    .tx
                    .send(Action::Lessons(console::LessonAction::Loaded(rows)));
            }),
            R::RunLesson(n) => {
                run_lesson(&self.tx, n);
                Ok(())
            }
            R::Resume { path, config } => crate::journal::recover(Path::new(&path), config)
                .and_then(|r| {
                    self.journal = Some(crate::journal::Journal::reopen(Path::new(&path))?);
                    // The car is the first one on the recorded lane, if any.
                    let _ = self.tx.send(Action::from(console::RecordAction::Resumed {
                        car: String::new(),
                        recorder: Box::new(r.recorder),
                    }));
                    Ok(())
                }),
        };
        if let Err(e) = result {
            let _ = self.tx.send(Action::Notice(format!("{e:#}")));
        }
    }
}

/// The lessons with the student's progress (the default lessons folder).
fn lesson_rows() -> Result<Vec<console::LessonRow>> {
    let work = crate::lesson_cmd::Work::open(&crate::lesson_cmd::default_dir())?;
    Ok(work
        .progress()?
        .into_iter()
        .map(|(l, p)| console::LessonRow {
            number: l.number,
            title: l.title.to_owned(),
            minutes: l.minutes,
            state: p.state_name().to_owned(),
            driving: l.kind == lessons::Kind::Driving,
        })
        .collect())
}

/// `station lesson run N` as a child (its output is not the terminal's);
/// its verdict comes back as an action.
fn run_lesson(tx: &mpsc::Sender<Action>, n: u8) {
    let tx = tx.clone();
    std::thread::spawn(move || {
        let out = std::env::current_exe().and_then(|exe| {
            std::process::Command::new(exe)
                .args(["lesson", "run", &n.to_string()])
                .stdin(std::process::Stdio::null())
                .output()
        });
        let (passed, summary) = match out {
            Ok(o) => {
                let text = String::from_utf8_lossy(&o.stdout);
                let tests = text
                    .lines()
                    .find(|l| l.starts_with("tests:"))
                    .unwrap_or("did not compile")
                    .to_owned();
                (o.status.success(), tests)
            }
            Err(e) => (false, format!("could not run it: {e}")),
        };
        let _ = tx.send(Action::Lessons(console::LessonAction::Done {
            number: n,
            passed,
            summary,
        }));
    });
}
