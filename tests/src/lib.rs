//! Shared helpers of the system tests: where the paper's reference data and
//! the built binaries are.

use std::path::PathBuf;

/// Where the paper's data is: `REU2024_DIR` (a clone of the paper's
/// repository, MMachado05/REU-2024, or a folder laid out as
/// `../shared/reference/reu2024`), else `../shared/reference/reu2024`
/// beside the checkout; `None` if neither is there. The data is never
/// copied into this tree (GPL-3.0; this project is MIT).
#[must_use]
pub fn reference_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("REU2024_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference/reu2024"),
        PathBuf::from,
    );
    dir.is_dir().then_some(dir)
}

/// How to get the paper's data, for a message.
pub const HOW_TO_GET_IT: &str = "git clone https://github.com/MMachado05/REU-2024 && git -C REU-2024 checkout d38e175b850217e5a14b7a434078ce0909314912, then REU2024_DIR=$PWD/REU-2024";

/// For a test that reads the paper's data: whether it must skip (the data
/// is not here and `REFERENCE_TESTS` is not `require`), saying so on
/// stderr. With `REFERENCE_TESTS=require` (CI) missing data fails.
///
/// # Panics
/// If the data is required and missing.
#[must_use]
pub fn skip_without_reference() -> bool {
    if reference_dir().is_some() {
        return false;
    }
    assert!(
        std::env::var("REFERENCE_TESTS").as_deref() != Ok("require"),
        "REFERENCE_TESTS=require but the paper's data is not here: {HOW_TO_GET_IT}"
    );
    eprintln!("skipped: the paper's data is not here ({HOW_TO_GET_IT})");
    true
}

/// `file` of the paper's data: at `shared` in the ../shared layout, or at
/// `clone` in a clone of the paper's repository.
fn reference_file(shared: &str, clone: &str) -> PathBuf {
    let Some(dir) = reference_dir() else {
        panic!("the paper's data is not here: {HOW_TO_GET_IT}");
    };
    let at = dir.join(shared);
    if at.is_file() {
        at
    } else {
        dir.join(clone)
    }
}

/// A file of the paper's waypoints (`northbound` or `eastbound`).
#[must_use]
pub fn paper_waypoints(lane: &str) -> PathBuf {
    reference_file(
        &format!("waypoints/{lane}.yaml"),
        &format!("src/architecture/gps_pkg/waypoints/{lane}.yaml"),
    )
}

/// A drive CSV of the paper (`human_25green_25red`, ...).
#[must_use]
pub fn paper_drive(stem: &str) -> PathBuf {
    reference_file(
        &format!("drives/{stem}.csv"),
        &format!("comfort_bags/michaels_bags/csv/{stem}.csv"),
    )
}

/// A built binary of the workspace (`rsu`, `sim`, `vehicle`, `station`):
/// beside the test executable's `deps/` folder.
#[must_use]
pub fn bin(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows where it is");
    let dir = exe
        .parent()
        .and_then(std::path::Path::parent)
        .expect("target/<profile>/deps/..");
    let path = dir.join(name);
    assert!(
        path.is_file(),
        "{} is not built (cargo test --workspace builds it)",
        path.display()
    );
    path
}

/// A TCP port on loopback that was free a moment ago.
#[must_use]
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free loopback port")
}

/// Whether the real-ROS tests must run: set `ROS_TESTS=require` (CI does);
/// otherwise they run when `roscore` is installed and skip when not.
#[must_use]
pub fn ros_tests_enabled() -> bool {
    let required = std::env::var("ROS_TESTS").is_ok_and(|v| v == "require");
    let installed = std::process::Command::new("sh")
        .args(["-c", "command -v roscore && command -v rostopic"])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        installed || !required,
        "ROS_TESTS=require but roscore/rostopic are not installed"
    );
    if !installed {
        eprintln!("skipped: ROS is not installed (set ROS_TESTS=require to fail instead)");
    }
    installed
}

