//! Drawing the console: `&self`, no I/O.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Axis, Block, Chart, Clear, Dataset, GraphType, Paragraph, Row, Table};
use ratatui::Frame;
use rsu::LightState;

use super::{App, Field, MainView, AHEAD_S, HISTORY_S, KEYS};

fn light_style(s: LightState) -> Style {
    match s {
        LightState::Green => Style::new().fg(Color::Green),
        LightState::Red => Style::new().fg(Color::Red),
        LightState::Yellow => Style::new().fg(Color::Yellow),
        LightState::Dark => Style::new().fg(Color::DarkGray),
    }
}

/// A process's cell in the compact table, characters.
const PROCESS_CELL: usize = 26;

/// A state short enough for a compact cell ("running (pid 42)" → "running").
fn compact_state(s: &str) -> &str {
    s.split(" (pid").next().unwrap_or(s)
}

fn state_word(s: LightState) -> &'static str {
    match s {
        LightState::Green => "green",
        LightState::Red => "red",
        LightState::Yellow => "yellow",
        LightState::Dark => "dark",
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

/// Cars named on the map: more labels than this are a tangle (the
/// selected car is always named).
const MAP_LABELS: usize = 12;

/// A lane as line pieces.
fn polyline(ctx: &mut Context<'_>, pts: &[(f64, f64)], colour: Color) {
    for w in pts.windows(2) {
        ctx.draw(&CanvasLine::new(w[0].0, w[0].1, w[1].0, w[1].1, colour));
    }
}

/// An arrow pointing along a heading (radians from east, counter-clockwise).
fn arrow(heading: f64) -> &'static str {
    const ARROWS: [&str; 8] = ["→", "↗", "↑", "↖", "←", "↙", "↓", "↘"];
    let k = (heading / std::f64::consts::FRAC_PI_4)
        .round()
        .rem_euclid(8.0) as usize;
    ARROWS[k % 8]
}

/// One car's approach to group `g`'s line in a time-space strip: its
/// past (every `stride`th sample, `step_s` apart at least, and the last),
/// then ahead at its target speed
/// (grey); `label` names it at its last point.
fn track(
    ctx: &mut Context<'_>,
    c: &super::Car,
    g: usize,
    d_max: f64,
    (step_s, stride): (f64, usize),
    colour: Color,
    label: Option<&String>,
) {
    let mut last: Option<(f64, f64)> = None;
    let mut drawn_t = f64::NEG_INFINITY;
    for p in c.history.iter().step_by(stride).chain(c.history.back()) {
        let Some(d) = p.to_stop_m.filter(|_| p.group == Some(g)) else {
            last = None;
            continue;
        };
        let d = d.min(d_max);
        if p.t_s - drawn_t < step_s {
            continue;
        }
        drawn_t = p.t_s;
        // A jump up is the next lap's approach.
        if let Some((lt, ld)) = last.filter(|&(_, ld)| d <= ld + 1.0) {
            ctx.draw(&CanvasLine::new(lt, ld, p.t_s, d, colour));
        }
        last = Some((p.t_s, d));
    }
    let (Some((lt, ld)), Some(p)) = (last, c.history.back()) else {
        return;
    };
    let v = p.target_mps.max(0.0);
    if v > 0.05 && ld > 0.0 {
        let dt = (ld / v).min(AHEAD_S);
        ctx.draw(&CanvasLine::new(
            lt,
            ld,
            lt + dt,
            (ld - v * dt).max(0.0),
            Color::DarkGray,
        ));
    }
    if let Some(name) = label {
        ctx.print(
            lt,
            ld,
            Span::styled(
                name.clone(),
                Style::new().fg(Color::White).add_modifier(Modifier::BOLD),
            ),
        );
    }
}

