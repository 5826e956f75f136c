//! A ROS service that serves only its operators' hosts. rosrust's services
//! hand a request to the handler without saying where it came from, so
//! this is a TCPROS service server of its own (the wire as the ROS wiki's
//! TCPROS page gives it), registered with the master under the node's
//! name like any other: `rosservice call`, rospy and rosrust clients see
//! an ordinary service. A connection from any other host gets a header
//! with `error=` and is closed; the refusal is logged and counted
//! ([`crate::access::refusals`]). Requests are checked against their
//! type's definition before they are decoded ([`crate::msg_check`]).

use std::collections::HashMap;
use std::io::{Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{anyhow, Result};
use rosrust::RosMsg as _;

use crate::access::{refusals, Operators};

/// A connection header longer than this is not one.
const MAX_HEADER: u32 = 64 * 1024;
/// A request longer than this is refused (ours are tens of bytes).
const MAX_REQUEST: u32 = 1024 * 1024;
/// A client that sends nothing for this long is dropped.
const IDLE: Duration = Duration::from_secs(30);

/// A TCPROS connection header of `fields`.
#[must_use]
pub fn header(fields: &[(&str, &str)]) -> Vec<u8> {
    let mut body = Vec::new();
    for (k, v) in fields {
        let f = format!("{k}={v}");
        body.extend_from_slice(&u32::try_from(f.len()).unwrap_or(u32::MAX).to_le_bytes());
        body.extend_from_slice(f.as_bytes());
    }
    let mut out = u32::try_from(body.len())
        .unwrap_or(u32::MAX)
        .to_le_bytes()
        .to_vec();
    out.extend(body);
    out
}

/// A header's fields (its bytes after the length), or why they are not.
pub fn parse_header(h: &[u8]) -> Result<HashMap<String, String>> {
    let mut fields = HashMap::new();
    let mut i = 0;
    while i < h.len() {
        let len = h
            .get(i..i + 4)
            .and_then(|b| b.try_into().ok())
            .map(u32::from_le_bytes)
            .ok_or_else(|| anyhow!("a field length cut short at byte {i}"))?
            as usize;
        let f = h
            .get(i + 4..i + 4 + len)
            .ok_or_else(|| anyhow!("a field of {len} bytes cut short at byte {i}"))?;
        let f = String::from_utf8_lossy(f);
        let (k, v) = f
            .split_once('=')
            .ok_or_else(|| anyhow!("field {f:?} has no '='"))?;
        fields.insert(k.to_owned(), v.to_owned());
        i += 4 + len;
    }
    Ok(fields)
}

fn read_frame(s: &mut TcpStream, max: u32) -> std::io::Result<Vec<u8>> {
    let mut len = [0u8; 4];
    s.read_exact(&mut len)?;
    let len = u32::from_le_bytes(len);
    if len > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("a frame of {len} bytes (at most {max})"),
        ));
    }
    let mut body = Vec::new();
    s.take(u64::from(len)).read_to_end(&mut body)?;
    if body.len() < len as usize {
        return Err(std::io::ErrorKind::UnexpectedEof.into());
    }
    Ok(body)
}

type Handler<S> = dyn Fn(
        <S as rosrust::ServicePair>::Request,
    ) -> Result<<S as rosrust::ServicePair>::Response, String>
    + Send
    + Sync;

/// Serves until dropped (then unregisters).
pub struct GuardedService {
    name: String,
    api: String,
    stop: Arc<AtomicBool>,
    addr: std::net::SocketAddr,
}

impl std::fmt::Debug for GuardedService {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GuardedService")
            .field("name", &self.name)
            .field("api", &self.api)
            .finish_non_exhaustive()
    }
}

impl Drop for GuardedService {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // Wake the accept.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(200));
        if let Ok(m) = master() {
            let _ = m.unregister_service(&self.name, &self.api);
        }
    }
}

fn master() -> Result<rosrust::api::Master> {
    rosrust::api::Master::new(
        &crate::master::master_uri(),
        &rosrust::name(),
        &rosrust::uri(),
    )
    .map_err(|e| anyhow!("reaching the ROS master: {e}"))
}

/// `name` under this node (`~set_plan` is `/rsu/set_plan`).
fn resolve(name: &str) -> String {
    match name.strip_prefix('~') {
        Some(rest) => format!("{}/{rest}", rosrust::name().trim_end_matches('/')),
        None if name.starts_with('/') => name.to_owned(),
        None => format!("/{name}"),
    }
}

