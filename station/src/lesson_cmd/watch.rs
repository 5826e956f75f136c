//! `station lesson watch [N]`: run the lesson again at every save.

use super::run::run;
use super::student::hint;
use super::work::{lesson, Work};
use anyhow::Result;
use lessons::catalogue::LESSONS;
use std::io::BufRead;
use std::path::Path;
use std::time::Duration;

/// How often `watch` looks at the file besides its file events (they do
/// not arrive on every file system a class uses: a network share, some
/// editors' containers; a poll always works).
pub const WATCH_POLL: Duration = Duration::from_millis(400);

/// `station lesson watch [N]`: run the lesson, and again at every save of
/// its file (file events, with a poll behind them); `h` + enter shows a
/// hint, `n` moves to the next lesson, `q` quits. Without N: the first
/// lesson not yet passed.
pub fn watch(work: &Work, n: Option<u8>, out: &mut dyn std::io::Write) -> Result<()> {
    let state = work.state()?;
    let mut n = match n {
        Some(n) => lesson(n)?.number,
        None => LESSONS
            .iter()
            .find(|l| !state.lessons.get(&l.number).is_some_and(|p| p.passed))
            .map_or(1, |l| l.number),
    };
    let (tx, inputs) = std::sync::mpsc::channel::<Input>();
    keys(tx.clone());
    let _watcher = match file_events(&work.dir, tx) {
        Ok(w) => Some(w),
        Err(e) => {
            writeln!(
                out,
                "no file events here ({e}): looking at the file every {} ms",
                WATCH_POLL.as_millis()
            )?;
            None
        }
    };
    let mtime = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let mut seen = None;
    loop {
        let l = lesson(n)?;
        let file = work.file(l);
        let now = mtime(&file);
        if now != seen {
            seen = now;
            let o = run(work, n, None)?;
            writeln!(out, "{}", o.report)?;
            writeln!(
                out,
                "watching {} (save to run again; h hint, n next, q quit)",
                file.display()
            )?;
            out.flush()?;
        }
        match inputs.recv_timeout(WATCH_POLL) {
            Ok(Input::Key(k)) if k == "q" => return Ok(()),
            Ok(Input::Key(k)) if k == "h" => writeln!(out, "{}", hint(work, n)?)?,
            Ok(Input::Key(k)) if k == "n" => {
                if usize::from(n) < LESSONS.len() {
                    n += 1;
                    seen = None;
                }
            }
            // An editor saves in steps: let it finish before reading.
            Ok(Input::Changed) => std::thread::sleep(SAVE_SETTLE),
            Ok(Input::Key(_)) | Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                std::thread::sleep(WATCH_POLL);
            }
        }
    }
}

/// The lines typed, as [`Input::Key`], read on a thread.
fn keys(tx: std::sync::mpsc::Sender<Input>) {
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines().map_while(Result::ok) {
            if tx.send(Input::Key(line.trim().to_owned())).is_err() {
                return;
            }
        }
    });
}

/// File events in `dir` as [`Input::Changed`], where the file system gives
/// them (a save is seen at once); `watch`'s poll catches a save where they
/// do not arrive. Events come while the watcher is kept.
fn file_events(
    dir: &Path,
    tx: std::sync::mpsc::Sender<Input>,
) -> notify::Result<notify::RecommendedWatcher> {
    let mut w = notify::recommended_watcher(move |e: notify::Result<notify::Event>| {
        if e.is_ok() {
            let _ = tx.send(Input::Changed);
        }
    })?;
    notify::Watcher::watch(&mut w, dir, notify::RecursiveMode::NonRecursive)?;
    Ok(w)
}

/// What `watch` waits for.
pub(super) enum Input {
    /// A line typed (h, n, q).
    Key(String),
    /// Something in the lessons folder changed.
    Changed,
}

/// How long after a file event `watch` reads the file.
pub(super) const SAVE_SETTLE: Duration = Duration::from_millis(100);
