//! The rsu node's link to a physical light board: the I/O shell around
//! [`rosserial::Host`](crate::rosserial::Host). Over TCP it listens as
//! `rosserial_python`'s tcp mode does (the board connects to port 11411; a
//! board that reconnects replaces its old connection); over USB serial it
//! opens the port and reopens it after a replug. The node sets the lights
//! at every phase change and the bytes go out at once, from its thread.

use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};

use crate::rosserial::{Event, Host, Status, DEFAULT_BAUD};

/// How a board is reached.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Transport {
    /// Listen here; the board connects (its firmware names this host and port).
    Tcp(SocketAddr),
    /// A USB serial device (or a pty), at this speed.
    Serial { path: String, baud: u32 },
}

impl std::fmt::Display for Transport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Tcp(a) => write!(f, "tcp {a}"),
            Self::Serial { path, baud } => write!(f, "serial {path}:{baud}"),
        }
    }
}

impl Transport {
    /// `DEV[:BAUD]`, as `--rosserial-serial` takes it.
    pub fn serial(spec: &str) -> Result<Self> {
        let (path, baud) = serial_spec(spec, DEFAULT_BAUD, "--rosserial-serial")?;
        Ok(Self::Serial { path, baud })
    }
}

/// A serial device as `DEV[:BAUD]` (`default_baud` when no speed is
/// given): its path and speed. Errors name `flag`.
pub fn serial_spec(spec: &str, default_baud: u32, flag: &str) -> Result<(String, u32)> {
    let (path, baud) = match spec.rsplit_once(':') {
        Some((p, b)) if !p.is_empty() => {
            let baud = b.parse::<u32>().ok().filter(|b| *b > 0).ok_or_else(|| {
                anyhow!("{flag} {spec:?}: the baud rate {b:?} is not a positive whole number")
            })?;
            (p, baud)
        }
        _ => (spec, default_baud),
    };
    if path.is_empty() {
        return Err(anyhow!(
            "{flag} {spec:?}: no device path (e.g. /dev/ttyUSB0:{default_baud})"
        ));
    }
    Ok((path.to_owned(), baud))
}

/// What one read of a link gave: bytes, nothing yet (a timeout), or the
/// end of the link. Shared by every reader of a serial port or socket.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Got {
    Bytes(usize),
    Idle,
    Closed,
}

impl Got {
    /// Classify a read's result: a timeout or an interrupted call is `Idle`,
    /// end of file and every other error `Closed`.
    #[must_use]
    pub fn of(r: std::io::Result<usize>) -> Self {
        match r {
            Ok(0) => Self::Closed,
            Ok(n) => Self::Bytes(n),
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                ) =>
            {
                Self::Idle
            }
            Err(_) => Self::Closed,
        }
    }
}

/// How long a read waits before time is let pass (ticks of the host).
const READ_TIMEOUT: Duration = Duration::from_millis(20);
/// Wait this long before reopening a serial port that failed.
const REOPEN_EVERY: Duration = Duration::from_secs(1);

type Writer = Box<dyn Write + Send>;

struct Shared {
    host: Host,
    writer: Option<Writer>,
    /// Bumped by every new connection: an old reader stops.
    generation: u64,
}

/// A running link; dropping it leaves its threads running for the
/// process's life (the node's).
pub struct LightLink {
    shared: Arc<Mutex<Shared>>,
    clock: Instant,
    transport: Transport,
}

impl std::fmt::Debug for LightLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LightLink({})", self.transport)
    }
}

/// The time a board's time request is answered with.
pub type RosNow = Arc<dyn Fn() -> Duration + Send + Sync>;

fn lock(s: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    // A panic in another thread cannot leave the host half-updated in a way
    // that matters more than a dark light: carry on with its state.
    s.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn flush(s: &mut Shared) {
    let out = s.host.take_output();
    if out.is_empty() {
        return;
    }
    if let Some(w) = s.writer.as_mut() {
        if w.write_all(&out).and_then(|()| w.flush()).is_err() {
            // The reader sees the closed link too and reports it.
            s.writer = None;
        }
    }
}

fn log_events(events: Vec<Event>, transport: &Transport) {
    for e in events {
        match e {
            Event::Serving { group } => {
                tracing::info!(%transport, "light board subscribed to /light/{group}/state: served");
            }
            Event::Publishes {
                topic,
                message_type,
            } => {
                tracing::info!(%transport, "light board publishes {topic} ({message_type})");
            }
            Event::Refused { topic, why } => {
                tracing::warn!(%transport, "light board's subscription {topic} refused: {why}");
            }
            Event::Log(l) => tracing::info!(%transport, level = l.level_name(), "board: {}", l.msg),
            Event::Rejected(r) => tracing::debug!(%transport, "rosserial bytes rejected: {r}"),
            Event::Malformed { topic, why } => {
                tracing::warn!(%transport, topic, "rosserial frame rejected: {why}");
            }
            Event::Lost => {
                tracing::warn!(%transport, "light board lost (no frame); asking for its topics again");
            }
        }
    }
}

impl LightLink {
    /// Start serving the states of `groups` to a board over `transport`.
    /// A TCP address that cannot be bound is an error now; a serial port
    /// that is not there yet is waited for.
    pub fn start(transport: &Transport, groups: &[String], ros_now: RosNow) -> Result<Self> {
        let shared = Arc::new(Mutex::new(Shared {
            host: Host::new(groups),
            writer: None,
            generation: 0,
        }));
        let link = Self {
            shared,
            clock: Instant::now(),
            transport: transport.clone(),
        };
        match &transport {
            Transport::Tcp(addr) => {
                let listener = TcpListener::bind(addr).with_context(|| {
                    format!("--rosserial-tcp {addr}: cannot listen there (in use, or not this host's address)")
                })?;
                let (shared, clock, t) = (Arc::clone(&link.shared), link.clock, transport.clone());
                std::thread::Builder::new()
                    .name("rosserial-tcp".into())
                    .spawn(move || accept_loop(&listener, &shared, clock, &t, &ros_now))?;
            }
            Transport::Serial { path, baud } => {
                let (shared, clock, t) = (Arc::clone(&link.shared), link.clock, transport.clone());
                let (path, baud) = (path.clone(), *baud);
                std::thread::Builder::new()
                    .name("rosserial-serial".into())
                    .spawn(move || serial_loop(&path, baud, &shared, clock, &t, &ros_now))?;
            }
        }
        tracing::info!(transport = %link.transport, "serving a light board over rosserial");
        Ok(link)
    }

    /// The light's states: what changed goes to the board now.
    pub fn set_lights<'a>(&self, lights: impl IntoIterator<Item = (&'a str, bool)>) {
        let mut s = lock(&self.shared);
        s.host.set_lights(lights);
        flush(&mut s);
    }

    #[must_use]
    pub fn status(&self) -> Status {
        lock(&self.shared).host.status(self.clock.elapsed())
    }

    #[must_use]
    pub fn transport(&self) -> &Transport {
        &self.transport
    }
}

