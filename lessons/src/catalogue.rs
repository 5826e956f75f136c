//! Every lesson, in order. An instructor builds the schedule from the
//! minutes; `station lesson hint N` shows the hints one at a time (a nudge,
//! then the key idea).

/// How the station judges a lesson (its tests are the student's feedback).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Drawn cases, answers compared with the project's.
    Unit,
    /// The station's simulator driving the student's code in the
    /// scenarios, scored (after the cases, where it has a function).
    Driving,
    /// Its node against an RSU on an embedded master, heard by the station.
    Node,
}

/// One lesson.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lesson {
    pub number: u8,
    /// The exercise's file name (also the solution's).
    pub file: &'static str,
    pub title: &'static str,
    /// For the instructor's schedule: reading, the exercise and the run.
    pub minutes: u32,
    pub objectives: &'static [&'static str],
    /// A nudge first, then the key idea.
    pub hints: &'static [&'static str],
    pub kind: Kind,
    /// The book's chapter (under `book/src/`).
    pub chapter: &'static str,
    /// The exercise as shipped.
    pub exercise: &'static str,
    /// The instructor's solution.
    pub solution: &'static str,
}

impl Lesson {
    /// The binary a student's copy builds to (`l01`).
    #[must_use]
    pub fn bin(&self) -> String {
        format!("l{:02}", self.number)
    }
}

macro_rules! files {
    ($file:literal) => {
        (
            $file,
            include_str!(concat!("../exercises/", $file)),
            include_str!(concat!("../solutions/", $file)),
        )
    };
}

// A row of the table below: positional, as the table reads.
#[allow(clippy::too_many_arguments)]
const fn lesson(
    number: u8,
    (file, exercise, solution): (&'static str, &'static str, &'static str),
    title: &'static str,
    minutes: u32,
    kind: Kind,
    chapter: &'static str,
    objectives: &'static [&'static str],
    hints: &'static [&'static str],
) -> Lesson {
    Lesson {
        number,
        file,
        title,
        minutes,
        objectives,
        hints,
        kind,
        chapter,
        exercise,
        solution,
    }
}

