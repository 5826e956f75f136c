//! The paper's real waypoint files: load, validate, measure and track.
//!
//! Expected figures were computed independently of this code (a short Python
//! script with the same haversine formula and radius, summing consecutive
//! waypoints; the zone's end projected in an equirectangular plane):
//!
//! | lane       | points | loop length m | wp0 → stop m | zone m |
//! |------------|--------|---------------|--------------|--------|
//! | northbound | 30     | 74.595974     | 71.691245    | 8.758  |
//! | eastbound  | 33     | 101.414893    | 98.109331    | 8.444  |

use system_tests::paper_waypoints;
use waypoints::yaml::{self, Format};
use waypoints::{Enu, Route, Tracker};

struct Expect {
    lane: &'static str,
    points: usize,
    length_m: f64,
    stop_m: f64,
    zone_m: f64,
}

const EXPECT: [Expect; 2] = [
    Expect {
        lane: "northbound",
        points: 30,
        length_m: 74.595_974,
        stop_m: 71.691_245,
        zone_m: 8.758,
    },
    Expect {
        lane: "eastbound",
        points: 33,
        length_m: 101.414_893,
        stop_m: 98.109_331,
        zone_m: 8.444,
    },
];

#[test]
fn each_paper_file_loads_and_measures_as_computed_independently() {
    if system_tests::skip_without_reference() {
        return;
    }
    for e in &EXPECT {
        let (format, course) = yaml::load_course(&paper_waypoints(e.lane)).unwrap();
        assert_eq!(format, Format::Paper);
        let route = Route::new(&course).unwrap();
        let lane = route.lane(e.lane).unwrap();
        assert_eq!(lane.line.points().len(), e.points, "{}", e.lane);
        assert!(
            (lane.length_m() - e.length_m).abs() < 1e-5,
            "{}: {}",
            e.lane,
            lane.length_m()
        );
        let [stop] = lane.stops() else {
            panic!("one stop")
        };
        assert!(
            (stop.stop_m - e.stop_m).abs() < 1e-5,
            "{}: stop {}",
            e.lane,
            stop.stop_m
        );
        assert!(
            (stop.zone_m - e.zone_m).abs() < 0.02,
            "{}: zone {}",
            e.lane,
            stop.zone_m
        );
        // From the first waypoint, the stop point is the rest of the lap.
        let next = lane.next_stop(0.0).unwrap();
        assert!((next.distance_m - e.stop_m).abs() < 1e-5);
        // Just past the stop, the next one is a whole lap away.
        let past = lane.next_stop(e.stop_m + 0.5).unwrap();
        assert!((past.distance_m - (e.length_m - 0.5)).abs() < 1e-5);
        assert_eq!(past.stop.signal_group, e.lane);
    }
}

fn merged() -> waypoints::Course {
    let lanes: Vec<_> = ["northbound", "eastbound"]
        .iter()
        .map(|l| {
            (
                (*l).to_owned(),
                yaml::load_paper(&paper_waypoints(l)).expect("paper file loads"),
            )
        })
        .collect();
    yaml::course_from_paper("lot-h", &lanes).expect("lanes merge")
}

#[test]
fn both_lanes_merge_into_one_valid_course() {
    if system_tests::skip_without_reference() {
        return;
    }
    let course = merged();
    assert!(
        waypoints::validate(&course).is_empty(),
        "{:?}",
        waypoints::validate(&course)
    );
    let route = Route::new(&course).unwrap();
    assert_eq!(route.intersection_ids(), ["intersection"]);
    // Saved and loaded again, the course is the same.
    let text = yaml::course_to_string(&course).unwrap();
    let (format, again) = yaml::course_from_str(&text, "merged.yaml").unwrap();
    assert_eq!(format, Format::Course);
    assert_eq!(again, course);
}

/// Drive the inner lane with GPS noise past the outer lane, which runs
/// 3–4 m away through the intersection: progress never goes back, never
/// jumps to the other lane, and counts two laps.
#[test]
fn tracking_the_inner_lane_is_not_fooled_by_noise_or_the_outer_lane() {
    if system_tests::skip_without_reference() {
        return;
    }
    let route = Route::new(&merged()).unwrap();
    let nb = route.lane("northbound").unwrap();
    let eb = route.lane("eastbound").unwrap();
    let mut t = Tracker::at(nb, 0.0);
    let mut last = 0.0;
    let step = 0.224; // 2.24 m/s at 10 Hz
                      // Two laps less 5 m, so the noise cannot carry us over the start.
    let total = 2.0 * nb.length_m() - 5.0;
    let mut k = 0u32;
    let mut truth = 0.0;
    while truth + step < total {
        k += 1;
        truth = step * f64::from(k);
        let (p, _) = nb.line.pose_at(truth);
        // Deterministic noise up to ±1 m, and a pull towards the outer lane.
        let n = (f64::from(k) * 12.9898).sin() * 43_758.545;
        let wobble = (n - n.floor()) * 2.0 - 1.0;
        let q = eb.line.project(p);
        let (o, _) = eb.line.pose_at(q.s_m);
        let pull = if q.offset_m < 6.0 { 0.45 } else { 0.0 };
        let pos = Enu::new(
            p.east_m + wobble + pull * (o.east_m - p.east_m),
            p.north_m - wobble + pull * (o.north_m - p.north_m),
        );
        t.update(nb, pos);
        let odo = t.odometer_m(nb);
        assert!(odo >= last, "step {k}: went back from {last} to {odo}");
        assert!((odo - truth).abs() < 3.0, "step {k}: {odo} against {truth}");
        last = odo;
    }
    assert_eq!(t.laps(), 1);
    assert!((last - total).abs() < 3.0);
}
