//! The docs' facts, held to the code: every count and figure the README,
//! ARCHITECTURE.md and the book state that the code knows is read from the
//! code here (or from the station's own output), so a change that makes a
//! sentence false fails the tests instead of drifting.

use std::path::{Path, PathBuf};

use crate::station;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the checkout")
        .to_path_buf()
}

fn read(relative: &str) -> String {
    std::fs::read_to_string(root().join(relative))
        .unwrap_or_else(|e| panic!("reading {relative}: {e}"))
}

/// README.md, ARCHITECTURE.md and every chapter of the book (less the
/// generated files), each with its path.
fn docs() -> Vec<(String, String)> {
    fn walk(dir: &Path, base: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("the book's folder")
            .map(|e| e.expect("an entry").path())
            .collect();
        entries.sort();
        for path in entries {
            let relative = path
                .strip_prefix(base)
                .expect("inside")
                .display()
                .to_string();
            if path.is_dir() && !relative.ends_with("generated") {
                walk(&path, base, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push((relative, std::fs::read_to_string(&path).expect("a chapter")));
            }
        }
    }
    let mut out = vec![
        ("README.md".to_owned(), read("README.md")),
        ("ARCHITECTURE.md".to_owned(), read("ARCHITECTURE.md")),
    ];
    walk(&root().join("book/src"), &root(), &mut out);
    out
}

const NUMBERS: [&str; 21] = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
];

/// Every count the docs give of `noun` (`"lessons"`: "Seventeen lessons",
/// "17 lessons", across a line break too), as (file, line, count).
fn counts_of(noun: &str) -> Vec<(String, usize, usize)> {
    let nouns: Vec<&str> = noun.split(' ').collect();
    let mut out = Vec::new();
    for (file, text) in docs() {
        // Words as written with their line, leading punctuation off
        // ("**Seventeen"); a count is a word with nothing after it ("3.0 %
        // (targets" and "2 h 30)**: lessons" count nothing).
        let words: Vec<(usize, String, bool)> = text
            .lines()
            .enumerate()
            .flat_map(|(i, line)| line.split_whitespace().map(move |w| (i + 1, w)))
            .map(|(line, w)| {
                let w = w.trim_start_matches(|c: char| !c.is_alphanumeric());
                let bare = w.trim_end_matches(|c: char| !c.is_alphanumeric());
                (line, bare.to_lowercase(), bare.len() == w.len())
            })
            .collect();
        for k in 1..words.len().saturating_sub(nouns.len() - 1) {
            let said = words[k..k + nouns.len()]
                .iter()
                .zip(&nouns)
                .all(|((_, w, _), n)| w == n);
            let (line, count, bare) = &words[k - 1];
            if !said || !bare {
                continue;
            }
            let n = NUMBERS
                .iter()
                .position(|x| x == count)
                .or_else(|| count.parse().ok());
            if let Some(n) = n {
                out.push((file.clone(), *line, n));
            }
        }
    }
    out
}

#[test]
fn the_lessons_count_and_minutes_are_the_catalogues() {
    let n = lessons::catalogue::LESSONS.len();
    let minutes: u32 = lessons::catalogue::LESSONS.iter().map(|l| l.minutes).sum();
    for noun in ["lessons", "exercises"] {
        let said = counts_of(noun);
        assert!(!said.is_empty(), "no doc counts the {noun}");
        for (file, line, count) in said {
            assert_eq!(
                count, n,
                "{file}:{line} says {count} {noun}; the catalogue has {n}"
            );
        }
    }
    // "Seventeen lessons in order (735 minutes)", "(735 minutes): a week".
    for (file, text) in docs() {
        for (i, line) in text.lines().enumerate() {
            let lower = line.to_lowercase();
            if lower.contains("lessons in order (") || lower.contains("in all (") {
                let said = line
                    .split('(')
                    .nth(1)
                    .and_then(|r| r.split(" minutes)").next())
                    .and_then(|m| m.parse::<u32>().ok());
                assert_eq!(
                    said,
                    Some(minutes),
                    "{file}:{}: {line:?}: the catalogue's lessons take {minutes} minutes",
                    i + 1
                );
            }
        }
    }
}

