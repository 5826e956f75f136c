//! The operator's console, as state and view apart: key presses become
//! [`Action`]s, [`App::update`] changes the state and draws nothing,
//! [`App::draw`] draws and changes nothing. The event loop (generic over the
//! backend, so tests drive it with ratatui's `TestBackend`) and the ROS
//! link that feeds it telemetry build on this.
//!
//! Each part of the screen is a component in its own module, with its
//! state, its actions and its widget: [`light`] (the approaches, their
//! prediction and the plan's edit), [`recording`] (a lane recorded from a
//! car's fixes), [`lessons`], [`processes`] (the table and a log),
//! [`cars`] (the cars' table and speed chart) and [`map`] (the lot and
//! the time-space diagram). The [`App`] holds them and routes to them.

pub mod cars;
#[doc(hidden)]
pub mod fixtures;
pub mod lessons;
pub mod light;
pub mod link;
pub mod map;
pub mod processes;
pub mod recording;
pub mod run;
mod style;
pub mod v2x;
mod view;

use std::collections::BTreeMap;

use ratatui::crossterm::event::KeyCode;
use rsu::{LightState, Mode, PlanConfig};
use waypoints::record::{Mark, RecorderConfig};
use waypoints::LatLon;

pub use cars::{Car, Lot, Point, HISTORY_S, USB_GPS};
pub use lessons::{LessonAction, LessonRow, LessonsView};
pub use light::{Approach, Board, Field, Light, LightAction, LightEdit, Queued, LIGHT_HISTORY_S};
pub use map::{MainView, Map, AHEAD_S};
pub use processes::{LogView, Process, ProcessAction, Processes, LOG_LINES};
pub use recording::{LanePrompt, Record, RecordAction, Recording};
pub use v2x::{V2xAction, V2xView};
pub use view::KEYS;

/// What the operator can do, and what the console hears.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// A key as the terminal reports it: [`App::update`] turns it into the
    /// action it means now (a typed lane name takes every character).
    Key(KeyCode),
    /// End the console now (its loop's end; a key asks first, see
    /// [`Action::AskQuit`]).
    Quit,
    /// `q`: quit, but with real cars on the lot only once the operator
    /// has confirmed and read what stops with the console.
    AskQuit,
    /// `Esc` on the main screen: close the help, clear the message. It
    /// never ends the console (in the lot that would stop the light and
    /// the cars mid-drive).
    Dismiss,
    ToggleHelp,
    /// Order every car to brake to rest and hold, and the light to
    /// all-red (`space`, on every screen), or release the order (`G`).
    AllStop(bool),
    /// Time passes (the chart's clock), s.
    Tick(f64),
    Status {
        car: String,
        car_state: Box<Car>,
    },
    /// The simulated clock, s (a car's odometry stamp).
    SimClock(f64),
    /// The main panel: the lot's map or the time-space diagram.
    ToggleView,
    /// Something the console's I/O wants shown.
    Notice(String),
    /// The light panel's.
    Light(LightAction),
    /// Recording a lane's.
    Record(RecordAction),
    /// The processes'.
    Process(ProcessAction),
    /// On the lessons screen.
    Lessons(LessonAction),
    /// The V2X screen's, and what the broadcast brings.
    V2x(V2xAction),
}

impl From<LightAction> for Action {
    fn from(a: LightAction) -> Self {
        Self::Light(a)
    }
}

impl From<RecordAction> for Action {
    fn from(a: RecordAction) -> Self {
        Self::Record(a)
    }
}

impl From<ProcessAction> for Action {
    fn from(a: ProcessAction) -> Self {
        Self::Process(a)
    }
}

impl From<V2xAction> for Action {
    fn from(a: V2xAction) -> Self {
        Self::V2x(a)
    }
}

impl From<LessonAction> for Action {
    fn from(a: LessonAction) -> Self {
        Self::Lessons(a)
    }
}

/// What a component made of a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keyed<A> {
    /// The operator quits.
    Quit,
    /// It means this action.
    Act(A),
    /// The component used it itself.
    Done,
    /// It means nothing here.
    Ignored,
}

impl<A> Keyed<A> {
    /// The same outcome with no action (for a caller of another type).
    fn map_none<B>(self) -> Keyed<B> {
        match self {
            Self::Quit => Keyed::Quit,
            Self::Done | Self::Act(_) => Keyed::Done,
            Self::Ignored => Keyed::Ignored,
        }
    }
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
    /// Set (`true`) or release the all-stop: the link signs and sends
    /// the order to every car and the RSU until it changes.
    AllStop(bool),
}

