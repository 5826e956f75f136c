//! The rosserial decoder's throughput (target: at least 50 MB/s, so it is
//! never the bottleneck of a 115 200 baud link, 11.5 kB/s).
//!
//! `cargo bench -p rsu --bench rosserial`

use divan::counter::BytesCount;
use divan::Bencher;
use rsu::rosserial::frame::{encode, Decoder};
use rsu::rosserial::msg::{md5, TopicInfo};

fn main() {
    divan::main();
}

const MB: usize = 1 << 20;

/// A megabyte of what a link carries: state frames, with a negotiation now
/// and then.
fn traffic() -> Vec<u8> {
    let info = TopicInfo {
        topic_id: 100,
        topic_name: "/light/northbound/state".into(),
        message_type: "std_msgs/Bool".into(),
        md5sum: md5::BOOL.into(),
        buffer_size: 512,
    }
    .encode();
    let mut out = Vec::with_capacity(MB + 1024);
    let mut k = 0u32;
    while out.len() < MB {
        if k.is_multiple_of(100) {
            out.extend(encode(1, &info).expect("small"));
        }
        out.extend(encode(100 + (k % 2) as u16, &[u8::from(k.is_multiple_of(3))]).expect("small"));
        k += 1;
    }
    out
}

/// A megabyte of noise (a baud-rate mismatch looks like this).
fn noise() -> Vec<u8> {
    let mut x = 0x9e37_79b9_7f4a_7c15_u64;
    (0..MB)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8
        })
        .collect()
}

fn decode_all(bytes: &[u8], chunk: usize) -> usize {
    let mut d = Decoder::new();
    let mut frames = 0;
    for c in bytes.chunks(chunk) {
        d.push(c);
        while let Some(r) = d.next_frame() {
            frames += usize::from(r.is_ok());
        }
    }
    frames
}

#[divan::bench(args = [64, 4096])]
fn frames(b: Bencher, chunk: usize) {
    let bytes = traffic();
    b.counter(BytesCount::new(bytes.len()))
        .bench(|| decode_all(divan::black_box(&bytes), chunk));
}

#[divan::bench(args = [64, 4096])]
fn garbage(b: Bencher, chunk: usize) {
    let bytes = noise();
    b.counter(BytesCount::new(bytes.len()))
        .bench(|| decode_all(divan::black_box(&bytes), chunk));
}

/// The worst case: a valid-looking header claiming the largest payload at
/// every other byte, so each sync costs a checksum over 512 bytes before it
/// fails (a resync decoder's price; still far above a serial link's rate).
fn adversarial() -> Vec<u8> {
    let [lo, hi] = 512u16.to_le_bytes();
    let header = [0xff, 0xfe, lo, hi, 255 - lo.wrapping_add(hi)];
    header.iter().copied().cycle().take(MB / 8).collect()
}

#[divan::bench]
fn worst_case(b: Bencher) {
    let bytes = adversarial();
    b.counter(BytesCount::new(bytes.len()))
        .bench(|| decode_all(divan::black_box(&bytes), 4096));
}
