//! `station experiment` and `station analyze`.

use crate::{scratch, station};
use system_tests::paper_drive;

#[test]
fn experiment_prints_both_tables_and_writes_csv_plots_and_json() {
    let dir = scratch("exp");
    let json = dir.join("runs.json");
    let (ok, out, err) = station(&[
        "experiment",
        "--out",
        dir.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("Table 1.") && out.contains("Table 2."),
        "{out}"
    );
    assert!(
        out.contains("73.2") && out.contains("2.34"),
        "the paper's figures beside ours: {out}"
    );
    let rows: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(rows.len(), 3 * 4 * 2, "configs × drivers × lanes");
    for key in [
        "config",
        "driver",
        "lane",
        "abs_accel_window",
        "abs_accel_run",
        "abs_accel_cruise",
        "reduction_vs_human_window_pct",
        "reduction_vs_human_run_pct",
        "reduction_vs_nonadaptive_cruise_pct",
        "avg_velocity_mps",
        "stops",
        "red_light_violations",
        "energy_wh",
    ] {
        assert!(rows.iter().all(|r| r.get(key).is_some()), "missing {key}");
    }
    let glide: Vec<_> = rows.iter().filter(|r| r["driver"] == "glide").collect();
    assert!(glide
        .iter()
        .all(|r| r["stops"] == 0 && r["red_light_violations"] == 0));
    let files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(count(&files, "csv"), 24, "{files:?}");
    // One per config and lane, and the Pareto plot.
    assert_eq!(count(&files, "png"), 7, "{files:?}");
    assert_eq!(count(&files, "svg"), 7, "{files:?}");
    assert!(out.contains("Comfort against speed"), "{out}");
    let png = std::fs::read(dir.join("25g25r_northbound.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

fn count(files: &[String], ext: &str) -> usize {
    files
        .iter()
        .filter(|f| {
            std::path::Path::new(f)
                .extension()
                .is_some_and(|e| e == ext)
        })
        .count()
}

#[test]
fn sweep_adds_its_table() {
    let (ok, out, err) = station(&[
        "experiment",
        "--no-plots",
        "--configs",
        "25/25",
        "--drivers",
        "human,non-adaptive,glide",
        "--sweep",
        "4",
    ]);
    assert!(ok, "{err}");
    let (_, sweep) = out
        .split_once("Sweep over the light's phase")
        .expect("sweep table");
    let glide = sweep
        .lines()
        .find(|l| l.split_whitespace().take(3).eq(["25/25", "1", "glide"]))
        .unwrap_or_else(|| panic!("{sweep}"));
    let cols: Vec<&str> = glide.split_whitespace().collect();
    assert_eq!(
        &cols[3..6],
        ["8", "0", "0"],
        "8 runs (4 phases × 2 lanes), no stop, no violation: {glide}"
    );
}

#[test]
fn platoons_add_the_fair_end_queues_and_one_speed_cap_to_tables_and_json() {
    let dir = scratch("platoon");
    let json = dir.join("runs.json");
    let (ok, out, err) = station(&[
        "experiment",
        "--configs",
        "25/25",
        "--drivers",
        "human,glide",
        "--cars-per-lane",
        "1,3",
        "--max-speed-mps",
        "2.5",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("Table 3. Fair end of run"), "{out}");
    assert!(out.contains("capped at 2.50 m/s"), "{out}");
    assert!(out.contains("Queues at the light"), "{out}");
    let rows: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    // (1 + 3) cars per lane, two lanes, two drivers.
    assert_eq!(rows.len(), (1 + 3) * 2 * 2);
    for r in &rows {
        for key in [
            "cars_per_lane",
            "end_fair_s",
            "avg_velocity_fair_mps",
            "abs_accel_fair",
            "collisions",
            "max_speed_mps",
            "speed_vs_human_fair_pct",
            "lane_max_queue",
        ] {
            assert!(r.get(key).is_some(), "missing {key}: {r}");
        }
        assert_eq!(r["collisions"], 0, "{r}");
        assert_eq!(r["max_speed_mps"], 2.5, "{r}");
        // The fair end comes at or after the paper's.
        assert!(
            r["end_fair_s"].as_f64().unwrap() >= r["end_s"].as_f64().unwrap() - 1e-9,
            "{r}"
        );
    }
    let platoon: Vec<_> = rows.iter().filter(|r| r["cars_per_lane"] == 3).collect();
    assert_eq!(platoon.len(), 12);
    assert!(
        platoon.iter().any(|r| r["lane_max_queue"] == 3),
        "{platoon:?}"
    );
}

#[test]
fn bad_experiment_input_is_named() {
    let (ok, _, err) = station(&["experiment", "--drivers", "robot"]);
    assert!(!ok);
    assert!(err.contains("unknown driver \"robot\""), "{err}");
    let (ok, _, err) = station(&["experiment", "--configs", "0/10"]);
    assert!(!ok);
    assert!(err.contains("light config \"0/10\""), "{err}");
    let (ok, _, err) = station(&["experiment", "--dt-ms", "0"]);
    assert!(!ok);
    assert!(err.contains("--dt-ms"), "{err}");
    let (ok, _, err) = station(&["experiment", "--cars-per-lane", "20"]);
    assert!(!ok);
    assert!(
        err.contains("does not fit on lane \"northbound\"") && err.contains("at most 16"),
        "{err}"
    );
    for (flag, value) in [
        ("--cars-per-lane", "0"),
        ("--max-speed-mps", "-1"),
        ("--max-speed-mps", "nan"),
        ("--glide-weight", "1.5"),
    ] {
        let arg = format!("{flag}={value}");
        let (ok, _, err) = station(&["experiment", &arg]);
        assert!(!ok, "{flag} {value}");
        assert!(
            err.contains(flag) && err.contains(value),
            "{flag} {value}: {err}"
        );
    }
}

#[test]
fn analyze_reports_the_nine_real_drives() {
    if system_tests::skip_without_reference() {
        return;
    }
    let mut files = Vec::new();
    for d in ["human", "stop", "adaptive"] {
        for c in ["40green_10red", "25green_25red", "10green_40red"] {
            files.push(paper_drive(&format!("{d}_{c}")).display().to_string());
        }
    }
    let args: Vec<&str> = std::iter::once("analyze")
        .chain(files.iter().map(String::as_str))
        .collect();
    let (ok, out, err) = station(&args);
    assert!(ok, "{err}");
    assert_eq!(
        out.lines()
            .filter(|l| l.starts_with("human_")
                || l.starts_with("stop_")
                || l.starts_with("adaptive_"))
            .count(),
        9,
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("human_25green_25red"))
        .unwrap();
    let cols: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cols[7], "2.15", "average velocity, paper 2.14: {row}");
}

#[test]
fn analyze_names_nan_and_the_missing_file() {
    let dir = scratch("nan");
    let path = dir.join("bad.csv");
    std::fs::write(&path, "time,/actor1/acceleration_data,/actor1/distance_data,/actor1/imu_data,/actor1/velocity_data\n1.0,0,5,0,1.0\n1.1,0,5,0,nan\n").unwrap();
    let (ok, _, err) = station(&["analyze", path.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains(&format!(
            "{}:3: column `/actor1/velocity_data`",
            path.display()
        )),
        "{err}"
    );
    let (ok, _, err) = station(&["analyze", "/nonexistent/drive.csv"]);
    assert!(!ok);
    assert!(err.contains("/nonexistent/drive.csv: cannot read"), "{err}");
}

#[test]
fn analyze_drops_shuffled_rows_and_a_time_leap_and_says_so() {
    if system_tests::skip_without_reference() {
        return;
    }
    let real = paper_drive("human_25green_25red");
    let text = std::fs::read_to_string(&real).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    // Rows 200 and 201 swapped; row 400's time leaps 1e7 s.
    lines.swap(200, 201);
    let mut cols: Vec<String> = lines[400].split(',').map(str::to_owned).collect();
    let t: f64 = cols[0].parse().unwrap();
    cols[0] = format!("{}", t + 1e7);
    lines[400] = cols.join(",");
    let dir = scratch("shuffled");
    let path = dir.join("human_25green_25red.csv");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let (ok, out, err) = station(&["analyze", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(
        out.contains("dropped rows: 1 whose time is not after the row before; 1 whose time leaps"),
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("human_25green_25red"))
        .unwrap();
    let cols: Vec<&str> = row.split_whitespace().collect();
    // The same figures as the real file's: start, average speed, energy.
    assert_eq!(cols[7], "2.15", "{row}");
    let start: f64 = cols[3].parse().unwrap();
    let wh: f64 = cols[9].parse().unwrap();
    assert!(start >= 0.0 && wh < 100.0, "{row}");
}

/// A drive whose rows are shuffled, or too short, gives no figures: exit 1,
/// naming the file and the counts.
#[test]
fn analyze_refuses_a_drive_mostly_dropped_or_too_short() {
    if system_tests::skip_without_reference() {
        return;
    }
    let text = std::fs::read_to_string(paper_drive("human_25green_25red")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let (header, rows) = lines.split_at_mut(1);
    // A fixed shuffle: every row swapped with one far from it.
    let n = rows.len();
    for i in 0..n / 2 {
        rows.swap(i, (i * 7919 + 13) % n);
    }
    let dir = scratch("analyze-refused");
    let shuffled = dir.join("shuffled.csv");
    std::fs::write(&shuffled, [header, rows].concat().join("\n") + "\n").unwrap();
    let (ok, out, err) = station(&["analyze", shuffled.to_str().unwrap()]);
    assert!(!ok, "a shuffled drive gave figures: {out}");
    assert!(
        err.contains("shuffled.csv: no figures from this drive:")
            && err.contains("timed rows were dropped"),
        "{err}"
    );
    let short = dir.join("short.csv");
    let head: Vec<&str> = text.lines().take(51).collect();
    std::fs::write(&short, head.join("\n") + "\n").unwrap();
    let (ok, _, err) = station(&["analyze", short.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("short.csv: no figures from this drive:")
            && err.contains("s of samples (50 rows kept"),
        "{err}"
    );
}