/// The console's whole state: its components, and what the screen as a
/// whole shows (the header's clocks, the message, the help).
#[derive(Debug, Clone, PartialEq)]
pub struct App {
    pub scenario: String,
    /// The course's lanes, to follow cars along.
    pub lot: Lot,
    pub cars: BTreeMap<String, Car>,
    pub light: Light,
    pub record: Record,
    pub processes: Processes,
    pub map: Map,
    /// The lessons screen, when open.
    pub lessons: Option<LessonsView>,
    /// The V2X screen (the RSU's standard broadcast).
    pub v2x: V2xView,
    /// The last answer or refusal, shown under the light panel.
    pub message: Option<String>,
    pub show_help: bool,
    /// `q` was pressed with real cars on the lot: what quitting stops,
    /// shown until `y` confirms or another key keeps the console.
    pub confirm_quit: Option<String>,
    /// The all-stop is set: the console orders every car to hold.
    pub all_stop: bool,
    pub quit: bool,
    pub now_s: f64,
    /// A simulated lot's speed factor (the header shows it).
    pub speed_factor: Option<f64>,
    /// The simulated clock, from the cars' odometry stamps, s.
    pub sim_t_s: Option<f64>,
}

impl App {
    /// A console for a course and a plan.
    #[must_use]
    pub fn new(scenario: &str, route: &waypoints::Route, plan: &PlanConfig) -> Self {
        Self {
            scenario: scenario.to_owned(),
            lot: Lot(std::sync::Arc::new(route.clone())),
            cars: BTreeMap::new(),
            light: Light::new(plan),
            record: Record::default(),
            processes: Processes::default(),
            map: Map::new(route),
            lessons: None,
            v2x: V2xView::default(),
            message: None,
            show_help: false,
            confirm_quit: None,
            all_stop: false,
            quit: false,
            now_s: 0.0,
            speed_factor: None,
            sim_t_s: None,
        }
    }

    /// The car picked for recording.
    #[must_use]
    pub fn selected_car(&self) -> Option<&String> {
        self.record.selected_car(&self.cars)
    }

