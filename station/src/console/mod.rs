//! The operator's console, as state and view apart: key presses become
//! [`Action`]s, [`App::update`] changes the state and draws nothing,
//! [`App::draw`] draws and changes nothing. The event loop (generic over the
//! backend, so tests drive it with ratatui's `TestBackend`) and the ROS
//! link that feeds it telemetry build on this.

pub mod link;
pub mod run;
mod view;

use std::collections::{BTreeMap, VecDeque};

use rsu::{LightState, Mode, PlanConfig, SignalPlan};
use waypoints::record::{Mark, Outcome, Recorder, RecorderConfig};
use waypoints::{LatLon, LocalFrame};

/// Seconds of speed history the chart shows.
pub const HISTORY_S: f64 = 60.0;

/// Seconds of the light's past kept (the time-space diagram's 60 s, and a
/// cycle before them to predict from).
pub const LIGHT_HISTORY_S: f64 = 180.0;
/// Seconds ahead the time-space diagram predicts.
pub const AHEAD_S: f64 = 30.0;

/// One car as the console knows it: its status topic, and what the
/// console keeps of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Car {
    pub lane: String,
    pub driver: String,
    pub speed_mps: f64,
    pub target_mps: f64,
    pub to_stop_m: Option<f64>,
    /// The driver's advisory token (`VehicleStatus.advisory`).
    pub advisory: String,
    pub spat_age_s: Option<f64>,
    /// Position in the course's plane (east, north), m.
    pub position: Option<(f64, f64)>,
    /// Heading, radians from east, counter-clockwise (from odometry).
    pub heading_rad: Option<f64>,
    /// The last [`HISTORY_S`] of samples.
    pub history: VecDeque<Point>,
    /// ∫|a|dt and stops so far.
    pub figures: vehicle::metrics::Running,
    /// Entries into a crossing zone while the light the console heard was
    /// not green (the simulator's rule on the reported positions).
    pub red_crossings: u32,
    /// The signal group (index into [`App::groups`]) of its next stop.
    pub group: Option<usize>,
    /// Follows it along its lane (kept by the console between statuses).
    pub follower: Option<crate::session::Follower>,
    /// Its clock less this laptop's, s (its status's stamp against the
    /// console's clock when it arrives): what signed SPaT depends on.
    pub clock_offset_s: Option<f64>,
    /// SPaT messages it refused (signature, replay, stale or future stamp).
    pub spat_refused: u64,
}

/// A car's sample as the console keeps it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub t_s: f64,
    pub v_mps: f64,
    pub target_mps: f64,
    /// To the next stop and that stop's group (by the console's follower).
    pub to_stop_m: Option<f64>,
    pub group: Option<usize>,
}

impl Car {
    /// The advisory in the driver's words (the token if unknown).
    #[must_use]
    pub fn advice(&self) -> &str {
        match self.advisory.parse::<vehicle::perception::Advisory>() {
            Ok(a) => a.words(),
            Err(_) => &self.advisory,
        }
    }
}

/// The course, shared (the console follows cars along its lanes).
#[derive(Debug, Clone)]
pub struct Lot(pub std::sync::Arc<waypoints::Route>);

impl PartialEq for Lot {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// What the console's main panel shows beside the light.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MainView {
    Map,
    TimeSpace,
}

/// A process's log, open over the screen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogView {
    pub process: String,
    /// Lines scrolled up from the end.
    pub scroll: usize,
}

/// Lines of a process's output the console keeps.
pub const LOG_LINES: usize = 500;

/// The RSU's link to a physical light board, as it reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Board {
    pub transport: String,
    /// waiting, negotiating or connected.
    pub state: String,
    pub last_frame_age_s: Option<f64>,
    /// The board has no live link: its heads flash yellow.
    pub fallback: bool,
    pub last_log: String,
}

/// The name the console gives a USB GPS receiver among the cars.
pub const USB_GPS: &str = "usb-gps";

/// One approach's light.
#[derive(Debug, Clone, PartialEq)]
pub struct Approach {
    pub name: String,
    pub state: LightState,
    pub time_left_s: Option<f64>,
    /// The next state and how long it lasts, when the SPaT says.
    pub next: Option<(LightState, Option<f64>)>,
}

/// A supervised process's line in the console.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Process {
    pub name: String,
    pub state: String,
    pub last_line: String,
    pub restarts: u32,
    /// Its machine's clock less this laptop's, told as it started over
    /// ssh, s.
    pub clock_offset_s: Option<f64>,
}