/// Wait until `ready` holds, looking every 50 ms, for at most `deadline`;
/// a test that waits longer fails with `what` it waited for. Tests wait on
/// something they can see, not for a fixed time that a loaded machine
/// overruns.
///
/// # Panics
/// When `ready` does not hold within `deadline`.
pub fn wait_until(deadline: std::time::Duration, what: &str, mut ready: impl FnMut() -> bool) {
    let until = std::time::Instant::now() + deadline;
    while !ready() {
        assert!(
            std::time::Instant::now() < until,
            "waited {:.1} s for {what}",
            deadline.as_secs_f64()
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// A child process killed (with its process group) when dropped, so a
/// failing test leaves nothing running.
#[derive(Debug)]
pub struct Child(pub std::process::Child);

impl Child {
    /// Start `cmd` in its own process group.
    pub fn spawn(cmd: &mut std::process::Command) -> Self {
        use std::os::unix::process::CommandExt;
        Self(cmd.process_group(0).spawn().expect("the child starts"))
    }

    /// Wait up to `timeout` for it to exit; returns its output so far.
    #[must_use]
    pub fn wait_timeout(mut self, timeout: std::time::Duration) -> Option<std::process::Output> {
        let deadline = std::time::Instant::now() + timeout;
        loop {
            match self.0.try_wait() {
                Ok(Some(_)) => {
                    // Take the child out so Drop does not kill a reaped pid.
                    let child = std::mem::replace(&mut self.0, dummy());
                    return child.wait_with_output().ok();
                }
                Ok(None) if std::time::Instant::now() < deadline => {
                    std::thread::sleep(std::time::Duration::from_millis(50));
                }
                _ => return None,
            }
        }
    }
}

impl Child {
    /// Kill it and return what it wrote.
    #[must_use]
    pub fn kill_and_output(mut self) -> std::process::Output {
        let _ = self.0.kill();
        let child = std::mem::replace(&mut self.0, dummy());
        child
            .wait_with_output()
            .unwrap_or_else(|_| std::process::Output {
                status: std::process::ExitStatus::default(),
                stdout: Vec::new(),
                stderr: Vec::new(),
            })
    }
}

fn dummy() -> std::process::Child {
    std::process::Command::new("true")
        .spawn()
        .expect("true runs")
}

impl Drop for Child {
    fn drop(&mut self) {
        // Only the child itself: our nodes start no children of their own,
        // and a group kill is one wrong number away from the caller's group.
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Whether the two-host tests (network namespaces, root) must run:
/// `NETNS_TESTS=require` (CI sets it); otherwise they run when `ip netns`
/// works here and skip when not.
#[must_use]
pub fn netns_tests_enabled() -> bool {
    let required = std::env::var("NETNS_TESTS").is_ok_and(|v| v == "require");
    let probe = format!("probe{}", std::process::id());
    let works = std::process::Command::new("ip")
        .args(["netns", "add", &probe])
        .status()
        .is_ok_and(|s| s.success());
    if works {
        let _ = std::process::Command::new("ip")
            .args(["netns", "del", &probe])
            .status();
    }
    assert!(
        works || !required,
        "NETNS_TESTS=require but `ip netns add` does not work here"
    );
    if !works {
        eprintln!("skipped: network namespaces are not available (needs root and iproute2)");
    }
    works
}

/// Two network namespaces joined by a veth pair: `a` at 10.231.N.1, `b`
/// at 10.231.N.2. Deleted (with the link) when dropped.
#[derive(Debug)]
pub struct TwoHosts {
    pub a: String,
    pub b: String,
    pub a_ip: String,
    pub b_ip: String,
    pub a_link: String,
    pub b_link: String,
}

impl TwoHosts {
    /// Create them; `n` (1..=250) keeps names and addresses apart.
    #[must_use]
    pub fn new(n: u16) -> Self {
        let (a, b) = (format!("tha{n}"), format!("thb{n}"));
        let (la, lb) = (format!("vtha{n}"), format!("vthb{n}"));
        let (a_ip, b_ip) = (format!("10.231.{n}.1"), format!("10.231.{n}.2"));
        let ip = |args: &[&str]| {
            let ok = std::process::Command::new("ip")
                .args(args)
                .status()
                .is_ok_and(|s| s.success());
            assert!(ok, "ip {}", args.join(" "));
        };
        for ns in [&a, &b] {
            let _ = std::process::Command::new("ip")
                .args(["netns", "del", ns])
                .status();
            ip(&["netns", "add", ns]);
            ip(&["-n", ns, "link", "set", "lo", "up"]);
        }
        ip(&[
            "link", "add", &la, "netns", &a, "type", "veth", "peer", "name", &lb, "netns", &b,
        ]);
        ip(&["-n", &a, "addr", "add", &format!("{a_ip}/24"), "dev", &la]);
        ip(&["-n", &b, "addr", "add", &format!("{b_ip}/24"), "dev", &lb]);
        ip(&["-n", &a, "link", "set", &la, "up"]);
        ip(&["-n", &b, "link", "set", &lb, "up"]);
        Self {
            a,
            b,
            a_ip,
            b_ip,
            a_link: la,
            b_link: lb,
        }
    }

    /// A command run inside namespace `ns`.
    #[must_use]
    pub fn command(ns: &str, program: &std::path::Path) -> std::process::Command {
        let mut c = std::process::Command::new("ip");
        c.args(["netns", "exec", ns]).arg(program);
        c
    }

    /// Cut the link (as a Wi-Fi drop would).
    pub fn cut(&self) {
        let ok = std::process::Command::new("ip")
            .args(["-n", &self.a, "link", "set", &self.a_link, "down"])
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "cutting the link");
    }
}

impl Drop for TwoHosts {
    fn drop(&mut self) {
        for ns in [&self.a, &self.b] {
            let _ = std::process::Command::new("ip")
                .args(["netns", "del", ns])
                .status();
        }
    }
}

/// A bench command's numeric option (`--name VALUE`), or its default.
#[must_use]
pub fn bench_arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
