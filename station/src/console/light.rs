//! The light panel: the approaches as the SPaT tells them (kept as bands
//! for the diagrams, and predicted a cycle on), the light board's link,
//! and the operator's edit of the plan.

use std::collections::VecDeque;

use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use rsu::{LightState, Mode, PlanConfig, SignalPlan};

use super::style::{light_style, state_word};
use super::Request;

/// Seconds of the light's past kept (the time-space diagram's 60 s, and a
/// cycle before them to predict from).
pub const LIGHT_HISTORY_S: f64 = 180.0;

/// One approach's light.
#[derive(Debug, Clone, PartialEq)]
pub struct Approach {
    pub name: String,
    pub state: LightState,
    pub time_left_s: Option<f64>,
    /// The next state and how long it lasts, when the SPaT says.
    pub next: Option<(LightState, Option<f64>)>,
    /// The cars the RSU has in this approach's queue, in its order.
    pub queue: Vec<Queued>,
}

/// A car in an approach's queue, as the SPaT tells it.
#[derive(Debug, Clone, PartialEq)]
pub struct Queued {
    pub vehicle: String,
    pub lane: String,
    /// To the line, m, when the SPaT was sent.
    pub distance_m: f64,
    /// Its slot at the line, s after the SPaT was sent; `None`: no green
    /// in the RSU's horizon takes it.
    pub slot_in_s: Option<f64>,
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

/// What the light panel hears and the operator does to it.
#[derive(Debug, Clone, PartialEq)]
pub enum LightAction {
    NextField,
    Increase,
    Decrease,
    Digit(char),
    Backspace,
    /// Send the edit (checked here first, as the RSU would).
    Submit,
    /// The RSU answered a plan change.
    PlanAnswer {
        ok: bool,
        message: String,
    },
    /// The SPaT's cycle length and whether an edit waits for the next
    /// phase boundary.
    Plan {
        cycle_s: Option<f64>,
        pending: bool,
    },
    /// A SPaT's approaches.
    Lights(Vec<Approach>),
    /// The RSU's light board link.
    Board(Board),
}

/// The light panel's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    pub groups: Vec<String>,
    /// Per group, (since s, state) as the SPaT told, the last
    /// [`LIGHT_HISTORY_S`].
    pub bands: Vec<VecDeque<(f64, LightState)>>,
    /// When the last SPaT arrived (console time), s.
    pub heard_at_s: f64,
    pub cycle_s: Option<f64>,
    /// The RSU holds an accepted edit for the next phase boundary.
    pub pending: bool,
    /// The edit the RSU accepted last, shown while it is pending.
    pub sent: Option<(Mode, f64, f64)>,
    pub approaches: Vec<Approach>,
    /// The light board's link, once the RSU reports one.
    pub board: Option<Board>,
    pub edit: LightEdit,
}

impl Light {
    /// The light of a plan, nothing heard yet.
    #[must_use]
    pub fn new(plan: &PlanConfig) -> Self {
        Self {
            groups: plan.groups.clone(),
            bands: vec![VecDeque::new(); plan.groups.len()],
            heard_at_s: 0.0,
            cycle_s: None,
            pending: false,
            sent: None,
            approaches: Vec::new(),
            board: None,
            edit: LightEdit {
                field: Field::Green,
                mode: plan.mode,
                green_s: plan.green_s,
                red_s: plan.red_s,
                typing: None,
            },
        }
    }

