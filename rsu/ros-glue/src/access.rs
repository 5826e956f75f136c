//! Who may drive a node. ROS1 authenticates nothing: any host that reaches
//! the master can look a node up and call its XML-RPC `shutdown` (what
//! `rosnode kill` sends) or its services. A node here names the hosts it
//! takes orders from ([`Operators`]: this machine, and whatever the launch
//! file lists); `shutdown` from anyone else is refused by a guard in the
//! XML-RPC server ([`guard_shutdown`]), and a guarded service
//! ([`crate::service`]) refuses their connections. Each refusal is
//! logged with its reason and counted ([`refusals`]).
//!
//! A host is known by the address its connection comes from, which TCP on
//! a LAN does not let it choose freely; the caller's own claim (its
//! `caller_id`) is never believed.

use std::net::{IpAddr, SocketAddr, ToSocketAddrs as _};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};

use anyhow::{anyhow, Result};

/// The hosts a node takes orders from: always this machine (loopback and
/// every address of its own), and those listed.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Operators {
    listed: Vec<IpAddr>,
    /// As written, for messages.
    names: Vec<String>,
}

impl Operators {
    /// This machine only.
    #[must_use]
    pub fn this_host() -> Self {
        Self::default()
    }

    /// This machine and `hosts` (addresses or names; a name is resolved
    /// now, to every address it has).
    pub fn with(hosts: &[String]) -> Result<Self> {
        let mut listed = Vec::new();
        for h in hosts {
            if let Ok(ip) = h.parse::<IpAddr>() {
                listed.push(ip.to_canonical());
                continue;
            }
            let found: Vec<IpAddr> = (h.as_str(), 0)
                .to_socket_addrs()
                .map_err(|e| {
                    anyhow!("operator host {h:?}: not an address, and no such host ({e})")
                })?
                .map(|a| a.ip().to_canonical())
                .collect();
            if found.is_empty() {
                return Err(anyhow!("operator host {h:?}: the name has no address"));
            }
            listed.extend(found);
        }
        Ok(Self {
            listed,
            names: hosts.to_vec(),
        })
    }

    /// The host of a ROS URI (`http://laptop:11311/`), with this machine:
    /// a car takes `shutdown` only from its master's host.
    pub fn master_of(uri: &str) -> Result<Self> {
        let url = url::Url::parse(uri).map_err(|e| anyhow!("ROS_MASTER_URI {uri:?}: {e}"))?;
        let host = url
            .host_str()
            .ok_or_else(|| anyhow!("ROS_MASTER_URI {uri:?}: no host"))?;
        Self::with(&[host.trim_matches(['[', ']']).to_owned()])
    }

    /// Whether a connection from `peer` comes from an operator's host.
    #[must_use]
    pub fn admits(&self, peer: IpAddr) -> bool {
        let peer = peer.to_canonical();
        peer.is_loopback() || self.listed.contains(&peer) || is_this_host(peer)
    }

    /// "this host" and the listed ones, for messages.
    #[must_use]
    pub fn describe(&self) -> String {
        std::iter::once("this host".to_owned())
            .chain(self.names.iter().cloned())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// An address of this machine: one a socket can be bound to.
fn is_this_host(ip: IpAddr) -> bool {
    !ip.is_unspecified() && std::net::UdpSocket::bind(SocketAddr::new(ip, 0)).is_ok()
}

/// What a node refused, since it started.
#[derive(Debug, Default)]
pub struct Refusals {
    shutdown: AtomicU64,
    service: AtomicU64,
    last: Mutex<String>,
}

impl Refusals {
    /// `shutdown` calls refused.
    #[must_use]
    pub fn shutdown(&self) -> u64 {
        self.shutdown.load(Ordering::Relaxed)
    }

    /// Service connections refused.
    #[must_use]
    pub fn service(&self) -> u64 {
        self.service.load(Ordering::Relaxed)
    }

    /// The last refusal's reason ("" before any).
    #[must_use]
    pub fn last(&self) -> String {
        self.last.lock().map(|l| l.clone()).unwrap_or_default()
    }

    fn note(&self, counter: &AtomicU64, why: String) {
        let n = counter.fetch_add(1, Ordering::Relaxed) + 1;
        tracing::warn!(times = n, "{why}");
        if let Ok(mut l) = self.last.lock() {
            *l = why;
        }
    }

    pub(crate) fn refuse_service(&self, why: String) {
        self.note(&self.service, why);
    }
}

/// This process's refusals.
pub fn refusals() -> &'static Refusals {
    static R: OnceLock<Refusals> = OnceLock::new();
    R.get_or_init(Refusals::default)
}

/// Take `shutdown` only from `operators`' hosts, for the rest of the
/// process (before joining ROS). Every other XML-RPC call is served as
/// before: any host may still subscribe to the node's topics.
pub fn guard_shutdown(operators: Operators) -> Result<()> {
    let installed = xml_rpc::set_guard(Box::new(move |method, peer| {
        if method != "shutdown" || operators.admits(peer.ip()) {
            return Ok(());
        }
        let why = format!(
            "refused shutdown from {}: not an operator host ({})",
            peer.ip(),
            operators.describe()
        );
        refusals().note(&refusals().shutdown, why.clone());
        Err(why)
    }));
    if installed {
        Ok(())
    } else {
        Err(anyhow!("the XML-RPC guard was installed twice"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn this_host_is_loopback_and_its_own_addresses_only() {
        let ops = Operators::this_host();
        assert!(ops.admits("127.0.0.1".parse().unwrap()));
        assert!(ops.admits("::1".parse().unwrap()));
        assert!(ops.admits("::ffff:127.0.0.1".parse().unwrap()));
        // TEST-NET-3: documentation only, never a local address.
        assert!(!ops.admits("203.0.113.7".parse().unwrap()));
        assert!(!ops.admits("0.0.0.0".parse().unwrap()));
    }

    #[test]
    fn listed_hosts_are_admitted_and_named() {
        let ops = Operators::with(&["203.0.113.7".into()]).unwrap();
        assert!(ops.admits("203.0.113.7".parse().unwrap()));
        assert!(!ops.admits("203.0.113.8".parse().unwrap()));
        assert_eq!(ops.describe(), "this host, 203.0.113.7");
        let master = Operators::master_of("http://203.0.113.9:11311/").unwrap();
        assert!(master.admits("203.0.113.9".parse().unwrap()));
        assert!(!master.admits("203.0.113.7".parse().unwrap()));
        let e = Operators::with(&["no-such-host.invalid".into()]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("operator host \"no-such-host.invalid\""),
            "{e}"
        );
    }
}
