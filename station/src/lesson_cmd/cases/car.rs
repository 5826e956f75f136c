//! Lessons 9, 10, 12 and 15: a real drive's figures, the paper's rule,
//! which light to trust, the car-following model.

use rsu::LightState;
use vehicle::signal::Signal;

use super::{around, v, Draw, EDGES};
use crate::lesson_cmd::differential::Case;

/// Lesson 9's thresholds: a jump a car cannot make, moving, standing.
const MAX_ACCEL_MPS2: f64 = 5.0;
const MOVING_MPS: f64 = 0.5;
const STAND_MPS: f64 = 0.1;

/// A drive's samples at 10 Hz: pulling away, a stop, spikes of a GPS.
fn drive(d: &mut Draw, n: usize) -> (Vec<f64>, Vec<f64>) {
    let t0 = d.f(0.0, 100.0);
    let (mut t, mut v) = (Vec::new(), Vec::new());
    let mut speed: f64 = d.f(0.0, 2.0);
    for k in 0..n {
        t.push(t0 + k as f64 * 0.1);
        speed = (speed + d.f(-0.3, 0.3)).clamp(0.0, 4.0);
        if d.one_in(20) {
            speed = 0.0;
        }
        let spike = if d.one_in(15) { d.f(-3.0, 3.0) } else { 0.0 };
        v.push((speed + spike).max(0.0));
    }
    (t, v)
}

pub fn real_drive(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut all = |t: &[f64], s: &[f64]| {
        let (t, s) = (t.to_vec(), s.to_vec());
        cases.push(Case::call(
            "drop_spikes",
            vec![v(&t), v(&s)],
            format!("drop_spikes(&{t:?}, &{s:?})"),
        ));
        cases.push(Case::call(
            "abs_accel",
            vec![v(&s)],
            format!("abs_accel(&{s:?})"),
        ));
        cases.push(Case::call("stops", vec![v(&s)], format!("stops(&{s:?})")));
        cases.push(Case::call(
            "average_speed",
            vec![v(&t), v(&s)],
            format!("average_speed(&{t:?}, &{s:?})"),
        ));
    };
    all(&[], &[]);
    all(&[0.0], &[1.0]);
    all(&[0.0, 0.1], &[1.0]);
    // At each threshold and one ulp either side.
    for m in around(MOVING_MPS) {
        for s in around(STAND_MPS) {
            all(&[0.0, 0.1, 0.2, 0.3], &[0.0, m, s, m]);
        }
    }
    for jump in around(MAX_ACCEL_MPS2 * 0.1) {
        all(&[0.0, 0.1, 0.2, 0.3], &[1.0, 1.0 + jump, 1.0, 1.0]);
        all(
            &[0.0, 0.1, 0.2, 0.3, 0.4],
            &[1.0, 1.0 + jump, 1.0 + jump, 1.0, 1.0],
        );
    }
    for e in EDGES {
        all(&[0.0, 0.1, 0.2], &[1.0, e, 1.0]);
        all(&[0.0, e, 0.2], &[1.0, 1.0, 1.0]);
    }
    for _ in 0..260 {
        let n = 2 + d.below(40);
        let (t, s) = drive(d, n);
        all(&t, &s);
    }
    cases
}

fn signal(state: LightState, left: Option<f64>, next: Option<f64>) -> Signal {
    Signal {
        state,
        time_left_s: left,
        next_duration_s: next,
        cycle_s: left.zip(next).map(|(a, b)| a + b),
    }
}

const STATES: [LightState; 4] = [
    LightState::Red,
    LightState::Green,
    LightState::Yellow,
    LightState::Dark,
];

pub fn paper_rule(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |dx: f64, speed: f64, target: f64, light: Signal| {
        cases.push(Case::call(
            "paper_speed",
            vec![v(&dx), v(&speed), v(&target), v(&light)],
            format!("paper_speed({dx:?}, {speed:?}, {target:?}, &{light:?})"),
        ));
    };
    for state in STATES {
        for (left, next) in [(Some(10.0), Some(25.0)), (Some(10.0), None), (None, None)] {
            for dx in [0.0, 5.0, 40.0] {
                for speed in [0.0, 2.235, 5.0] {
                    one(dx, speed, 2.235, signal(state, left, next));
                }
            }
        }
    }
    // Where a green is just made (dx + 8.3 m in exactly the time left).
    for dx in around(2.235 * 10.0 - 8.3) {
        one(
            dx,
            2.235,
            2.235,
            signal(LightState::Green, Some(10.0), Some(25.0)),
        );
    }
    for e in EDGES {
        let g = signal(LightState::Green, Some(10.0), Some(25.0));
        one(e, 2.0, 2.235, g);
        one(20.0, e, 2.235, g);
        one(20.0, 2.0, e, g);
        one(
            20.0,
            2.0,
            2.235,
            signal(LightState::Red, Some(e), Some(25.0)),
        );
        one(
            20.0,
            2.0,
            2.235,
            signal(LightState::Green, Some(5.0), Some(e)),
        );
    }
    for _ in 0..900 {
        let state = d.pick(&STATES);
        let left = (!d.one_in(8)).then(|| d.f(0.0, 45.0));
        let next = (!d.one_in(8)).then(|| d.f(5.0, 45.0));
        one(
            d.f(0.0, 80.0),
            if d.one_in(4) { 0.0 } else { d.f(0.1, 5.0) },
            if d.one_in(2) { 2.235 } else { d.f(1.0, 5.0) },
            signal(state, left, next),
        );
    }
    cases
}