impl From<&crate::supervisor::Row> for Process {
    fn from(r: &crate::supervisor::Row) -> Self {
        Self {
            name: r.name.clone(),
            state: r.state_name(),
            last_line: r.last_line.clone(),
            restarts: r.restarts,
            clock_offset_s: r.clock_offset_s,
        }
    }
}

impl Process {
    /// It is no longer running (exited, killed, failed, gave up).
    #[must_use]
    pub fn ended(&self) -> bool {
        ["exited", "killed", "gave up", "failed"]
            .iter()
            .any(|w| self.state.starts_with(w))
    }

    /// It ended or is being restarted: the console highlights it.
    #[must_use]
    pub fn trouble(&self) -> bool {
        self.restarts > 0 || self.ended() || self.state.starts_with("restarting")
    }
}

/// Which light field the operator edits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    Mode,
    Green,
    Red,
}

/// The light as the operator is editing it.
#[derive(Debug, Clone, PartialEq)]
pub struct LightEdit {
    pub field: Field,
    pub mode: Mode,
    pub green_s: f64,
    pub red_s: f64,
    /// Digits typed for the selected duration, not yet applied.
    pub typing: Option<String>,
}

/// What the operator can do.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// A key as the terminal reports it: [`App::update`] turns it into the
    /// action it means now (a typed lane name takes every character).
    Key(ratatui::crossterm::event::KeyCode),
    Quit,
    ToggleHelp,
    NextField,
    Increase,
    Decrease,
    Digit(char),
    Backspace,
    Submit,
    /// Time passes (the chart's clock), s.
    Tick(f64),
    Status {
        car: String,
        car_state: Box<Car>,
    },
    /// The RSU's light board link.
    Board(Board),
    Lights(Vec<Approach>),
    /// The SPaT's cycle length and whether an edit waits for the next
    /// phase boundary.
    Plan {
        cycle_s: Option<f64>,
        pending: bool,
    },
    Processes(Vec<Process>),
    /// The simulated clock, s (a car's odometry stamp).
    SimClock(f64),
    /// A line a process wrote.
    ProcessLine {
        name: String,
        line: String,
    },
    /// The main panel: the lot's map or the time-space diagram.
    ToggleView,
    /// Move between the light and the process table (whose `enter` opens
    /// the selected process's log).
    FocusProcesses,
    /// The RSU answered a plan change.
    PlanAnswer {
        ok: bool,
        message: String,
    },
    /// Pick the next car (for recording).
    SelectNextCar,
    /// Start recording the selected car (asks for the lane's name first),
    /// or pause / resume the recording in progress.
    ToggleRecording,
    /// Typing the lane's name: a character, a backspace, enter, escape.
    PromptChar(char),
    PromptBackspace,
    PromptConfirm,
    PromptCancel,
    /// Mark the crossing zone's begin / end at the recorded car's position.
    Mark(Mark),
    /// Save the recording as a course file.
    SaveRecording,
    /// A car's GPS fix.
    Gps {
        car: String,
        t_s: f64,
        fix: LatLon,
    },
    /// A journal left by an earlier run was found at this path.
    JournalFound(String),
    /// Resume it (the operator's key).
    ResumeJournal,
    /// The recovered recording.
    Resumed {
        car: String,
        recorder: Box<Recorder>,
    },
    /// Something the console's I/O wants shown.
    Notice(String),
    /// On the lessons screen.
    Lessons(LessonAction),
}

/// What the lessons screen does.
#[derive(Debug, Clone, PartialEq)]
pub enum LessonAction {
    /// Open or close it.
    Toggle,
    Up,
    Down,
    /// Run the selected lesson (a driving lesson: its scenarios).
    Run,
    /// The lessons and the student's progress, read from disk.
    Loaded(Vec<LessonRow>),
    /// A lesson's run ended.
    Done {
        number: u8,
        passed: bool,
        summary: String,
    },
}

/// A lesson as the console lists it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LessonRow {
    pub number: u8,
    pub title: String,
    pub minutes: u32,
    /// new, working or passed.
    pub state: String,
    /// Checked in the simulator.
    pub driving: bool,
}

/// The lessons screen.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LessonsView {
    pub rows: Vec<LessonRow>,
    pub selected: usize,
    /// The lesson being run.
    pub running: Option<u8>,
    /// The last run's outcome.
    pub last: Option<String>,
}

