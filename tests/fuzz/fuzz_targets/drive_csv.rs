//! Any text as a drive CSV: an error naming the line, or a drive whose
//! times increase; cleaning and the figures never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(raw) = vehicle::drives::parse_csv(&text, "fuzz.csv", 1) {
        assert!(raw.t_s.windows(2).all(|w| w[1] > w[0]));
        let clean = vehicle::drives::clean(&raw);
        let _ = clean.figures();
    }
});
