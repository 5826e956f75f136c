//! `lesson_feedback`: a bench command. How long a student waits for
//! `station lesson run N` after a one-line edit (target: a driving
//! lesson's score in under 2 s, a unit lesson's under 1 s, on this 2-core
//! machine).
//!
//! For each lesson measured it puts the instructor's solution into a fresh
//! work folder, runs it once (the first build of the folder's binaries),
//! then makes `--edits` one-line edits (a comment line added in the
//! exercise region: the compiler sees a changed file, as after any edit) and times each run from the
//! command's start to its report, checking that it passed.
//!
//! `cargo build --release -p station -p system-tests && target/release/lesson_feedback --edits 5`

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use lessons::catalogue::{lesson_by_number, Kind};

/// The lessons measured: the three driving ones, and a unit lesson to
/// show what the build alone costs.
const MEASURED: [u8; 4] = [1, 10, 11, 12];

fn run(station: &Path, dir: &Path, n: u8) -> Result<f64, String> {
    let start = Instant::now();
    let out = Command::new(station)
        .args(["lesson", "run", &n.to_string(), "--dir"])
        .arg(dir)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .map_err(|e| format!("{}: {e}", station.display()))?;
    let took = start.elapsed().as_secs_f64();
    let said = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() || !said.contains("passed.") {
        return Err(format!(
            "lesson {n} did not pass:\n{said}\n{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(took)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let edits = (system_tests::bench_arg("--edits", 5.0) as usize).max(1);
    let station = std::env::current_exe()?.with_file_name("station");
    if !station.exists() {
        return Err(format!(
            "{} is missing (build it: cargo build --release -p station)",
            station.display()
        )
        .into());
    }
    println!(
        "{:<4} {:<8} {:>12} {:>12} {:>10}   (s, {edits} one-line edits each)",
        "n", "kind", "first build", "edit median", "edit max"
    );
    for n in MEASURED {
        let l = lesson_by_number(n).ok_or("no such lesson")?;
        let dir =
            std::env::temp_dir().join(format!("lesson-feedback-{}-{n:02}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let file = dir.join(l.file);
        std::fs::write(&file, l.solution)?;
        let first = run(&station, &dir, n)?;
        let mut times = Vec::with_capacity(edits);
        for k in 0..edits {
            // Inside the region the station judges (an edit elsewhere
            // changes nothing it builds).
            let end = lessons::verdict::END;
            let text = l.solution.replace(end, &format!("// edit {k}\n{end}"));
            std::fs::write(&file, text)?;
            times.push(run(&station, &dir, n)?);
        }
        let max = times.iter().copied().fold(0.0, f64::max);
        let kind = match l.kind {
            Kind::Unit => "unit",
            Kind::Driving => "driving",
            Kind::Node => "node",
        };
        let median = vehicle::metrics::median(&mut times).unwrap_or(f64::NAN);
        println!("{n:<4} {kind:<8} {first:>12.2} {median:>12.2} {max:>10.2}");
        let _ = std::fs::remove_dir_all(&dir);
    }
    Ok(())
}
