//! Recording a lane: the car picked, the lane name typed, the recorder
//! taking the car's fixes at the course's spacing, the zone's marks, a
//! journal found at start-up and resumed, and the course saved.

use std::collections::BTreeMap;

use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use waypoints::record::{Mark, Outcome, Recorder, RecorderConfig};
use waypoints::LatLon;

use super::{Car, Request};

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

/// What the operator does to a recording, and what it hears.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordAction {
    /// Pick the next car.
    SelectNextCar,
    /// Start recording the selected car (asks for the lane's name first),
    /// or pause / resume the recording in progress.
    Toggle,
    /// Typing the lane's name: a character, a backspace, enter, escape.
    PromptChar(char),
    PromptBackspace,
    PromptConfirm,
    PromptCancel,
    /// Mark the crossing zone's begin / end at the recorded car's position.
    Mark(Mark),
    /// Save the recording as a course file.
    Save,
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
}

/// The recording side of the console.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record {
    /// The car picked for recording (index into the cars, by name).
    pub selected: usize,
    pub recording: Option<Recording>,
    /// The lane name being typed, before a recording starts.
    pub prompt: Option<LanePrompt>,
    /// A journal found at start-up, waiting to be resumed.
    pub journal_found: Option<String>,
    /// How recordings take waypoints (spacing etc.).
    pub config: RecorderConfig,
}

