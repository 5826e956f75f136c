//! Velocity and acceleration against time, per light config and lane, like
//! the paper's figures; PNG and SVG.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use vehicle::experiment::Run;
use vehicle::DriverKind;

/// Register the embedded DejaVu font once (PNG text needs a font file;
/// this keeps the plots free of system fonts).
fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // A font that fails to register only costs the plot its labels.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

fn colour(d: DriverKind) -> RGBColor {
    match d {
        DriverKind::Human => RGBColor(200, 60, 40),
        DriverKind::NonAdaptive => RGBColor(120, 120, 120),
        DriverKind::Paper => RGBColor(40, 90, 200),
        DriverKind::Glide => RGBColor(30, 150, 60),
    }
}

/// The series' names and colours in a box.
/// A time axis and a `y` axis named `y_desc`, labelled alike in every
/// plot.
fn axes<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    y_desc: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_desc)
        .label_style(("sans-serif", 12))
        .draw()
}

fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, runs: &[&Run]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing {title}: {e:?}");
    root.fill(&WHITE).map_err(e)?;
    let t_max = runs
        .iter()
        .filter_map(|r| r.trajectory.last())
        .map(|s| s.t_s)
        .fold(10.0, f64::max);
    let panels = root.split_evenly((2, 1));
    for (k, panel) in panels.iter().enumerate() {
        let (label, range, pick): (&str, std::ops::Range<f64>, fn(&vehicle::sim::Sample) -> f64) =
            if k == 0 {
                ("velocity (m/s)", 0.0..3.5, |s| s.v_mps)
            } else {
                ("acceleration (m/s²)", -2.0..2.0, |s| s.a_mps2)
            };
        let mut chart = ChartBuilder::on(panel)
            .caption(
                if k == 0 {
                    title.to_owned()
                } else {
                    String::new()
                },
                ("sans-serif", 18),
            )
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..t_max, range)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(label)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        for r in runs {
            let c = colour(r.driver);
            chart
                .draw_series(LineSeries::new(
                    r.trajectory.iter().map(|s| (s.t_s, pick(s))),
                    c.stroke_width(2),
                ))
                .map_err(e)?
                .label(r.driver.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
        }
        legend(&mut chart).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Write `<stem>.png` and `<stem>.svg` into `dir` with the two drawings;
/// returns the paths.
fn png_and_svg(
    dir: &Path,
    stem: &str,
    png: impl FnOnce(&Path) -> Result<()>,
    svg: impl FnOnce(&Path) -> Result<()>,
) -> Result<Vec<PathBuf>> {
    font();
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let (png_path, svg_path) = (
        dir.join(format!("{stem}.png")),
        dir.join(format!("{stem}.svg")),
    );
    png(&png_path).with_context(|| format!("writing {}", png_path.display()))?;
    svg(&svg_path).with_context(|| format!("writing {}", svg_path.display()))?;
    Ok(vec![png_path, svg_path])
}

/// Velocity and acceleration of `runs`, as `<stem>.png` and `<stem>.svg`
/// in `dir`; returns the paths.
pub fn velocity_and_acceleration(
    dir: &Path,
    stem: &str,
    title: &str,
    runs: &[&Run],
) -> Result<Vec<PathBuf>> {
    const SIZE: (u32, u32) = (900, 600);
    png_and_svg(
        dir,
        stem,
        |p| {
            draw(
                &BitMapBackend::new(p, SIZE).into_drawing_area(),
                title,
                runs,
            )
        },
        |p| draw(&SVGBackend::new(p, SIZE).into_drawing_area(), title, runs),
    )
}

fn driver_colour(name: &str) -> RGBColor {
    match name {
        "paper" => colour(DriverKind::Paper),
        "glide" => colour(DriverKind::Glide),
        _ => RGBColor(150, 40, 170),
    }
}

/// A car's approaches to a stop line as separate lines: a new one where
/// the distance is unknown or jumps up (the next lap's approach).
fn approaches(points: impl Iterator<Item = (f64, Option<f64>)>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (t, d) in points {
        match d {
            Some(d) => {
                let current = out
                    .last_mut()
                    .filter(|l| l.last().is_none_or(|&(_, last)| d <= last + 1.0));
                match current {
                    Some(l) => l.push((t, d)),
                    None => out.push(vec![(t, d)]),
                }
            }
            None => {
                if out.last().is_some_and(|l| !l.is_empty()) {
                    out.push(Vec::new());
                }
            }
        }
    }
    out.retain(|l| !l.is_empty());
    out
}

/// One driving-lesson scenario: speed against time, and the time-space
/// diagram (distance to the stop line against time, the light as a bar
/// on the line), each driver a colour.
fn draw_lesson<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    s: &lessons::drive::ScenarioScore,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing {title}: {e:?}");
    root.fill(&WHITE).map_err(e)?;
    let t_max = s
        .runs
        .iter()
        .filter_map(|r| r.trajectory.last())
        .map(|p| p.t_s)
        .fold(10.0, f64::max);
    let panels = root.split_evenly((2, 1));
    let mut speed = ChartBuilder::on(&panels[0])
        .caption(title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..t_max, 0.0..3.5)
        .map_err(e)?;
    axes(&mut speed, "speed (m/s)").map_err(e)?;
    let mut space = ChartBuilder::on(&panels[1])
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..t_max, -2.0..80.0)
        .map_err(e)?;
    axes(&mut space, "to the stop line (m)").map_err(e)?;
    // The light at the line, from the first run's lamp.
    if let Some(first) = s.runs.first() {
        for w in first.trajectory.windows(2) {
            let c = if w[0].green {
                RGBColor(30, 170, 60)
            } else {
                RGBColor(210, 40, 40)
            };
            space
                .draw_series(std::iter::once(Rectangle::new(
                    [(w[0].t_s, -1.5), (w[1].t_s, 0.0)],
                    c.filled(),
                )))
                .map_err(e)?;
        }
    }
    for r in &s.runs {
        let c = driver_colour(&r.driver);
        let width = if r.driver == "yours" { 3 } else { 1 };
        speed
            .draw_series(LineSeries::new(
                r.trajectory.iter().map(|p| (p.t_s, p.v_mps)),
                c.stroke_width(width),
            ))
            .map_err(e)?
            .label(r.driver.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
        for line in approaches(r.trajectory.iter().map(|p| (p.t_s, p.to_stop_m))) {
            space
                .draw_series(LineSeries::new(line, c.stroke_width(width)))
                .map_err(e)?;
        }
    }
    legend(&mut speed).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Write a driving-lesson scenario's plots, `<stem>.png` and `<stem>.svg`.
pub fn lesson_scenario(
    dir: &Path,
    stem: &str,
    title: &str,
    s: &lessons::drive::ScenarioScore,
) -> Result<Vec<PathBuf>> {
    const SIZE: (u32, u32) = (900, 700);
    png_and_svg(
        dir,
        stem,
        |p| draw_lesson(&BitMapBackend::new(p, SIZE).into_drawing_area(), title, s),
        |p| draw_lesson(&SVGBackend::new(p, SIZE).into_drawing_area(), title, s),
    )
}

/// A colour per car of a session (the console's order).
fn car_colour(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(0, 150, 170),
        RGBColor(180, 40, 160),
        RGBColor(200, 140, 0),
        RGBColor(40, 70, 200),
        RGBColor(60, 160, 60),
        RGBColor(210, 70, 70),
    ];
    C[i % C.len()]
}

