//! Where a lesson's code is built and run. For a student's own copy, the
//! student's own account: no jail. For `station lesson grade`, other
//! people's code on the instructor's laptop: every build and every run in
//! a bubblewrap sandbox (Debian's `bwrap`) with no network, the system and
//! the toolchain read-only, the home folder hidden, and nothing writable
//! but what the step needs (the package and the build folder for a build;
//! a fresh `/tmp` for a run), under a memory limit (`prlimit`).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Result};

/// How a step of a lesson's verdict is run.
#[derive(Debug, Clone, Default)]
pub struct Jail {
    /// What a build runs under (`None`: no sandbox): prlimit, bwrap and
    /// bwrap's arguments, the package and build folders writable.
    build: Option<Vec<OsString>>,
    /// What a run (tests, scenarios, the node) runs under: the same, with
    /// nothing writable but a fresh `/tmp`.
    run: Option<Vec<OsString>>,
    /// The build folder cargo uses (`None`: the lessons' own).
    pub target: Option<PathBuf>,
}

/// What a sandboxed build may take (rustc on a lesson needs well under
/// it), and a run (a lesson's tests and scenarios take tens of MB).
pub const BUILD_MEMORY: u64 = 4 << 30;
pub const RUN_MEMORY: u64 = 2 << 30;

impl Jail {
    /// No sandbox: the student's own code on the student's own account.
    #[must_use]
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether the sandbox is there to use.
    #[must_use]
    pub fn available() -> bool {
        Command::new("bwrap")
            .args(["--ro-bind", "/", "/", "--unshare-net", "true"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    }

    /// A bubblewrap sandbox: the system, the toolchain and `readable`
    /// read-only, the home folder hidden, no network, a private `/tmp`;
    /// `build_writable` writable for builds only.
    ///
    /// # Errors
    /// If `bwrap` is missing or cannot make a sandbox here.
    pub fn sandbox(readable: &[&Path], build_writable: &[&Path]) -> Result<Self> {
        if !Self::available() {
            bail!("bubblewrap (`bwrap`) is not installed or cannot make a sandbox here (apt install bubblewrap); `--no-sandbox` grades without one, on trusted work only");
        }
        let mut ro: Vec<PathBuf> = readable.iter().map(|p| p.to_path_buf()).collect();
        let (cargo_home, rustup_home) = toolchain_homes();
        ro.extend([cargo_home.clone(), rustup_home.clone()]);
        let mut base = system_binds();
        for p in ro.iter().filter(|p| p.exists()) {
            base.extend(bind("--ro-bind", p));
        }
        let mut build = base.clone();
        let mut run = base;
        for p in build_writable {
            std::fs::create_dir_all(p)?;
            build.extend(bind("--bind", p));
            run.extend(bind("--ro-bind", p));
        }
        let env: Vec<OsString> = [
            ("HOME", OsString::from("/tmp")),
            ("CARGO_HOME", cargo_home.into_os_string()),
            ("RUSTUP_HOME", rustup_home.into_os_string()),
            ("CARGO_NET_OFFLINE", "true".into()),
        ]
        .into_iter()
        .flat_map(|(k, v)| [OsString::from("--setenv"), k.into(), v])
        .collect();
        let prefix = |memory: u64, args: Vec<OsString>| {
            let mut v: Vec<OsString> = vec![
                "prlimit".into(),
                format!("--as={memory}").into(),
                "--".into(),
                "bwrap".into(),
            ];
            v.extend(args);
            v.extend(env.iter().cloned());
            v.push("--".into());
            v
        };
        Ok(Self {
            build: Some(prefix(BUILD_MEMORY, build)),
            run: Some(prefix(RUN_MEMORY, run)),
            target: None,
        })
    }

    /// Whether this is a sandbox.
    #[must_use]
    pub fn is_sandbox(&self) -> bool {
        self.run.is_some()
    }

    /// `program` to be run (tests, scenarios, a node) in this jail.
    #[must_use]
    pub fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        wrapped(self.run.as_deref(), program)
    }

    /// `program` to build with in this jail.
    #[must_use]
    pub fn build_command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        wrapped(self.build.as_deref(), program)
    }
}

