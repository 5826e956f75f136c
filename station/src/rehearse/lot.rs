//! The lot's machines on one computer: a network namespace per machine
//! (the laptop, the RSU's Pi, each car's computer, and the world the cars
//! drive in), joined by a bridge as the lot's Wi-Fi joins them; each
//! machine's names in its own `/etc/hosts` (`ip netns exec` mounts
//! `/etc/netns/NS/hosts` there); an sshd on every machine the launch
//! starts nodes on, whose sessions carry that machine's clock offset
//! (libfaketime) and its `ROS_IP`. Everything is undone when the lot is
//! dropped.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};

/// One machine of the lot.
#[derive(Debug, Clone)]
pub struct Machine {
    /// Its role: `laptop`, `world`, or the launch's name for it
    /// (`rsu`, `car1`, ...).
    pub role: String,
    /// Its host name on the lot (`rsu.local`).
    pub host: String,
    pub ns: String,
    pub ip: String,
    /// Its clock less the laptop's, s (0 for the laptop and the world).
    pub clock_offset_s: f64,
    /// Whether nodes are started on it over ssh.
    pub sshd: bool,
}

/// The lot: its machines, their sshds, the user key that logs in.
#[derive(Debug)]
pub struct Lot {
    pub machines: Vec<Machine>,
    wifi: String,
    pub user_key: PathBuf,
    pub user: String,
    daemons: Vec<Child>,
}

/// What a machine is to be: role, host name, clock offset, sshd.
pub type Plan = (String, String, f64, bool);