/// Group `g`'s light as a band from `y` to the line, over `[t0, t1]`.
fn light_band<DB: DrawingBackend>(
    space: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    s: &crate::session::Session,
    g: usize,
    (t0, t1): (f64, f64),
    y: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for w in s.light.at.windows(2) {
        let state = w[0].1.get(g).copied().unwrap_or(rsu::LightState::Dark);
        let c = match state {
            rsu::LightState::Green => RGBColor(30, 170, 60),
            rsu::LightState::Red => RGBColor(210, 40, 40),
            rsu::LightState::Yellow => RGBColor(230, 190, 0),
            rsu::LightState::Dark => RGBColor(120, 120, 120),
        };
        let (a, b) = (w[0].0.max(t0), w[1].0.min(t1));
        if b > a {
            space.draw_series(std::iter::once(Rectangle::new(
                [(a, y), (b, 0.0)],
                c.filled(),
            )))?;
        }
    }
    Ok(())
}

/// A session: every car's speed, then one time-space diagram per signal
/// group (distance to the stop line against time for the cars approaching
/// it, the group's red and green as a band on the line).
/// A session's axes: its time span (10 s when it has none), the top of
/// its speed axis and of its distance axis (at most 150 m).
fn session_span(s: &crate::session::Session) -> (f64, f64, f64, f64) {
    let samples = || s.cars.iter().flat_map(|c| c.samples.iter());
    let t0 = samples().map(|p| p.t_s).fold(f64::INFINITY, f64::min);
    let t1 = samples().map(|p| p.t_s).fold(f64::NEG_INFINITY, f64::max);
    let (t0, t1) = if t0.is_finite() && t1 > t0 {
        (t0, t1)
    } else {
        (0.0, 10.0)
    };
    let v_max = samples().map(|p| p.v_mps).fold(3.0, f64::max) * 1.1;
    let d_max = samples()
        .filter_map(|p| p.to_stop_m)
        .fold(10.0, f64::max)
        .min(150.0);
    (t0, t1, v_max, d_max)
}

