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

/// One car as the console knows it (from its status topic).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Car {
    pub lane: String,
    pub driver: String,
    pub speed_mps: f64,
    pub target_mps: f64,
    pub to_stop_m: Option<f64>,
    pub advisory: String,
    pub spat_age_s: Option<f64>,
    /// Position in the course's plane (east, north), m.
    pub position: Option<(f64, f64)>,
    /// (time s, speed m/s) for the last [`HISTORY_S`].
    pub history: VecDeque<(f64, f64)>,
}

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
}

/// A supervised process's line in the console.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Process {
    pub name: String,
    pub state: String,
    pub last_line: String,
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
    Processes(Vec<Process>),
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
pub struct App {
    pub scenario: String,
    pub groups: Vec<String>,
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
}

impl App {
    /// A console for a course and a plan.
    #[must_use]
    pub fn new(scenario: &str, route: &waypoints::Route, plan: &PlanConfig) -> Self {
        Self {
            scenario: scenario.to_owned(),
            groups: plan.groups.clone(),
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
        }
    }

    /// The car picked for recording.
    #[must_use]
    pub fn selected_car(&self) -> Option<&String> {
        self.cars.keys().nth(self.selected)
    }

    /// Apply an action; returns a request to send, if any. Every action is
    /// named here: a new one that nobody handles does not compile.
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
            Action::Lights(l) => self.lights = l,
            Action::Board(b) => self.board = Some(b),
            Action::Processes(p) => self.processes = p,
            Action::PlanAnswer { ok, message } => {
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
        c.history = self
            .cars
            .remove(&car)
            .map(|old| old.history)
            .unwrap_or_default();
        c.history.push_back((self.now_s, c.speed_mps));
        while c
            .history
            .front()
            .is_some_and(|&(t, _)| t < self.now_s - HISTORY_S)
        {
            c.history.pop_front();
        }
        self.cars.insert(car, c);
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
pub const KEYS: [(&str, &str); 9] = [
    ("q", "quit"),
    ("?", "help"),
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
        KeyCode::Enter => Action::Submit,
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
