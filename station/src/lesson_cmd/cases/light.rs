//! Lessons 5, 6, 7 and 13: the crosswalk and four-way lights, one
//! approach's timing from a plan, a plan's check.

use rsu::plan::{MIN_CLEARANCE_S, MIN_GREEN_S};
use rsu::Mode;

use super::{around, v, Draw, EDGES};
use crate::lesson_cmd::differential::{Case, Tolerance};

/// Seconds of a plan's timing: a nanosecond (the plan keeps integer ns).
pub const SPAT_TOL: Tolerance = Tolerance {
    abs: 2e-9,
    rel: 1e-12,
};

/// A minute, an hour and a year, s: where a clock's count wraps.
const WRAPS: [f64; 3] = [60.0, 3600.0, 31_536_000.0];

/// Times around each phase boundary of a cycle of `bounds` (and the
/// cycle's own wrap, negative times, a minute, an hour and a year on).
fn times(d: &mut Draw, bounds: &[f64], cycle: f64) -> Vec<f64> {
    let mut t = Vec::new();
    for &b in bounds {
        for k in [-2.0, -1.0, 0.0, 1.0, 7.0] {
            t.extend(around(b + k * cycle));
        }
    }
    for w in WRAPS {
        t.extend(around(w));
        t.push(-w);
    }
    t.extend([0.0, -0.0, 1e15]);
    for _ in 0..20 {
        t.push(d.f(-3.0 * cycle, 5.0 * cycle));
    }
    t
}

pub fn crosswalk(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |g: f64, r: f64, t: f64| {
        cases.push(Case::call(
            "crosswalk",
            vec![v(&g), v(&r), v(&t)],
            format!("crosswalk({g:?}, {r:?}, {t:?})"),
        ));
    };
    for (g, r) in [(25.0, 25.0), (40.0, 10.0), (10.0, 40.0), (0.5, 0.25)] {
        for t in times(d, &[0.0, g], g + r) {
            one(g, r, t);
        }
    }
    for _ in 0..700 {
        let (g, r) = (d.f(1.0, 60.0), d.f(1.0, 60.0));
        let t = d.f(-1000.0, 100_000.0);
        one(g, r, t);
    }
    cases
}

pub fn four_way(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |n: usize, g: f64, c: f64, t: f64| {
        cases.push(Case::call(
            "four_way",
            vec![v(&n), v(&g), v(&c), v(&t)],
            format!("four_way({n}, {g:?}, {c:?}, {t:?})"),
        ));
    };
    for n in [1_usize, 2, 3, 4] {
        let (g, c) = (25.0, 5.0);
        let turn = g + c;
        let bounds: Vec<f64> = (0..n)
            .flat_map(|k| [k as f64 * turn, k as f64 * turn + g])
            .collect();
        for t in times(d, &bounds, turn * n as f64) {
            one(n, g, c, t);
        }
    }
    one(0, 25.0, 5.0, 3.0);
    for _ in 0..600 {
        let n = 1 + d.below(5);
        let (g, c) = (d.f(2.0, 40.0), d.f(0.5, 8.0));
        one(n, g, c, d.f(-500.0, 50_000.0));
    }
    cases
}

/// The groups of a plan: the lot's two, or four.
const GROUPS: [&[&str]; 2] = [
    &["northbound", "eastbound"],
    &["north", "east", "south", "west"],
];

pub fn spat(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |groups: &[&str], mode: Mode, g: f64, r: f64, t: f64, group: usize| {
        let plan = (groups, mode, g, r);
        cases.push(Case::call(
            "timing",
            vec![v(&plan), v(&t), v(&group)],
            format!(
                "timing(&SignalPlan::fixed(&{groups:?}, Mode::{mode:?}, {g:?}, {r:?})?, {t:?}, {group})"
            ),
        ));
    };
    for groups in GROUPS {
        for mode in [Mode::Crosswalk, Mode::FourWay] {
            let (g, r) = (25.0, 5.0);
            let cycle = if mode == Mode::FourWay {
                (g + r) * groups.len() as f64
            } else {
                g + r
            };
            let bounds: Vec<f64> = (0..groups.len())
                .flat_map(|k| [k as f64 * (g + r), k as f64 * (g + r) + g])
                .collect();
            for t in times(d, &bounds, cycle) {
                for group in 0..groups.len() {
                    one(groups, mode, g, r, t, group);
                }
            }
        }
    }
    for _ in 0..400 {
        let groups = d.pick(&GROUPS);
        let mode = d.pick(&[Mode::Crosswalk, Mode::FourWay]);
        let (g, r) = (d.f(4.0, 40.0), d.f(1.0, 30.0));
        one(
            groups,
            mode,
            g,
            r,
            d.f(-100.0, 10_000.0),
            d.below(groups.len()),
        );
    }
    cases
}

