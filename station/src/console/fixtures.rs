//! Consoles in known states, for the tests and the benches alike: the
//! built-in lot with its crosswalk light, two cars pacing for the green,
//! or a hundred cars with a full minute of history each.

use ratatui::backend::TestBackend;
use rsu::{LightState, Mode, PlanConfig};

use super::{Action, App, Approach, Car, LightAction, Process, ProcessAction};

/// The built-in lot's plan: crosswalk, 25 s green and red.
#[must_use]
pub fn plan() -> PlanConfig {
    PlanConfig::fixed(["northbound", "southbound"], Mode::Crosswalk, 25.0, 25.0)
}

/// A console on the built-in lot, nothing heard yet.
///
/// # Panics
/// If the built-in course does not make a route (a test failure).
#[must_use]
pub fn app() -> App {
    let course = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&course).expect("the built-in course makes a route");
    App::new("sim-crosswalk", &route, &plan())
}

/// A test terminal's text, each line without its trailing blanks.
#[must_use]
pub fn text(backend: &TestBackend) -> String {
    let buf = backend.buffer();
    let (w, h) = (buf.area.width, buf.area.height);
    (0..h)
        .map(|y| {
            (0..w)
                .map(|x| buf[(x, y)].symbol().to_owned())
                .collect::<String>()
                .trim_end()
                .to_owned()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The whole screen drawn at `w`×`h`, as text.
///
/// # Panics
/// If the test terminal cannot draw (a test failure).
#[must_use]
pub fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = ratatui::Terminal::new(TestBackend::new(w, h)).expect("terminal");
    t.draw(|f| app.draw(f)).expect("draw");
    text(t.backend())
}

/// The crosswalk light at `t`: green for the first 25 s of each 50.
#[must_use]
pub fn crosswalk_at(t: f64) -> Vec<Approach> {
    let phase = t.rem_euclid(50.0);
    let (state, left, next) = if phase < 25.0 {
        (LightState::Green, 25.0 - phase, LightState::Red)
    } else {
        (LightState::Red, 50.0 - phase, LightState::Green)
    };
    ["northbound", "southbound"]
        .into_iter()
        .map(|name| Approach {
            name: name.into(),
            state,
            time_left_s: Some(left),
            next: Some((next, Some(25.0))),
            queue: Vec::new(),
        })
        .collect()
}

/// The crosswalk light at `t` as the console hears it.
#[must_use]
pub fn lights(t: f64) -> Action {
    LightAction::Lights(crosswalk_at(t)).into()
}

/// A car's status at `s_m` along `lane` of the course.
///
/// # Panics
/// If the lane is not in the course (a test failure).
#[must_use]
pub fn status_on(
    route: &waypoints::Route,
    (name, lane): (&str, &str),
    s_m: f64,
    (v, target): (f64, f64),
    advisory: &str,
) -> Action {
    let l = route.lane(lane).expect("a lane of the course");
    let (p, d) = l.line.pose_at(s_m);
    Action::Status {
        car: name.into(),
        car_state: Box::new(Car {
            lane: lane.into(),
            driver: "glide".into(),
            speed_mps: v,
            target_mps: target,
            to_stop_m: l.next_stop(s_m).map(|n| n.distance_m),
            advisory: advisory.into(),
            spat_age_s: Some(0.04),
            position: Some((p.east_m, p.north_m)),
            heading_rad: Some(d.north_m.atan2(d.east_m)),
            ..Car::default()
        }),
    }
}

/// 40 s of a session: two cars pacing for the green, the light cycling,
/// the simulator and the rsu running.
#[must_use]
pub fn with_telemetry() -> App {
    let mut a = app();
    let route = a.lot.0.clone();
    let mut s = [2.0, 2.0];
    for k in 0..80 {
        let t = f64::from(k) * 0.5;
        a.update(Action::Tick(t));
        a.update(lights(t));
        a.update(
            LightAction::Plan {
                cycle_s: Some(50.0),
                pending: false,
            }
            .into(),
        );
        for (i, (name, lane, v, target)) in [
            ("car1", "northbound", 1.5 * (t / 4.0).min(1.0), 1.5),
            ("car2", "southbound", 2.0 * (t / 4.0).min(1.0), 2.0),
        ]
        .into_iter()
        .enumerate()
        {
            s[i] += v * 0.5;
            let advisory = if i == 0 { "glide" } else { "cruise" };
            a.update(status_on(&route, (name, lane), s[i], (v, target), advisory));
        }
    }
    let running = |name: &str, last_line: &str| Process {
        name: name.into(),
        state: "running (pid N)".into(),
        last_line: last_line.into(),
        ..Process::default()
    };
    a.update(
        ProcessAction::Table(vec![
            running("sim", "simulation running"),
            running("rsu", "phase change"),
        ])
        .into(),
    );
    a
}

/// Car `c` of a hundred at `t`: on lane `c % 2`, 1.7 m behind the one
/// before, about 1.5 m/s.
#[must_use]
pub fn status(route: &waypoints::Route, c: u32, t: f64) -> Action {
    let lane = &route.lanes()[(c % 2) as usize];
    let s = f64::from(c) * 1.7 + 1.5 * t;
    let (p, d) = lane.line.pose_at(lane.line.wrap_s(s));
    Action::Status {
        car: format!("car{c:03}"),
        car_state: Box::new(Car {
            lane: lane.name.clone(),
            driver: "glide".into(),
            speed_mps: 1.5 + 0.5 * (t + f64::from(c)).sin(),
            target_mps: 2.0,
            to_stop_m: lane.next_stop(lane.line.wrap_s(s)).map(|n| n.distance_m),
            advisory: "glide".into(),
            spat_age_s: Some(0.05),
            position: Some((p.east_m, p.north_m)),
            heading_rad: Some(d.north_m.atan2(d.east_m)),
            ..Car::default()
        }),
    }
}

/// The benches' load: 100 cars on the lot's two lanes, a full minute of
/// 20 Hz history each, the light cycling (10 Hz SPaT).
#[must_use]
pub fn busy_app() -> App {
    let mut app = app();
    app.scenario = "bench".into();
    let route = app.lot.0.clone();
    for k in 0..1200 {
        let t = f64::from(k) * 0.05;
        app.update(Action::Tick(t));
        if k % 2 == 0 {
            app.update(lights(t));
        }
        for c in 0..100 {
            app.update(status(&route, c, t));
        }
    }
    app
}
