//! The light board's firmware logic (`firmware/light-board/light_board.h`)
//! compiled for the host with g++: its own checks, then a differential run
//! against `rsu::rosserial::Board`: the same bytes from a real
//! `rosserial::Host`, the same clock, and both boards must show the same
//! lamps and send the same bytes at every step.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use rsu::rosserial::{Board, Host};
use rsu::LightState;

fn firmware() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("firmware/light-board")
}

/// Compile one test program of the firmware; the path of the executable.
fn compile(source: &str) -> PathBuf {
    compile_with(source, &[])
}

fn compile_with(source: &str, include: &[&Path]) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(source.trim_end_matches(".cpp"));
    let status = Command::new("g++")
        .args(["-std=c++11", "-Wall", "-Wextra", "-Werror", "-O1"])
        .args(["-fsanitize=address,undefined", "-fno-sanitize-recover=all"])
        .args(include.iter().map(|d| format!("-I{}", d.display())))
        .arg("-o")
        .arg(&out)
        .arg(firmware().join("test").join(source))
        .status()
        .expect("g++ runs (it is installed on every machine of this project)");
    assert!(status.success(), "g++ could not build {source}");
    out
}

/// Run a host test program; it must pass, or its output is the failure.
fn passes(exe: &Path) {
    let out = Command::new(exe).output().expect("the test program runs");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_firmware_header_passes_its_own_checks() {
    passes(&compile("host_test.cpp"));
}

#[test]
fn the_sketch_drives_active_low_relays_and_reconnects() {
    // The template as config.h, outside the tree (config.h is never there).
    let cfg = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sketch-config");
    std::fs::create_dir_all(&cfg).expect("scratch");
    std::fs::copy(firmware().join("config.example.h"), cfg.join("config.h")).expect("template");
    let stub = firmware().join("test/stub");
    let exe = compile_with("sketch_test.cpp", &[&stub, &cfg, &firmware()]);
    passes(&exe);
}

#[test]
fn no_network_secret_is_committed() {
    let dir = firmware();
    assert!(dir.join("config.example.h").exists());
    let ignore = std::fs::read_to_string(dir.join(".gitignore")).expect(".gitignore");
    assert!(ignore.lines().any(|l| l.trim() == "config.h"));
    let example = std::fs::read_to_string(dir.join("config.example.h")).expect("template");
    // Placeholders only: no dotted-quad address, no real-looking password.
    assert!(!example
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .any(|w| w.split('.').count() == 4 && w.split('.').all(|p| !p.is_empty())));
    assert!(example.contains("NETWORK-PASSWORD"));
}

fn lamp_char(s: LightState) -> char {
    match s {
        LightState::Red => 'R',
        LightState::Yellow => 'Y',
        LightState::Green => 'G',
        LightState::Dark => 'D',
    }
}

fn hex(bytes: &[u8]) -> String {
    if bytes.is_empty() {
        return "-".into();
    }
    bytes.iter().fold(String::new(), |mut s, b| {
        use std::fmt::Write as _;
        let _ = write!(s, "{b:02x}");
        s
    })
}

fn unhex(s: &str) -> Vec<u8> {
    if s == "-" {
        return Vec::new();
    }
    (0..s.len() / 2)
        .map(|i| u8::from_str_radix(&s[2 * i..2 * i + 2], 16).expect("hex"))
        .collect()
}

#[test]
fn the_firmware_and_the_rust_board_behave_alike_byte_for_byte() {
    let groups = vec!["northbound".to_owned(), "eastbound".to_owned()];
    let mut child = Command::new(compile("trace_board.cpp"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("trace board runs");
    let mut to_cpp = child.stdin.take().expect("stdin");
    let mut from_cpp = BufReader::new(child.stdout.take().expect("stdout"));
    let mut host = Host::new(&groups);
    let mut board = Board::new(&groups, Duration::ZERO);
    host.connected(Duration::ZERO);
    let mut seen = std::collections::BTreeSet::new();
    let noise: Vec<u8> = (0..4000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    for ms in (0u32..12_000).step_by(10) {
        let now = Duration::from_millis(u64::from(ms));
        // The light: crosswalk 2 s green, 1 s red.
        let green = ms % 3000 < 2000;
        host.set_lights([("northbound", green), ("eastbound", !green)]);
        let mut bytes = host.take_output();
        let cut = (4000..5500).contains(&ms); // bytes lost both ways
        let close = ms == 8000; // the transport closes, and opens again
        if cut {
            bytes.clear();
        }
        if ms == 9500 {
            bytes.splice(0..0, noise.iter().copied());
        }
        let line = if close {
            board.disconnected(now);
            host.connected(now);
            format!("{ms} close\n")
        } else {
            board.receive(&bytes, now);
            format!("{ms} {}\n", hex(&bytes))
        };
        board.tick(now);
        to_cpp.write_all(line.as_bytes()).expect("write");
        let mut answer = String::new();
        from_cpp.read_line(&mut answer).expect("read");
        let (lamps, sent) = answer.trim().split_once(' ').expect("two fields");
        let rust_lamps: String = board.lamps(now).into_iter().map(lamp_char).collect();
        let rust_sent = board.take_output();
        assert_eq!(lamps, rust_lamps, "lamps at {ms} ms");
        seen.insert(rust_lamps);
        assert_eq!(unhex(sent), rust_sent, "bytes sent at {ms} ms");
        if !cut {
            host.receive(&rust_sent, now, now);
        }
        host.tick(now);
    }
    // The trace went through every kind of state: both phases, flashing on and off.
    let want = ["GR", "RG", "YY", "DD"].map(String::from);
    assert!(want.iter().all(|w| seen.contains(w)), "{seen:?}");
    drop(to_cpp);
    assert!(child.wait().expect("exits").success());
}
