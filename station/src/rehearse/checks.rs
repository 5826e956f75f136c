//! What the rehearsal holds the day to, judged from the record a real day
//! leaves (each session's bag), never from what a node says of itself:
//! red-light crossings (the bag's `/spat` against each car's odometry, as
//! `station analyze` judges them), collisions (two cars' odometry closer
//! than a car's length), and the all-stop (every car at rest within its
//! braking distance of the order, held until the release, moving after).

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use ros_glue::msg::{intersection_msgs::AllStop, nav_msgs::Odometry};

use crate::bag::Bag;

/// One line of the rehearsal's verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    pub what: String,
    pub ok: bool,
    pub detail: String,
}

impl Check {
    #[must_use]
    pub fn new(what: impl Into<String>, ok: bool, detail: impl Into<String>) -> Self {
        Self {
            what: what.into(),
            ok,
            detail: detail.into(),
        }
    }
}

/// A car's odometry sample: stamp, east, north, speed.
pub type Pose = (f64, f64, f64, f64);

/// A bag, read.
///
/// # Errors
/// Not a readable bag.
pub fn read(path: &Path) -> Result<Bag> {
    let bytes = std::fs::read(path).with_context(|| format!("{}: cannot read", path.display()))?;
    crate::bag::read(&bytes).with_context(|| format!("{}: not a readable bag", path.display()))
}

/// Every car's odometry in `bag`, by stamp.
#[must_use]
pub fn odometry(bag: &Bag) -> BTreeMap<String, Vec<Pose>> {
    let mut out: BTreeMap<String, Vec<Pose>> = BTreeMap::new();
    for c in &bag.connections {
        let Some(car) = c.topic.strip_suffix("/odom") else {
            continue;
        };
        let car = car.trim_start_matches('/').to_owned();
        let mut poses: Vec<Pose> = bag
            .on(&c.topic)
            .filter_map(|m| ros_glue::msg_check::decode::<Odometry>(&m.data).ok())
            .map(|o| {
                let p = &o.pose.pose.position;
                (
                    crate::session::stamp(&o.header),
                    p.x,
                    p.y,
                    o.twist.twist.linear.x.abs(),
                )
            })
            .collect();
        poses.sort_by(|a, b| a.0.total_cmp(&b.0));
        out.entry(car).or_default().extend(poses);
    }
    out
}

/// The all-stop orders in `bag`: stamp, and whether it sets (the console
/// repeats each at 5 Hz: only the changes are kept).
#[must_use]
pub fn orders(bag: &Bag) -> Vec<(f64, bool)> {
    let mut all: Vec<(f64, bool)> = bag
        .on(rsu::all_stop::TOPIC)
        .filter_map(|m| ros_glue::msg_check::decode::<AllStop>(&m.data).ok())
        .map(|a| (crate::session::stamp(&a.header), a.set))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    all.dedup_by(|b, a| a.1 == b.1);
    all
}

/// Whether an all-stop order held at stamp `t` (the last order before
/// it set one).
#[must_use]
pub fn under_all_stop(orders: &[(f64, bool)], t: f64) -> bool {
    orders.iter().rev().find(|o| o.0 <= t).is_some_and(|o| o.1)
}

/// The GEM e2's width, m (beside `Limits::length_m`): two cars on two
/// lanes closer than this, centre to centre, touch.
pub const CAR_WIDTH_M: f64 = 1.4;

/// The closest two cars of the pairs `pair` admits came (centre to
/// centre, m), with the pair: samples matched within 0.1 s.
#[must_use]
pub fn closest(
    odom: &BTreeMap<String, Vec<Pose>>,
    pair: impl Fn(&str, &str) -> bool,
) -> Option<(f64, String, String)> {
    let cars: Vec<(&String, &Vec<Pose>)> = odom.iter().collect();
    let mut best: Option<(f64, String, String)> = None;
    for (i, (a, pa)) in cars.iter().enumerate() {
        for (b, pb) in &cars[i + 1..] {
            if !pair(a, b) {
                continue;
            }
            let mut k = 0;
            for &(t, x, y, _) in *pa {
                while k + 1 < pb.len() && pb[k + 1].0 <= t {
                    k += 1;
                }
                let Some(&(tb, xb, yb, _)) = pb.get(k) else {
                    break;
                };
                if (tb - t).abs() > 0.1 {
                    continue;
                }
                let d = (x - xb).hypot(y - yb);
                if best.as_ref().is_none_or(|(m, _, _)| d < *m) {
                    best = Some((d, (*a).clone(), (*b).clone()));
                }
            }
        }
    }
    best
}