use lessons::drive::TIMEOUT_S;

pub fn fallback(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut one = |p: Option<Signal>, age: Option<f64>, timeout: f64| {
        cases.push(Case::call(
            "trusted_light",
            vec![v(&p), v(&age), v(&timeout)],
            format!("trusted_light({p:?}, {age:?}, {timeout:?})"),
        ));
    };
    let g = Some(signal(LightState::Green, Some(10.0), Some(25.0)));
    one(None, None, TIMEOUT_S);
    one(g, None, TIMEOUT_S);
    one(None, Some(0.1), TIMEOUT_S);
    for a in around(TIMEOUT_S)
        .into_iter()
        .chain(around(0.0))
        .chain(EDGES)
    {
        one(g, Some(a), TIMEOUT_S);
    }
    for e in EDGES {
        one(g, Some(0.1), e);
    }
    for _ in 0..1000 {
        let p = (!d.one_in(6))
            .then(|| signal(d.pick(&STATES), Some(d.f(0.0, 40.0)), Some(d.f(5.0, 40.0))));
        let age = (!d.one_in(6)).then(|| d.f_or_edge(-0.5, 2.0, &[TIMEOUT_S, 0.0]));
        let timeout = if d.one_in(2) {
            TIMEOUT_S
        } else {
            d.f(0.05, 2.0)
        };
        one(p, age, timeout);
    }
    cases
}

/// The model's parameters as the lesson sends them: (v0, a, b, T, s0).
type Params = (f64, f64, f64, f64, f64);
const IDM: Params = (11.1, 1.0, 1.5, 1.0, 2.0);

pub fn following(d: &mut Draw) -> Vec<Case> {
    let mut cases = Vec::new();
    let shown = |m: Params| {
        format!(
            "Idm {{ v0_mps: {:?}, a_mps2: {:?}, b_mps2: {:?}, time_gap_s: {:?}, s0_m: {:?} }}",
            m.0, m.1, m.2, m.3, m.4
        )
    };
    let mut gap = |m: Params, speed: f64, dv: f64| {
        cases.push(Case::call(
            "desired_gap_m",
            vec![v(&m), v(&speed), v(&dv)],
            format!("{}.desired_gap_m({speed:?}, {dv:?})", shown(m)),
        ));
    };
    // Closing in, falling back fast (the clamp at zero), standing.
    for (speed, dv) in [
        (0.0, 0.0),
        (5.0, 0.0),
        (5.0, 3.0),
        (5.0, -20.0),
        (1.0, -50.0),
    ] {
        gap(IDM, speed, dv);
    }
    for e in EDGES {
        gap(IDM, e, 1.0);
        gap(IDM, 5.0, e);
    }
    for _ in 0..400 {
        gap(IDM, d.f(0.0, 15.0), d.f(-15.0, 15.0));
    }
    let mut accel = |m: Params, speed: f64, ahead: Option<(f64, f64)>| {
        cases.push(Case::call(
            "accel",
            vec![v(&m), v(&speed), v(&ahead)],
            format!(
                "{}.accel({speed:?}, {})",
                shown(m),
                ahead.map_or("None".into(), |(g, s)| format!(
                    "Some(Ahead {{ gap_m: {g:?}, v_mps: {s:?} }})"
                ))
            ),
        ));
    };
    for speed in [0.0, 5.0, 11.1, 15.0] {
        accel(IDM, speed, None);
        for (g, s) in [(10.0, 5.0), (2.0, 0.0), (0.5, 0.0), (50.0, 15.0)] {
            accel(IDM, speed, Some((g, s)));
        }
    }
    for e in EDGES {
        accel(IDM, e, Some((10.0, 5.0)));
        accel(IDM, 5.0, Some((e, 5.0)));
        accel(IDM, 5.0, Some((10.0, e)));
    }
    for _ in 0..500 {
        let m = if d.one_in(3) {
            (
                d.f(5.0, 20.0),
                d.f(0.5, 2.0),
                d.f(1.0, 3.0),
                d.f(0.5, 2.0),
                d.f(1.0, 4.0),
            )
        } else {
            IDM
        };
        let ahead = (!d.one_in(5)).then(|| (d.f(0.5, 60.0), d.f(0.0, 15.0)));
        accel(m, d.f(0.0, 15.0), ahead);
    }
    cases
}
