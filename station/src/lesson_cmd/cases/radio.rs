//! Lessons 14 and 17: which signed messages a car believes (calls on a
//! fresh trust, in turn), and reading a SPATEM.

use lessons::signing::KeyPair;
use lessons::spatem::{MovementPhaseState, SPATEM};

use super::{around, v, Draw, EDGES};
use crate::lesson_cmd::differential::{Case, Step, Tolerance};

/// The trust's limits (lesson 14's constants).
const MAX_AGE_S: f64 = 2.0;
const MAX_AHEAD_S: f64 = 0.25;

/// One message as the lesson's `Received`: (seq, stamp, body, signature).
type Msg = (u64, f64, Vec<u8>, Vec<u8>);

fn signed(key: &KeyPair, seq: u64, stamp_s: f64, body: &[u8]) -> Msg {
    let mut bytes = Vec::with_capacity(16 + body.len());
    bytes.extend_from_slice(&seq.to_be_bytes());
    bytes.extend_from_slice(&stamp_s.to_be_bytes());
    bytes.extend_from_slice(body);
    (seq, stamp_s, body.to_vec(), key.sign(&bytes).to_vec())
}

/// A fresh trust, then each message at its time.
fn trust_case(key: &KeyPair, msgs: &[(Msg, f64)]) -> Case {
    let pk = key.public().to_bytes().to_vec();
    let steps = msgs
        .iter()
        .map(|(m, now)| Step {
            call: "check",
            args: vec![v(&pk), v(m), v(now)],
            shown: format!(
                "trust.check(&key, &Received {{ seq: {}, stamp_s: {:?}, body: {} bytes, signature: .. }}, {now:?})",
                m.0,
                m.1,
                m.2.len()
            ),
        })
        .collect();
    Case {
        object: true,
        steps,
    }
}

pub fn signed_spat(d: &mut Draw) -> Vec<Case> {
    let key = KeyPair::from_seed(7);
    let rogue = KeyPair::from_seed(8);
    let body = b"northbound green 12.0".to_vec();
    let mut cases = first_messages(&key, &body);
    cases.extend(forged_and_replayed(&key, &rogue, &body));
    for _ in 0..150 {
        let n = 1 + d.below(8);
        let mut t = d.f(0.0, 1e6);
        let mut seq = d.below(1000) as u64;
        let mut msgs = Vec::new();
        for _ in 0..n {
            t += d.f(0.0, 1.0);
            seq = match d.below(4) {
                0 => seq,
                1 => seq.saturating_sub(1),
                _ => seq + 1 + d.below(3) as u64,
            };
            let stamp = t - d.f_or_edge(-0.5, 2.5, &[MAX_AGE_S, -MAX_AHEAD_S]);
            let k = if d.one_in(6) { &rogue } else { &key };
            msgs.push((signed(k, seq, stamp, &body), t));
        }
        cases.push(trust_case(&key, &msgs));
    }
    cases
}

/// The first message a fresh trust sees: every seq, every age, each
/// limit and one ulp either side, every edge of the stamp and the clock.
fn first_messages(key: &KeyPair, body: &[u8]) -> Vec<Case> {
    let mut cases = Vec::new();
    for seq in [0, 1, u64::MAX] {
        cases.push(trust_case(key, &[(signed(key, seq, 100.0, body), 100.1)]));
    }
    for age in around(MAX_AGE_S)
        .into_iter()
        .chain(around(-MAX_AHEAD_S))
        .chain(around(0.0))
    {
        cases.push(trust_case(
            key,
            &[(signed(key, 5, 100.0, body), 100.0 + age)],
        ));
    }
    for e in EDGES {
        cases.push(trust_case(key, &[(signed(key, 5, e, body), 100.0)]));
        cases.push(trust_case(key, &[(signed(key, 5, 100.0, body), e)]));
    }
    cases
}

/// Forgeries (another key, a flipped bit, a changed seq or stamp) and
/// replays (the same seq twice, a lower one, one after a forgery or a
/// stale message).
fn forged_and_replayed(key: &KeyPair, rogue: &KeyPair, body: &[u8]) -> Vec<Case> {
    let mut cases = Vec::new();
    let good = signed(key, 9, 100.0, body);
    let mut flipped = good.clone();
    flipped.2[0] ^= 1;
    let mut resigned = good.clone();
    resigned.0 = 10;
    let mut restamped = good;
    restamped.1 = 100.5;
    for m in [signed(rogue, 9, 100.0, body), flipped, resigned, restamped] {
        cases.push(trust_case(key, &[(m, 100.1)]));
    }
    let a = signed(key, 3, 100.0, body);
    let b = signed(key, 4, 100.2, body);
    let sequences = [
        vec![(a.clone(), 100.1), (a.clone(), 100.15)],
        vec![(b.clone(), 100.3), (a.clone(), 100.3)],
        vec![
            (signed(key, 0, 100.0, body), 100.1),
            (signed(key, 0, 100.2, body), 100.3),
        ],
        vec![
            (a, 100.1),
            (signed(rogue, 50, 100.2, body), 100.3),
            (b, 100.3),
        ],
        // A stale message does not move the sequence on.
        vec![
            (signed(key, 20, 90.0, body), 100.0),
            (signed(key, 10, 100.0, body), 100.1),
        ],
    ];
    for msgs in sequences {
        cases.push(trust_case(key, &msgs));
    }
    cases
}

/// A leap second's mark and an unknown end: no time.
const NO_TIME: [u16; 2] = [36_000, 36_001];

/// Time marks and instants: tenths of a second within the hour.
pub const SPATEM_TOL: Tolerance = Tolerance {
    abs: 1e-9,
    rel: 1e-12,
};

