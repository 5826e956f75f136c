//! The main panel: the lot's map (lanes, stop lines in their group's
//! colour, the cars, a recording's trace) and the time-space diagram
//! (distance to the line against time, the light as a band on it).

use std::collections::BTreeMap;

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::canvas::{Canvas, Context, Line as CanvasLine, Points};
use ratatui::widgets::Block;
use ratatui::Frame;

use super::cars::{Car, Lot, HISTORY_S};
use super::light::Light;
use super::style::CAR_COLOURS;

/// Seconds ahead the time-space diagram predicts.
pub const AHEAD_S: f64 = 30.0;

/// Cars named on the map: more labels than this are a tangle (the
/// selected car is always named).
const MAP_LABELS: usize = 12;

/// What the console's main panel shows beside the light.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MainView {
    Map,
    TimeSpace,
}

/// The main panel's state: which view, and the lanes drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    pub view: MainView,
    /// Lanes as polylines in the course's plane.
    pub lanes: Vec<(String, Vec<(f64, f64)>)>,
    /// The course's plane (GPS fixes to map coordinates).
    pub frame: waypoints::LocalFrame,
}

/// What the panel draws from: the lot, the light, the cars, the one
/// picked, and the console's time.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    pub lot: &'a Lot,
    pub light: &'a Light,
    pub cars: &'a BTreeMap<String, Car>,
    pub selected: Option<&'a String>,
    pub now_s: f64,
}

impl Map {
    /// The map of a course.
    #[must_use]
    pub fn new(route: &waypoints::Route) -> Self {
        Self {
            view: MainView::Map,
            lanes: route
                .lanes()
                .iter()
                .map(|l| {
                    let pts = l.line.points().iter();
                    (l.name.clone(), pts.map(|p| (p.east_m, p.north_m)).collect())
                })
                .collect(),
            frame: *route.frame(),
        }
    }

    /// `t`: the map or the time-space diagram.
    pub fn toggle(&mut self) {
        self.view = match self.view {
            MainView::Map => MainView::TimeSpace,
            MainView::TimeSpace => MainView::Map,
        };
    }