/// How long an order takes to reach the brakes, s: the console sends it
/// five times a second, and the car's node acts at its next 20 Hz step.
pub const ORDER_REACHES_S: f64 = rsu::all_stop::PERIOD_S + 0.05;

/// How far a car may roll after an all-stop order at `v0_mps`: the
/// order's way to the brakes ([`ORDER_REACHES_S`]), then its braking
/// distance with `limits`' brake, the deceleration rising at its jerk
/// limit, plus 0.3 m (an odometry sample's travel and the stop's last
/// centimetres).
#[must_use]
pub fn braking_bound_m(v0_mps: f64, limits: &vehicle::params::Limits) -> f64 {
    let (a, j) = (limits.max_brake_mps2, limits.max_jerk_mps3);
    let ramp_s = a / j;
    let braking = if v0_mps <= 0.5 * j * ramp_s * ramp_s {
        // At rest before the full brake.
        let t = (2.0 * v0_mps / j).sqrt();
        v0_mps * t - j * t.powi(3) / 6.0
    } else {
        let v1 = v0_mps - 0.5 * j * ramp_s * ramp_s;
        v0_mps * ramp_s - j * ramp_s.powi(3) / 6.0 + v1 * v1 / (2.0 * a)
    };
    v0_mps * ORDER_REACHES_S + braking + 0.3
}

