//! Lesson 16, the capstone: your car, all of it.
//!
//! Until now each lesson was one part of a car. Here they drive together:
//! your localisation turns the noisy distance the car measures into the one
//! it plans by; your trust decides which light to believe (a prediction
//! from an old SPaT is a guess, not a green); your advisor chooses the
//! speed; your car following keeps you off the car ahead. The station
//! composes them behind four traits and drives them on scenarios that mix
//! everything (crosswalk and four-way lights, radio outages, GPS noise, a
//! leader), beside the paper's rule and glide. A red crossing or a
//! collision fails; otherwise the composite score (∫|a|dt + energy in Wh +
//! a tenth of the time lost, lower is better) must be within 5 % of the
//! paper rule's, or better. `station lesson grade` drives hidden scenarios of the
//! same kinds, and `station lesson leaderboard` ranks the class.
//!
//! Fill in the four parts (take what you wrote in lessons 4, 8-10 and 15),
//! then `station lesson run 16`.

use lessons::capstone::{Follow, Localise, Parts, Trust};
use lessons::drive::Advisor;
use rsu::LightState;
use vehicle::perception::Perception;
use vehicle::signal::Signal;

/// A SPaT prediction older than this is not believed, s (the car node's
/// timeout).
pub const TIMEOUT_S: f64 = 0.3;

/// How far short of where it measures the car believes the line is, m
/// (your localisation's margin: the tests hold it to this).
pub const MARGIN_M: f64 = 1.0;

// ANCHOR: exercise
/// Where the car is along its lane: an alpha-beta filter on the measured
/// distance, and a margin so that an error never puts the stop line
/// behind the car.
#[derive(Debug, Clone, Default)]
pub struct MyLocalise {
    /// (time, distance, rate) of the last estimate.
    last: Option<(f64, f64, f64)>,
}

impl Localise for MyLocalise {
    fn distance_m(&mut self, measured_m: f64, t_s: f64) -> f64 {
        let estimate = match self.last {
            Some((t0, d0, rate)) if t_s > t0 => {
                let dt = t_s - t0;
                let predicted = d0 + rate * dt;
                let error = measured_m - predicted;
                // mutants: equivalent (replace > with >=): an error of exactly
                // 10 m is a measure-zero event.
                if error.abs() > 10.0 {
                    // A new stop ahead (or a new lap): start again.
                    (measured_m, 0.0)
                } else {
                    // mutants: equivalent (replace / with %): at a 0.1 s step,
                    // `(0.1·error) % dt` is another small rate gain, a filter as
                    // good; the gains are the student's design, the tests bound
                    // the result.
                    (predicted + 0.3 * error, rate + 0.1 * error / dt)
                }
            }
            Some((_, d0, rate)) => (d0, rate),
            None => (measured_m, 0.0),
        };
        self.last = Some((t_s, estimate.0, estimate.1));
        estimate.0 - MARGIN_M
    }
}

/// Which light to believe: a prediction no older than `TIMEOUT_S`.
#[derive(Debug, Clone, Default)]
pub struct MyTrust;

impl Trust for MyTrust {
    fn trusted(&mut self, predicted: Option<Signal>, age_s: Option<f64>) -> Option<Signal> {
        predicted.filter(|_| age_s.is_some_and(|a| (0.0..=TIMEOUT_S).contains(&a)))
    }
}

/// The speed to drive: the limit through a green it can clear, else the
/// average speed that arrives a second after the next green opens.
#[derive(Debug, Clone, Default)]
pub struct MyAdvisor;

impl Advisor for MyAdvisor {
    fn advise(&mut self, p: &Perception) -> f64 {
        let limit = p.speed_limit_mps;
        let (Some(stop), Some(sig)) = (p.stop, p.signal) else {
            return limit;
        };
        let Some(left) = sig.time_left_s else {
            return limit;
        };
        let dx = stop.distance_m.max(0.0);
        let opens_in = match sig.state {
            LightState::Green => {
                // mutants: equivalent (replace < with <=): the margin's own
                // boundary; either side of it clears the zone in time.
                if (dx + stop.zone_m) / limit < left - 0.5 {
                    return limit;
                }
                left + sig.next_duration_s.unwrap_or(0.0)
            }
            _ => left,
        };
        (dx / (opens_in + 1.0)).min(limit)
    }
}

