//! Lesson 3: how far to the stop point, along the waypoints, ahead only.
//!
//! The car measures its distance to the intersection along its lane's
//! waypoints (about 3 m apart), not as the crow flies: the lane bends. It
//! finds where it is on the lane (the segment it is on, and how far along
//! it), then adds the rest of that segment and every segment up to the
//! stop point. Waypoints behind the car do not count.
//!
//! Fill in `distance_to_stop_m`, then `station lesson run 3`.

use waypoints::Enu;

// ANCHOR: exercise
/// Where `p` falls on the segment `a`→`b`: the share along it in [0, 1],
/// and how far `p` is from that point, m.
pub fn project(a: Enu, b: Enu, p: Enu) -> (f64, f64) {
    let (dx, dy) = (b.east_m - a.east_m, b.north_m - a.north_m);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p.east_m - a.east_m) * dx + (p.north_m - a.north_m) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = Enu::new(a.east_m + s * dx, a.north_m + s * dy);
    (s, q.distance_m(p))
}

/// The distance from `car` along `points` (an open lane, in driving order)
/// to `points[stop]`, m; `None` once the car is past the stop point.
pub fn distance_to_stop_m(points: &[Enu], car: Enu, stop: usize) -> Option<f64> {
    // TODO: find the segment nearest the car (with `project`), then add what is
    //   left of it and the segments after it up to `stop`.
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "project" => call.answer(|(a, b, p)| project(a, b, p)),
        "distance_to_stop_m" => {
            call.answer(|(points, car, stop): (Vec<Enu>, _, _)| distance_to_stop_m(&points, car, stop))
        }
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lane along the x axis, a waypoint every 3 m.
    fn straight() -> Vec<Enu> {
        (0..10).map(|i| Enu::new(3.0 * f64::from(i), 0.0)).collect()
    }

    #[test]
    fn on_a_waypoint_it_is_the_sum_of_the_segments() {
        let d = distance_to_stop_m(&straight(), Enu::new(6.0, 0.0), 7).unwrap();
        assert!((d - 15.0).abs() < 1e-9, "from waypoint 2 to 7 is 15 m, got {d}");
    }

    #[test]
    fn a_car_just_past_a_waypoint_counts_only_what_is_ahead() {
        // 0.5 m past waypoint 3, 0.2 m beside the lane.
        let d = distance_to_stop_m(&straight(), Enu::new(9.5, 0.2), 7).unwrap();
        assert!(
            (d - 11.5).abs() < 1e-9,
            "the car is 0.5 m past waypoint 3: 11.5 m to go, got {d}: the nearest waypoint may be behind the car; start from the car's place on its segment"
        );
        // 1.4 m before waypoint 4: the nearest waypoint is ahead.
        let d = distance_to_stop_m(&straight(), Enu::new(10.6, 0.0), 7).unwrap();
        assert!((d - 10.4).abs() < 1e-9, "10.4 m to go, got {d}");
    }

    #[test]
    fn along_a_bend_it_follows_the_waypoints() {
        let l = [
            Enu::new(0.0, 0.0),
            Enu::new(3.0, 0.0),
            Enu::new(3.0, 3.0),
            Enu::new(0.0, 3.0),
        ];
        let d = distance_to_stop_m(&l, Enu::new(1.0, 0.0), 3).unwrap();
        assert!((d - 8.0).abs() < 1e-9, "along the waypoints 8 m (not 3.2 m straight), got {d}");
    }

    #[test]
    fn past_the_stop_point_there_is_none() {
        assert_eq!(distance_to_stop_m(&straight(), Enu::new(25.0, 0.0), 7), None);
        // On the stop point's own outgoing segment the car is past it too.
        let d = distance_to_stop_m(&straight(), Enu::new(22.5, 0.0), 7);
        assert_eq!(
            d, None,
            "the car is 1.5 m past the stop point (on the segment that starts there): expected None, got {d:?}: compare the car's segment with the stop's index, `>=` not `>`"
        );
    }

    #[test]
    fn exactly_on_the_stop_point_it_is_zero() {
        let d = distance_to_stop_m(&straight(), Enu::new(21.0, 0.0), 7);
        assert!(
            d.is_some_and(|d| d.abs() < 1e-9),
            "the car stands on the stop point: expected Some(0.0), got {d:?}"
        );
    }

    #[test]
    fn a_lane_anywhere_in_the_plane_and_at_any_angle() {
        // A lane heading 53° from east, far from the origin: 5 m segments.
        let l = [
            Enu::new(10.0, 20.0),
            Enu::new(13.0, 24.0),
            Enu::new(16.0, 28.0),
            Enu::new(19.0, 32.0),
        ];
        // Half-way along the second segment, 0.5 m to its left.
        let car = Enu::new(14.5 - 0.8 * 0.5, 26.0 + 0.6 * 0.5);
        let d = distance_to_stop_m(&l, car, 3);
        assert!(
            d.is_some_and(|d| (d - 7.5).abs() < 1e-9),
            "half-way along the second 5 m segment of a diagonal lane: 2.5 + 5 = 7.5 m to go, got {d:?}: the projection uses both the east and the north differences, each from the segment's own start"
        );
        let (share, off) = project(l[1], l[2], car);
        assert!(
            (share - 0.5).abs() < 1e-9 && (off - 0.5).abs() < 1e-9,
            "the car is half-way along the segment and 0.5 m beside it: expected (0.5, 0.5), got ({share}, {off})"
        );
    }

    #[test]
    fn a_lane_of_one_repeated_waypoint_is_zero_long() {
        let p = Enu::new(4.0, 5.0);
        let d = distance_to_stop_m(&[p, p], p, 1);
        assert_eq!(
            d,
            Some(0.0),
            "two equal waypoints (the GPS recorded a car standing still) and the car on them: expected Some(0.0), got {d:?}: a segment of length 0 has no direction; do not divide by its length"
        );
    }
}
