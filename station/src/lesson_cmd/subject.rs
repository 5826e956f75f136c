//! A subject: a lesson's program (the student's region with the lesson's
//! shipped `main`) running as a process of its own, called by the judge
//! over its stdin and stdout ([`lessons::subject`]'s frames). Nothing it
//! prints besides answers is read: its stderr is kept (capped) only to
//! say why it ended. A subject that ends, answers late, answers what is
//! not the protocol or breaks a limit is a [`Fault`], and stays one.

use std::io::{BufReader, Write as _};
use std::os::unix::process::ExitStatusExt as _;
use std::path::Path;
use std::process::{ChildStdin, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use lessons::subject::{decode, read_frame, write_frame, Answer, Reply, Request, Value};

use super::exec::Killed;
use super::jail::Jail;

/// How much of a subject's stderr is kept (the end of a panic's report).
pub const STDERR_KEPT: usize = 16 << 10;

/// Why a subject can answer no more.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Fault {
    #[error("your program ended before it answered ({0})")]
    Ended(String),
    #[error("your program did not answer within {0} ms")]
    Late(u128),
    #[error("your program answered what is not an answer ({0}): does it print to stdout, or read stdin itself?")]
    Garbage(String),
}

/// A running subject.
pub struct Subject {
    child: Killed,
    /// The calls' frames, to the thread that writes them to its stdin
    /// (one blocked on a subject that stopped reading never holds up the
    /// judge, which waits for answers with a deadline).
    calls: Option<Sender<Vec<u8>>>,
    replies: Receiver<Result<Reply, String>>,
    stderr: Arc<Mutex<Vec<u8>>>,
    next_id: u64,
    fault: Option<Fault>,
}

impl std::fmt::Debug for Subject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Subject")
            .field("fault", &self.fault)
            .finish_non_exhaustive()
    }
}

impl Subject {
    /// Start `exe` as a subject in `jail` (its limits, its sandbox if it
    /// has one).
    ///
    /// # Errors
    /// If it cannot be started.
    pub fn start(jail: &Jail, exe: &Path) -> Result<Self> {
        Self::start_with(jail, exe, &[])
    }

    /// [`Subject::start`] with `args` (the ROS lesson's `--answer`).
    ///
    /// # Errors
    /// If it cannot be started.
    pub fn start_with(jail: &Jail, exe: &Path, args: &[&str]) -> Result<Self> {
        use std::os::unix::process::CommandExt as _;
        let mut child = jail
            .subject(exe, args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .with_context(|| format!("starting {}", exe.display()))?;
        let calls = child.stdin.take().map(writer);
        let (tx, replies) = mpsc::channel();
        if let Some(out) = child.stdout.take() {
            std::thread::spawn(move || {
                let mut r = BufReader::new(out);
                loop {
                    let msg = match read_frame(&mut r) {
                        Ok(Some(bytes)) => decode::<Reply>(&bytes),
                        Ok(None) => return,
                        Err(e) => Err(e.to_string()),
                    };
                    let bad = msg.is_err();
                    if tx.send(msg).is_err() || bad {
                        return;
                    }
                }
            });
        }
        let stderr = Arc::new(Mutex::new(Vec::new()));
        if let Some(mut err) = child.stderr.take() {
            let kept = Arc::clone(&stderr);
            std::thread::spawn(move || {
                let mut buf = [0_u8; 4096];
                while let Ok(n) = std::io::Read::read(&mut err, &mut buf) {
                    if n == 0 {
                        return;
                    }
                    if let Ok(mut k) = kept.lock() {
                        k.extend_from_slice(&buf[..n]);
                        // Keep the end: a panic's report is its last lines.
                        if k.len() > STDERR_KEPT {
                            let cut = k.len() - STDERR_KEPT;
                            k.drain(..cut);
                        }
                    }
                }
            });
        }
        Ok(Self {
            child: Killed(child),
            calls,
            replies,
            stderr,
            next_id: 1,
            fault: None,
        })
    }

    /// Its fault, once it has one.
    #[must_use]
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }

    /// The end of what it wrote on stderr.
    #[must_use]
    pub fn stderr_tail(&self) -> String {
        self.stderr
            .lock()
            .map(|k| String::from_utf8_lossy(&k).into_owned())
            .unwrap_or_default()
    }

    /// One call, answered within `deadline`.
    ///
    /// # Errors
    /// The subject's [`Fault`] (this call's or an earlier one's).
    pub fn call(&mut self, name: &str, args: Value, deadline: Duration) -> Result<Answer, Fault> {
        let mut answers = self.call_many(vec![(name.to_owned(), args)], deadline)?;
        answers
            .pop()
            .ok_or_else(|| Fault::Ended("no answer".into()))
    }

