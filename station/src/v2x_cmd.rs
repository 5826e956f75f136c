//! `station v2x`: the RSU's standard broadcast for people. `capture`
//! joins its multicast group and writes a pcap file Wireshark opens as it
//! is; `decode` reads one back with our own decoder, field by field.

use std::fmt::Write as _;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::Path;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{anyhow, bail, Context, Result};

use crate::cli::V2xCmd;

/// The longest capture, s (a day).
pub const MAX_SECONDS: f64 = 86_400.0;

fn wall_s() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// What a capture heard.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Heard {
    pub spatem: u64,
    pub mapem: u64,
    pub signed: u64,
    pub unreadable: u64,
}

impl Heard {
    /// Count `datagram`; the MAC its sender's station id gives (zeros for
    /// one that does not read).
    fn count(&mut self, datagram: &[u8]) -> [u8; 6] {
        let Ok(r) = v2x::wire::open(datagram) else {
            self.unreadable += 1;
            return [0; 6];
        };
        match r.message {
            v2x::Message::Spatem(_) => self.spatem += 1,
            v2x::Message::Mapem(_) => self.mapem += 1,
        }
        self.signed += u64::from(r.envelope.is_some());
        v2x::Station {
            station_id: r.source.0,
            position: waypoints::LatLon {
                lat_deg: 0.0,
                lon_deg: 0.0,
            },
        }
        .mac()
    }
}

/// Listen on `group` for `seconds` and write every datagram to `out`
/// (written whole at the end, through a temporary file beside it).
pub fn capture(
    group: SocketAddrV4,
    interface: Ipv4Addr,
    seconds: f64,
    out: &Path,
) -> Result<(Heard, u64)> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS) {
        bail!("--seconds {seconds}: expected a time in (0, {MAX_SECONDS}] s");
    }
    let rx = v2x::net::Receiver::join(group, interface)
        .with_context(|| format!("--listen {group}: joining on {interface}"))?;
    let mut file = v2x::pcap::file_header().to_vec();
    let mut heard = Heard::default();
    let mut frames = 0u64;
    let mut buf = vec![0u8; 65_536];
    let end = Instant::now() + Duration::from_secs_f64(seconds);
    while let Some(left) = end.checked_duration_since(Instant::now()) {
        let Some(n) = rx.recv(&mut buf, left.min(Duration::from_millis(200)))? else {
            continue;
        };
        let mac = heard.count(&buf[..n]);
        file.extend(v2x::pcap::record(wall_s(), mac, &buf[..n]));
        frames += 1;
    }
    let tmp = out.with_extension("pcap.part");
    std::fs::write(&tmp, &file).with_context(|| format!("--out {}: writing", out.display()))?;
    std::fs::rename(&tmp, out).with_context(|| format!("--out {}: writing", out.display()))?;
    Ok((heard, frames))
}

/// A capture file frame by frame: each decoded field by field, or refused
/// with its reason; then a count.
pub fn decode(path: &Path, first: Option<usize>) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("{}: reading", path.display()))?;
    let frames = v2x::pcap::frames(&bytes).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut out = String::new();
    let mut heard = Heard::default();
    let t0 = frames.first().map_or(0.0, |f| f.t_s);
    for (i, f) in frames.iter().take(first.unwrap_or(usize::MAX)).enumerate() {
        let _ = write!(
            out,
            "frame {} at +{:.3} s ({} bytes): ",
            i + 1,
            f.t_s - t0,
            f.payload.len()
        );
        if f.ethertype != v2x::pcap::ETHERTYPE_GN {
            let _ = writeln!(
                out,
                "ethertype 0x{:04x}, not GeoNetworking: skipped\n",
                f.ethertype
            );
            heard.unreadable += 1;
            continue;
        }
        heard.count(f.payload);
        match v2x::wire::open(f.payload) {
            Ok(r) => {
                let _ = writeln!(out, "{}", v2x::describe::describe(&r, f.t_s));
            }
            Err(e) => {
                let _ = writeln!(out, "refused: {e}\n");
            }
        }
    }
    let _ = writeln!(
        out,
        "{} frames: {} SPATEM, {} MAPEM ({} signed), {} refused",
        frames.len().min(first.unwrap_or(usize::MAX)),
        heard.spatem,
        heard.mapem,
        heard.signed,
        heard.unreadable
    );
    Ok(out)
}

/// `station v2x ...`.
pub fn from_cli(cmd: V2xCmd) -> Result<bool> {
    match cmd {
        V2xCmd::Capture {
            listen,
            seconds,
            out,
            interface,
        } => {
            let interface = interface.unwrap_or_else(v2x::net::default_interface);
            let (h, frames) = capture(listen, interface, seconds, &out)?;
            crate::emit(&format!(
                "{frames} frames from {listen} in {seconds} s: {} SPATEM, {} MAPEM ({} signed), {} unreadable; written to {}\n",
                h.spatem,
                h.mapem,
                h.signed,
                h.unreadable,
                out.display()
            ));
            Ok(true)
        }
        V2xCmd::Decode { file, frames } => {
            crate::emit(&decode(&file, frames)?);
            Ok(true)
        }
    }
}
