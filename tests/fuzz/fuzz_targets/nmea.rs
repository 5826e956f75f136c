//! Any line into the NMEA parser and the recording gate: no panic, and a
//! fix the gate passes is a coordinate on the Earth.
#![no_main]

use libfuzzer_sys::fuzz_target;
use waypoints::nmea::{parse, Gate, GateConfig, LineRead};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut gate = Gate::new(GateConfig::default());
    for line in text.split('\n') {
        let _ = parse(line);
        if let LineRead::Fix { t_s, fix, .. } = gate.line(line) {
            assert!(t_s.is_finite() && t_s >= 0.0);
            assert!(fix.lat_deg.abs() <= 90.0 && fix.lon_deg.abs() <= 180.0);
        }
    }
});
