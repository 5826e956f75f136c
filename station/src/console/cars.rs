//! The cars as the console knows them: each one's status, a minute of
//! samples, its running figures and its red-light entries (the
//! simulator's rule on the reported positions); their table and the
//! speed chart.

use std::collections::{BTreeMap, VecDeque};

use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Row, Table};
use ratatui::Frame;
use rsu::LightState;

use super::light::Light;
use super::style::CAR_COLOURS;

/// Seconds of speed history the chart shows.
pub const HISTORY_S: f64 = 60.0;

/// Cars drawn in the speed chart: more lines than this are a tangle.
const CHART_CARS: usize = 8;

/// The name the console gives a USB GPS receiver among the cars.
pub const USB_GPS: &str = "usb-gps";

/// One car as the console knows it: its status topic, and what the
/// console keeps of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Car {
    pub lane: String,
    pub driver: String,
    pub speed_mps: f64,
    pub target_mps: f64,
    pub to_stop_m: Option<f64>,
    /// The driver's advisory token (`VehicleStatus.advisory`).
    pub advisory: String,
    pub spat_age_s: Option<f64>,
    /// Position in the course's plane (east, north), m.
    pub position: Option<(f64, f64)>,
    /// Heading, radians from east, counter-clockwise (from odometry).
    pub heading_rad: Option<f64>,
    /// The last [`HISTORY_S`] of samples.
    pub history: VecDeque<Point>,
    /// ∫|a|dt and stops so far.
    pub figures: vehicle::metrics::Running,
    /// Entries into a crossing zone while the light the console heard was
    /// not green (the simulator's rule on the reported positions).
    pub red_crossings: u32,
    /// The signal group (index into the light's groups) of its next stop.
    pub group: Option<usize>,
    /// Follows it along its lane (kept by the console between statuses).
    pub follower: Option<crate::session::Follower>,
    /// Its clock less this laptop's, s (its status's stamp against the
    /// console's clock when it arrives): what signed SPaT depends on.
    pub clock_offset_s: Option<f64>,
    /// SPaT messages it refused (signature, replay, stale or future stamp).
    pub spat_refused: u64,
    /// Whether it holds to the operator's all-stop, as its status says
    /// (its acknowledgement); `None` before its first status.
    pub all_stop: Option<bool>,
    /// Its GPS fix's HDOP and satellites in use, when it has a receiver.
    pub gps: Option<(f64, i32)>,
}

/// A car's sample as the console keeps it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub t_s: f64,
    pub v_mps: f64,
    pub target_mps: f64,
    /// To the next stop and that stop's group (by the console's follower).
    pub to_stop_m: Option<f64>,
    pub group: Option<usize>,
}

impl Car {
    /// The advisory in the driver's words (the token if unknown).
    #[must_use]
    pub fn advice(&self) -> &str {
        match self.advisory.parse::<vehicle::perception::Advisory>() {
            Ok(a) => a.words(),
            Err(_) => &self.advisory,
        }
    }
}

/// The course, shared (the console follows cars along its lanes).
#[derive(Debug, Clone)]
pub struct Lot(pub std::sync::Arc<waypoints::Route>);