    /// Apply an action at console time `now_s`; what to say goes to
    /// `message`, what to send is returned.
    pub fn update(
        &mut self,
        action: LightAction,
        now_s: f64,
        message: &mut Option<String>,
    ) -> Option<Request> {
        match action {
            LightAction::NextField => {
                self.commit_typing(message);
                self.edit.field = match self.edit.field {
                    Field::Mode => Field::Green,
                    Field::Green => Field::Red,
                    Field::Red => Field::Mode,
                };
            }
            LightAction::Increase => self.step(1.0),
            LightAction::Decrease => self.step(-1.0),
            LightAction::Digit(c) => {
                if self.edit.field != Field::Mode && (c.is_ascii_digit() || c == '.') {
                    self.edit.typing.get_or_insert_with(String::new).push(c);
                }
            }
            LightAction::Backspace => {
                if let Some(t) = &mut self.edit.typing {
                    t.pop();
                }
            }
            LightAction::Submit => return self.submit(message),
            LightAction::PlanAnswer { ok, message: m } => {
                if ok {
                    self.sent = Some((self.edit.mode, self.edit.green_s, self.edit.red_s));
                }
                *message = Some(if ok {
                    m
                } else {
                    format!("refused by the RSU: {m}")
                });
            }
            LightAction::Plan { cycle_s, pending } => {
                self.cycle_s = cycle_s;
                if self.pending && !pending {
                    self.sent = None;
                }
                self.pending = pending;
            }
            LightAction::Lights(l) => self.heard(l, now_s),
            LightAction::Board(b) => self.board = Some(b),
        }
        None
    }

    /// The approach of group `name`, as last heard.
    #[must_use]
    pub fn approach(&self, name: &str) -> Option<&Approach> {
        self.approaches.iter().find(|a| a.name == name)
    }

    /// Group `g`'s state now, as last heard.
    #[must_use]
    pub fn state(&self, g: usize) -> Option<LightState> {
        self.approach(self.groups.get(g)?).map(|a| a.state)
    }

    /// A SPaT's states: kept as bands for the diagrams.
    fn heard(&mut self, l: Vec<Approach>, now_s: f64) {
        for (g, name) in self.groups.iter().enumerate() {
            let Some(a) = l.iter().find(|a| &a.name == name) else {
                continue;
            };
            let bands = &mut self.bands[g];
            if bands.back().is_none_or(|&(_, s)| s != a.state) {
                bands.push_back((now_s, a.state));
            }
            while bands.len() > 1 && bands[1].0 < now_s - LIGHT_HISTORY_S {
                bands.pop_front();
            }
        }
        self.heard_at_s = now_s;
        self.approaches = l;
    }

    /// Group `g`'s state at console time `t_s` when it is `now_s`: heard
    /// (the past), told by the SPaT (now, the time left, the next state),
    /// or, beyond that, a fixed-time cycle earlier.
    #[must_use]
    pub fn state_at(&self, g: usize, t_s: f64, now_s: f64) -> Option<LightState> {
        self.state_at_depth(g, t_s, now_s, 0)
    }

    fn state_at_depth(&self, g: usize, t_s: f64, now_s: f64, depth: u8) -> Option<LightState> {
        let bands = self.bands.get(g)?;
        if t_s <= now_s {
            let i = bands.partition_point(|&(at, _)| at <= t_s);
            return bands.get(i.checked_sub(1)?).map(|&(_, s)| s);
        }
        let a = self.approach(self.groups.get(g)?)?;
        let left = a.time_left_s.map(|l| self.heard_at_s + l);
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
        self.state_at_depth(g, t_s - cycle, now_s, depth + 1)
    }