/// A new connection takes the link: the host starts over on it (its topic
/// request goes out now), and an older connection's reader stops. Returns
/// the connection's generation.
fn attach(shared: &Mutex<Shared>, writer: Writer, clock: Instant) -> u64 {
    let mut s = lock(shared);
    s.generation += 1;
    s.writer = Some(writer);
    s.host.connected(clock.elapsed());
    flush(&mut s);
    s.generation
}

/// Read one connection until it closes or a newer one replaces it.
fn serve(
    mut reader: impl Read,
    generation: u64,
    shared: &Mutex<Shared>,
    clock: Instant,
    transport: &Transport,
    ros_now: &RosNow,
) {
    let mut buf = [0u8; 1024];
    loop {
        let got = match Got::of(reader.read(&mut buf)) {
            Got::Bytes(n) => Some(n),
            Got::Idle => Some(0),
            Got::Closed => None,
        };
        let mut s = lock(shared);
        if s.generation != generation {
            return;
        }
        let Some(n) = got else {
            tracing::warn!(%transport, "light board link closed");
            s.host.disconnected();
            s.writer = None;
            return;
        };
        let now = clock.elapsed();
        let mut events = s.host.receive(&buf[..n], now, ros_now());
        events.extend(s.host.tick(now));
        flush(&mut s);
        drop(s);
        log_events(events, transport);
    }
}

fn accept_loop(
    listener: &TcpListener,
    shared: &Arc<Mutex<Shared>>,
    clock: Instant,
    transport: &Transport,
    ros_now: &RosNow,
) {
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let peer = stream
            .peer_addr()
            .map_or_else(|_| "?".into(), |a| a.to_string());
        let setup = || -> std::io::Result<(TcpStream, TcpStream)> {
            stream.set_nodelay(true)?;
            stream.set_read_timeout(Some(READ_TIMEOUT))?;
            Ok((stream.try_clone()?, stream))
        };
        let Ok((writer, reader)) = setup() else {
            continue;
        };
        let generation = attach(shared, Box::new(writer), clock);
        tracing::info!(%transport, %peer, "light board connected");
        let (shared, t, ros_now) = (Arc::clone(shared), transport.clone(), Arc::clone(ros_now));
        let spawned = std::thread::Builder::new()
            .name("rosserial-board".into())
            .spawn(move || serve(reader, generation, &shared, clock, &t, &ros_now));
        if spawned.is_err() {
            tracing::warn!(%transport, "could not start a reader for {peer}");
        }
    }
}

fn serial_loop(
    path: &str,
    baud: u32,
    shared: &Mutex<Shared>,
    clock: Instant,
    transport: &Transport,
    ros_now: &RosNow,
) {
    let mut reported = false;
    loop {
        let port = serialport::new(path, baud).timeout(READ_TIMEOUT).open();
        let (reader, writer) = match port.and_then(|p| Ok((p.try_clone()?, p))) {
            Ok(rw) => rw,
            Err(e) => {
                if !reported {
                    tracing::warn!(%transport, "cannot open the light board's port yet ({e}); retrying every second");
                    reported = true;
                }
                std::thread::sleep(REOPEN_EVERY);
                continue;
            }
        };
        reported = false;
        let generation = attach(shared, Box::new(writer), clock);
        tracing::info!(%transport, "light board port open");
        serve(reader, generation, shared, clock, transport, ros_now);
        std::thread::sleep(REOPEN_EVERY);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_serial_spec_names_its_device_and_speed() {
        assert_eq!(
            Transport::serial("/dev/ttyUSB0:115200").unwrap(),
            Transport::Serial {
                path: "/dev/ttyUSB0".into(),
                baud: 115_200
            }
        );
        assert_eq!(
            Transport::serial("/dev/ttyACM0").unwrap(),
            Transport::Serial {
                path: "/dev/ttyACM0".into(),
                baud: DEFAULT_BAUD
            }
        );
        let e = Transport::serial("/dev/ttyUSB0:fast")
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"fast\"") && e.contains("baud"), "{e}");
    }
}
