//! The ROS master: an existing one, or one hosted in this process.

use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::time::Duration;

use anyhow::{anyhow, Context, Result};

/// The master's address when `ROS_MASTER_URI` is unset.
pub const DEFAULT_MASTER_URI: &str = "http://127.0.0.1:11311/";

/// How long to wait for a master to accept a connection before deciding
/// none is there: loopback answers in microseconds, a LAN in milliseconds.
pub const PROBE_TIMEOUT: Duration = Duration::from_millis(300);

/// `ROS_MASTER_URI`, or the loopback default.
#[must_use]
pub fn master_uri() -> String {
    std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| DEFAULT_MASTER_URI.to_owned())
}

/// Bind to loopback unless the user chose an address: set `ROS_IP` to
/// 127.0.0.1 when neither `ROS_IP` nor `ROS_HOSTNAME` is set. Call before
/// the node starts.
pub fn default_to_loopback() {
    if std::env::var_os("ROS_IP").is_none() && std::env::var_os("ROS_HOSTNAME").is_none() {
        // Before any thread of ours exists: the node starts after.
        std::env::set_var("ROS_IP", "127.0.0.1");
    }
}

/// The socket address of a master URI.
pub fn socket_addr(uri: &str) -> Result<SocketAddr> {
    let url =
        url::Url::parse(uri).with_context(|| format!("ROS_MASTER_URI {uri:?} is not a URL"))?;
    let host = url
        .host_str()
        .ok_or_else(|| anyhow!("ROS_MASTER_URI {uri:?} has no host"))?;
    let port = url.port().unwrap_or(11311);
    (host, port)
        .to_socket_addrs()
        .with_context(|| format!("ROS_MASTER_URI {uri:?}: cannot resolve {host}"))?
        .next()
        .ok_or_else(|| anyhow!("ROS_MASTER_URI {uri:?}: {host} has no address"))
}

/// Whether something accepts connections at the master's address.
#[must_use]
pub fn answers(addr: &SocketAddr) -> bool {
    TcpStream::connect_timeout(addr, PROBE_TIMEOUT).is_ok()
}

/// A master hosted in this process; it stops when dropped (with the
/// process).
#[derive(Debug)]
pub struct EmbeddedMaster {
    pub addr: SocketAddr,
    _thread: std::thread::JoinHandle<()>,
}

/// Host a master at `addr` in a background thread, and wait until it
/// accepts connections.
pub fn spawn(addr: SocketAddr) -> Result<EmbeddedMaster> {
    let (tx, rx) = std::sync::mpsc::channel::<Result<()>>();
    let thread = std::thread::Builder::new()
        .name("ros-master".into())
        .spawn(move || {
            let rt = match tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
            {
                Ok(rt) => rt,
                Err(e) => {
                    let _ = tx.send(Err(anyhow!("starting the master's runtime: {e}")));
                    return;
                }
            };
            rt.block_on(async move {
                let master = ros_core_rs::core::Master::new(&addr);
                let serve = master.serve();
                let _ = tx.send(Ok(()));
                if let Err(e) = serve.await {
                    eprintln!("embedded ROS master at {addr} stopped: {e:#}");
                }
            });
        })
        .context("spawning the master's thread")?;
    rx.recv()
        .map_err(|_| anyhow!("the master's thread ended before it started"))??;
    for _ in 0..100 {
        if answers(&addr) {
            return Ok(EmbeddedMaster {
                addr,
                _thread: thread,
            });
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Err(anyhow!(
        "the embedded ROS master did not open {addr} within 2 s"
    ))
}

/// What a node does first: loopback unless told otherwise
/// ([`default_to_loopback`]), then [`ensure`] a master, saying so when it
/// hosts one. Keep the result for the node's life.
pub fn start(embed: bool) -> Result<Option<EmbeddedMaster>> {
    default_to_loopback();
    let master = ensure(embed)?;
    if master.is_some() {
        tracing::info!(uri = %master_uri(), "hosting an embedded ROS master");
    }
    Ok(master)
}

/// Use the master at `ROS_MASTER_URI` if it answers; otherwise, if
/// `embed` allows, host one there. `None`: an existing master is used.
pub fn ensure(embed: bool) -> Result<Option<EmbeddedMaster>> {
    let uri = master_uri();
    let addr = socket_addr(&uri)?;
    if answers(&addr) {
        return Ok(None);
    }
    if !embed {
        return Err(anyhow!(
            "no ROS master answers at {uri}: start roscore, or pass --embedded-master"
        ));
    }
    spawn(addr).map(Some)
}
