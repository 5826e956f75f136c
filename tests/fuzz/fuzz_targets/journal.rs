//! Any text as a recording journal (a crash, a full disk, an editor): an
//! error naming the line or a recorder, never a panic; what it recovers
//! writes back to the same journal.
#![no_main]

use libfuzzer_sys::fuzz_target;
use waypoints::record::{journal_line, parse_journal, RecorderConfig, JOURNAL_MAGIC};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    // Half the inputs start as a journal does, so the fuzzer reaches the lines.
    let text = if data.first().is_some_and(|b| b % 2 == 0) {
        format!("{JOURNAL_MAGIC}\nlane l\n{text}")
    } else {
        text.into_owned()
    };
    if let Ok((rec, _)) = parse_journal(&text, "fuzz", RecorderConfig::default()) {
        let mut again = format!("{JOURNAL_MAGIC}\nlane {}\n", rec.lane);
        for p in rec.points() {
            again.push_str(&journal_line('P', *p));
            again.push('\n');
        }
        let (back, torn) = parse_journal(&again, "again", RecorderConfig::default())
            .expect("a recovered journal writes back");
        assert_eq!(back.points(), rec.points());
        assert!(torn.is_none());
    }
});
