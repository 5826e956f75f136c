//! rosserial framing (Hydro and later), as the ROS wiki's protocol page
//! gives it:
//!
//! ```text
//! 0xff | 0xfe | len lo | len hi | len checksum | topic lo | topic hi | payload (len) | data checksum
//! ```
//!
//! The length checksum is `255 - ((len lo + len hi) % 256)`; the data
//! checksum is `255 - ((topic lo + topic hi + payload bytes) % 256)`.
//! [`Decoder`] takes bytes as they come, in any pieces, and gives frames;
//! after garbage, a bad checksum or an oversized length it moves on one
//! byte and looks for the next sync, so one corrupt frame costs only itself.

/// First byte of every frame.
pub const SYNC: u8 = 0xff;
/// Second byte: the protocol version of Hydro and later (Groovy sent 0xff).
pub const VERSION: u8 = 0xfe;
/// Bytes of a frame around its payload.
pub const OVERHEAD: usize = 8;
/// The largest payload accepted: the ESP8266's `ros_lib` buffers are 512
/// bytes, so nothing longer can come from (or be taken by) the board.
pub const MAX_PAYLOAD: usize = 512;

/// Why some bytes were not a frame. The decoder has already moved past them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Reject {
    #[error("length checksum {got:#04x} does not match length {len} (expected {want:#04x})")]
    LengthChecksum { len: usize, got: u8, want: u8 },
    #[error("length {len} is over the {max}-byte limit")]
    Oversized { len: usize, max: usize },
    #[error("data checksum {got:#04x} does not match (expected {want:#04x}) on topic {topic}")]
    DataChecksum { topic: u16, got: u8, want: u8 },
}

/// One decoded frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    pub topic: u16,
    pub payload: Vec<u8>,
}

fn checksum(bytes: impl IntoIterator<Item = u8>) -> u8 {
    255 - bytes.into_iter().fold(0u8, u8::wrapping_add)
}

/// Append the frame of `payload` on `topic` to `out`. A payload over
/// [`MAX_PAYLOAD`] is refused (the board could not take it).
pub fn encode_into(out: &mut Vec<u8>, topic: u16, payload: &[u8]) -> Result<(), Reject> {
    if payload.len() > MAX_PAYLOAD {
        return Err(Reject::Oversized {
            len: payload.len(),
            max: MAX_PAYLOAD,
        });
    }
    let [len_lo, len_hi] = (payload.len() as u16).to_le_bytes();
    let [t_lo, t_hi] = topic.to_le_bytes();
    out.extend_from_slice(&[
        SYNC,
        VERSION,
        len_lo,
        len_hi,
        checksum([len_lo, len_hi]),
        t_lo,
        t_hi,
    ]);
    out.extend_from_slice(payload);
    out.push(checksum(
        [t_lo, t_hi].into_iter().chain(payload.iter().copied()),
    ));
    Ok(())
}

/// The frame of `payload` on `topic`.
pub fn encode(topic: u16, payload: &[u8]) -> Result<Vec<u8>, Reject> {
    let mut out = Vec::with_capacity(payload.len() + OVERHEAD);
    encode_into(&mut out, topic, payload)?;
    Ok(out)
}

/// A streaming frame decoder: [`push`](Self::push) bytes, then take
/// [`next_frame`](Self::next_frame) until it gives `None` (more bytes needed).
#[derive(Debug, Default)]
pub struct Decoder {
    buf: Vec<u8>,
    /// Start of the bytes not yet looked at.
    start: usize,
}

impl Decoder {
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Take more bytes from the link.
    pub fn push(&mut self, bytes: &[u8]) {
        // Drop what was consumed before growing, so the buffer stays small.
        if self.start > 0 && (self.start == self.buf.len() || self.start >= 4096) {
            self.buf.drain(..self.start);
            self.start = 0;
        }
        self.buf.extend_from_slice(bytes);
    }

    /// Forget everything buffered (the link was closed and reopened).
    pub fn reset(&mut self) {
        self.buf.clear();
        self.start = 0;
    }

    /// Bytes buffered and not yet decoded.
    #[must_use]
    pub fn pending(&self) -> usize {
        self.buf.len() - self.start
    }

