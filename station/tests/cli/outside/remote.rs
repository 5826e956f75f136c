//! Remote processes over ssh, against a real sshd on 127.0.0.1 that the
//! test starts with generated keys (no password anywhere): the child's
//! output streams back, a remote kill -9 is restarted, and a stop that
//! the child ignores at SIGINT escalates and leaves nothing behind.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use station::supervisor::{EventKind, Remote, Restart, Spec, State, Supervisor};

/// Live processes whose command line is exactly `cmdline` (NULs as spaces).
fn live(cmdline: &str) -> Vec<u32> {
    std::fs::read_dir("/proc")
        .expect("/proc")
        .filter_map(Result::ok)
        .filter_map(|e| {
            e.file_name()
                .to_string_lossy()
                .parse::<u32>()
                .ok()
                .map(|pid| (pid, e.path()))
        })
        .filter(|(_, p)| {
            let stat = std::fs::read_to_string(p.join("stat")).unwrap_or_default();
            stat.rsplit_once(')')
                .is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z'))
        })
        .filter(|(_, p)| {
            std::fs::read_to_string(p.join("cmdline"))
                .unwrap_or_default()
                .replace('\0', " ")
                .trim_end()
                == cmdline
        })
        .map(|(pid, _)| pid)
        .collect()
}

/// Wait (up to 10 s) for the child's greeting line.
async fn hello(rx: &mut tokio::sync::mpsc::UnboundedReceiver<station::supervisor::Event>) -> bool {
    loop {
        match tokio::time::timeout(Duration::from_secs(10), rx.recv()).await {
            Ok(Some(e)) if e.kind == EventKind::Line("remote-hello".into()) => return true,
            Ok(Some(_)) => {}
            _ => return false,
        }
    }
}

struct Sshd(std::process::Child);