/// A recording in progress.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub car: String,
    pub recorder: Recorder,
    /// Paused: fixes are not taken (the journal stays as it is).
    pub paused: bool,
}

/// The lane name being typed before a recording starts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LanePrompt {
    pub car: String,
    pub lane: String,
}

/// A request the console sends out (to the RSU, or to its journal).
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    SetPlan {
        mode: Mode,
        green_s: f64,
        red_s: f64,
    },
    /// Open a new journal for this lane.
    StartJournal {
        lane: String,
    },
    JournalPoint(LatLon),
    JournalMark(Mark, LatLon),
    /// Write the course (atomically) and drop the journal.
    Save(Box<waypoints::Course>),
    /// Recover the journal found at start-up, taking waypoints as `config`
    /// says from then on.
    Resume {
        path: String,
        config: RecorderConfig,
    },
    /// Read the lessons and the progress.
    LoadLessons,
    /// Run lesson N (`station lesson run N`).
    RunLesson(u8),
}

/// The console's whole state.
#[derive(Debug, Clone, PartialEq)]
// Each flag is one screen's switch (help, quit, pending plan, process focus).
#[allow(clippy::struct_excessive_bools)]
pub struct App {
    pub scenario: String,
    pub groups: Vec<String>,
    /// The course's lanes, to follow cars along.
    pub lot: Lot,
    /// Per group, (since s, state) as the SPaT told, the last
    /// [`LIGHT_HISTORY_S`].
    pub bands: Vec<VecDeque<(f64, LightState)>>,
    /// When the last SPaT arrived (console time), s.
    pub lights_at_s: f64,
    pub cycle_s: Option<f64>,
    /// The RSU holds an accepted edit for the next phase boundary.
    pub plan_pending: bool,
    /// The edit the RSU accepted last, shown while it is pending.
    pub sent: Option<(Mode, f64, f64)>,
    pub view: MainView,
    /// The process table has the keys (↑/↓ pick, enter opens the log).
    pub process_focus: bool,
    pub process_selected: usize,
    pub log: Option<LogView>,
    /// The last [`LOG_LINES`] of each process's output.
    pub logs: BTreeMap<String, VecDeque<String>>,
    /// Lanes as polylines in the course's plane, for the map.
    pub lanes: Vec<(String, Vec<(f64, f64)>)>,
    pub cars: BTreeMap<String, Car>,
    pub lights: Vec<Approach>,
    /// The light board's link, once the RSU reports one.
    pub board: Option<Board>,
    pub processes: Vec<Process>,
    pub edit: LightEdit,
    /// The last answer or refusal, shown under the light panel.
    pub message: Option<String>,
    pub show_help: bool,
    pub quit: bool,
    pub now_s: f64,
    /// The course's plane (GPS fixes to map coordinates).
    pub frame: LocalFrame,
    /// The car picked for recording (index into `cars`).
    pub selected: usize,
    pub recording: Option<Recording>,
    /// The lane name being typed, before a recording starts.
    pub prompt: Option<LanePrompt>,
    /// The lessons screen, when open.
    pub lessons: Option<LessonsView>,
    /// A journal found at start-up, waiting to be resumed.
    pub journal_found: Option<String>,
    /// How recordings take waypoints (spacing etc.).
    pub recorder_config: RecorderConfig,
    /// A simulated lot's speed factor (the header shows it).
    pub speed_factor: Option<f64>,
    /// The simulated clock, from the cars' odometry stamps, s.
    pub sim_t_s: Option<f64>,
    /// The last process that ended, how, and its last words (the header
    /// says it, not only the process table).
    pub ended: Option<String>,
}

impl App {
    /// On the real lot, the cars whose clocks are near or past the window
    /// signed SPaT allows, with what they refused and the likely cause:
    /// from each car's status, or, before its first, from the clock its
    /// machine told as its node started over ssh.
    #[must_use]
    pub fn clock_warning(&self) -> Option<String> {
        use crate::clocks;
        if self.speed_factor.is_some() {
            return None;
        }
        let live = self.cars.iter().filter_map(|(name, c)| {
            let o = c.clock_offset_s?;
            let said = clocks::concern(name, o)?;
            Some(if c.spat_refused > 0 {
                format!(
                    "{said}: it refused {} SPaT {}",
                    c.spat_refused,
                    clocks::refusal(o)
                )
            } else {
                said
            })
        });
        let at_start = self
            .processes
            .iter()
            .filter(|p| {
                self.cars
                    .get(&p.name)
                    .is_none_or(|c| c.clock_offset_s.is_none())
            })
            .filter_map(|p| {
                clocks::concern(&p.name, p.clock_offset_s?)
                    .map(|s| format!("{s} (told at its start)"))
            });
        let off: Vec<String> = live.chain(at_start).collect();
        (!off.is_empty()).then(|| format!("{}; {}", off.join("; "), clocks::ADVICE))
    }