/// Advertise service `name` of type `S` (the node has joined ROS), served
/// to `operators`' hosts only.
pub fn guarded<S, F>(name: &str, operators: Operators, handler: F) -> Result<GuardedService>
where
    S: rosrust::ServicePair,
    S::Request: rosrust::Message,
    S::Response: rosrust::Message,
    F: Fn(S::Request) -> Result<S::Response, String> + Send + Sync + 'static,
{
    let full = resolve(name);
    let hostname = rosrust::hostname();
    let bind = if hostname == "localhost" || hostname.starts_with("127.") {
        hostname.clone()
    } else {
        "0.0.0.0".to_owned()
    };
    let listener = TcpListener::bind((bind.as_str(), 0))
        .map_err(|e| anyhow!("advertising service {full}: binding {bind}: {e}"))?;
    let addr = listener
        .local_addr()
        .map_err(|e| anyhow!("advertising service {full}: {e}"))?;
    let api = format!("rosrpc://{hostname}:{}", addr.port());
    let stop = Arc::new(AtomicBool::new(false));
    let handler: Arc<Handler<S>> = Arc::new(handler);
    let (s, n, ops) = (Arc::clone(&stop), full.clone(), Arc::new(operators));
    std::thread::spawn(move || {
        for conn in listener.incoming() {
            if s.load(Ordering::Relaxed) {
                break;
            }
            let Ok(conn) = conn else { continue };
            let (h, n, ops) = (Arc::clone(&handler), n.clone(), Arc::clone(&ops));
            std::thread::spawn(move || serve::<S>(conn, &n, &ops, &*h));
        }
    });
    master()?
        .register_service(&full, &api)
        .map_err(|e| anyhow!("advertising service {full}: {e}"))?;
    let connect_to = std::net::SocketAddr::new(
        if addr.ip().is_unspecified() {
            std::net::Ipv4Addr::LOCALHOST.into()
        } else {
            addr.ip()
        },
        addr.port(),
    );
    Ok(GuardedService {
        name: full,
        api,
        stop,
        addr: connect_to,
    })
}

/// One client's connection: its header, then requests until it closes
/// (one, unless it asked for a persistent connection).
fn serve<S>(mut conn: TcpStream, name: &str, operators: &Operators, handler: &Handler<S>)
where
    S: rosrust::ServicePair,
    S::Request: rosrust::Message,
    S::Response: rosrust::Message,
{
    let _ = conn.set_read_timeout(Some(IDLE));
    let Ok(peer) = conn.peer_addr() else { return };
    let Ok(fields) = read_frame(&mut conn, MAX_HEADER).map(|h| parse_header(&h)) else {
        return;
    };
    let me = rosrust::name();
    let refuse = |conn: &mut TcpStream, why: String| {
        let _ = conn.write_all(&header(&[("callerid", &me), ("error", &why)]));
        let _ = conn.shutdown(Shutdown::Both);
    };
    if !operators.admits(peer.ip()) {
        let why = format!(
            "refused {name} from {}: not an operator host ({})",
            peer.ip(),
            operators.describe()
        );
        refusals().refuse_service(why.clone());
        refuse(&mut conn, why);
        return;
    }
    let fields = match fields {
        Ok(f) => f,
        Err(e) => return refuse(&mut conn, format!("a bad connection header: {e}")),
    };
    let md5 = S::md5sum();
    match fields.get("md5sum").map(String::as_str) {
        Some(m) if m == md5 || m == "*" => {}
        other => {
            return refuse(
                &mut conn,
                format!(
                    "{name} is {} with md5sum {md5}, not {other:?}",
                    S::msg_type()
                ),
            )
        }
    }
    let ty = S::msg_type();
    let (req_ty, res_ty) = (format!("{ty}Request"), format!("{ty}Response"));
    let answer = header(&[
        ("callerid", &me),
        ("md5sum", &md5),
        ("type", &ty),
        ("request_type", &req_ty),
        ("response_type", &res_ty),
    ]);
    if conn.write_all(&answer).is_err() || fields.get("probe").is_some_and(|p| p == "1") {
        return;
    }
    let persistent = fields.get("persistent").is_some_and(|p| p == "1");
    loop {
        let Ok(body) = read_frame(&mut conn, MAX_REQUEST) else {
            return;
        };
        let out = respond::<S>(&body, handler);
        if conn.write_all(&out).is_err() || !persistent {
            return;
        }
    }
}

/// The response frame to a request's `body`: the handler's answer, or
/// an error frame (a request that does not decode, a refusal).
fn respond<S>(body: &[u8], handler: &Handler<S>) -> Vec<u8>
where
    S: rosrust::ServicePair,
    S::Request: rosrust::Message,
    S::Response: rosrust::Message,
{
    let reply = crate::msg_check::decode::<S::Request>(body)
        .map_err(|e| format!("{e:#}"))
        .and_then(handler);
    let mut out = Vec::new();
    match reply.map(|r| {
        let mut bytes = Vec::new();
        r.encode(&mut bytes).map(|()| bytes)
    }) {
        Ok(Ok(bytes)) => {
            out.push(1);
            out.extend_from_slice(&u32::try_from(bytes.len()).unwrap_or(0).to_le_bytes());
            out.extend(bytes);
        }
        Ok(Err(e)) => error_frame(&mut out, &e.to_string()),
        Err(e) => error_frame(&mut out, &e),
    }
    out
}

fn error_frame(out: &mut Vec<u8>, why: &str) {
    out.push(0);
    out.extend_from_slice(&u32::try_from(why.len()).unwrap_or(0).to_le_bytes());
    out.extend_from_slice(why.as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_header_round_trips_and_a_cut_one_is_an_error() {
        let h = header(&[("callerid", "/rsu"), ("error", "no")]);
        let fields = parse_header(&h[4..]).unwrap();
        assert_eq!(fields["callerid"], "/rsu");
        assert_eq!(fields["error"], "no");
        assert!(parse_header(&h[4..h.len() - 1]).is_err());
        assert!(parse_header(&[200, 0, 0, 0, b'a']).is_err());
    }
}
