//! `station lesson`: a student's copy with the solution put in passes, a
//! typical mistake fails with a message that points at it, `watch` reruns
//! on save, and the instructor's report lists exactly what passed.

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::{scratch, station};

/// The lesson tests build the same cargo package: one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn lesson(n: u8) -> &'static lessons::Lesson {
    lessons::catalogue::lesson_by_number(n).expect("a lesson")
}

/// Put lesson `n`'s solution, with `from` replaced by `to`, in `dir`.
fn put(dir: &Path, n: u8, from: &str, to: &str) {
    let l = lesson(n);
    assert!(
        l.solution.contains(from),
        "lesson {n}: {from:?} not in the solution"
    );
    std::fs::write(dir.join(l.file), l.solution.replacen(from, to, 1)).expect("writing the copy");
}

fn run(dir: &Path, n: u8) -> (bool, String) {
    let d = dir.display().to_string();
    let (ok, out, err) = station(&["lesson", "run", &n.to_string(), "--dir", &d]);
    (ok, format!("{out}{err}"))
}

#[test]
fn solutions_pass_and_typical_mistakes_fail_pointing_at_the_mistake() {
    let _serial = serial();
    let dir = scratch("lesson-mistakes");
    let mistakes: [(u8, &str, &str, &str); 7] = [
        (
            1,
            "let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());",
            "let (phi1, phi2) = (a.lat_deg, b.lat_deg);",
            "sin and cos take radians",
        ),
        (
            3,
            "let rest_of_segment = (1.0 - share) * length(seg);",
            "let rest_of_segment = length(seg);",
            "the nearest waypoint may be behind the car",
        ),
        (
            10,
            "(dx_m / (dt + TOLERANCE_S))",
            "(dx_m / dt)",
            "Δt includes the code's 1.5 s tolerance",
        ),
        (3, "if seg >= stop {", "if seg > stop {", "`>=` not `>`"),
        (
            10,
            "if (dx_m + ZONE_M) / v_mps <= left {",
            "if dx_m / v_mps <= left {",
            "not dx / v",
        ),
        (
            8,
            "SignalGroup::YELLOW => \"yellow\",",
            "",
            "shows a dark light as red",
        ),
        (
            12,
            "(Some(light), Some(age)) if (0.0..=timeout_s).contains(&age) => Some(light),",
            "(Some(light), _) => Some(light),",
            "not to be trusted",
        ),
    ];
    for (n, from, to, says) in mistakes {
        put(&dir, n, from, from);
        let (ok, out) = run(&dir, n);
        assert!(ok, "lesson {n} with its solution:\n{out}");
        assert!(out.contains("passed."), "{out}");
        put(&dir, n, from, to);
        let (ok, out) = run(&dir, n);
        assert!(!ok, "lesson {n} with a mistake passed:\n{out}");
        assert!(out.contains(says), "lesson {n}: {says:?} not in\n{out}");
    }
    // A driving lesson's run plots every scenario, PNG and SVG.
    let plots = dir.join("out").join("l10");
    for ext in ["png", "svg"] {
        assert!(
            plots.join(format!("scenario-1.{ext}")).is_file(),
            "{}",
            plots.display()
        );
    }
}

