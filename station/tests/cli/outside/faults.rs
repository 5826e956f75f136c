//! `station faults` on a course file: loops and an open lane, platoons,
//! either mode.

use crate::{scratch, station};

/// The built-in lot with a 300 m open corridor beside it, as a file.
fn mixed_course() -> std::path::PathBuf {
    let course = waypoints::builtin::lot_and_corridor();
    let path = scratch("faults-course").join("mixed.yaml");
    let text = waypoints::yaml::to_string(&course).expect("the course as YAML");
    std::fs::write(&path, text).expect("the course file");
    path
}

#[test]
fn the_sweep_runs_on_a_course_file_in_either_mode_with_platoons() {
    let course = mixed_course();
    for mode in ["crosswalk", "four-way"] {
        let (ok, out, err) = station(&[
            "faults",
            "--course",
            course.to_str().unwrap(),
            "--mode",
            mode,
            "--cars-per-lane",
            "3",
            "--runs",
            "2",
        ]);
        assert!(ok, "{mode}: {err}\n{out}");
        assert!(
            out.contains("3 car(s) per lane") && out.contains(mode),
            "{out}"
        );
        // Six kinds, each a row of 2 runs with nothing unsafe and every
        // car finished.
        for kind in vehicle::faults::FaultKind::ALL {
            let row = out
                .lines()
                .find_map(|l| l.strip_prefix(kind.name()))
                .unwrap_or_else(|| panic!("{mode}: no row for {kind}: {out}"));
            let f: Vec<&str> = row.split_whitespace().take(4).collect();
            assert_eq!(f, ["2", "0", "0", "0"], "{mode} {kind}: {out}");
        }
        assert!(
            !out.contains("glide under"),
            "the loss target is the lot's: {out}"
        );
    }
}

#[test]
fn a_mode_the_course_cannot_run_and_a_bad_count_are_refused_by_name() {
    let (ok, _, err) = station(&["faults", "--mode", "manual"]);
    assert!(!ok && err.contains("--mode"), "{err}");
    let (ok, _, err) = station(&["faults", "--cars-per-lane", "0"]);
    assert!(!ok && err.contains("--cars-per-lane"), "{err}");
    let (ok, _, err) = station(&["faults", "--course", "/nonexistent/lot.yaml"]);
    assert!(!ok && err.contains("/nonexistent/lot.yaml"), "{err}");
}
