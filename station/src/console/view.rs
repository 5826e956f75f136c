//! Drawing the whole screen: `&self`, no I/O. The layout, the header,
//! the light panel with the recording's line and the message, the
//! footer and the help; each component draws its own part.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph};
use ratatui::Frame;

use super::map::{MainView, Map};
use super::{cars, App};

/// The key bindings (shown in the footer and the help).
pub const KEYS: [(&str, &str); 13] = [
    ("space", "ALL-STOP (G releases)"),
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
    ("v", "V2X broadcast"),
];

impl App {
    /// Draw the whole screen (and the help over it when asked).
    pub fn draw(&self, frame: &mut Frame<'_>) {
        let area = frame.area();
        let procs_h = self.processes.rows(area.width, area.height) + 2;
        let [title, top, cars, chart, procs, footer] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Min(8),
            Constraint::Length(
                u16::try_from(self.cars.len().max(1) + 3)
                    .unwrap_or(5)
                    .min(if area.height >= 40 { 12 } else { 8 }),
            ),
            // Small screens: the chart keeps two rows of plot, the light
            // panel the rest.
            if area.height < 30 {
                Constraint::Length(4)
            } else {
                Constraint::Min(6)
            },
            Constraint::Length(procs_h),
            Constraint::Length(1),
        ])
        .areas(area);
        frame.render_widget(Paragraph::new(self.header()), title);
        let scene = self.scene();
        // Wide: the map, the time-space diagram and the light side by
        // side; narrow: `t` switches the first panel.
        if area.width >= 110 {
            let [map, space, light] = Layout::horizontal([
                Constraint::Percentage(28),
                Constraint::Percentage(32),
                Constraint::Percentage(40),
            ])
            .areas(top);
            self.map.draw_map(frame, map, scene, &self.trace());
            Map::draw_time_space(frame, space, scene);
            self.draw_light(frame, light);
        } else {
            let [main, light] =
                Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                    .areas(top);
            match self.map.view {
                MainView::Map => self.map.draw_map(frame, main, scene, &self.trace()),
                MainView::TimeSpace => Map::draw_time_space(frame, main, scene),
            }
            self.draw_light(frame, light);
        }
        let selected = self.selected_car();
        let real_lot = self.speed_factor.is_none();
        cars::draw_table(frame, cars, &self.cars, selected, real_lot, self.all_stop);
        cars::draw_chart(frame, chart, &self.cars, selected, self.now_s);
        self.processes.draw(frame, procs);
        let keys: Vec<String> = KEYS.iter().map(|(k, what)| format!("{k} {what}")).collect();
        frame.render_widget(
            Paragraph::new(keys.join(" · ")).style(Style::new().fg(Color::DarkGray)),
            footer,
        );
        if self.show_help {
            draw_help(frame, area);
        }
        if let Some(v) = &self.lessons {
            v.draw(frame, area);
        }
        self.v2x.draw(frame, area, self.now_s);
        self.processes.draw_log(frame, area);
        self.draw_over_all(frame, area);
    }

    /// Over every screen: the quit question, and the all-stop's bar.
    fn draw_over_all(&self, frame: &mut Frame<'_>, area: Rect) {
        if let Some(asked) = &self.confirm_quit {
            // What stops now (the processes may have changed since `q`).
            let what = self.what_quitting_stops();
            draw_confirm(frame, area, what.as_deref().unwrap_or(asked));
        }
        // Over every screen's last line while it holds.
        if self.all_stop && area.height > 0 {
            let last = Rect::new(area.x, area.y + area.height - 1, area.width, 1);
            frame.render_widget(
                Paragraph::new(" ALL-STOP: every car holds, the light is all-red · G releases")
                    .style(
                        Style::new()
                            .fg(Color::White)
                            .bg(Color::Red)
                            .add_modifier(Modifier::BOLD),
                    ),
                last,
            );
        }
    }

    /// The header: the scenario, the console's clock, a simulated lot's
    /// clock and speed, the last process that ended, a clock warning.
    fn header(&self) -> Line<'static> {
        let mut header = vec![
            Span::styled(
                " intersection-station ",
                Style::new().add_modifier(Modifier::BOLD),
            ),
            Span::raw(format!(
                "scenario {}  t = {:.1} s",
                self.scenario, self.now_s
            )),
        ];
        if let Some(k) = self.speed_factor {
            // At 1× the world stamps with the wall clock: no sim time.
            header.push(Span::raw(
                match self.sim_t_s.filter(|_| (k - 1.0).abs() > 1e-9) {
                    Some(t) => format!("  sim {t:.1} s at {k}×"),
                    None => format!("  sim at {k}×"),
                },
            ));
        }
        if let Some(e) = &self.processes.ended {
            header.push(Span::styled(
                format!("  {e}"),
                Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
            ));
        }
        if let Some(w) = self.clock_warning() {
            header.push(Span::styled(
                format!("  {w}"),
                Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
            ));
        }
        Line::from(header)
    }

    /// The recording's trace on the map.
    fn trace(&self) -> Vec<(f64, f64)> {
        self.record.trace(&self.map.frame)
    }

    /// The light panel, with the recording's line and the message under it.
    fn draw_light(&self, frame: &mut Frame<'_>, area: Rect) {
        let mut lines = self.light.lines(area, self.now_s);
        lines.extend(self.record.line(&self.cars));
        if let Some(m) = &self.message {
            lines.push(Line::from(Span::styled(
                m.clone(),
                Style::new().fg(Color::Yellow),
            )));
        }
        frame.render_widget(
            Paragraph::new(lines)
                .wrap(ratatui::widgets::Wrap { trim: true })
                .block(Block::bordered().title(" light ")),
            area,
        );
    }
}

/// The question `q` asks with real cars on the lot, over everything.
fn draw_confirm(frame: &mut Frame<'_>, area: Rect, what: &str) {
    let w = area.width.min(64);
    let h = 7.min(area.height);
    let popup = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    frame.render_widget(Clear, popup);
    frame.render_widget(
        Paragraph::new(what.to_owned())
            .wrap(ratatui::widgets::Wrap { trim: true })
            .style(Style::new().fg(Color::Yellow))
            .block(Block::bordered().title(" quit the console? ")),
        popup,
    );
}

fn draw_help(frame: &mut Frame<'_>, area: Rect) {
    let w = area.width.min(46);
    let h = u16::try_from(KEYS.len() + 4).unwrap_or(12).min(area.height);
    let popup = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    let mut lines: Vec<Line<'_>> = KEYS
        .iter()
        .map(|(k, what)| Line::from(format!("{k:>6}  {what}")))
        .collect();
    lines.push(Line::from(""));
    lines.push(Line::from("edits take effect at the next phase boundary"));
    frame.render_widget(Clear, popup);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" help ")),
        popup,
    );
}