    /// The lot in `area`, with a recording's `trace`.
    pub fn draw_map(&self, frame: &mut Frame<'_>, area: Rect, s: Scene<'_>, trace: &[(f64, f64)]) {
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
        let stops = stop_marks(s.lot, s.light);
        let scale = nice_length((x1 - x0) / 4.0);
        let labels = s.cars.len() <= MAP_LABELS;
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
                    coords: trace,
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
                for (i, (name, c)) in s.cars.iter().enumerate() {
                    let Some((x, y)) = c.position else { continue };
                    let colour = CAR_COLOURS[i % CAR_COLOURS.len()];
                    let mark = c.heading_rad.map_or("●", arrow);
                    let picked = s.selected == Some(name);
                    let text = if labels || picked {
                        format!("{mark}{name}")
                    } else {
                        mark.to_owned()
                    };
                    let style = if picked {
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
    pub fn draw_time_space(frame: &mut Frame<'_>, area: Rect, s: Scene<'_>) {
        let block = Block::bordered().title(" time-space: m to the line, -60 s…+30 s ");
        let inner = block.inner(area);
        frame.render_widget(block, area);
        let shown = strips_shown(s, inner.height);
        if shown.is_empty() || inner.height < 3 {
            return;
        }
        let strips = Layout::vertical(vec![Constraint::Ratio(1, shown.len() as u32); shown.len()])
            .split(inner);
        let axes = Axes::new(s, inner.width);
        for (&g, strip) in shown.iter().zip(strips.iter()) {
            frame.render_widget(time_space_strip(s, g, &axes), *strip);
        }
    }
}

/// The approaches drawn: one strip each when `height` rows give each
/// room, else the selected car's approach.
fn strips_shown(s: Scene<'_>, height: u16) -> Vec<usize> {
    const ROWS_PER_STRIP: usize = 5;
    let groups = &s.light.groups;
    if usize::from(height) >= ROWS_PER_STRIP * groups.len() {
        (0..groups.len()).collect()
    } else {
        let g = s.selected.and_then(|n| s.cars[n].group).unwrap_or(0);
        vec![g.min(groups.len().saturating_sub(1))]
    }
}

/// A time-space strip's axes, the same for every approach: the time
/// span, the distance drawn, and how finely each is sampled.
struct Axes {
    t0: f64,
    t1: f64,
    d_max: f64,
    /// Seconds per half braille cell: points closer than that overlap.
    step_s: f64,
    /// Columns, each two braille dots wide.
    width: usize,
}

impl Axes {
    fn new(s: Scene<'_>, width: u16) -> Self {
        let width = usize::from(width.max(1));
        let (t0, t1) = (s.now_s - HISTORY_S, s.now_s + AHEAD_S);
        let mut axes = Self {
            t0,
            t1,
            d_max: 0.0,
            step_s: (t1 - t0) / (width as f64 * 2.0),
            width,
        };
        // The farthest sample, between 20 m and 150 m.
        axes.d_max = s
            .cars
            .values()
            .flat_map(|c| {
                c.history
                    .iter()
                    .step_by(axes.stride(c))
                    .filter_map(|p| p.to_stop_m)
            })
            .fold(20.0, f64::max)
            .min(150.0);
        axes
    }

    /// Every car's samples, thinned to about two per braille column (a
    /// frame draws a hundred cars' minutes).
    fn stride(&self, c: &Car) -> usize {
        (c.history.len() / (2 * self.width)).max(1)
    }
}

/// Approach `g`'s strip: its light as a band on the line, now, every
/// car's track (the selected one bold, white and named), the queue's
/// slots, its name and scale.
fn time_space_strip<'a>(
    s: Scene<'a>,
    g: usize,
    axes: &'a Axes,
) -> Canvas<'a, impl Fn(&mut Context<'_>) + 'a> {
    let Axes {
        t0,
        t1,
        d_max,
        step_s,
        ..
    } = *axes;
    let bands = s.light.band_segments(g, (t0, t1), step_s, s.now_s);
    let (queue, slots) = queue_marks(s, g, d_max, t1);
    let title = format!("{} {:.0} m{queue}", s.light.groups[g], d_max);
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([t0, t1])
        .y_bounds([-0.12 * d_max, d_max])
        .paint(move |ctx| {
            for &(a, b, colour) in &bands {
                for y in [-0.03 * d_max, -0.07 * d_max] {
                    ctx.draw(&CanvasLine::new(a, y, b, y, colour));
                }
            }
            let now = s.now_s;
            ctx.draw(&CanvasLine::new(now, 0.0, now, d_max, Color::DarkGray));
            for (i, (name, c)) in s.cars.iter().enumerate() {
                let chosen = s.selected == Some(name);
                let colour = if chosen {
                    Color::White
                } else {
                    CAR_COLOURS[i % CAR_COLOURS.len()]
                };
                let label = chosen.then_some(name);
                track(ctx, c, g, d_max, (step_s, axes.stride(c)), colour, label);
            }
            paint_slots(ctx, &slots);
            ctx.print(
                t0,
                d_max,
                Span::styled(title.clone(), Style::new().fg(Color::Gray)),
            );
            ctx.print(
                t1 - 0.18 * (t1 - t0),
                d_max,
                Span::styled("now +30 s", Style::new().fg(Color::DarkGray)),
            );
        })
}

/// A queued car's slot in a time-space strip: when it is due at the
/// line (console time), its place in the queue (1: first), its colour,
/// and where it is now (console time, m to the line).
struct SlotMark {
    at_t: f64,
    order: usize,
    colour: Color,
    from: Option<(f64, f64)>,
}

/// The RSU's queue in a strip: each car's way from where it is to its
/// slot, then (on a layer above) its mark at the line.
fn paint_slots(ctx: &mut Context<'_>, slots: &[SlotMark]) {
    for m in slots {
        if let Some((t, d)) = m.from {
            ctx.draw(&CanvasLine::new(t, d, m.at_t, 0.0, m.colour));
        }
    }
    ctx.layer();
    for m in slots {
        ctx.print(
            m.at_t,
            0.0,
            Span::styled(format!("◆{}", m.order), Style::new().fg(m.colour)),
        );
    }
}