const PHASES: [MovementPhaseState; 10] = [
    MovementPhaseState::unavailable,
    MovementPhaseState::dark,
    MovementPhaseState::stop_Then_Proceed,
    MovementPhaseState::stop_And_Remain,
    MovementPhaseState::pre_Movement,
    MovementPhaseState::permissive_Movement_Allowed,
    MovementPhaseState::protected_Movement_Allowed,
    MovementPhaseState::permissive_clearance,
    MovementPhaseState::protected_clearance,
    MovementPhaseState::caution_Conflicting_Traffic,
];

fn spatem_cases(msg: &SPATEM, what: &str, names: &[String]) -> Vec<Case> {
    let Some(bytes) = lessons::spatem::encode(msg) else {
        return Vec::new();
    };
    let mut out = vec![Case::call(
        "made_at_ms",
        vec![v(&bytes)],
        format!("made_at_ms(&{what})"),
    )];
    for n in names {
        out.push(Case::call(
            "read_approach",
            vec![v(&bytes), v(n)],
            format!("read_approach(&{what}, {n:?})"),
        ));
    }
    out
}

/// The message made at `moy`, `ms` (where it has both).
fn made_at(x: &mut SPATEM, moy: u32, ms: u16) {
    let i = &mut x.spat.intersections.0[0];
    if let Some(m) = &mut i.moy {
        m.0 = moy;
    }
    if let Some(t) = &mut i.time_stamp {
        t.0 = ms;
    }
}

/// Every state's end at `mark`.
fn ends_at(x: &mut SPATEM, mark: u16) {
    for s in &mut x.spat.intersections.0[0].states.0 {
        if let Some(t) = &mut s.state_time_speed.0[0].timing {
            t.min_end_time.0 = mark;
            if let Some(max) = &mut t.max_end_time {
                max.0 = mark;
            }
        }
    }
}

/// `m` changed by `f`, said as `what`.
fn changed(m: &SPATEM, what: String, f: impl Fn(&mut SPATEM)) -> (String, SPATEM) {
    let mut x = m.clone();
    f(&mut x);
    (what, x)
}

/// Each mutation of a message: what it is and the message.
fn mutations(d: &mut Draw, m: &SPATEM) -> Vec<(String, SPATEM)> {
    let mut out = missing_fields(m);
    for mark in NO_TIME.into_iter().chain([0, 35_999]) {
        out.push(changed(
            m,
            format!("a SPATEM whose ends are at mark {mark}"),
            |x| {
                ends_at(x, mark);
            },
        ));
    }
    for p in PHASES {
        out.push(changed(
            m,
            format!("a SPATEM whose states are {p:?}"),
            |x| {
                for s in &mut x.spat.intersections.0[0].states.0 {
                    s.state_time_speed.0[0].event_state = p;
                }
            },
        ));
    }
    // The wrap of a minute and of an hour: moy and timeStamp at their ends.
    for (moy, ms) in [
        (59, 59_999),
        (60, 0),
        (0, 0),
        (525_599, 59_999),
        (119, 30_000),
    ] {
        out.push(changed(
            m,
            format!("a SPATEM made at minute {moy}, {ms} ms"),
            |x| {
                made_at(x, moy, ms);
            },
        ));
    }
    for _ in 0..8 {
        let (moy, ms) = (d.below(527_040) as u32, d.below(60_000) as u16);
        let mark = d.below(36_000) as u16;
        let what = format!("a SPATEM made at minute {moy}, {ms} ms, ending at mark {mark}");
        out.push(changed(m, what, |x| {
            made_at(x, moy, ms);
            ends_at(x, mark);
        }));
    }
    out
}

/// The message without each of its optional fields.
fn missing_fields(m: &SPATEM) -> Vec<(String, SPATEM)> {
    let states = |x: &mut SPATEM, f: &dyn Fn(&mut lessons::spatem::MovementEvent)| {
        for s in &mut x.spat.intersections.0[0].states.0 {
            s.state_time_speed.0.iter_mut().for_each(f);
        }
    };
    vec![
        changed(m, "a SPATEM without moy".into(), |x| {
            x.spat.intersections.0[0].moy = None;
        }),
        changed(m, "a SPATEM without timeStamp".into(), |x| {
            x.spat.intersections.0[0].time_stamp = None;
        }),
        changed(m, "a SPATEM whose states have no timing".into(), |x| {
            states(x, &|e| e.timing = None);
        }),
        changed(m, "a SPATEM without maxEndTime".into(), |x| {
            states(x, &|e| {
                if let Some(t) = &mut e.timing {
                    t.max_end_time = None;
                }
            });
        }),
    ]
}

pub fn spatem(d: &mut Draw) -> Vec<Case> {
    let frames = lessons::spatem::spatems();
    let mut names: Vec<String> = frames
        .first()
        .map(|f| f.light.iter().map(|(n, _, _)| n.clone()).collect())
        .unwrap_or_default();
    names.extend(["westbound".to_owned(), String::new()]);
    let mut cases = Vec::new();
    for (k, f) in frames.iter().enumerate() {
        cases.extend(spatem_cases(
            &f.msg,
            &format!("the capture's SPATEM {k}"),
            &names,
        ));
    }
    for k in [0, frames.len() / 2] {
        let Some(f) = frames.get(k) else { continue };
        for (what, m) in mutations(d, &f.msg) {
            cases.extend(spatem_cases(
                &m,
                &format!("{what} (from SPATEM {k})"),
                &names,
            ));
        }
    }
    // Random frames, randomly cut: every reading is judged many times.
    while cases.len() < super::AT_LEAST + 50 {
        let Some(f) = frames.get(d.below(frames.len())) else {
            break;
        };
        let muts = mutations(d, &f.msg);
        let (what, m) = &muts[d.below(muts.len())];
        cases.extend(spatem_cases(m, what, &names));
    }
    cases
}