impl Drop for Sshd {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn keygen(path: &std::path::Path) {
    let ok = Command::new("ssh-keygen")
        .args(["-q", "-t", "ed25519", "-N", "", "-f"])
        .arg(path)
        .stdout(Stdio::null())
        .status()
        .expect("ssh-keygen runs");
    assert!(ok.success());
}

/// An sshd on a free loopback port with generated host and user keys;
/// returns it, the port and the user's private key. It takes `FAKETIME`
/// and `LD_PRELOAD` from the client: a test can set a "remote machine's"
/// clock with libfaketime.
fn start_sshd(dir: &std::path::Path) -> (Sshd, u16, std::path::PathBuf) {
    let (host_key, user_key) = (dir.join("host_key"), dir.join("user_key"));
    keygen(&host_key);
    keygen(&user_key);
    std::fs::copy(dir.join("user_key.pub"), dir.join("authorized_keys")).expect("sshd setup");
    let port = system_tests::free_port();
    let cfg = dir.join("sshd_config");
    std::fs::write(
        &cfg,
        format!(
            "Port {port}\nListenAddress 127.0.0.1\nHostKey {}\nAuthorizedKeysFile {}\nPidFile {}\n\
             PasswordAuthentication no\nKbdInteractiveAuthentication no\nUsePAM no\nStrictModes no\n\
             PermitRootLogin prohibit-password\nAcceptEnv FAKETIME LD_PRELOAD\n",
            host_key.display(),
            dir.join("authorized_keys").display(),
            dir.join("sshd.pid").display()
        ),
    )
    .expect("sshd setup");
    std::fs::create_dir_all("/run/sshd").expect("sshd setup");
    let sshd = Sshd(
        Command::new("/usr/sbin/sshd")
            .arg("-D")
            .arg("-e")
            .arg("-f")
            .arg(&cfg)
            .stderr(Stdio::null())
            .spawn()
            .expect("sshd starts"),
    );
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "sshd did not listen"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    (sshd, port, user_key)
}

/// An sshd for a test in a scratch folder `name` (see [`start_sshd`]),
/// with the user it logs in as; `None` where there is no sshd (which CI
/// does not allow).
fn sshd_here(name: &str) -> Option<(std::path::PathBuf, Sshd, u16, std::path::PathBuf, String)> {
    if !std::path::Path::new("/usr/sbin/sshd").exists() {
        assert!(
            std::env::var("CI").is_err(),
            "sshd (openssh-server) is required in CI"
        );
        eprintln!("skipped: no sshd here");
        return None;
    }
    let dir = crate::scratch(name);
    let (sshd, port, user_key) = start_sshd(&dir);
    let id = Command::new("id").arg("-un").output().expect("id runs");
    let user = String::from_utf8_lossy(&id.stdout).trim().to_owned();
    Some((dir, sshd, port, user_key, user))
}

#[test]
fn a_remote_child_streams_restarts_and_stops_over_ssh() {
    let Some((_dir, _sshd, port, user_key, user)) = sshd_here("sshd") else {
        return;
    };
    let remote = Remote {
        destination: format!("{user}@127.0.0.1"),
        options: loopback_options(port, &user_key),
    };
    // A unique sleep that ignores SIGINT: the stop must escalate.
    let marker = format!("sleep {}", 3000 + port % 1000);
    let spec = Spec {
        name: "remote".into(),
        program: "/bin/sh".into(),
        args: vec![
            "-c".into(),
            format!("trap '' INT; echo remote-hello; exec {marker}"),
        ],
        env: vec![("GREETING".into(), "it's quoted".into())],
        restart: Restart {
            backoff: Duration::from_millis(100),
            ..Restart::default()
        },
        remote: Some(remote),
    };
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        let (mut sup, mut rx) =
            Supervisor::with_graces(Duration::from_millis(500), Duration::from_secs(2));
        sup.start(spec);
        assert!(
            hello(&mut rx).await,
            "the remote child's output streams back"
        );
        tokio::time::sleep(Duration::from_millis(300)).await;
        let pids = live(&marker);
        assert_eq!(pids.len(), 1, "one remote child: {pids:?}");
        let killed = Instant::now();
        Command::new("kill")
            .args(["-9", &pids[0].to_string()])
            .status()
            .unwrap();
        assert!(hello(&mut rx).await, "restarted after kill -9");
        let back = killed.elapsed();
        assert!(back < Duration::from_secs(2), "back after {back:?}");
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert_eq!(live(&marker).len(), 1);
        sup.shutdown().await;
        let mut stopped = false;
        while let Ok(e) = rx.try_recv() {
            stopped |= e.kind == EventKind::State(State::Stopped);
        }
        assert!(stopped);
    });
    std::thread::sleep(Duration::from_millis(300));
    assert!(live(&marker).is_empty(), "the remote child is gone");
}

/// Live processes whose command line holds `part`.
fn live_with(part: &str) -> Vec<String> {
    std::fs::read_dir("/proc")
        .expect("/proc")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().parse::<u32>().is_ok())
        .filter(|e| {
            let stat = std::fs::read_to_string(e.path().join("stat")).unwrap_or_default();
            stat.rsplit_once(')')
                .is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z'))
        })
        .map(|e| {
            std::fs::read_to_string(e.path().join("cmdline"))
                .unwrap_or_default()
                .replace('\0', " ")
        })
        .filter(|c| c.contains(part))
        .collect()
}

