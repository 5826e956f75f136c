//! How long the RSU takes to make its broadcast: a SPATEM for the
//! built-in lot (the message, then with GeoNetworking and BTP headers,
//! then secured and verified: IEEE 1609.2, ECDSA P-256), and the lot's
//! MAPEM. `cargo bench -p v2x --bench encode`.

use std::time::Duration;

use rsu::{Controller, Mode, SignalPlan};
use v2x::security::seal::{seal, Naming};
use v2x::spatem::Layout;
use v2x::{wire, Message, Station};

fn main() {
    divan::main();
}

const AT: f64 = 1_797_604_927.25;

fn setup() -> (rsu::Spat, Layout, Station) {
    let course = waypoints::builtin::campus_lot();
    let layout = Layout::of(&course, 1);
    let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
    let plan = SignalPlan::fixed(&names, Mode::Crosswalk, 25.0, 25.0).expect("plan");
    let spat = Controller::new(plan, Duration::ZERO).snapshot(Duration::from_secs(3));
    let station = Station {
        station_id: 1,
        position: course.origin_deg,
    };
    (spat, layout, station)
}

#[divan::bench]
fn spatem_uper(b: divan::Bencher) {
    let (spat, layout, _) = setup();
    b.bench(|| {
        let m = v2x::spatem::from_snapshot(&divan::black_box(&spat).v2x(), AT, &layout)
            .expect("spatem");
        Message::Spatem(Box::new(m)).uper().expect("uper")
    });
}

#[divan::bench]
fn spatem_packet(b: divan::Bencher) {
    let (spat, layout, station) = setup();
    b.bench(|| {
        let m = v2x::spatem::from_snapshot(&divan::black_box(&spat).v2x(), AT, &layout)
            .expect("spatem");
        wire::packet(&Message::Spatem(Box::new(m)), &station, AT).expect("packet")
    });
}

/// The lot's root and ticket (fixed keys), and the SPATEM's packet.
fn secured_setup() -> (
    v2x::security::Credential,
    v2x::security::Credential,
    Vec<u8>,
) {
    let (spat, layout, station) = setup();
    let key = |b| v2x::security::key_from_bytes(&[b; 32]).expect("key");
    let root = v2x::security::Credential::root("lot-root.bench", key(1), AT - 86_400.0, 8760)
        .expect("root");
    let subject = v2x::security::Subject {
        station_id: 1,
        intersections: vec![1],
        psids: vec![137, 138],
    };
    let ticket = root
        .issue(&subject, key(2), AT - 3600.0, 24)
        .expect("ticket");
    let m = v2x::spatem::from_snapshot(&spat.v2x(), AT, &layout).expect("spatem");
    let p = wire::packet(&Message::Spatem(Box::new(m)), &station, AT).expect("packet");
    (root, ticket, p)
}

/// Signing: a SPATEM's packet secured (ECDSA P-256, COER), named by digest.
#[divan::bench(sample_count = 200, sample_size = 10)]
fn spatem_sign(b: divan::Bencher) {
    let (_, ticket, p) = secured_setup();
    let mut g = v2x::security::time64(AT);
    b.bench_local(|| {
        g += 1;
        seal(divan::black_box(&p), 137, g, &ticket, Naming::Digest).expect("sealed")
    });
}

/// Verifying with the chain cached (the ticket checked once, as a car
/// does after the first certificate): unseal, the header's checks, the
/// signature, the message read and matched to the ticket.
#[divan::bench(sample_count = 200, sample_size = 10)]
fn spatem_verify_cached_chain(b: divan::Bencher) {
    let (root, ticket, p) = secured_setup();
    let window = v2x::security::Freshness {
        max_age_s: 1e9,
        max_ahead_s: 1e9,
    };
    let mut trust = v2x::security::Trust::new(root.coer(), &[137], window).expect("trust");
    let g = v2x::security::time64(AT);
    let first = seal(&p, 137, g, &ticket, Naming::Certificate).expect("sealed");
    let read = |p: &[u8]| {
        let r = wire::open(p)?;
        let (stations, ids) = r.speaks_as();
        Ok((r.message, stations, ids))
    };
    let (_, s) = wire::split(&first).expect("split");
    trust
        .admit(&s.expect("secured"), AT, read)
        .expect("the first")
        .expect("admitted");
    // Each a new generation time (a replay is refused before the signature).
    let many: Vec<Vec<u8>> = (1..=20_000)
        .map(|i| seal(&p, 137, g + i, &ticket, Naming::Digest).expect("sealed"))
        .collect();
    let mut next = many.iter().cycle();
    b.bench_local(|| {
        let d = next.next().expect("a datagram");
        let (_, s) = wire::split(d).expect("split");
        // Cycling past the end replays (refused cheaply); the first pass is
        // what the median measures.
        let _ = trust.admit(&s.expect("secured"), AT, read);
    });
}

#[divan::bench]
fn spatem_open_and_read(b: divan::Bencher) {
    let (spat, layout, station) = setup();
    let m = v2x::spatem::from_snapshot(&spat.v2x(), AT, &layout).expect("spatem");
    let p = wire::packet(&Message::Spatem(Box::new(m)), &station, AT).expect("packet");
    b.bench(|| {
        let r = wire::open(divan::black_box(&p)).expect("open");
        match r.message {
            Message::Spatem(m) => v2x::spatem::read(&m, AT).expect("read"),
            Message::Mapem(_) => unreachable!(),
        }
    });
}

#[divan::bench]
fn mapem_packet(b: divan::Bencher) {
    let course = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&course).expect("route");
    let (_, layout, station) = setup();
    b.bench(|| {
        let maps = v2x::mapem::from_course(&course, &route, &layout, 1).expect("mapem");
        maps.into_iter()
            .map(|m| wire::packet(&Message::Mapem(Box::new(m)), &station, AT).expect("packet"))
            .collect::<Vec<_>>()
    });
}
