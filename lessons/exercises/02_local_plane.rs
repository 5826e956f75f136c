//! Lesson 2: the local east/north plane.
//!
//! Path following, the map and the simulator work in metres, not degrees:
//! near the lot the Earth is flat enough that a fix becomes metres east and
//! north of an origin. Along a meridian a degree is always R·π/180 m; along
//! a parallel it shrinks with the cosine of the latitude.
//!
//! Fill in `to_local`, then `station lesson run 2`.

use waypoints::{Enu, LatLon};

/// The Earth's mean radius (IUGG R1), metres.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

// ANCHOR: exercise
/// `p` as metres east and north of `origin` (an equirectangular plane:
/// good to a centimetre within a few hundred metres).
pub fn to_local(origin: LatLon, p: LatLon) -> Enu {
    // TODO: north = R·Δφ, east = R·Δλ·cos φ0 (angles in radians, φ0 the origin's
    //   latitude).
    todo!()
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "to_local" => call.answer(|(origin, p)| to_local(origin, p)),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_the_lot_it_matches_the_projects_plane_to_a_centimetre() {
        let origin = LatLon::new(42.472, -83.25);
        let frame = waypoints::LocalFrame::new(origin);
        for (de, dn) in [(50.0, 0.0), (0.0, 50.0), (-120.0, 80.0), (150.0, -150.0)] {
            let p = frame.to_geo(Enu::new(de, dn));
            let q = to_local(origin, p);
            assert!(
                (q.north_m - dn).abs() < 0.01,
                "{dn} m north came out as {:.3} m",
                q.north_m
            );
            assert!(
                (q.east_m - de).abs() < 0.01,
                "{de} m east came out as {:.3} m: east-west metres shrink with cos(latitude) of the origin",
                q.east_m
            );
        }
    }

    #[test]
    fn the_origin_is_zero() {
        let o = LatLon::new(42.472, -83.25);
        assert_eq!(to_local(o, o), Enu::new(0.0, 0.0));
    }
}