pub fn signal_plan(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut clear = |z: f64, l: f64, s: f64| {
        cases.push(Case::call(
            "clearance_s",
            vec![v(&z), v(&l), v(&s)],
            format!("clearance_s({z:?}, {l:?}, {s:?})"),
        ));
    };
    for e in EDGES {
        clear(e, 2.63, 3.0);
        clear(8.3, e, 3.0);
        clear(8.3, 2.63, e);
    }
    // Where the floor takes over, and one ulp either side.
    for s in around((8.3 + 2.63) / MIN_CLEARANCE_S) {
        clear(8.3, 2.63, s);
    }
    for _ in 0..300 {
        clear(
            d.f(0.0, 30.0),
            d.f(0.5, 6.0),
            d.f_or_edge(0.0, 15.0, &[0.0]),
        );
    }
    let mut check = |m: Mode, g: f64, r: f64, need: f64| {
        cases.push(Case::call(
            "check_plan",
            vec![v(&m), v(&g), v(&r), v(&need)],
            format!("check_plan(Mode::{m:?}, {g:?}, {r:?}, {need:?})"),
        ));
    };
    for m in [Mode::Crosswalk, Mode::FourWay, Mode::Manual] {
        for e in EDGES {
            check(m, e, 10.0, 3.0);
            check(m, 25.0, e, 3.0);
            check(m, 25.0, 5.0, e);
            // Two bad fields at once.
            check(m, e, e, 3.0);
            check(m, e, -1.0, 3.0);
        }
        for g in around(MIN_GREEN_S) {
            check(m, g, 5.0, 3.0);
        }
        for r in around(MIN_CLEARANCE_S).into_iter().chain(around(3.0)) {
            check(m, 25.0, r, 3.0);
            check(m, 25.0, r, 0.5);
        }
        // Short green and short red together.
        check(m, 1.0, 0.5, 3.0);
    }
    for _ in 0..500 {
        let m = d.pick(&[Mode::Crosswalk, Mode::FourWay, Mode::Manual]);
        check(
            m,
            d.f_or_edge(0.0, 40.0, &[MIN_GREEN_S]),
            d.f_or_edge(0.0, 10.0, &[MIN_CLEARANCE_S]),
            d.f_or_edge(0.0, 8.0, &[MIN_CLEARANCE_S]),
        );
    }
    cases
}

/// A SPaT as lesson 8's calls take it: each group's name, state code
/// (0 red, 1 green, 2 yellow, 3 dark; others unknown) and time left.
type Groups = Vec<(String, u8, f64)>;

pub fn ros_node(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut both = |groups: &Groups, group: &str, distance: f64, limit: f64| {
        let shown = format!("Spat {{ groups: {groups:?}, .. }}");
        cases.push(Case::call(
            "countdown",
            vec![v(groups), v(&group)],
            format!("countdown(&{shown}, {group:?})"),
        ));
        cases.push(Case::call(
            "advised_speed",
            vec![v(groups), v(&group), v(&distance), v(&limit)],
            format!("advised_speed(&{shown}, {group:?}, {distance:?}, {limit:?})"),
        ));
    };
    let lot = |state: u8, left: f64| -> Groups {
        vec![
            ("northbound".into(), state, left),
            ("eastbound".into(), u8::from(state != 1), left),
        ]
    };
    // Every state code (and unknown ones), each time left's edges.
    for state in 0..=5_u8 {
        for left in EDGES.into_iter().chain([12.25, 0.05, 0.04999]) {
            both(&lot(state, left), "northbound", 40.0, 5.0);
        }
    }
    // No groups, another approach, a name not there.
    both(&Vec::new(), "northbound", 40.0, 5.0);
    both(&lot(0, 10.0), "eastbound", 40.0, 5.0);
    both(&lot(0, 10.0), "westbound", 40.0, 5.0);
    for e in EDGES {
        both(&lot(0, 10.0), "northbound", e, 5.0);
        both(&lot(0, 10.0), "northbound", 40.0, e);
    }
    // Where the advice reaches the limit, and one ulp either side.
    for dist in around(50.0) {
        both(&lot(0, 10.0), "northbound", dist, 5.0);
    }
    for _ in 0..500 {
        let state = if d.one_in(5) {
            d.pick(&[2, 3, 7])
        } else {
            d.pick(&[0, 1])
        };
        let groups = lot(state, d.f(0.0, 45.0));
        both(&groups, "northbound", d.f(0.0, 80.0), d.f(1.0, 9.0));
    }
    cases
}
