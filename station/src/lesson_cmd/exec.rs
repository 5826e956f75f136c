//! Child processes with time limits, and reading what the test harness
//! prints.

use super::jail::Jail;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

pub(super) fn strip_ansi(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// What a test harness run said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TestRun {
    pub passed: u32,
    pub failed: u32,
    /// Each failing test's name and what it said.
    pub failures: Vec<(String, String)>,
}

/// How long a lesson's tests, or its scenarios, may run: far more than
/// any solution takes (well under a second), so only a loop that never
/// ends meets it.
pub const RUN_LIMIT: Duration = Duration::from_secs(60);

/// Run `cmd` to its end, or kill it after `limit`; `None` if it was killed.
pub(super) fn output_within(
    cmd: &mut Command,
    limit: Duration,
) -> Result<Option<std::process::Output>> {
    output_with_input(cmd, limit, None)
}

/// [`output_within`], with `input` on its stdin (then closed).
pub(super) fn output_with_input(
    cmd: &mut Command,
    limit: Duration,
    input: Option<&[u8]>,
) -> Result<Option<std::process::Output>> {
    use std::os::unix::process::CommandExt;
    // Its own process group: a kill reaches whatever it started, and so
    // nothing keeps its pipes open after it.
    let mut child = cmd
        .stdin(if input.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()?;
    if let (Some(bytes), Some(mut stdin)) = (input, child.stdin.take()) {
        use std::io::Write as _;
        // A child that does not read it is its own business.
        let _ = stdin.write_all(bytes);
    }
    let pipe = |r: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = pipe(
        child
            .stdout
            .take()
            .map(|o| Box::new(o) as Box<dyn std::io::Read + Send>),
    );
    let err = pipe(
        child
            .stderr
            .take()
            .map(|e| Box::new(e) as Box<dyn std::io::Read + Send>),
    );
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if start.elapsed() > limit {
            if let Ok(pid) = i32::try_from(child.id()) {
                if pid > 1 {
                    let _ = nix::sys::signal::killpg(
                        nix::unistd::Pid::from_raw(pid),
                        nix::sys::signal::Signal::SIGKILL,
                    );
                }
            }
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (stdout, stderr) = (
        out.join().unwrap_or_default(),
        err.join().unwrap_or_default(),
    );
    Ok(status.map(|status| std::process::Output {
        status,
        stdout,
        stderr,
    }))
}

pub(super) fn run_tests(jail: &Jail, exe: &Path) -> Result<TestRun> {
    run_tests_within(jail, exe, RUN_LIMIT)
}

/// [`run_tests`], killed after `limit`.
pub(super) fn run_tests_within(jail: &Jail, exe: &Path, limit: Duration) -> Result<TestRun> {
    let out = output_within(
        jail.command(exe)
            .args(["--test-threads", "1"])
            .env("RUST_BACKTRACE", "0"),
        limit,
    )
    .with_context(|| format!("running {}", exe.display()))?;
    let Some(out) = out else {
        return Ok(TestRun {
            passed: 0,
            failed: 1,
            failures: vec![(
                "the tests".to_owned(),
                format!(
                    "did not finish within {} s: is there a loop that never ends?",
                    limit.as_secs()
                ),
            )],
        });
    };
    let text = String::from_utf8_lossy(&out.stdout);
    let count = |word: &str| {
        text.lines()
            .filter(|l| l.starts_with("test ") && l.ends_with(word))
            .count() as u32
    };
    let mut failures = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in text.lines() {
        if let Some(name) = line
            .strip_prefix("---- ")
            .and_then(|l| l.strip_suffix(" stdout ----"))
        {
            failures.extend(current.take());
            current = Some((name.to_owned(), String::new()));
        } else if line == "failures:" || line.starts_with("test result:") {
            failures.extend(current.take());
        } else if let Some((_, said)) = &mut current {
            if line.starts_with("note: run with `RUST_BACKTRACE") || line.trim().is_empty() {
                continue;
            }
            // `thread 'tests::x' (123) panicked at 03_x.rs:65:9:` → `line 65:`
            if let Some(at) = line
                .strip_prefix("thread '")
                .and_then(|l| l.split_once(" panicked at "))
                .map(|(_, at)| at)
            {
                let place: Vec<&str> = at.trim_end_matches(':').rsplitn(3, ':').collect();
                if let [_, line_no, _] = place[..] {
                    let _ = write!(said, "line {line_no}: ");
                    continue;
                }
            }
            said.push_str(line);
            if line == "not yet implemented" {
                said.push_str(" (a TODO still stands here: this part is yours to write)");
            }
            said.push('\n');
        }
    }
    Ok(TestRun {
        passed: count(" ... ok"),
        failed: count(" ... FAILED"),
        failures,
    })
}

/// A child killed when dropped.
pub(super) struct Killed(pub(super) std::process::Child);

impl Drop for Killed {
    fn drop(&mut self) {
        // Its process group too, when it leads one (a sandbox's shell).
        if let Ok(pid) = i32::try_from(self.0.id()) {
            if pid > 1 {
                let _ = nix::sys::signal::killpg(
                    nix::unistd::Pid::from_raw(pid),
                    nix::sys::signal::Signal::SIGKILL,
                );
            }
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Lines a child prints: wait up to `first` for the first, then listen
/// for `then`.
/// The lines `child` prints, each with its arrival (s after the first):
/// for `first` until the first, then for `then`.
pub(super) fn read_lines(
    child: &mut std::process::Child,
    first: Duration,
    then: Duration,
) -> Vec<(f64, String)> {
    let Some(out) = child.stdout.take() else {
        return Vec::new();
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                return;
            }
        }
    });
    let mut lines = Vec::new();
    let start = Instant::now();
    let mut deadline = start + first;
    let mut first_at = start;
    while let Some(left) = deadline.checked_duration_since(Instant::now()) {
        match rx.recv_timeout(left) {
            Ok(line) => {
                if lines.is_empty() {
                    first_at = Instant::now();
                    deadline = first_at + then;
                }
                lines.push((first_at.elapsed().as_secs_f64(), line));
            }
            Err(_) => break,
        }
    }
    lines
}

pub(super) fn indent(s: &str, by: &str) -> String {
    s.lines()
        .map(|l| format!("{by}{l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A word no one can know before the run.
pub(super) fn nonce() -> String {
    use std::hash::{BuildHasher as _, Hasher as _};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    format!("{:016x}", h.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_that_never_ends_is_killed_at_its_limit() {
        let out = output_within(
            Command::new("/bin/sh").args(["-c", "echo started; sleep 30"]),
            Duration::from_millis(300),
        )
        .unwrap();
        assert!(out.is_none(), "killed");
        let out = output_within(
            Command::new("/bin/sh").args(["-c", "echo done; exit 3"]),
            Duration::from_secs(30),
        )
        .unwrap()
        .expect("finished");
        assert_eq!(out.status.code(), Some(3));
        assert_eq!(out.stdout, b"done\n");
    }

    #[test]
    fn a_failing_tests_output_is_read_into_names_and_messages() {
        let dir = std::env::temp_dir().join(format!("lesson-parse-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fake = dir.join("fake-tests");
        std::fs::write(
            &fake,
            "#!/bin/sh\ncat <<'X'\nrunning 2 tests\ntest tests::a ... ok\ntest tests::b ... FAILED\n\nfailures:\n\n---- tests::b stdout ----\n\nthread 'tests::b' (7) panicked at 05_crosswalk.rs:40:9:\n25/25 at 3 s: expected 22\nnote: run with `RUST_BACKTRACE=1`\n\n\nfailures:\n    tests::b\n\ntest result: FAILED. 1 passed; 1 failed\nX\nexit 101\n",
        )
        .unwrap();
        std::fs::set_permissions(&fake, std::os::unix::fs::PermissionsExt::from_mode(0o755))
            .unwrap();
        let t = run_tests(&Jail::none(), &fake).unwrap();
        assert_eq!((t.passed, t.failed), (1, 1));
        assert_eq!(
            t.failures,
            [(
                "tests::b".to_owned(),
                "line 40: 25/25 at 3 s: expected 22\n".to_owned()
            )]
        );
        // A TODO the student has not filled in yet says so.
        std::fs::write(
            &fake,
            "#!/bin/sh\ncat <<'X'\ntest tests::c ... FAILED\n\nfailures:\n\n---- tests::c stdout ----\n\nthread 'tests::c' (7) panicked at 01_haversine.rs:20:5:\nnot yet implemented\n\nfailures:\n    tests::c\n\ntest result: FAILED. 0 passed; 1 failed\nX\nexit 101\n",
        )
        .unwrap();
        let t = run_tests(&Jail::none(), &fake).unwrap();
        assert_eq!(
            t.failures,
            [(
                "tests::c".to_owned(),
                "line 20: not yet implemented (a TODO still stands here: this part is yours to write)\n"
                    .to_owned()
            )]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