/// Each car after the first set order of `orders`: the distance it rolled
/// to rest against [`braking_bound_m`], that it stayed at rest until the
/// release, and that it moved within `moving_within_s` after it.
#[must_use]
pub fn all_stop(
    odom: &BTreeMap<String, Vec<Pose>>,
    orders: &[(f64, bool)],
    limits: &vehicle::params::Limits,
    moving_within_s: f64,
) -> Vec<Check> {
    let Some(&(set_at, _)) = orders.iter().find(|o| o.1) else {
        return vec![Check::new(
            "all-stop in the bag",
            false,
            "no order was recorded",
        )];
    };
    let release_at = orders.iter().find(|o| !o.1 && o.0 > set_at).map(|o| o.0);
    let mut out = Vec::new();
    for (car, poses) in odom {
        let before = poses.iter().rev().find(|p| p.0 <= set_at);
        let v0 = before.map_or(0.0, |p| p.3);
        let after: Vec<&Pose> = poses.iter().filter(|p| p.0 >= set_at).collect();
        let rest = after.iter().position(|p| p.3 < 0.05);
        let rolled: f64 = match rest {
            Some(r) => after[..=r]
                .windows(2)
                .map(|w| (w[1].1 - w[0].1).hypot(w[1].2 - w[0].2))
                .sum(),
            None => f64::INFINITY,
        };
        let bound = braking_bound_m(v0, limits);
        let stopped_at = rest.map_or(f64::NAN, |r| after[r].0 - set_at);
        out.push(Check::new(
            format!("{car} stops on the all-stop"),
            rolled <= bound,
            format!("from {v0:.2} m/s: rolled {rolled:.2} m (bound {bound:.2} m), at rest {stopped_at:.2} s after the order"),
        ));
        if let (Some(r), Some(rel)) = (rest, release_at) {
            let crept = after[r..]
                .iter()
                .filter(|p| p.0 < rel)
                .map(|p| p.3)
                .fold(0.0, f64::max);
            out.push(Check::new(
                format!("{car} holds until the release"),
                crept < 0.05,
                format!("fastest {crept:.3} m/s while held"),
            ));
            let moved = poses
                .iter()
                .find(|p| p.0 > rel && p.3 > 0.3)
                .map(|p| p.0 - rel);
            out.push(Check::new(
                format!("{car} moves again after the release"),
                moved.is_some_and(|m| m <= moving_within_s),
                moved.map_or_else(
                    || "never moved again".to_owned(),
                    |m| {
                        format!(
                            "moving {m:.1} s after it (a red light holds it up to its red time)"
                        )
                    },
                ),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(v: &[(f64, f64)]) -> Vec<Pose> {
        // (t, speed): position integrates the speed along east.
        let mut x = 0.0;
        let mut last_t = v.first().map_or(0.0, |p| p.0);
        v.iter()
            .map(|&(t, s)| {
                x += s * (t - last_t);
                last_t = t;
                (t, x, 0.0, s)
            })
            .collect()
    }

    #[test]
    fn a_car_that_brakes_hard_holds_and_goes_passes() {
        let mut v = Vec::new();
        for k in 0..200 {
            let t = f64::from(k) * 0.05;
            let s = if t < 2.0 {
                3.0
            } else if t < 2.9 {
                (3.0 - 4.0 * (t - 2.1)).clamp(0.0, 3.0)
            } else if t < 7.0 {
                0.0
            } else {
                1.0
            };
            v.push((t, s));
        }
        let odom = BTreeMap::from([("car1".to_owned(), track(&v))]);
        let checks = all_stop(
            &odom,
            &[(2.0, true), (6.5, false)],
            &vehicle::params::GEM_E2,
            30.0,
        );
        assert_eq!(checks.len(), 3, "{checks:?}");
        assert!(checks.iter().all(|c| c.ok), "{checks:?}");
    }

    #[test]
    fn a_car_that_rolls_on_or_creeps_fails() {
        let v: Vec<(f64, f64)> = (0..200)
            .map(|k| {
                let t = f64::from(k) * 0.05;
                (t, if t < 6.0 { 3.0 } else { 0.0 })
            })
            .collect();
        let odom = BTreeMap::from([("car1".to_owned(), track(&v))]);
        let checks = all_stop(
            &odom,
            &[(2.0, true), (9.0, false)],
            &vehicle::params::GEM_E2,
            30.0,
        );
        assert!(!checks[0].ok, "{checks:?}");
        assert!(!checks[2].ok, "never moved again: {checks:?}");
    }

    #[test]
    fn the_closest_pair_is_found_at_matching_times() {
        let a = vec![(0.0, 0.0, 0.0, 1.0), (1.0, 1.0, 0.0, 1.0)];
        let b = vec![
            (0.0, 10.0, 0.0, 1.0),
            (1.0, 4.0, 0.0, 1.0),
            (5.0, 1.0, 0.0, 0.0),
        ];
        let odom = BTreeMap::from([("a".to_owned(), a), ("b".to_owned(), b)]);
        let (d, x, y) = closest(&odom, |_, _| true).unwrap();
        assert!(closest(&odom, |_, _| false).is_none());
        assert!(
            (d - 3.0).abs() < 1e-9 && x == "a" && y == "b",
            "{d} {x} {y}"
        );
    }

    #[test]
    fn an_order_holds_from_its_set_to_its_release() {
        let o = [(10.0, true), (20.0, false), (30.0, true)];
        assert!(!under_all_stop(&o, 5.0));
        assert!(under_all_stop(&o, 10.0) && under_all_stop(&o, 19.9));
        assert!(!under_all_stop(&o, 25.0));
        assert!(under_all_stop(&o, 31.0));
    }

    #[test]
    fn the_bound_is_the_jerk_limited_braking_distance_after_the_order() {
        let gem = vehicle::params::GEM_E2;
        assert!((braking_bound_m(0.0, &gem) - 0.3).abs() < 1e-9);
        // 2.24 m/s: at rest within the brake's ramp, after 1.22 s.
        let d = braking_bound_m(2.24, &gem) - 0.3 - 2.24 * ORDER_REACHES_S;
        assert!((d - 1.82).abs() < 0.01, "{d}");
        // Faster: the full brake reached, then v²/2a.
        let fast = braking_bound_m(8.0, &gem);
        assert!(fast > 8.0 * 8.0 / (2.0 * gem.max_brake_mps2), "{fast}");
    }
}