impl PartialEq for Lot {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// A status `c` from `name` at console time `now_s`: what the console
/// kept of the car goes on, the car is followed along its lane on `lot`
/// and judged against the `light` as heard, and its minute of samples
/// moves on.
pub fn heard(
    cars: &mut BTreeMap<String, Car>,
    (lot, light): (&Lot, &Light),
    now_s: f64,
    name: String,
    mut c: Car,
) {
    if let Some(old) = cars.remove(&name) {
        c.history = old.history;
        c.figures = old.figures;
        c.red_crossings = old.red_crossings;
        c.follower = old.follower;
        c.heading_rad = c.heading_rad.or(old.heading_rad);
    }
    c.figures.push(c.speed_mps);
    if let Some((x, y)) = c.position {
        let p = waypoints::Enu::new(x, y);
        let route = &lot.0;
        let follower = c.follower.get_or_insert_with(|| {
            let lane = route
                .lanes()
                .iter()
                .position(|l| l.name == c.lane)
                .unwrap_or(0);
            crate::session::Follower::new(route, lane, &light.groups, p)
        });
        // A light not heard yet is not judged.
        let step = follower.step(route, p, now_s, |g| {
            light.state(g).is_none_or(|s| s == LightState::Green)
        });
        c.red_crossings += u32::from(step.entered_on_red);
        c.group = step.group;
    }
    c.history.push_back(Point {
        t_s: now_s,
        v_mps: c.speed_mps,
        target_mps: c.target_mps,
        to_stop_m: c.to_stop_m,
        group: c.group,
    });
    while c.history.front().is_some_and(|p| p.t_s < now_s - HISTORY_S) {
        c.history.pop_front();
    }
    cars.insert(name, c);
}

/// The cars' table in `area`: each car's speeds, stop distance, advice,
/// figures and SPaT age; the selected one bold; on the real lot (`clocks`)
/// each car's clock offset, red when signed SPaT would refuse it.
pub fn draw_table(
    frame: &mut Frame<'_>,
    area: Rect,
    cars: &BTreeMap<String, Car>,
    selected: Option<&String>,
    real_lot: bool,
    ordered: bool,
) {
    let wide = area.width >= 100;
    let shown = Columns {
        wide,
        // The real lot's cars say their clocks (what signed SPaT needs).
        clocks: real_lot && cars.values().any(|c| c.clock_offset_s.is_some()),
        // While the operator's all-stop is ordered, or a car still holds.
        hold: (ordered || cars.values().any(|c| c.all_stop == Some(true))).then_some(ordered),
        gps: cars.values().any(|c| c.gps.is_some()),
    };
    let rows = cars.iter().enumerate().map(|(i, (name, c))| {
        let row = Row::new(cells(i, name, c, shown));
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
    widths.extend([5, 6, 6, 23, 6, 5, 3, 5].map(Constraint::Length));
    header.extend([
        "m/s", "target", "stop m", "advice", "∫|a|", "stops", "red", "SPaT",
    ]);
    if shown.clocks {
        widths.push(Constraint::Length(6));
        header.push("clock");
    }
    if shown.gps {
        widths.push(Constraint::Length(7));
        header.push("GPS");
    }
    if shown.hold.is_some() {
        widths.push(Constraint::Length(7));
        header.push("hold");
    }
    let table = Table::new(rows, widths)
        .header(Row::new(header).style(Style::new().add_modifier(Modifier::BOLD)))
        .block(
            Block::bordered()
                .title(" cars (∫|a|dt m/s, stops, red crossings so far; SPaT age ms) "),
        );
    frame.render_widget(table, area);
}

/// The table's columns that are there only sometimes.
#[derive(Debug, Clone, Copy)]
struct Columns {
    wide: bool,
    clocks: bool,
    /// The all-stop column, with whether it is ordered.
    hold: Option<bool>,
    gps: bool,
}

/// One car's cells in the table.
fn cells(i: usize, name: &str, c: &Car, shown: Columns) -> Vec<Span<'static>> {
    let alarm = |bad: bool| {
        if bad {
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
        } else {
            Style::new()
        }
    };
    let mut cells = vec![Span::styled(
        name.to_owned(),
        Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]),
    )];
    if shown.wide {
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
        Span::styled(c.red_crossings.to_string(), alarm(c.red_crossings > 0)),
        Span::raw(
            c.spat_age_s
                .map_or_else(|| "-".into(), |a| format!("{:.0}", a * 1000.0)),
        ),
    ]);
    if shown.clocks {
        let off = c.clock_offset_s;
        cells.push(Span::styled(
            off.map_or_else(|| "-".into(), |o| format!("{o:+.1}")),
            alarm(off.is_some_and(crate::clocks::off)),
        ));
    }
    if shown.gps {
        // HDOP/satellites: what the go/no-go reads (waypoints' NMEA gate).
        let gate = waypoints::nmea::GateConfig::default();
        cells.push(match c.gps {
            Some((hdop, sats)) => Span::styled(
                format!("{hdop:.1}/{sats}"),
                alarm(
                    hdop > gate.max_hdop || sats < i32::try_from(gate.min_satellites).unwrap_or(4),
                ),
            ),
            None => Span::raw("-"),
        });
    }
    if let Some(ordered) = shown.hold {
        let (text, bad) = match (ordered, c.all_stop) {
            (true, Some(true)) => ("held", false),
            (true, _) => ("NO ACK", true),
            (false, Some(true)) => ("HOLDS", true),
            (false, _) => ("free", false),
        };
        cells.push(Span::styled(text, alarm(bad)));
    }
    cells
}