    /// Many calls at once (written while the answers are read), all
    /// answered within `deadline`, in order.
    ///
    /// # Errors
    /// The subject's [`Fault`].
    pub fn call_many(
        &mut self,
        calls: Vec<(String, Value)>,
        deadline: Duration,
    ) -> Result<Vec<Answer>, Fault> {
        if let Some(f) = &self.fault {
            return Err(f.clone());
        }
        let first = self.next_id;
        self.next_id += calls.len() as u64;
        let n = calls.len();
        let mut frames = Vec::with_capacity(128 * n);
        for (k, (call, args)) in calls.into_iter().enumerate() {
            let id = first + k as u64;
            // Into a vector: only an argument serde cannot encode fails.
            if let Err(e) = write_frame(&mut frames, &Request { id, call, args }) {
                return Err(Fault::Garbage(format!("a call the judge cannot encode: {e}")));
            }
        }
        // A writer that ended (the subject closed its stdin) is reported
        // by the answers: the subject ended, or it is late.
        if let Some(calls) = &self.calls {
            let _ = calls.send(frames);
        }
        let result = self.receive(first, n, deadline);
        if let Err(f) = &result {
            // Killed: one that loops reads no more, and its writer would
            // wait on the full pipe for as long as it loops.
            self.kill();
            self.fault = Some(f.clone());
            // Nothing more to it.
            drop(self.calls.take());
        }
        result
    }

    /// Kill it and its process group (a sandbox's shell leads one).
    fn kill(&self) {
        if let Ok(pid) = i32::try_from(self.child.0.id()) {
            if pid > 1 {
                let _ = nix::sys::signal::killpg(
                    nix::unistd::Pid::from_raw(pid),
                    nix::sys::signal::Signal::SIGKILL,
                );
            }
        }
    }

    fn receive(&mut self, first: u64, n: usize, deadline: Duration) -> Result<Vec<Answer>, Fault> {
        let end = Instant::now() + deadline;
        let mut answers = Vec::with_capacity(n);
        for k in 0..n as u64 {
            let left = end.saturating_duration_since(Instant::now());
            match self.replies.recv_timeout(left) {
                Ok(Ok(r)) if r.id == first + k => answers.push(r.answer),
                Ok(Ok(r)) => {
                    return Err(Fault::Garbage(format!(
                        "the answer to call {} where call {} was next",
                        r.id,
                        first + k
                    )))
                }
                Ok(Err(e)) => return Err(Fault::Garbage(e)),
                Err(RecvTimeoutError::Timeout) => return Err(Fault::Late(deadline.as_millis())),
                Err(RecvTimeoutError::Disconnected) => return Err(Fault::Ended(self.why_ended())),
            }
        }
        Ok(answers)
    }

    /// How it ended, from its exit status and the end of its stderr.
    fn why_ended(&mut self) -> String {
        // The reader saw the end of stdout: the process is ending.
        let started = Instant::now();
        let mut status = None;
        while status.is_none() && started.elapsed() < Duration::from_millis(500) {
            match self.child.0.try_wait() {
                Ok(Some(s)) => status = Some(s),
                Ok(None) => std::thread::sleep(Duration::from_millis(5)),
                Err(_) => break,
            }
        }
        let tail = self.stderr_tail();
        let last = tail
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim();
        let how = match status.map(|s| (s.code(), s.signal())) {
            Some((Some(code), _)) => format!("exit status {code}"),
            Some((_, Some(sig))) => match nix::sys::signal::Signal::try_from(sig) {
                Ok(sig) => format!("killed by {sig}{}", limit_hint(sig)),
                Err(_) => format!("killed by signal {sig}"),
            },
            _ => "its output closed".to_owned(),
        };
        if last.is_empty() {
            how
        } else {
            format!("{how}; it said: {}", clip(last, 200))
        }
    }
}

/// The thread that writes the calls' frames to `stdin` as they come, one
/// write each, until the subject is dropped or its stdin closes.
fn writer(mut stdin: ChildStdin) -> Sender<Vec<u8>> {
    let (tx, frames) = mpsc::channel::<Vec<u8>>();
    std::thread::spawn(move || {
        while let Ok(bytes) = frames.recv() {
            if stdin.write_all(&bytes).is_err() {
                return;
            }
        }
    });
    tx
}

/// What a signal says about a limit the subject met.
fn limit_hint(sig: nix::sys::signal::Signal) -> &'static str {
    use nix::sys::signal::Signal;
    match sig {
        Signal::SIGXCPU => ": it used up its CPU seconds",
        Signal::SIGXFSZ => ": it wrote a file past its size limit",
        Signal::SIGSEGV | Signal::SIGBUS => ": a crash (or its memory limit)",
        Signal::SIGABRT => ": it aborted",
        _ => "",
    }
}

fn clip(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        format!("{}…", s.chars().take(n).collect::<String>())
    }
}