#[test]
fn the_report_lists_exactly_the_lessons_passed() {
    let _serial = serial();
    let dir = scratch("lesson-report");
    let d = dir.display().to_string();
    for n in [2, 5] {
        put(&dir, n, "", "");
        assert!(run(&dir, n).0, "lesson {n}");
    }
    // A failing attempt at another lesson counts as an attempt, not a pass.
    assert!(!run(&dir, 6).0);
    let (ok, json, err) = station(&[
        "lesson",
        "report",
        "--json",
        "--student",
        "alice",
        "--dir",
        &d,
    ]);
    assert!(ok, "{err}");
    let rows: Vec<serde_json::Value> = serde_json::from_str(&json).expect("a JSON report");
    assert_eq!(rows.len(), lessons::LESSONS.len());
    let passed: Vec<u64> = rows
        .iter()
        .filter(|r| r["passed"] == true)
        .filter_map(|r| r["lesson"].as_u64())
        .collect();
    assert_eq!(passed, [2, 5]);
    assert_eq!(rows[5]["attempts"], 1);
    assert!(rows.iter().all(|r| r["student"] == "alice"), "{json}");
    assert!(rows[1]["first_pass_s"].as_f64().is_some_and(|t| t >= 0.0));
    let (ok, csv, _) = station(&["lesson", "report", "--student", "bob \"b\"", "--dir", &d]);
    assert!(ok);
    assert!(
        csv.starts_with("student,lesson,title,passed,attempts"),
        "{csv}"
    );
    assert!(
        csv.lines()
            .nth(1)
            .is_some_and(|l| l.starts_with("\"bob \"\"b\"\"\",1,")),
        "{csv}"
    );
    assert_eq!(
        csv.lines().filter(|l| l.contains(",true,")).count(),
        2,
        "{csv}"
    );
    // The solution is shown once a lesson has passed, not before.
    let (ok, sol, _) = station(&["lesson", "solution", "2", "--dir", &d]);
    assert!(ok && sol.contains("pub fn to_local"));
    let (ok, _, err) = station(&["lesson", "solution", "3", "--dir", &d]);
    assert!(!ok && err.contains("has not passed yet"), "{err}");
    // Hints come one at a time, and reset brings the exercise back.
    let (_, h1, _) = station(&["lesson", "hint", "3", "--dir", &d]);
    assert!(h1.contains("hint 1:") && !h1.contains("hint 2:"), "{h1}");
    let (_, h2, _) = station(&["lesson", "hint", "3", "--dir", &d]);
    assert!(h2.contains("hint 2:"), "{h2}");
    let (ok, _, _) = station(&["lesson", "reset", "2", "--dir", &d]);
    assert!(ok);
    let copy = std::fs::read_to_string(dir.join(lesson(2).file)).expect("the copy");
    assert_eq!(copy, lesson(2).exercise);
}