    /// What the header says when `p` ends: its name, how, and its last
    /// words: the simulator's summary (the last one in its log) as each
    /// car's figures, or its last line.
    #[must_use]
    pub fn ended_notice(&self, p: &Process) -> String {
        let summary = self
            .logs
            .get(&p.name)
            .into_iter()
            .flatten()
            .rev()
            .chain(std::iter::once(&p.last_line))
            .find_map(|l| serde_json::from_str::<vehicle::plant::RunSummary>(l).ok());
        let said = match summary {
            Some(run) => {
                let cars: Vec<String> = run
                    .cars
                    .iter()
                    .map(|c| {
                        format!(
                            "{} {} stops, {} red, ∫|a|dt {:.2}",
                            c.name, c.stops, c.red_light_violations, c.abs_accel_run
                        )
                    })
                    .collect();
                format!("the run is over: {}", cars.join("; "))
            }
            None if p.last_line.is_empty() => "no output".to_owned(),
            None => p.last_line.clone(),
        };
        format!("{} {}: {said}", p.name, p.state)
    }

    /// A console for a course and a plan.
    #[must_use]
    pub fn new(scenario: &str, route: &waypoints::Route, plan: &PlanConfig) -> Self {
        Self {
            scenario: scenario.to_owned(),
            groups: plan.groups.clone(),
            lot: Lot(std::sync::Arc::new(route.clone())),
            bands: vec![VecDeque::new(); plan.groups.len()],
            lights_at_s: 0.0,
            cycle_s: None,
            plan_pending: false,
            sent: None,
            view: MainView::Map,
            process_focus: false,
            process_selected: 0,
            log: None,
            logs: BTreeMap::new(),
            lanes: route
                .lanes()
                .iter()
                .map(|l| {
                    (
                        l.name.clone(),
                        l.line
                            .points()
                            .iter()
                            .map(|p| (p.east_m, p.north_m))
                            .collect(),
                    )
                })
                .collect(),
            cars: BTreeMap::new(),
            lights: Vec::new(),
            board: None,
            processes: Vec::new(),
            edit: LightEdit {
                field: Field::Green,
                mode: plan.mode,
                green_s: plan.green_s,
                red_s: plan.red_s,
                typing: None,
            },
            message: None,
            show_help: false,
            quit: false,
            now_s: 0.0,
            frame: *route.frame(),
            selected: 0,
            recording: None,
            prompt: None,
            lessons: None,
            journal_found: None,
            recorder_config: RecorderConfig::default(),
            speed_factor: None,
            sim_t_s: None,
            ended: None,
        }
    }

    /// The car picked for recording.
    #[must_use]
    pub fn selected_car(&self) -> Option<&String> {
        self.cars.keys().nth(self.selected)
    }