    fn commit_typing(&mut self, message: &mut Option<String>) {
        let Some(t) = self.edit.typing.take() else {
            return;
        };
        match t.parse::<f64>() {
            Ok(v) => match self.edit.field {
                Field::Green => self.edit.green_s = v,
                Field::Red => self.edit.red_s = v,
                Field::Mode => {}
            },
            Err(_) => *message = Some(format!("{t:?} is not a number of seconds")),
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
    fn submit(&mut self, message: &mut Option<String>) -> Option<Request> {
        self.commit_typing(message);
        let cfg = PlanConfig::fixed(
            self.groups.iter().cloned(),
            self.edit.mode,
            self.edit.green_s,
            self.edit.red_s,
        );
        if let Err(e) = SignalPlan::new(cfg) {
            *message = Some(format!("refused: {e}"));
            None
        } else {
            *message = Some("sent to the RSU; it takes effect at the next phase boundary".into());
            Some(Request::SetPlan {
                mode: self.edit.mode,
                green_s: self.edit.green_s,
                red_s: self.edit.red_s,
            })
        }
    }

    /// Group `g`'s cycle as a bar `width` cells wide: a cycle (or a
    /// minute) centred on now, the past as heard, the future as the SPaT
    /// tells; `┃` is now.
    #[must_use]
    pub fn timeline(&self, g: usize, width: usize, now_s: f64) -> Line<'static> {
        let span = self.cycle_s.unwrap_or(60.0).clamp(10.0, 240.0);
        let (t0, cell) = (now_s - span / 2.0, span / width.max(1) as f64);
        let mid = width / 2;
        let spans: Vec<Span<'static>> = (0..width)
            .map(|i| {
                if i == mid {
                    return Span::styled("┃", Style::new().fg(Color::White));
                }
                let t = t0 + (i as f64 + 0.5) * cell;
                match self.state_at(g, t, now_s) {
                    Some(st) => Span::styled(if i < mid { "▒" } else { "█" }, light_style(st)),
                    None => Span::styled("·", Style::new().fg(Color::DarkGray)),
                }
            })
            .collect();
        Line::from(spans)
    }

    /// Group `g`'s light over `[t0, t1]` as (from, to, colour) pieces,
    /// sampled every `step_s`.
    #[must_use]
    pub fn band_segments(
        &self,
        g: usize,
        (t0, t1): (f64, f64),
        step_s: f64,
        now_s: f64,
    ) -> Vec<(f64, f64, Color)> {
        let mut out: Vec<(f64, f64, Color)> = Vec::new();
        let step = step_s.max(0.05);
        let mut t = t0;
        while t < t1 {
            let b = (t + step).min(t1);
            if let Some(s) = self.state_at(g, 0.5 * (t + b), now_s) {
                let colour = light_style(s).fg.unwrap_or(Color::Gray);
                match out.last_mut() {
                    Some(last) if last.2 == colour && (last.1 - t).abs() < 1e-9 => last.1 = b,
                    _ => out.push((t, b, colour)),
                }
            }
            t = b;
        }
        out
    }

    /// The colour of group `g` now (grey when the SPaT is not heard).
    #[must_use]
    pub fn colour(&self, g: usize) -> Color {
        self.state(g).map_or(Color::DarkGray, |s| {
            light_style(s).fg.unwrap_or(Color::Gray)
        })
    }

    /// The panel's own lines for an `area`: each approach (state, time
    /// left, next, and its timeline when there is room), a pending edit,
    /// the board's link, and the edit's fields.
    #[must_use]
    pub fn lines(&self, area: Rect, now_s: f64) -> Vec<Line<'static>> {
        let mut lines = self.approach_lines(area, now_s);
        if lines.is_empty() {
            lines.push(Line::from("waiting for the SPaT…"));
        }
        if let (true, Some((mode, green, red))) = (self.pending, self.sent) {
            let at = self
                .approaches
                .iter()
                .filter_map(|a| a.time_left_s)
                .fold(f64::INFINITY, f64::min);
            let when = if at.is_finite() {
                format!(" in {:.1}s", (at - (now_s - self.heard_at_s)).max(0.0))
            } else {
                String::new()
            };
            lines.push(Line::from(Span::styled(
                format!("pending {mode} {green}/{red}s{when}"),
                Style::new().fg(Color::Cyan),
            )));
        }
        if let Some(b) = &self.board {
            lines.push(board_line(b));
        }
        let field = |f: Field, value: String| {
            let selected = self.edit.field == f;
            let shown = if selected {
                self.edit
                    .typing
                    .clone()
                    .map_or(value.clone(), |t| format!("{t}_"))
            } else {
                value
            };
            let style = if selected {
                Style::new().add_modifier(Modifier::REVERSED)
            } else {
                Style::new()
            };
            Span::styled(shown, style)
        };
        lines.push(Line::from(vec![
            Span::raw("edit "),
            field(Field::Mode, self.edit.mode.to_string()),
            Span::raw(" green "),
            field(Field::Green, format!("{} s", self.edit.green_s)),
            Span::raw(" red "),
            field(Field::Red, format!("{} s", self.edit.red_s)),
        ]));
        lines
    }