/// What a subject may use: CPU seconds, address space, the largest file
/// it may write, and processes (itself alone: it may not fork).
pub const SUBJECT_CPU_S: u64 = 120;
pub const SUBJECT_MEMORY: u64 = 1 << 30;
pub const SUBJECT_FILE: u64 = 1 << 20;

impl Jail {
    /// A subject (a lesson's program that only answers) to run: with no
    /// environment, in a scratch folder, under its limits
    /// ([`SUBJECT_CPU_S`], [`SUBJECT_MEMORY`], [`SUBJECT_FILE`], no second
    /// process), and, in a sandbox, with nothing of the machine but the
    /// system and `exe` itself, no network, and (run by root) as a user
    /// of its own.
    #[must_use]
    pub fn subject(&self, exe: &Path, args: &[&str]) -> Command {
        let exe = std::path::absolute(exe).unwrap_or_else(|_| exe.to_path_buf());
        let mut limits: Vec<OsString> = vec![
            "prlimit".into(),
            format!("--cpu={SUBJECT_CPU_S}").into(),
            format!("--as={SUBJECT_MEMORY}").into(),
            format!("--fsize={SUBJECT_FILE}").into(),
            "--nproc=1".into(),
            "--core=0".into(),
            "--".into(),
        ];
        let root = std::fs::metadata("/proc/self")
            .is_ok_and(|m| std::os::unix::fs::MetadataExt::uid(&m) == 0);
        if root {
            // Root's processes are not counted against a process limit: a
            // user of its own is (a uid no one else runs as).
            let uid = subject_uid();
            limits.extend(
                [
                    "setpriv".to_owned(),
                    format!("--reuid={uid}"),
                    format!("--regid={uid}"),
                    "--clear-groups".to_owned(),
                    "--".to_owned(),
                ]
                .map(OsString::from),
            );
        }
        let mut c = if self.is_sandbox() {
            let mut c = Command::new("bwrap");
            c.args(system_binds());
            if let Some(dir) = exe.parent() {
                c.args(bind("--ro-bind", dir));
            }
            c.args(["--clearenv", "--chdir", "/tmp", "--"]);
            c.args(&limits);
            c
        } else {
            let mut c = Command::new(&limits[0]);
            c.args(&limits[1..])
                .env_clear()
                .current_dir(std::env::temp_dir());
            c
        };
        c.arg(exe).args(args);
        c
    }
}

/// A uid for one subject: no account's, and another for each subject this
/// process starts (so one subject's process count is its own).
fn subject_uid() -> u32 {
    use std::sync::atomic::{AtomicU32, Ordering};
    static NEXT: AtomicU32 = AtomicU32::new(0);
    let k = NEXT.fetch_add(1, Ordering::Relaxed);
    200_000 + (std::process::id().wrapping_mul(4096).wrapping_add(k)) % 1_000_000
}

fn wrapped(prefix: Option<&[OsString]>, program: impl AsRef<std::ffi::OsStr>) -> Command {
    match prefix {
        Some([first, rest @ ..]) => {
            let mut c = Command::new(first);
            c.args(rest).arg(program);
            c
        }
        _ => Command::new(program),
    }
}

/// bwrap's `how SRC DEST` of `p`, as an absolute path (bwrap resolves a
/// relative one from its own working folder).
fn bind(how: &str, p: &Path) -> [OsString; 3] {
    let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    [how.into(), p.clone().into_os_string(), p.into_os_string()]
}

/// The system read-only, fresh /proc, /dev and /tmp, the namespaces of
/// its own (no network: a loopback of its own).
fn system_binds() -> Vec<OsString> {
    let mut a: Vec<OsString> = [
        "--die-with-parent",
        "--new-session",
        "--unshare-net",
        "--unshare-pid",
        "--unshare-ipc",
        "--unshare-uts",
        "--proc",
        "/proc",
        "--dev",
        "/dev",
        "--tmpfs",
        "/tmp",
        "--ro-bind",
        "/usr",
        "/usr",
        "--ro-bind",
        "/etc",
        "/etc",
    ]
    .iter()
    .map(OsString::from)
    .collect();
    // Debian's /bin, /lib... are links into /usr; elsewhere folders.
    for top in ["/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"] {
        let p = Path::new(top);
        if let Ok(target) = std::fs::read_link(p) {
            a.extend(["--symlink".into(), target.into_os_string(), top.into()]);
        } else if p.is_dir() {
            a.extend(bind("--ro-bind", p));
        }
    }
    a
}