/// The speed chart in `area`: the first cars' measured speeds over the
/// last [`HISTORY_S`] to console time `now_s`, and the selected car's
/// target.
pub fn draw_chart(
    frame: &mut Frame<'_>,
    area: Rect,
    cars: &BTreeMap<String, Car>,
    selected: Option<&String>,
    now_s: f64,
) {
    let Series {
        measured,
        target,
        v_max,
    } = series(cars, selected, area.width);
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
    let mut title = legend(cars, selected);
    let t1 = now_s.max(HISTORY_S);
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

/// The chart's points: each of the first cars' measured speeds, the
/// selected car's target, and the top of the speed axis.
struct Series {
    measured: Vec<Vec<(f64, f64)>>,
    target: Vec<(f64, f64)>,
    v_max: f64,
}

/// [`Series`] for a chart `width` cells wide.
fn series(cars: &BTreeMap<String, Car>, selected: Option<&String>, width: u16) -> Series {
    // A braille column holds two dots: more points per column than that
    // cannot show, so each series is thinned to fit before drawing.
    let columns = usize::from(width.saturating_sub(10)).max(1) * 2;
    let step = |c: &Car| c.history.len().div_ceil(columns).max(1);
    let thin = |c: &Car, f: fn(&Point) -> f64| -> Vec<(f64, f64)> {
        c.history
            .iter()
            .step_by(step(c))
            .map(|p| (p.t_s, f(p)))
            .collect()
    };
    let measured: Vec<Vec<(f64, f64)>> = cars
        .values()
        .take(CHART_CARS)
        .map(|c| thin(c, |p| p.v_mps))
        .collect();
    let target: Vec<(f64, f64)> = selected
        .and_then(|n| cars.get(n))
        .map(|c| thin(c, |p| p.target_mps))
        .unwrap_or_default();
    let v_max = cars
        .values()
        .flat_map(|c| {
            c.history
                .iter()
                .step_by(step(c))
                .map(|p| p.v_mps.max(p.target_mps))
        })
        .fold(3.0, f64::max)
        .ceil();
    Series {
        measured,
        target,
        v_max,
    }
}

/// The chart's legend, as its title: it never hides for want of room.
fn legend(cars: &BTreeMap<String, Car>, selected: Option<&String>) -> Vec<Span<'static>> {
    let mut title = vec![Span::raw(" speed m/s: ")];
    for (i, name) in cars.keys().take(CHART_CARS).enumerate() {
        title.push(Span::styled(
            format!("━{name} "),
            Style::new().fg(CAR_COLOURS[i % CAR_COLOURS.len()]),
        ));
    }
    let more = cars.len().saturating_sub(CHART_CARS);
    if more > 0 {
        title.push(Span::raw(format!("+{more} ")));
    }
    if let Some(n) = selected {
        title.push(Span::styled(
            format!("·· target of {n} "),
            Style::new().fg(Color::Gray),
        ));
    }
    title
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::console::fixtures;

    #[test]
    fn the_table_and_chart_of_two_cars_pacing_for_the_green() {
        let app = fixtures::with_telemetry();
        let picked = app.selected_car();
        let backend = ratatui::backend::TestBackend::new(100, 14);
        let mut t = ratatui::Terminal::new(backend).expect("terminal");
        t.draw(|f| {
            let [table, chart] =
                ratatui::layout::Layout::vertical([Constraint::Length(5), Constraint::Min(8)])
                    .areas(f.area());
            draw_table(f, table, &app.cars, picked, true, app.all_stop);
            draw_chart(f, chart, &app.cars, picked, app.now_s);
        })
        .expect("draw");
        insta::assert_snapshot!(fixtures::text(t.backend()));
        let car1 = &app.cars["car1"];
        assert_eq!(car1.history.len(), 80, "a sample per status, 40 s of them");
        assert_eq!(car1.red_crossings, 0);
    }
}