    /// The next frame, a rejection of some bytes, or `None` when more
    /// bytes are needed. Never panics, whatever was pushed.
    pub fn next_frame(&mut self) -> Option<Result<Frame, Reject>> {
        loop {
            let rest = &self.buf[self.start..];
            // Skip to the next sync byte followed by something.
            let Some(at) = rest.iter().position(|&b| b == SYNC) else {
                self.start = self.buf.len();
                return None;
            };
            self.start += at;
            let rest = &self.buf[self.start..];
            let &version = rest.get(1)?;
            if version != VERSION {
                // A lone 0xff in other bytes is not a frame (a second 0xff
                // may start one: the search finds it next).
                self.start += 1;
                continue;
            }
            if rest.len() < 5 {
                return None;
            }
            let (len_lo, len_hi) = (rest[2], rest[3]);
            let want = checksum([len_lo, len_hi]);
            let len = usize::from(u16::from_le_bytes([len_lo, len_hi]));
            if rest[4] != want {
                self.start += 1;
                return Some(Err(Reject::LengthChecksum {
                    len,
                    got: rest[4],
                    want,
                }));
            }
            if len > MAX_PAYLOAD {
                self.start += 1;
                return Some(Err(Reject::Oversized {
                    len,
                    max: MAX_PAYLOAD,
                }));
            }
            if rest.len() < len + OVERHEAD {
                return None;
            }
            let topic = u16::from_le_bytes([rest[5], rest[6]]);
            let payload = &rest[7..7 + len];
            let got = rest[7 + len];
            let want = checksum(
                [rest[5], rest[6]]
                    .into_iter()
                    .chain(payload.iter().copied()),
            );
            if got != want {
                self.start += 1;
                return Some(Err(Reject::DataChecksum { topic, got, want }));
            }
            let frame = Frame {
                topic,
                payload: payload.to_vec(),
            };
            self.start += len + OVERHEAD;
            return Some(Ok(frame));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode_all(d: &mut Decoder) -> (Vec<Frame>, Vec<Reject>) {
        let (mut ok, mut bad) = (Vec::new(), Vec::new());
        while let Some(r) = d.next_frame() {
            match r {
                Ok(f) => ok.push(f),
                Err(e) => bad.push(e),
            }
        }
        (ok, bad)
    }

    #[test]
    fn the_topic_request_is_the_wikis_bytes() {
        assert_eq!(
            encode(0, &[]).unwrap(),
            [0xff, 0xfe, 0x00, 0x00, 0xff, 0x00, 0x00, 0xff]
        );
    }

    #[test]
    fn a_frame_decodes_from_any_split() {
        let bytes = encode(125, b"\x01").unwrap();
        for cut in 0..=bytes.len() {
            let mut d = Decoder::new();
            d.push(&bytes[..cut]);
            let (mut ok, bad) = decode_all(&mut d);
            d.push(&bytes[cut..]);
            let (more, bad2) = decode_all(&mut d);
            ok.extend(more);
            assert!(bad.is_empty() && bad2.is_empty(), "cut {cut}");
            assert_eq!(
                ok,
                [Frame {
                    topic: 125,
                    payload: vec![1]
                }],
                "cut {cut}"
            );
        }
    }

    #[test]
    fn garbage_and_a_bad_checksum_cost_only_themselves() {
        let mut bytes = vec![0x00, 0xff, 0x13, 0xff, 0xfe, 0x05];
        bytes.extend(encode(100, b"hello").unwrap());
        let mut corrupt = encode(101, b"world").unwrap();
        corrupt[9] ^= 0x40;
        bytes.extend(corrupt);
        bytes.extend(encode(102, &[0; MAX_PAYLOAD]).unwrap());
        let mut d = Decoder::new();
        d.push(&bytes);
        let (ok, bad) = decode_all(&mut d);
        assert_eq!(ok.iter().map(|f| f.topic).collect::<Vec<_>>(), [100, 102]);
        assert!(bad
            .iter()
            .any(|r| matches!(r, Reject::DataChecksum { topic: 101, .. })));
    }

    #[test]
    fn an_oversized_length_is_refused_without_waiting_for_it() {
        let [lo, hi] = 600u16.to_le_bytes();
        let mut d = Decoder::new();
        d.push(&[0xff, 0xfe, lo, hi, checksum([lo, hi]), 0, 0]);
        assert_eq!(
            d.next_frame(),
            Some(Err(Reject::Oversized {
                len: 600,
                max: MAX_PAYLOAD
            }))
        );
        assert_eq!(
            encode(7, &[0; 600]),
            Err(Reject::Oversized {
                len: 600,
                max: MAX_PAYLOAD
            })
        );
    }
}