/// A round length (1, 2 or 5 × 10ⁿ m) at most `m`.
fn nice_length(m: f64) -> f64 {
    if !(m.is_finite() && m > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(m.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * p)
        .find(|&l| l <= m)
        .unwrap_or(p)
}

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
        let procs_h = self.process_rows(area.width, area.height) + 2;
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
            header.push(Span::raw(match self.sim_t_s {
                Some(t) => format!("  sim {t:.1} s at {k}×"),
                None => format!("  sim at {k}×"),
            }));
        }
        if let Some(e) = &self.ended {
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
        frame.render_widget(Paragraph::new(Line::from(header)), title);
        // Wide: the map, the time-space diagram and the light side by
        // side; narrow: `t` switches the first panel.
        if area.width >= 110 {
            let [map, space, light] = Layout::horizontal([
                Constraint::Percentage(28),
                Constraint::Percentage(32),
                Constraint::Percentage(40),
            ])
            .areas(top);
            self.draw_map(frame, map);
            self.draw_time_space(frame, space);
            self.draw_light(frame, light);
        } else {
            let [main, light] =
                Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                    .areas(top);
            match self.view {
                MainView::Map => self.draw_map(frame, main),
                MainView::TimeSpace => self.draw_time_space(frame, main),
            }
            self.draw_light(frame, light);
        }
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
        if let Some(log) = &self.log {
            self.draw_log(frame, area, log);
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

    /// The colour of group `g` now (grey when the SPaT is not heard).
    fn group_colour(&self, g: usize) -> Color {
        let state = self
            .groups
            .get(g)
            .and_then(|name| self.lights.iter().find(|a| &a.name == name))
            .map(|a| a.state);
        state.map_or(Color::DarkGray, |s| {
            light_style(s).fg.unwrap_or(Color::Gray)
        })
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
        // Room for the labels and the scale bar.
        let pad = 0.08 * (x1 - x0).max(y1 - y0).max(4.0);
        let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - 1.5 * pad, y1 + pad);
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
        // Each stop: its line across the lane and its zone along it, in
        // its group's colour.
        let mut stops = Vec::new();
        for lane in self.lot.0.lanes() {
            for st in lane.stops() {
                let g = self.groups.iter().position(|g| *g == st.signal_group);
                let colour = g.map_or(Color::DarkGray, |g| self.group_colour(g));
                let (p, d) = lane.line.pose_at(st.stop_m);
                let (q, _) = lane.line.pose_at(st.stop_m + st.zone_m);
                let (nx, ny) = (-d.north_m, d.east_m);
                stops.push((
                    (p.east_m - 2.0 * nx, p.north_m - 2.0 * ny),
                    (p.east_m + 2.0 * nx, p.north_m + 2.0 * ny),
                    (p.east_m, p.north_m),
                    (q.east_m, q.north_m),
                    colour,
                ));
            }
        }
        let scale = nice_length((x1 - x0) / 4.0);
        let labels = self.cars.len() <= MAP_LABELS;
        let selected = self.selected_car().cloned();
        let canvas = Canvas::default()
            .block(Block::bordered().title(" lot "))
            .marker(Marker::Braille)
            .x_bounds([x0, x1])
            .y_bounds([y0, y1])
            .paint(move |ctx| {
                for (_, lane) in &self.lanes {
                    polyline(ctx, lane, Color::Gray);
                }
                for &(a, b, p, q, colour) in &stops {
                    for (u, v) in [(a, b), (p, q)] {
                        ctx.draw(&CanvasLine::new(u.0, u.1, v.0, v.1, colour));
                    }
                }
                ctx.draw(&Points {
                    coords: &trace,
                    color: Color::Red,
                });
                // The scale bar, bottom left.
                let (bx, by) = (x0 + pad * 0.5, y0 + pad * 0.4);
                ctx.draw(&CanvasLine::new(bx, by, bx + scale, by, Color::White));
                ctx.layer();
                ctx.print(
                    bx,
                    by + pad * 0.5,
                    Span::styled(format!("{scale} m"), Style::new().fg(Color::White)),
                );
                for (i, (name, c)) in self.cars.iter().enumerate() {
                    let Some((x, y)) = c.position else { continue };
                    let colour = CAR_COLOURS[i % CAR_COLOURS.len()];
                    let mark = c.heading_rad.map_or("●", arrow);
                    let text = if labels || selected.as_ref() == Some(name) {
                        format!("{mark}{name}")
                    } else {
                        mark.to_owned()
                    };
                    let style = if selected.as_ref() == Some(name) {
                        Style::new().fg(colour).add_modifier(Modifier::BOLD)
                    } else {
                        Style::new().fg(colour)
                    };
                    ctx.print(x, y, Span::styled(text, style));
                }
            });
        frame.render_widget(canvas, area);
    }

    /// Distance to the stop line against time, per approach: the last
    /// [`HISTORY_S`] heard and the next [`AHEAD_S`] predicted (the light
    /// from the SPaT, each car at its target speed), the group's light as
    /// a band on the line. The selected car is drawn bold and white.
    fn draw_time_space(&self, frame: &mut Frame<'_>, area: Rect) {
        let block = Block::bordered().title(" time-space: m to the line, -60 s…+30 s ");
        let inner = block.inner(area);
        frame.render_widget(block, area);
        let selected = self.selected_car().cloned();
        // One strip per approach when there is room, else the selected
        // car's approach.
        let per = 5;
        let groups: Vec<usize> = if usize::from(inner.height) >= per * self.groups.len() {
            (0..self.groups.len()).collect()
        } else {
            let g = selected
                .as_ref()
                .and_then(|n| self.cars[n].group)
                .unwrap_or(0);
            vec![g.min(self.groups.len().saturating_sub(1))]
        };
        if groups.is_empty() || inner.height < 3 {
            return;
        }
        let strips = Layout::vertical(vec![
            Constraint::Ratio(1, groups.len() as u32);
            groups.len()
        ])
        .split(inner);
        let (t0, t1) = (self.now_s - HISTORY_S, self.now_s + AHEAD_S);
        // Every car's samples, thinned to about two per braille column (a
        // frame draws a hundred cars' minutes).
        let stride =
            |c: &super::Car| (c.history.len() / (2 * usize::from(inner.width.max(1)))).max(1);
        let d_max = self
            .cars
            .values()
            .flat_map(|c| {
                c.history
                    .iter()
                    .step_by(stride(c))
                    .filter_map(|p| p.to_stop_m)
            })
            .fold(20.0, f64::max)
            .min(150.0);
        // A braille cell is two dots wide: points closer than that overlap.
        let step_s = (t1 - t0) / (f64::from(inner.width.max(1)) * 2.0);
        for (&g, strip) in groups.iter().zip(strips.iter()) {
            let bands = self.band_segments(g, t0, t1, step_s);
            let canvas = Canvas::default()
                .marker(Marker::Braille)
                .x_bounds([t0, t1])
                .y_bounds([-0.12 * d_max, d_max])
                .paint(|ctx| {
                    for &(a, b, colour) in &bands {
                        for y in [-0.03 * d_max, -0.07 * d_max] {
                            ctx.draw(&CanvasLine::new(a, y, b, y, colour));
                        }
                    }
                    ctx.draw(&CanvasLine::new(
                        self.now_s,
                        0.0,
                        self.now_s,
                        d_max,
                        Color::DarkGray,
                    ));
                    for (i, (name, c)) in self.cars.iter().enumerate() {
                        let chosen = selected.as_ref() == Some(name);
                        let colour = if chosen {
                            Color::White
                        } else {
                            CAR_COLOURS[i % CAR_COLOURS.len()]
                        };
                        track(
                            ctx,
                            c,
                            g,
                            d_max,
                            (step_s, stride(c)),
                            colour,
                            chosen.then_some(name),
                        );
                    }
                    ctx.layer();
                    ctx.print(
                        t0,
                        d_max,
                        Span::styled(
                            format!("{} {:.0} m", self.groups[g], d_max),
                            Style::new().fg(Color::Gray),
                        ),
                    );
                    ctx.print(
                        t1 - 0.18 * (t1 - t0),
                        d_max,
                        Span::styled("now +30 s", Style::new().fg(Color::DarkGray)),
                    );
                });
            frame.render_widget(canvas, *strip);
        }
    }

    /// Group `g`'s light over `[t0, t1]` as (from, to, colour) pieces,
    /// sampled every `step_s`.
    fn band_segments(&self, g: usize, t0: f64, t1: f64, step_s: f64) -> Vec<(f64, f64, Color)> {
        let mut out: Vec<(f64, f64, Color)> = Vec::new();
        let step = step_s.max(0.05);
        let mut t = t0;
        while t < t1 {
            let b = (t + step).min(t1);
            if let Some(s) = self.state_at(g, 0.5 * (t + b)) {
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

    /// Group `g`'s cycle as a bar `width` cells wide: a cycle (or a
    /// minute) centred on now, the past as heard, the future as the SPaT
    /// tells; `┃` is now.
    fn timeline(&self, g: usize, width: usize) -> Line<'static> {
        let span = self.cycle_s.unwrap_or(60.0).clamp(10.0, 240.0);
        let (t0, cell) = (self.now_s - span / 2.0, span / width.max(1) as f64);
        let mid = width / 2;
        let spans: Vec<Span<'static>> = (0..width)
            .map(|i| {
                if i == mid {
                    return Span::styled("┃", Style::new().fg(Color::White));
                }
                let t = t0 + (i as f64 + 0.5) * cell;
                match self.state_at(g, t) {
                    Some(st) => Span::styled(if i < mid { "▒" } else { "█" }, light_style(st)),
                    None => Span::styled("·", Style::new().fg(Color::DarkGray)),
                }
            })
            .collect();
        Line::from(spans)
    }

    /// Each approach: its state, time left and next state, and its
    /// timeline when the panel has room.
    fn approach_lines(&self, area: Rect) -> Vec<Line<'static>> {
        let width = usize::from(area.width.saturating_sub(2));
        let rows = usize::from(area.height.saturating_sub(2));
        // A bar under each approach when there is room for them and the
        // lines below.
        let bars = rows >= 2 * self.groups.len() + 4;
        let mut lines: Vec<Line<'static>> = Vec::new();
        for (g, name) in self.groups.iter().enumerate() {
            let Some(a) = self.lights.iter().find(|a| &a.name == name) else {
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
                lines.push(self.timeline(g, width));
            }
        }
        lines
    }

    fn draw_light(&self, frame: &mut Frame<'_>, area: Rect) {
        let mut lines = self.approach_lines(area);
        if lines.is_empty() {
            lines.push(Line::from("waiting for the SPaT…"));
        }
        if let (true, Some((mode, green, red))) = (self.plan_pending, self.sent) {
            let at = self
                .lights
                .iter()
                .filter_map(|a| a.time_left_s)
                .fold(f64::INFINITY, f64::min);
            let when = if at.is_finite() {
                format!(
                    " in {:.1}s",
                    (at - (self.now_s - self.lights_at_s)).max(0.0)
                )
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
            lines.push(Line::from(format!("car: {car} (c picks, r records)")));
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
        let wide = area.width >= 100;
        // The real lot's cars say their clocks (what signed SPaT needs).
        let clocks =
            self.speed_factor.is_none() && self.cars.values().any(|c| c.clock_offset_s.is_some());
        let selected = self.selected_car();
        let rows = self.cars.iter().enumerate().map(|(i, (name, c))| {
            let mut cells = vec![Span::styled(
                name.clone(),
                Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]),
            )];
            if wide {
                cells.push(Span::raw(c.driver.clone()));
            }
            cells.extend([
                Span::raw(format!("{:.2}", c.speed_mps)),
                Span::raw(format!("{:.2}", c.target_mps)),
                Span::raw(
                    c.to_stop_m
                        .map_or_else(|| "-".into(), |d| format!("{d:.1}")),
                ),
                Span::raw(c.advice().to_owned()),
                Span::raw(format!("{:.2}", c.figures.abs_accel)),
                Span::raw(c.figures.stops.to_string()),
                Span::styled(
                    c.red_crossings.to_string(),
                    if c.red_crossings > 0 {
                        Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
                    } else {
                        Style::new()
                    },
                ),
                Span::raw(
                    c.spat_age_s
                        .map_or_else(|| "-".into(), |a| format!("{:.0}", a * 1000.0)),
                ),
            ]);
            if clocks {
                let off = c.clock_offset_s;
                let bad = off.is_some_and(crate::clocks::off);
                cells.push(Span::styled(
                    off.map_or_else(|| "-".into(), |o| format!("{o:+.1}")),
                    if bad {
                        Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
                    } else {
                        Style::new()
                    },
                ));
            }
            let row = Row::new(cells);
            if selected == Some(name) {
                row.style(Style::new().add_modifier(Modifier::BOLD))
            } else {
                row
            }
        });
        let mut widths = vec![Constraint::Length(7)];
        let mut header = vec!["car"];
        if wide {
            widths.push(Constraint::Length(12));
            header.push("driver");
        }
        widths.extend([
            Constraint::Length(5),
            Constraint::Length(6),
            Constraint::Length(6),
            Constraint::Length(23),
            Constraint::Length(6),
            Constraint::Length(5),
            Constraint::Length(3),
            Constraint::Length(5),
        ]);
        header.extend([
            "m/s", "target", "stop m", "advice", "∫|a|", "stops", "red", "SPaT",
        ]);
        if clocks {
            widths.push(Constraint::Length(6));
            header.push("clock");
        }
        let table = Table::new(rows, widths)
            .header(Row::new(header).style(Style::new().add_modifier(Modifier::BOLD)))
            .block(
                Block::bordered()
                    .title(" cars (∫|a|dt m/s, stops, red crossings so far; SPaT age ms) "),
            );
        frame.render_widget(table, area);
    }

    fn draw_chart(&self, frame: &mut Frame<'_>, area: Rect) {
        // A braille column holds two dots: more points per column than that
        // cannot show, so each series is thinned to fit before drawing.
        let columns = usize::from(area.width.saturating_sub(10)).max(1) * 2;
        let thin = |c: &super::Car, f: fn(&super::Point) -> f64| -> Vec<(f64, f64)> {
            let step = c.history.len().div_ceil(columns).max(1);
            c.history
                .iter()
                .step_by(step)
                .map(|p| (p.t_s, f(p)))
                .collect()
        };
        let measured: Vec<Vec<(f64, f64)>> = self
            .cars
            .values()
            .take(CHART_CARS)
            .map(|c| thin(c, |p| p.v_mps))
            .collect();
        let selected = self.selected_car().cloned();
        let target: Vec<(f64, f64)> = selected
            .as_ref()
            .and_then(|n| self.cars.get(n))
            .map(|c| thin(c, |p| p.target_mps))
            .unwrap_or_default();
        let mut datasets: Vec<Dataset<'_>> = measured
            .iter()
            .enumerate()
            .map(|(i, s)| {
                Dataset::default()
                    .marker(Marker::Braille)
                    .graph_type(GraphType::Line)
                    .style(Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]))
                    .data(s)
            })
            .collect();
        datasets.push(
            Dataset::default()
                .marker(Marker::Dot)
                .graph_type(GraphType::Scatter)
                .style(Style::new().fg(Color::Gray))
                .data(&target),
        );
        let v_max = self
            .cars
            .values()
            .flat_map(|c| {
                let step = c.history.len().div_ceil(columns).max(1);
                c.history
                    .iter()
                    .step_by(step)
                    .map(|p| p.v_mps.max(p.target_mps))
            })
            .fold(3.0, f64::max)
            .ceil();
        // The legend is the title: it never hides for want of room.
        let mut title = vec![Span::raw(" speed m/s: ")];
        for (i, name) in self.cars.keys().take(CHART_CARS).enumerate() {
            title.push(Span::styled(
                format!("━{name} "),
                Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]),
            ));
        }
        let more = self.cars.len().saturating_sub(CHART_CARS);
        if more > 0 {
            title.push(Span::raw(format!("+{more} ")));
        }
        if let Some(n) = &selected {
            title.push(Span::styled(
                format!("·· target of {n} "),
                Style::new().fg(Color::Gray),
            ));
        }
        let t1 = self.now_s.max(HISTORY_S);
        let x_axis = Axis::default().bounds([t1 - HISTORY_S, t1]);
        // Too short for a labelled axis: the title says the span.
        let x_axis = if area.height >= 8 {
            x_axis.labels(["-60 s", "-30 s", "now"])
        } else {
            title.push(Span::raw("over the last 60 s "));
            x_axis
        };
        let chart = Chart::new(datasets)
            .block(Block::bordered().title(Line::from(title)))
            .legend_position(None)
            .x_axis(x_axis)
            .y_axis(
                Axis::default()
                    .bounds([0.0, v_max])
                    .labels(["0".to_owned(), format!("{v_max:.0}")]),
            );
        frame.render_widget(chart, area);
    }

    /// Cells per row of the compact process table, at this width.
    fn process_columns(width: u16) -> usize {
        (usize::from(width.saturating_sub(2)) / PROCESS_CELL).max(1)
    }

    /// Rows the process table takes: one per process when the screen is
    /// tall, else cells side by side so that every child shows.
    pub(crate) fn process_rows(&self, width: u16, height: u16) -> u16 {
        let n = self.processes.len().max(1);
        let rows = if height >= 36 {
            n.min(10)
        } else {
            // Side by side; a long list scrolls (with the picked one).
            n.div_ceil(Self::process_columns(width)).min(4)
        };
        u16::try_from(rows).unwrap_or(4)
    }

    fn draw_processes(&self, frame: &mut Frame<'_>, area: Rect) {
        let title = if self.process_focus {
            " processes (↑/↓ pick, enter opens the log, esc leaves) "
        } else {
            " processes (p picks one, enter opens its log) "
        };
        let block = Block::bordered().title(title);
        let style = |i: usize, p: &super::Process| {
            let s = if p.state.starts_with("running") {
                Style::new().fg(Color::Green)
            } else if p.trouble() {
                Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
            } else {
                Style::new().fg(Color::Gray)
            };
            if self.process_focus && i == self.process_selected {
                s.add_modifier(Modifier::REVERSED)
            } else {
                s
            }
        };
        let restarts = |p: &super::Process| {
            if p.restarts > 0 {
                format!(" ↻{}", p.restarts)
            } else {
                String::new()
            }
        };
        let tall = usize::from(area.height.saturating_sub(2)) >= self.processes.len();
        if tall && area.width >= 100 {
            let rows = self.processes.iter().enumerate().map(|(i, p)| {
                Row::new(vec![
                    Span::styled(p.name.clone(), style(i, p)),
                    Span::styled(format!("{}{}", p.state, restarts(p)), style(i, p)),
                    Span::raw(p.last_line.clone()),
                ])
            });
            let table = Table::new(
                rows,
                [
                    Constraint::Length(8),
                    Constraint::Length(24),
                    Constraint::Min(10),
                ],
            )
            .block(block);
            frame.render_widget(table, area);
            return;
        }
        let per_row = Self::process_columns(area.width);
        let total = self.processes.len().div_ceil(per_row);
        let visible = usize::from(area.height.saturating_sub(2)).max(1);
        // The picked process's row stays in view.
        let first = (self.process_selected / per_row + 1)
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
        let lines: Vec<Line<'_>> = self
            .processes
            .iter()
            .enumerate()
            .collect::<Vec<_>>()
            .chunks(per_row)
            .skip(first)
            .take(visible)
            .map(|row| {
                Line::from(
                    row.iter()
                        .map(|(i, p)| {
                            let text: String =
                                format!("{} {}{}", p.name, compact_state(&p.state), restarts(p))
                                    .chars()
                                    .take(PROCESS_CELL - 1)
                                    .collect();
                            Span::styled(format!("{text:<PROCESS_CELL$}"), style(*i, p))
                        })
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        frame.render_widget(Paragraph::new(lines).block(block), area);
    }

    /// A process's last lines over the screen, scrollable.
    fn draw_log(&self, frame: &mut Frame<'_>, area: Rect, log: &super::LogView) {
        let popup = Rect::new(
            area.x + 1,
            area.y + 1,
            area.width.saturating_sub(2),
            area.height.saturating_sub(2),
        );
        let empty = std::collections::VecDeque::new();
        let lines = self.logs.get(&log.process).unwrap_or(&empty);
        let h = usize::from(popup.height.saturating_sub(2));
        let end = lines.len().saturating_sub(log.scroll);
        let start = end.saturating_sub(h);
        let shown: Vec<Line<'_>> = lines
            .range(start..end)
            .map(|l| Line::from(l.as_str()))
            .collect();
        let state = self
            .processes
            .iter()
            .find(|p| p.name == log.process)
            .map_or_else(String::new, |p| format!(", {}", p.state));
        let title = format!(
            " log of {}{state}: lines {}-{} of {} (↑/↓ PgUp/PgDn scroll, esc closes) ",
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
