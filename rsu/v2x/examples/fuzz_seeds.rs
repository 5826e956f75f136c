//! Seeds for the `v2x_datagram` fuzz target, made by the code that sends
//! the real thing: the lot's SPATEM (unsecured, and secured with the
//! fuzz lot's ticket, named by certificate and by digest), its MAPEM, and
//! a capture file of them. `cargo run -p v2x --example fuzz_seeds -- DIR`.

use std::time::Duration;

use rsu::{Controller, Mode, SignalPlan};
use v2x::spatem::Layout;
use v2x::{pcap, wire, Message, Station};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).ok_or("usage: fuzz_seeds DIR")?);
    std::fs::create_dir_all(&dir)?;
    let at = 1_797_604_927.25;
    let course = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&course).map_err(|p| format!("{p:?}"))?;
    let layout = Layout::of(&course, 1);
    let station = Station {
        station_id: 1,
        position: course.origin_deg,
    };
    let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
    let plan = SignalPlan::fixed(&names, Mode::FourWay, 25.0, 5.0)?;
    let spat = Controller::new(plan, Duration::ZERO).snapshot(Duration::from_secs(3));
    let spatem = Message::Spatem(Box::new(v2x::spatem::from_snapshot(
        &spat.v2x(),
        at,
        &layout,
    )?));
    let unsigned = wire::packet(&spatem, &station, at)?;
    let (_, ticket) = v2x::security::cert::example_lot();
    let secure = |naming| {
        v2x::security::seal::seal(&unsigned, 137, v2x::security::time64(at), &ticket, naming)
    };
    let with_cert = secure(v2x::security::seal::Naming::Certificate)?;
    let with_digest = secure(v2x::security::seal::Naming::Digest)?;
    let mut capture = pcap::file_header().to_vec();
    let mut seeds = vec![
        ("spatem", unsigned.clone()),
        ("spatem-secured-certificate", with_cert),
        ("spatem-secured-digest", with_digest),
    ];
    for (i, m) in v2x::mapem::from_course(&course, &route, &layout, 1)?
        .into_iter()
        .enumerate()
    {
        seeds.push((
            if i == 0 { "mapem" } else { "mapem-more" },
            wire::packet(&Message::Mapem(Box::new(m)), &station, at)?,
        ));
    }
    for (name, bytes) in &seeds {
        std::fs::write(dir.join(name), bytes)?;
        capture.extend(pcap::record(at, station.mac(), bytes));
    }
    std::fs::write(dir.join("capture.pcap"), capture)?;
    Ok(())
}
