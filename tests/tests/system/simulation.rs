//! The simulator and the paper's experiment on the built-in course.

use std::time::Duration;

use rsu::{Mode, SignalPlan};
use vehicle::experiment::{self, LightConfig, PAPER_CONFIGS};
use vehicle::signal::LightMode;
use vehicle::sim::{GpsConfig, VehicleSpec};
use vehicle::{DriverKind, SimConfig, World};
use waypoints::builtin::campus_lot;

fn matrix() -> Vec<experiment::Run> {
    let course = campus_lot();
    let mut runs = Vec::new();
    for c in PAPER_CONFIGS {
        for d in DriverKind::ALL {
            runs.extend(experiment::run(&course, c, d, &SimConfig::default()).expect("run"));
        }
    }
    runs
}

/// Glide's targets that the model can meet; see the README for the ones it
/// cannot (a departure from rest costs its cruise speed).
#[test]
fn glide_never_stops_or_runs_a_red_and_is_flat_where_the_paper_measures() {
    let runs = matrix();
    for r in runs.iter().filter(|r| r.driver == DriverKind::Glide) {
        let tag = format!("{} {}", r.config, r.lane);
        assert!(r.finished, "{tag}: finished");
        assert_eq!(r.figures.stops, 0, "{tag}: stops");
        assert_eq!(r.red_light_violations, 0, "{tag}: violations");
        let red = experiment::reductions(r, &runs).unwrap();
        assert!(red.vs_human_window_pct.unwrap() >= 95.0, "{tag}: {red:?}");
        if let Some(na) = red.vs_nonadaptive_cruise_pct {
            assert!(na >= 90.0, "{tag}: {red:?}");
        }
    }
    for r in runs.iter().filter(|r| r.driver != DriverKind::Human) {
        assert_eq!(
            r.red_light_violations, 0,
            "{} {} {}",
            r.driver, r.config, r.lane
        );
    }
}

#[test]
fn the_same_inputs_give_bit_identical_runs() {
    let course = campus_lot();
    let cfg = SimConfig {
        gps: GpsConfig {
            noise_sd_m: 1.0,
            outlier_prob: 0.05,
            ..GpsConfig::default()
        },
        ..SimConfig::default()
    };
    let c = LightConfig {
        green_s: 25.0,
        red_s: 25.0,
    };
    let a = experiment::run(&course, c, DriverKind::Human, &cfg).unwrap();
    let b = experiment::run(&course, c, DriverKind::Human, &cfg).unwrap();
    for (x, y) in a.iter().zip(&b) {
        let bits = |r: &experiment::Run| {
            r.trajectory
                .iter()
                .map(|s| (s.v_mps.to_bits(), s.x_m.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(x), bits(y));
    }
    let other =
        experiment::run(&course, c, DriverKind::Human, &SimConfig { seed: 2, ..cfg }).unwrap();
    assert_ne!(
        a[0].trajectory.last().map(|s| s.x_m),
        other[0].trajectory.last().map(|s| s.x_m),
        "another seed, another human"
    );
}

#[test]
fn gps_fixes_follow_the_car_with_the_configured_noise() {
    let course = campus_lot();
    let plan =
        SignalPlan::fixed(&["northbound", "southbound"], Mode::Crosswalk, 25.0, 25.0).unwrap();
    let spec = VehicleSpec {
        name: "car".into(),
        lane: "southbound".into(),
        driver: DriverKind::Glide,
        start_m: 10.0,
        start_speed_mps: 0.0,
        laps: 1.0,
    };
    let cfg = SimConfig {
        gps: GpsConfig {
            noise_sd_m: 0.5,
            ..GpsConfig::default()
        },
        ..SimConfig::default()
    };
    let mut world = World::new(&course, plan, &[spec], cfg).unwrap();
    world.run();
    let v = &world.vehicles[0];
    assert!(v.finished_at_s().is_some());
    let frame = world.route().frame();
    // 10 Hz fixes at a 50 ms step: one fix every other sample.
    assert!((v.gps.len() as f64 - v.trajectory.len() as f64 / 2.0).abs() <= 1.0);
    let errs: Vec<f64> = v
        .gps
        .iter()
        .map(|f| {
            let s = v
                .trajectory
                .iter()
                .find(|s| (s.t_s - f.t_s).abs() < 1e-9)
                .unwrap();
            frame
                .to_local(f.position)
                .distance_m(waypoints::Enu::new(s.x_m, s.y_m))
        })
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    // Two axes of 0.5 m: the radial RMS is 0.5·√2.
    assert!((rms - 0.5 * 2f64.sqrt()).abs() < 0.08, "rms {rms}");
}

/// A link cut mid-run: the paper's rule falls back to its target speed,
/// glide keeps planning on the prediction; neither runs the red.
#[test]
fn a_lost_link_is_noticed_within_the_timeout() {
    let course = campus_lot();
    let cfg = SimConfig {
        link_outages_s: vec![(20.0, 200.0)],
        ..SimConfig::default()
    };
    let c = LightConfig {
        green_s: 25.0,
        red_s: 25.0,
    };
    let runs = experiment::run(&course, c, DriverKind::Glide, &cfg).unwrap();
    for r in &runs {
        assert_eq!(r.red_light_violations, 0, "{}", r.lane);
        assert!(r.finished);
    }
    // The advisory shows the loss once the last message is 300 ms old.
    let plan = c.plan(&course).unwrap();
    let spec = VehicleSpec {
        name: "car".into(),
        lane: "northbound".into(),
        driver: DriverKind::Paper,
        start_m: 0.0,
        start_speed_mps: 2.0,
        laps: 0.0,
    };
    let mut world = World::new(&course, plan, &[spec], cfg).unwrap();
    let (mut predicted_at, mut lost_at) = (None, None);
    while world.t_s() < 24.0 {
        world.step();
        let v = &world.vehicles[0];
        if predicted_at.is_none() && v.light_mode == LightMode::Predicted {
            predicted_at = Some(world.t_s());
        }
        if lost_at.is_none() && v.last.map(|c| c.advisory) == Some(vehicle::Advisory::Lost) {
            assert_eq!(v.light_mode, LightMode::Fallback);
            lost_at = Some(world.t_s());
        }
    }
    // Last message at 19.9 s: predicted once 0.3 s old, and stopping at
    // the line (lost) once the prediction's bound has passed.
    let predicted_at = predicted_at.expect("the loss is noticed");
    assert!(
        (20.2..=20.31).contains(&predicted_at),
        "noticed at {predicted_at}"
    );
    let lost_at = lost_at.expect("the fallback comes");
    let bound = 19.9 + vehicle::signal::PREDICT_FOR_S;
    assert!(
        (bound..=bound + 0.11).contains(&lost_at),
        "fell back at {lost_at}"
    );
    assert_eq!(world.config().spat_timeout, Duration::from_millis(300));
}

/// Wherever in the cycle the run starts, glide neither stops nor runs a red.
#[test]
fn glide_is_stop_free_over_the_light_phase_sweep() {
    let course = campus_lot();
    for c in PAPER_CONFIGS {
        for k in 0..10 {
            let cfg = SimConfig {
                light_offset_s: (c.green_s + c.red_s) * f64::from(k) / 10.0,
                ..SimConfig::default()
            };
            for r in experiment::run(&course, c, DriverKind::Glide, &cfg).expect("run") {
                let tag = format!("{} {} offset {}", c, r.lane, cfg.light_offset_s);
                assert!(r.finished, "{tag}");
                assert_eq!((r.figures.stops, r.red_light_violations), (0, 0), "{tag}");
            }
        }
    }
}