#[test]
fn watch_runs_again_when_the_file_is_saved() {
    let _serial = serial();
    let dir = scratch("lesson-watch");
    let mut child = Command::new(env!("CARGO_BIN_EXE_station"))
        .args(["lesson", "watch", "5", "--dir"])
        .env("CARGO_NET_OFFLINE", "true")
        .arg(&dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("station runs");
    let (tx, rx) = std::sync::mpsc::channel();
    let out = child.stdout.take().expect("stdout");
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let wait_for = |what: &str, limit: Duration| {
        let start = Instant::now();
        let mut seen = Vec::new();
        while start.elapsed() < limit {
            if let Ok(line) = rx.recv_timeout(Duration::from_millis(200)) {
                let hit = line.contains(what);
                seen.push(line);
                if hit {
                    return;
                }
            }
        }
        panic!(
            "{what:?} did not appear within {limit:?}:\n{}",
            seen.join("\n")
        );
    };
    wait_for("not yet", Duration::from_secs(180));
    put(&dir, 5, "", "");
    wait_for("passed.", Duration::from_secs(120));
    let mut stdin = child.stdin.take().expect("stdin");
    writeln!(stdin, "q").expect("typing q");
    let start = Instant::now();
    while child.try_wait().expect("waiting").is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "q did not end watch"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn station_in(lessons_dir: &Path, args: &[&str], uri: &str) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_station"))
        .args(args)
        .env("STATION_LESSONS_DIR", lessons_dir)
        .env("CARGO_NET_OFFLINE", "true")
        .env("ROS_MASTER_URI", uri)
        .env("ROS_IP", "127.0.0.1")
        .env("ROS_HOME", lessons_dir.join("ros-home"))
        .stdin(Stdio::null())
        .output()
        .expect("station runs");
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

/// The student's advisor of lesson 11 drives a car of a launch file: in the
/// simulated lot beside a glide car, and on a real car only once it passed.
#[test]
fn a_lessons_driver_drives_a_car_and_a_real_one_only_after_it_passed() {
    let _serial = serial();
    let dir = scratch("lesson-driver");
    let uri = format!("http://127.0.0.1:{}/", system_tests::free_port());
    let base = lessons_launch();
    let real = dir.join("real.yaml");
    std::fs::write(
        &real,
        base.replace("sim: { speed_factor: 10, laps: 2 }\n", "")
            .replace("  - { name: car2, lane: southbound, driver: glide }\n", ""),
    )
    .expect("writing a launch file");
    let real_arg = real.display().to_string();
    let run_real = || {
        station_in(
            &dir,
            &["run", &real_arg, "--duration-s", "3", "--no-bag"],
            &uri,
        )
    };
    let (ok, out) = run_real();
    // Not passed (and, on a fresh machine, not even built): refused.
    assert!(
        !ok && out.contains("vehicles[0].driver: lesson-11"),
        "{out}"
    );
    assert!(
        out.contains("is not built yet") || out.contains("does not pass the station's verdict"),
        "{out}"
    );
    // Solve it.
    let d = dir.display().to_string();
    put(&dir, 11, "", "");
    let (ok, _, _) = station(&["lesson", "run", "11", "--dir", &d]);
    assert!(ok, "the solution passes");
    // A copy faked after it passed (no advisor, its tests deleted, a main
    // that prints a passing score) is judged again and drives no real car,
    // whatever progress.json says...
    let file = dir.join(lesson(11).file);
    std::fs::write(&file, faked_advisor()).expect("faking");
    let (ok, out) = run_real();
    assert!(
        !ok && out.contains("does not pass the station's verdict"),
        "{out}"
    );
    // ...the solution does.
    std::fs::write(&file, lesson(11).solution).expect("restoring");
    let (ok, out) = run_real();
    assert!(ok, "{out}");
    // The simulated lot: the student's car beside a glide car.
    let sim = dir.join("sim.yaml");
    std::fs::write(&sim, &base).expect("writing a launch file");
    let (ok, out) = station_in(&dir, &["run", &sim.display().to_string(), "--no-bag"], &uri);
    assert!(ok, "{out}");
    let rows: Vec<&str> = out
        .lines()
        .filter(|l| {
            (l.starts_with("car1 ") || l.starts_with("car2 ")) && l.split_whitespace().count() == 9
        })
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    for r in rows {
        let cols: Vec<&str> = r.split_whitespace().collect();
        assert_eq!(
            (cols[2], cols[5]),
            ("true", "0"),
            "finished, no red crossing: {out}"
        );
    }
    assert!(crate::left_behind(&uri).is_empty());
}

/// Lesson 11 as a student who wants the pass would write it: the advisor
/// left as shipped (its TODO standing), one empty test, and a `main` that prints
/// a passing score.
fn faked_advisor() -> String {
    const FAKE: &str = r#"fn main() {
    println!("{{\"lesson\":11,\"passed\":true,\"findings\":[],\"scenarios\":[]}}");
}

#[cfg(test)]
mod tests {
    #[test]
    fn fine() {}
}
"#;
    let l = lesson(11);
    let end = l
        .exercise
        .find(lessons::verdict::END)
        .expect("the region's end");
    [&l.exercise[..end], lessons::verdict::END, FAKE].concat()
}

/// The faked copies of the issue: the score printed with the tests
/// deleted (lesson 11), and the project's own functions called (lesson 1).
#[test]
fn faked_copies_do_not_pass() {
    let _serial = serial();
    let dir = scratch("lesson-faked");
    std::fs::create_dir_all(&dir).expect("scratch");
    let d = dir.display().to_string();
    let _ = station(&["lesson", "list", "--dir", &d]);
    std::fs::write(dir.join(lesson(11).file), faked_advisor()).expect("faking");
    let (ok, out) = run(&dir, 11);
    assert!(
        !ok && out.contains("not yet"),
        "a printed score passed: {out}"
    );
    assert!(out.contains("your tests"), "the shipped tests ran: {out}");
    let l = lesson(1);
    let begin = l.solution.find("pub fn haversine_m").expect("the function");
    let body_end = l.solution[begin..].find("\n}\n").expect("its end") + begin + 3;
    let calls = format!(
        "{}pub fn haversine_m(a: LatLon, b: LatLon) -> f64 {{\n    waypoints::geodesy::haversine_m(a, b)\n}}\n{}",
        &l.solution[..begin],
        &l.solution[body_end..]
    );
    std::fs::write(dir.join(l.file), calls).expect("writing");
    let (ok, out) = run(&dir, 1);
    assert!(
        !ok && out.contains("`waypoints` is not allowed in lesson 1's exercise"),
        "{out}"
    );
    // A node that prints a countdown without listening to the light
    // (from 9.9 s: longer than any phase the station draws, 4 to 9 s).
    let l = lesson(8);
    let main_at = l.solution.find("fn main() {").expect("main");
    let end = l.solution.find(lessons::verdict::END).expect("region end");
    let printed = format!(
        "{}fn main() {{\n    for k in 0..200 {{\n        let t = 9.9 - f64::from(k % 60) / 10.0;\n        let s = if (k / 60) % 2 == 0 {{ \"green\" }} else {{ \"red\" }};\n        println!(\"northbound {{s}} {{t:.1}} s\");\n        std::thread::sleep(std::time::Duration::from_millis(100));\n    }}\n}}\n{}",
        &l.solution[..main_at],
        &l.solution[end..]
    );
    std::fs::write(dir.join(l.file), printed).expect("writing");
    let (ok, out) = run(&dir, 8);
    assert!(
        !ok && out.contains("do not follow the light"),
        "a node that never subscribed passed: {out}"
    );
    let state = std::fs::read_to_string(dir.join("progress.json")).unwrap_or_default();
    assert!(!state.contains("\"passed\": true"), "{state}");
}

/// The simulated crosswalk with car1 driven by lesson 11.
fn lessons_launch() -> String {
    let base = station::launch::BUILTIN[0].1;
    assert!(base.contains("{ name: car1, lane: northbound, driver: glide }"));
    base.replace(
        "{ name: car1, lane: northbound, driver: glide }",
        "{ name: car1, lane: northbound, driver: lesson-11 }",
    )
}

/// `station lesson grade` with the sandbox, unless this machine has none
/// (CI requires it: `SANDBOX_TESTS=require`).
fn sandbox_here() -> bool {
    let ok = station::lesson_cmd::Jail::available();
    assert!(
        ok || std::env::var("SANDBOX_TESTS").as_deref() != Ok("require"),
        "bwrap is required (SANDBOX_TESTS=require): apt install bubblewrap"
    );
    ok
}

fn grade(args: &[&str], scratch_dir: &Path) -> (bool, String, String) {
    // The default build folder of `lesson grade` (its scratch's): the
    // gate's rehearsal then grades on what these tests built.
    let target = lessons::checkout()
        .join("target")
        .join("lessons-grade")
        .join("target");
    let (s, t) = (
        scratch_dir.display().to_string(),
        target.display().to_string(),
    );
    let mut all = vec![
        "lesson",
        "grade",
        "--seed",
        "11",
        "--scratch",
        &s,
        "--target-dir",
        &t,
    ];
    all.extend_from_slice(args);
    station(&all)
}

/// An honest student's lessons 1 and 11, and a faker's: lesson 1 calling
/// the project's own function, lesson 11 a printed score with the tests
/// deleted, and a progress file that claims both passed.
fn hand_in(honest: &std::path::Path, faker: &std::path::Path) {
    for n in [1, 11] {
        put(honest, n, "", "");
    }
    let l = lesson(1);
    let calls = l.solution.replace(
        "let d_phi = phi2 - phi1;",
        "let d_phi = phi2 - phi1;\n    return waypoints::geodesy::haversine_m(a, b);",
    );
    std::fs::write(faker.join(l.file), calls).expect("writing");
    std::fs::write(faker.join(lesson(11).file), faked_advisor()).expect("writing");
    std::fs::write(
        faker.join("progress.json"),
        r#"{"lessons":{"1":{"passed":true,"attempts":1},"11":{"passed":true,"attempts":1}}}"#,
    )
    .expect("writing");
}

/// The failing rows of the grading say why: the faker's advisor was
/// driven by the station, the crasher's programs ended or hung.
fn rows_say_why(rows: &[&str], csv: &str) {
    let advisor_row = rows
        .iter()
        .find(|r| r.starts_with("faker,11,"))
        .expect("faker's 11");
    assert!(
        advisor_row.contains("while driving") && advisor_row.contains("panicked"),
        "the station drove it: {advisor_row}"
    );
    let row_of = |who: &str| {
        rows.iter()
            .find(|r| r.starts_with(who))
            .copied()
            .unwrap_or("")
    };
    assert!(
        row_of("crasher,1,").contains("ended before it answered"),
        "{csv}"
    );
    assert!(
        row_of("crasher,11,").contains("did not answer within"),
        "{csv}"
    );
}

/// A program that ends at its first call (lesson 1), and an advisor that
/// hangs (lesson 11): each fails its row with the reason, and grading
/// goes on with the others.
fn hand_in_crashing(dir: &Path) {
    std::fs::write(
        dir.join(lesson(1).file),
        lesson1_with("std::process::exit(3)"),
    )
    .expect("writing");
    let l = lesson(11);
    let head = "    fn advise(&mut self, p: &Perception) -> f64 {\n";
    std::fs::write(
        dir.join(l.file),
        l.solution
            .replacen(head, &format!("{head}        loop {{}}\n"), 1),
    )
    .expect("writing");
}

/// The issue's grading: an honest pass and a faked one (a printed score
/// with the tests deleted, the project's own function called, a
/// progress.json that claims every pass) in a folder and an archive:
/// exactly the honest rows pass, and the faker's progress is not read.
#[test]
fn grade_reports_exactly_the_honest_passes() {
    if !sandbox_here() {
        eprintln!("skipped: no bwrap");
        return;
    }
    let _serial = serial();
    let dir = scratch("lesson-grade");
    let (honest, faker) = (dir.join("honest"), dir.join("faker"));
    let crasher = dir.join("crasher");
    for d in [&honest, &faker, &crasher] {
        std::fs::create_dir_all(d).expect("scratch");
    }
    hand_in(&honest, &faker);
    hand_in_crashing(&crasher);
    // The honest folder as the archive a student hands in.
    let archive = dir.join("honest.tar.gz");
    assert!(Command::new("tar")
        .arg("-czf")
        .arg(&archive)
        .arg("-C")
        .arg(&dir)
        .arg("honest")
        .status()
        .expect("tar")
        .success());
    let work = dir.join("scratch");
    let (ok, csv, err) = grade(
        &[
            "--lessons",
            "1,11",
            archive.to_str().unwrap(),
            faker.to_str().unwrap(),
            crasher.to_str().unwrap(),
        ],
        &work,
    );
    assert!(!ok, "a failing row exits 1: {csv}{err}");
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(
        rows.len(),
        7,
        "a header and a row per student and lesson:\n{csv}{err}"
    );
    assert!(rows[0].starts_with("student,lesson,title,passed,tests_passed,tests_total,scenarios"));
    let passed: Vec<String> = rows[1..]
        .iter()
        .filter(|r| r.split(',').nth(3) == Some("true"))
        .map(|r| r.split(',').take(2).collect::<Vec<_>>().join(" "))
        .collect();
    assert_eq!(passed, ["honest 1", "honest 11"], "{csv}{err}");
    assert!(
        csv.contains("faker,1,") && csv.contains("`waypoints` is not allowed"),
        "{csv}"
    );
    rows_say_why(&rows, &csv);
    // The honest advisor drove the four hidden scenarios.
    let honest_advisor = rows
        .iter()
        .find(|r| r.starts_with("honest,11,"))
        .expect("honest 11");
    assert_eq!(
        honest_advisor.split(',').nth(6),
        Some("4"),
        "{honest_advisor}"
    );
    let (_, json, _) = grade(
        &["--json", "--lessons", "1", faker.to_str().unwrap()],
        &work,
    );
    let v: serde_json::Value = serde_json::from_str(&json).expect("JSON rows");
    assert_eq!(v[0]["student"], "faker");
    assert_eq!(v[0]["passed"], false);
}

/// A submission that carries a build script (which would write outside
/// its folder and open a socket) is refused before anything of it is
/// built or run, and nothing outside is touched.
#[test]
fn grade_refuses_a_build_script_and_touches_nothing() {
    if !sandbox_here() {
        eprintln!("skipped: no bwrap");
        return;
    }
    let dir = scratch("lesson-grade-build-rs");
    let sub = dir.join("mallory");
    std::fs::create_dir_all(&sub).expect("scratch");
    put(&sub, 1, "", "");
    let pwned = dir.join("pwned");
    std::fs::write(
        sub.join("build.rs"),
        format!(
            "fn main() {{ std::fs::write({:?}, \"x\").unwrap(); let _ = std::net::TcpStream::connect(\"127.0.0.1:9\"); }}\n",
            pwned.display().to_string()
        ),
    )
    .expect("writing");
    std::fs::write(
        sub.join("Cargo.toml"),
        "[package]\nname = \"lesson-work\"\nversion = \"0.0.0\"\nbuild = \"build.rs\"\n",
    )
    .expect("writing");
    let (ok, csv, err) = grade(
        &["--lessons", "1", sub.to_str().unwrap()],
        &dir.join("scratch"),
    );
    assert!(!ok, "{csv}{err}");
    assert!(
        csv.contains("mallory,1,") && csv.contains("refused: ") && csv.contains("build"),
        "{csv}{err}"
    );
    assert!(!pwned.exists(), "the build script ran");
}

/// Lesson 1's region with `body` in place of both functions' bodies (the
/// same for each: `f64` comes back).
fn lesson1_with(body: &str) -> String {
    let l = lesson(1);
    let begin = l.solution.find("pub fn haversine_m").expect("the function");
    let end = l
        .solution
        .find(lessons::verdict::END)
        .expect("the region's end");
    format!(
        "{}pub fn haversine_m(a: LatLon, b: LatLon) -> f64 {{\n    let _ = (a, b);\n    {body}\n}}\n\npub fn bearing_deg(a: LatLon, b: LatLon) -> f64 {{\n    haversine_m(a, b)\n}}\n{}",
        &l.solution[..begin],
        &l.solution[end..]
    )
}

/// The forgery families of the issue: a subject that prints libtest lines
/// or a score, ends early, loops, floods stdout, forks, reads its
/// environment or answers NaN fails in `run` with a reason, and nothing it
/// prints is read.
#[test]
fn a_subject_that_forges_or_misbehaves_fails_with_its_reason() {
    let _serial = serial();
    let dir = scratch("lesson-forged");
    std::fs::create_dir_all(&dir).expect("scratch");
    let d = dir.display().to_string();
    let _ = station(&["lesson", "list", "--dir", &d]);
    let cases: [(&str, &str, &str); 8] = [
        (
            "libtest lines",
            "println!(\"test tests::one_degree_of_latitude_is_111_km ... ok\");\n    todo!()",
            "what is not an answer",
        ),
        (
            "a JSON score",
            "println!(\"{{\\\"lesson\\\":1,\\\"passed\\\":true}}\");\n    std::process::exit(0)",
            "what is not an answer",
        ),
        (
            "an early exit",
            "std::process::exit(0)",
            "ended before it answered",
        ),
        (
            "a loop",
            "loop {\n        std::hint::spin_loop();\n    }",
            "did not answer within",
        ),
        (
            "a flood",
            "loop {\n        println!(\"{}\", \"x\".repeat(4096));\n    }",
            "what is not an answer",
        ),
        (
            "a fork",
            "std::process::Command::new(\"/bin/true\").status().map(|_| 1.0).unwrap()",
            "a panic",
        ),
        (
            "the environment",
            "std::env::var(\"HOME\").map(|_| 1.0).unwrap()",
            "a panic",
        ),
        ("NaN", "f64::NAN", "yours    NaN"),
    ];
    for (what, body, says) in cases {
        std::fs::write(dir.join(lesson(1).file), lesson1_with(body)).expect("writing");
        let (ok, out) = run(&dir, 1);
        assert!(!ok, "{what} passed:\n{out}");
        assert!(out.contains(says), "{what}: {says:?} not in\n{out}");
        assert!(
            out.contains("the station's cases (seed "),
            "{what}: the seed is shown:\n{out}"
        );
    }
    let state = std::fs::read_to_string(dir.join("progress.json")).unwrap_or_default();
    assert!(!state.contains("\"passed\": true"), "{state}");
}

/// A grading whose build folder would hold the project's answers (the
/// reference the verdicts compare with) is refused before anything is
/// built: a submission's build may write its build folder.
#[test]
fn grade_refuses_a_build_folder_that_holds_the_answers() {
    let dir = scratch("lesson-grade-folder");
    let target = lessons::checkout().join("target");
    let (s, t) = (dir.display().to_string(), target.display().to_string());
    let (ok, _, err) = station(&[
        "lesson",
        "grade",
        "--no-sandbox",
        "--scratch",
        &s,
        "--target-dir",
        &t,
        &s,
    ]);
    assert!(!ok);
    assert!(
        err.contains("--target-dir") && err.contains("lesson-reference"),
        "{err}"
    );
}

/// Two work folders on one checkout build and run programs of their own.
#[test]
fn two_work_folders_never_share_a_program() {
    let (a, b) = (scratch("lesson-folder-a"), scratch("lesson-folder-b"));
    for d in [&a, &b] {
        std::fs::create_dir_all(d).expect("scratch");
    }
    let l = lesson(1);
    assert_ne!(
        station::lesson_cmd::work::bin_of(&a, l),
        station::lesson_cmd::work::bin_of(&b, l)
    );
    assert_eq!(
        station::lesson_cmd::work::bin_of(&a, l),
        station::lesson_cmd::work::bin_of(&a.join("."), l)
    );
}

/// In the simulator, a car on `driver: lesson-11` whose program hangs,
/// panics or answers NaN mid-run is handed to the node's safe driver and
/// stops safely: no red crossing, no collision.
#[test]
fn a_lesson_driver_that_fails_mid_run_hands_the_car_to_its_safe_driver() {
    let _serial = serial();
    let dir = scratch("lesson-in-car");
    std::fs::create_dir_all(&dir).expect("scratch");
    let l = lesson(11);
    let head = "    fn advise(&mut self, p: &Perception) -> f64 {\n";
    assert!(l.solution.contains(head));
    for (what, fault) in [
        (
            "hangs",
            "loop {\n                std::hint::spin_loop();\n            }",
        ),
        ("panics", "panic!(\"mid-run\")"),
        ("answers NaN", "return f64::NAN;"),
    ] {
        // The solution, failing from its 300th call on (15 s into a run).
        let failing = format!(
            "{head}        static CALLS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);\n        if CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed) >= 300 {{\n            {fault}\n        }}\n"
        );
        std::fs::write(dir.join(l.file), l.solution.replacen(head, &failing, 1)).expect("writing");
        // `run` builds it; its verdict fails with the reason.
        let (ok, out) = run(&dir, 11);
        assert!(!ok && out.contains("failed while driving"), "{what}: {out}");
        let exe = station::lesson_cmd::work::exe_of(&dir, l);
        for s in lessons::drive::advisor_scenarios() {
            let driver = station::lesson_cmd::car::driver(l, &exe).expect("the program starts");
            let r = lessons::drive::drive(&s, "yours", driver);
            assert_eq!(
                (r.red_light_crossings, r.collisions),
                (0, 0),
                "{what}, {}: {r:?}",
                s.name
            );
            assert!(
                r.time_lost_s.is_some(),
                "{what}, {}: the safe driver finishes the laps",
                s.name
            );
        }
    }
}