    /// Each approach: its state, time left and next state, and its
    /// timeline when the panel has room.
    fn approach_lines(&self, area: Rect, now_s: f64) -> Vec<Line<'static>> {
        let width = usize::from(area.width.saturating_sub(2));
        let rows = usize::from(area.height.saturating_sub(2));
        // A bar under each approach when there is room for them and the
        // lines below.
        let bars = rows >= 2 * self.groups.len() + 4;
        let mut lines: Vec<Line<'static>> = Vec::new();
        for (g, name) in self.groups.iter().enumerate() {
            let Some(a) = self.approach(name) else {
                continue;
            };
            let mut head = vec![
                Span::raw(format!("{} ", a.name)),
                Span::styled(state_word(a.state), light_style(a.state)),
                Span::raw(
                    a.time_left_s
                        .map_or_else(|| " holds".into(), |t| format!(" {t:.1}s")),
                ),
            ];
            if let Some((next, d)) = a.next {
                head.push(Span::raw("→"));
                head.push(Span::styled(state_word(next), light_style(next)));
                if let Some(d) = d {
                    head.push(Span::raw(format!(" {d:.0}s")));
                }
            }
            lines.push(Line::from(head));
            if bars {
                lines.push(self.timeline(g, width, now_s));
            }
        }
        lines
    }
}

/// The light board's link, short enough for the 80-column panel (the
/// transport is in the RSU's log and its `~light_link` topic).
fn board_line(b: &Board) -> Line<'static> {
    let age = b
        .last_frame_age_s
        .map_or_else(String::new, |a| format!(", frame {a:.1} s ago"));
    let (text, colour) = if b.fallback {
        (format!("board {}: flashing yellow", b.state), Color::Yellow)
    } else {
        (format!("board {}{age}", b.state), Color::Green)
    };
    Line::from(Span::styled(text, Style::new().fg(colour)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::console::fixtures::{crosswalk_at, plan};

    /// The panel alone, drawn as the console draws it.
    fn panel(light: &Light, now_s: f64, w: u16, h: u16) -> String {
        let backend = ratatui::backend::TestBackend::new(w, h);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| {
            let lines = light.lines(f.area(), now_s);
            f.render_widget(
                ratatui::widgets::Paragraph::new(lines)
                    .block(ratatui::widgets::Block::bordered().title(" light ")),
                f.area(),
            );
        })
        .expect("draw");
        crate::console::fixtures::text(t.backend())
    }

    #[test]
    fn the_panel_tells_each_approach_and_predicts_a_cycle_on() {
        let mut light = Light::new(&plan());
        let mut said = None;
        for k in 0..=120 {
            let t = f64::from(k) * 0.5;
            light.update(LightAction::Lights(crosswalk_at(t)), t, &mut said);
        }
        light.update(
            LightAction::Plan {
                cycle_s: Some(50.0),
                pending: false,
            },
            60.0,
            &mut said,
        );
        assert_eq!(said, None);
        // Heard: green, then red from 25 s; told: green until 75 s, then
        // red for 25 s; beyond, a cycle earlier (110 s as 60 s was).
        assert_eq!(light.state_at(0, 20.0, 60.0), Some(LightState::Green));
        assert_eq!(light.state_at(0, 30.0, 60.0), Some(LightState::Red));
        assert_eq!(light.state_at(0, 70.0, 60.0), Some(LightState::Green));
        assert_eq!(light.state_at(0, 80.0, 60.0), Some(LightState::Red));
        assert_eq!(light.state_at(0, 110.0, 60.0), Some(LightState::Green));
        insta::assert_snapshot!(panel(&light, 60.0, 44, 12));
    }

    #[test]
    fn an_edit_is_typed_checked_and_sent() {
        let mut light = Light::new(&plan());
        let mut said = None;
        for a in [LightAction::Digit('3'), LightAction::Digit('0')] {
            light.update(a, 0.0, &mut said);
        }
        let sent = light.update(LightAction::Submit, 0.0, &mut said);
        assert_eq!(
            sent,
            Some(Request::SetPlan {
                mode: Mode::Crosswalk,
                green_s: 30.0,
                red_s: 25.0
            })
        );
        light.update(LightAction::Digit('0'), 0.0, &mut said);
        assert_eq!(light.update(LightAction::Submit, 0.0, &mut said), None);
        assert!(said.is_some_and(|m| m.starts_with("refused: ")));
    }
}
