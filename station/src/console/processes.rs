//! The supervised processes: their table (picked with `p`), each one's
//! last lines in a log view over the screen, and the notice of the last
//! one that ended (its summary, when the simulator wrote one).

use std::collections::{BTreeMap, VecDeque};

use ratatui::crossterm::event::KeyCode;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Row, Table};
use ratatui::Frame;

use super::Keyed;

/// Lines of a process's output the console keeps.
pub const LOG_LINES: usize = 500;

/// A process's cell in the compact table, characters.
const PROCESS_CELL: usize = 26;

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

/// A process's log, open over the screen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogView {
    pub process: String,
    /// Lines scrolled up from the end.
    pub scroll: usize,
}

/// What the processes hear and the operator does to them.
#[derive(Debug, Clone, PartialEq)]
pub enum ProcessAction {
    /// The table, as the supervisor folds its events.
    Table(Vec<Process>),
    /// A line a process wrote.
    Line { name: String, line: String },
    /// Move between the light and the process table (whose `enter` opens
    /// the selected process's log).
    Focus,
}

/// The processes' side of the console.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Processes {
    pub list: Vec<Process>,
    /// The table has the keys (↑/↓ pick, enter opens the log).
    pub focus: bool,
    pub selected: usize,
    pub log: Option<LogView>,
    /// The last [`LOG_LINES`] of each process's output.
    pub logs: BTreeMap<String, VecDeque<String>>,
    /// The last process that ended, how, and its last words (the header
    /// says it, not only the table).
    pub ended: Option<String>,
}

impl Processes {
    pub fn update(&mut self, action: ProcessAction) {
        match action {
            ProcessAction::Table(p) => {
                self.selected = self.selected.min(p.len().saturating_sub(1));
                for now in &p {
                    let was = self.list.iter().find(|q| q.name == now.name);
                    if now.ended() && !was.is_some_and(Process::ended) {
                        self.ended = Some(self.ended_notice(now));
                    }
                }
                self.list = p;
            }
            ProcessAction::Line { name, line } => {
                let summary = line.starts_with('{');
                let log = self.logs.entry(name.clone()).or_default();
                log.push_back(line);
                while log.len() > LOG_LINES {
                    log.pop_front();
                }
                // A summary that comes after its process's end is said too.
                if let Some(p) = self.list.iter().find(|p| p.name == name && p.ended()) {
                    if summary {
                        self.ended = Some(self.ended_notice(p));
                    }
                }
            }
            ProcessAction::Focus => self.focus = !self.focus,
        }
    }

    /// Whether the table or a log has the keys.
    #[must_use]
    pub fn has_keys(&self) -> bool {
        self.focus || self.log.is_some()
    }