/// Car following: the Intelligent Driver Model, city parameters.
#[derive(Debug, Clone, Default)]
pub struct MyFollow;

impl Follow for MyFollow {
    fn accel(&mut self, v_mps: f64, gap_m: f64, leader_mps: f64) -> f64 {
        let (a, b, time_gap, s0): (f64, f64, f64, f64) = (1.0, 1.5, 1.0, 2.0);
        // mutants: equivalent (replace * with /): T is 1 s, so v·T = v/T.
        let wanted = s0 + (v_mps * time_gap + v_mps * (v_mps - leader_mps) / (2.0 * (a * b).sqrt())).max(0.0);
        let ratio = wanted / gap_m.max(0.1);
        a * (1.0 - ratio * ratio)
    }
}
// ANCHOR_END: exercise

/// Your car: the four parts, each as it starts.
fn parts() -> Parts<MyLocalise, MyTrust, MyAdvisor, MyFollow> {
    Parts {
        localise: MyLocalise::default(),
        trust: MyTrust,
        advisor: MyAdvisor,
        follow: MyFollow,
    }
}

fn main() {
    // The station's simulator makes cars of your parts and asks each part
    // at every step.
    let mut cars = lessons::subject::Objects::default();
    lessons::subject::serve(|name, call| match name {
        "new" => call.answer(|()| cars.add(parts())),
        "clone" => call.answer(|(h,)| cars.clone_of(h)),
        "drop" => call.answer(|(h,)| cars.drop_handle(h)),
        "distance_m" => call.answer(|(h, measured_m, t_s)| {
            cars.get(h).localise.distance_m(measured_m, t_s)
        }),
        "trusted" => call.answer(|(h, predicted, age_s)| cars.get(h).trust.trusted(predicted, age_s)),
        "advise" => call.answer(|(h, p): (u64, vehicle::Perception)| cars.get(h).advisor.advise(&p)),
        "follow" => call.answer(|(h, v_mps, gap_m, leader_mps)| {
            cars.get(h).follow.accel(v_mps, gap_m, leader_mps)
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn localisation_smooths_the_noise_and_keeps_its_margin() {
        // 2 m/s towards a line 60 m off, measured ten times a second with
        // ±0.5 m of error (a fixed sequence).
        let mut l = MyLocalise::default();
        let (mut raw_err, mut est_err) = (0.0, 0.0);
        let mut seed = 99_u64;
        for k in 0..200 {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let noise = (f64::from((seed >> 32) as u32) / f64::from(u32::MAX) - 0.5) * 1.0;
            // The lot's clock does not start at 0.
            let t = 100.0 + f64::from(k) / 10.0;
            let truth = 60.0 - 2.0 * (t - 100.0);
            let d = l.distance_m(truth + noise, t);
            if k >= 50 {
                raw_err += noise * noise;
                est_err += (d + MARGIN_M - truth).powi(2);
                assert!(
                    d < truth,
                    "at {t} s the line is {truth:.2} m off and the car believes {d:.2} m: an estimate must never put the line further than it is (keep the margin)"
                );
            }
        }
        assert!(
            est_err < 0.5 * raw_err,
            "the estimate's squared error {est_err:.2} is not under half the raw {raw_err:.2}: smooth the measurements, following the car's motion"
        );
    }

    #[test]
    fn localisation_follows_the_car_through_a_lost_fix() {
        // Exact measurements at 2 m/s for 5 s, then none for a second.
        let mut l = MyLocalise::default();
        for k in 0..50 {
            let t = 100.0 + f64::from(k) / 10.0;
            l.distance_m(60.0 - 2.0 * (t - 100.0), t);
        }
        let d = l.distance_m(60.0 - 2.0 * 6.0, 106.0);
        assert!(
            (d + MARGIN_M - 48.0).abs() < 0.05,
            "after a second with no fix the car is at 48 m: expected {} (less the margin), got {d:.3}: predict with the car's rate times the time since the last estimate",
            48.0 - MARGIN_M
        );
    }

    #[test]
    fn localisation_starts_again_at_a_new_stop() {
        let mut l = MyLocalise::default();
        for k in 0..20 {
            l.distance_m(5.0 - 0.2 * f64::from(k), f64::from(k) / 10.0);
        }
        let d = l.distance_m(95.0, 2.0);
        assert!(
            (d - (95.0 - MARGIN_M)).abs() < 1e-9,
            "past the line the next stop is 95 m ahead: expected {} at once, got {d}: a jump of more than 10 m is a new stop, not noise",
            95.0 - MARGIN_M
        );
        let mut again = MyLocalise::default();
        let first = again.distance_m(30.0, 0.0);
        let same_time = again.distance_m(31.0, 0.0);
        assert!(
            (first - same_time).abs() < 1e-9,
            "a second measurement at the same instant gives no new motion: expected {first}, got {same_time}"
        );
    }

    #[test]
    fn only_a_fresh_prediction_is_trusted() {
        let sig = Signal {
            state: LightState::Green,
            time_left_s: Some(10.0),
            next_duration_s: Some(25.0),
            cycle_s: Some(50.0),
        };
        let mut t = MyTrust;
        assert_eq!(t.trusted(Some(sig), Some(0.1)), Some(sig), "0.1 s old: trusted");
        assert_eq!(t.trusted(Some(sig), Some(TIMEOUT_S)), Some(sig), "exactly the timeout: trusted");
        assert_eq!(t.trusted(Some(sig), Some(0.5)), None, "0.5 s old: a guess, not a green");
        assert_eq!(t.trusted(Some(sig), Some(-0.1)), None, "from the future: not trusted");
        assert_eq!(t.trusted(Some(sig), Some(f64::NAN)), None, "an age that is no number: not trusted");
        assert_eq!(t.trusted(Some(sig), None), None, "never heard: nothing to trust");
    }

    #[test]
    fn following_brakes_close_behind_and_holds_far_behind() {
        let mut f = MyFollow;
        let close = f.accel(3.0, 3.0, 0.0);
        assert!(close < -1.5, "3 m/s, 3 m behind a standing car: brake hard, got {close}");
        let far = f.accel(3.0, 200.0, 3.0);
        assert!(far > 0.9, "200 m behind: the car ahead holds nothing back, got {far}");
        let stand = f.accel(0.0, 2.0, 0.0);
        assert!(stand.abs() < 1e-9, "standing 2 m (s₀) behind a standing car: 0, got {stand}");
        // The IDM's numbers with a = 1, b = 1.5, T = 1 s, s₀ = 2 m.
        for ((v, gap, lead), want) in [
            ((3.0, 10.0, 2.0), 0.612_525_512_860_841),
            ((2.0, 6.0, 3.0), 0.718_480_721_687_642_9),
            ((1.0, 4.0, 0.0), 0.273_990_224_409_384_7),
        ] {
            let got = f.accel(v, gap, lead);
            assert!(
                (got - want).abs() < 1e-9,
                "{v} m/s, {gap} m behind a car at {lead} m/s: the IDM gives {want:.4} m/s², got {got:.4}: a·(1 − (s*/s)²) with s* = s₀ + max(0, v·T + v·(v − v_lead)/(2√(ab)))"
            );
        }
    }

    #[test]
    fn on_red_the_advisor_arrives_a_little_after_the_green_opens() {
        let mut a = MyAdvisor;
        for (dx, left) in [(40.0, 20.0), (20.0, 8.0), (10.0, 30.0)] {
            let v = a.advise(&lessons::capstone::sample_perception(dx, LightState::Red, left, 25.0));
            assert!(
                v > 0.0 && dx / v >= left + 0.5,
                "{dx} m to a red that turns green in {left} s: at {v:.3} m/s the car arrives in {:.2} s; expected at least half a second after it opens",
                dx / v
            );
        }
    }

    #[test]
    fn the_advisor_never_plans_a_green_it_cannot_clear() {
        let mut a = MyAdvisor;
        for dx in [0.0, 2.0, 10.0, 30.0] {
            for k in 0..=300 {
                let left = f64::from(k) / 10.0;
                let p = lessons::capstone::sample_perception(dx, LightState::Green, left, 25.0);
                let v = a.advise(&p);
                assert!(
                    (0.0..=3.0).contains(&v),
                    "{dx} m, green {left} s: {v} m/s is outside 0 to the limit"
                );
                assert!(
                    v < 3.0 - 1e-9 || (dx + 8.3) / 3.0 <= left,
                    "{dx} m, {left} s of green: advised the limit, but the zone is cleared only after the green"
                );
            }
        }
    }
}
