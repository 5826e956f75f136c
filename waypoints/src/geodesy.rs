//! Geodesy on a spherical Earth: haversine distance, initial bearing, and a
//! local tangent plane (east/north metres) around an origin.
//!
//! The paper's cars measure distance with the haversine formula on a sphere,
//! so we do too: at the lot's 42.47° N the sphere's distances are 0.10 % longer
//! than the WGS-84 ellipsoid's north-south and 0.26 % shorter east-west
//! (under a centimetre between two waypoints 3 m apart), far below GPS
//! noise, and the formulas stay teachable.

use serde::{Deserialize, Serialize};

/// Mean Earth radius R1 = (2a + b) / 3 of the WGS-84 ellipsoid (IUGG), metres.
///
/// The sphere with this radius has the least mean error against the ellipsoid
/// for distances, which is why the haversine formula usually takes it.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// A geographic position in degrees (WGS-84 latitude and longitude).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct LatLon {
    pub lat_deg: f64,
    pub lon_deg: f64,
}

impl From<[f64; 2]> for LatLon {
    fn from([lat_deg, lon_deg]: [f64; 2]) -> Self {
        Self { lat_deg, lon_deg }
    }
}

impl From<LatLon> for [f64; 2] {
    fn from(p: LatLon) -> Self {
        [p.lat_deg, p.lon_deg]
    }
}

impl LatLon {
    #[must_use]
    pub const fn new(lat_deg: f64, lon_deg: f64) -> Self {
        Self { lat_deg, lon_deg }
    }

    /// Why a position is unusable, if it is: NaN, infinite or out of range.
    #[must_use]
    pub fn problem(&self) -> Option<String> {
        let Self { lat_deg, lon_deg } = *self;
        if !lat_deg.is_finite() || !lon_deg.is_finite() {
            Some(format!(
                "coordinate is not a finite number: [{lat_deg}, {lon_deg}]"
            ))
        } else if !(-90.0..=90.0).contains(&lat_deg) {
            Some(format!("latitude {lat_deg} is outside -90..=90 degrees"))
        } else if !(-180.0..=180.0).contains(&lon_deg) {
            Some(format!("longitude {lon_deg} is outside -180..=180 degrees"))
        } else {
            None
        }
    }
}

// ANCHOR: haversine
/// Great-circle distance in metres by the haversine formula
/// `h = 2r·asin(√(sin²(Δφ/2) + cos φ1 · cos φ2 · sin²(Δλ/2)))`.
#[must_use]
pub fn haversine_m(a: LatLon, b: LatLon) -> f64 {
    let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let dphi = phi2 - phi1;
    let dlambda = (b.lon_deg - a.lon_deg).to_radians();
    let h = (dphi / 2.0).sin().powi(2) + phi1.cos() * phi2.cos() * (dlambda / 2.0).sin().powi(2);
    // Rounding can push h a hair above 1 for antipodal points.
    2.0 * EARTH_RADIUS_M * h.sqrt().min(1.0).asin()
}
// ANCHOR_END: haversine

/// Initial bearing (forward azimuth) from `a` towards `b`, degrees clockwise
/// from true north in `[0, 360)`.
#[must_use]
pub fn initial_bearing_deg(a: LatLon, b: LatLon) -> f64 {
    let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let dlambda = (b.lon_deg - a.lon_deg).to_radians();
    let y = dlambda.sin() * phi2.cos();
    let x = phi1.cos() * phi2.sin() - phi1.sin() * phi2.cos() * dlambda.cos();
    y.atan2(x).to_degrees().rem_euclid(360.0)
}

/// A point in a local tangent plane: metres east and north of the origin.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Enu {
    pub east_m: f64,
    pub north_m: f64,
}

impl Enu {
    #[must_use]
    pub const fn new(east_m: f64, north_m: f64) -> Self {
        Self { east_m, north_m }
    }

    /// Rotated anticlockwise by `angle_rad` about the origin.
    #[must_use]
    pub fn rotated(self, angle_rad: f64) -> Self {
        let (s, c) = angle_rad.sin_cos();
        Self::new(
            c * self.east_m - s * self.north_m,
            s * self.east_m + c * self.north_m,
        )
    }

    #[must_use]
    pub fn distance_m(self, other: Self) -> f64 {
        (self.east_m - other.east_m).hypot(self.north_m - other.north_m)
    }
}

/// The plane tangent to the sphere at an origin, with east and north axes.
///
/// Geographic points map to the plane by central (gnomonic) projection, so the
/// two directions are exact inverses of each other; within a few hundred
/// metres of the origin plane distances match haversine to well under a
/// millimetre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: LatLon,
    /// Unit vectors of the origin's up, east and north in Earth-centred axes.
    up: [f64; 3],
    east: [f64; 3],
    north: [f64; 3],
}

