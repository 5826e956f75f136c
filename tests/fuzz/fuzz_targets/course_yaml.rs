//! Any text as a course file (ours or the paper's two-key format): an
//! error or a course, never a panic; a course that validates gives a route.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok((_, course)) = waypoints::yaml::course_from_str(&text, "fuzz.yaml") {
        if waypoints::validate(&course).is_empty() {
            let _ = waypoints::Route::new(&course);
        }
    }
});