    /// Apply an action; returns a request to send, if any. Every action is
    /// named here: a new one that nobody handles does not compile.
    // One arm per action, by design: the list is the console's vocabulary.
    #[allow(clippy::too_many_lines)]
    pub fn update(&mut self, action: Action) -> Option<Request> {
        match action {
            Action::Key(code) => return self.key(code),
            Action::Quit => self.quit = true,
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::NextField => {
                self.commit_typing();
                self.edit.field = match self.edit.field {
                    Field::Mode => Field::Green,
                    Field::Green => Field::Red,
                    Field::Red => Field::Mode,
                };
            }
            Action::Increase => self.step(1.0),
            Action::Decrease => self.step(-1.0),
            Action::Digit(c) => {
                if self.edit.field != Field::Mode && (c.is_ascii_digit() || c == '.') {
                    self.edit.typing.get_or_insert_with(String::new).push(c);
                }
            }
            Action::Backspace => {
                if let Some(t) = &mut self.edit.typing {
                    t.pop();
                }
            }
            Action::Submit => return self.submit(),
            Action::Tick(t) => self.now_s = t,
            Action::Status { car, car_state } => self.status(car, *car_state),
            Action::Lights(l) => self.lights(l),
            Action::Plan { cycle_s, pending } => {
                self.cycle_s = cycle_s;
                if self.plan_pending && !pending {
                    self.sent = None;
                }
                self.plan_pending = pending;
            }
            Action::Board(b) => self.board = Some(b),
            Action::Processes(p) => {
                self.process_selected = self.process_selected.min(p.len().saturating_sub(1));
                for now in &p {
                    let was = self.processes.iter().find(|q| q.name == now.name);
                    if now.ended() && !was.is_some_and(Process::ended) {
                        self.ended = Some(self.ended_notice(now));
                    }
                }
                self.processes = p;
            }
            Action::SimClock(t) => self.sim_t_s = Some(t),
            Action::ProcessLine { name, line } => {
                let summary = line.starts_with('{');
                let log = self.logs.entry(name.clone()).or_default();
                log.push_back(line);
                while log.len() > LOG_LINES {
                    log.pop_front();
                }
                // A summary that comes after its process's end is said too.
                if let Some(p) = self.processes.iter().find(|p| p.name == name && p.ended()) {
                    if summary {
                        self.ended = Some(self.ended_notice(p));
                    }
                }
            }
            Action::ToggleView => {
                self.view = match self.view {
                    MainView::Map => MainView::TimeSpace,
                    MainView::TimeSpace => MainView::Map,
                };
            }
            Action::FocusProcesses => self.process_focus = !self.process_focus,
            Action::PlanAnswer { ok, message } => {
                if ok {
                    self.sent = Some((self.edit.mode, self.edit.green_s, self.edit.red_s));
                }
                self.message = Some(if ok {
                    message
                } else {
                    format!("refused by the RSU: {message}")
                });
            }
            Action::SelectNextCar => {
                self.selected = (self.selected + 1) % self.cars.len().max(1);
            }
            Action::ToggleRecording => self.toggle_recording(),
            Action::PromptChar(c) => {
                if let Some(p) = &mut self.prompt {
                    // A lane name becomes a file name: no path separators.
                    if c.is_alphanumeric() || matches!(c, '-' | '_') {
                        p.lane.push(c);
                    }
                }
            }
            Action::PromptBackspace => {
                if let Some(p) = &mut self.prompt {
                    p.lane.pop();
                }
            }
            Action::PromptConfirm => return self.start_recording(),
            Action::PromptCancel => {
                if self.prompt.take().is_some() {
                    self.message = Some("recording not started".into());
                }
            }
            Action::Mark(which) => {
                let r = self.recording.as_mut()?;
                let p = r.recorder.position()?;
                r.recorder.mark(which, p);
                return Some(Request::JournalMark(which, p));
            }
            Action::SaveRecording => return self.save_recording(),
            Action::Gps { car, t_s, fix } => {
                let r = self
                    .recording
                    .as_mut()
                    .filter(|r| r.car == car && !r.paused)?;
                return match r.recorder.push(t_s, fix) {
                    Outcome::Added(_) => Some(Request::JournalPoint(fix)),
                    Outcome::TooClose
                    | Outcome::Standing
                    | Outcome::Jump { .. }
                    | Outcome::Outlier { .. }
                    | Outcome::Invalid(_) => None,
                };
            }
            Action::JournalFound(path) => {
                self.message = Some(format!(
                    "found a recording journal {path}: press R to resume it"
                ));
                self.journal_found = Some(path);
            }
            Action::ResumeJournal => {
                return self.journal_found.take().map(|path| Request::Resume {
                    path,
                    config: self.recorder_config,
                });
            }
            Action::Resumed { car, recorder } => self.resumed(car, *recorder),
            Action::Notice(m) => self.message = Some(m),
            Action::Lessons(l) => return self.lesson_screen(l),
        }
        None
    }

    /// An action of the lessons screen.
    fn lesson_screen(&mut self, action: LessonAction) -> Option<Request> {
        match action {
            LessonAction::Toggle => {
                if self.lessons.take().is_none() {
                    self.lessons = Some(LessonsView::default());
                    return Some(Request::LoadLessons);
                }
            }
            LessonAction::Up => {
                if let Some(v) = &mut self.lessons {
                    v.selected = v.selected.saturating_sub(1);
                }
            }
            LessonAction::Down => {
                if let Some(v) = &mut self.lessons {
                    v.selected = (v.selected + 1).min(v.rows.len().saturating_sub(1));
                }
            }
            LessonAction::Run => {
                let v = self.lessons.as_mut()?;
                if v.running.is_some() {
                    return None;
                }
                let n = v.rows.get(v.selected)?.number;
                v.running = Some(n);
                return Some(Request::RunLesson(n));
            }
            LessonAction::Loaded(rows) => {
                if let Some(v) = &mut self.lessons {
                    v.selected = v.selected.min(rows.len().saturating_sub(1));
                    v.rows = rows;
                }
            }
            LessonAction::Done {
                number,
                passed,
                summary,
            } => {
                if let Some(v) = &mut self.lessons {
                    v.running = None;
                    v.last = Some(format!(
                        "lesson {number} {}: {summary}",
                        if passed { "passed" } else { "not yet" }
                    ));
                    return Some(Request::LoadLessons);
                }
            }
        }
        None
    }

