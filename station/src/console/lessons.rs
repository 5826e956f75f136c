//! The lessons screen: the catalogue with the student's progress, the
//! selected lesson run, and its outcome.

use ratatui::crossterm::event::KeyCode;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph};
use ratatui::Frame;

use super::{Keyed, Request};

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

/// An action of the lessons screen on `screen` (`None`: closed).
pub fn update(screen: &mut Option<LessonsView>, action: LessonAction) -> Option<Request> {
    match action {
        LessonAction::Toggle => {
            if screen.take().is_none() {
                *screen = Some(LessonsView::default());
                return Some(Request::LoadLessons);
            }
        }
        LessonAction::Up => {
            if let Some(v) = screen {
                v.selected = v.selected.saturating_sub(1);
            }
        }
        LessonAction::Down => {
            if let Some(v) = screen {
                v.selected = (v.selected + 1).min(v.rows.len().saturating_sub(1));
            }
        }
        LessonAction::Run => {
            let v = screen.as_mut()?;
            if v.running.is_some() {
                return None;
            }
            let n = v.rows.get(v.selected)?.number;
            v.running = Some(n);
            return Some(Request::RunLesson(n));
        }
        LessonAction::Loaded(rows) => {
            if let Some(v) = screen {
                v.selected = v.selected.min(rows.len().saturating_sub(1));
                v.rows = rows;
            }
        }
        LessonAction::Done {
            number,
            passed,
            summary,
        } => {
            if let Some(v) = screen {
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

/// What a key means on the open screen.
#[must_use]
pub fn key(code: KeyCode) -> Keyed<LessonAction> {
    Keyed::Act(match code {
        KeyCode::Up | KeyCode::Char('k') => LessonAction::Up,
        KeyCode::Down | KeyCode::Char('j') => LessonAction::Down,
        KeyCode::Enter => LessonAction::Run,
        KeyCode::Esc | KeyCode::Char('L') => LessonAction::Toggle,
        KeyCode::Char('q') => return Keyed::Quit,
        _ => return Keyed::Ignored,
    })
}

impl LessonsView {
    /// The screen over the middle of `area`.
    pub fn draw(&self, frame: &mut Frame<'_>, area: Rect) {
        let w = area.width.min(72);
        let h = u16::try_from(self.rows.len() + 6)
            .unwrap_or(18)
            .min(area.height);
        let popup = Rect::new(
            area.x + (area.width - w) / 2,
            area.y + (area.height - h) / 2,
            w,
            h,
        );
        let mut lines: Vec<Line<'_>> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let style = match r.state.as_str() {
                    "passed" => Style::new().fg(Color::Green),
                    "working" => Style::new().fg(Color::Yellow),
                    _ => Style::new(),
                };
                let style = if i == self.selected {
                    style.add_modifier(Modifier::REVERSED)
                } else {
                    style
                };
                Line::from(Span::styled(
                    format!(
                        "{:>2} {:<44} {:>3} min {:<7}{}",
                        r.number,
                        r.title.chars().take(44).collect::<String>(),
                        r.minutes,
                        r.state,
                        if r.driving { " sim" } else { "" }
                    ),
                    style,
                ))
            })
            .collect();
        lines.push(Line::from(""));
        lines.push(Line::from(match (self.running, &self.last) {
            (Some(n), _) => format!("running lesson {n} ..."),
            (None, Some(last)) => last.clone(),
            (None, None) => {
                "↑/↓ pick, enter runs it (a sim lesson: its scenarios), L closes, space ALL-STOP"
                    .to_owned()
            }
        }));
        frame.render_widget(Clear, popup);
        frame.render_widget(
            Paragraph::new(lines)
                .wrap(ratatui::widgets::Wrap { trim: false })
                .block(Block::bordered().title(" lessons ")),
            popup,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(number: u8, state: &str, driving: bool) -> LessonRow {
        LessonRow {
            number,
            title: format!("lesson {number}"),
            minutes: 20,
            state: state.into(),
            driving,
        }
    }

    #[test]
    fn the_screen_opens_loads_picks_runs_once_and_tells_the_outcome() {
        let mut screen = None;
        assert_eq!(
            update(&mut screen, LessonAction::Toggle),
            Some(Request::LoadLessons)
        );
        let rows = vec![row(1, "passed", false), row(2, "working", true)];
        update(&mut screen, LessonAction::Loaded(rows));
        update(&mut screen, LessonAction::Down);
        update(&mut screen, LessonAction::Down);
        assert_eq!(
            update(&mut screen, LessonAction::Run),
            Some(Request::RunLesson(2))
        );
        assert_eq!(
            update(&mut screen, LessonAction::Run),
            None,
            "one at a time"
        );
        let done = LessonAction::Done {
            number: 2,
            passed: true,
            summary: "3 of 3 scenarios".into(),
        };
        assert_eq!(update(&mut screen, done), Some(Request::LoadLessons));
        let v = screen.clone().expect("open");
        let backend = ratatui::backend::TestBackend::new(76, 9);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| v.draw(f, f.area())).expect("draw");
        insta::assert_snapshot!(crate::console::fixtures::text(t.backend()));
        update(&mut screen, LessonAction::Toggle);
        assert_eq!(screen, None);
        assert_eq!(key(KeyCode::Char('q')), Keyed::Quit);
        assert_eq!(key(KeyCode::Char('x')), Keyed::Ignored);
    }
}