/// The lessons, in the order they are taken.
pub const LESSONS: [Lesson; 17] = [
    lesson(
        1,
        files!("01_haversine.rs"),
        "Haversine distance and bearing",
        35,
        Kind::Unit,
        "lessons/01-haversine.md",
        &[
            "compute the great-circle distance between two GPS fixes",
            "compute the initial bearing, 0° north, clockwise",
            "convert degrees to radians before trigonometry",
        ],
        &[
            "Every angle that goes into sin, cos or atan2 must be in radians: f64::to_radians.",
            "hav = sin²(Δφ/2) + cos φ1 cos φ2 sin²(Δλ/2); d = 2R asin(√hav). The bearing is atan2(y, x) in degrees, then rem_euclid(360.0).",
        ],
    ),
    lesson(
        2,
        files!("02_local_plane.rs"),
        "The local east/north plane",
        30,
        Kind::Unit,
        "lessons/02-local-plane.md",
        &[
            "turn GPS fixes into metres east and north of an origin",
            "see why east-west metres shrink with latitude",
        ],
        &[
            "North is the easy one: R times the latitude difference in radians.",
            "A degree of longitude is R·cos(φ0)·π/180 metres at latitude φ0: multiply the east difference by the cosine of the origin's latitude.",
        ],
    ),
    lesson(
        3,
        files!("03_distance_to_stop.rs"),
        "Distance along the waypoints to the stop point",
        45,
        Kind::Unit,
        "lessons/03-distance-to-stop.md",
        &[
            "project the car onto its lane (the nearest segment)",
            "measure along the waypoints, not as the crow flies",
            "count only what is ahead of the car",
        ],
        &[
            "The nearest waypoint may be behind the car. The nearest segment is what tells where the car is.",
            "With (segment i, share s) from `project`: (1 − s)·|p[i]p[i+1]| + the lengths of segments i+1 .. stop−1. Past the stop (i ≥ stop): None.",
        ],
    ),
    lesson(
        4,
        files!("04_recording.rs"),
        "Recording waypoints at ~3 m spacing",
        40,
        Kind::Unit,
        "lessons/04-recording.md",
        &[
            "keep a waypoint every ~3 m of travel",
            "reject GPS jumps by the speed they imply",
            "add nothing while the car stands still",
        ],
        &[
            "Judge the speed between the last good fix and this one before anything else: distance over time.",
            "Order: a jump (> 15 m/s) is ignored, standing (< 0.2 m/s) adds nothing, then a fix closer than the spacing to the last waypoint is too close; else keep it.",
        ],
    ),
    lesson(
        5,
        files!("05_crosswalk.rs"),
        "The crosswalk light as a state machine",
        30,
        Kind::Unit,
        "lessons/05-crosswalk.md",
        &[
            "derive a fixed-time light's state from the time alone",
            "give the time left in the state, as SPaT does",
        ],
        &[
            "The light repeats every green + red seconds: reduce the time into one cycle first.",
            "t = t_s.rem_euclid(green + red); green while t < green (green − t left), else red (cycle − t left).",
        ],
    ),
    lesson(
        6,
        files!("06_four_way.rs"),
        "Four-way with all-red clearance",
        40,
        Kind::Unit,
        "lessons/06-four-way.md",
        &[
            "run approaches in turn with an all-red clearance between them",
            "state a safety rule as a property and test it with proptest",
        ],
        &[
            "Each approach's turn is green + clearance long; the cycle is that times the number of approaches.",
            "turn = green + clearance; t = t_s.rem_euclid(turn·n); who = ⌊t / turn⌋; green only for `who`, and only while t − who·turn < green.",
        ],
    ),
    lesson(
        7,
        files!("07_spat.rs"),
        "SPaT: time left and next duration from a plan",
        45,
        Kind::Unit,
        "lessons/07-spat.md",
        &[
            "read a signal plan's phases",
            "compute what SPaT says: state, time left, next state and its duration",
        ],
        &[
            "A state lasts until the approach shows something else: keep adding the following phases while it shows the same.",
            "Find phase i at t; left = rest of i + following phases with the same state; then the next state's duration is the run of phases that show it.",
        ],
    ),
    lesson(
        8,
        files!("08_ros_node.rs"),
        "A ROS1 node: the countdown and an advised speed",
        45,
        Kind::Node,
        "lessons/08-ros-node.md",
        &[
            "join a ROS graph, subscribe a topic with a callback, spin",
            "read the RSU's SPaT message",
            "read a node's private parameters and publish a topic of your own",
        ],
        &[
            "rosrust::init(name), then rosrust::publish and rosrust::subscribe(topic, queue, callback); keep both alive (move the publisher into the callback) while rosrust::spin() runs.",
            "In the callback: print countdown(&msg, \"northbound\") if there is one, and send Float64 { data: v } for advised_speed(&msg, \"northbound\", distance_m, limit_mps); on red v = (distance / time left).min(limit).",
        ],
    ),
    lesson(
        9,
        files!("09_real_drive.rs"),
        "∫|a|dt, stops and average speed of a real drive",
        40,
        Kind::Unit,
        "lessons/09-real-drive.md",
        &[
            "compute the paper's metrics from a speed log",
            "clean GPS spikes before integrating",
        ],
        &[
            "A spike jumps away and comes back faster than any car can change speed: one sample, or two held by the receiver.",
            "A run first..after (one or two samples) is a spike when |v[first] − v[first−1]| and |v[after] − v[after−1]| both exceed 5 m/s² × their Δt; ∫|a|dt = Σ|Δv|; stops: a fall below 0.1 m/s after moving above 0.5.",
        ],
    ),
    lesson(
        10,
        files!("10_paper_rule.rs"),
        "The paper's adaptive rule v = Δx/Δt",
        45,
        Kind::Driving,
        "lessons/10-paper-rule.md",
        &[
            "implement the published rule with its 1.5 s tolerance and 8.3 m zone",
            "drive it in the simulator and compare with the published rule and glide",
        ],
        &[
            "Three cases: a green you can clear, a green you cannot, a red. The rule never speeds up.",
            "Green and (Δx + ZONE_M)/v ≤ left: the target. Otherwise Δt = left (red) or left + next (green), v = Δx/(Δt + TOLERANCE_S), min(target).",
        ],
    ),
    lesson(
        11,
        files!("11_advisor.rs"),
        "Your own advisor against the paper rule",
        60,
        Kind::Driving,
        "lessons/11-advisor.md",
        &[
            "design a speed advisor with everything the car perceives",
            "score it in the simulator: no red crossing, no stop, less ∫|a|dt than the paper",
        ],
        &[
            "The paper decides once per light change; you may decide every step, and you may speed up to the limit.",
            "Aim to reach the stop point just after a green opens (or now, if this green lasts): v = Δx / (time until it opens + a margin), within the limit.",
        ],
    ),
    lesson(
        12,
        files!("12_fallback.rs"),
        "A lost or stale SPaT: a safe fallback",
        35,
        Kind::Driving,
        "lessons/12-fallback.md",
        &[
            "tell a fresh SPaT from a stale or future-dated one",
            "fail safe: no evidence of green is a red",
        ],
        &[
            "A prediction from an old message is only right if nobody changed the plan since.",
            "Trust the prediction only when 0 ≤ age ≤ timeout; otherwise None (the car plans as at red).",
        ],
    ),
    lesson(
        13,
        files!("13_signal_plan.rs"),
        "A signal plan the lot can run safely",
        35,
        Kind::Unit,
        "lessons/13-signal-plan.md",
        &[
            "derive the all-red clearance from the zone, the car and its speed",
            "refuse an unsafe plan with a reason that names the field",
        ],
        &[
            "The last car in on green must be out, its back too, before the next approach's green: what distance does it cover, at what speed?",
            "clearance = max((zone + car) / speed, MIN_CLEARANCE_S), infinite at speed ≤ 0; check NaN/∞/negative first and alone, then green ≥ MIN_GREEN_S and red ≥ its floor.",
        ],
    ),
    lesson(
        14,
        files!("14_signed_spat.rs"),
        "A signed SPaT, and when to believe it",
        40,
        Kind::Unit,
        "lessons/14-signed-spat.md",
        &[
            "check a signature, and know what it does not prove",
            "refuse replays, stale and future-dated messages; take the age from the stamp",
        ],
        &[
            "A recorded real message has a valid signature: what in it says it is old news?",
            "Future if the stamp is NaN or more than MAX_AHEAD_S ahead, Stale if older than MAX_AGE_S, Forged if `verifies` fails, Replayed if seq ≤ last_seq; only then remember seq.",
        ],
    ),
    lesson(
        15,
        files!("15_car_following.rs"),
        "Following the car ahead (IDM)",
        35,
        Kind::Unit,
        "lessons/15-car-following.md",
        &[
            "model car following with the Intelligent Driver Model",
            "show a no-collision property behind any leader",
        ],
        &[
            "The IDM is the free-road term minus how much the leader holds you back: (desired gap / gap)².",
            "s* = s₀ + max(0, v·T + v·Δv/(2√(ab))); accel = a·(1 − (v/v₀)⁴ − (s*/s)²), the last term only with a car ahead.",
        ],
    ),
    lesson(
        16,
        files!("16_capstone.rs"),
        "The capstone: your whole car",
        90,
        Kind::Driving,
        "lessons/16-capstone.md",
        &[
            "compose localisation, trust, advisor and car following into one car",
            "score it on mixed scenarios against a ladder of baselines",
        ],
        &[
            "Each part is a lesson you did: start from your own code, then tune on the scenario table.",
            "A red crossing fails whatever the score: localise with a margin, trust only fresh predictions, and let the stop-line guard do its job.",
        ],
    ),
    lesson(
        17,
        files!("17_spatem.rs"),
        "Reading a SPATEM, the standard's SPaT",
        45,
        Kind::Unit,
        "lessons/17-spatem.md",
        &[
            "find an approach's movement state in a captured SPATEM",
            "turn a time mark (tenths within the hour) into time left, across the top of the hour",
            "read the safe side: a green's earliest end, a red's latest",
            "read a secured SPATEM's IEEE 1609.2 header, and refuse what costs no signature check",
        ],
        &[
            "The message's own time is moy % 60 minutes and timeStamp ms; a mark is tenths of a second within the same hour.",
            "left = (mark·100 + 3 600 000 − made_ms) mod 3 600 000 ms; the mark is minEndTime for a green, maxEndTime (else minEndTime) for anything else. first_check: signed data, PSID 137 (138 passes over), a generation time within the window, after the last, then the signer.",
        ],
    ),
];

