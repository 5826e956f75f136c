//! What every node binary does the same way: logging, exit status, and
//! loading its course.

use std::process::ExitCode;

use anyhow::{anyhow, Result};

/// Run a node's body with tracing to stderr (`RUST_LOG`, default `info`;
/// colour only on a terminal); an error is logged and exits 1.
pub fn main(run: impl FnOnce() -> Result<()>) -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
    watch_supervisor();
    watch_stdin();
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!("{e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The variable a supervisor (the console, `station run`) sets on the nodes
/// it starts: its own process id.
pub const SUPERVISOR_PID: &str = "STATION_SUPERVISOR_PID";

/// How often a node looks whether its supervisor is still there, and how
/// long it then has to stop before it is ended.
const SUPERVISOR_POLL: std::time::Duration = std::time::Duration::from_millis(200);
const ORPHAN_GRACE: std::time::Duration = std::time::Duration::from_millis(1500);

/// A node started by a station stops when that station is gone, however
/// it ended (quit, a signal, kill -9, its terminal closed): no orphaned RSU
/// keeps driving the light. Its parent changes when the station dies (it
/// is handed to init or a subreaper); then the node stops as on Ctrl-C,
/// and ends outright if that has not ended it within [`ORPHAN_GRACE`].
fn watch_supervisor() {
    let Some(pid) = std::env::var(SUPERVISOR_PID)
        .ok()
        .and_then(|p| p.parse::<u32>().ok())
    else {
        return;
    };
    if std::os::unix::process::parent_id() != pid {
        // Started by something else (by hand, with the variable copied).
        return;
    }
    let spawned = std::thread::Builder::new()
        .name("supervisor-watch".into())
        .spawn(move || loop {
            std::thread::sleep(SUPERVISOR_POLL);
            if std::os::unix::process::parent_id() != pid {
                let _ = nix::sys::signal::raise(nix::sys::signal::Signal::SIGINT);
                // The station's end closed the pipes this node logs to: a
                // log line may fail, the stop must not.
                let _ = std::panic::catch_unwind(|| {
                    tracing::warn!(
                        supervisor = pid,
                        "the station that started this node is gone: stopping"
                    );
                });
                std::thread::sleep(ORPHAN_GRACE);
                std::process::exit(1);
            }
        });
    if let Err(e) = spawned {
        tracing::warn!("cannot watch the station that started this node: {e}");
    }
}

/// The variable a station sets on a node it starts over ssh: the node
/// stops when its standard input ends.
pub const WATCH_STDIN: &str = "STATION_WATCH_STDIN";

/// A node a station started on another machine (over ssh) cannot see the
/// station's pid; it sees its ssh session's input instead, which the
/// station holds open and its end closes (however it ended: the local ssh
/// then sends end of file). At that end the node stops as on Ctrl-C, and
/// ends outright if that has not ended it within [`ORPHAN_GRACE`].
fn watch_stdin() {
    if std::env::var(WATCH_STDIN).as_deref() != Ok("1") {
        return;
    }
    let spawned = std::thread::Builder::new()
        .name("stdin-watch".into())
        .spawn(|| {
            let mut buf = [0_u8; 256];
            let mut input = std::io::stdin().lock();
            while matches!(std::io::Read::read(&mut input, &mut buf), Ok(n) if n > 0) {}
            let _ = nix::sys::signal::raise(nix::sys::signal::Signal::SIGINT);
            let _ = std::panic::catch_unwind(|| {
                tracing::warn!("the station that started this node over ssh is gone: stopping");
            });
            std::thread::sleep(ORPHAN_GRACE);
            std::process::exit(1);
        });
    if let Err(e) = spawned {
        tracing::warn!("cannot watch the station that started this node: {e}");
    }
}

/// The course a `--course` argument names (a file, or `builtin:campus-lot`)
/// and its routes.
pub fn course(arg: &str) -> Result<(waypoints::Course, waypoints::Route)> {
    let (_, course) = waypoints::load_course_or_builtin(arg)?;
    let route = waypoints::Route::new(&course)
        .map_err(|p| anyhow!("{arg}: {}", waypoints::validate::describe(&p)))?;
    Ok((course, route))
}

/// Join ROS as node `name`. With `sim_time`, first set `/use_sim_time` at
/// the master, so the node follows `/clock` whichever node starts first
/// (rosrust reads the parameter once, when the node starts).
///
/// A name another live node holds is refused: ROS1's master would shut
/// that node down (a second `rsu` would silently stop the real light).
///
/// The node takes `shutdown` (`rosnode kill`) only from its master's host
/// and its own ([`crate::access`]).
pub fn init(name: &str, sim_time: bool) -> Result<()> {
    let from = crate::access::Operators::master_of(&crate::master::master_uri())?;
    init_with(name, sim_time, from)
}

/// [`init`], taking `shutdown` only from `shutdown_from`'s hosts.
pub fn init_with(
    name: &str,
    sim_time: bool,
    shutdown_from: crate::access::Operators,
) -> Result<()> {
    let uri = crate::master::master_uri();
    let master = rosrust::api::Master::new(&uri, &format!("/{name}"), "http://127.0.0.1:0/")
        .map_err(|e| anyhow!("reaching the ROS master at {uri}: {e}"))?;
    let full = full_name(name);
    if let Ok(holder) = master.lookup_node(&full) {
        if alive(&holder) {
            return Err(anyhow!(
                "another node is already running as {full} (at {holder}); starting this one would make the master shut it down: stop that one first, or name this one apart (--name)"
            ));
        }
    }
    if sim_time {
        master
            .set_param("/use_sim_time", &true)
            .map_err(|e| anyhow!("setting /use_sim_time at {uri}: {e}"))?;
    }
    crate::access::guard_shutdown(shutdown_from)?;
    rosrust::try_init_with_options(name, false)
        .map_err(|e| anyhow!("starting the ROS node {name:?}: {e}"))
}

/// `name` as the master knows it (a leading slash).
fn full_name(name: &str) -> String {
    if name.starts_with('/') {
        name.to_owned()
    } else {
        format!("/{name}")
    }
}

/// Whether a node's XML-RPC URI answers a connection (within 300 ms).
fn alive(node_uri: &str) -> bool {
    use std::net::ToSocketAddrs as _;
    let Ok(url) = url::Url::parse(node_uri) else {
        return false;
    };
    let (Some(host), Some(port)) = (url.host_str(), url.port()) else {
        return false;
    };
    (host, port)
        .to_socket_addrs()
        .ok()
        .and_then(|mut a| a.next())
        .is_some_and(|a| {
            std::net::TcpStream::connect_timeout(&a, std::time::Duration::from_millis(300)).is_ok()
        })
}

/// Why a node's loop ended. Our nodes take no signal through rosrust (a
/// signal ends the process), so a loop that stops because rosrust stopped
/// was stopped by the master: another node registered under this name.
/// That is an error, named, so the station's process table shows it.
pub fn check_not_displaced() -> Result<()> {
    if rosrust::is_ok() {
        return Ok(());
    }
    let name = rosrust::name();
    let uri = crate::master::master_uri();
    let holder = rosrust::api::Master::new(&uri, "/station_probe", "http://127.0.0.1:0/")
        .ok()
        .and_then(|m| m.lookup_node(&name).ok())
        .unwrap_or_else(|| "an unknown address".to_owned());
    if holder == rosrust::uri() {
        return Err(anyhow!(
            "shut down by an operator's XML-RPC shutdown (rosnode kill {name})"
        ));
    }
    Err(anyhow!(
        "the ROS master shut this node down: another node registered as {name} (at {holder})"
    ))
}

/// Advertise `topic`; an error names it.
pub fn publish<T: rosrust::Message>(topic: &str, queue: usize) -> Result<rosrust::Publisher<T>> {
    rosrust::publish(topic, queue).map_err(|e| anyhow!("advertising {topic}: {e}"))
}

/// Advertise `topic`, latched: a subscriber that connects later gets the
/// last message at once, so no node waits on a message sent before it
/// connected.
pub fn publish_latched<T: rosrust::Message>(
    topic: &str,
    queue: usize,
) -> Result<rosrust::Publisher<T>> {
    let mut p = publish(topic, queue)?;
    p.set_latching(true);
    Ok(p)
}

/// Subscribe `topic`; an error names it.
pub fn subscribe<T: rosrust::Message>(
    topic: &str,
    queue: usize,
    callback: impl Fn(T) + Send + 'static,
) -> Result<rosrust::Subscriber> {
    // Lengths checked before rosrust decodes (a rogue publisher's four
    // bytes must not make a node reserve gigabytes and abort).
    rosrust::subscribe(topic, queue, move |m: crate::msg_check::Checked<T>| {
        callback(m.0);
    })
    .map_err(|e| anyhow!("subscribing {topic}: {e}"))
}

/// A subscription that starts again when its topic goes quiet. rosrust
/// connects to each publisher once: a TCP connection that a Wi-Fi drop or
/// a proxy cut closes is never reopened (the master's publisher list has
/// not changed). Re-subscribing asks the master again and reconnects, so
/// a node recovers by itself when the link returns. The master may be
/// behind the same dead link, and a call to it can hang for minutes: the
/// re-subscription runs on its own thread, never on the caller's (a car's
/// control loop must not wait on it).
pub struct Watched {
    topic: String,
    subscribe: std::sync::Arc<dyn Fn() -> Result<rosrust::Subscriber> + Send + Sync>,
    sub: std::sync::Arc<std::sync::Mutex<Option<rosrust::Subscriber>>>,
    /// When the last message came; `None` before the first (a topic with
    /// no publisher yet is not quiet: the master tells when one appears).
    last: std::sync::Arc<std::sync::Mutex<Option<std::time::Instant>>>,
    busy: std::sync::Arc<std::sync::atomic::AtomicBool>,
    quiet_after: std::time::Duration,
    tried: std::time::Instant,
}

impl std::fmt::Debug for Watched {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Watched")
            .field("topic", &self.topic)
            .field("quiet_after", &self.quiet_after)
            .finish_non_exhaustive()
    }
}

