//! Our bytes held to a decoder nobody here wrote: Wireshark's own
//! GeoNetworking, BTP, SPATEM and MAPEM dissectors (Debian's `tshark`).
//! `TSHARK_TESTS=require` (CI) fails where tshark is missing; otherwise
//! the test says so and skips.

mod common;

use std::process::Command;

use common::{Lot, AT};
use rsu::Mode;
use v2x::pcap;
use v2x::security::seal::Naming;

fn tshark() -> bool {
    let ok = Command::new("tshark")
        .arg("-v")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var("TSHARK_TESTS").as_deref() != Ok("require"),
            "TSHARK_TESTS=require but tshark is not installed (apt-get install tshark)"
        );
        eprintln!("tshark is not installed: skipped");
    }
    ok
}

/// A capture of the lot's broadcast: a signed SPATEM at each of `times`
/// (controller seconds), then the MAPEM; and the light at those times.
fn capture(mode: Mode, times: &[f64]) -> (Vec<u8>, Vec<rsu::Spat>) {
    let mut lot = Lot::new(mode, 25.0, 5.0);
    let mut file = pcap::file_header().to_vec();
    let mut spats = Vec::new();
    for &t in times {
        let (_, p) = lot.spatem(t);
        let naming = if t == times[0] {
            Naming::Certificate
        } else {
            Naming::Digest
        };
        let sealed = lot.seal(&p, "SPATEM", AT + t, naming);
        file.extend(pcap::record(AT + t, lot.station.mac(), &sealed));
        spats.push(lot.spat(t));
    }
    for (_, p) in lot.mapems() {
        let last = times.last().copied().unwrap_or(0.0);
        let sealed = lot.seal(&p, "MAPEM", AT + last, Naming::Certificate);
        file.extend(pcap::record(AT + 1.0, lot.station.mac(), &sealed));
    }
    (file, spats)
}

fn tshark_out(file: &[u8], name: &str, args: &[&str]) -> String {
    let path = std::env::temp_dir().join(format!("v2x-{name}-{}.pcap", std::process::id()));
    std::fs::write(&path, file).expect("write the capture");
    let out = Command::new("tshark")
        .arg("-r")
        .arg(&path)
        .args(args)
        .output()
        .expect("run tshark");
    let _ = std::fs::remove_file(&path);
    assert!(
        out.status.success(),
        "tshark: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Per frame, the values of each field (tshark's `-T fields`).
fn fields(file: &[u8], name: &str, fields: &[&str]) -> Vec<Vec<Vec<String>>> {
    let mut args = vec![
        "-T",
        "fields",
        "-E",
        "occurrence=a",
        "-E",
        "separator=/t",
        "-E",
        "aggregator=,",
    ];
    for f in fields {
        args.extend(["-e", f]);
    }
    tshark_out(file, name, &args)
        .lines()
        .map(|l| {
            l.split('\t')
                .map(|v| {
                    v.split(',')
                        .filter(|x| !x.is_empty())
                        .map(str::to_owned)
                        .collect()
                })
                .collect()
        })
        .collect()
}

#[test]
fn tshark_decodes_spatem_and_mapem_with_no_malformed_packet() {
    if !tshark() {
        return;
    }
    let (file, _) = capture(Mode::Crosswalk, &[3.0, 10.0]);
    let text = tshark_out(&file, "decode", &["-V"]);
    assert!(
        !text.contains("Malformed") && !text.contains("Expert Info (Error"),
        "{text}"
    );
    assert_eq!(text.matches("messageID: spatem (4)").count(), 2, "{text}");
    assert_eq!(text.matches("messageID: mapem (5)").count(), 1, "{text}");
    assert_eq!(
        text.matches("Protocols in frame: eth:ethertype:gnw:ieee1609dot2:btpb:its")
            .count(),
        3,
        "{text}"
    );
    assert!(text.contains("movementName: northbound"));
    assert!(text.contains("name: northbound in"));
}

/// The security's fields as Wireshark's IEEE 1609.2 dissector reads them
/// are the ones sent: the PSID, the generation time (`Time64`), the signer
/// (the whole ticket first and on the MAPEM, its digest after), the
/// ticket's name and digest.
#[test]
fn tshark_reads_the_security_as_it_was_sent() {
    if !tshark() {
        return;
    }
    let times = [3.0, 10.0];
    let (file, _) = capture(Mode::Crosswalk, &times);
    let lot = Lot::new(Mode::Crosswalk, 25.0, 5.0);
    let id = v2x::security::hex(&lot.ticket.facts().id);
    let rows = fields(
        &file,
        "security",
        &[
            "ieee1609dot2.psid",
            "ieee1609dot2.generationTime",
            "ieee1609dot2.signer",
            "ieee1609dot2.digest",
            "ieee1609dot2.name",
        ],
    );
    assert_eq!(rows.len(), 3, "{rows:?}");
    let sent = [
        (137, AT + 3.0, "1"),
        (137, AT + 10.0, "0"),
        (138, AT + 10.0, "1"),
    ];
    for (row, (psid, at, signer)) in rows.iter().zip(sent) {
        // The header's PSID first (a ticket's permissions follow it).
        assert_eq!(row[0][0], psid.to_string(), "{row:?}");
        let t: u64 = row[1][0].parse().expect("generationTime");
        let want = v2x::security::time64(at);
        // The MAPEM is generated a microsecond after the SPATEM before it.
        assert!(t >= want && t <= want + 1, "{t} {want}");
        assert_eq!(row[2][0], signer, "{row:?}");
        if signer == "0" {
            assert_eq!(row[3][0].replace(':', ""), id, "{row:?}");
        } else {
            assert_eq!(row[4][0], "station-1.intersection-1", "{row:?}");
        }
    }
}

#[test]
fn the_states_and_times_tshark_reads_are_the_lights_at_those_instants() {
    if !tshark() {
        return;
    }
    let times = [0.5, 3.0, 24.95, 27.0, 31.2, 55.0];
    for mode in [Mode::Crosswalk, Mode::FourWay] {
        let (file, spats) = capture(mode, &times);
        let rows = fields(
            &file,
            "fields",
            &[
                "dsrc.movementName",
                "dsrc.eventState",
                "dsrc.minEndTime",
                "dsrc.maxEndTime",
            ],
        );
        for ((row, spat), t) in rows.iter().zip(&spats).zip(times) {
            assert_eq!(row[0].len(), spat.groups.len(), "{mode:?} at {t}: {row:?}");
            for (i, g) in spat.groups.iter().enumerate() {
                assert_eq!(row[0][i], g.name);
                // Three events per group, the first the state now.
                let state: u8 = row[1][3 * i].parse().expect("eventState");
                let want = v2x::spatem::event_state(spat.v2x().groups[i].state) as u8;
                assert_eq!(state, want, "{mode:?} at {t}, {}", g.name);
                let end = AT + t + g.time_left.expect("timed").as_secs_f64();
                let min: f64 = row[2][3 * i].parse().expect("minEndTime");
                let max: f64 = row[3][3 * i].parse().expect("maxEndTime");
                let tenths = (end % 3600.0) * 10.0;
                assert!(
                    min <= tenths + 1e-6 && tenths <= max + 1e-6 && max - min <= 1.0,
                    "{mode:?} at {t}: {min} {tenths} {max}"
                );
            }
        }
        // The MAPEM: four lanes, the ingress ones on the groups' numbers.
        let map = &fields(&file, "map", &["dsrc.laneID", "dsrc.signalGroup"])[times.len()];
        assert_eq!(map[0], ["1", "2", "3", "4"]);
        assert_eq!(map[1], ["1", "2"]);
    }
}
