//! The simulator and the paper's experiment on the built-in course.

use std::time::Duration;

use rsu::{Mode, SignalPlan};
use vehicle::experiment::{self, LightConfig, Traffic, PAPER_CONFIGS};
use vehicle::signal::LightMode;
use vehicle::sim::{GpsConfig, VehicleSpec};
use vehicle::{DriverKind, SimConfig, World};
use waypoints::builtin::campus_lot;

fn matrix(cars_per_lane: usize) -> Vec<experiment::Run> {
    let course = campus_lot();
    let mut runs = Vec::new();
    for c in PAPER_CONFIGS {
        for d in DriverKind::ALL {
            let traffic = Traffic { cars_per_lane };
            let (r, _) = experiment::run_traffic(&course, c, d, &experiment::comparison(), traffic)
                .expect("run");
            runs.extend(r);
        }
    }
    runs
}

/// Glide against the human with one car per lane, every driver capped at
/// the human's cruise, to the fair end of run: no stop, no red, no
/// collision, at least 95 % less ∫|a|dt in the paper's window, and at
/// least the human's average speed.
#[test]
fn glide_wins_on_comfort_and_speed_against_the_human() {
    let runs = matrix(1);
    for r in runs.iter().filter(|r| r.driver == DriverKind::Glide) {
        let tag = format!("{} {}", r.config, r.lane);
        assert!(r.finished && r.end_fair_s.is_some(), "{tag}: finished");
        assert_eq!(r.figures_fair.stops, 0, "{tag}: stops");
        assert_eq!((r.red_light_violations, r.collisions), (0, 0), "{tag}");
        let red = experiment::reductions(r, &runs).unwrap();
        assert!(
            red.vs_human_window_fair_pct.unwrap() >= 95.0,
            "{tag}: {red:?}"
        );
        assert!(
            red.speed_vs_human_fair_pct.unwrap() >= 100.0,
            "{tag}: {red:?}"
        );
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

/// Four cars per lane, queued at the line: nobody collides or runs a red,
/// and the platoon's glide cars never stop where the light lets a queue of
/// four through (40/10 and 25/25; at 10/40 the ten-second green passes
/// fewer cars than a loop brings, so queues cannot be avoided).
#[test]
fn platoons_never_collide_and_glide_platoons_flow_where_the_light_allows() {
    let runs = matrix(4);
    for r in &runs {
        let tag = format!("{} {} {}", r.driver, r.config, r.name);
        assert_eq!(r.collisions, 0, "{tag}: collisions");
        assert!(r.end_fair_s.is_some(), "{tag}: ends");
        assert!(r.min_gap_m >= 0.0, "{tag}: gap {}", r.min_gap_m);
        if r.driver != DriverKind::Human {
            assert_eq!(r.red_light_violations, 0, "{tag}: red");
        }
        if r.driver == DriverKind::Glide && r.config.green_s >= 25.0 {
            assert_eq!(r.figures_fair.stops, 0, "{tag}: stops");
        }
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

/// Wherever in the cycle the run starts, glide neither stops nor runs a
/// red, and its median saving in the paper's window stays at 95 % or more.
#[test]
fn glide_is_stop_free_over_the_light_phase_sweep() {
    let course = campus_lot();
    let mut savings = Vec::new();
    for c in PAPER_CONFIGS {
        for k in 0..10 {
            let cfg = SimConfig {
                light_offset_s: (c.green_s + c.red_s) * f64::from(k) / 10.0,
                ..experiment::comparison()
            };
            let glide = experiment::run(&course, c, DriverKind::Glide, &cfg).expect("run");
            let human = experiment::run(&course, c, DriverKind::Human, &cfg).expect("run");
            for r in &glide {
                let tag = format!("{} {} offset {}", c, r.lane, cfg.light_offset_s);
                assert!(r.end_fair_s.is_some(), "{tag}");
                assert_eq!(
                    (r.figures_fair.stops, r.red_light_violations),
                    (0, 0),
                    "{tag}"
                );
                let h = human.iter().find(|h| h.lane == r.lane).expect("human");
                savings.extend(vehicle::metrics::reduction_pct(
                    h.figures_fair.abs_accel_window,
                    r.figures_fair.abs_accel_window,
                ));
            }
        }
    }
    let median = vehicle::metrics::median(&mut savings).expect("runs");
    assert!(
        median >= 95.0,
        "median {median:.1} % over {} runs",
        savings.len()
    );
}

#[test]
fn traffic_bench_parses_its_arguments_and_runs_a_small_world() {
    let run = |args: &[&str]| {
        std::process::Command::new(system_tests::bin("traffic_bench"))
            .args(args)
            .output()
            .expect("traffic_bench runs")
    };
    let help = run(&["--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(help.status.success(), "{text}");
    for flag in ["--cars", "--seconds", "--threads", "--open", "--no-sumo"] {
        assert!(text.contains(flag), "--help names {flag}: {text}");
    }
    let bad = run(&["--cars", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--cars"));
    let small = run(&[
        "--no-sumo",
        "--loops",
        "2",
        "--cars",
        "20",
        "--seconds",
        "5",
        "--repeat",
        "1",
    ]);
    let out = String::from_utf8_lossy(&small.stdout);
    assert!(small.status.success(), "{out}");
    assert!(out.contains("ours") && out.contains("20 cars"), "{out}");
}