impl Watched {
    /// If the topic has been quiet for `quiet_after` (and no attempt is
    /// under way or was made within it), start subscribing again in the
    /// background; whether it did. Returns at once; call it often.
    pub fn check(&mut self) -> bool {
        use std::sync::atomic::Ordering;
        let Some(last) = self.last.lock().ok().and_then(|l| *l) else {
            return false;
        };
        if last.elapsed() < self.quiet_after
            || self.tried.elapsed() < self.quiet_after
            || self.busy.swap(true, Ordering::AcqRel)
        {
            return false;
        }
        self.tried = std::time::Instant::now();
        let (sub, subscribe, busy) = (
            std::sync::Arc::clone(&self.sub),
            std::sync::Arc::clone(&self.subscribe),
            std::sync::Arc::clone(&self.busy),
        );
        let (topic, quiet) = (self.topic.clone(), self.quiet_after);
        std::thread::spawn(move || {
            if let Ok(mut s) = sub.lock() {
                // The old one first: rosrust shares one subscription per
                // topic, so a second subscriber would join the dead one.
                drop(s.take());
                match subscribe() {
                    Ok(new) => {
                        *s = Some(new);
                        tracing::info!(%topic, "quiet for {quiet:?}: subscribed again");
                    }
                    Err(e) => tracing::warn!("{e:#}"),
                }
            }
            busy.store(false, Ordering::Release);
        });
        true
    }

