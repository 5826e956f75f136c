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
