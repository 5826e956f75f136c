//! Capture files: the classic pcap format (link type 1, Ethernet), each
//! datagram in an Ethernet frame to the broadcast address with the
//! GeoNetworking ethertype 0x8947, as an ITS-G5 radio's frames look once
//! their 802.11 header is turned into Ethernet's. Wireshark and tshark
//! open them as they are and decode GeoNetworking, BTP, SPATEM and MAPEM.

use crate::V2xError;

/// GeoNetworking's ethertype.
pub const ETHERTYPE_GN: u16 = 0x8947;
/// Link type Ethernet.
pub const LINKTYPE_ETHERNET: u32 = 1;
/// The largest frame written or read.
pub const SNAPLEN: u32 = 65_535;
const MAGIC_US: u32 = 0xa1b2_c3d4;
const MAGIC_NS: u32 = 0xa1b2_3c4d;
const ETHERNET_HEADER: usize = 14;

/// The file's header.
#[must_use]
pub fn file_header() -> [u8; 24] {
    let mut h = [0u8; 24];
    h[0..4].copy_from_slice(&MAGIC_US.to_le_bytes());
    h[4..6].copy_from_slice(&2u16.to_le_bytes());
    h[6..8].copy_from_slice(&4u16.to_le_bytes());
    h[16..20].copy_from_slice(&SNAPLEN.to_le_bytes());
    h[20..24].copy_from_slice(&LINKTYPE_ETHERNET.to_le_bytes());
    h
}

/// One record: `datagram` in an Ethernet frame from `source` (a MAC),
/// captured at `t_s` (Unix seconds).
#[must_use]
pub fn record(t_s: f64, source: [u8; 6], datagram: &[u8]) -> Vec<u8> {
    let frame_len = (ETHERNET_HEADER + datagram.len()).min(SNAPLEN as usize);
    let t = t_s.max(0.0);
    let secs = t.floor();
    let micros = ((t - secs) * 1e6).floor().min(999_999.0);
    let mut out = Vec::with_capacity(16 + frame_len);
    out.extend_from_slice(&(secs as u32).to_le_bytes());
    out.extend_from_slice(&(micros as u32).to_le_bytes());
    out.extend_from_slice(&(frame_len as u32).to_le_bytes());
    out.extend_from_slice(&((ETHERNET_HEADER + datagram.len()) as u32).to_le_bytes());
    out.extend_from_slice(&[0xff; 6]);
    out.extend_from_slice(&source);
    out.extend_from_slice(&ETHERTYPE_GN.to_be_bytes());
    out.extend_from_slice(&datagram[..frame_len - ETHERNET_HEADER]);
    out
}

/// A frame read back: when, from whom, and the GeoNetworking bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame<'a> {
    pub t_s: f64,
    pub source: [u8; 6],
    /// The ethertype; [`ETHERTYPE_GN`] for ours.
    pub ethertype: u16,
    pub payload: &'a [u8],
}

fn u32_at(b: &[u8], at: usize, big: bool) -> u32 {
    let mut w = [0u8; 4];
    w.copy_from_slice(&b[at..at + 4]);
    if big {
        u32::from_be_bytes(w)
    } else {
        u32::from_le_bytes(w)
    }
}

/// Every frame of a capture file, in order. Refused with a reason: not a
/// pcap file, a link type other than Ethernet, a record longer than the
/// file's snapshot length (or than what is left of the file).
pub fn frames(file: &[u8]) -> Result<Vec<Frame<'_>>, V2xError> {
    if file.len() < 24 {
        return Err(V2xError::Truncated(format!(
            "{} bytes: shorter than a pcap file's 24-byte header",
            file.len()
        )));
    }
    let magic_le = u32::from_le_bytes([file[0], file[1], file[2], file[3]]);
    let (big, nanos) = match magic_le {
        MAGIC_US => (false, false),
        MAGIC_NS => (false, true),
        m if m.swap_bytes() == MAGIC_US => (true, false),
        m if m.swap_bytes() == MAGIC_NS => (true, true),
        m => {
            return Err(V2xError::Unsupported(format!(
                "magic 0x{m:08x}: not a pcap file (pcapng is not read; save as pcap)"
            )))
        }
    };
    let snaplen = u32_at(file, 16, big);
    let link = u32_at(file, 20, big);
    if link != LINKTYPE_ETHERNET {
        return Err(V2xError::Unsupported(format!(
            "link type {link} (this reads 1, Ethernet)"
        )));
    }
    let mut out = Vec::new();
    let mut at = 24;
    while at < file.len() {
        let n = out.len() + 1;
        if file.len() - at < 16 {
            return Err(V2xError::Truncated(format!(
                "record {n}: its header is cut short"
            )));
        }
        let (sec, frac, incl) = (
            u32_at(file, at, big),
            u32_at(file, at + 4, big),
            u32_at(file, at + 8, big),
        );
        if incl > snaplen.max(SNAPLEN) {
            return Err(V2xError::TooLarge(format!(
                "record {n}: {incl} bytes, more than the snapshot length {snaplen}"
            )));
        }
        let body = at + 16;
        let end = body + incl as usize;
        if end > file.len() {
            return Err(V2xError::Truncated(format!(
                "record {n}: says {incl} bytes, {} are left",
                file.len() - body
            )));
        }
        let frame = &file[body..end];
        if frame.len() < ETHERNET_HEADER {
            return Err(V2xError::Truncated(format!(
                "record {n}: {} bytes, no Ethernet header",
                frame.len()
            )));
        }
        let mut source = [0u8; 6];
        source.copy_from_slice(&frame[6..12]);
        out.push(Frame {
            t_s: f64::from(sec) + f64::from(frac) / if nanos { 1e9 } else { 1e6 },
            source,
            ethertype: u16::from_be_bytes([frame[12], frame[13]]),
            payload: &frame[ETHERNET_HEADER..],
        });
        at = end;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_read_back() {
        let mut f = file_header().to_vec();
        f.extend(record(1_797_604_927.25, [2, 0, 0, 0, 0, 1], b"abc"));
        f.extend(record(1_797_604_928.5, [2, 0, 0, 0, 0, 2], &[9; 100]));
        let got = frames(&f).unwrap();
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].payload, b"abc");
        assert_eq!(got[0].ethertype, ETHERTYPE_GN);
        assert!((got[0].t_s - 1_797_604_927.25).abs() < 1e-6);
        assert_eq!(got[1].source, [2, 0, 0, 0, 0, 2]);
        assert_eq!(got[1].payload.len(), 100);
    }

    #[test]
    fn bad_files_are_refused_with_a_reason() {
        assert!(frames(b"short")
            .unwrap_err()
            .to_string()
            .contains("24-byte header"));
        let mut f = file_header().to_vec();
        f[0] = 0;
        assert!(frames(&f)
            .unwrap_err()
            .to_string()
            .contains("not a pcap file"));
        let mut f = file_header().to_vec();
        f[20] = 105;
        assert!(frames(&f)
            .unwrap_err()
            .to_string()
            .contains("link type 105"));
        let mut f = file_header().to_vec();
        f.extend(record(1.0, [0; 6], b"abcdef"));
        f.truncate(f.len() - 2);
        assert!(frames(&f)
            .unwrap_err()
            .to_string()
            .contains("record 1: says 20 bytes, 18 are left"));
        let mut f = file_header().to_vec();
        f.extend(record(1.0, [0; 6], b"x"));
        f[24 + 8..24 + 12].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(frames(&f)
            .unwrap_err()
            .to_string()
            .contains("more than the snapshot length"));
    }
}