/// A station killed with kill -9 while a car's node runs on "another
/// machine" over ssh leaves nothing running: the RSU (its station is gone),
/// the local ssh, and the remote node (its ssh session's input ended).
#[test]
fn a_station_killed_leaves_no_remote_node_behind() {
    let Some((dir, _sshd, port, user_key, user)) = sshd_here("sshd-kill") else {
        return;
    };
    // A name no other test's car has.
    let car = format!("remote{port}");
    let launch = dir.join("lot.yaml");
    std::fs::write(
        &launch,
        format!(
            "name: lot\ncourse: builtin:campus-lot\nlight: {{ mode: crosswalk, green_s: 25, red_s: 25 }}\n\
             vehicles:\n  - {{ name: {car}, lane: northbound, driver: glide, host: \"{user}@127.0.0.1\" }}\n\
             ssh_options: [\"-p\", \"{port}\", \"-i\", \"{}\", \"-o\", \"StrictHostKeyChecking=no\", \"-o\", \"UserKnownHostsFile=/dev/null\", \"-o\", \"LogLevel=ERROR\"]\n",
            user_key.display()
        ),
    )
    .unwrap();
    let master = system_tests::free_port();
    let mut station = Command::new(env!("CARGO_BIN_EXE_station"))
        .args(["run"])
        .arg(&launch)
        .arg("--no-bag")
        .current_dir(&dir)
        .env("ROS_MASTER_URI", format!("http://127.0.0.1:{master}/"))
        .env("ROS_IP", "127.0.0.1")
        .env("ROS_HOME", &dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("station run");
    let node = format!("node vehicle --name {car}");
    let start = Instant::now();
    while live_with(&node).is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the remote node did not start"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    let _ = station.kill();
    let _ = station.wait();
    let killed = Instant::now();
    let ssh = format!("-p {port}");
    let rsu = "node rsu --course builtin:campus-lot";
    let left = || {
        let mut l = live_with(&node);
        l.extend(
            live_with(&ssh)
                .into_iter()
                .filter(|c| c.starts_with("ssh ")),
        );
        l.extend(
            live_with(rsu)
                .into_iter()
                .filter(|c| c.contains(&dir.display().to_string())),
        );
        l
    };
    while !left().is_empty() && killed.elapsed() < Duration::from_millis(2500) {
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(
        left(),
        Vec::<String>::new(),
        "left running {:?} after the station's kill -9",
        killed.elapsed()
    );
}

/// libfaketime's library, where it is installed.
fn libfaketime() -> Option<std::path::PathBuf> {
    let found = std::fs::read_dir("/usr/lib")
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path().join("faketime/libfaketime.so.1"))
        .find(|p| p.exists());
    if found.is_none() {
        assert!(std::env::var("CI").is_err(), "faketime is required in CI");
        eprintln!("skipped: no libfaketime here");
    }
    found
}

/// A car's machine whose clock is 3 s behind (libfaketime in its ssh
/// session): `station run` says the offset as the node starts, before the
/// car has said anything, and warns that signed SPaT will be refused.
#[test]
fn a_remote_cars_clock_is_checked_as_its_node_starts() {
    let Some(lib) = libfaketime() else { return };
    let Some((dir, _sshd, port, user_key, user)) = sshd_here("sshd-clock") else {
        return;
    };
    let car = format!("clock{port}");
    let launch = dir.join("lot.yaml");
    std::fs::write(
        &launch,
        format!(
            "name: lot\ncourse: builtin:campus-lot\nlight: {{ mode: crosswalk, green_s: 25, red_s: 25 }}\n\
             vehicles:\n  - {{ name: {car}, lane: northbound, driver: glide, host: \"{user}@127.0.0.1\" }}\n\
             ssh_options: [\"-p\", \"{port}\", \"-i\", \"{}\", \"-o\", \"StrictHostKeyChecking=no\", \"-o\", \"UserKnownHostsFile=/dev/null\", \"-o\", \"LogLevel=ERROR\", \"-o\", \"SetEnv=FAKETIME=-3s LD_PRELOAD={}\"]\n",
            user_key.display(),
            lib.display()
        ),
    )
    .unwrap();
    let master = system_tests::free_port();
    let out = Command::new(env!("CARGO_BIN_EXE_station"))
        .args(["run"])
        .arg(&launch)
        .args(["--no-bag", "--duration-s", "4"])
        .current_dir(&dir)
        .env("ROS_MASTER_URI", format!("http://127.0.0.1:{master}/"))
        .env("ROS_IP", "127.0.0.1")
        .env("ROS_HOME", &dir)
        .output()
        .expect("station run");
    let err = String::from_utf8_lossy(&out.stderr);
    let said = err
        .lines()
        .find(|l| l.starts_with(&format!("{car}: its machine's clock is ")))
        .unwrap_or_else(|| panic!("no clock line for {car}:\n{err}"));
    eprintln!("{said}");
    let offset: f64 = said
        .trim_start_matches(&format!("{car}: its machine's clock is "))
        .split_whitespace()
        .next()
        .and_then(|o| o.parse().ok())
        .unwrap_or_else(|| panic!("no offset in {said:?}"));
    assert!((-3.3..=-2.9).contains(&offset), "{said}");
    assert!(
        said.contains(&format!(
            "warning: {car}'s clock is 3.0 s behind this laptop's, and signed SPaT will be refused"
        )),
        "{said}"
    );
}

/// ssh's options for the test's sshd on 127.0.0.1.
fn loopback_options(port: u16, user_key: &std::path::Path) -> Vec<String> {
    [
        "-p",
        &port.to_string(),
        "-i",
        &user_key.to_string_lossy(),
        "-o",
        "StrictHostKeyChecking=no",
        "-o",
        "UserKnownHostsFile=/dev/null",
        "-o",
        "LogLevel=ERROR",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect()
}

/// `station run LAUNCH` in `dir` for `seconds`, on a master of its own.
fn station_run(
    launch: &std::path::Path,
    dir: &std::path::Path,
    seconds: u32,
) -> std::process::Output {
    let master = system_tests::free_port();
    Command::new(env!("CARGO_BIN_EXE_station"))
        .args(["run"])
        .arg(launch)
        .args(["--no-bag", "--duration-s", &seconds.to_string()])
        .current_dir(dir)
        .env("ROS_MASTER_URI", format!("http://127.0.0.1:{master}/"))
        .env("ROS_IP", "127.0.0.1")
        .env("ROS_HOME", dir)
        .output()
        .expect("station run")
}

/// A car's machine that runs another version of the programs, or lacks
/// the course its node would read: the start is refused, naming the host,
/// the versions and the file (one machine plays both ends here).
#[test]
fn a_remote_machine_with_another_version_or_without_the_course_is_refused() {
    let Some((dir, _sshd, port, user_key, user)) = sshd_here("sshd-ready") else {
        return;
    };
    let options = loopback_options(port, &user_key);
    // A remote bin folder whose vehicle says another version.
    let bin = dir.join("old-bin");
    std::fs::create_dir_all(&bin).unwrap();
    let vehicle = bin.join("vehicle");
    std::fs::write(&vehicle, "#!/bin/sh\necho 'vehicle 0.0.1'\n").unwrap();
    std::fs::set_permissions(
        &vehicle,
        std::os::unix::fs::PermissionsExt::from_mode(0o755),
    )
    .unwrap();
    let quoted: Vec<String> = options.iter().map(|o| format!("{o:?}")).collect();
    let launch = dir.join("ready.yaml");
    std::fs::write(
        &launch,
        format!(
            "name: ready\ncourse: builtin:campus-lot\nlight: {{ mode: crosswalk, green_s: 25, red_s: 25 }}\n\
             vehicles:\n  - {{ name: car1, lane: northbound, driver: glide, host: \"{user}@127.0.0.1\" }}\n\
             remote_bin_dir: {}\nsecurity: {{ allow_unsigned: true }}\nssh_options: [{}]\n",
            bin.display(),
            quoted.join(", ")
        ),
    )
    .unwrap();
    let out = station_run(&launch, &dir, 2);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains(&format!("{user}@127.0.0.1 (car1): not ready to start"))
            && err.contains("\"vehicle 0.0.1\", this station is"),
        "{err}"
    );
    // The right version, and a course file the car's machine lacks.
    std::fs::write(
        &vehicle,
        format!("#!/bin/sh\necho 'vehicle {}'\n", env!("CARGO_PKG_VERSION")),
    )
    .unwrap();
    let course = dir.join("lot.yaml");
    let _ = std::fs::remove_file(&course);
    let spec = station::supervisor::Spec {
        name: "car1".into(),
        program: vehicle.clone(),
        args: vec!["--course".into(), course.display().to_string()],
        env: Vec::new(),
        restart: station::supervisor::Restart::default(),
        remote: Some(station::supervisor::Remote {
            destination: format!("{user}@127.0.0.1"),
            options,
        }),
    };
    let why = format!(
        "{:#}",
        station::launch::ready::ready(std::slice::from_ref(&spec), false).unwrap_err()
    );
    assert!(
        why.contains(&format!("{} is not there", course.display()))
            && why.contains("--copy-to-remotes"),
        "{why}"
    );
    // In place: ready.
    waypoints::yaml::save_course(&waypoints::builtin::campus_lot(), &course).unwrap();
    station::launch::ready::ready(&[spec], false).expect("ready");
}
