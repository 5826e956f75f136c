//! A userspace TCP proxy that delays, stalls and cuts connections: the
//! fault tool for the nodes, since the kernel here has no netem. It relays
//! one port (`--listen ADDR --to ADDR`: the master's 11311, a light
//! board's 11411), or mirrors every port a process listens on (`--mirror-pid`,
//! read from `/proc/PID/net/tcp`): a ROS node's XML-RPC and TCPROS ports,
//! chosen at random when it starts, so its topics and services can be cut
//! while it advertises the proxy's address (`ROS_HOSTNAME`).
//!
//! Modes, switched at any time: `pass`; `delay MS` (every chunk held that
//! long, order kept); `stall` (nothing moves, connections stay open, as on
//! a Wi-Fi link that hangs); `cut` (every connection closed, new ones
//! refused, as on a link that drops).

use std::collections::HashSet;
use std::net::{IpAddr, SocketAddr};
use std::time::Duration;

use anyhow::{anyhow, Context, Result};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::watch;

/// What the proxy does with the traffic now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Pass,
    Delay(Duration),
    Stall,
    Cut,
}

impl std::str::FromStr for Mode {
    type Err = anyhow::Error;
    /// `pass`, `delay MS`, `stall` or `cut`.
    fn from_str(s: &str) -> Result<Self> {
        let mut w = s.split_whitespace();
        match (w.next(), w.next(), w.next()) {
            (Some("pass"), None, _) => Ok(Self::Pass),
            (Some("stall"), None, _) => Ok(Self::Stall),
            (Some("cut"), None, _) => Ok(Self::Cut),
            (Some("delay"), Some(ms), None) => ms
                .parse::<u64>()
                .ok()
                .filter(|ms| *ms <= 60_000)
                .map(|ms| Self::Delay(Duration::from_millis(ms)))
                .ok_or_else(|| anyhow!("{s:?}: expected delay MS, MS in 0..=60000")),
            _ => Err(anyhow!("{s:?}: expected pass, delay MS, stall or cut")),
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Pass => f.write_str("pass"),
            Self::Delay(d) => write!(f, "delay {}", d.as_millis()),
            Self::Stall => f.write_str("stall"),
            Self::Cut => f.write_str("cut"),
        }
    }
}

/// Copy `from` to `to` under the mode; returns when either side closes or
/// the link is cut.
async fn pipe(
    mut from: tokio::net::tcp::OwnedReadHalf,
    mut to: tokio::net::tcp::OwnedWriteHalf,
    mut mode: watch::Receiver<Mode>,
) {
    let mut buf = vec![0u8; 16 * 1024];
    loop {
        let n = tokio::select! {
            r = from.read(&mut buf) => match r {
                Ok(0) | Err(_) => return,
                Ok(n) => n,
            },
            _ = mode.wait_for(|m| *m == Mode::Cut) => return,
        };
        // Hold the chunk while stalled; drop everything on a cut.
        loop {
            let m = *mode.borrow_and_update();
            match m {
                Mode::Cut => return,
                Mode::Stall => {
                    if mode.changed().await.is_err() {
                        return;
                    }
                }
                Mode::Delay(d) => {
                    tokio::time::sleep(d).await;
                    break;
                }
                Mode::Pass => break,
            }
        }
        if to.write_all(&buf[..n]).await.is_err() {
            return;
        }
    }
}

/// One relayed connection.
async fn relay(client: TcpStream, upstream: SocketAddr, mode: watch::Receiver<Mode>) {
    let Ok(server) = TcpStream::connect(upstream).await else {
        return;
    };
    let _ = (client.set_nodelay(true), server.set_nodelay(true));
    let (cr, cw) = client.into_split();
    let (sr, sw) = server.into_split();
    tokio::join!(pipe(cr, sw, mode.clone()), pipe(sr, cw, mode));
}

/// Accept on `listen` and relay to `upstream`, forever.
pub async fn serve(
    listen: SocketAddr,
    upstream: SocketAddr,
    mode: watch::Receiver<Mode>,
) -> Result<()> {
    let listener = TcpListener::bind(listen)
        .await
        .with_context(|| format!("listening on {listen}"))?;
    serve_on(listener, upstream, mode).await;
    Ok(())
}

async fn serve_on(listener: TcpListener, upstream: SocketAddr, mode: watch::Receiver<Mode>) {
    loop {
        let Ok((client, _)) = listener.accept().await else {
            continue;
        };
        if *mode.borrow() == Mode::Cut {
            // Refused: closed at once, as a dropped link would.
            drop(client);
            continue;
        }
        tokio::spawn(relay(client, upstream, mode.clone()));
    }
}

/// The TCP ports in LISTEN state in `/proc/PID/net/tcp` (the process's
/// network namespace).
pub fn listening_ports(pid: u32) -> Result<HashSet<u16>> {
    let path = format!("/proc/{pid}/net/tcp");
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {path}"))?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let mut f = l.split_whitespace();
            let local = f.nth(1)?;
            let state = f.nth(1)?;
            (state == "0A")
                .then(|| u16::from_str_radix(local.rsplit(':').next()?, 16).ok())
                .flatten()
        })
        .collect())
}