/// Where cargo and rustup keep the toolchain (read-only in a sandbox).
fn toolchain_homes() -> (PathBuf, PathBuf) {
    let home = std::env::var_os("HOME").map_or_else(|| PathBuf::from("/root"), PathBuf::from);
    let env = |name: &str, default: &str| {
        std::env::var_os(name).map_or_else(|| home.join(default), PathBuf::from)
    };
    (env("CARGO_HOME", ".cargo"), env("RUSTUP_HOME", ".rustup"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("jail-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_sandboxed_step_writes_only_where_it_may_and_reaches_no_network() {
        if !Jail::available() {
            assert!(
                std::env::var("SANDBOX_TESTS").as_deref() != Ok("require"),
                "bwrap is required here (SANDBOX_TESTS=require)"
            );
            eprintln!("skipped: no bwrap");
            return;
        }
        let (ok_dir, outside) = (scratch("ok"), scratch("outside"));
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = listener.local_addr().unwrap().port();
        let jail = Jail::sandbox(&[outside.as_path()], &[ok_dir.as_path()]).unwrap();
        let run = |script: String| {
            jail.command("/bin/sh")
                .args(["-c", &script])
                .output()
                .unwrap()
        };
        let inside = ok_dir.join("mine");
        let build = jail
            .build_command("/bin/sh")
            .args(["-c", &format!("echo x > {}", inside.display())])
            .output()
            .unwrap();
        assert!(
            build.status.success(),
            "{}",
            String::from_utf8_lossy(&build.stderr)
        );
        assert!(inside.exists(), "a build writes its own folder");
        let out = run(format!("echo y > {}", inside.display()));
        assert!(
            !out.status.success(),
            "a run may not write the build's folder"
        );
        assert_eq!(std::fs::read_to_string(&inside).unwrap(), "x\n");
        assert!(
            run(format!("cat {}", inside.display())).status.success(),
            "but reads it"
        );
        let denied = outside.join("theirs");
        let out = run(format!("echo x > {}", denied.display()));
        assert!(!out.status.success(), "a read-only folder refuses a write");
        assert!(!denied.exists(), "nothing is written outside");
        assert!(
            run("echo x > /tmp/scratch && cat /tmp/scratch".into())
                .status
                .success(),
            "its own /tmp"
        );
        let home = std::env::var("HOME").unwrap_or_else(|_| "/root".into());
        // The home folder is hidden (only the toolchain under it is seen)
        // and a write there stays in the sandbox.
        let secret = Path::new(&home).join(format!(".jail-secret-{}", std::process::id()));
        std::fs::write(&secret, "key").unwrap();
        let out = run(format!("cat {}", secret.display()));
        std::fs::remove_file(&secret).unwrap();
        assert!(
            !out.status.success() && out.stdout.is_empty(),
            "the home folder is seen"
        );
        let _ = run(format!("touch {home}/.jail-probe"));
        assert!(!Path::new(&home).join(".jail-probe").exists());
        // No network: the loopback inside is not the host's (and the same
        // probe outside does connect).
        let probe = format!("exec 3<>/dev/tcp/127.0.0.1/{port} && echo connected || exit 4");
        let out = Command::new("bash").args(["-c", &probe]).output().unwrap();
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("connected"),
            "the probe works outside"
        );
        let out = jail.command("bash").args(["-c", &probe]).output().unwrap();
        assert!(
            !String::from_utf8_lossy(&out.stdout).contains("connected"),
            "a sandboxed step reached the host's port {port}"
        );
        drop(listener);
        std::fs::remove_dir_all(&ok_dir).unwrap();
        std::fs::remove_dir_all(&outside).unwrap();
    }
}
