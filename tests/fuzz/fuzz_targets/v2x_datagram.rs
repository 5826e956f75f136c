//! Any bytes as a broadcast datagram, and as a capture file: refused with
//! a reason or read, never a panic. What opens also splits to the same
//! packet and security; a SPATEM or MAPEM that opens also reads (or is
//! refused) and describes itself; a capture's frames open or are refused.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(r) = v2x::wire::open(data) {
        let (packet, security) = v2x::wire::split(data).expect("what opens splits");
        assert_eq!(&packet[..], &r.packet[..]);
        assert_eq!(security, r.security);
        let now = 1_797_604_927.0;
        match &r.message {
            v2x::Message::Spatem(m) => {
                let _ = v2x::spatem::read(m, now);
            }
            v2x::Message::Mapem(m) => {
                let _ = v2x::mapem::read(m);
            }
        }
        let _ = v2x::describe::describe(&r, now);
        // What we decode, we encode again (a round trip never panics).
        let _ = r.message.uper();
    }
    if let Ok(frames) = v2x::pcap::frames(data) {
        for f in frames {
            let _ = v2x::wire::open(f.payload);
        }
    }
});