/// Group `g`'s queue as the last SPaT told it: the strip's caption
/// (" · queue car2 car3 …", empty without one) and each slot before `t1`.
fn queue_marks(s: Scene<'_>, g: usize, d_max: f64, t1: f64) -> (String, Vec<SlotMark>) {
    let Some(a) = s.light.groups.get(g).and_then(|n| s.light.approach(n)) else {
        return (String::new(), Vec::new());
    };
    if a.queue.is_empty() {
        return (String::new(), Vec::new());
    }
    let names: Vec<&str> = a.queue.iter().map(|q| q.vehicle.as_str()).collect();
    let caption = format!(" · queue {}", names.join(" "));
    let mut order: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    let marks = a
        .queue
        .iter()
        .filter_map(|q| {
            // Its place among its own lane's cars.
            let k = order.entry(q.lane.as_str()).or_insert(0);
            *k += 1;
            let at_t = s.light.heard_at_s + q.slot_in_s?;
            if !(s.now_s - 1.0..=t1).contains(&at_t) {
                return None;
            }
            let i = s.cars.keys().position(|n| *n == q.vehicle);
            let colour = i.map_or(Color::Gray, |i| CAR_COLOURS[i % CAR_COLOURS.len()]);
            let here = s.cars.get(&q.vehicle).and_then(|c| c.history.back());
            let from = here
                .filter(|p| p.group == Some(g))
                .and_then(|p| p.to_stop_m.map(|d| (p.t_s, d.min(d_max))))
                .filter(|&(t, _)| t < at_t);
            Some(SlotMark {
                at_t,
                order: *k,
                colour,
                from,
            })
        })
        .collect();
    (caption, marks)
}

/// A stop's marks: its line across the lane (two ends), its zone along
/// it (two ends), and its group's colour now.
type StopMark = ((f64, f64), (f64, f64), (f64, f64), (f64, f64), Color);

/// Each stop of the lot: its line across the lane and its zone along it,
/// in its group's colour.
fn stop_marks(lot: &Lot, light: &Light) -> Vec<StopMark> {
    let mut stops = Vec::new();
    for lane in lot.0.lanes() {
        for st in lane.stops() {
            let g = light.groups.iter().position(|g| *g == st.signal_group);
            let colour = g.map_or(Color::DarkGray, |g| light.colour(g));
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
    stops
}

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
    c: &Car,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::console::fixtures;

    #[test]
    fn the_map_and_the_time_space_diagram_of_two_cars() {
        let app = fixtures::with_telemetry();
        let backend = ratatui::backend::TestBackend::new(90, 16);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| {
            let [map, space] =
                Layout::horizontal([Constraint::Percentage(45), Constraint::Percentage(55)])
                    .areas(f.area());
            let s = app.scene();
            app.map.draw_map(f, map, s, &[]);
            Map::draw_time_space(f, space, s);
        })
        .expect("draw");
        insta::assert_snapshot!(fixtures::text(t.backend()));
    }

    #[test]
    fn the_time_space_diagram_shows_the_rsus_queue() {
        let mut app = fixtures::with_telemetry();
        // The last tick was at 39.5 s: red for 10.5 s more. The RSU has
        // car1 first (due 1 s into the green) and a car the console does
        // not follow behind it.
        let mut lights = fixtures::crosswalk_at(39.5);
        let queued = |vehicle: &str, distance_m: f64, slot_in_s: f64| super::super::Queued {
            vehicle: vehicle.into(),
            lane: "northbound".into(),
            distance_m,
            slot_in_s: Some(slot_in_s),
        };
        lights[0].queue = vec![queued("car1", 12.0, 11.5), queued("car9", 30.0, 15.0)];
        app.update(super::super::LightAction::Lights(lights).into());
        let backend = ratatui::backend::TestBackend::new(60, 16);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| Map::draw_time_space(f, f.area(), app.scene()))
            .expect("draw");
        let text = fixtures::text(t.backend());
        assert!(text.contains("queue car1 car9"), "{text}");
        assert!(text.contains("◆1") && text.contains("◆2"), "{text}");
        insta::assert_snapshot!(text);
    }

    #[test]
    fn scale_bars_are_round_lengths() {
        assert_eq!(nice_length(37.0), 20.0);
        assert_eq!(nice_length(120.0), 100.0);
        assert_eq!(nice_length(6.0), 5.0);
        assert_eq!(nice_length(f64::NAN), 1.0);
        assert_eq!(arrow(0.0), "→");
        assert_eq!(arrow(std::f64::consts::FRAC_PI_2), "↑");
    }
}
