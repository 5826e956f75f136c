//! The paper's nine real drives: cleaning, figures against the paper's
//! published averages, and the fit of the human model.

use system_tests::paper_drive;
use vehicle::drives::{clean, fit_human, parse_csv, CleanDrive};
use vehicle::human::FITTED;

fn load(stem: &str) -> CleanDrive {
    let path = paper_drive(stem);
    let text = std::fs::read_to_string(&path).expect("reference drive");
    clean(&parse_csv(&text, &path.display().to_string(), 1).expect("parses"))
}

const CONFIGS: [&str; 3] = ["40green_10red", "25green_25red", "10green_40red"];

/// The paper's Table 2 (human, adaptive), and what our figures give on its
/// own drives: distance over time from when the car starts rolling.
#[test]
fn average_velocity_of_the_real_drives_matches_the_paper() {
    if system_tests::skip_without_reference() {
        return;
    }
    let paper = [[2.34, 2.07], [2.14, 2.06], [2.14, 1.95]];
    for (cfg, [human, adaptive]) in CONFIGS.iter().zip(paper) {
        for (driver, want) in [("human", human), ("adaptive", adaptive)] {
            let f = load(&format!("{driver}_{cfg}")).figures().unwrap();
            assert!(
                (f.avg_velocity_mps - want).abs() < 0.03,
                "{driver} {cfg}: {} vs paper {want}",
                f.avg_velocity_mps
            );
        }
    }
}

#[test]
fn cleaning_removes_the_impossible_spike_and_keeps_the_rest() {
    if system_tests::skip_without_reference() {
        return;
    }
    // stop_10green_40red holds a 9.46e7 m/s first difference from (0, 0).
    let d = load("stop_10green_40red");
    assert!(
        d.v_mps.iter().all(|&v| v <= 11.1),
        "no sample above the top speed"
    );
    let kept = d.t_s.len() as f64 / (d.t_s.len() + d.dropped) as f64;
    assert!(kept > 0.97, "kept {kept}");
    // The human drives are clean GPS: nothing (or one sample) goes.
    for cfg in CONFIGS {
        assert!(load(&format!("human_{cfg}")).dropped <= 1);
    }
}

/// The human model's constants are the fit (rounded), not a guess.
#[test]
fn fitted_human_constants_are_the_fit_of_the_real_drives() {
    if system_tests::skip_without_reference() {
        return;
    }
    let drives: Vec<CleanDrive> = CONFIGS
        .iter()
        .map(|c| load(&format!("human_{c}")))
        .collect();
    let fit = fit_human(&drives);
    assert!((fit.cruise_mps - FITTED.cruise_mps).abs() < 0.01, "{fit:?}");
    assert!(
        (fit.wobble_sd_mps - FITTED.wobble_sd_mps).abs() < 0.01,
        "{fit:?}"
    );
    assert!(
        (fit.speed_tau_s - FITTED.wobble_tau_s).abs() < 0.11,
        "{fit:?}"
    );
    assert!((fit.brake_mps2 - FITTED.brake_mps2).abs() < 0.01, "{fit:?}");
    assert!((fit.accel_mps2 - FITTED.accel_mps2).abs() < 0.01, "{fit:?}");
}