fn ip(args: &[&str]) -> Result<()> {
    let out = Command::new("ip")
        .args(args)
        .output()
        .context("running ip (iproute2)")?;
    if !out.status.success() {
        bail!(
            "ip {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(())
}

/// libfaketime's library, where Debian installs it.
pub fn libfaketime() -> Option<PathBuf> {
    std::fs::read_dir("/usr/lib")
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path().join("faketime/libfaketime.so.1"))
        .find(|p| p.exists())
}

/// Whether this machine can hold a lot: root's network namespaces, sshd,
/// ssh-keygen, tmux and libfaketime. The first thing missing, named.
///
/// # Errors
/// What is missing, and how to get it.
pub fn preflight() -> Result<()> {
    let probe = format!("rh-probe-{}", std::process::id());
    if ip(&["netns", "add", &probe]).is_err() {
        bail!("the rehearsal makes a network namespace per machine, and `ip netns add` does not work here (run it as root: sudo station rehearse; iproute2 must be installed)");
    }
    let _ = ip(&["netns", "del", &probe]);
    for (what, path, package) in [
        ("sshd", "/usr/sbin/sshd", "openssh-server"),
        ("ssh-keygen", "/usr/bin/ssh-keygen", "openssh-client"),
        ("tmux", "/usr/bin/tmux", "tmux"),
    ] {
        if !Path::new(path).exists() {
            bail!("the rehearsal needs {what} ({path}): apt install {package}");
        }
    }
    if libfaketime().is_none() {
        bail!("the rehearsal offsets each car's clock with libfaketime: apt install faketime");
    }
    Ok(())
}

impl Lot {
    /// Make the machines of `plan` (addresses 10.`net`.0.2 up), with a
    /// scratch folder `dir` for their keys and logs.
    ///
    /// # Errors
    /// A namespace, link, key or sshd that cannot be made.
    pub fn build(dir: &Path, net: u8, plan: &[Plan]) -> Result<Self> {
        sweep_stale_faketime(Path::new("/dev/shm"));
        let tag = format!("rh{net}");
        let wifi = format!("{tag}-wifi");
        let _ = ip(&["netns", "del", &wifi]);
        ip(&["netns", "add", &wifi])?;
        ip(&["-n", &wifi, "link", "add", "br0", "type", "bridge"])?;
        ip(&["-n", &wifi, "link", "set", "br0", "up"])?;
        let mut lot = Self {
            machines: Vec::new(),
            wifi,
            user_key: dir.join("user_key"),
            user: whoami(),
            daemons: Vec::new(),
        };
        for (k, (role, host, offset, sshd)) in plan.iter().enumerate() {
            let ns = format!("{tag}-{role}");
            let ip_addr = format!("10.{net}.0.{}", k + 2);
            lot.join(&ns, &ip_addr, &format!("{tag}m{k}"), &format!("{tag}b{k}"))?;
            lot.machines.push(Machine {
                role: role.clone(),
                host: host.clone(),
                ns,
                ip: ip_addr,
                clock_offset_s: *offset,
                sshd: *sshd,
            });
        }
        lot.write_hosts()?;
        keygen(&lot.user_key)?;
        std::fs::copy(dir.join("user_key.pub"), dir.join("authorized_keys"))
            .context("the lot's authorized_keys")?;
        for m in lot.machines.clone().iter().filter(|m| m.sshd) {
            let child = start_sshd(dir, m)?;
            lot.daemons.push(child);
        }
        for m in lot.machines.iter().filter(|m| m.sshd) {
            wait_listening(m, 22, Duration::from_secs(10))?;
        }
        Ok(lot)
    }

    /// Namespace `ns` at `addr`, its end `here` of a veth pair whose
    /// other end `there` is on the Wi-Fi's bridge.
    fn join(&self, ns: &str, addr: &str, here: &str, there: &str) -> Result<()> {
        let _ = ip(&["netns", "del", ns]);
        ip(&["netns", "add", ns])?;
        ip(&["-n", ns, "link", "set", "lo", "up"])?;
        ip(&[
            "link", "add", here, "netns", ns, "type", "veth", "peer", "name", there, "netns",
            &self.wifi,
        ])?;
        ip(&["-n", &self.wifi, "link", "set", there, "master", "br0"])?;
        ip(&["-n", &self.wifi, "link", "set", there, "up"])?;
        ip(&["-n", ns, "addr", "add", &format!("{addr}/24"), "dev", here])?;
        ip(&["-n", ns, "link", "set", here, "up"])?;
        // The lot's multicast (the V2X broadcast) leaves by the Wi-Fi.
        ip(&["-n", ns, "route", "add", "224.0.0.0/4", "dev", here])?;
        Ok(())
    }

    /// Every machine's `/etc/hosts`: the lot's names.
    fn write_hosts(&self) -> Result<()> {
        use std::fmt::Write as _;
        let mut hosts = String::from("127.0.0.1 localhost\n");
        for m in &self.machines {
            let _ = writeln!(hosts, "{} {}", m.ip, m.host);
        }
        for m in &self.machines {
            let d = Path::new("/etc/netns").join(&m.ns);
            std::fs::create_dir_all(&d).with_context(|| format!("creating {}", d.display()))?;
            std::fs::write(d.join("hosts"), &hosts)
                .with_context(|| format!("writing {}/hosts", d.display()))?;
        }
        Ok(())
    }

    /// The machine of `role`.
    ///
    /// # Errors
    /// No such machine.
    pub fn machine(&self, role: &str) -> Result<&Machine> {
        self.machines
            .iter()
            .find(|m| m.role == role)
            .ok_or_else(|| anyhow!("the lot has no machine {role:?}"))
    }

    /// `program` on `machine`.
    #[must_use]
    pub fn command(machine: &Machine, program: impl AsRef<std::ffi::OsStr>) -> Command {
        sweep_stale_faketime(Path::new("/dev/shm"));
        let mut c = Command::new("ip");
        c.args(["netns", "exec", &machine.ns]).arg(program);
        c
    }

    /// The ssh options a launch reaches the lot's machines with.
    #[must_use]
    pub fn ssh_options(&self) -> Vec<String> {
        [
            "-i",
            &self.user_key.to_string_lossy(),
            "-o",
            "StrictHostKeyChecking=no",
            "-o",
            "UserKnownHostsFile=/dev/null",
            "-o",
            "LogLevel=ERROR",
        ]
        .map(str::to_owned)
        .to_vec()
    }
}

/// libfaketime names its semaphore and shared memory by the pid of the
/// process that made them (`/faketime_sem_<pid>`, `/faketime_shm_<pid>`),
/// and a process that `exec`s (every remote command does) never removes
/// them. With pids recycled (32,768 of them), a new process whose pid a
/// dead one's leftovers hold could not make its own ("`sem_open` failed
/// and recreation attempts failed"), and the car's program said that instead
/// of its version. The leftovers of processes that are gone are removed;
/// a process still running keeps its own.
pub fn sweep_stale_faketime(shm: &Path) {
    let Ok(entries) = std::fs::read_dir(shm) else {
        return;
    };
    for e in entries.filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = name
            .strip_prefix("sem.faketime_sem_")
            .or_else(|| name.strip_prefix("faketime_shm_"))
            .and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid {
            if !Path::new(&format!("/proc/{pid}")).exists() {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

impl Drop for Lot {
    fn drop(&mut self) {
        for d in &mut self.daemons {
            let _ = d.kill();
            let _ = d.wait();
        }
        for m in &self.machines {
            // Whatever still runs in it goes with it.
            if let Ok(out) = Command::new("ip").args(["netns", "pids", &m.ns]).output() {
                for pid in String::from_utf8_lossy(&out.stdout).split_whitespace() {
                    let _ = Command::new("kill").args(["-9", pid]).status();
                }
            }
            let _ = ip(&["netns", "del", &m.ns]);
            let _ = std::fs::remove_dir_all(Path::new("/etc/netns").join(&m.ns));
        }
        let _ = ip(&["netns", "del", &self.wifi]);
    }
}

fn whoami() -> String {
    Command::new("id").arg("-un").output().map_or_else(
        |_| "root".into(),
        |o| String::from_utf8_lossy(&o.stdout).trim().to_owned(),
    )
}

fn keygen(path: &Path) -> Result<()> {
    let _ = std::fs::remove_file(path);
    let _ = std::fs::remove_file(path.with_extension("pub"));
    let ok = Command::new("ssh-keygen")
        .args(["-q", "-t", "ed25519", "-N", "", "-f"])
        .arg(path)
        .stdout(Stdio::null())
        .status()
        .context("running ssh-keygen")?;
    if !ok.success() {
        bail!("ssh-keygen could not make {}", path.display());
    }
    Ok(())
}

/// An sshd on `m`'s address, whose sessions have its clock and `ROS_IP`.
fn start_sshd(dir: &Path, m: &Machine) -> Result<Child> {
    let home = dir.join(&m.role);
    std::fs::create_dir_all(home.join("ros")).context("a machine's folder")?;
    let host_key = home.join("host_key");
    keygen(&host_key)?;
    let lib = libfaketime().ok_or_else(|| anyhow!("libfaketime is not installed"))?;
    let cfg = home.join("sshd_config");
    std::fs::write(
        &cfg,
        format!(
            "ListenAddress {ip}:22\nHostKey {key}\nAuthorizedKeysFile {auth}\nPidFile {pid}\n\
             PasswordAuthentication no\nKbdInteractiveAuthentication no\nUsePAM no\nStrictModes no\n\
             PermitRootLogin prohibit-password\n\
             SetEnv ROS_IP={ip} ROS_HOME={ros} FAKETIME={offset:+.3} LD_PRELOAD={lib}\n",
            ip = m.ip,
            key = host_key.display(),
            auth = dir.join("authorized_keys").display(),
            pid = home.join("sshd.pid").display(),
            ros = home.join("ros").display(),
            offset = m.clock_offset_s,
            lib = lib.display(),
        ),
    )
    .context("writing an sshd_config")?;
    std::fs::create_dir_all("/run/sshd").context("creating /run/sshd")?;
    let log = std::fs::File::create(home.join("sshd.log")).context("sshd's log")?;
    Lot::command(m, "/usr/sbin/sshd")
        .args(["-D", "-e", "-f"])
        .arg(&cfg)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .with_context(|| format!("starting sshd on {}", m.host))
}

/// Wait until something on `m` listens on `port` (asked from inside it).
///
/// # Errors
/// Nothing listened within `within`.
pub fn wait_listening(m: &Machine, port: u16, within: Duration) -> Result<()> {
    let start = Instant::now();
    loop {
        let ok = Lot::command(m, "bash")
            .args(["-c", &format!("exec 3<>/dev/tcp/{}/{port}", m.ip)])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            return Ok(());
        }
        if start.elapsed() > within {
            bail!(
                "nothing listens on {}:{port} ({}) after {within:?}",
                m.host,
                m.ip
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_the_leftovers_of_processes_that_are_gone_are_swept() {
        let dir = std::env::temp_dir().join(format!("faketime-sweep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let me = std::process::id();
        // Above the kernel's pid_max: never a live process.
        let gone = 99_999_999_u32;
        let names = [
            format!("sem.faketime_sem_{me}"),
            format!("faketime_shm_{me}"),
            format!("sem.faketime_sem_{gone}"),
            format!("faketime_shm_{gone}"),
            "sem.other_9".to_owned(),
        ];
        for n in &names {
            std::fs::write(dir.join(n), b"").unwrap();
        }
        super::sweep_stale_faketime(&dir);
        let left: Vec<bool> = names.iter().map(|n| dir.join(n).exists()).collect();
        assert_eq!(left, [true, true, false, false, true]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
