//! Drawing the console: `&self`, no I/O.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Points};
use ratatui::widgets::{Axis, Block, Chart, Clear, Dataset, GraphType, Paragraph, Row, Table};
use ratatui::Frame;
use rsu::LightState;

use super::{App, Field, HISTORY_S, KEYS};

fn light_style(s: LightState) -> Style {
    match s {
        LightState::Green => Style::new().fg(Color::Green),
        LightState::Red => Style::new().fg(Color::Red),
        LightState::Yellow => Style::new().fg(Color::Yellow),
        LightState::Dark => Style::new().fg(Color::DarkGray),
    }
}

/// Cars drawn in the speed chart: more lines than this are a tangle.
const CHART_CARS: usize = 8;

const CAR_COLOURS: [Color; 6] = [
    Color::Cyan,
    Color::Magenta,
    Color::Yellow,
    Color::Blue,
    Color::LightGreen,
    Color::LightRed,
];

/// The light board's link, short enough for the 80-column panel (the
/// transport is in the RSU's log and its `~light_link` topic).
fn board_line(b: &super::Board) -> Line<'static> {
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

impl App {
    /// Draw the whole screen (and the help over it when asked).
    pub fn draw(&self, frame: &mut Frame<'_>) {
        let area = frame.area();
        let [title, top, cars, chart, procs, footer] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Min(8),
            Constraint::Length(
                u16::try_from(self.cars.len().max(1) + 3)
                    .unwrap_or(5)
                    .min(8),
            ),
            Constraint::Min(4),
            Constraint::Length(
                u16::try_from(self.processes.len().min(6) + 2)
                    .unwrap_or(4)
                    .max(3),
            ),
            Constraint::Length(1),
        ])
        .areas(area);
        frame.render_widget(
            Paragraph::new(Line::from(vec![
                Span::styled(
                    " intersection-station ",
                    Style::new().add_modifier(Modifier::BOLD),
                ),
                Span::raw(format!(
                    "scenario {}  t = {:.1} s",
                    self.scenario, self.now_s
                )),
            ])),
            title,
        );
        let [map, light] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(top);
        self.draw_map(frame, map);
        self.draw_light(frame, light);
        self.draw_cars(frame, cars);
        self.draw_chart(frame, chart);
        self.draw_processes(frame, procs);
        let keys: Vec<String> = KEYS.iter().map(|(k, what)| format!("{k} {what}")).collect();
        frame.render_widget(
            Paragraph::new(keys.join(" · ")).style(Style::new().fg(Color::DarkGray)),
            footer,
        );
        if self.show_help {
            Self::draw_help(frame, area);
        }
        if let Some(v) = &self.lessons {
            Self::draw_lessons(frame, area, v);
        }
    }

    fn draw_lessons(frame: &mut Frame<'_>, area: Rect, v: &super::LessonsView) {
        let w = area.width.min(72);
        let h = u16::try_from(v.rows.len() + 6)
            .unwrap_or(18)
            .min(area.height);
        let popup = Rect::new(
            area.x + (area.width - w) / 2,
            area.y + (area.height - h) / 2,
            w,
            h,
        );
        let mut lines: Vec<Line<'_>> = v
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let style = match r.state.as_str() {
                    "passed" => Style::new().fg(Color::Green),
                    "working" => Style::new().fg(Color::Yellow),
                    _ => Style::new(),
                };
                let style = if i == v.selected {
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
        lines.push(Line::from(match (v.running, &v.last) {
            (Some(n), _) => format!("running lesson {n} ..."),
            (None, Some(last)) => last.clone(),
            (None, None) => {
                "↑/↓ pick, enter runs it (a sim lesson: its scenarios), L closes".to_owned()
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

    fn draw_map(&self, frame: &mut Frame<'_>, area: Rect) {
        let pts = self.lanes.iter().flat_map(|(_, p)| p.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
        }
        let cars: Vec<(usize, (f64, f64))> = self
            .cars
            .values()
            .enumerate()
            .filter_map(|(i, c)| c.position.map(|p| (i, p)))
            .collect();
        let trace: Vec<(f64, f64)> = self.recording.as_ref().map_or_else(Vec::new, |r| {
            r.recorder
                .points()
                .iter()
                .map(|&p| {
                    let q = self.frame.to_local(p);
                    (q.east_m, q.north_m)
                })
                .collect()
        });
        let canvas = Canvas::default()
            .block(Block::bordered().title(" lot "))
            .marker(Marker::Braille)
            .x_bounds([x0 - 2.0, x1 + 2.0])
            .y_bounds([y0 - 2.0, y1 + 2.0])
            .paint(move |ctx| {
                for (_, lane) in &self.lanes {
                    ctx.draw(&Points {
                        coords: lane,
                        color: Color::Gray,
                    });
                }
                ctx.draw(&Points {
                    coords: &trace,
                    color: Color::Red,
                });
                ctx.layer();
                for (i, (x, y)) in &cars {
                    ctx.print(
                        *x,
                        *y,
                        Span::styled("●", Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()])),
                    );
                }
            });
        frame.render_widget(canvas, area);
    }

    fn draw_light(&self, frame: &mut Frame<'_>, area: Rect) {
        let mut lines: Vec<Line<'_>> = self
            .lights
            .iter()
            .map(|a| {
                Line::from(vec![
                    Span::raw(format!("{:<11}", a.name)),
                    Span::styled(
                        format!("{:<6}", format!("{:?}", a.state).to_lowercase()),
                        light_style(a.state),
                    ),
                    Span::raw(
                        a.time_left_s
                            .map_or_else(|| "  holds".into(), |t| format!("{t:>5.1} s")),
                    ),
                ])
            })
            .collect();
        if lines.is_empty() {
            lines.push(Line::from("waiting for the SPaT…"));
        }
        if let Some(b) = &self.board {
            lines.push(board_line(b));
        }
        let field = |f: Field, label: &str, value: String| {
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
            Line::from(vec![
                Span::raw(format!("{label:<6}")),
                Span::styled(shown, style),
            ])
        };
        lines.push(field(Field::Mode, "mode", self.edit.mode.to_string()));
        lines.push(field(
            Field::Green,
            "green",
            format!("{} s", self.edit.green_s),
        ));
        lines.push(field(Field::Red, "red", format!("{} s", self.edit.red_s)));
        if let Some(p) = &self.prompt {
            lines.push(Line::from(Span::styled(
                format!(
                    "lane name for {}: {}_ (enter records, esc cancels)",
                    p.car, p.lane
                ),
                Style::new().fg(Color::Cyan),
            )));
        } else if let Some(r) = &self.recording {
            let s = r.recorder.spacing();
            lines.push(Line::from(Span::styled(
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
        } else if let Some(car) = self.selected_car() {
            lines.push(Line::from(format!("rec: {car} (c picks, r records)")));
        }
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

    fn draw_cars(&self, frame: &mut Frame<'_>, area: Rect) {
        let rows = self.cars.iter().map(|(name, c)| {
            Row::new(vec![
                name.clone(),
                c.driver.clone(),
                format!("{:.2}", c.speed_mps),
                format!("{:.2}", c.target_mps),
                c.to_stop_m
                    .map_or_else(|| "-".into(), |d| format!("{d:.1}")),
                c.advisory.clone(),
                c.spat_age_s
                    .map_or_else(|| "-".into(), |a| format!("{:.0}", a * 1000.0)),
            ])
        });
        let table = Table::new(
            rows,
            [
                Constraint::Length(8),
                Constraint::Length(12),
                Constraint::Length(6),
                Constraint::Length(6),
                Constraint::Length(7),
                Constraint::Length(8),
                Constraint::Length(8),
            ],
        )
        .header(
            Row::new(vec![
                "car", "driver", "m/s", "target", "stop m", "advice", "SPaT ms",
            ])
            .style(Style::new().add_modifier(Modifier::BOLD)),
        )
        .block(Block::bordered().title(" cars "));
        frame.render_widget(table, area);
    }

    fn draw_chart(&self, frame: &mut Frame<'_>, area: Rect) {
        // A braille column holds two dots: more points per column than that
        // cannot show, so each series is thinned to fit before drawing.
        let columns = usize::from(area.width.saturating_sub(10)).max(1) * 2;
        let series: Vec<Vec<(f64, f64)>> = self
            .cars
            .values()
            .take(CHART_CARS)
            .map(|c| {
                let step = c.history.len().div_ceil(columns).max(1);
                c.history.iter().step_by(step).copied().collect()
            })
            .collect();
        let datasets: Vec<Dataset<'_>> = self
            .cars
            .keys()
            .zip(&series)
            .enumerate()
            .map(|(i, (name, s))| {
                Dataset::default()
                    .name(name.clone())
                    .marker(Marker::Braille)
                    .graph_type(GraphType::Line)
                    .style(Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]))
                    .data(s)
            })
            .collect();
        let t1 = self.now_s.max(HISTORY_S);
        let more = self.cars.len().saturating_sub(CHART_CARS);
        let title = if more > 0 {
            format!(" speed, last 60 s (first {CHART_CARS} cars, {more} more) ")
        } else {
            " speed, last 60 s ".to_owned()
        };
        let chart = Chart::new(datasets)
            .block(Block::bordered().title(title))
            .x_axis(Axis::default().bounds([t1 - HISTORY_S, t1]))
            .y_axis(Axis::default().bounds([0.0, 3.5]).labels(["0", "3.5 m/s"]));
        frame.render_widget(chart, area);
    }

    fn draw_processes(&self, frame: &mut Frame<'_>, area: Rect) {
        let rows = self
            .processes
            .iter()
            .map(|p| Row::new(vec![p.name.clone(), p.state.clone(), p.last_line.clone()]));
        let table = Table::new(
            rows,
            [
                Constraint::Length(8),
                Constraint::Length(20),
                Constraint::Min(10),
            ],
        )
        .block(Block::bordered().title(" processes "));
        frame.render_widget(table, area);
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
}