    /// What a key means now: while a lane name is typed, every character
    /// is part of it.
    fn key(&mut self, code: ratatui::crossterm::event::KeyCode) -> Option<Request> {
        use ratatui::crossterm::event::KeyCode;
        let action = if self.prompt.is_some() {
            match code {
                KeyCode::Char(c) => Action::PromptChar(c),
                KeyCode::Backspace => Action::PromptBackspace,
                KeyCode::Enter => Action::PromptConfirm,
                KeyCode::Esc => Action::PromptCancel,
                _ => return None,
            }
        } else if let Some(log) = &mut self.log {
            let len = self.logs.get(&log.process).map_or(0, VecDeque::len);
            match code {
                KeyCode::Up | KeyCode::Char('k') => log.scroll = (log.scroll + 1).min(len),
                KeyCode::Down | KeyCode::Char('j') => log.scroll = log.scroll.saturating_sub(1),
                KeyCode::PageUp => log.scroll = (log.scroll + 10).min(len),
                KeyCode::PageDown => log.scroll = log.scroll.saturating_sub(10),
                KeyCode::Home => log.scroll = len,
                KeyCode::End => log.scroll = 0,
                KeyCode::Esc | KeyCode::Enter | KeyCode::Char('l') => self.log = None,
                KeyCode::Char('q') => return self.update(Action::Quit),
                _ => {}
            }
            return None;
        } else if self.process_focus {
            match code {
                KeyCode::Up | KeyCode::Char('k') | KeyCode::Left => {
                    self.process_selected = self.process_selected.saturating_sub(1);
                }
                KeyCode::Down | KeyCode::Char('j') | KeyCode::Right => {
                    self.process_selected =
                        (self.process_selected + 1).min(self.processes.len().saturating_sub(1));
                }
                KeyCode::Enter | KeyCode::Char('l') => {
                    if let Some(p) = self.processes.get(self.process_selected) {
                        self.log = Some(LogView {
                            process: p.name.clone(),
                            scroll: 0,
                        });
                    }
                }
                KeyCode::Esc | KeyCode::Char('p') => self.process_focus = false,
                KeyCode::Char('q') => return self.update(Action::Quit),
                _ => {}
            }
            return None;
        } else if self.lessons.is_some() {
            match code {
                KeyCode::Up | KeyCode::Char('k') => Action::Lessons(LessonAction::Up),
                KeyCode::Down | KeyCode::Char('j') => Action::Lessons(LessonAction::Down),
                KeyCode::Enter => Action::Lessons(LessonAction::Run),
                KeyCode::Esc | KeyCode::Char('L') => Action::Lessons(LessonAction::Toggle),
                KeyCode::Char('q') => Action::Quit,
                _ => return None,
            }
        } else {
            key_action(code)?
        };
        self.update(action)
    }

    fn status(&mut self, car: String, mut c: Car) {
        // A resumed recording whose car was not yet known takes the first
        // car seen on its lane.
        if let Some(r) = self
            .recording
            .as_mut()
            .filter(|r| r.car.is_empty() && r.recorder.lane == c.lane)
        {
            r.car.clone_from(&car);
        }
        if let Some(old) = self.cars.remove(&car) {
            c.history = old.history;
            c.figures = old.figures;
            c.red_crossings = old.red_crossings;
            c.follower = old.follower;
            c.heading_rad = c.heading_rad.or(old.heading_rad);
        }
        c.figures.push(c.speed_mps);
        if let Some((x, y)) = c.position {
            let p = waypoints::Enu::new(x, y);
            let route = &self.lot.0;
            let follower = c.follower.get_or_insert_with(|| {
                let lane = route
                    .lanes()
                    .iter()
                    .position(|l| l.name == c.lane)
                    .unwrap_or(0);
                crate::session::Follower::new(route, lane, &self.groups, p)
            });
            let lights = &self.lights;
            let groups = &self.groups;
            // A light not heard yet is not judged.
            let step = follower.step(route, p, self.now_s, |g| {
                lights
                    .iter()
                    .find(|a| groups.get(g) == Some(&a.name))
                    .is_none_or(|a| a.state == LightState::Green)
            });
            c.red_crossings += u32::from(step.entered_on_red);
            c.group = step.group;
        }
        c.history.push_back(Point {
            t_s: self.now_s,
            v_mps: c.speed_mps,
            target_mps: c.target_mps,
            to_stop_m: c.to_stop_m,
            group: c.group,
        });
        while c
            .history
            .front()
            .is_some_and(|p| p.t_s < self.now_s - HISTORY_S)
        {
            c.history.pop_front();
        }
        self.cars.insert(car, c);
    }