    /// Publishers connected now (0 while it subscribes again).
    #[must_use]
    pub fn publisher_count(&self) -> usize {
        self.sub
            .try_lock()
            .ok()
            .and_then(|s| s.as_ref().map(rosrust::Subscriber::publisher_count))
            .unwrap_or(0)
    }
}

/// [`subscribe`], subscribed again by [`Watched::check`] once it has been
/// quiet for `quiet_after` (wall time) after a first message.
pub fn subscribe_watched<T: rosrust::Message>(
    topic: &str,
    queue: usize,
    quiet_after: std::time::Duration,
    callback: impl Fn(T) + Send + Sync + 'static,
) -> Result<Watched> {
    let last = std::sync::Arc::new(std::sync::Mutex::new(None));
    let callback = std::sync::Arc::new(callback);
    let (t, l) = (topic.to_owned(), std::sync::Arc::clone(&last));
    let subscribe = std::sync::Arc::new(move || {
        let (l, cb) = (std::sync::Arc::clone(&l), std::sync::Arc::clone(&callback));
        subscribe(&t, queue, move |m: T| {
            if let Ok(mut at) = l.lock() {
                *at = Some(std::time::Instant::now());
            }
            cb(m);
        })
    });
    let sub = std::sync::Arc::new(std::sync::Mutex::new(Some(subscribe()?)));
    Ok(Watched {
        topic: topic.to_owned(),
        subscribe,
        sub,
        last,
        busy: std::sync::Arc::default(),
        quiet_after,
        tried: std::time::Instant::now(),
    })
}

/// A parameter's handle; an error names it.
pub fn param(name: &str) -> Result<rosrust::Parameter> {
    rosrust::param(name).ok_or_else(|| anyhow!("parameter {name}: not a valid name"))
}

/// Set a parameter; an error names it.
pub fn set_param<T: serde::Serialize>(name: &str, value: &T) -> Result<()> {
    param(name)?
        .set(value)
        .map_err(|e| anyhow!("setting parameter {name}: {e}"))
}

/// Advertise service `name`, served to `operators`' hosts only (ROS1
/// would serve any host; [`crate::service`]); an error names it.
pub fn service<T, F>(
    name: &str,
    operators: crate::access::Operators,
    handler: F,
) -> Result<crate::service::GuardedService>
where
    T: rosrust::ServicePair,
    T::Request: rosrust::Message,
    T::Response: rosrust::Message,
    F: Fn(T::Request) -> Result<T::Response, String> + Send + Sync + 'static,
{
    crate::service::guarded::<T, F>(name, operators, handler)
}
