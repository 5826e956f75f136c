//! Lesson 9: ∫|a|dt, stops and average speed of a real drive.
//!
//! The paper's cars logged their speed ten times a second; the paper
//! compares drivers by ∫|a|dt (every m/s gained or lost, however briefly),
//! by stops, and by average speed. The logs hold GPS spikes: one sample
//! jumps by several m/s and comes back. A spike of 5 m/s up and down adds
//! 10 m/s of ∫|a|dt that no car drove. Drop the impossible samples first.
//!
//! Fill in the four functions, then `station lesson run 9` (a test reads
//! the paper's own human drive: a clone of its repository, REU2024_DIR).

// ANCHOR: exercise
/// A change faster than this is impossible, m/s² (a car in the lot brakes
/// at most ~5 m/s²).
pub const MAX_ACCEL_MPS2: f64 = 5.0;

/// The samples (time s, speed m/s) without the spikes. A spike is a run of
/// one or two samples that jumps away from the sample before it and back to
/// the sample after it, each faster than `MAX_ACCEL_MPS2` over the time
/// between them; the first and last samples are kept.
pub fn drop_spikes(t: &[f64], v: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = t.len().min(v.len());
    let jump = |i: usize, j: usize| (v[j] - v[i]).abs() > MAX_ACCEL_MPS2 * (t[j] - t[i]);
    let mut spike = vec![false; n];
    for first in 1..n {
        for len in 1..=2 {
            let after = first + len;
            if after < n && jump(first - 1, first) && jump(after - 1, after) {
                spike[first..after].fill(true);
            }
        }
    }
    (0..n).filter(|&i| !spike[i]).map(|i| (t[i], v[i])).unzip()
}

