//! The cases the judge draws for each unit lesson: the edge classes of
//! every parameter (NaN, the infinities, ±0, negative, huge, each
//! threshold and one ulp either side, every enum variant, empty and
//! one-element lists, the wrap of a cycle, a minute, an hour, the first
//! call on a fresh state), then random ones from the run's seed. The
//! answers are the project's (the lesson's solution): see
//! [`super::differential`].

mod car;
mod geo;
mod light;
mod radio;
mod secured;

use lessons::subject::Value;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use super::differential::{Case, Tolerance};

/// At least this many cases per unit lesson and run.
pub const AT_LEAST: usize = 1000;

/// A lesson's cases and how close its numbers must be; `None` for a
/// lesson judged by driving alone (the advisor, the capstone).
#[must_use]
pub fn for_lesson(n: u8, seed: u64) -> Option<(Vec<Case>, Tolerance)> {
    let d = &mut Draw::new(seed ^ u64::from(n).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let (mut cases, tol) = draw(n, d)?;
    // Past the floor with more random draws (the edges come again too).
    while cases.len() < AT_LEAST + 100 {
        cases.extend(draw(n, d)?.0);
    }
    Some((cases, tol))
}

fn draw(n: u8, d: &mut Draw) -> Option<(Vec<Case>, Tolerance)> {
    let (cases, tol) = match n {
        1 => (geo::haversine(d), geo::TOL),
        2 => (geo::local_plane(d), geo::TOL),
        3 => (geo::distance_to_stop(d), geo::TOL),
        4 => (geo::recording(d), Tolerance::TIGHT),
        5 => (light::crosswalk(d), Tolerance::TIGHT),
        6 => (light::four_way(d), Tolerance::TIGHT),
        7 => (light::spat(d), light::SPAT_TOL),
        8 => (light::ros_node(d), Tolerance::TIGHT),
        9 => (car::real_drive(d), Tolerance::TIGHT),
        10 => (car::paper_rule(d), Tolerance::TIGHT),
        12 => (car::fallback(d), Tolerance::TIGHT),
        13 => (light::signal_plan(d), Tolerance::TIGHT),
        14 => (radio::signed_spat(d), Tolerance::TIGHT),
        15 => (car::following(d), Tolerance::TIGHT),
        17 => {
            let mut cases = radio::spatem(d);
            cases.extend(secured::first_check(d));
            (cases, radio::SPATEM_TOL)
        }
        _ => return None,
    };
    Some((cases, tol))
}

/// The run's random numbers, and the edge classes.
#[derive(Debug)]
pub struct Draw(Xoshiro256PlusPlus);

/// Every float's edge classes.
pub const EDGES: [f64; 11] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e300,
    -1e300,
    f64::MIN_POSITIVE,
    5e-324,
];

/// `t` and one ulp either side.
#[must_use]
pub fn around(t: f64) -> [f64; 3] {
    [t.next_down(), t, t.next_up()]
}

impl Draw {
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// Uniform in [lo, hi).
    pub fn f(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.0.random::<f64>()
    }

    /// In [0, n).
    pub fn below(&mut self, n: usize) -> usize {
        self.0.random_range(0..n.max(1))
    }

    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }

    /// One time in `k`.
    pub fn one_in(&mut self, k: usize) -> bool {
        self.below(k) == 0
    }

    /// Uniform in [lo, hi), or one time in five an edge class or one of
    /// `marks` (and its ulps).
    pub fn f_or_edge(&mut self, lo: f64, hi: f64, marks: &[f64]) -> f64 {
        if self.one_in(5) {
            if !marks.is_empty() && self.one_in(2) {
                let m = self.pick(marks);
                return self.pick(&around(m));
            }
            return self.pick(&EDGES);
        }
        self.f(lo, hi)
    }
}

/// `x` as a call's argument.
pub fn v(x: &impl Serialize) -> Value {
    // Every argument type is plain data: numbers, options, lists, structs.
    Value::serialized(x).unwrap_or(Value::Null)
}
