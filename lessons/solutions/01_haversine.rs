//! Lesson 1: the distance and the bearing between two GPS fixes.
//!
//! The car's waypoints are GPS fixes (latitude, longitude in degrees). To
//! know how far the next waypoint is, it needs the great-circle distance:
//! the haversine formula on a sphere of the Earth's mean radius. The
//! bearing (0° north, 90° east) says which way the lane goes.
//!
//! Fill in the two functions, then `station lesson run 1`.

use waypoints::LatLon;

// ANCHOR: exercise
/// The Earth's mean radius (IUGG R1), metres.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// The great-circle distance from `a` to `b`, metres (haversine).
pub fn haversine_m(a: LatLon, b: LatLon) -> f64 {
    let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let d_phi = phi2 - phi1;
    let d_lambda = (b.lon_deg - a.lon_deg).to_radians();
    let h = (d_phi / 2.0).sin().powi(2) + phi1.cos() * phi2.cos() * (d_lambda / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS_M * h.sqrt().min(1.0).asin()
}

/// The initial bearing from `a` towards `b`, degrees in [0, 360).
pub fn bearing_deg(a: LatLon, b: LatLon) -> f64 {
    let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let d_lambda = (b.lon_deg - a.lon_deg).to_radians();
    let y = d_lambda.sin() * phi2.cos();
    let x = phi1.cos() * phi2.sin() - phi1.sin() * phi2.cos() * d_lambda.cos();
    y.atan2(x).to_degrees().rem_euclid(360.0)
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "haversine_m" => call.answer(|(a, b)| haversine_m(a, b)),
        "bearing_deg" => call.answer(|(a, b)| bearing_deg(a, b)),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_degree_of_latitude_is_111_km() {
        let d = haversine_m(LatLon::new(42.0, -83.25), LatLon::new(43.0, -83.25));
        assert!(
            (d - 111_195.08).abs() < 0.5,
            "one degree of latitude is 111 195 m, got {d:.1} m: sin and cos take radians (f64::to_radians)"
        );
    }

    #[test]
    fn the_lot_agrees_with_the_project() {
        let a = LatLon::new(42.472_037_8, -83.249_978_7);
        let b = LatLon::new(42.472_064_8, -83.249_978_7);
        let c = LatLon::new(42.472_010, -83.249_940);
        for (p, q) in [(a, b), (b, c), (c, a)] {
            let (ours, yours) = (waypoints::haversine_m(p, q), haversine_m(p, q));
            assert!(
                (ours - yours).abs() < 1e-6,
                "{p:?} to {q:?}: expected {ours} m, got {yours} m: the Earth's radius is EARTH_RADIUS_M, and the haversine takes half the differences"
            );
        }
    }

    #[test]
    fn bearings_point_the_right_way() {
        let o = LatLon::new(0.0, 0.0);
        for (to, want) in [
            (LatLon::new(1.0, 0.0), 0.0),
            (LatLon::new(0.0, 1.0), 90.0),
            (LatLon::new(-1.0, 0.0), 180.0),
            (LatLon::new(0.0, -1.0), 270.0),
        ] {
            let got = bearing_deg(o, to);
            assert!(
                (got - want).abs() < 1e-9,
                "towards {to:?}: {got}°, expected {want}° (0 is north, 90 east; keep it in [0, 360))"
            );
        }
        // Between the axes: a formula fed degrees where it takes radians
        // still gets the four above right, and these wrong (28.4° for NE).
        for (to, want) in [
            (LatLon::new(1.0, 1.0), 44.995_636_455_344_85),
            (LatLon::new(-1.0, 1.0), 135.004_363_544_655_15),
            (LatLon::new(-1.0, -1.0), 224.995_636_455_344_85),
            (LatLon::new(1.0, -1.0), 315.004_363_544_655_1),
        ] {
            let got = bearing_deg(o, to);
            assert!(
                (got - want).abs() < 1e-9,
                "towards {to:?}: expected {want:.4}°, got {got:.4}°: sin, cos and atan2 work in radians (convert every angle with to_radians, the result with to_degrees)"
            );
        }
        let a = LatLon::new(42.472, -83.25);
        let b = LatLon::new(42.4721, -83.2498);
        let want = waypoints::initial_bearing_deg(a, b);
        let got = bearing_deg(a, b);
        assert!((got - want).abs() < 1e-9, "across the lot: expected {want}°, got {got}°");
    }
}
