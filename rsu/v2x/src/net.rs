//! The broadcast's sockets (feature `net`, the one piece of I/O in this
//! crate): a sender to a UDP multicast group, and receivers that join it
//! (any number on one machine share the port).
//!
//! A radio's single-hop broadcast reaches every car in range with one
//! frame; a multicast group on the lot's Wi-Fi is the nearest thing an IP
//! network has: one datagram, every member. Hops: one (TTL 1), as a
//! single-hop broadcast.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::time::Duration;

use socket2::{Domain, Protocol, Socket, Type};

/// `GROUP:PORT`, a multicast group (224.0.0.0 to 239.255.255.255).
pub fn parse_group(s: &str) -> Result<SocketAddrV4, String> {
    let addr: SocketAddrV4 = s
        .parse()
        .map_err(|_| format!("{s:?}: expected GROUP:PORT, e.g. 239.20.20.20:5004"))?;
    if !addr.ip().is_multicast() {
        return Err(format!(
            "{s:?}: {} is not a multicast group (224.0.0.0 to 239.255.255.255)",
            addr.ip()
        ));
    }
    if addr.port() == 0 {
        return Err(format!("{s:?}: port 0"));
    }
    Ok(addr)
}

/// The interface the broadcast leaves by and is heard on: `ROS_IP` when
/// it is an IPv4 address (the tests' 127.0.0.1), else the kernel's choice.
#[must_use]
pub fn default_interface() -> Ipv4Addr {
    std::env::var("ROS_IP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(Ipv4Addr::UNSPECIFIED)
}

fn udp() -> io::Result<Socket> {
    Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))
}

/// Sends datagrams to one group.
#[derive(Debug)]
pub struct Sender {
    socket: UdpSocket,
    to: SocketAddrV4,
}

impl Sender {
    pub fn new(group: SocketAddrV4, interface: Ipv4Addr) -> io::Result<Self> {
        let s = udp()?;
        s.set_multicast_ttl_v4(1)?;
        s.set_multicast_loop_v4(true)?;
        if !interface.is_unspecified() {
            s.set_multicast_if_v4(&interface)?;
        }
        Ok(Self {
            socket: s.into(),
            to: group,
        })
    }

    pub fn send(&self, datagram: &[u8]) -> io::Result<()> {
        self.socket.send_to(datagram, self.to).map(drop)
    }

    #[must_use]
    pub fn group(&self) -> SocketAddrV4 {
        self.to
    }
}

/// A member of a group.
#[derive(Debug)]
pub struct Receiver {
    socket: UdpSocket,
}

impl Receiver {
    /// Join `group` on `interface`; bound to the group's own address, so
    /// other groups on the same port are not heard.
    pub fn join(group: SocketAddrV4, interface: Ipv4Addr) -> io::Result<Self> {
        let s = udp()?;
        s.set_reuse_address(true)?;
        s.bind(&SocketAddr::V4(group).into())?;
        s.join_multicast_v4(group.ip(), &interface)?;
        Ok(Self { socket: s.into() })
    }

    /// The next datagram into `buf` within `timeout`: its length, or
    /// `None` if nothing came.
    pub fn recv(&self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        self.socket
            .set_read_timeout(Some(timeout.max(Duration::from_millis(1))))?;
        match self.socket.recv(buf) {
            Ok(n) => Ok(Some(n)),
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                ) =>
            {
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// The socket, for callers that poll many.
    #[must_use]
    pub fn socket(&self) -> &UdpSocket {
        &self.socket
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_must_be_multicast_with_a_port() {
        assert_eq!(parse_group("239.20.20.20:5004").map(|a| a.port()), Ok(5004));
        assert!(parse_group("10.0.0.1:5004")
            .unwrap_err()
            .contains("not a multicast group"));
        assert!(parse_group("239.1.1.1")
            .unwrap_err()
            .contains("expected GROUP:PORT"));
        assert!(parse_group("239.1.1.1:0").unwrap_err().contains("port 0"));
    }

    #[test]
    fn two_members_on_loopback_each_hear_one_datagram() {
        let group = parse_group("239.77.1.2:47017").unwrap();
        let lo = Ipv4Addr::LOCALHOST;
        let a = Receiver::join(group, lo).unwrap();
        let b = Receiver::join(group, lo).unwrap();
        Sender::new(group, lo).unwrap().send(b"hello").unwrap();
        let mut buf = [0u8; 16];
        for r in [&a, &b] {
            let n = r.recv(&mut buf, Duration::from_secs(2)).unwrap();
            assert_eq!(n.map(|n| &buf[..n]), Some(&b"hello"[..]));
        }
        assert_eq!(a.recv(&mut buf, Duration::from_millis(20)).unwrap(), None);
    }
}
