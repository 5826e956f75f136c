//! A subject: a lesson's program (the student's region with the lesson's
//! shipped `main`) running as a process of its own, called by the judge
//! over its stdin and stdout ([`lessons::subject`]'s frames). Nothing it
//! prints besides answers is read: its stderr is kept (capped) only to
//! say why it ended. A subject that ends, answers late, answers what is
//! not the protocol or breaks a limit is a [`Fault`], and stays one.

use std::io::Write as _;
use std::os::unix::process::ExitStatusExt as _;
use std::path::Path;
use std::process::{ChildStdin, ChildStdout, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use lessons::subject::{decode, frame_len, write_frame, Answer, Reply, Request, Value};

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
    /// Its stdin and stdout, both non-blocking: the calls are written
    /// while the answers are read, in one thread, until the deadline.
    stdin: Option<ChildStdin>,
    stdout: ChildStdout,
    /// What it wrote that is not yet a whole answer.
    inbox: Vec<u8>,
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
        // Both ends without blocking: the judge waits on them with poll
        // and its deadline, in its own thread.
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            anyhow::bail!("starting {}: no pipes to it", exe.display());
        };
        nonblocking(&stdin).and_then(|()| nonblocking(&stdout))?;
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
            stdin: Some(stdin),
            stdout,
            inbox: Vec::new(),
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
                return Err(Fault::Garbage(format!(
                    "a call the judge cannot encode: {e}"
                )));
            }
        }
        let result = self.exchange(&frames, first, n, deadline);
        if let Err(f) = &result {
            // Killed: nothing more is asked of it.
            self.kill();
            self.fault = Some(f.clone());
            drop(self.stdin.take());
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

    /// Write `frames` while reading the `n` answers from `first` on,
    /// all within `deadline`: a subject that stops reading its calls
    /// while it answers never holds the judge past it.
    fn exchange(
        &mut self,
        frames: &[u8],
        first: u64,
        n: usize,
        deadline: Duration,
    ) -> Result<Vec<Answer>, Fault> {
        let end = Instant::now() + deadline;
        let mut written = 0;
        let mut answers = Vec::with_capacity(n);
        let mut buf = [0_u8; 16 << 10];
        loop {
            // A subject that closed its stdin is judged by its answers.
            if let Some(stdin) = self.stdin.as_mut().filter(|_| written < frames.len()) {
                match stdin.write(&frames[written..]) {
                    Ok(k) => written += k,
                    Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                    Err(_) => written = frames.len(),
                }
            }
            // What it already wrote first: more is read only when
            // needed, so a subject that answers ahead is not stored.
            while answers.len() < n {
                let Some(bytes) = take_frame(&mut self.inbox).map_err(Fault::Garbage)? else {
                    break;
                };
                let r = decode::<Reply>(&bytes).map_err(Fault::Garbage)?;
                let want = first + answers.len() as u64;
                if r.id != want {
                    return Err(Fault::Garbage(format!(
                        "the answer to call {} where call {want} was next",
                        r.id
                    )));
                }
                answers.push(r.answer);
            }
            if answers.len() == n {
                return Ok(answers);
            }
            match std::io::Read::read(&mut self.stdout, &mut buf) {
                Ok(0) if self.inbox.is_empty() => return Err(Fault::Ended(self.why_ended())),
                Ok(0) => return Err(Fault::Garbage("an answer cut short".into())),
                Ok(k) => {
                    self.inbox.extend_from_slice(&buf[..k]);
                    continue;
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(Fault::Ended(e.to_string())),
            }
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(Fault::Late(deadline.as_millis()));
            }
            self.wait(written < frames.len(), left);
        }
    }

    /// Until it has written something, or (`writing`) can take more of
    /// the calls, or `left` has passed.
    fn wait(&self, writing: bool, left: Duration) {
        use nix::poll::{poll, PollFd, PollFlags, PollTimeout};
        use std::os::fd::AsFd as _;
        let mut fds = vec![PollFd::new(self.stdout.as_fd(), PollFlags::POLLIN)];
        if let Some(stdin) = self.stdin.as_ref().filter(|_| writing) {
            fds.push(PollFd::new(stdin.as_fd(), PollFlags::POLLOUT));
        }
        // Rounded up: a poll of 0 ms would spin.
        let ms = u32::try_from(left.as_micros().div_ceil(1000)).unwrap_or(u32::MAX);
        let _ = poll(
            &mut fds,
            PollTimeout::try_from(ms).unwrap_or(PollTimeout::MAX),
        );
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

/// Set `fd` not to block.
fn nonblocking(fd: &impl std::os::fd::AsFd) -> Result<()> {
    use nix::fcntl::{fcntl, FcntlArg, OFlag};
    let flags = fcntl(fd.as_fd(), FcntlArg::F_GETFL).context("a subject's pipe")?;
    fcntl(
        fd.as_fd(),
        FcntlArg::F_SETFL(OFlag::from_bits_retain(flags) | OFlag::O_NONBLOCK),
    )
    .context("a subject's pipe")?;
    Ok(())
}

/// The first whole frame of `inbox`, taken from it; `None` until one is
/// whole; an error for one longer than [`lessons::subject::MAX_FRAME`].
fn take_frame(inbox: &mut Vec<u8>) -> Result<Option<Vec<u8>>, String> {
    let Some(len) = inbox.get(..4) else {
        return Ok(None);
    };
    let n = frame_len([len[0], len[1], len[2], len[3]])?;
    if inbox.len() < 4 + n {
        return Ok(None);
    }
    let frame = inbox[4..4 + n].to_vec();
    inbox.drain(..4 + n);
    Ok(Some(frame))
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
