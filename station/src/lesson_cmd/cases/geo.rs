//! Lessons 1 to 4: distances, the local plane, the distance to the stop,
//! which fix a recording keeps.

use waypoints::{Enu, LatLon};

use super::{around, v, Draw, EDGES};
use crate::lesson_cmd::differential::{Case, Tolerance};

/// Metres and degrees: a micrometre, or a part in a billion.
pub const TOL: Tolerance = Tolerance {
    abs: 1e-6,
    rel: 1e-9,
};

/// The lot's corner (the built-in course's origin, near enough).
const LOT: LatLon = LatLon {
    lat_deg: 42.472,
    lon_deg: -83.25,
};

fn near(d: &mut Draw, o: LatLon, m: f64) -> LatLon {
    LatLon::new(
        o.lat_deg + d.f(-m, m) / 111_000.0,
        o.lon_deg + d.f(-m, m) / 82_000.0,
    )
}

fn anywhere(d: &mut Draw) -> LatLon {
    LatLon::new(d.f(-89.0, 89.0), d.f(-180.0, 180.0))
}

/// Every edge class in each coordinate of one point, the other the lot.
fn edge_points() -> Vec<LatLon> {
    let mut out = Vec::new();
    for e in EDGES {
        out.push(LatLon::new(e, LOT.lon_deg));
        out.push(LatLon::new(LOT.lat_deg, e));
    }
    for lat in [90.0, -90.0, 0.0] {
        for lon in [180.0, -180.0, 0.0, 179.999_999] {
            out.push(LatLon::new(lat, lon));
        }
    }
    out
}

pub fn haversine(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut both = |a: LatLon, b: LatLon, bearing: bool| {
        cases.push(Case::call(
            "haversine_m",
            vec![v(&a), v(&b)],
            format!("haversine_m({a:?}, {b:?})"),
        ));
        if bearing {
            cases.push(Case::call(
                "bearing_deg",
                vec![v(&a), v(&b)],
                format!("bearing_deg({a:?}, {b:?})"),
            ));
        }
    };
    for p in edge_points() {
        both(p, LOT, false);
        both(LOT, p, false);
    }
    // The same point, antipodes (a rounding past 1 under the root), and
    // the axes (a bearing is in [0, 360)).
    both(LOT, LOT, false);
    both(LatLon::new(0.0, 0.0), LatLon::new(0.0, 180.0), false);
    both(LOT, LatLon::new(-LOT.lat_deg, LOT.lon_deg + 180.0), false);
    for k in 0..40 {
        let a = anywhere(d);
        let off = f64::from(k) * 1e-9;
        both(a, LatLon::new(-a.lat_deg + off, a.lon_deg + 180.0), false);
    }
    for (lat, lon) in [
        (1.0, 0.0),
        (0.0, 1.0),
        (-1.0, 0.0),
        (0.0, -1.0),
        (1e-9, 0.0),
    ] {
        both(LatLon::new(0.0, 0.0), LatLon::new(lat, lon), true);
    }
    for k in 0..400 {
        let a = if k % 2 == 0 {
            anywhere(d)
        } else {
            near(d, LOT, 500.0)
        };
        let b = if k % 2 == 0 {
            anywhere(d)
        } else {
            near(d, a, 50.0)
        };
        // A bearing is asked only where it is well-defined: apart, and
        // not near the antipode.
        let dist = waypoints::haversine_m(a, b);
        both(a, b, dist > 1.0 && dist < 19_000_000.0);
    }
    cases
}

pub fn local_plane(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |o: LatLon, p: LatLon| {
        cases.push(Case::call(
            "to_local",
            vec![v(&o), v(&p)],
            format!("to_local({o:?}, {p:?})"),
        ));
    };
    for p in edge_points() {
        one(LOT, p);
        one(p, LOT);
    }
    one(LOT, LOT);
    for _ in 0..1000 {
        let o = if d.one_in(3) {
            anywhere(d)
        } else {
            near(d, LOT, 200.0)
        };
        let p = near(d, o, 2000.0);
        one(o, p);
    }
    cases
}

fn enu(e: f64, n: f64) -> Enu {
    Enu::new(e, n)
}

fn lane(d: &mut Draw, n: usize) -> Vec<Enu> {
    let (mut e, mut no, mut heading) = (
        d.f(-50.0, 50.0),
        d.f(-50.0, 50.0),
        d.f(0.0, std::f64::consts::TAU),
    );
    (0..n)
        .map(|_| {
            let p = enu(e, no);
            heading += d.f(-0.3, 0.3);
            let step = d.f(2.0, 4.0);
            e += step * heading.cos();
            no += step * heading.sin();
            p
        })
        .collect()
}

