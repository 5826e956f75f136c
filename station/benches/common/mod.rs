//! The console's load for the benches: 100 cars on the lot's two lanes,
//! a full minute of 20 Hz history each, the light cycling (10 Hz SPaT).

use station::console::{Action, App, Approach, Car};

/// An app with 100 cars on the lot's two lanes, a full minute of 20 Hz
/// history each, and the light cycling (10 Hz SPaT).
pub fn busy_app() -> App {
    let course = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&course).expect("course");
    let plan = rsu::PlanConfig {
        groups: vec!["northbound".into(), "southbound".into()],
        mode: rsu::Mode::Crosswalk,
        green_s: 25.0,
        red_s: 25.0,
        conflicts: Vec::new(),
        hold: rsu::Hold::AllRed,
    };
    let mut app = App::new("bench", &route, &plan);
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

pub fn lights(t: f64) -> Action {
    let phase = t.rem_euclid(50.0);
    let (state, left, next) = if phase < 25.0 {
        (rsu::LightState::Green, 25.0 - phase, rsu::LightState::Red)
    } else {
        (rsu::LightState::Red, 50.0 - phase, rsu::LightState::Green)
    };
    Action::Lights(
        ["northbound", "southbound"]
            .into_iter()
            .map(|name| Approach {
                name: name.into(),
                state,
                time_left_s: Some(left),
                next: Some((next, Some(25.0))),
            })
            .collect(),
    )
}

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