impl Record {
    /// The car picked for recording.
    #[must_use]
    pub fn selected_car<'a>(&self, cars: &'a BTreeMap<String, Car>) -> Option<&'a String> {
        cars.keys().nth(self.selected)
    }

    /// Apply an action; what to say goes to `message`, what to send (to the
    /// journal) is returned.
    pub fn update(
        &mut self,
        action: RecordAction,
        cars: &BTreeMap<String, Car>,
        message: &mut Option<String>,
    ) -> Option<Request> {
        match action {
            RecordAction::SelectNextCar => self.selected = (self.selected + 1) % cars.len().max(1),
            RecordAction::Toggle => self.toggle(cars, message),
            RecordAction::PromptChar(c) => {
                if let Some(p) = &mut self.prompt {
                    // A lane name becomes a file name: no path separators.
                    if c.is_alphanumeric() || matches!(c, '-' | '_') {
                        p.lane.push(c);
                    }
                }
            }
            RecordAction::PromptBackspace => {
                if let Some(p) = &mut self.prompt {
                    p.lane.pop();
                }
            }
            RecordAction::PromptConfirm => return self.start(message),
            RecordAction::PromptCancel => {
                if self.prompt.take().is_some() {
                    *message = Some("recording not started".into());
                }
            }
            RecordAction::Mark(which) => {
                let r = self.recording.as_mut()?;
                let p = r.recorder.position()?;
                r.recorder.mark(which, p);
                return Some(Request::JournalMark(which, p));
            }
            RecordAction::Save => return self.save(message),
            RecordAction::Gps { car, t_s, fix } => {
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
            RecordAction::JournalFound(path) => {
                *message = Some(format!(
                    "found a recording journal {path}: press R to resume it"
                ));
                self.journal_found = Some(path);
            }
            RecordAction::ResumeJournal => {
                return self.journal_found.take().map(|path| Request::Resume {
                    path,
                    config: self.config,
                });
            }
            RecordAction::Resumed { car, recorder } => {
                self.resumed(car, *recorder, cars, message);
            }
        }
        None
    }

    /// A status from `car` on `lane`: a resumed recording whose car was
    /// not yet known takes the first car seen on its lane.
    pub fn heard(&mut self, car: &str, lane: &str) {
        if let Some(r) = self
            .recording
            .as_mut()
            .filter(|r| r.car.is_empty() && r.recorder.lane == lane)
        {
            car.clone_into(&mut r.car);
        }
    }

    /// `r`: pause or resume a recording, or ask for a new one's lane name
    /// (the selected car's lane to start with).
    fn toggle(&mut self, cars: &BTreeMap<String, Car>, message: &mut Option<String>) {
        if let Some(r) = &mut self.recording {
            r.paused = !r.paused;
            *message = Some(if r.paused {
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
        let Some((car, c)) = cars.iter().nth(self.selected) else {
            *message = Some("no car to record yet".into());
            return;
        };
        let lane = if c.lane.is_empty() {
            car.clone()
        } else {
            c.lane.clone()
        };
        self.prompt = Some(LanePrompt {
            car: car.clone(),
            lane,
        });
    }

    /// Enter on the lane name: start recording.
    fn start(&mut self, message: &mut Option<String>) -> Option<Request> {
        let p = self.prompt.take()?;
        if p.lane.is_empty() {
            *message = Some("a lane needs a name: recording not started".into());
            return None;
        }
        *message = Some(format!("recording {} as lane {:?}", p.car, p.lane));
        self.recording = Some(Recording {
            car: p.car,
            recorder: Recorder::new(&p.lane, self.config),
            paused: false,
        });
        Some(Request::StartJournal { lane: p.lane })
    }

    fn save(&mut self, message: &mut Option<String>) -> Option<Request> {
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
                *message = Some(format!("not saved: {}", waypoints::validate::describe(&p)));
                None
            }
        }
    }

    fn resumed(
        &mut self,
        car: String,
        recorder: Recorder,
        cars: &BTreeMap<String, Car>,
        message: &mut Option<String>,
    ) {
        // The journal knows the lane, not the car: the car on it.
        let car = if car.is_empty() {
            cars.iter()
                .find(|(_, c)| c.lane == recorder.lane)
                .map(|(n, _)| n.clone())
                .or_else(|| self.selected_car(cars).cloned())
                .unwrap_or_default()
        } else {
            car
        };
        *message = Some(format!(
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

    /// The recording's line under the light panel: the lane name being
    /// typed, the recording's count and spacing, or the car picked.
    #[must_use]
    pub fn line(&self, cars: &BTreeMap<String, Car>) -> Option<Line<'static>> {
        if let Some(p) = &self.prompt {
            return Some(Line::from(Span::styled(
                format!(
                    "lane name for {}: {}_ (enter records, esc cancels, space ALL-STOP)",
                    p.car, p.lane
                ),
                Style::new().fg(Color::Cyan),
            )));
        }
        if let Some(r) = &self.recording {
            let s = r.recorder.spacing();
            return Some(Line::from(Span::styled(
                format!(
                    "{} {} {:?}: {} pts{}{}",
                    if r.paused { "PAUSED" } else { "REC" },
                    r.car,
                    r.recorder.lane,
                    r.recorder.points().len(),
                    s.map_or_else(String::new, |s| format!(
                        ", {:.1}/{:.1}/{:.1} m",
                        s.min_m, s.median_m, s.max_m
                    )),
                    match r.recorder.marks() {
                        (Some(_), Some(_)) => ", zone marked",
                        (Some(_), None) => ", begin marked",
                        _ => "",
                    }
                ),
                Style::new().fg(Color::Red),
            )));
        }
        self.selected_car(cars)
            .map(|car| Line::from(format!("car: {car} (c picks, r records)")))
    }

    /// The points recorded so far, in the course's plane (the map's red
    /// trace).
    #[must_use]
    pub fn trace(&self, frame: &waypoints::LocalFrame) -> Vec<(f64, f64)> {
        self.recording.as_ref().map_or_else(Vec::new, |r| {
            r.recorder
                .points()
                .iter()
                .map(|&p| {
                    let q = frame.to_local(p);
                    (q.east_m, q.north_m)
                })
                .collect()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cars() -> BTreeMap<String, Car> {
        [("car1", "northbound"), ("car2", "southbound")]
            .into_iter()
            .map(|(n, l)| {
                (
                    n.to_owned(),
                    Car {
                        lane: l.into(),
                        ..Car::default()
                    },
                )
            })
            .collect()
    }

    fn line(r: &Record, cars: &BTreeMap<String, Car>) -> String {
        r.line(cars)
            .map(|l| l.spans.iter().map(|s| s.content.as_ref()).collect())
            .unwrap_or_default()
    }

    #[test]
    fn a_lane_is_named_recorded_paused_and_its_line_says_so() {
        let (cars, mut r, mut said) = (cars(), Record::default(), None);
        assert_eq!(line(&r, &cars), "car: car1 (c picks, r records)");
        r.update(RecordAction::SelectNextCar, &cars, &mut said);
        r.update(RecordAction::Toggle, &cars, &mut said);
        assert_eq!(
            line(&r, &cars),
            "lane name for car2: southbound_ (enter records, esc cancels, space ALL-STOP)"
        );
        let sent = r.update(RecordAction::PromptConfirm, &cars, &mut said);
        assert_eq!(
            sent,
            Some(Request::StartJournal {
                lane: "southbound".into()
            })
        );
        let frame = waypoints::LocalFrame::new(waypoints::builtin::campus_lot().origin_deg);
        // 4 m apart, 2 m/s: each a waypoint.
        for k in 0..4 {
            let fix = frame.to_geo(waypoints::Enu::new(0.0, f64::from(k) * 4.0));
            let car = "car2".into();
            let t_s = f64::from(k) * 2.0;
            r.update(RecordAction::Gps { car, t_s, fix }, &cars, &mut said);
        }
        r.update(RecordAction::Toggle, &cars, &mut said);
        insta::assert_snapshot!(line(&r, &cars));
        let fix = frame.to_geo(waypoints::Enu::new(0.0, 20.0));
        let (car, t_s) = ("car2".into(), 9.0);
        let paused = r.update(RecordAction::Gps { car, t_s, fix }, &cars, &mut said);
        assert_eq!(paused, None, "paused: no point taken");
    }
}