/// Lesson `n` (1-based).
#[must_use]
pub fn lesson_by_number(n: u8) -> Option<&'static Lesson> {
    LESSONS.iter().find(|l| l.number == n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lessons_are_in_order_with_two_hints_and_a_todo() {
        for (i, l) in LESSONS.iter().enumerate() {
            assert_eq!(usize::from(l.number), i + 1);
            assert!(l.hints.len() >= 2, "lesson {}", l.number);
            assert!(!l.objectives.is_empty() && l.minutes > 0);
            assert!(l.exercise.contains("// TODO"), "lesson {}", l.number);
            assert!(!l.solution.contains("todo!()"), "lesson {}", l.number);
            assert!(l.file.starts_with(&format!("{:02}_", l.number)));
        }
    }

    #[test]
    fn exercise_and_solution_share_their_tests() {
        for l in &LESSONS {
            let tests = |s: &'static str| s.split_once("#[cfg(test)]").map(|(_, t)| t);
            assert_eq!(
                tests(l.exercise),
                tests(l.solution),
                "lesson {}: the solution's tests must be the exercise's",
                l.number
            );
        }
    }

    fn book() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../book/src")
    }

    #[test]
    fn the_books_lesson_chapters_follow_the_catalogue() {
        let book = book();
        let index = std::fs::read_to_string(book.join("lessons/index.md")).unwrap();
        for l in &LESSONS {
            let file = l.chapter.trim_start_matches("lessons/");
            let row = index
                .lines()
                .find(|r| r.starts_with(&format!("| {} | [", l.number)))
                .unwrap_or_else(|| panic!("no row for lesson {}", l.number));
            assert!(
                row.contains(&format!("]({file}) | {} |", l.minutes)),
                "lesson {}: the book's row {row:?} does not say {} minutes and {file}",
                l.number,
                l.minutes
            );
            let chapter = std::fs::read_to_string(book.join(l.chapter)).unwrap();
            assert!(
                chapter.contains(&format!("lessons/exercises/{}:exercise", l.file)),
                "{} does not include its exercise",
                l.chapter
            );
            assert!(
                chapter.contains(&format!("**{} minutes.**", l.minutes)),
                "{}",
                l.chapter
            );
        }
    }

    #[test]
    fn the_instructors_schedule_follows_the_catalogue() {
        let book = book();
        let index = std::fs::read_to_string(book.join("lessons/index.md")).unwrap();
        let guide = std::fs::read_to_string(book.join("instructor.md")).unwrap();
        for l in &LESSONS {
            let row = guide
                .lines()
                .find(|r| r.starts_with(&format!("| {} | ", l.number)))
                .unwrap_or_else(|| panic!("the instructor's schedule has no lesson {}", l.number));
            assert!(
                row.ends_with(&format!("| {} |", l.minutes)),
                "the instructor's schedule says {row:?} for lesson {} ({} minutes)",
                l.number,
                l.minutes
            );
        }
        let total: u32 = LESSONS.iter().map(|l| l.minutes).sum();
        assert_eq!(total, 735, "the book says twelve hours (12 h 15)");
        // The tables' titles are the catalogue's (a `|` escaped in a table).
        for (file, text) in [("lessons/index.md", &index), ("instructor.md", &guide)] {
            for l in &LESSONS {
                let title = l.title.replace('|', "\\|");
                let row = text
                    .lines()
                    .find(|r| r.starts_with(&format!("| {} | ", l.number)))
                    .unwrap_or_default();
                assert!(
                    row.contains(&format!("| {title} |")) || row.contains(&format!("| [{title}](")),
                    "{file}: the row {row:?} does not name lesson {} {:?}",
                    l.number,
                    l.title
                );
            }
        }
    }

    #[test]
    fn the_books_contents_and_days_follow_the_catalogue() {
        let book = book();
        let guide = std::fs::read_to_string(book.join("instructor.md")).unwrap();
        // The book's contents list the chapters in the catalogue's order.
        let summary = std::fs::read_to_string(book.join("SUMMARY.md")).unwrap();
        let listed: Vec<&str> = summary
            .lines()
            .filter_map(|r| r.trim().strip_prefix("- ["))
            .filter_map(|r| r.split("](").nth(1)?.strip_suffix(')'))
            .filter(|c| c.starts_with("lessons/") && !c.ends_with("index.md"))
            .collect();
        let chapters: Vec<&str> = LESSONS.iter().map(|l| l.chapter).collect();
        assert_eq!(listed, chapters, "SUMMARY.md's lessons");
        // Each day of the schedule adds up: `**Day 2 (..., 3 h 15)**: lessons 5–8 and 13`.
        let mut scheduled = Vec::new();
        for day in guide.lines().filter(|r| r.starts_with("- **Day ")) {
            let (head, rest) = day.split_once(")**: lessons ").expect("a day's lessons");
            let said = head.rsplit(", ").next().unwrap_or_default();
            let (h, m) = said.split_once(" h").expect("a day's total, `3 h 15`");
            let said_min =
                h.trim().parse::<u32>().unwrap() * 60 + m.trim().parse::<u32>().unwrap_or(0);
            let list = rest.split([';', ',', '.']).next().unwrap_or_default();
            let mut numbers = Vec::new();
            for part in list.split(" and ") {
                let part = part.trim();
                match part.split_once('–') {
                    Some((a, b)) => {
                        numbers.extend(a.parse::<u8>().unwrap()..=b.parse::<u8>().unwrap());
                    }
                    None => numbers.push(part.parse::<u8>().unwrap()),
                }
            }
            let sum: u32 = numbers
                .iter()
                .map(|n| lesson_by_number(*n).expect("a lesson").minutes)
                .sum();
            assert_eq!(sum, said_min, "{day}: its lessons take {sum} min");
            scheduled.extend(numbers);
        }
        scheduled.sort_unstable();
        let all: Vec<u8> = LESSONS.iter().map(|l| l.number).collect();
        assert_eq!(scheduled, all, "every lesson on one day of the schedule");
    }
}