pub fn distance_to_stop(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let project = |a: Enu, b: Enu, p: Enu| {
        Case::call(
            "project",
            vec![v(&a), v(&b), v(&p)],
            format!("project({a:?}, {b:?}, {p:?})"),
        )
    };
    let to_stop = |pts: &[Enu], car: Enu, stop: usize| {
        Case::call(
            "distance_to_stop_m",
            vec![v(&pts), v(&car), v(&stop)],
            format!("distance_to_stop_m(&{pts:?}, {car:?}, {stop})"),
        )
    };
    let (a, b) = (enu(0.0, 0.0), enu(3.0, 0.0));
    // Before, on, past either end; a segment of no length; each edge.
    for p in [-1.0, 0.0, 1.5, 3.0, 4.0] {
        cases.push(project(a, b, enu(p, 1.0)));
        cases.push(project(a, a, enu(p, 1.0)));
    }
    for e in EDGES {
        cases.push(project(a, b, enu(e, 1.0)));
        cases.push(project(a, enu(e, 0.0), enu(1.0, 1.0)));
    }
    // Empty and one-point lanes, a stop at and past the end.
    for pts in [Vec::new(), vec![a], vec![a, b], lane(d, 5)] {
        for stop in [0, 1, 2, pts.len(), pts.len() + 3] {
            cases.push(to_stop(&pts, enu(1.0, 0.5), stop));
        }
    }
    for _ in 0..500 {
        let (p, q, r) = (
            enu(d.f(-20.0, 20.0), d.f(-20.0, 20.0)),
            enu(d.f(-20.0, 20.0), d.f(-20.0, 20.0)),
            enu(d.f(-25.0, 25.0), d.f(-25.0, 25.0)),
        );
        cases.push(project(p, q, r));
        let n = 2 + d.below(25);
        let pts = lane(d, n);
        let i = d.below(n - 1);
        let s = d.f(0.0, 1.0);
        let on = enu(
            pts[i].east_m + s * (pts[i + 1].east_m - pts[i].east_m) + d.f(-0.5, 0.5),
            pts[i].north_m + s * (pts[i + 1].north_m - pts[i].north_m) + d.f(-0.5, 0.5),
        );
        cases.push(to_stop(&pts, on, d.below(n + 2)));
    }
    cases
}

/// The recording's thresholds (lesson 4's constants).
const MAX_SPEED_MPS: f64 = 15.0;
const STANDING_MPS: f64 = 0.2;

pub fn recording(d: &mut Draw) -> Vec<Case> {
    type Fix = (f64, Enu);
    let mut cases = Vec::new();
    let mut take = |last: Option<Fix>, kept: Option<Enu>, fix: Fix, spacing: f64| {
        let f = |x: &Fix| format!("Fix {{ t_s: {:?}, at: {:?} }}", x.0, x.1);
        cases.push(Case::call(
            "take",
            vec![v(&last), v(&kept), v(&fix), v(&spacing)],
            format!(
                "take({}, {kept:?}, {}, {spacing:?})",
                last.as_ref()
                    .map_or("None".into(), |l| format!("Some({})", f(l))),
                f(&fix)
            ),
        ));
    };
    let o = enu(0.0, 0.0);
    // The first fix: nothing before it.
    take(None, None, (0.0, o), 3.0);
    // At each speed threshold and one ulp either side (1 s apart).
    for speed in around(MAX_SPEED_MPS)
        .into_iter()
        .chain(around(STANDING_MPS))
    {
        for kept in [None, Some(o)] {
            take(Some((0.0, o)), kept, (1.0, enu(speed, 0.0)), 3.0);
        }
    }
    // At the spacing and one ulp either side, from the last kept point.
    for gap in around(3.0) {
        take(Some((0.0, o)), Some(o), (1.0, enu(gap, 0.0)), 3.0);
        take(None, Some(o), (1.0, enu(gap, 0.0)), 3.0);
    }
    // The same time twice, time going back, and every edge.
    take(Some((1.0, o)), Some(o), (1.0, enu(5.0, 0.0)), 3.0);
    take(Some((2.0, o)), Some(o), (1.0, enu(5.0, 0.0)), 3.0);
    for e in EDGES {
        take(Some((0.0, o)), Some(o), (e, enu(5.0, 0.0)), 3.0);
        take(Some((0.0, o)), Some(o), (1.0, enu(e, 0.0)), 3.0);
        take(Some((0.0, o)), Some(o), (1.0, enu(5.0, 0.0)), e);
        take(None, Some(enu(e, 0.0)), (1.0, enu(5.0, 0.0)), 3.0);
    }
    for _ in 0..1000 {
        let t0 = d.f(0.0, 1000.0);
        let dt = if d.one_in(4) {
            d.f(-0.5, 2.0)
        } else {
            d.pick(&[1.0, 0.5, 0.2])
        };
        let speed = match d.below(3) {
            0 => d.f(0.0, 0.5),
            1 => d.f(0.0, 20.0),
            _ => d.f(10.0, 40.0),
        };
        let h = d.f(0.0, std::f64::consts::TAU);
        let last = enu(d.f(-100.0, 100.0), d.f(-100.0, 100.0));
        let fix = enu(
            last.east_m + speed * dt.abs() * h.cos(),
            last.north_m + speed * dt.abs() * h.sin(),
        );
        let kept = (!d.one_in(6)).then(|| enu(fix.east_m + d.f(-5.0, 5.0), fix.north_m));
        let last = (!d.one_in(6)).then_some((t0, last));
        let spacing = if d.one_in(3) {
            d.f(0.5, 5.0)
        } else {
            d.pick(&[3.0, 2.0])
        };
        take(last, kept, (t0 + dt, fix), spacing);
    }
    cases
}
