//! Any bytes, in any pieces, into the rosserial decoder, the host and the
//! board: nothing panics, nothing grows without bound, and a valid frame
//! pushed after the bytes still decodes.
#![no_main]

use std::time::Duration;

use libfuzzer_sys::fuzz_target;
use rsu::rosserial::frame::{encode, Decoder, MAX_PAYLOAD, OVERHEAD};
use rsu::rosserial::msg::{decode_bool, decode_time, Log, TopicInfo};
use rsu::rosserial::{Board, Host};

fuzz_target!(|data: &[u8]| {
    let groups = ["northbound".to_owned(), "eastbound".to_owned()];
    // The first byte chooses how the rest is cut into reads.
    let (cut, bytes) = data.split_first().map_or((1, data), |(c, r)| (usize::from(*c) + 1, r));
    let mut d = Decoder::new();
    let mut host = Host::new(&groups);
    host.connected(Duration::ZERO);
    let mut board = Board::new(&groups, Duration::ZERO);
    for (i, chunk) in bytes.chunks(cut).enumerate() {
        let now = Duration::from_millis(i as u64 * 10);
        d.push(chunk);
        while let Some(f) = d.next_frame() {
            if let Ok(f) = f {
                assert!(f.payload.len() <= MAX_PAYLOAD);
                let _ = TopicInfo::decode(&f.payload);
                let _ = Log::decode(&f.payload);
                let _ = decode_time(&f.payload);
                let _ = decode_bool(&f.payload);
            }
        }
        assert!(d.pending() < MAX_PAYLOAD + OVERHEAD + cut);
        let _ = host.receive(chunk, now, now);
        let _ = host.tick(now);
        board.receive(chunk, now);
        board.tick(now);
        let _ = board.lamps(now);
        let _ = host.take_output();
        let _ = board.take_output();
    }
    // Whatever came before, a valid frame after enough zeros decodes.
    d.push(&[0; MAX_PAYLOAD + OVERHEAD]);
    d.push(&encode(123, &[1, 2, 3]).unwrap());
    let mut found = false;
    while let Some(f) = d.next_frame() {
        found |= f.is_ok_and(|f| f.topic == 123 && f.payload == [1, 2, 3]);
    }
    assert!(found);
});