    /// A key while the table or a log has them.
    pub fn key(&mut self, code: KeyCode) -> Keyed<()> {
        if let Some(log) = &mut self.log {
            let len = self.logs.get(&log.process).map_or(0, VecDeque::len);
            match code {
                KeyCode::Up | KeyCode::Char('k') => log.scroll = (log.scroll + 1).min(len),
                KeyCode::Down | KeyCode::Char('j') => log.scroll = log.scroll.saturating_sub(1),
                KeyCode::PageUp => log.scroll = (log.scroll + 10).min(len),
                KeyCode::PageDown => log.scroll = log.scroll.saturating_sub(10),
                KeyCode::Home => log.scroll = len,
                KeyCode::End => log.scroll = 0,
                KeyCode::Esc | KeyCode::Enter | KeyCode::Char('l') => self.log = None,
                KeyCode::Char('q') => return Keyed::Quit,
                _ => return Keyed::Ignored,
            }
            return Keyed::Done;
        }
        match code {
            KeyCode::Up | KeyCode::Char('k') | KeyCode::Left => {
                self.selected = self.selected.saturating_sub(1);
            }
            KeyCode::Down | KeyCode::Char('j') | KeyCode::Right => {
                self.selected = (self.selected + 1).min(self.list.len().saturating_sub(1));
            }
            KeyCode::Enter | KeyCode::Char('l') => {
                if let Some(p) = self.list.get(self.selected) {
                    self.log = Some(LogView {
                        process: p.name.clone(),
                        scroll: 0,
                    });
                }
            }
            KeyCode::Esc | KeyCode::Char('p') => self.focus = false,
            KeyCode::Char('q') => return Keyed::Quit,
            _ => return Keyed::Ignored,
        }
        Keyed::Done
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

    /// Cells per row of the compact table, at this width.
    fn columns(width: u16) -> usize {
        (usize::from(width.saturating_sub(2)) / PROCESS_CELL).max(1)
    }

    /// Rows the table takes: one per process when the screen is tall, else
    /// cells side by side so that every child shows.
    #[must_use]
    pub fn rows(&self, width: u16, height: u16) -> u16 {
        let n = self.list.len().max(1);
        let rows = if height >= 36 {
            n.min(10)
        } else {
            // Side by side; a long list scrolls (with the picked one).
            n.div_ceil(Self::columns(width)).min(4)
        };
        u16::try_from(rows).unwrap_or(4)
    }

    /// A process's style: green running, red and bold in trouble, grey
    /// otherwise; reversed when picked.
    fn style(&self, i: usize, p: &Process) -> Style {
        let s = if p.state.starts_with("running") {
            Style::new().fg(Color::Green)
        } else if p.trouble() {
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
        } else {
            Style::new().fg(Color::Gray)
        };
        if self.focus && i == self.selected {
            s.add_modifier(Modifier::REVERSED)
        } else {
            s
        }
    }

    /// The table in `area`: a row each when there is room, else compact
    /// cells that scroll with the picked one.
    pub fn draw(&self, frame: &mut Frame<'_>, area: Rect) {
        let title = if self.focus {
            " processes (↑/↓ pick, enter opens the log, esc leaves, space ALL-STOP) "
        } else {
            " processes (p picks one, enter opens its log) "
        };
        let block = Block::bordered().title(title);
        let tall = usize::from(area.height.saturating_sub(2)) >= self.list.len();
        if tall && area.width >= 100 {
            let rows = self.list.iter().enumerate().map(|(i, p)| {
                Row::new(vec![
                    Span::styled(p.name.clone(), self.style(i, p)),
                    Span::styled(format!("{}{}", p.state, restarts(p)), self.style(i, p)),
                    Span::raw(p.last_line.clone()),
                ])
            });
            let widths = [
                Constraint::Length(8),
                Constraint::Length(24),
                Constraint::Min(10),
            ];
            frame.render_widget(Table::new(rows, widths).block(block), area);
        } else {
            self.draw_cells(frame, area, block);
        }
    }

    /// The compact table: cells side by side, the picked one's row in view.
    fn draw_cells(&self, frame: &mut Frame<'_>, area: Rect, block: Block<'_>) {
        let per_row = Self::columns(area.width);
        let total = self.list.len().div_ceil(per_row);
        let visible = usize::from(area.height.saturating_sub(2)).max(1);
        let first = (self.selected / per_row + 1)
            .saturating_sub(visible)
            .min(total.saturating_sub(visible));
        let block = if total > visible {
            block.title_bottom(format!(
                " rows {}-{} of {total} ",
                first + 1,
                (first + visible).min(total)
            ))
        } else {
            block
        };
        let cell = |(i, p): &(usize, &Process)| {
            let text: String = format!("{} {}{}", p.name, compact_state(&p.state), restarts(p))
                .chars()
                .take(PROCESS_CELL - 1)
                .collect();
            Span::styled(format!("{text:<PROCESS_CELL$}"), self.style(*i, p))
        };
        let lines: Vec<Line<'_>> = self
            .list
            .iter()
            .enumerate()
            .collect::<Vec<_>>()
            .chunks(per_row)
            .skip(first)
            .take(visible)
            .map(|row| Line::from(row.iter().map(cell).collect::<Vec<_>>()))
            .collect();
        frame.render_widget(Paragraph::new(lines).block(block), area);
    }

    /// The open log over `area`, scrollable.
    pub fn draw_log(&self, frame: &mut Frame<'_>, area: Rect) {
        let Some(log) = &self.log else {
            return;
        };
        let popup = Rect::new(
            area.x + 1,
            area.y + 1,
            area.width.saturating_sub(2),
            area.height.saturating_sub(2),
        );
        let empty = VecDeque::new();
        let lines = self.logs.get(&log.process).unwrap_or(&empty);
        let h = usize::from(popup.height.saturating_sub(2));
        let end = lines.len().saturating_sub(log.scroll);
        let start = end.saturating_sub(h);
        let shown: Vec<Line<'_>> = lines
            .range(start..end)
            .map(|l| Line::from(l.as_str()))
            .collect();
        let state = self
            .list
            .iter()
            .find(|p| p.name == log.process)
            .map_or_else(String::new, |p| format!(", {}", p.state));
        let title = format!(
            " log of {}{state}: lines {}-{} of {} (↑/↓ PgUp/PgDn scroll, esc closes, space ALL-STOP) ",
            log.process,
            start + usize::from(end > start),
            end,
            lines.len()
        );
        frame.render_widget(Clear, popup);
        frame.render_widget(
            Paragraph::new(shown).block(Block::bordered().title(title)),
            popup,
        );
    }
}

/// A process's restarts, when it has any (" ↻2").
fn restarts(p: &Process) -> String {
    if p.restarts > 0 {
        format!(" ↻{}", p.restarts)
    } else {
        String::new()
    }
}

/// A state short enough for a compact cell ("running (pid 42)" → "running").
fn compact_state(s: &str) -> &str {
    s.split(" (pid").next().unwrap_or(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn process(name: &str, state: &str, restarts: u32) -> Process {
        Process {
            name: name.into(),
            state: state.into(),
            last_line: format!("{name} says hello"),
            restarts,
            clock_offset_s: None,
        }
    }

    fn drawn(p: &Processes, w: u16, h: u16) -> String {
        let backend = ratatui::backend::TestBackend::new(w, h);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| {
            p.draw(f, f.area());
            p.draw_log(f, f.area());
        })
        .expect("draw");
        crate::console::fixtures::text(t.backend())
    }

    #[test]
    fn the_table_is_picked_a_log_opened_scrolled_and_an_end_told() {
        let mut p = Processes::default();
        p.update(ProcessAction::Table(vec![
            process("rsu", "running (pid 7)", 0),
            process("car1", "running (pid 8)", 1),
        ]));
        for k in 0..30 {
            let (name, line) = ("car1".into(), format!("line {k}"));
            p.update(ProcessAction::Line { name, line });
        }
        insta::assert_snapshot!("processes_compact", drawn(&p, 60, 4));
        p.update(ProcessAction::Focus);
        assert!(p.has_keys());
        assert_eq!(p.key(KeyCode::Down), Keyed::Done);
        assert_eq!(p.key(KeyCode::Enter), Keyed::Done);
        assert_eq!(p.key(KeyCode::PageUp), Keyed::Done);
        assert_eq!(p.log.as_ref().map(|l| l.scroll), Some(10));
        insta::assert_snapshot!("processes_log", drawn(&p, 60, 8));
        assert_eq!(p.key(KeyCode::Esc), Keyed::Done);
        assert_eq!(p.key(KeyCode::Char('q')), Keyed::Quit);
        assert_eq!(p.ended, None);
        p.update(ProcessAction::Table(vec![
            process("rsu", "running (pid 7)", 0),
            process("car1", "exited 0", 1),
        ]));
        assert_eq!(p.ended.as_deref(), Some("car1 exited 0: car1 says hello"));
    }
}