    /// A SPaT's states: kept as bands for the diagrams.
    fn lights(&mut self, l: Vec<Approach>) {
        for (g, name) in self.groups.iter().enumerate() {
            let Some(a) = l.iter().find(|a| &a.name == name) else {
                continue;
            };
            let bands = &mut self.bands[g];
            if bands.back().is_none_or(|&(_, s)| s != a.state) {
                bands.push_back((self.now_s, a.state));
            }
            while bands.len() > 1 && bands[1].0 < self.now_s - LIGHT_HISTORY_S {
                bands.pop_front();
            }
        }
        self.lights_at_s = self.now_s;
        self.lights = l;
    }

    /// Group `g`'s state at console time `t_s`: heard (the past), told by
    /// the SPaT (now, the time left, the next state), or, beyond that, a
    /// fixed-time cycle earlier.
    #[must_use]
    pub fn state_at(&self, g: usize, t_s: f64) -> Option<LightState> {
        self.state_at_depth(g, t_s, 0)
    }

    fn state_at_depth(&self, g: usize, t_s: f64, depth: u8) -> Option<LightState> {
        let bands = self.bands.get(g)?;
        if t_s <= self.now_s {
            let i = bands.partition_point(|&(at, _)| at <= t_s);
            return bands.get(i.checked_sub(1)?).map(|&(_, s)| s);
        }
        let a = self
            .lights
            .iter()
            .find(|a| Some(&a.name) == self.groups.get(g))?;
        let left = a.time_left_s.map(|l| self.lights_at_s + l);
        match left {
            None => return Some(a.state),
            Some(end) if t_s <= end => return Some(a.state),
            Some(end) => {
                if let Some((next, Some(d))) = a.next {
                    if t_s <= end + d {
                        return Some(next);
                    }
                }
            }
        }
        let cycle = self.cycle_s.filter(|c| *c > 0.0)?;
        if depth >= 4 {
            return None;
        }
        self.state_at_depth(g, t_s - cycle, depth + 1)
    }

    /// `r`: pause or resume a recording, or ask for a new one's lane name
    /// (the selected car's lane to start with).
    fn toggle_recording(&mut self) {
        if let Some(r) = &mut self.recording {
            r.paused = !r.paused;
            self.message = Some(if r.paused {
                format!(
                    "recording of {} paused with {} waypoints (r resumes, s saves)",
                    r.car,
                    r.recorder.points().len()
                )
            } else {
                format!("recording of {} resumed", r.car)
            });
            return;
        }
        let Some(car) = self.selected_car().cloned() else {
            self.message = Some("no car to record yet".into());
            return;
        };
        let lane = self.cars[&car].lane.clone();
        let lane = if lane.is_empty() { car.clone() } else { lane };
        self.prompt = Some(LanePrompt { car, lane });
    }

    /// Enter on the lane name: start recording.
    fn start_recording(&mut self) -> Option<Request> {
        let p = self.prompt.take()?;
        if p.lane.is_empty() {
            self.message = Some("a lane needs a name: recording not started".into());
            return None;
        }
        self.message = Some(format!("recording {} as lane {:?}", p.car, p.lane));
        self.recording = Some(Recording {
            car: p.car,
            recorder: Recorder::new(&p.lane, self.recorder_config),
            paused: false,
        });
        Some(Request::StartJournal { lane: p.lane })
    }

    fn save_recording(&mut self) -> Option<Request> {
        let r = self.recording.as_ref()?;
        match r.recorder.to_course(
            &r.recorder.lane,
            waypoints::course::DEFAULT_SPEED_LIMIT_MPS,
            true,
        ) {
            Ok(course) => {
                self.recording = None;
                Some(Request::Save(Box::new(course)))
            }
            Err(p) => {
                self.message = Some(format!("not saved: {}", waypoints::validate::describe(&p)));
                None
            }
        }
    }

