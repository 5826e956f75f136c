//! How long the RSU takes to make its broadcast: a SPATEM for the
//! built-in lot (the message, then with GeoNetworking and BTP headers,
//! then sealed), and the lot's MAPEM. `cargo bench -p v2x --bench encode`.

use std::time::Duration;

use rsu::{Controller, Mode, SignalPlan};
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

#[divan::bench]
fn spatem_sealed(b: divan::Bencher) {
    let (spat, layout, station) = setup();
    let mut signer = rsu::auth::Signer::new(ed25519_dalek::SigningKey::from_bytes(&[3; 32]), 1);
    b.bench_local(|| {
        let m = v2x::spatem::from_snapshot(&divan::black_box(&spat).v2x(), AT, &layout)
            .expect("spatem");
        let p = wire::packet(&Message::Spatem(Box::new(m)), &station, AT).expect("packet");
        let (id, seq) = (signer.key_id_bytes(), signer.next_seq());
        wire::seal(p, id, seq, AT, |b| signer.sign(b))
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
