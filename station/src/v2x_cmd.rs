//! `station v2x`: the RSU's standard broadcast for people. `capture`
//! joins its multicast group and writes a pcap file Wireshark opens as it
//! is; `decode` reads one back with our own decoder, field by field. With
//! `--root` (the lot's root certificate), each secured packet is judged as
//! a car judges it ([`v2x::security::Trust`]), and the verdict said.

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
pub struct CaptureCounts {
    pub spatem: u64,
    pub mapem: u64,
    pub secured: u64,
    pub unreadable: u64,
}

impl CaptureCounts {
    /// `12 SPATEM, 2 MAPEM (14 secured), 0 unreadable`.
    fn summary(&self) -> String {
        format!(
            "{} SPATEM, {} MAPEM ({} secured), {} unreadable",
            self.spatem, self.mapem, self.secured, self.unreadable
        )
    }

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
        self.secured += u64::from(r.security.is_some());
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

/// A judge of the broadcast as a car judges it, with both PSIDs (a tool
/// reads the MAPEM too), from the root certificate at `root`.
pub fn trust(root: &Path) -> Result<v2x::security::Trust> {
    let coer = rsu::auth::pki::load_certificate(root).context("--root")?;
    let window = v2x::security::Freshness {
        max_age_s: rsu::auth::MAX_AGE_S,
        max_ahead_s: rsu::auth::MAX_AHEAD_S,
    };
    let wanted = [v2x::security::PSID_SPATEM, v2x::security::PSID_MAPEM];
    v2x::security::Trust::new(&coer, &wanted, window)
        .map_err(|e| anyhow!("--root {}: {e}", root.display()))
}

/// The verdict of `trust` on datagram `d` received at `at_s`, for people:
/// `verified: signed by ticket ...` or `refused: why`.
pub fn verdict(trust: &mut v2x::security::Trust, d: &[u8], at_s: f64) -> String {
    let sealed = match v2x::wire::split(d) {
        Ok((_, Some(s))) => s,
        Ok((_, None)) => return format!("refused: {}", trust.refuse_unsecured()),
        Err(e) => return format!("unreadable: {e}"),
    };
    let read = |p: &[u8]| {
        let r = v2x::wire::open(p)?;
        let (stations, ids) = r.speaks_as();
        Ok(((), stations, ids))
    };
    match trust.admit(&sealed, at_s, read) {
        Ok(Some(a)) => format!("verified: signed by {}", a.ticket.summary()),
        Ok(None) => "passed over (a PSID not judged)".to_owned(),
        Err(why) => format!("refused: {why}"),
    }
}

/// `r` (datagram `d`, received at `at_s`) field by field, with the
/// verdict of `trust` after its first line if there is one.
#[must_use]
pub fn describe_with_verdict(
    r: &v2x::Received,
    d: &[u8],
    at_s: f64,
    trust: Option<&mut v2x::security::Trust>,
) -> String {
    let text = v2x::describe::describe(r, at_s);
    let Some(t) = trust else {
        return text;
    };
    let (head, rest) = text.split_once('\n').unwrap_or((&text, ""));
    format!("{head}\n  verdict: {}\n{rest}", verdict(t, d, at_s))
}

/// Listen on `group` for `seconds` and write every datagram to `out`
/// (written whole at the end, through a temporary file beside it); each
/// judged by `trust` if there is one.
pub fn capture(
    group: SocketAddrV4,
    interface: Ipv4Addr,
    seconds: f64,
    out: &Path,
    mut trust: Option<&mut v2x::security::Trust>,
) -> Result<(CaptureCounts, u64)> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS) {
        bail!("--seconds {seconds}: expected a time in (0, {MAX_SECONDS}] s");
    }
    let rx = v2x::net::Receiver::join(group, interface)
        .with_context(|| format!("--listen {group}: joining on {interface}"))?;
    let mut file = v2x::pcap::file_header().to_vec();
    let mut heard = CaptureCounts::default();
    let mut frames = 0u64;
    let mut buf = vec![0u8; 65_536];
    let end = Instant::now() + Duration::from_secs_f64(seconds);
    while let Some(left) = end.checked_duration_since(Instant::now()) {
        let Some(n) = rx.recv(&mut buf, left.min(Duration::from_millis(200)))? else {
            continue;
        };
        let mac = heard.count(&buf[..n]);
        let at = wall_s();
        if let Some(t) = trust.as_deref_mut() {
            verdict(t, &buf[..n], at);
        }
        file.extend(v2x::pcap::record(at, mac, &buf[..n]));
        frames += 1;
    }
    let tmp = out.with_extension("pcap.part");
    std::fs::write(&tmp, &file).with_context(|| format!("--out {}: writing", out.display()))?;
    std::fs::rename(&tmp, out).with_context(|| format!("--out {}: writing", out.display()))?;
    Ok((heard, frames))
}

/// A capture file frame by frame: each decoded field by field, or refused
/// with its reason, and judged by `trust` (at the instant it was
/// captured) if there is one; then a count.
pub fn decode(
    path: &Path,
    first: Option<usize>,
    mut trust: Option<&mut v2x::security::Trust>,
) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("{}: reading", path.display()))?;
    let frames = v2x::pcap::frames(&bytes).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut out = String::new();
    let mut heard = CaptureCounts::default();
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
                let text = describe_with_verdict(&r, f.payload, f.t_s, trust.as_deref_mut());
                let _ = writeln!(out, "{text}");
            }
            Err(e) => {
                let _ = writeln!(out, "refused: {e}\n");
            }
        }
    }
    let _ = write!(
        out,
        "{} frames: {}",
        frames.len().min(first.unwrap_or(usize::MAX)),
        heard.summary()
    );
    if let Some(t) = trust {
        let _ = write!(out, "; against the root: {}", t.counts());
    }
    out.push('\n');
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
            root,
        } => {
            let interface = interface.unwrap_or_else(v2x::net::default_interface);
            let mut trust = root.as_deref().map(trust).transpose()?;
            let (h, frames) = capture(listen, interface, seconds, &out, trust.as_mut())?;
            let verdicts = trust.map_or_else(String::new, |t| {
                format!("; against the root: {}", t.counts())
            });
            crate::emit(&format!(
                "{frames} frames from {listen} in {seconds} s: {}{verdicts}; written to {}\n",
                h.summary(),
                out.display()
            ));
            Ok(true)
        }
        V2xCmd::Decode { file, frames, root } => {
            let mut trust = root.as_deref().map(trust).transpose()?;
            crate::emit(&decode(&file, frames, trust.as_mut())?);
            Ok(true)
        }
    }
}