fn draw_session<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    s: &crate::session::Session,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing {title}: {e:?}");
    root.fill(&WHITE).map_err(e)?;
    let (t0, t1, v_max, d_max) = session_span(s);
    let panels = root.split_evenly((1 + s.groups.len(), 1));
    let mut speed = ChartBuilder::on(&panels[0])
        .caption(title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(45)
        .build_cartesian_2d(t0..t1, 0.0..v_max)
        .map_err(e)?;
    axes(&mut speed, "speed (m/s)").map_err(e)?;
    for (i, c) in s.cars.iter().enumerate() {
        let col = car_colour(i);
        speed
            .draw_series(LineSeries::new(
                c.samples.iter().map(|p| (p.t_s, p.v_mps)),
                col.stroke_width(2),
            ))
            .map_err(e)?
            .label(c.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], col.stroke_width(2)));
    }
    legend(&mut speed).map_err(e)?;
    for (g, name) in s.groups.iter().enumerate() {
        let mut space = ChartBuilder::on(&panels[g + 1])
            .caption(format!("{name}: time-space"), ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(45)
            .build_cartesian_2d(t0..t1, -0.06 * d_max..d_max)
            .map_err(e)?;
        axes(&mut space, "to the stop line (m)").map_err(e)?;
        light_band(&mut space, s, g, (t0, t1), -0.05 * d_max).map_err(e)?;
        for (i, c) in s.cars.iter().enumerate() {
            let col = car_colour(i);
            // Only while it heads for this group's line.
            let points = c
                .samples
                .iter()
                .map(|p| (p.t_s, p.to_stop_m.filter(|_| p.group == Some(g))));
            for line in approaches(points) {
                space
                    .draw_series(LineSeries::new(
                        line.into_iter().map(|(t, d)| (t, d.min(d_max))),
                        col.stroke_width(2),
                    ))
                    .map_err(e)?;
            }
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

/// A session's speed plot and time-space diagrams, `<stem>.png` and
/// `<stem>.svg` in `dir`.
pub fn session(dir: &Path, stem: &str, s: &crate::session::Session) -> Result<Vec<PathBuf>> {
    let size = (
        1000,
        280 + 240 * u32::try_from(s.groups.len()).unwrap_or(4).min(8),
    );
    let title = format!("session {stem}: {}", s.course.name);
    png_and_svg(
        dir,
        stem,
        |p| draw_session(&BitMapBackend::new(p, size).into_drawing_area(), &title, s),
        |p| draw_session(&SVGBackend::new(p, size).into_drawing_area(), &title, s),
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn approaches_break_where_the_distance_is_unknown_or_jumps_up() {
        let pts = [
            (0.0, Some(5.0)),
            (1.0, Some(4.0)),
            (2.0, None),
            (3.0, Some(80.0)),
            (4.0, Some(79.5)),
            (5.0, Some(79.0)),
            (6.0, Some(100.0)),
        ];
        let lines = super::approaches(pts.into_iter());
        assert_eq!(
            lines,
            vec![
                vec![(0.0, 5.0), (1.0, 4.0)],
                vec![(3.0, 80.0), (4.0, 79.5), (5.0, 79.0)],
                vec![(6.0, 100.0)],
            ]
        );
        assert!(super::approaches(std::iter::once((0.0, None))).is_empty());
    }
}

/// One driver (or glide at one weight) on the travel-time/∫|a|dt plane.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoPoint {
    pub label: String,
    pub driver: DriverKind,
    /// Mean time from the start to the fair end of run, s.
    pub travel_s: f64,
    /// Mean ∫|a|dt over that span, m/s.
    pub abs_accel: f64,
}

/// The points no other beats on both axes, fastest first.
#[must_use]
pub fn pareto_front(points: &[ParetoPoint]) -> Vec<&ParetoPoint> {
    let mut sorted: Vec<&ParetoPoint> = points.iter().collect();
    sorted.sort_by(|a, b| {
        a.travel_s
            .total_cmp(&b.travel_s)
            .then(a.abs_accel.total_cmp(&b.abs_accel))
    });
    let mut best = f64::INFINITY;
    sorted
        .into_iter()
        .filter(|p| {
            let keep = p.abs_accel < best;
            best = best.min(p.abs_accel);
            keep
        })
        .collect()
}

fn draw_pareto<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    points: &[ParetoPoint],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing {title}: {e:?}");
    root.fill(&WHITE).map_err(e)?;
    let (t0, t1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.travel_s), b.max(p.travel_s))
        });
    let a1 = points.iter().map(|p| p.abs_accel).fold(0.0, f64::max);
    let pad = ((t1 - t0) * 0.1).max(1.0);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d((t0 - pad)..(t1 + pad), 0.0..(a1 * 1.15).max(1.0))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("travel time to the fair end of run, s (mean)")
        .y_desc("∫|a|dt, m/s (mean)")
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    let front: Vec<(f64, f64)> = pareto_front(points)
        .iter()
        .map(|p| (p.travel_s, p.abs_accel))
        .collect();
    chart
        .draw_series(LineSeries::new(front, BLACK.mix(0.5).stroke_width(1)))
        .map_err(e)?
        .label("Pareto frontier")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.mix(0.5)));
    for p in points {
        let c = colour(p.driver);
        chart
            .draw_series(std::iter::once(Circle::new(
                (p.travel_s, p.abs_accel),
                5,
                c.filled(),
            )))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                p.label.clone(),
                (p.travel_s, p.abs_accel),
                ("sans-serif", 12).into_font().color(&c),
            )))
            .map_err(e)?;
    }
    legend(&mut chart).map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Travel time against ∫|a|dt of each driver (and glide at each weight),
/// with the Pareto frontier, as `<stem>.png` and `<stem>.svg` in `dir`.
pub fn pareto(dir: &Path, stem: &str, title: &str, points: &[ParetoPoint]) -> Result<Vec<PathBuf>> {
    const SIZE: (u32, u32) = (800, 560);
    png_and_svg(
        dir,
        stem,
        |p| {
            draw_pareto(
                &BitMapBackend::new(p, SIZE).into_drawing_area(),
                title,
                points,
            )
        },
        |p| draw_pareto(&SVGBackend::new(p, SIZE).into_drawing_area(), title, points),
    )
}
