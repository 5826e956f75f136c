//! Simulator throughput: vehicle-steps per second (dynamics, path following,
//! route progress, car following, the driver with its advisor, and the
//! light lookup all included) on the campus lot and on the SUMO-comparable
//! arterials, and the wall time of the paper's whole matrix.
//!
//! `cargo bench -p vehicle --bench sim`

use divan::counter::ItemsCount;
use divan::{black_box, Bencher};
use rsu::{Mode, SignalPlan};
use vehicle::arterial::Arterials;
use vehicle::experiment::{self, PAPER_CONFIGS};
use vehicle::sim::VehicleSpec;
use vehicle::{DriverKind, SimConfig, World};
use waypoints::builtin::campus_lot;

fn main() {
    divan::main();
}

/// Steps per measured sample.
const STEPS: usize = 20;

/// `n` cars on the campus lot, spread evenly over both loops (at most 16:
/// the lot's loops hold no more without touching).
fn world(n: usize) -> World {
    let course = campus_lot();
    let lanes = [("northbound", 75.6), ("southbound", 101.9)];
    let specs: Vec<VehicleSpec> = (0..n)
        .map(|i| {
            let (lane, len) = lanes[i % 2];
            VehicleSpec {
                name: format!("car{i}"),
                lane: lane.into(),
                driver: DriverKind::ALL[(i / 2) % 4],
                start_m: len * (i / 2) as f64 / (n / 2).max(1) as f64,
                start_speed_mps: 2.0,
                laps: 0.0,
            }
        })
        .collect();
    let plan = SignalPlan::fixed(&["northbound", "southbound"], Mode::Crosswalk, 25.0, 25.0)
        .expect("plan");
    let cfg = SimConfig {
        record: false,
        t_max_s: f64::INFINITY,
        ..SimConfig::default()
    };
    let mut w = World::new(&course, plan, &specs, cfg).expect("world");
    for _ in 0..100 {
        w.step();
    }
    w
}

#[divan::bench(args = [2, 16])]
fn vehicle_steps(bencher: Bencher, n: usize) {
    let mut w = world(n);
    bencher.counter(ItemsCount::new(n * STEPS)).bench_local(|| {
        for _ in 0..STEPS {
            w.step();
        }
    });
}

/// The SUMO-comparable scenario ([`Arterials`]): ten 6 km loops with
/// twelve lights each, 1,000 or 10,000 cars, car following, GPS off.
fn arterial_world(cars_per_loop: usize) -> World {
    let a = Arterials {
        cars_per_loop,
        ..Arterials::default()
    };
    let mut w = a
        .world(std::time::Duration::from_millis(100), 0)
        .expect("world");
    for _ in 0..300 {
        w.step();
    }
    w
}

#[divan::bench(args = [1, 100, 1000])]
fn arterial_steps(bencher: Bencher, cars_per_loop: usize) {
    let mut w = arterial_world(cars_per_loop);
    let n = w.vehicles.len();
    bencher.counter(ItemsCount::new(n * STEPS)).bench_local(|| {
        for _ in 0..STEPS {
            w.step();
        }
    });
}

#[divan::bench(sample_count = 20)]
fn paper_matrix() {
    let course = campus_lot();
    for c in PAPER_CONFIGS {
        for d in DriverKind::ALL {
            black_box(experiment::run(&course, c, d, &SimConfig::default()).expect("run"));
        }
    }
}