/// Mirror every port process `pid` listens on: `listen_ip:P` relays to
/// `to_ip:P`, for ports as they appear (checked every 50 ms).
pub async fn mirror(
    pid: u32,
    listen_ip: IpAddr,
    to_ip: IpAddr,
    mode: watch::Receiver<Mode>,
) -> Result<()> {
    let mut mirrored = HashSet::new();
    loop {
        let ports = match listening_ports(pid) {
            Ok(p) => p,
            // The process is gone: nothing more to mirror.
            Err(_) if !mirrored.is_empty() => return Ok(()),
            Err(e) => return Err(e),
        };
        for port in ports.difference(&mirrored.clone()) {
            let at = SocketAddr::new(listen_ip, *port);
            match TcpListener::bind(at).await {
                Ok(l) => {
                    mirrored.insert(*port);
                    eprintln!("proxy: mirroring {at} -> {to_ip}:{port}");
                    tokio::spawn(serve_on(l, SocketAddr::new(to_ip, *port), mode.clone()));
                }
                Err(e) => eprintln!("proxy: cannot listen on {at}: {e}"),
            }
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// `station faults proxy`: relay `listen → to` (or mirror every port of
/// process `pid`, `listen_ip → to_ip`) under `mode`, switched by the mode
/// typed on stdin, each switch said on `out`. Stdin closed, it relays on
/// until killed.
pub fn interactive(
    relay: Option<(SocketAddr, SocketAddr)>,
    mirror_to: Option<(u32, (IpAddr, IpAddr))>,
    mode: Mode,
    out: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    use tokio::io::AsyncBufReadExt as _;
    let say = |out: &mut (dyn std::io::Write + Send), m: Mode| {
        let _ = writeln!(out, "mode: {m}").and_then(|()| out.flush());
    };
    let rt = tokio::runtime::Runtime::new()?;
    rt.block_on(async move {
        let (tx, rx) = watch::channel(mode);
        let serving = match (relay, mirror_to) {
            (Some((listen, to)), None) => tokio::spawn(async move { serve(listen, to, rx).await }),
            (None, Some((pid, (listen_ip, to_ip)))) => {
                tokio::spawn(async move { mirror(pid, listen_ip, to_ip, rx).await })
            }
            _ => {
                return Err(anyhow!(
                    "give --listen and --to, or --mirror-pid with --listen-ip and --to-ip"
                ))
            }
        };
        say(out, mode);
        let mut lines = tokio::io::BufReader::new(tokio::io::stdin()).lines();
        tokio::select! {
            done = serving => done??,
            () = async {
                while let Ok(Some(line)) = lines.next_line().await {
                    match line.trim().parse::<Mode>() {
                        Ok(m) => {
                            let _ = tx.send(m);
                            say(out, m);
                        }
                        Err(e) => eprintln!("{e}"),
                    }
                }
                // Stdin closed: keep relaying until killed.
                std::future::pending::<()>().await;
            } => {}
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn a_connection_passes_stalls_is_delayed_and_is_cut() {
        let upstream = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let up_addr = upstream.local_addr().unwrap();
        // An echo server upstream.
        tokio::spawn(async move {
            loop {
                let (mut s, _) = upstream.accept().await.unwrap();
                tokio::spawn(async move {
                    let mut b = [0u8; 64];
                    while let Ok(n) = s.read(&mut b).await {
                        if n == 0 || s.write_all(&b[..n]).await.is_err() {
                            break;
                        }
                    }
                });
            }
        });
        let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let (tx, rx) = watch::channel(Mode::Pass);
        tokio::spawn(serve_on(listener, up_addr, rx));
        let mut c = TcpStream::connect(addr).await.unwrap();
        let mut b = [0u8; 4];
        c.write_all(b"ping").await.unwrap();
        c.read_exact(&mut b).await.unwrap();
        assert_eq!(&b, b"ping");
        // Stalled: nothing comes back until it passes again.
        tx.send(Mode::Stall).unwrap();
        c.write_all(b"held").await.unwrap();
        let waited = tokio::time::timeout(Duration::from_millis(300), c.read_exact(&mut b)).await;
        assert!(waited.is_err(), "a stalled link delivered");
        tx.send(Mode::Pass).unwrap();
        c.read_exact(&mut b).await.unwrap();
        assert_eq!(&b, b"held");
        // Delayed: it arrives, late.
        tx.send(Mode::Delay(Duration::from_millis(200))).unwrap();
        let t0 = std::time::Instant::now();
        c.write_all(b"slow").await.unwrap();
        c.read_exact(&mut b).await.unwrap();
        assert!(
            t0.elapsed() >= Duration::from_millis(380),
            "{:?}",
            t0.elapsed()
        );
        // Cut: the connection closes, and a new one is refused.
        tx.send(Mode::Cut).unwrap();
        let n = tokio::time::timeout(Duration::from_secs(2), c.read(&mut b))
            .await
            .unwrap();
        assert!(matches!(n, Ok(0) | Err(_)), "{n:?}");
        let mut again = TcpStream::connect(addr).await.unwrap();
        let n = tokio::time::timeout(Duration::from_secs(2), again.read(&mut b))
            .await
            .unwrap();
        assert!(matches!(n, Ok(0) | Err(_)), "{n:?}");
    }

    #[test]
    fn modes_parse_and_junk_is_named() {
        assert_eq!(
            "delay 250".parse::<Mode>().unwrap(),
            Mode::Delay(Duration::from_millis(250))
        );
        assert_eq!("cut".parse::<Mode>().unwrap().to_string(), "cut");
        let err = "delay soon".parse::<Mode>().unwrap_err().to_string();
        assert!(err.contains("delay MS"), "{err}");
        assert!("faster".parse::<Mode>().is_err());
    }

    #[test]
    fn our_own_listening_port_is_found() {
        let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = l.local_addr().unwrap().port();
        assert!(listening_ports(std::process::id()).unwrap().contains(&port));
    }
}