fn unit_vector(p: LatLon) -> [f64; 3] {
    let (phi, lambda) = (p.lat_deg.to_radians(), p.lon_deg.to_radians());
    [
        phi.cos() * lambda.cos(),
        phi.cos() * lambda.sin(),
        phi.sin(),
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl LocalFrame {
    #[must_use]
    pub fn new(origin: LatLon) -> Self {
        let (phi, lambda) = (origin.lat_deg.to_radians(), origin.lon_deg.to_radians());
        Self {
            origin,
            up: unit_vector(origin),
            east: [-lambda.sin(), lambda.cos(), 0.0],
            north: [
                -phi.sin() * lambda.cos(),
                -phi.sin() * lambda.sin(),
                phi.cos(),
            ],
        }
    }

    #[must_use]
    pub fn origin(&self) -> LatLon {
        self.origin
    }

    /// Geographic position to plane metres. Points on the far hemisphere have
    /// no image; they map to non-finite values.
    #[must_use]
    pub fn to_local(&self, p: LatLon) -> Enu {
        let u = unit_vector(p);
        let scale = EARTH_RADIUS_M / dot(u, self.up);
        Enu {
            east_m: scale * dot(u, self.east),
            north_m: scale * dot(u, self.north),
        }
    }

    /// Plane metres to geographic position (the exact inverse of `to_local`).
    #[must_use]
    pub fn to_geo(&self, q: Enu) -> LatLon {
        let r = EARTH_RADIUS_M;
        let v: [f64; 3] = std::array::from_fn(|i| {
            r * self.up[i] + q.east_m * self.east[i] + q.north_m * self.north[i]
        });
        let lat = v[2].atan2(v[0].hypot(v[1]));
        let lon = v[1].atan2(v[0]);
        LatLon::new(lat.to_degrees(), lon.to_degrees())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn one_degree_of_latitude_is_r_times_pi_over_180() {
        let d = haversine_m(LatLon::new(0.0, 0.0), LatLon::new(1.0, 0.0));
        assert!((d - EARTH_RADIUS_M * std::f64::consts::PI / 180.0).abs() < 1e-6);
    }

    #[test]
    fn bearing_points_the_compass() {
        let o = LatLon::new(42.472, -83.25);
        let north = LatLon::new(42.473, -83.25);
        let east = LatLon::new(42.472, -83.249);
        assert!(initial_bearing_deg(o, north).abs() < 1e-9);
        assert!((initial_bearing_deg(o, east) - 90.0).abs() < 0.01);
        assert!((initial_bearing_deg(north, o) - 180.0).abs() < 1e-9);
    }

    #[test]
    fn bad_coordinates_are_named() {
        assert!(LatLon::new(f64::NAN, 0.0).problem().is_some());
        assert!(LatLon::new(91.0, 0.0)
            .problem()
            .unwrap()
            .contains("latitude 91"));
        assert!(LatLon::new(0.0, -181.0)
            .problem()
            .unwrap()
            .contains("longitude -181"));
        assert!(LatLon::new(42.0, -83.0).problem().is_none());
    }

    proptest! {
        #[test]
        fn local_frame_round_trips(
            lat0 in -80.0f64..80.0, lon0 in -180.0f64..180.0,
            e in -2000.0f64..2000.0, n in -2000.0f64..2000.0,
        ) {
            let frame = LocalFrame::new(LatLon::new(lat0, lon0));
            let geo = frame.to_geo(Enu::new(e, n));
            let back = frame.to_local(geo);
            prop_assert!((back.east_m - e).abs() < 1e-6, "east {} vs {}", back.east_m, e);
            prop_assert!((back.north_m - n).abs() < 1e-6, "north {} vs {}", back.north_m, n);
        }

        #[test]
        fn plane_distance_matches_haversine_near_origin(
            lat0 in -80.0f64..80.0, lon0 in -180.0f64..180.0,
            e1 in -300.0f64..300.0, n1 in -300.0f64..300.0,
            e2 in -300.0f64..300.0, n2 in -300.0f64..300.0,
        ) {
            let frame = LocalFrame::new(LatLon::new(lat0, lon0));
            let (a, b) = (Enu::new(e1, n1), Enu::new(e2, n2));
            let plane = a.distance_m(b);
            let sphere = haversine_m(frame.to_geo(a), frame.to_geo(b));
            // Gnomonic distortion grows as (d/R)^2: about 4e-9 relative at 400 m.
            prop_assert!((plane - sphere).abs() <= 1e-3 + plane * 1e-5);
        }

        #[test]
        fn haversine_is_symmetric_and_nonnegative(
            a in (-90.0f64..90.0, -180.0f64..180.0), b in (-90.0f64..90.0, -180.0f64..180.0),
        ) {
            let (a, b) = (LatLon::new(a.0, a.1), LatLon::new(b.0, b.1));
            let d = haversine_m(a, b);
            prop_assert!((0.0..=EARTH_RADIUS_M * std::f64::consts::PI + 1e-6).contains(&d));
            prop_assert!((d - haversine_m(b, a)).abs() < 1e-6);
        }
    }
}