    /// What the main panel draws from.
    #[must_use]
    pub fn scene(&self) -> map::Scene<'_> {
        map::Scene {
            lot: &self.lot,
            light: &self.light,
            cars: &self.cars,
            selected: self.selected_car(),
            now_s: self.now_s,
        }
    }

    /// Group `g`'s state at console time `t_s` (see [`Light::state_at`]).
    #[must_use]
    pub fn state_at(&self, g: usize, t_s: f64) -> Option<LightState> {
        self.light.state_at(g, t_s, self.now_s)
    }

    /// Apply an action; returns a request to send, if any. Every action is
    /// named here or in its component: a new one that nobody handles does
    /// not compile.
    pub fn update(&mut self, action: Action) -> Option<Request> {
        match action {
            Action::Key(code) => return self.key(code),
            Action::Quit => self.quit = true,
            Action::AskQuit => match self.what_quitting_stops() {
                Some(what) => self.confirm_quit = Some(what),
                None => self.quit = true,
            },
            Action::Dismiss => {
                self.show_help = false;
                self.message = None;
            }
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::AllStop(set) => {
                if set == self.all_stop {
                    return None;
                }
                self.all_stop = set;
                self.message = Some(if set {
                    "ALL-STOP sent: every car brakes to rest and holds, the light goes all-red (G releases)".to_owned()
                } else {
                    "all-stop released: the cars drive on, the light resumes its plan".to_owned()
                });
                return Some(Request::AllStop(set));
            }
            Action::Tick(t) => self.now_s = t,
            Action::Status { car, car_state } => {
                self.record.heard(&car, &car_state.lane);
                let world = (&self.lot, &self.light);
                cars::heard(&mut self.cars, world, self.now_s, car, *car_state);
            }
            Action::SimClock(t) => self.sim_t_s = Some(t),
            Action::ToggleView => self.map.toggle(),
            Action::Notice(m) => self.message = Some(m),
            Action::Light(a) => return self.light.update(a, self.now_s, &mut self.message),
            Action::Record(a) => return self.record.update(a, &self.cars, &mut self.message),
            Action::Process(a) => self.processes.update(a),
            Action::Lessons(a) => return lessons::update(&mut self.lessons, a),
            Action::V2x(a) => self.v2x.update(a, self.now_s),
        }
        None
    }

    /// What a key means now: the component that has the keys says (a lane
    /// name being typed takes every character), else the screen's keys.
    fn key(&mut self, code: KeyCode) -> Option<Request> {
        // The all-stop before anything else, whatever screen is open.
        if code == KeyCode::Char(' ') {
            self.confirm_quit = None;
            return self.update(Action::AllStop(true));
        }
        if self.confirm_quit.take().is_some() {
            if code == KeyCode::Char('y') {
                self.quit = true;
            } else {
                self.message = Some("not quitting: everything runs on".to_owned());
            }
            return None;
        }
        if code == KeyCode::Char('G') && self.all_stop && self.record.prompt.is_none() {
            return self.update(Action::AllStop(false));
        }
        let keyed = if self.record.prompt.is_some() {
            match code {
                KeyCode::Char(c) => Keyed::Act(RecordAction::PromptChar(c).into()),
                KeyCode::Backspace => Keyed::Act(RecordAction::PromptBackspace.into()),
                KeyCode::Enter => Keyed::Act(RecordAction::PromptConfirm.into()),
                KeyCode::Esc => Keyed::Act(RecordAction::PromptCancel.into()),
                _ => Keyed::Ignored,
            }
        } else if self.processes.has_keys() {
            match self.processes.key(code) {
                Keyed::Quit => Keyed::Quit,
                Keyed::Act(()) | Keyed::Done => Keyed::Done,
                Keyed::Ignored => Keyed::Ignored,
            }
        } else if self.v2x.open {
            match V2xView::key(code) {
                Keyed::Act(a) => Keyed::Act(a.into()),
                other => other.map_none(),
            }
        } else if self.lessons.is_some() {
            match lessons::key(code) {
                Keyed::Act(a) => Keyed::Act(a.into()),
                Keyed::Quit => Keyed::Quit,
                Keyed::Done => Keyed::Done,
                Keyed::Ignored => Keyed::Ignored,
            }
        } else {
            key_action(code).map_or(Keyed::Ignored, Keyed::Act)
        };
        match keyed {
            Keyed::Act(action) => self.update(action),
            Keyed::Quit => self.update(Action::AskQuit),
            Keyed::Done | Keyed::Ignored => None,
        }
    }

    /// With real cars on the lot (cars heard, no simulator's clock), what
    /// ending the console stops, for the operator to confirm; `None` when
    /// it can simply end (a simulated lot, or no car heard).
    #[must_use]
    pub fn what_quitting_stops(&self) -> Option<String> {
        if self.speed_factor.is_some() || self.cars.is_empty() {
            return None;
        }
        let running: Vec<&str> = self
            .processes
            .list
            .iter()
            .filter(|p| !p.ended())
            .map(|p| p.name.as_str())
            .collect();
        let stops = if running.is_empty() {
            "only the console stops (it started no node)".to_owned()
        } else {
            format!(
                "quitting stops {} (the nodes this console started: a car without its node has no driver)",
                running.join(", ")
            )
        };
        let cars: Vec<&str> = self.cars.keys().map(String::as_str).collect();
        Some(format!(
            "real cars on the lot ({}): {stops}. y quits, any other key keeps the console",
            cars.join(", ")
        ))
    }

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
            .list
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
}

/// A key (as crossterm reports it) as an action of the screen's.
#[must_use]
pub fn key_action(code: KeyCode) -> Option<Action> {
    Some(match code {
        KeyCode::Char('q') => Action::AskQuit,
        KeyCode::Esc => Action::Dismiss,
        KeyCode::Char('?') => Action::ToggleHelp,
        KeyCode::Tab => LightAction::NextField.into(),
        KeyCode::Char('+' | '=') | KeyCode::Up | KeyCode::Right => LightAction::Increase.into(),
        KeyCode::Char('-') | KeyCode::Down | KeyCode::Left => LightAction::Decrease.into(),
        KeyCode::Char(c) if c.is_ascii_digit() || c == '.' => LightAction::Digit(c).into(),
        KeyCode::Backspace => LightAction::Backspace.into(),
        KeyCode::Enter => LightAction::Submit.into(),
        KeyCode::Char('c') => RecordAction::SelectNextCar.into(),
        KeyCode::Char('r') => RecordAction::Toggle.into(),
        KeyCode::Char('R') => RecordAction::ResumeJournal.into(),
        KeyCode::Char('b') => RecordAction::Mark(Mark::Begin).into(),
        KeyCode::Char('e') => RecordAction::Mark(Mark::End).into(),
        KeyCode::Char('s') => RecordAction::Save.into(),
        KeyCode::Char('L') => LessonAction::Toggle.into(),
        KeyCode::Char('t') => Action::ToggleView,
        KeyCode::Char('p') => ProcessAction::Focus.into(),
        KeyCode::Char('v') => V2xAction::Toggle.into(),
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
