//! `station course check | import | builtin`.

use crate::{scratch, station};
use system_tests::paper_waypoints;

#[test]
fn check_summarises_a_paper_file() {
    if system_tests::skip_without_reference() {
        return;
    }
    let nb = paper_waypoints("northbound");
    let (ok, out, err) = station(&["course", "check", nb.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("paper waypoint file"), "{out}");
    // lane, shape, points, length, then the spacing statistics.
    let row = out.lines().find(|l| l.starts_with("northbound")).unwrap();
    let cols: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(&cols[..4], ["northbound", "loop", "30", "74.60"], "{row}");
    assert!(row.ends_with("1.65 / 2.19 / 8.13"), "{row}");
    assert!(out.contains("stop point   71.69 m"), "{out}");
}

#[test]
fn check_accepts_the_builtin_course() {
    let (ok, out, err) = station(&["course", "check", "builtin:campus-lot"]);
    assert!(ok, "{err}");
    assert!(out.contains("intersection \"crosswalk\""), "{out}");
    assert_eq!(
        out.lines().filter(|l| l.contains("group")).count(),
        2,
        "{out}"
    );
}

#[test]
fn check_reports_every_error_with_lane_and_index() {
    let dir = scratch("bad");
    let path = dir.join("bad.yaml");
    std::fs::write(
        &path,
        "\
name: broken
origin_deg: [42.472, -83.25]
speed_limit_mps: 2.24
lanes:
  - name: a
    closed: false
    points_deg:
      - [42.47200, -83.25]
      - [42.47203, -83.25]
      - [42.47203, -83.25]
      - [.nan, -83.25]
      - [95.0, -83.25]
  - name: b
    closed: false
    points_deg:
      - [42.47200, -83.2501]
      - [42.47203, -83.2501]
      - [42.47206, -83.2501]
      - [42.47209, -83.2501]
      - [42.47300, -83.2501]
  - name: c
    closed: true
    points_deg: [[42.4720, -83.2502]]
intersections:
  - id: x
    approaches:
      - lane: b
        stop_deg: [42.47203, -83.2509]
        end_deg: [42.47206, -83.2501]
        signal_group: b
      - lane: z
        stop_deg: [42.47203, -83.2501]
        end_deg: [42.47206, -83.2501]
        signal_group: z
",
    )
    .unwrap();
    let (ok, out, err) = station(&["course", "check", path.to_str().unwrap()]);
    assert!(!ok, "must fail: {out}");
    let file = path.display().to_string();
    for needle in [
        "lane \"a\" (lanes[0]) point 2: repeats point 1",
        "lane \"a\" (lanes[0]) point 3: coordinate is not a finite number",
        "lane \"a\" (lanes[0]) point 4: latitude 95 is outside",
        "lane \"b\" (lanes[1]) point 4: is 101.2 m from point 3: a jump",
        "lane \"c\" (lanes[2]) points_deg: has 1 point(s)",
        "intersection \"x\" (intersections[0]) approach 0 (lane \"b\") stop_deg: [42.47203, -83.2509] is 65.6 m from the lane",
        "intersection \"x\" (intersections[0]) approach 1 (lane \"z\"): names a lane the course does not have",
    ] {
        assert!(err.contains(&format!("{file}: {needle}")), "missing {needle:?} in\n{err}");
    }
    assert!(err.contains("7 problem(s)"), "{err}");
}

#[test]
fn check_names_line_and_column_of_an_unknown_key() {
    let dir = scratch("key");
    let path = dir.join("key.yaml");
    std::fs::write(
        &path,
        "name: k\norigin_deg: [42.472, -83.25]\nspeed_limit_mps: 2\nspeed: 3\nlanes: []\n",
    )
    .unwrap();
    let (ok, _, err) = station(&["course", "check", path.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains(&format!("{}:4:1: unknown field `speed`", path.display())),
        "{err}"
    );
}

#[test]
fn check_names_a_missing_file() {
    let (ok, _, err) = station(&["course", "check", "/nonexistent/course.yaml"]);
    assert!(!ok);
    assert!(
        err.contains("/nonexistent/course.yaml: cannot read"),
        "{err}"
    );
}

#[test]
fn import_merges_the_paper_lanes_into_one_course() {
    if system_tests::skip_without_reference() {
        return;
    }
    let dir = scratch("import");
    let out_file = dir.join("lot-h.yaml");
    let (nb, eb) = (paper_waypoints("northbound"), paper_waypoints("eastbound"));
    let (ok, out, err) = station(&[
        "course",
        "import",
        "--name",
        "lot-h",
        "-o",
        out_file.to_str().unwrap(),
        nb.to_str().unwrap(),
        eb.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("eastbound"), "{out}");
    let (ok, out, err) = station(&["course", "check", out_file.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(
        out.contains("(course file)") && out.contains("101.41"),
        "{out}"
    );
}

/// A lane of the built-in lot recorded as the console records it: fixes
/// along the lane a second apart at 2 m/s, the zone marked at its
/// approach's stop and end, saved with the console's own calls.
fn record_as_the_console_does(dir: &std::path::Path, lane: &str) -> std::path::PathBuf {
    use waypoints::record::{Mark, Recorder, RecorderConfig};
    let lot = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&lot).expect("the built-in lot");
    let path = route.lane(lane).expect("a lane");
    let approach = lot.intersections[0]
        .approaches
        .iter()
        .find(|a| a.lane == lane)
        .expect("an approach");
    let mut r = Recorder::new(lane, RecorderConfig::default());
    let frame = *route.frame();
    let length = path.length_m();
    let mut k = 0;
    while f64::from(k) * 2.0 < length {
        let (at, _) = path.line.pose_at(f64::from(k) * 2.0);
        r.push(f64::from(k), frame.to_geo(at));
        k += 1;
    }
    r.mark(Mark::Begin, approach.stop_deg);
    r.mark(Mark::End, approach.end_deg);
    let course = r
        .to_course(lane, waypoints::course::DEFAULT_SPEED_LIMIT_MPS, true)
        .expect("a valid recording");
    let out = dir.join(format!("{lane}.yaml"));
    waypoints::yaml::save_course(&course, &out).expect("saving as the console does");
    out
}

#[test]
fn lanes_saved_by_the_console_merge_into_a_course_that_checks_and_drives() {
    let dir = scratch("merge");
    let north = record_as_the_console_does(&dir, "northbound");
    let south = record_as_the_console_does(&dir, "southbound");
    let lot = dir.join("lot.yaml");
    let (ok, out, err) = station(&[
        "course",
        "merge",
        "-o",
        lot.to_str().unwrap(),
        north.to_str().unwrap(),
        south.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("intersection \"intersection\""), "{out}");
    let (ok, out, err) = station(&["course", "check", lot.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(
        out.lines().filter(|l| l.contains(" group ")).count(),
        2,
        "both approaches at one intersection:\n{out}"
    );
    let (ok, out, err) = station(&[
        "experiment",
        "--course",
        lot.to_str().unwrap(),
        "--configs",
        "25/25",
        "--drivers",
        "paper,glide",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("glide"), "{out}");
    // The same lane twice, or a lane of another lot, is refused; nothing
    // is written.
    let bad = dir.join("bad.yaml");
    let (ok, _, err) = station(&[
        "course",
        "merge",
        "-o",
        bad.to_str().unwrap(),
        north.to_str().unwrap(),
        north.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("lane \"northbound\" is also in"),
        "{err}"
    );
    let far = dir.join("far.yaml");
    let text = std::fs::read_to_string(&south)
        .unwrap()
        .replace("42.47", "42.57");
    std::fs::write(&far, text).unwrap();
    let (ok, _, err) = station(&[
        "course",
        "merge",
        "-o",
        bad.to_str().unwrap(),
        north.to_str().unwrap(),
        far.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("not the same lot"), "{err}");
    assert!(!bad.exists(), "a refused merge writes nothing");
}