/// The fuzz targets: `tests/fuzz/Cargo.toml`'s binaries.
fn fuzz_targets() -> Vec<String> {
    let manifest: toml::Table =
        toml::from_str(&read("tests/fuzz/Cargo.toml")).expect("the fuzz manifest");
    manifest["bin"]
        .as_array()
        .expect("[[bin]]")
        .iter()
        .map(|b| b["name"].as_str().expect("a name").to_owned())
        .collect()
}

#[test]
fn the_fuzz_targets_the_docs_count_are_the_ones_the_gate_runs() {
    let targets = fuzz_targets();
    let gate = read("tests/run");
    let run: Vec<&str> = gate
        .lines()
        .find_map(|l| l.trim().strip_prefix("for target in "))
        .and_then(|l| l.strip_suffix("; do"))
        .expect("the gate's loop over the fuzz targets")
        .split_whitespace()
        .collect();
    assert_eq!(
        run, targets,
        "tests/run fuzzes these; tests/fuzz/Cargo.toml has those"
    );
    let title = gate
        .lines()
        .find_map(|l| l.strip_prefix("step \"fuzz: "))
        .expect("the gate's fuzz step");
    let named = title
        .split(';')
        .next()
        .unwrap_or_default()
        .split(", ")
        .count();
    assert_eq!(
        named,
        targets.len(),
        "the gate's fuzz step names {named}: {title}"
    );
    let said: Vec<_> = ["targets", "fuzz targets", "cargo-fuzz targets"]
        .iter()
        .flat_map(|noun| counts_of(noun))
        .collect();
    assert!(said.len() >= 2, "the docs count the fuzz targets: {said:?}");
    for (file, line, count) in said {
        assert_eq!(
            count,
            targets.len(),
            "{file}:{line} says {count} targets; there are {}",
            targets.len()
        );
    }
}

#[test]
fn the_papers_car_and_its_clearance_are_the_codes() {
    let length = vehicle::params::GEM_E2.length_m;
    let speed = vehicle::driver::PAPER_TARGET_MPS;
    let zone = vehicle::paper::ZONE_M;
    let chapter = read("book/src/lessons/13-signal-plan.md");
    let clearance = (zone + length) / speed;
    for said in [
        format!("The paper's code takes an {zone} m zone"),
        format!("is {length} m long"),
        format!("crosses at the paper's {speed} m/s"),
        format!("({zone} + {length}) / {speed} = **{clearance:.3} s**"),
        format!("floor_s: {clearance:.3}"),
    ] {
        assert!(
            chapter.contains(&said),
            "lesson 13's chapter should say {said:?}"
        );
    }
    let exercise = read("lessons/exercises/13_signal_plan.rs");
    assert!(
        exercise.contains(&format!("const CAR_M: f64 = {length};")),
        "lesson 13's tests' car is not the GEM e2"
    );
    assert!(exercise.contains(&format!("expected {clearance:.3} s")));
    let faults = read("book/src/faults.md");
    assert!(
        faults.contains(&format!("({zone} + {length}) / {speed} = {clearance:.1} s")),
        "faults.md's clearance"
    );
}

/// The sphere against the WGS-84 ellipsoid at the lot's latitude: how much
/// longer the sphere's distances are north–south and east–west, %.
fn sphere_errors_pct(lat_deg: f64) -> (f64, f64) {
    let (a, f) = (6_378_137.0, 1.0 / 298.257_223_563);
    let e2 = f * (2.0 - f);
    let s2 = lat_deg.to_radians().sin().powi(2);
    let meridian = a * (1.0 - e2) / (1.0 - e2 * s2).powf(1.5);
    let normal = a / (1.0 - e2 * s2).sqrt();
    let r = waypoints::geodesy::EARTH_RADIUS_M;
    (100.0 * (r / meridian - 1.0), 100.0 * (r / normal - 1.0))
}