/// ∫|a|dt, m/s: the sum of every change of speed.
pub fn abs_accel(v: &[f64]) -> f64 {
    v.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

/// Moving faster than this, then slower than `STAND_MPS`, is a stop.
pub const MOVING_MPS: f64 = 0.5;
pub const STAND_MPS: f64 = 0.1;

/// How many times the car came to a stand after moving.
pub fn stops(v: &[f64]) -> u32 {
    let (mut moving, mut count) = (false, 0);
    for &x in v {
        if x > MOVING_MPS {
            moving = true;
        } else if x < STAND_MPS && moving {
            moving = false;
            count += 1;
        }
    }
    count
}

/// Distance over time from the moment the car first moves faster than
/// `MOVING_MPS` to the last sample, m/s (the distance from the speeds,
/// trapezoids): the paper's average velocity.
pub fn average_speed(t: &[f64], v: &[f64]) -> f64 {
    let n = t.len().min(v.len());
    let Some(start) = (0..n).find(|&i| v[i] > MOVING_MPS) else {
        return 0.0;
    };
    if start + 1 >= n {
        return 0.0;
    }
    let d: f64 = (start + 1..n)
        .map(|i| (v[i] + v[i - 1]) / 2.0 * (t[i] - t[i - 1]))
        .sum();
    d / (t[n - 1] - t[start])
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these; nothing else of the program is read.
    lessons::subject::serve(|name, call| match name {
        "drop_spikes" => call.answer(|(t, v): (Vec<f64>, Vec<f64>)| drop_spikes(&t, &v)),
        "abs_accel" => call.answer(|(v,): (Vec<f64>,)| abs_accel(&v)),
        "stops" => call.answer(|(v,): (Vec<f64>,)| stops(&v)),
        "average_speed" => call.answer(|(t, v): (Vec<f64>, Vec<f64>)| average_speed(&t, &v)),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_is_dropped_and_costs_nothing() {
        let t: Vec<f64> = (0..50).map(|k| f64::from(k) / 10.0).collect();
        let mut v = vec![2.0; 50];
        v[20] = 7.0;
        let (t2, v2) = drop_spikes(&t, &v);
        assert_eq!(t2.len(), 49, "one sample 5 m/s off for 0.1 s is a spike: expected 49 samples kept, got {}", t2.len());
        assert!(
            abs_accel(&v2) < 1e-9,
            "a steady 2 m/s has no ∫|a|dt once the spike is gone, got {}",
            abs_accel(&v2)
        );
        // A real braking (2 m/s² over seconds) is kept.
        let braking: Vec<f64> = t.iter().map(|s| (4.0 - 2.0 * s).max(0.0)).collect();
        assert_eq!(drop_spikes(&t, &braking).0.len(), 50, "braking at 2 m/s² is a real drive: every sample stays");
    }

    #[test]
    fn stops_and_average_speed_of_a_simple_trace() {
        let t: Vec<f64> = (0..=40).map(f64::from).collect();
        let v: Vec<f64> = (0..=40).map(|k| if (10..20).contains(&k) { 0.0 } else { 2.0 }).collect();
        assert_eq!(stops(&v), 1, "2 m/s, 10 s standing, 2 m/s again: one stop, got {}", stops(&v));
        assert_eq!(stops(&[0.0, 0.0, 1.0, 2.0]), 0, "standing before leaving is no stop");
        let avg = average_speed(&t, &v);
        assert!((avg - 1.5).abs() < 1e-9, "60 m in 40 s is 1.5 m/s, got {avg}");
        // Waiting at the start does not count: the run starts when it moves.
        let late: Vec<f64> = (0..=40).map(|k| if k < 20 { 0.0 } else { 2.0 }).collect();
        let avg = average_speed(&t, &late);
        assert!((avg - 2.0).abs() < 1e-9, "from when it moves: 2 m/s, got {avg}");
        assert!(
            (abs_accel(&v) - 4.0).abs() < 1e-9,
            "down 2 m/s and up 2 m/s is 4 m/s of ∫|a|dt, got {}: add the size of every change, up or down",
            abs_accel(&v)
        );
    }

    #[test]
    fn the_papers_human_drive() {
        let path = lessons::data::paper_drive("human_10green_40red");
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e}: this test reads the paper's own drive; get it with {}", path.display(), lessons::data::HOW_TO_GET_IT));
        let raw = vehicle::drives::parse_csv(&text, &path.display().to_string(), 1).unwrap();
        let (t, v) = drop_spikes(&raw.t_s, &raw.v_mps);
        let avg = average_speed(&t, &v);
        assert!(
            (avg - 2.14).abs() < 0.15,
            "the paper reports 2.14 m/s for this drive, got {avg:.2}"
        );
        let (raw_a, clean_a) = (abs_accel(&raw.v_mps), abs_accel(&v));
        assert!(
            clean_a < raw_a - 5.0,
            "this drive's two GPS spikes and one dropout add about 10 m/s to the raw {raw_a:.1} m/s of ∫|a|dt; without them got {clean_a:.1}"
        );
    }

    #[test]
    fn only_the_spike_goes_its_neighbours_stay() {
        // Speeding up 1 m/s² with one bad sample in the middle.
        let t = [0.0, 0.1, 0.2, 0.3, 0.4];
        let v = [2.0, 2.1, 9.0, 2.3, 2.4];
        let (t2, _) = drop_spikes(&t, &v);
        assert_eq!(
            t2,
            [0.0, 0.1, 0.3, 0.4],
            "only the 9 m/s sample is a spike: its neighbours change smoothly on one side; a spike is far from both neighbours, each over the time to it"
        );
        // The last sample has no neighbour after it: it is kept.
        let (t2, _) = drop_spikes(&[0.0, 0.1, 0.2], &[2.0, 2.0, 9.0]);
        assert_eq!(t2.len(), 3, "the last sample cannot be judged (no sample after it): keep it; mind the index past the end");
    }

    #[test]
    fn a_two_sample_spike_goes_too() {
        // The receiver held a wrong fix for two samples.
        let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        let v = [2.0, 2.0, 8.0, 8.1, 2.0, 2.0];
        let (t2, v2) = drop_spikes(&t, &v);
        assert_eq!(
            t2,
            [0.0, 0.1, 0.4, 0.5],
            "8.0 and 8.1 m/s for 0.2 s, between 2 m/s on both sides, is a spike of two samples: each of them has a neighbour close to it, so judge the run by the samples before and after it; kept {v2:?}"
        );
        // A real change of speed is a step, not a spike: it stays.
        let step = [2.0, 2.0, 8.0, 8.1, 8.0, 8.0];
        assert_eq!(drop_spikes(&t, &step).0.len(), 6, "a jump that does not come back is no spike");
    }

    #[test]
    fn a_noisy_stop_is_one_stop() {
        // Stopping at a light, the GPS speed wobbling around a few tenths.
        let v = [2.0, 1.0, 0.05, 0.3, 0.02, 0.4, 0.0, 0.3, 2.0, 2.0, 0.0];
        assert_eq!(
            stops(&v),
            2,
            "one stop with a wobble (0.3, 0.4 m/s never reach MOVING_MPS again), then a second after driving on: expected 2, got {}: a stop counts once until the car moves faster than MOVING_MPS again",
            stops(&v)
        );
    }

    #[test]
    fn exactly_at_the_limit_is_no_spike() {
        // 5 m/s in 1 s is 5 m/s², exactly MAX_ACCEL_MPS2: not more.
        for v in [[0.0, 5.0, 20.0], [20.0, 5.0, 0.0]] {
            let (t2, _) = drop_spikes(&[0.0, 1.0, 2.0], &v);
            assert_eq!(t2.len(), 3, "{v:?} over 0, 1, 2 s: one side changes by exactly the limit, so the middle sample stays: a spike is `>` the limit on both sides");
        }
    }

    #[test]
    fn the_thresholds_themselves_are_neither_moving_nor_standing() {
        assert_eq!(stops(&[0.5, 0.0]), 0, "0.5 m/s is not faster than MOVING_MPS: it never moved, so no stop");
        assert_eq!(stops(&[1.0, 0.1, 1.0]), 0, "0.1 m/s is not slower than STAND_MPS: no stop");
        let avg = average_speed(&[0.0, 1.0, 2.0], &[0.5, 1.0, 1.0]);
        assert!(
            (avg - 1.0).abs() < 1e-9,
            "the run starts at the first speed above MOVING_MPS (1 s, not the 0.5 m/s at 0 s): 1 m in 1 s, got {avg}"
        );
    }

    #[test]
    fn a_steady_acceleration_and_a_last_moment_start() {
        let avg = average_speed(&[0.0, 1.0, 2.0], &[1.0, 2.0, 3.0]);
        assert!(
            (avg - 2.0).abs() < 1e-9,
            "1, 2, 3 m/s over 2 s is 4 m (trapezoids: the mean of each pair of speeds) in 2 s: 2 m/s, got {avg}"
        );
        let avg = average_speed(&[0.0, 1.0], &[0.0, 2.0]);
        assert!(
            avg.abs() < 1e-12,
            "a car that moves only at the last sample has no time moving: expected 0, got {avg}"
        );
    }
}
