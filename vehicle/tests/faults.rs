//! The fault sweep as a test: 200 randomized runs of every fault kind
//! (SPaT loss 0–50 %, latency 0–1 s, outages, duplicates and reordering,
//! GPS noise and spikes, RSU restarts) on the paper's lot, each with its
//! clean twin: no red-light crossing, no collision, every car finishes.
//! And the target: under 30 % SPaT loss, glide keeps at least 80 % of its
//! ∫|a|dt reduction against the human, with no stop added.

use vehicle::faults::{loss_table, loss_target, sweep, table};

#[test]
fn two_hundred_runs_of_every_fault_cross_no_red_and_collide_never() {
    let course = waypoints::builtin::campus_lot();
    // Seed 24 found a crossing by one step (an arrival as the green ended).
    let other = sweep(&course, 200, 24).expect("sweep");
    for r in &other {
        assert_eq!(
            r.red_light_crossings + r.collisions + r.clean_crossings,
            0,
            "seed 24:\n{}",
            table(&other)
        );
    }
    let rows = sweep(&course, 200, 1).expect("sweep");
    let shown = table(&rows);
    eprintln!("{shown}");
    for r in &rows {
        assert_eq!(r.runs, 200);
        assert_eq!(r.red_light_crossings, 0, "{}:\n{shown}", r.kind);
        assert_eq!(r.collisions, 0, "{}:\n{shown}", r.kind);
        assert_eq!(r.clean_crossings, 0, "{} (clean twins):\n{shown}", r.kind);
        assert_eq!(r.unfinished, 0, "{}:\n{shown}", r.kind);
        // A fault never makes driving smoother than its clean twin by
        // much (a sweep that injected nothing would read 0 % everywhere).
        assert!(
            r.abs_accel_fault >= r.abs_accel_clean * 0.98,
            "{}:\n{shown}",
            r.kind
        );
    }
    // The faults are felt: outages and latency cost stops and ∫|a|dt.
    let outage = rows
        .iter()
        .find(|r| r.kind.name().starts_with("outages"))
        .unwrap();
    assert!(outage.stops_fault > outage.stops_clean, "{shown}");
}

#[test]
fn under_thirty_percent_loss_glide_keeps_its_reduction_and_adds_no_stop() {
    let course = waypoints::builtin::campus_lot();
    let rows = loss_target(&course, 0.3, 10).expect("loss target");
    let shown = loss_table(0.3, &rows);
    eprintln!("{shown}");
    for r in &rows {
        assert!(r.kept() >= 0.8, "{}:\n{shown}", r.config);
        assert!(r.stops_loss <= r.stops_clean, "{}:\n{shown}", r.config);
    }
}

/// The sweep on a course of loops and an open lane, with platoons, in
/// each mode: the lot's two loops (four-way: conflicting approaches) and a
/// 300 m corridor with two lights, four cars queued on every lane.
#[test]
fn platoons_on_loops_and_an_open_lane_in_both_modes_cross_no_red_and_collide_never() {
    use vehicle::faults::{sweep_with, SweepOptions};
    let course = waypoints::builtin::lot_and_corridor();
    assert!(waypoints::validate::validate(&course).is_empty());
    for mode in [rsu::Mode::Crosswalk, rsu::Mode::FourWay] {
        let opts = SweepOptions {
            mode: Some(mode),
            cars_per_lane: 4,
        };
        let rows = sweep_with(&course, 20, 3, opts).expect("sweep");
        let shown = table(&rows);
        eprintln!("{mode:?}\n{shown}");
        for r in &rows {
            assert_eq!(r.red_light_crossings, 0, "{mode:?} {}:\n{shown}", r.kind);
            assert_eq!(r.collisions, 0, "{mode:?} {}:\n{shown}", r.kind);
            assert_eq!(r.clean_crossings, 0, "{mode:?} {}:\n{shown}", r.kind);
            assert_eq!(r.unfinished, 0, "{mode:?} {}:\n{shown}", r.kind);
        }
    }
}

/// The sweep on open corridors at 11.1 m/s: two 1.5 km lanes, three
/// lights each, ten cars queued on each, in both modes.
#[test]
fn platoons_on_fast_open_corridors_cross_no_red_and_collide_never() {
    use vehicle::faults::{sweep_with, SweepOptions};
    let course = vehicle::arterial::Arterials {
        length_m: 1500.0,
        lights_per_loop: 3,
        ..vehicle::arterial::Arterials::corridors(2, 1, vehicle::DriverKind::Glide)
    }
    .course();
    for mode in [rsu::Mode::Crosswalk, rsu::Mode::FourWay] {
        let opts = SweepOptions {
            mode: Some(mode),
            cars_per_lane: 10,
        };
        let rows = sweep_with(&course, 4, 5, opts).expect("sweep");
        let shown = table(&rows);
        eprintln!("{mode:?}\n{shown}");
        assert_eq!(vehicle::faults::unsafe_runs(&rows), 0, "{mode:?}:\n{shown}");
        assert!(rows.iter().all(|r| r.unfinished == 0), "{mode:?}:\n{shown}");
    }
}