#[test]
fn the_spheres_error_is_said_alike_and_as_computed() {
    let lot = waypoints::builtin::campus_lot();
    let lat = lot.lanes[0].points_deg[0].lat_deg;
    let (ns, ew) = sphere_errors_pct(lat);
    assert!(ns > 0.0 && ew < 0.0, "{ns} {ew}");
    let (ns, ew) = (format!("{ns:.2} %"), format!("{:.2} %", -ew));
    let lat = format!("{lat:.2}° N");
    for file in ["book/src/course.md", "waypoints/src/geodesy.rs"] {
        let text = read(file).replace("\n//! ", " ").replace('\n', " ");
        for said in [&ns, &ew, &lat] {
            assert!(text.contains(said.as_str()), "{file} should say {said}");
        }
    }
    let lesson = read("book/src/lessons/01-haversine.md");
    assert!(
        lesson.contains(&ns) && lesson.contains(&ew),
        "lesson 1 should say {ns} and {ew}"
    );
    // Between two waypoints (3 m apart) the error is under a centimetre.
    let (n, e) = sphere_errors_pct(42.47);
    assert!(3.0 * n.abs().max(e.abs()) / 100.0 < 0.01);
}

#[test]
fn the_recorders_rules_are_said_as_it_applies_them() {
    let c = waypoints::record::RecorderConfig::default();
    let chapter = read("book/src/lessons/04-recording.md").replace('\n', " ");
    let window = waypoints::record::STANDING_WINDOW_S;
    assert!(
        (window - 1.0).abs() < 1e-12,
        "the chapter says the last second"
    );
    for said in [
        format!("more than {} m/s", c.max_speed_mps),
        format!("below {} m/s across it", c.standing_mps),
        format!(
            "after {} jumps in a row",
            NUMBERS[c.jumps_to_reanchor as usize]
        ),
    ] {
        assert!(
            chapter.contains(&said),
            "lesson 4's chapter should say {said:?}"
        );
    }
    assert_eq!(c.spacing_m, 3.0, "the docs say ~3 m");
}

/// From `station experiment`'s Table 3 (the fair end of run): each light's
/// ∫|a|dt over the run of every car with `cars` per lane, per driver.
fn run_accel(table: &str, cars: &str) -> Vec<(String, f64, f64)> {
    let mut out: Vec<(String, f64, f64)> = Vec::new();
    for row in table.lines() {
        let f: Vec<&str> = row.split_whitespace().collect();
        if f.len() != 13 || f[1] != cars || !f[0].contains('/') {
            continue;
        }
        let run: f64 = f[6].parse().expect("a number");
        let i = out
            .iter()
            .position(|(l, _, _)| l == f[0])
            .unwrap_or_else(|| {
                out.push((f[0].to_owned(), 0.0, 0.0));
                out.len() - 1
            });
        match f[2] {
            "human" => out[i].1 += run,
            "glide" => out[i].2 += run,
            _ => {}
        }
    }
    out
}

#[test]
fn the_experiments_headline_figures_are_the_experiments() {
    let (ok, out, err) = station(&[
        "experiment",
        "--cars-per-lane",
        "1,4",
        "--drivers",
        "human,glide",
        "--no-plots",
    ]);
    assert!(ok, "{err}");
    let platoons = run_accel(&out, "4");
    let lights: Vec<&str> = platoons.iter().map(|(l, _, _)| l.as_str()).collect();
    assert_eq!(lights, ["40/10", "25/25", "10/40"]);
    let pct: Vec<f64> = platoons
        .iter()
        .map(|(_, h, g)| 100.0 * (1.0 - g / h))
        .collect();
    let readme = read("README.md").replace('\n', " ");
    let said = format!(
        "{:.1}, {:.1} and {:.1} % below the humans'",
        pct[0], pct[1], pct[2]
    );
    assert!(readme.contains(&said), "the README should say {said:?}");
    let mean = (pct.iter().sum::<f64>() / 3.0).round();
    for file in [
        "book/src/experiment.md",
        "book/src/lessons/15-car-following.md",
    ] {
        let text = read(file).replace('\n', " ");
        let said = format!("about {mean:.0} % less ∫|a|dt");
        assert!(text.contains(&said), "{file} should say {said:?}");
    }
    // Glide never stops, with either platoon size.
    for row in out.lines().filter(|r| r.contains(" glide ")) {
        let f: Vec<&str> = row.split_whitespace().collect();
        if f.len() == 13 && f[0].contains('/') {
            assert_eq!(f[10], "0", "glide stopped: {row}");
        }
    }
}
