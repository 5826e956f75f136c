//! Lesson 4: recording a lane, a waypoint every 3 m.
//!
//! A student drives the lane while the laptop takes GPS fixes ten times a
//! second. A waypoint is kept every ~3 m of travel; a fix that implies an
//! impossible speed is a GPS jump and is ignored; a car standing still
//! (at a red light) must not pile up waypoints on one spot.
//!
//! Fill in `take`, then `station lesson run 4`.

use waypoints::Enu;

// ANCHOR: exercise
/// A GPS fix in the lot's plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    pub t_s: f64,
    pub at: Enu,
}

/// What to do with a fix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Take {
    /// Keep it as the next waypoint.
    Keep,
    /// Closer than the spacing to the last waypoint.
    TooClose,
    /// It implies a speed no car in the lot drives: a GPS jump.
    Jump,
    /// The car is standing still.
    Standing,
}

/// Faster than this between two fixes is a jump, m/s.
pub const MAX_SPEED_MPS: f64 = 15.0;
/// Slower than this between two fixes is standing still, m/s.
pub const STANDING_MPS: f64 = 0.2;

/// Decide about `fix`, given the last fix that was not a jump (`last`)
/// and the last waypoint kept (`kept`).
pub fn take(last: Option<Fix>, kept: Option<Enu>, fix: Fix, spacing_m: f64) -> Take {
    if let Some(l) = last {
        let dt = fix.t_s - l.t_s;
        if dt > 0.0 {
            let speed = l.at.distance_m(fix.at) / dt;
            if speed > MAX_SPEED_MPS {
                return Take::Jump;
            }
            if speed < STANDING_MPS {
                return Take::Standing;
            }
        }
    }
    match kept {
        Some(k) if k.distance_m(fix.at) < spacing_m => Take::TooClose,
        _ => Take::Keep,
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls this; nothing else of the program is read.
    // A fix travels as (t_s, at); the answer as the variant's name.
    let fix = |(t_s, at): (f64, Enu)| Fix { t_s, at };
    lessons::subject::serve(|name, call| match name {
        "take" => call.answer(|(last, kept, now, spacing_m): (Option<(f64, Enu)>, _, _, _)| {
            format!("{:?}", take(last.map(fix), kept, fix(now), spacing_m))
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feed fixes through `take` as the recorder does; the waypoints kept.
    fn record(fixes: &[Fix]) -> Vec<Enu> {
        let (mut last, mut kept) = (None, Vec::<Enu>::new());
        for &f in fixes {
            let t = take(last, kept.last().copied(), f, 3.0);
            if t != Take::Jump {
                last = Some(f);
            }
            if t == Take::Keep {
                kept.push(f.at);
            }
        }
        kept
    }

    fn drive(from_s: u32, to_s: u32, speed: f64) -> Vec<Fix> {
        (from_s * 10..to_s * 10)
            .map(|k| {
                let t = f64::from(k) / 10.0;
                Fix { t_s: t, at: Enu::new(speed * t, 0.0) }
            })
            .collect()
    }

    #[test]
    fn a_steady_drive_gives_a_waypoint_every_3_m() {
        let kept = record(&drive(0, 30, 2.0));
        assert_eq!(kept.len(), 20, "60 m at 3 m spacing: {} waypoints", kept.len());
        for w in kept.windows(2) {
            let d = w[0].distance_m(w[1]);
            assert!((3.0..3.3).contains(&d), "waypoints {d:.2} m apart");
        }
    }

    #[test]
    fn a_gps_jump_is_ignored_and_the_drive_goes_on() {
        let mut fixes = drive(0, 20, 2.0);
        fixes[100].at = Enu::new(fixes[100].at.east_m + 25.0, 18.0);
        let kept = record(&fixes);
        assert!(
            kept.iter().all(|p| p.north_m == 0.0),
            "a fix 30 m off the lane was kept: a jump implies more than {MAX_SPEED_MPS} m/s"
        );
        assert!(kept.len() >= 13, "the drive after the jump is recorded: {}", kept.len());
    }

    #[test]
    fn standing_at_a_red_light_adds_nothing() {
        let mut fixes = drive(0, 10, 2.0);
        // 30 s at the line, the fix wandering by half a centimetre.
        for k in 0..300 {
            let wobble = if k % 2 == 0 { 0.005 } else { -0.005 };
            fixes.push(Fix {
                t_s: 10.0 + f64::from(k) / 10.0,
                at: Enu::new(20.0 + wobble, 0.0),
            });
        }
        let kept = record(&fixes);
        assert!(kept.len() <= 8, "{} waypoints after 20 m and a wait", kept.len());
        assert_eq!(
            take(Some(fixes[150]), Some(Enu::new(0.0, 0.0)), fixes[151], 3.0),
            Take::Standing,
            "a car that moved 1 cm in 0.1 s is standing still: judge the speed between `last` and this fix"
        );
    }

    #[test]
    fn equal_and_backward_times_are_no_jump() {
        let last = Fix { t_s: 5.0, at: Enu::new(10.0, 0.0) };
        // The receiver sent its fix twice, the second moved a little.
        let again = Fix { t_s: 5.0, at: Enu::new(10.02, 0.0) };
        let t = take(Some(last), Some(Enu::new(7.0, 0.0)), again, 3.0);
        assert_eq!(
            t,
            Take::Keep,
            "a fix with the last fix's time and 3.02 m from the last waypoint: expected Keep, got {t:?}: with no time between the fixes there is no speed to judge (dividing by 0 s gives infinity); the spacing decides"
        );
        // A fix older than the last (the receiver's clock stepped back).
        let older = Fix { t_s: 4.0, at: Enu::new(10.0, 0.0) };
        let t = take(Some(last), Some(Enu::new(5.0, 0.0)), older, 3.0);
        assert_eq!(
            t,
            Take::Keep,
            "a fix 1 s older than the last and 5 m from the last waypoint: expected Keep, got {t:?}: a negative time gives a negative speed, which is not standing still"
        );
    }

    #[test]
    fn the_limits_themselves_are_neither_jump_nor_standing() {
        let last = Fix { t_s: 0.0, at: Enu::new(0.0, 0.0) };
        // 7.5 m in 0.5 s: exactly MAX_SPEED_MPS.
        let fast = Fix { t_s: 0.5, at: Enu::new(7.5, 0.0) };
        let t = take(Some(last), Some(Enu::new(0.0, 0.0)), fast, 3.0);
        assert_eq!(
            t,
            Take::Keep,
            "15 m/s exactly is not faster than MAX_SPEED_MPS: expected Keep, got {t:?}: a jump is `>` the limit"
        );
        // 0.1 m in 0.5 s: exactly STANDING_MPS.
        let slow = Fix { t_s: 0.5, at: Enu::new(0.1, 0.0) };
        let t = take(Some(last), Some(Enu::new(-4.0, 0.0)), slow, 3.0);
        assert_eq!(
            t,
            Take::Keep,
            "0.2 m/s exactly is not slower than STANDING_MPS: expected Keep, got {t:?}: standing is `<` the limit"
        );
    }

    #[test]
    fn a_noisy_receiver_still_gives_3_m_spacing() {
        // 2 m/s for 40 s, each fix off by up to ±0.15 m (a good receiver;
        // a fixed pseudo-random sequence, the same every run).
        let mut seed = 12_345_u64;
        let mut noise = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (f64::from((seed >> 32) as u32) / f64::from(u32::MAX) - 0.5) * 0.3
        };
        let fixes: Vec<Fix> = drive(0, 40, 2.0)
            .into_iter()
            .map(|f| Fix { t_s: f.t_s, at: Enu::new(f.at.east_m + noise(), noise()) })
            .collect();
        let kept = record(&fixes);
        assert!(
            (24..=27).contains(&kept.len()),
            "80 m with GPS noise at 3 m spacing: about 26 waypoints, got {}: noise must neither stop the recording (a fix that wobbles is not standing still nor a jump) nor add waypoints",
            kept.len()
        );
        for w in kept.windows(2) {
            let d = w[0].distance_m(w[1]);
            assert!((3.0..3.8).contains(&d), "waypoints {d:.2} m apart with noise: expected 3 to 3.8 m");
        }
    }
}