    fn resumed(&mut self, car: String, recorder: Recorder) {
        // The journal knows the lane, not the car: the car on it.
        let car = if car.is_empty() {
            self.cars
                .iter()
                .find(|(_, c)| c.lane == recorder.lane)
                .map(|(n, _)| n.clone())
                .or_else(|| self.selected_car().cloned())
                .unwrap_or_default()
        } else {
            car
        };
        self.message = Some(format!(
            "resumed {:?}: {} waypoints",
            recorder.lane,
            recorder.points().len()
        ));
        self.recording = Some(Recording {
            car,
            recorder,
            paused: false,
        });
    }

    fn commit_typing(&mut self) {
        let Some(t) = self.edit.typing.take() else {
            return;
        };
        match t.parse::<f64>() {
            Ok(v) => match self.edit.field {
                Field::Green => self.edit.green_s = v,
                Field::Red => self.edit.red_s = v,
                Field::Mode => {}
            },
            Err(_) => self.message = Some(format!("{t:?} is not a number of seconds")),
        }
    }

    fn step(&mut self, by: f64) {
        self.edit.typing = None;
        match self.edit.field {
            Field::Mode => {
                let modes = Mode::ALL;
                let i = modes.iter().position(|m| *m == self.edit.mode).unwrap_or(0);
                let n = modes.len();
                let j = if by > 0.0 {
                    (i + 1) % n
                } else {
                    (i + n - 1) % n
                };
                self.edit.mode = modes[j];
            }
            Field::Green => self.edit.green_s = (self.edit.green_s + by).max(0.0),
            Field::Red => self.edit.red_s = (self.edit.red_s + by).max(0.0),
        }
    }

    /// Check the edit as the RSU would; refuse it here with the reason, or
    /// send it.
    fn submit(&mut self) -> Option<Request> {
        self.commit_typing();
        let cfg = PlanConfig::fixed(
            self.groups.iter().cloned(),
            self.edit.mode,
            self.edit.green_s,
            self.edit.red_s,
        );
        if let Err(e) = SignalPlan::new(cfg) {
            self.message = Some(format!("refused: {e}"));
            None
        } else {
            self.message =
                Some("sent to the RSU; it takes effect at the next phase boundary".into());
            Some(Request::SetPlan {
                mode: self.edit.mode,
                green_s: self.edit.green_s,
                red_s: self.edit.red_s,
            })
        }
    }
}

/// The key bindings (shown in the footer and the help).
pub const KEYS: [(&str, &str); 11] = [
    ("q", "quit"),
    ("?", "help"),
    ("t", "map/time-space"),
    ("p", "processes, enter: log"),
    ("tab", "field"),
    ("+/-", "change"),
    ("0-9", "type s"),
    ("enter", "send"),
    ("c/r", "car/rec/pause"),
    ("b/e/s", "mark/save"),
    ("L", "lessons"),
];

/// A key (as crossterm reports it) as an action.
#[must_use]
pub fn key_action(code: ratatui::crossterm::event::KeyCode) -> Option<Action> {
    use ratatui::crossterm::event::KeyCode;
    Some(match code {
        KeyCode::Char('q') | KeyCode::Esc => Action::Quit,
        KeyCode::Char('?') => Action::ToggleHelp,
        KeyCode::Tab => Action::NextField,
        KeyCode::Char('+' | '=') | KeyCode::Up | KeyCode::Right => Action::Increase,
        KeyCode::Char('-') | KeyCode::Down | KeyCode::Left => Action::Decrease,
        KeyCode::Char(c) if c.is_ascii_digit() || c == '.' => Action::Digit(c),
        KeyCode::Backspace => Action::Backspace,
        KeyCode::Char('c') => Action::SelectNextCar,
        KeyCode::Char('r') => Action::ToggleRecording,
        KeyCode::Char('R') => Action::ResumeJournal,
        KeyCode::Char('b') => Action::Mark(Mark::Begin),
        KeyCode::Char('e') => Action::Mark(Mark::End),
        KeyCode::Char('s') => Action::SaveRecording,
        KeyCode::Char('L') => Action::Lessons(LessonAction::Toggle),
        KeyCode::Char('t') => Action::ToggleView,
        KeyCode::Char('p') => Action::FocusProcesses,
        KeyCode::Enter => Action::Submit,
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
